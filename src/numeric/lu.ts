/**
 * Dense LU with partial pivoting, P A = L U (Golub & Van Loan 2013, alg. 3.4.1), for the
 * square systems of a closed chain (the passive joints' block J_p of the loop Jacobian is not
 * symmetric). In place on a row-major copy; a pivot below `tiny` times the largest entry of
 * its column makes the matrix singular (null).
 */
export interface LU {
  readonly n: number;
  /** L (unit lower, below the diagonal) and U, row-major */
  readonly lu: Float64Array;
  readonly perm: Int32Array;
}

export function luFactor(A: ArrayLike<number>, n: number, tiny = 1e-12): LU | null {
  const lu = Float64Array.from(A);
  const perm = Int32Array.from({ length: n }, (_, i) => i);
  let largest = 0;
  for (let i = 0; i < n * n; i++) largest = Math.max(largest, Math.abs(lu[i]!));
  if (!(largest > 0)) return n === 0 ? { n, lu, perm } : null;
  for (let k = 0; k < n; k++) {
    let p = k;
    for (let i = k + 1; i < n; i++) if (Math.abs(lu[i * n + k]!) > Math.abs(lu[p * n + k]!)) p = i;
    if (!(Math.abs(lu[p * n + k]!) > tiny * largest)) return null;
    if (p !== k) {
      for (let j = 0; j < n; j++) {
        const t = lu[k * n + j]!;
        lu[k * n + j] = lu[p * n + j]!;
        lu[p * n + j] = t;
      }
      const t = perm[k]!;
      perm[k] = perm[p]!;
      perm[p] = t;
    }
    const pivot = lu[k * n + k]!;
    for (let i = k + 1; i < n; i++) {
      const f = (lu[i * n + k]! /= pivot);
      if (f !== 0) for (let j = k + 1; j < n; j++) lu[i * n + j]! -= f * lu[k * n + j]!;
    }
  }
  return { n, lu, perm };
}

/** x = A⁻¹ b. */
export function luSolve(f: LU, b: ArrayLike<number>): number[] {
  const { n, lu, perm } = f;
  const x = Array.from({ length: n }, (_, i) => b[perm[i]!]!);
  for (let i = 0; i < n; i++) for (let j = 0; j < i; j++) x[i]! -= lu[i * n + j]! * x[j]!;
  for (let i = n - 1; i >= 0; i--) {
    for (let j = i + 1; j < n; j++) x[i]! -= lu[i * n + j]! * x[j]!;
    x[i] = x[i]! / lu[i * n + i]!;
  }
  return x;
}

/** x = A⁻ᵀ b (Aᵀ x = b: Uᵀ y = b, Lᵀ z = y, x = Pᵀ z). */
export function luSolveTransposed(f: LU, b: ArrayLike<number>): number[] {
  const { n, lu, perm } = f;
  const y = Array.from(b);
  for (let i = 0; i < n; i++) {
    for (let j = 0; j < i; j++) y[i]! -= lu[j * n + i]! * y[j]!;
    y[i] = y[i]! / lu[i * n + i]!;
  }
  for (let i = n - 1; i >= 0; i--) for (let j = i + 1; j < n; j++) y[i]! -= lu[j * n + i]! * y[j]!;
  const x = new Array<number>(n);
  for (let i = 0; i < n; i++) x[perm[i]!] = y[i]!;
  return x;
}

/**
 * Which of the rows of A (m × k, as arrays) are independent, taken in order: Gram-Schmidt
 * (twice, for orthogonality in floating point), a row whose part outside the span of the
 * earlier independent rows is at most `tol` times its own length (or, for a row shorter than a
 * thousandth of the longest, times that thousandth: CAD noise) being dependent.
 */
export function independentRows(rows: readonly (readonly number[])[], tol = 1e-8): boolean[] {
  const longest = Math.max(0, ...rows.map(norm));
  const basis: number[][] = [];
  return rows.map((row) => {
    const r = [...row];
    for (let pass = 0; pass < 2; pass++)
      for (const b of basis) {
        const d = dot(r, b);
        for (let j = 0; j < r.length; j++) r[j]! -= d * b[j]!;
      }
    const left = norm(r);
    if (!(left > tol * Math.max(norm(row), longest * 1e-3)) || !(left > 1e-300)) return false;
    basis.push(r.map((x) => x / left));
    return true;
  });
}

const dot = (a: readonly number[], b: readonly number[]) => a.reduce((s, x, i) => s + x * b[i]!, 0);
const norm = (a: readonly number[]) => Math.sqrt(dot(a, a));
