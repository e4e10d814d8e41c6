/**
 * Measured logs as CSV: a header row naming the columns, then one sample per row. The
 * columns read are q1…qn, qd1…qn, qdd1…qn, tau1…taun (any order; others, such as t, are
 * ignored). Decision: velocities and accelerations are given, not estimated here: how to
 * filter and differentiate depends on the sensors and the sampling rate, which only the
 * user knows (Gautier's habit: a zero-phase low-pass filter, then central differences).
 * Bad input gets a message naming the line and the column.
 */
import type { Sample } from './fit';

export class LogError extends Error {
  override readonly name = 'LogError';
}

/** At most this many samples are read (a guard: 10⁶ samples of 7 joints is 224 MB of rows). */
export const MAX_SAMPLES = 1_000_000;

export function parseLog(text: string, n: number): Sample[] {
  const lines = text.split(/\r?\n/);
  const headerAt = lines.findIndex((l) => l.trim() !== '' && !l.startsWith('#'));
  if (headerAt < 0) throw new LogError('the log is empty: it needs a header row and samples');
  const header = lines[headerAt]!.split(',').map((h) => h.trim());
  const column = (name: string) => {
    const k = header.indexOf(name);
    if (k < 0)
      throw new LogError(
        `line ${headerAt + 1}: no column "${name}" (the header needs q1…q${n}, qd1…qd${n}, qdd1…qdd${n}, tau1…tau${n})`,
      );
    return k;
  };
  const cols = (p: string) => Array.from({ length: n }, (_, i) => column(`${p}${i + 1}`));
  const [cq, cqd, cqdd, ctau] = [cols('q'), cols('qd'), cols('qdd'), cols('tau')];
  const samples: Sample[] = [];
  for (let l = headerAt + 1; l < lines.length; l++) {
    const line = lines[l]!;
    if (line.trim() === '' || line.startsWith('#')) continue;
    if (samples.length >= MAX_SAMPLES)
      throw new LogError(`more than ${MAX_SAMPLES} samples: decimate the log first`);
    const f = line.split(',');
    const num = (k: number) => {
      const x = Number((f[k] ?? '').trim());
      if ((f[k] ?? '').trim() === '' || !Number.isFinite(x))
        throw new LogError(
          `line ${l + 1}, column "${header[k]}": not a number ("${(f[k] ?? '').trim()}")`,
        );
      return x;
    };
    samples.push({ q: cq.map(num), qd: cqd.map(num), qdd: cqdd.map(num), tau: ctau.map(num) });
  }
  if (samples.length === 0) throw new LogError('the log has a header but no samples');
  return samples;
}

export function formatLog(
  n: number,
  rows: readonly {
    t: number;
    q: readonly number[];
    qd: readonly number[];
    qdd: readonly number[];
    tau: readonly number[];
  }[],
): string {
  const names = (p: string) => Array.from({ length: n }, (_, i) => `${p}${i + 1}`);
  const out = [['t', ...names('q'), ...names('qd'), ...names('qdd'), ...names('tau')].join(',')];
  for (const r of rows)
    out.push([r.t, ...r.q, ...r.qd, ...r.qdd, ...r.tau].map((x) => String(x)).join(','));
  return out.join('\n') + '\n';
}
