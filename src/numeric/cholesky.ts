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
