/**
 * The constrained equations' solve, shared by the closed loops (closed-chain-dynamics.ts) and
 * the contacts (contact-dynamics.ts): the tree's M q̈ + h = τ + Jᵀ λ with the rows J q̈ = a
 * (a = −γ − 2α J q̇ − β² Φ: the rows' drift and Baumgarte's terms),
 *
 *   [M Jᵀ; J 0] [q̈; −λ] = [τ − h; a]
 *   by M's Cholesky factor and the Schur complement: (J M⁻¹ Jᵀ) λ = a − J M⁻¹ (τ − h),
 *   q̈ = M⁻¹ (τ − h + Jᵀ λ)
 *
 * (Featherstone 2008 §8.3; Pinocchio's constraintDynamics with exact settings). Where M or
 * J M⁻¹ Jᵀ is not positive definite it says which.
 */
import { choleskyFactor, choleskySubstitute } from './cholesky';

export type ConstrainedSolve =
  { readonly qdd: number[]; readonly lambda: number[] } | { readonly singular: 'M' | 'rows' };

export function constrainedSolve(
  M: readonly (readonly number[])[],
  h: ArrayLike<number>,
  tau: ArrayLike<number>,
  J: readonly (readonly number[])[],
  a: readonly number[],
): ConstrainedSolve {
  const n = M.length;
  const L = choleskyFactor(M.flat(), n);
  if (!L) return { singular: 'M' };
  const solveM = (b: ArrayLike<number>) => {
    const x = new Float64Array(n);
    choleskySubstitute(L, n, Float64Array.from(b), x);
    return Array.from(x);
  };
  const free = solveM(Array.from({ length: n }, (_, i) => tau[i]! - h[i]!));
  const Y = J.map((row) => solveM(row)); // (M⁻¹ Jᵀ)'s columns
  const r = J.length;
  const S = new Float64Array(r * r);
  const rhs = J.map((row, i) => {
    for (let k = 0; k < r; k++) S[i * r + k] = dot(row, Y[k]!);
    return a[i]! - dot(row, free);
  });
  const LS = choleskyFactor(S, r);
  if (!LS) return { singular: 'rows' };
  const lambda = new Float64Array(r);
  choleskySubstitute(LS, r, Float64Array.from(rhs), lambda);
  const qdd = free.map((x, i) => x + Y.reduce((s, y, k) => s + y[i]! * lambda[k]!, 0));
  return { qdd, lambda: Array.from(lambda) };
}

export function dot(a: readonly number[], b: ArrayLike<number>): number {
  let s = 0;
  for (let i = 0; i < a.length; i++) s += a[i]! * b[i]!;
  return s;
}
