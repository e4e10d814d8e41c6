/** The eigenvalues of a symmetric matrix: identification's conditioning, the frames' Λ. */

function diagNorm(A: Float64Array, n: number): number {
  let s = 0;
  for (let k = 0; k < n; k++) s += A[k * n + k]! ** 2;
  return s;
}

/** The eigenvalues of a symmetric matrix (row-major) by cyclic Jacobi rotations, ascending. */
export function symmetricEigenvalues(S: ArrayLike<number>, n: number): number[] {
  return symmetricEigen(S, n).values.sort((a, b) => a - b);
}

/**
 * Eigenvalues and eigenvectors of a symmetric matrix (row-major) by cyclic Jacobi rotations
 * (Golub & Van Loan §8.5): S = V diag(values) Vᵀ, eigenvector k in vectors[k n … k n + n − 1]
 * (unsorted).
 */
export function symmetricEigen(
  S: ArrayLike<number>,
  n: number,
): { values: number[]; vectors: Float64Array } {
  const A = Float64Array.from(S);
  const V = new Float64Array(n * n);
  for (let k = 0; k < n; k++) V[k * n + k] = 1;
  for (let sweep = 0; sweep < 60; sweep++) {
    let off = 0;
    for (let p = 0; p < n; p++) for (let q = p + 1; q < n; q++) off += A[p * n + q]! ** 2;
    if (off < 1e-30 * (1 + diagNorm(A, n))) break;
    for (let p = 0; p < n; p++)
      for (let q = p + 1; q < n; q++) {
        const apq = A[p * n + q]!;
        if (apq === 0) continue;
        const theta = (A[q * n + q]! - A[p * n + p]!) / (2 * apq);
        const t = Math.sign(theta || 1) / (Math.abs(theta) + Math.sqrt(theta * theta + 1));
        const c = 1 / Math.sqrt(t * t + 1);
        const s = t * c;
        for (let k = 0; k < n; k++) {
          const akp = A[k * n + p]!;
          const akq = A[k * n + q]!;
          A[k * n + p] = c * akp - s * akq;
          A[k * n + q] = s * akp + c * akq;
        }
        for (let k = 0; k < n; k++) {
          const apk = A[p * n + k]!;
          const aqk = A[q * n + k]!;
          A[p * n + k] = c * apk - s * aqk;
          A[q * n + k] = s * apk + c * aqk;
        }
        for (let k = 0; k < n; k++) {
          const vkp = V[k * n + p]!;
          const vkq = V[k * n + q]!;
          V[k * n + p] = c * vkp - s * vkq;
          V[k * n + q] = s * vkp + c * vkq;
        }
      }
  }
  const vectors = new Float64Array(n * n);
  for (let k = 0; k < n; k++) for (let i = 0; i < n; i++) vectors[k * n + i] = V[i * n + k]!;
  return { values: Array.from({ length: n }, (_, k) => A[k * n + k]!), vectors };
}

/** symmetricEigen of a 3 × 3. */
export const symmetricEigen3 = (S: ArrayLike<number>) => symmetricEigen(S, 3);
