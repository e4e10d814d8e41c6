/**
 * Measured logs as CSV (log-stream.ts reads them, as a stream or as one text): a header row
 * naming the columns, then one sample per row; q1…qn, qd1…qn, qdd1…qn, tau1…taun, or t,
 * q1…qn, tau1…taun only (then filtered and differentiated there). Other columns are
 * ignored. Bad input gets a message naming the line and the column.
 */
import type { Sample } from './fit';
import { readLog, type LogOptions } from './log-stream';

export { LogError, MAX_SAMPLES } from './log-stream';

export function parseLog(text: string, n: number, options: LogOptions = {}): Sample[] {
  return readLog(text, n, options).samples;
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
