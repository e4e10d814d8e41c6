/**
 * Designed experiments (issue 23 part 1): the Fourier series (fourier-trajectory.ts) whose
 * base regressor, stacked over one period, is best conditioned (Swevers, Ganseman et al.
 * 1997; Gautier & Khalil 1992), starting and ending at rest, within each joint's position,
 * velocity and acceleration limits.
 *
 * Criterion: the condition number of W (the base regressor's rows at `SAMPLES` instants of
 * the period), the measure the fit reports; log det(WᵀW / N) is printed beside it. Decision:
 * the condition number, because it bounds the relative error the fit's least squares can
 * make, and because it is the number labs compare; log det rewards making the well-excited
 * parameters better still, which the fit does not need.
 *
 * Method: every candidate is made feasible before it is scored (feasible): its first
 * harmonic chosen so that it starts at rest, then each joint's coefficients scaled down until
 * its peak |q̇|, |q̈| and excursion fit the limits (checked on a grid of `CHECK` instants per
 * period and on the log's own samples), and its q0 clamped so that the excursion lies within
 * the position limits. Random multi-start (`starts` candidates), then a (1+1) evolution
 * strategy with the one-fifth success rule (Rechenberg 1973; Beyer & Schwefel 2002) from
 * the best (its step widened again when it has shrunk to nothing), deterministic from the
 * seed, within `evaluations` scorings.
 */
import { coordinateJoints } from '../model/coupling';
import { choleskyFactor, choleskySubstitute } from '../numeric/cholesky';
import { mulberry32 } from '../numeric/seeded-random';
import type { RobotModel } from '../robot/types';
import type { BaseParameters } from './base-params';
import { fixedTrajectory } from './excitation';
import { restAt0, type FourierTrajectory } from './fourier-trajectory';
import { symmetricCondition } from './linear-algebra';
import { numericRegressor } from './numeric-regressor';

export interface DesignOptions {
  /** s; default 10 */
  readonly period?: number;
  /** default 5 */
  readonly harmonics?: number;
  /** per joint (or one for all): rad/s or m/s; default 1 */
  readonly qdMax?: readonly number[] | number;
  /** rad/s² or m/s²; default 2 */
  readonly qddMax?: readonly number[] | number;
  /** scorings in all; default 1000 */
  readonly evaluations?: number;
  /** random candidates before the local search; default 24 */
  readonly starts?: number;
  readonly seed?: number;
  /** the log's sampling period: the limits are also checked at its instants */
  readonly dt?: number;
}

export interface Design {
  readonly trajectory: FourierTrajectory;
  readonly condition: number;
  readonly logDet: number;
  /** today's fixed 5-harmonic series of the same seed, scored alike */
  readonly fixed: { readonly condition: number; readonly logDet: number };
  readonly limits: {
    readonly q: readonly (readonly [number, number])[];
    readonly qd: readonly number[];
    readonly qdd: readonly number[];
  };
  readonly evaluations: number;
}

/** Instants of the period at which W is stacked. */
const SAMPLES = 120;
/** Instants per period at which the limits are checked. */
const CHECK = 1000;
/** What a candidate may use of each limit (the grid misses the peaks by a little). */
const USE = 0.98;

const perJoint = (x: readonly number[] | number | undefined, n: number, fallback: number) =>
  Array.from({ length: n }, (_, i) => (typeof x === 'number' ? x : (x?.[i] ?? fallback)));

export function designExcitation(
  model: RobotModel,
  b: BaseParameters,
  o: DesignOptions = {},
): Design {
  // coupled joints (issue 33): the independent coordinates' trajectories, within their limits
  const joints = coordinateJoints(model.links, b.idm.coupling);
  const n = joints.length;
  const period = o.period ?? 10;
  const L = o.harmonics ?? 5;
  const seed = o.seed ?? 1;
  const qdMax = perJoint(o.qdMax, n, 1);
  const qddMax = perJoint(o.qddMax, n, 2);
  const qLim: (readonly [number, number])[] = joints.map(
    (l) => l.limits ?? (l.type === 'P' ? [-0.5, 0.5] : [-Math.PI, Math.PI]),
  );
  const score = scorer(b, period, L);
  // the instants at which the limits hold: a fine grid and the log's own samples
  const instants = Array.from({ length: CHECK }, (_, k) => (k * period) / CHECK);
  if (o.dt) for (let t = 0; t < period; t += o.dt) instants.push(t);
  const table = harmonicTable(instants, period, L);

  const feasible = (f: FourierTrajectory): FourierTrajectory => {
    const g = restAt0(f);
    const scale = Array.from({ length: n }, (_, i) => {
      const { vmax, amax, lo, hi } = extremes(table, g.a[i]!, g.b[i]!);
      const [lower, upper] = qLim[i]!;
      const s = Math.min(
        1,
        (USE * qdMax[i]!) / (vmax || 1e-300),
        (USE * qddMax[i]!) / (amax || 1e-300),
        (USE * (upper - lower)) / (hi - lo || 1e-300),
      );
      return { s, lo, hi };
    });
    return {
      period,
      a: g.a.map((c, i) => c.map((x) => x * scale[i]!.s)),
      b: g.b.map((c, i) => c.map((x) => x * scale[i]!.s)),
      // the excursion [s·lo, s·hi] about q0 within the limits, with a margin
      q0: g.q0.map((q0, i) => {
        const [lower, upper] = qLim[i]!;
        const { s: k, lo, hi } = scale[i]!;
        const mid = (lower + upper) / 2;
        const half = (USE * (upper - lower)) / 2;
        return Math.min(Math.max(q0, mid - half - k * lo), mid + half - k * hi);
      }),
    };
  };

  const r = mulberry32(seed + 7919);
  const u = () => 2 * r() - 1;
  const random = (): FourierTrajectory => ({
    period,
    q0: qLim.map(([lower, upper]) => (lower + upper) / 2 + 0.5 * u() * (upper - lower) * 0.5),
    a: Array.from({ length: n }, (_, i) => Array.from({ length: L }, () => (qdMax[i]! / L) * u())),
    b: Array.from({ length: n }, (_, i) => Array.from({ length: L }, () => (qdMax[i]! / L) * u())),
  });
  const budget = o.evaluations ?? 1000;
  const starts = Math.min(o.starts ?? 24, budget);
  let used = 0;
  const evaluate = (f: FourierTrajectory) => {
    used++;
    const g = feasible(f);
    return { f: g, ...score(g) };
  };
  let best = evaluate(random());
  for (let k = 1; k < starts; k++) {
    const c = evaluate(random());
    if (c.condition < best.condition) best = c;
  }
  // (1+1)-ES on all coefficients and q0, step relative to each joint's scale
  let sigma = 0.3;
  const gauss = () => Math.sqrt(-2 * Math.log(1 - r())) * Math.cos(2 * Math.PI * r());
  while (used < budget) {
    const f = best.f;
    const step = (x: number, size: number) => x + sigma * size * gauss();
    const c = evaluate({
      period,
      q0: f.q0.map((x, i) => step(x, 0.25 * (qLim[i]![1] - qLim[i]![0]))),
      a: f.a.map((row, i) => row.map((x) => step(x, qdMax[i]! / L))),
      b: f.b.map((row, i) => row.map((x) => step(x, qdMax[i]! / L))),
    });
    if (c.condition < best.condition) {
      best = c;
      sigma = Math.min(1, sigma * 1.5);
    } else sigma *= 0.92;
    // a step too small to matter: widen it again (a restart from the best)
    if (sigma < 0.01) sigma = 0.3;
  }
  const exact = scorer(b, period, L, true);
  const fixed = exact(fixedTrajectory(n, seed));
  const chosen = exact(best.f);
  return {
    trajectory: best.f,
    condition: chosen.condition,
    logDet: chosen.logDet,
    fixed,
    limits: { q: qLim, qd: qdMax, qdd: qddMax },
    evaluations: used,
  };
}

/** sin(ω_f l t) and cos(ω_f l t) for each instant and harmonic, made once. */
interface HarmonicTable {
  readonly count: number;
  readonly L: number;
  readonly w: Float64Array;
  /** [k·L + l − 1] */
  readonly sin: Float64Array;
  readonly cos: Float64Array;
}

function harmonicTable(instants: readonly number[], period: number, L: number): HarmonicTable {
  const w0 = (2 * Math.PI) / period;
  const sin = new Float64Array(instants.length * L);
  const cos = new Float64Array(instants.length * L);
  instants.forEach((t, k) => {
    for (let l = 1; l <= L; l++) {
      sin[k * L + l - 1] = Math.sin(w0 * l * t);
      cos[k * L + l - 1] = Math.cos(w0 * l * t);
    }
  });
  const w = Float64Array.from({ length: L }, (_, l) => w0 * (l + 1));
  return { count: instants.length, L, w, sin, cos };
}

/** One joint's q − q0, q̇ and q̈ at the table's instant k (fourier-trajectory.ts's sums). */
function jointAt(T: HarmonicTable, k: number, a: readonly number[], b: readonly number[]) {
  let x = 0;
  let v = 0;
  let acc = 0;
  for (let l = 0; l < T.L; l++) {
    const [s, c, w] = [T.sin[k * T.L + l]!, T.cos[k * T.L + l]!, T.w[l]!];
    const [al, bl] = [a[l]!, b[l]!];
    x += (al * s - bl * c) / w;
    v += al * c + bl * s;
    acc += w * (bl * c - al * s);
  }
  return { x, v, acc };
}

/** Peak |q̇|, |q̈| and the range of q − q0 of one joint over the table's instants. */
function extremes(T: HarmonicTable, a: readonly number[], b: readonly number[]) {
  let vmax = 0;
  let amax = 0;
  let lo = Infinity;
  let hi = -Infinity;
  for (let k = 0; k < T.count; k++) {
    const { x, v, acc } = jointAt(T, k, a, b);
    vmax = Math.max(vmax, Math.abs(v));
    amax = Math.max(amax, Math.abs(acc));
    lo = Math.min(lo, x);
    hi = Math.max(hi, x);
  }
  return { vmax, amax, lo, hi };
}

/**
 * cond(W) and log det(WᵀW/N) of the base regressor stacked over SAMPLES instants of the
 * period: G = WᵀW accumulated row by row; its Cholesky factor gives log det, its largest
 * eigenvalue comes by power iteration and its smallest by inverse iteration on that factor
 * (Golub & Van Loan §8.2; the Rayleigh quotients converge quadratically); cond(W) = √(λmax /
 * λmin), to a few parts in 10³ (enough to compare candidates); `exact`: by Jacobi's
 * eigenvalues (linear-algebra.ts), for the numbers reported. A rank-deficient W scores Infinity.
 */
function scorer(
  b: BaseParameters,
  period: number,
  L: number,
  exact = false,
): (f: FourierTrajectory) => { condition: number; logDet: number } {
  const reg = numericRegressor(b.idm);
  const { n, P } = reg;
  const B = b.base.length;
  const columns = b.base.map((x) => x.column);
  const T = harmonicTable(
    Array.from({ length: SAMPLES }, (_, k) => (k * period) / SAMPLES),
    period,
    L,
  );
  const Y = new Float64Array(n * P);
  const row = new Float64Array(B);
  const G = new Float64Array(B * B);
  const q = new Float64Array(n);
  const qd = new Float64Array(n);
  const qdd = new Float64Array(n);
  return (f) => {
    G.fill(0);
    for (let k = 0; k < SAMPLES; k++) {
      for (let i = 0; i < n; i++) {
        const s = jointAt(T, k, f.a[i]!, f.b[i]!);
        q[i] = f.q0[i]! + s.x;
        qd[i] = s.v;
        qdd[i] = s.acc;
      }
      reg.evaluate(q, qd, qdd, Y);
      for (let i = 0; i < n; i++) {
        for (let c = 0; c < B; c++) row[c] = Y[i * P + columns[c]!]!;
        for (let a = 0; a < B; a++) {
          const x = row[a]!;
          if (x === 0) continue;
          for (let c = a; c < B; c++) G[a * B + c] = G[a * B + c]! + x * row[c]!;
        }
      }
    }
    for (let a = 0; a < B; a++) for (let c = 0; c < a; c++) G[a * B + c] = G[c * B + a]!;
    const chol = cholesky(G, B);
    if (!chol) return { condition: Infinity, logDet: -Infinity };
    let logDet = 0;
    for (let j = 0; j < B; j++) logDet += 2 * Math.log(chol[j * B + j]! / Math.sqrt(SAMPLES * n));
    if (exact) return { condition: Math.sqrt(symmetricCondition(G, B)), logDet };
    const hi = extremeEigenvalue(B, (x, y) => symmetricTimes(G, B, x, y));
    const lo = 1 / extremeEigenvalue(B, (x, y) => choleskySubstitute(chol, B, x, y));
    const condition = lo > 0 ? Math.sqrt(hi / lo) : Infinity;
    return { condition, logDet };
  };
}

/** The lower Cholesky factor of G (row-major), or undefined when G is not positive definite. */
function cholesky(G: Float64Array, B: number): Float64Array | undefined {
  const tiny = 1e-15 * Math.max(...Array.from({ length: B }, (_, j) => G[j * B + j]!));
  return choleskyFactor(G, B, tiny);
}

function symmetricTimes(G: Float64Array, B: number, x: Float64Array, y: Float64Array): void {
  for (let i = 0; i < B; i++) {
    let s = 0;
    for (let j = 0; j < B; j++) s += G[i * B + j]! * x[j]!;
    y[i] = s;
  }
}

/** The largest eigenvalue of a symmetric positive definite map, by power iteration. */
function extremeEigenvalue(B: number, times: (x: Float64Array, y: Float64Array) => void): number {
  let x = Float64Array.from({ length: B }, (_, k) => 1 + 0.1 * Math.sin(k + 1));
  let y = new Float64Array(B);
  let lambda = 0;
  for (let it = 0; it < 100; it++) {
    let norm = 0;
    for (const v of x) norm += v * v;
    norm = Math.sqrt(norm);
    for (let k = 0; k < B; k++) x[k] = x[k]! / norm;
    times(x, y);
    let rq = 0;
    for (let k = 0; k < B; k++) rq += x[k]! * y[k]!;
    const done = Math.abs(rq - lambda) <= 1e-7 * Math.abs(rq);
    lambda = rq;
    [x, y] = [y, x];
    if (done && it > 5) break;
  }
  return lambda;
}
