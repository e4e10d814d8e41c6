/**
 * Dense least squares for identification: Householder QR with optional column pivoting
 * (Golub & Van Loan, Matrix Computations, 4th ed., §5.2 and §5.4.1), on row-major
 * Float64Arrays. Small and self-contained: B ≤ a few hundred columns, rows in the tens of
 * thousands.
 */

import { symmetricEigenvalues } from '../numeric/symmetric-eigenvalues';

export { symmetricEigenvalues };

export interface Matrix {
  readonly rows: number;
  readonly cols: number;
  /** row-major */
  readonly data: Float64Array;
}

export function matrix(rows: number, cols: number): Matrix {
  return { rows, cols, data: new Float64Array(rows * cols) };
}

export interface QR {
  /** R, cols × cols upper triangular (row-major), of A P */
  readonly R: Float64Array;
  /** the column order: A P's column k is A's column perm[k] */
  readonly perm: Int32Array;
  /** Qᵀ b for the right-hand side given, if any */
  readonly qtb?: Float64Array;
}

/**
 * A P = Q R by Householder reflections; with `pivot`, the column of largest remaining norm
 * comes next (rank-revealing). A is overwritten. `b` (length rows) is transformed to Qᵀ b.
 */
export function householderQR(A: Matrix, pivot: boolean, b?: Float64Array): QR {
  const { rows: m, cols: n, data: a } = A;
  const perm = Int32Array.from({ length: n }, (_, k) => k);
  const norms = new Float64Array(n);
  for (let j = 0; j < n; j++) {
    let s = 0;
    for (let i = 0; i < m; i++) s += a[i * n + j]! ** 2;
    norms[j] = s;
  }
  const steps = Math.min(m, n);
  const v = new Float64Array(m);
  for (let k = 0; k < steps; k++) {
    if (pivot) {
      let best = k;
      for (let j = k + 1; j < n; j++) if (norms[j]! > norms[best]!) best = j;
      if (best !== k) {
        for (let i = 0; i < m; i++) {
          const t = a[i * n + k]!;
          a[i * n + k] = a[i * n + best]!;
          a[i * n + best] = t;
        }
        [norms[k], norms[best]] = [norms[best]!, norms[k]!];
        [perm[k], perm[best]] = [perm[best]!, perm[k]!];
      }
    }
    let alpha = 0;
    for (let i = k; i < m; i++) alpha += a[i * n + k]! ** 2;
    alpha = Math.sqrt(alpha);
    if (alpha === 0) continue;
    const x0 = a[k * n + k]!;
    const sign = x0 >= 0 ? 1 : -1;
    // v = x + sign·|x| e1, H = I − 2 v vᵀ / vᵀv
    for (let i = k; i < m; i++) v[i] = a[i * n + k]!;
    v[k] = x0 + sign * alpha;
    let vv = 0;
    for (let i = k; i < m; i++) vv += v[i]! ** 2;
    for (let j = k; j < n; j++) {
      let s = 0;
      for (let i = k; i < m; i++) s += v[i]! * a[i * n + j]!;
      const f = (2 * s) / vv;
      for (let i = k; i < m; i++) a[i * n + j] = a[i * n + j]! - f * v[i]!;
    }
    if (b) {
      let s = 0;
      for (let i = k; i < m; i++) s += v[i]! * b[i]!;
      const f = (2 * s) / vv;
      for (let i = k; i < m; i++) b[i] = b[i]! - f * v[i]!;
    }
    // the remaining columns' norms below row k (recomputed: robust, and cheap enough here)
    if (pivot)
      for (let j = k + 1; j < n; j++) {
        let s = 0;
        for (let i = k + 1; i < m; i++) s += a[i * n + j]! ** 2;
        norms[j] = s;
      }
  }
  const R = new Float64Array(n * n);
  for (let i = 0; i < Math.min(m, n); i++) for (let j = i; j < n; j++) R[i * n + j] = a[i * n + j]!;
  return { R, perm, ...(b ? { qtb: b } : {}) };
}

/**
 * Scales A's columns to unit norm in place and returns each column's norm (1 for a zero
 * column). A column whose norm is at most `zeroBelow` times the largest is set to zero: the
 * round-off of a quantity that is exactly zero must not be scaled up into a direction.
 */
export function normalizeColumns(A: Matrix, zeroBelow = 0): Float64Array {
  const { rows, cols, data } = A;
  const norms = new Float64Array(cols);
  for (let c = 0; c < cols; c++) {
    let s = 0;
    for (let i = 0; i < rows; i++) s += data[i * cols + c]! ** 2;
    norms[c] = Math.sqrt(s);
  }
  const largest = Math.max(0, ...norms);
  const scale = new Float64Array(cols);
  for (let c = 0; c < cols; c++) {
    const zero = norms[c]! <= zeroBelow * largest;
    scale[c] = zero || norms[c] === 0 ? 1 : norms[c]!;
    const f = zero ? 0 : 1 / scale[c]!;
    for (let i = 0; i < rows; i++) data[i * cols + c] = data[i * cols + c]! * f;
  }
  return scale;
}

/** The numerical rank of R: diagonal entries above tol·|R_00|. */
export function rankOf(qr: QR, n: number, tol = 1e-8): number {
  const r0 = Math.abs(qr.R[0]!);
  let r = 0;
  for (let k = 0; k < n; k++) if (Math.abs(qr.R[k * n + k]!) > tol * r0) r++;
  return r;
}

/** x with R x = y, R upper triangular n × n (row-major). */
export function backSubstitute(R: Float64Array, n: number, y: ArrayLike<number>): Float64Array {
  const x = new Float64Array(n);
  for (let i = n - 1; i >= 0; i--) {
    let s = y[i]!;
    for (let j = i + 1; j < n; j++) s -= R[i * n + j]! * x[j]!;
    x[i] = s / R[i * n + i]!;
  }
  return x;
}

/** λ_max/λ_min of a symmetric positive-definite matrix (cyclic Jacobi). */
export function symmetricCondition(S: Float64Array, n: number): number {
  const e = symmetricEigenvalues(S, n).map(Math.abs);
  return Math.max(...e) / Math.min(...e);
}
