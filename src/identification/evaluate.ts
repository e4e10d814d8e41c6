/**
 * Y_b at numeric states: the closed-form base regressor compiled (numeric/compile.ts) and
 * evaluated row by row; and the numerical rank of Y_b stacked over random states, the
 * independent check that the base parameters are as few as they can be.
 */
import { coordinateJoints } from '../model/coupling';
import { fillDerivedValues, findVar, variableCount } from '../cas/variables';
import { compilePolys } from '../numeric/compile';
import { jointOffsets, setJointValues, type JointState } from '../numeric/state-values';
import type { BaseParameters } from './base-params';
import type { IdentificationModel } from './standard-params';
import { numericRegressor } from './numeric-regressor';
import { householderQR, matrix, normalizeColumns, rankOf, type Matrix } from './linear-algebra';
import { mulberry32 } from '../numeric/seeded-random';

export interface RegressorEvaluator {
  readonly n: number;
  readonly B: number;
  /** the value vector (variable index ↦ value) the evaluations use */
  readonly values: Float64Array;
  /** Y_b(q, q̇, q̈), n × B row-major, into `out` */
  evaluate(state: Required<JointState>, out: Float64Array): void;
}

/**
 * `geometry`: numbers for the symbols the geometry and gravity use (default: the robot's
 * values). Throws RangeError naming a symbol without one.
 */
export function regressorEvaluator(
  b: BaseParameters,
  geometry: Readonly<Record<string, number>> = b.idm.model.values,
  /** values that replace derived ones (a constant angle's sine and cosine), by variable index */
  overrides: ReadonlyMap<number, number> = new Map(),
): RegressorEvaluator {
  const d = b.derivation;
  if (!d) return numericEvaluator(b);
  const n = d.n;
  const B = b.base.length;
  const fn = compilePolys([b.Yb.flat()]).fns[0]!;
  const values = new Float64Array(variableCount()).fill(NaN);
  for (const s of d.robot.model.symbols) {
    const x = geometry[s];
    if (x === undefined) throw new RangeError(`no number for symbol "${s}"`);
    values[findVar(s)!.index] = x;
  }
  fillDerivedValues(values);
  for (const [k, x] of overrides) values[k] = x;
  const offsets = jointOffsets(d.joints, values);
  return {
    n,
    B,
    values,
    evaluate(state, out) {
      setJointValues(values, d.joints, state, offsets);
      fn(values, out);
    },
  };
}

/** Y_b on the numeric route: the numeric Newton-Euler regressor's base columns. */
function numericEvaluator(b: BaseParameters): RegressorEvaluator {
  const reg = numericRegressor(b.idm);
  const { n, P } = reg;
  const B = b.base.length;
  const columns = b.base.map((x) => x.column);
  const Y = new Float64Array(n * P);
  return {
    n,
    B,
    values: new Float64Array(0),
    evaluate(state, out) {
      reg.evaluate(state.q, state.qd, state.qdd, Y);
      for (let i = 0; i < n; i++)
        for (let k = 0; k < B; k++) out[i * B + k] = Y[i * P + columns[k]!]!;
    },
  };
}

/** A state drawn uniformly: q in ±π (±0.5 m prismatic), q̇ and q̈ in ±1. */
export function randomState(r: () => number, idm: IdentificationModel): Required<JointState> {
  // a coupled robot's independent coordinates (a coupling matrix's y as angles)
  const joints = coordinateJoints(idm.robot.model.links, idm.coupling);
  const u = () => 2 * r() - 1;
  return {
    q: joints.map((j) => (j.type === 'R' ? Math.PI * u() : 0.5 * u())),
    qd: joints.map(u),
    qdd: joints.map(u),
  };
}

/**
 * The rank of Y_b stacked over random states (columns scaled to unit norm; geometry
 * symbols without a number drawn at random too): equal to the number of base parameters
 * when none is redundant.
 */
export function numericalRank(b: BaseParameters, seed = 1): number {
  const r = mulberry32(seed);
  const geometry: Record<string, number> = {};
  for (const s of b.idm.robot.model.symbols) geometry[s] = b.idm.model.values[s] ?? 0.2 + r();
  const B = b.base.length;
  if (B === 0) return 0;
  const { A } = stackedColumns(b, { geometry }, r);
  return rankOf(householderQR(A, true), B);
}

/**
 * Y_b at random states (enough rows for its columns three times over) at the geometry `at`,
 * columns scaled to unit norm (normalizeColumns), with the scales and the value vector.
 */
export function stackedColumns(
  b: BaseParameters,
  at: { geometry: Readonly<Record<string, number>>; overrides?: ReadonlyMap<number, number> },
  rng: () => number,
): { A: Matrix; scale: Float64Array; values: Float64Array } {
  const ev = regressorEvaluator(b, { ...b.idm.model.values, ...at.geometry }, at.overrides);
  const { n, B } = ev;
  const states = Math.ceil((3 * B) / n) + 10;
  const A = matrix(states * n, B);
  const row = new Float64Array(n * B);
  for (let s = 0; s < states; s++) {
    ev.evaluate(randomState(rng, b.idm), row);
    A.data.set(row, s * n * B);
  }
  return { A, scale: normalizeColumns(A), values: ev.values };
}
