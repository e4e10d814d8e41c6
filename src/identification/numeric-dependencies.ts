/**
 * The dependencies that neither the grouping rules nor the exact search of
 * dependencies.ts removed, found and applied numerically (Gautier 1991, "Numerical
 * calculation of the base inertial parameters of robots", J. Robotic Systems 8(4)):
 *
 *   W = [Y(x_1); …; Y(x_S)] restricted to the base candidates' columns, at S random states
 *   by the numeric Newton-Euler regressor (no closed form, no term budget), columns scaled
 *   to unit norm; QR of W with the columns in order (Gram-Schmidt, orthogonalized twice),
 *   so that a column that is a combination of earlier ones leaves in their favour:
 *   W_d = W_I K_d, and β_i += K_id β_d for each independent i.
 *
 * A column is dependent when its part orthogonal to the earlier ones is below RANK_TOL of
 * its norm (the tolerance of rankOf). Each base parameter is then its standard parameter
 * (or grouped combination) plus numeric multiples of the dependent ones, and Y_b (the
 * independent columns) has full column rank: the count equals the numerical rank.
 */
import { Rational, type Coef } from '../cas/rational';
import { Real } from '../cas/real';
import { mulberry32 } from '../numeric/seeded-random';
import { RobotConfigError } from '../robot/types';
import type { BaseParam, BaseParameters } from './base-params';
import { randomState } from './evaluate';
import { numericRegressor } from './numeric-regressor';
import type { IdentificationModel } from './standard-params';

/** The relative size below which a column's new direction is round-off. */
export const RANK_TOL = 1e-8;

export interface StackedRegressor {
  /** S·n × C, row-major, columns scaled to unit norm */
  readonly W: Float64Array;
  readonly rows: number;
  readonly cols: number;
  /** each column's norm before scaling (0: the column is zero) */
  readonly norms: Float64Array;
}

/** The numeric regressor's `columns`, stacked over enough random states (3× the columns). */
export function stackedRegressor(
  idm: IdentificationModel,
  columns: readonly number[],
  seed = 11,
): StackedRegressor {
  const reg = numericRegressor(idm);
  const { n, P } = reg;
  const C = columns.length;
  const states = Math.ceil((3 * Math.max(C, 1)) / n) + 10;
  const rows = states * n;
  const W = new Float64Array(rows * C);
  const Y = new Float64Array(n * P);
  const r = mulberry32(seed);
  for (let s = 0; s < states; s++) {
    const x = randomState(r, idm);
    reg.evaluate(x.q, x.qd, x.qdd, Y);
    for (let i = 0; i < n; i++)
      for (let c = 0; c < C; c++) W[(s * n + i) * C + c] = Y[i * P + columns[c]!]!;
  }
  const norms = new Float64Array(C);
  for (let c = 0; c < C; c++) {
    let ss = 0;
    for (let i = 0; i < rows; i++) ss += W[i * C + c]! ** 2;
    norms[c] = Math.sqrt(ss);
    const f = norms[c]! > 0 ? 1 / norms[c]! : 0;
    for (let i = 0; i < rows; i++) W[i * C + c] = W[i * C + c]! * f;
  }
  return { W, rows, cols: C, norms };
}

/** Columns `columns` of a stacked regressor (its columns are unit already: a copy). */
export function restrictColumns(S: StackedRegressor, columns: readonly number[]): StackedRegressor {
  const C = columns.length;
  const W = new Float64Array(S.rows * C);
  for (let i = 0; i < S.rows; i++)
    for (let c = 0; c < C; c++) W[i * C + c] = S.W[i * S.cols + columns[c]!]!;
  return { W, rows: S.rows, cols: C, norms: Float64Array.from(columns, (k) => S.norms[k]!) };
}

export interface ColumnSelection {
  /** the independent columns, in order */
  readonly independent: readonly number[];
  /** each dependent column with its coefficients over `independent` (unscaled: W_d = Σ K_i W_i) */
  readonly dependent: readonly { readonly column: number; readonly K: Float64Array }[];
}

/**
 * Columns in order: each is independent when its part orthogonal to the independent ones
 * before it exceeds RANK_TOL (of its unit norm); else it is their combination. Zero
 * columns (norm below RANK_TOL of the largest) are dependent with K = 0.
 */
export function selectColumns(S: StackedRegressor): ColumnSelection {
  const { W, rows, cols, norms } = S;
  const largest = Math.max(0, ...norms);
  const Q: Float64Array[] = []; // orthonormal basis of the independent columns
  const R: Float64Array[] = []; // R[k][j]: column independent[k] = Σ_j≤k Q_j R[k][j]
  const independent: number[] = [];
  const dependent: { column: number; K: Float64Array }[] = [];
  const v = new Float64Array(rows);
  for (let c = 0; c < cols; c++) {
    for (let i = 0; i < rows; i++) v[i] = W[i * cols + c]!;
    const coef = new Float64Array(Q.length);
    for (let pass = 0; pass < 2; pass++)
      Q.forEach((q, k) => {
        let d = 0;
        for (let i = 0; i < rows; i++) d += q[i]! * v[i]!;
        coef[k] = coef[k]! + d;
        for (let i = 0; i < rows; i++) v[i] = v[i]! - d * q[i]!;
      });
    let rest = 0;
    for (let i = 0; i < rows; i++) rest += v[i]! ** 2;
    rest = Math.sqrt(rest);
    if (norms[c]! <= RANK_TOL * largest) {
      dependent.push({ column: c, K: new Float64Array(independent.length) });
      continue;
    }
    if (rest > RANK_TOL) {
      const q = new Float64Array(rows);
      for (let i = 0; i < rows; i++) q[i] = v[i]! / rest;
      Q.push(q);
      const row = new Float64Array(Q.length);
      row.set(coef);
      row[Q.length - 1] = rest;
      R.push(row);
      independent.push(c);
      continue;
    }
    // W_c = Σ_k Q_k coef_k = Σ_i W_i x_i with R x = coef (R upper triangular as Rᵀ here)
    const m = independent.length;
    const x = new Float64Array(m);
    for (let i = m - 1; i >= 0; i--) {
      // column independent[j] = Σ_k≤j Q_k R[j][k]: solve Σ_j R[j][k] x_j = coef_k, k from the top
      let s = coef[i]!;
      for (let j = i + 1; j < m; j++) s -= R[j]![i]! * x[j]!;
      x[i] = s / R[i]![i]!;
    }
    // unscale: W_c/‖·‖_c = Σ x_i W_i/‖·‖_i
    const K = new Float64Array(m);
    for (let i = 0; i < m; i++) K[i] = (x[i]! * norms[c]!) / norms[independent[i]!]!;
    dependent.push({ column: c, K });
  }
  return { independent, dependent };
}

/**
 * A numeric coefficient as the CAS keeps it: a small fraction (1, −1, 1/2) when it is one
 * to round-off, else a measured number.
 */
function coefficient(c: number): Coef {
  for (let d = 1; d <= 12; d++) {
    const k = Math.round(c * d);
    if (Math.abs(c - k / d) <= 1e-10 * Math.max(1, Math.abs(c))) return Rational.of(k, d);
  }
  return Real.of(c);
}

/**
 * The base candidates reduced to full column rank, numerically (module comment). `all`:
 * the standard parameters' regressor already stacked (every column), if the caller has it.
 */
export function reduceNumerically(b: BaseParameters, all?: StackedRegressor): BaseParameters {
  if (b.base.length === 0) return b;
  const columns = b.base.map((x) => x.column);
  let S: StackedRegressor;
  try {
    S = all ? restrictColumns(all, columns) : stackedRegressor(b.idm, columns);
  } catch (e) {
    if (e instanceof RobotConfigError)
      return {
        ...b,
        notes: [
          ...b.notes,
          'the geometry has symbols without numbers: dependencies left by the exact rules were not searched numerically',
        ],
      };
    throw e;
  }
  const { independent, dependent } = selectColumns(S);
  if (dependent.length === 0) return b;
  const expressions = independent.map((k) => b.base[k]!.expression);
  const changed = new Set<number>();
  for (const { column, K } of dependent)
    K.forEach((c, i) => {
      if (Math.abs(c) <= 1e-12) return;
      expressions[i] = expressions[i]!.add(b.base[column]!.expression.scale(coefficient(c)));
      changed.add(i);
    });
  const base: BaseParam[] = independent.map((k, i) => {
    const x = b.base[k]!;
    const name = changed.has(i) && !x.name.endsWith('R') ? `${x.name}R` : x.name;
    return { name, expression: expressions[i]!, column: x.column };
  });
  const gone = dependent.map((d) => b.base[d.column]!.name);
  return {
    ...b,
    base,
    Yb: b.Yb.map((row) => independent.map((k) => row[k]!)),
    notes: [
      ...b.notes,
      `${gone.length} more dependent ${gone.length === 1 ? 'column' : 'columns'} found numerically ` +
        `(QR of the Newton-Euler regressor over ${S.rows / (b.idm.coupling?.m ?? b.idm.robot.model.links.length)} random states) and regrouped ` +
        `into the others with numeric coefficients: ${gone.join(', ')}`,
    ],
  };
}
