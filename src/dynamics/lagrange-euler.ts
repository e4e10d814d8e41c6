/**
 * The Lagrange-Euler route of the 1988 paper (after Fu, Gonzalez & Lee, ch. 3), with
 * 0-based indices and U_ij = ∂T_0i/∂q_j (zero for j > i):
 *   D_ik  = Σ_{j ≥ max(i,k)} Tr(U_jk J_j U_jiᵀ)  (+ Ia_i if i = k)                  (2.6)
 *   H_ikm = Σ_{j ≥ max(i,k,m)} Tr(U_jkm J_j U_jiᵀ),  U_jkm = ∂U_jk/∂q_m             (2.7)
 *   G_i   = −Σ_{j ≥ i} m_j gᵀ U_ji r_j                                                (2.8)
 * with J_j the pseudo-inertia matrix (2.9) and r_j = [x y z 1]ᵀ the COM in frame j.
 * (The paper prints (2.7) with the indices of the two derivatives swapped; see
 * docs/paper-errata.md.) The last row of every U is zero, so traces run over three rows.
 */
import { dot, Poly } from '../cas/poly';
import type { RunControl } from './progress';
import { tick } from './progress';
import { pseudoInertia, type RobotPolys } from './robot-polys';
import type { Transform } from './vec';

/** The top three rows of a 4×4 matrix whose last row is zero: 3 rows × 4 columns. */
export type Rows3x4 = Poly[][];

export function asRows(T: Transform): Rows3x4 {
  return [0, 1, 2].map((r) => [T.R[r]![0]!, T.R[r]![1]!, T.R[r]![2]!, T.p[r]!]);
}

export function differentiate(U: Rows3x4, rules: ReadonlyMap<number, Poly>): Rows3x4 {
  return U.map((row) => row.map((x) => x.derivative(rules)));
}

export function isZeroRows(U: Rows3x4): boolean {
  return U.every((row) => row.every((x) => x.isZero()));
}

/** Tr(A J Bᵀ) = Σ_r Σ_a Σ_b A[r][a] J[a][b] B[r][b], via (B J) first (J symmetric). */
export function traceProduct(A: Rows3x4, BJ: Rows3x4): Poly {
  const a: Poly[] = [];
  const b: Poly[] = [];
  for (let r = 0; r < 3; r++) {
    for (let c = 0; c < 4; c++) {
      a.push(A[r]![c]!);
      b.push(BJ[r]![c]!);
    }
  }
  return dot(a, b);
}

export function timesJ(B: Rows3x4, J: Poly[][]): Rows3x4 {
  return B.map((row) =>
    [0, 1, 2, 3].map((c) => dot(row, [J[0]![c]!, J[1]![c]!, J[2]![c]!, J[3]![c]!])),
  );
}

export interface LagrangeEulerResult {
  readonly D: Poly[][];
  /** H[i][k][m], symmetric in k and m. */
  readonly H: Poly[][][];
  readonly G: Poly[];
}

export function lagrangeEuler(
  robot: RobotPolys,
  T0: readonly Transform[],
  control?: RunControl,
): LagrangeEulerResult {
  const n = robot.n;
  const rules = robot.links.map((l) => l.joint.dRules);
  const J = robot.links.map(pseudoInertia);
  // U[j][k] = ∂T_0j/∂q_k, k ≤ j
  const U: Rows3x4[][] = [];
  for (let j = 0; j < n; j++) {
    tick(control, 'jacobians', j, n);
    const Tj = asRows(T0[j]!);
    U.push(Array.from({ length: j + 1 }, (_, k) => differentiate(Tj, rules[k]!)));
  }
  // UJ[j][i] = U_ji J_j, the right factor of every trace with link j.
  const UJ = U.map((Uj, j) => Uj.map((Uji) => timesJ(Uji, J[j]!)));

  const D: Poly[][] = Array.from({ length: n }, () => new Array<Poly>(n));
  for (let i = 0; i < n; i++) {
    tick(control, 'inertia', i, n);
    for (let k = i; k < n; k++) {
      const parts: Poly[] = [];
      for (let j = Math.max(i, k); j < n; j++) parts.push(traceProduct(U[j]![k]!, UJ[j]![i]!));
      let e = Poly.sum(parts);
      if (i === k) e = e.add(robot.links[i]!.Ia);
      D[i]![k] = e;
      D[k]![i] = e;
    }
  }

  const H: Poly[][][] = Array.from({ length: n }, () =>
    Array.from({ length: n }, () => new Array<Poly>(n)),
  );
  for (let j = 0; j < n; j++) {
    tick(control, 'christoffel', j, n);
    for (let k = 0; k <= j; k++) {
      for (let m = k; m <= j; m++) {
        const Ujkm = differentiate(U[j]![k]!, rules[m]!);
        if (isZeroRows(Ujkm)) continue;
        for (let i = 0; i <= j; i++) {
          const t = traceProduct(Ujkm, UJ[j]![i]!);
          const old = H[i]![k]![m];
          H[i]![k]![m] = old ? old.add(t) : t;
        }
      }
    }
  }
  for (let i = 0; i < n; i++) {
    for (let k = 0; k < n; k++) {
      for (let m = k; m < n; m++) {
        const v = H[i]![k]![m] ?? Poly.ZERO;
        H[i]![k]![m] = v;
        H[i]![m]![k] = v;
      }
    }
  }

  const G: Poly[] = [];
  for (let i = 0; i < n; i++) {
    tick(control, 'gravity', i, n);
    const parts: Poly[] = [];
    for (let j = i; j < n; j++) {
      const link = robot.links[j]!;
      // m_j g·(U_ji r_j) with m_j r_j = the first moments: −g·U_ji [m r; m]
      const mr = [...link.firstMoment, link.mass];
      const Ur = U[j]![i]!.map((row) => dot(row, mr));
      parts.push(dot(robot.gravity, Ur).neg());
    }
    G.push(Poly.sum(parts));
  }
  return { D, H, G };
}
