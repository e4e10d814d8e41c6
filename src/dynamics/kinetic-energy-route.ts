/**
 * The default route to D (= M) and G: from the kinetic and potential energy with the link
 * Jacobians in link frames (see link-jacobians.ts).
 *
 *   T = ½ Σ_i (m_i |v_ci|² + ω_iᵀ I_ci ω_i) + ½ Σ_i Ia_i q̇_i²
 *   D_jk = Σ_{i ≥ max(j,k)} m_i Vc_i[j]·Vc_i[k] + W_i[j]ᵀ I_ci W_i[k]  (+ Ia_j if j = k)
 *   G_j = ∂V/∂q_j with V = −Σ_i m_i g·p_ci, so G_j = −Σ_{i ≥ j} m_i g_i·Vc_i[j]
 *
 * With inertias given about the frame origins the same T is written with the origin
 * velocity, T_i = ½ m |v_o|² + m v_o·(ω × r) + ½ ωᵀ I_o ω, which keeps the user's
 * parameters as they are. Written in scalar form this is the same set of equations as
 * Lagrange-Euler (the 1988 paper says so too), and both routes give structurally equal
 * canonical polynomials (tested).
 */
import { dot, Poly } from '../cas/poly';
import type { LinkJacobians } from './link-jacobians';
import type { RunControl } from './progress';
import { tick } from './progress';
import type { RobotPolys } from './robot-polys';
import { cross, matVec, type Vec3 } from './vec';

export function massMatrixFromJacobians(
  robot: RobotPolys,
  J: LinkJacobians,
  control?: RunControl,
): Poly[][] {
  const n = robot.n;
  const origin = robot.model.inertiaFrame === 'origin';
  // Each entry is one sum of products, accumulated term by term.
  const left: Poly[][][] = Array.from({ length: n }, () => Array.from({ length: n }, () => []));
  const right: Poly[][][] = Array.from({ length: n }, () => Array.from({ length: n }, () => []));
  const push = (j: number, k: number, a: readonly Poly[], b: readonly Poly[]) => {
    left[j]![k]!.push(...a);
    right[j]![k]!.push(...b);
  };
  for (let i = 0; i < n; i++) {
    tick(control, 'inertia', i, n);
    const link = robot.links[i]!;
    const m = link.mass;
    const W = J.W[i]!;
    const lin = origin ? J.V[i]! : J.Vc[i]!;
    const Ii = origin ? link.inertiaOrigin : link.inertiaCom;
    const IW = W.map((w) => matVec(Ii, w));
    const mLin = lin.map((v) => v.map((x) => x.mul(m)) as unknown as Vec3);
    // origin form: m (V_j·(W_k × r) + V_k·(W_j × r)) = V_j·(W_k × m r) + V_k·(W_j × m r)
    const Wxr = origin ? W.map((w) => cross(w, link.firstMoment)) : [];
    const linJ = origin ? lin : mLin;
    for (let j = 0; j <= i; j++) {
      for (let k = j; k <= i; k++) {
        push(j, k, mLin[j]!, lin[k]!);
        push(j, k, W[j]!, IW[k]!);
        if (origin) {
          push(j, k, linJ[j]!, Wxr[k]!);
          push(j, k, linJ[k]!, Wxr[j]!);
        }
      }
    }
  }
  const M: Poly[][] = Array.from({ length: n }, () => new Array<Poly>(n));
  for (let j = 0; j < n; j++) {
    for (let k = j; k < n; k++) {
      let e = dot(left[j]![k]!, right[j]![k]!);
      if (j === k) e = e.add(robot.links[j]!.Ia);
      M[j]![k] = e;
      M[k]![j] = e;
    }
  }
  return M;
}

export function gravityFromJacobians(
  robot: RobotPolys,
  J: LinkJacobians,
  control?: RunControl,
): Poly[] {
  const n = robot.n;
  const origin = robot.model.inertiaFrame === 'origin';
  const G: Poly[] = [];
  for (let j = 0; j < n; j++) {
    tick(control, 'gravity', j, n);
    const a: Poly[] = [];
    const b: Poly[] = [];
    for (let i = j; i < n; i++) {
      const link = robot.links[i]!;
      const mg = J.g[i]!.map((x) => x.mul(link.mass).neg());
      a.push(...mg);
      if (!origin) b.push(...J.Vc[i]![j]!);
      else {
        // −m g·(V + W × r) = −m g·V − g·(W × m r): linear in the first moments
        b.push(...J.V[i]![j]!);
        a.push(...J.g[i]!.map((x) => x.neg()));
        b.push(...cross(J.W[i]![j]!, link.firstMoment));
      }
    }
    G.push(dot(a, b));
  }
  return G;
}
