/**
 * The two triangular solves after a Cholesky factorization A = L Lᵀ (L lower, row-major,
 * n × n): L y = b forward, then Lᵀ x = y backward, in x. Shared by the simulation's
 * q̈ = D⁻¹(…) (compiled-dynamics.ts) and the identification's normal equations; each
 * factorizes in its own way (an error, undefined, or damping when A is not positive definite).
 * Float64Arrays only, so that the simulation's hot call stays monomorphic.
 */
export function choleskySubstitute(
  L: Float64Array,
  n: number,
  b: Float64Array,
  x: Float64Array,
): void {
  for (let i = 0; i < n; i++) {
    let s = b[i]!;
    for (let k = 0; k < i; k++) s -= L[i * n + k]! * x[k]!;
    x[i] = s / L[i * n + i]!;
  }
  for (let i = n - 1; i >= 0; i--) {
    let s = x[i]!;
    for (let k = i + 1; k < n; k++) s -= L[k * n + i]! * x[k]!;
    x[i] = s / L[i * n + i]!;
  }
}

/**
 * The lower Cholesky factor L of A (row-major, n × n, L Lᵀ = A), or undefined when a pivot is
 * not above `tiny` (A not positive definite, to that margin).
 */
export function choleskyFactor(
  A: ArrayLike<number>,
  n: number,
  tiny = 0,
): Float64Array | undefined {
  const r = choleskyOrPivot(A, n, tiny);
  return 'L' in r ? r.L : undefined;
}

/**
 * choleskyFactor, saying where it stops: the first column j whose pivot d_j = A_jj − Σ L_jk²
 * is not above `tiny`, and that pivot (numeric/newton-euler.ts names the joint).
 */
export function choleskyOrPivot(
  A: ArrayLike<number>,
  n: number,
  tiny = 0,
): { readonly L: Float64Array } | { readonly column: number; readonly pivot: number } {
  const L = new Float64Array(n * n);
  for (let j = 0; j < n; j++) {
    let d = A[j * n + j]!;
    for (let k = 0; k < j; k++) d -= L[j * n + k]! ** 2;
    if (!(d > tiny)) return { column: j, pivot: d };
    const ljj = Math.sqrt(d);
    L[j * n + j] = ljj;
    for (let i = j + 1; i < n; i++) {
      let s = A[i * n + j]!;
      for (let k = 0; k < j; k++) s -= L[i * n + k]! * L[j * n + k]!;
      L[i * n + j] = s / ljj;
    }
  }
  return { L };
}
