/**
 * A measured log read as a stream of CSV lines (issue 23 part 2), in memory proportional to
 * what is kept: a header row naming the columns, then one sample per row.
 *
 * - A log with q1…qn, qd1…qdn, qdd1…qdn, tau1…taun is read as it is (what `dynagen excite`
 *   writes).
 * - A log with t, q1…qn, tau1…taun only (encoders and motor currents, as robots record
 *   them) is processed as Gautier (1997) does: q and τ filtered alike by a zero-phase
 *   4th-order Butterworth low-pass (butterworth.ts; cut-off `cutoff` Hz, by default the
 *   sampling rate / 50: 20 Hz at 1 kHz, far above an exciting trajectory's few Hz and far
 *   below the encoders' quantization noise that the second derivative amplifies), q̇ and q̈
 *   by central differences of the filtered q, then every `decimate`-th sample kept (by
 *   default fs / (4 fc), so that the kept rate is four times the cut-off). The samples
 *   within the filter's start-up of either end (its impulse response above 10⁻⁶: 0.3 s at
 *   20 Hz), where the padding by odd reflection bends q̈, are dropped.
 *   The filter runs on blocks of the stream with margins of settlingSamples on each side, so
 *   each kept value equals the whole signal's filtfilt (to 10⁻¹²) while only a block and
 *   its margins are held.
 * - The time step must be even: a step more than 1% off the first one (a gap, an unequal
 *   step), a non-number or a NaN is an error naming the line and the column.
 */
import { butterworth, forwardBackward, settlingSamples, type Biquad } from './butterworth';
import type { Sample } from './fit';

export class LogError extends Error {
  override readonly name = 'LogError';
}

/** At most this many samples are kept (a guard: 10⁶ samples of 7 joints is 224 MB of rows). */
export const MAX_SAMPLES = 1_000_000;

/** Rows the filter works on at once (plus its margins). */
const BLOCK = 8192;

export interface LogOptions {
  /** low-pass cut-off, Hz (logs of q and τ only); default fs / 50 */
  readonly cutoff?: number;
  /** keep every k-th processed sample; default fs / (4 fc), at least 1 */
  readonly decimate?: number;
}

/** What was done to the log, for the report. */
export interface LogSummary {
  readonly rows: number;
  readonly kept: number;
  /** logs of q and τ only */
  readonly processed?: {
    readonly rate: number;
    readonly cutoff: number;
    readonly decimate: number;
  };
}

export class LogReader {
  private header: string[] | undefined;
  private mode: 'full' | 'measured' | undefined;
  private columns:
    { q: number[]; qd: number[]; qdd: number[]; tau: number[]; t: number } | undefined;
  readonly samples: Sample[] = [];
  /** each kept sample's time in s (the log's t column; absent when a full log has none) */
  private readonly times: number[] = [];
  /** each kept sample's row (global index) */
  private readonly keptAt: number[] = [];
  private rows = 0;
  /** samples dropped at each end (the filter's start-up) */
  private trim = 0;
  // measured logs: the raw rows still needed (global index of raw[0] is rawStart)
  private raw: Float64Array[] = [];
  private rawStart = 0;
  /** the first margin + 2 rows, for the odd reflection at the start */
  private head: Float64Array[] = [];
  private next = 1; // the next global index to process (0 and the last have no central difference)
  private t0 = NaN;
  private dt = NaN;
  private lastT = NaN;
  private sections: Biquad[] = [];
  private margin = 0;
  private decimate = 1;
  private cutoff = 0;

  constructor(
    private readonly n: number,
    private readonly options: LogOptions = {},
  ) {}

  /** One line of the file (its number from 1, for messages). */
  line(text: string, lineNo: number): void {
    const line = text.endsWith('\r') ? text.slice(0, -1) : text;
    if (line.trim() === '' || line.startsWith('#')) return;
    if (!this.header) {
      this.readHeader(line, lineNo);
      return;
    }
    const c = this.columns!;
    const f = line.split(',');
    const num = (k: number) => {
      const s = (f[k] ?? '').trim();
      const x = Number(s);
      if (s === '' || !Number.isFinite(x))
        throw new LogError(`line ${lineNo}, column "${this.header![k]}": not a number ("${s}")`);
      return x;
    };
    if (this.mode === 'full') {
      if (this.samples.length >= MAX_SAMPLES)
        throw new LogError(`more than ${MAX_SAMPLES} samples: decimate the log first`);
      this.samples.push({
        q: c.q.map(num),
        qd: c.qd.map(num),
        qdd: c.qdd.map(num),
        tau: c.tau.map(num),
      });
      if (c.t >= 0) this.times.push(num(c.t));
      this.rows++;
      return;
    }
    const t = num(c.t);
    this.checkTime(t, lineNo);
    const row = new Float64Array(2 * this.n);
    c.q.forEach((k, i) => (row[i] = num(k)));
    c.tau.forEach((k, i) => (row[this.n + i] = num(k)));
    this.raw.push(row);
    if (this.head.length < this.margin + 2) this.head.push(row);
    this.rows++;
    // a block is ready when its right margin (and one more row for the difference) has come
    while (this.rawStart + this.raw.length - this.next >= BLOCK + this.margin + 1) {
      this.block(this.next, this.next + BLOCK, false);
      this.next += BLOCK;
      this.drop();
    }
  }

  /** The end of the file: the last block, and what was done. */
  finish(): { samples: Sample[]; summary: LogSummary; time?: readonly number[] } {
    if (!this.header) throw new LogError('the log is empty: it needs a header row and samples');
    if (this.mode === 'measured') {
      const N = this.rawStart + this.raw.length;
      if (N < 2 * this.trim + 3)
        throw new LogError(
          `a log of q and τ needs more than ${2 * this.trim + 2} samples (${N} given): the filter's start-up, ${Number((this.trim * this.dt).toPrecision(3))} s at each end, is dropped; record longer or raise --cutoff`,
        );
      if (this.next < N - 1) this.block(this.next, N - 1, true);
      while (this.keptAt.length > 0 && this.keptAt[this.keptAt.length - 1]! > N - 1 - this.trim) {
        this.keptAt.pop();
        this.samples.pop();
        this.times.pop();
      }
    }
    if (this.samples.length === 0) throw new LogError('the log has a header but no samples');
    const processed =
      this.mode === 'measured'
        ? { rate: 1 / this.dt, cutoff: this.cutoff, decimate: this.decimate }
        : undefined;
    return {
      samples: this.samples,
      summary: { rows: this.rows, kept: this.samples.length, ...(processed ? { processed } : {}) },
      ...(this.times.length === this.samples.length ? { time: this.times } : {}),
    };
  }

  private readHeader(line: string, lineNo: number): void {
    const header = line.split(',').map((h) => h.trim());
    this.header = header;
    const n = this.n;
    const has = (name: string) => header.includes(name);
    const want = (p: string) => Array.from({ length: n }, (_, i) => `${p}${i + 1}`);
    const find = (names: string[], need: string) =>
      names.map((name) => {
        const k = header.indexOf(name);
        if (k < 0) throw new LogError(`line ${lineNo}: no column "${name}" (${need})`);
        return k;
      });
    const full = `the header needs q1…q${n}, qd1…qd${n}, qdd1…qdd${n}, tau1…tau${n}, or t, q1…q${n}, tau1…tau${n}`;
    if (has('qd1') || has('qdd1')) {
      this.mode = 'full';
      this.columns = {
        q: find(want('q'), full),
        qd: find(want('qd'), full),
        qdd: find(want('qdd'), full),
        tau: find(want('tau'), full),
        t: header.indexOf('t'),
      };
      return;
    }
    this.mode = 'measured';
    const [t] = find(['t'], `${full}; a log without velocities needs its time column t, in s`);
    this.columns = {
      q: find(want('q'), full),
      qd: [],
      qdd: [],
      tau: find(want('tau'), full),
      t: t!,
    };
  }

  private checkTime(t: number, lineNo: number): void {
    if (Number.isNaN(this.t0)) this.t0 = t;
    else if (Number.isNaN(this.dt)) {
      this.dt = t - this.t0;
      if (!(this.dt > 0))
        throw new LogError(
          `line ${lineNo}, column "t": the time must increase (${this.t0} s, then ${t} s)`,
        );
      this.design(lineNo);
    } else {
      const step = t - this.lastT;
      if (!(Math.abs(step - this.dt) <= 0.01 * this.dt))
        throw new LogError(
          `line ${lineNo}, column "t": a step of ${Number(step.toPrecision(6))} s where the log's is ${Number(this.dt.toPrecision(6))} s (a gap or an unequal step): dynagen differentiates evenly sampled logs; resample this one first`,
        );
    }
    this.lastT = t;
  }

  /** The filter for the sampling rate the first step gives. */
  private design(lineNo: number): void {
    const fs = 1 / this.dt;
    const fc = this.options.cutoff ?? fs / 50;
    try {
      this.sections = butterworth(fc, fs);
    } catch (e) {
      throw new LogError(
        `line ${lineNo}: ${(e as Error).message} (the log samples at ${Number(fs.toPrecision(6))} Hz)`,
      );
    }
    this.cutoff = fc;
    this.margin = settlingSamples(this.sections);
    this.trim = settlingSamples(this.sections, 1e-6);
    this.decimate = this.options.decimate ?? Math.max(1, Math.floor(fs / (4 * fc)));
  }

  /** Raw row at global index g: odd reflection beyond the ends (N known only at the end). */
  private rawAt(g: number, N: number | undefined, ch: number): number {
    if (g < 0) return 2 * this.head[0]![ch]! - this.head[Math.min(-g, this.head.length - 1)]![ch]!;
    if (N !== undefined && g >= N) {
      const last = this.raw[N - 1 - this.rawStart]!;
      return 2 * last[ch]! - this.raw[Math.max(2 * (N - 1) - g - this.rawStart, 0)]![ch]!;
    }
    return this.raw[g - this.rawStart]![ch]!;
  }

  /** Filter, differentiate and keep the samples g0 … g1 − 1 (final: the log has ended). */
  private block(g0: number, g1: number, final: boolean): void {
    const n = this.n;
    const N = final ? this.rawStart + this.raw.length : undefined;
    const from = g0 - 1 - this.margin;
    const len = g1 - g0 + 2 + 2 * this.margin;
    const x = new Float64Array(len);
    const filtered: Float64Array[] = [];
    for (let ch = 0; ch < 2 * n; ch++) {
      for (let k = 0; k < len; k++) x[k] = this.rawAt(from + k, N, ch);
      forwardBackward(this.sections, x);
      filtered.push(x.slice(this.margin, this.margin + g1 - g0 + 2)); // g0 − 1 … g1
    }
    const dt = this.dt;
    for (let g = Math.max(g0, this.trim); g < g1; g++) {
      if ((g - this.trim) % this.decimate !== 0) continue;
      if (this.samples.length >= MAX_SAMPLES)
        throw new LogError(
          `more than ${MAX_SAMPLES} samples after decimation: decimate more (--decimate)`,
        );
      const k = g - g0 + 1;
      const q: number[] = [];
      const qd: number[] = [];
      const qdd: number[] = [];
      const tau: number[] = [];
      for (let i = 0; i < n; i++) {
        const f = filtered[i]!;
        q.push(f[k]!);
        qd.push((f[k + 1]! - f[k - 1]!) / (2 * dt));
        qdd.push((f[k + 1]! - 2 * f[k]! + f[k - 1]!) / (dt * dt));
        tau.push(filtered[n + i]![k]!);
      }
      this.samples.push({ q, qd, qdd, tau });
      this.keptAt.push(g);
      this.times.push(this.t0 + g * dt);
    }
  }

  /** Forget the raw rows no block needs any more. */
  private drop(): void {
    const keep = this.next - 1 - this.margin;
    const k = keep - this.rawStart;
    if (k > 0) {
      this.raw = this.raw.slice(k);
      this.rawStart = keep;
    }
  }
}

/** A whole log's text (the page, tests): its samples. */
export function readLog(text: string, n: number, options: LogOptions = {}) {
  const r = new LogReader(n, options);
  let lineNo = 0;
  for (const line of text.split('\n')) r.line(line, ++lineNo);
  return r.finish();
}
