/**
 * Christoffel symbols of the first kind and the Coriolis/centrifugal matrix:
 *   c_ijk = ½ (∂D_ij/∂q_k + ∂D_ik/∂q_j − ∂D_jk/∂q_i)        (Spong, Hutchinson & Vidyasagar 7.3)
 *   C_ij  = Σ_k c_ijk q̇_k,   so that Ḋ − 2C is skew-symmetric,
 *   (C q̇)_i = Σ_j Σ_k c_ijk q̇_j q̇_k  (the 1988 paper's Σ Σ H_ijk Q̇_j Q̇_k).
 * Indices are 0-based here; c[i][j][k] is symmetric in j and k.
 */
import { Rational } from '../cas/rational';
import { dot, linearCombination, Poly } from '../cas/poly';
import type { JointSymbols } from './joint';
import type { RunControl } from './progress';
import { tick } from './progress';

const HALF = Rational.HALF;
const ONE = Rational.ONE;
const MINUS_ONE = Rational.MINUS_ONE;

/**
 * dD[k][i][j] = ∂D_ij/∂q_k (symmetric in i, j; the same Poly object at [i][j] and [j][i]).
 * D_ij does not depend on q_k for k ≤ min(i, j): joint k moves every link from k on
 * rigidly, and with them the motions of joints i and j and every inertia D_ij pairs them
 * through, so no inner product changes (on a tree, whose links come after their parents,
 * such a joint k is an ancestor of both or on another branch, moving none of them). Those
 * derivatives are zero without being taken.
 */
export function massMatrixDerivatives(
  D: readonly (readonly Poly[])[],
  joints: readonly JointSymbols[],
  control?: RunControl,
): Poly[][][] {
  const n = D.length;
  const dD: Poly[][][] = [];
  for (let k = 0; k < n; k++) {
    tick(control, 'christoffel', k, 2 * n);
    const rows: Poly[][] = Array.from({ length: n }, () => new Array<Poly>(n));
    for (let i = 0; i < n; i++) {
      for (let j = i; j < n; j++) {
        const d = k <= i ? Poly.ZERO : D[i]![j]!.derivative(joints[k]!.dRules);
        rows[i]![j] = d;
        rows[j]![i] = d;
      }
    }
    dD.push(rows);
  }
  return dD;
}

/** From dD[k][i][j] = ∂D_ij/∂q_k (massMatrixDerivatives). */
export function christoffelSymbols(
  dD: readonly (readonly (readonly Poly[])[])[],
  control?: RunControl,
): Poly[][][] {
  const n = dD.length;
  const c: Poly[][][] = [];
  for (let i = 0; i < n; i++) {
    tick(control, 'christoffel', n + i, 2 * n);
    const ci: Poly[][] = Array.from({ length: n }, () => new Array<Poly>(n));
    for (let j = 0; j < n; j++) {
      for (let k = j; k < n; k++) {
        // 2 c_ijk first, then halved: one division per term instead of three (exact: the
        // same rationals; a measured number's halving is exact in floating point too)
        const v = linearCombination([
          [ONE, dD[k]![i]![j]!],
          [ONE, dD[j]![i]![k]!],
          [MINUS_ONE, dD[i]![j]![k]!],
        ]).scale(HALF);
        ci[j]![k] = v;
        ci[k]![j] = v;
      }
    }
    c.push(ci);
  }
  return c;
}

export function coriolisMatrix(
  c: readonly (readonly (readonly Poly[])[])[],
  joints: readonly JointSymbols[],
): Poly[][] {
  const qd = joints.map((j) => j.qd);
  return c.map((ci) => ci.map((cij) => dot(cij, qd)));
}

/** (C q̇)_i */
export function coriolisVector(
  C: readonly (readonly Poly[])[],
  joints: readonly JointSymbols[],
): Poly[] {
  const qd = joints.map((j) => j.qd);
  return C.map((row) => dot(row, qd));
}

/** τ_i = Σ_k D_ik q̈_k + (C q̇)_i + G_i  (the 1988 paper's F_i, (2.5)) */
export function jointTorques(
  D: readonly (readonly Poly[])[],
  Cqd: readonly Poly[],
  G: readonly Poly[],
  joints: readonly JointSymbols[],
): Poly[] {
  const qdd = joints.map((j) => j.qdd);
  return D.map((row, i) => dot(row, qdd).add(Cqd[i]!).add(G[i]!));
}
