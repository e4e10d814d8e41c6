/**
 * The default route to D (= M) and G: from the kinetic and potential energy with the link
 * Jacobians in link frames (see link-jacobians.ts).
 *
 *   T = ½ Σ_i (m_i |v_ci|² + ω_iᵀ I_ci ω_i) + ½ Σ_i Ia_i q̇_i²
 *   D_jk = Σ_{i ≥ max(j,k)} m_i Vc_i[j]·Vc_i[k] + W_i[j]ᵀ I_ci W_i[k]  (+ Ia_j if j = k)
 *   G_j = ∂V/∂q_j with V = −Σ_i m_i g·p_ci, from the subchains' first moments (below)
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
import { cross, EZ, matTVec, matVec, vadd, type Vec3 } from './vec';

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

/**
 * G from the first moments of the subchains (Khalil & Dombre's gravity by composite
 * links): with u_i the first moment of links i…n about O_i in frame i and M_i their mass,
 *   u_n = m_n r_n,   u_i = m_i r_i + R_{i+1} u_{i+1} + M_{i+1} p_{i+1}   (A_{i+1} = (R, p)),
 * a revolute joint about axis k through O turns the subchain's centre of mass at
 * k × (first moment about O), so G_j = ∂V/∂q_j = −g·(k × h) = −(g × k)·h, and a prismatic
 * one moves it along k: G_j = −M_j g·k. For standard DH, joint j acts about z_{j−1} in
 * frame j−1, where h = R_j u_j + M_j p_j; for modified DH and urdf about its axis in frame
 * j, where h = u_j. Each product is of polynomials in disjoint joints (gravity through the
 * joints before, the moment through those after), so nothing is built to cancel, as
 * Σ_i m_i g_i·Vc_i[j] did.
 */
export function gravityFromMoments(robot: RobotPolys, control?: RunControl): Poly[] {
  const n = robot.n;
  const standard = robot.model.convention === 'standard';
  const links = robot.links;
  /** g[i]: gravity in frame i; g[-1] is the base's */
  const g: Vec3[] = [];
  let prev = robot.gravity;
  for (const link of links) g.push((prev = matTVec(link.A.R, prev)));
  const M: Poly[] = new Array<Poly>(n);
  const u: Vec3[] = new Array<Vec3>(n);
  for (let i = n - 1; i >= 0; i--) {
    const link = links[i]!;
    if (i === n - 1) {
      M[i] = link.mass;
      u[i] = link.firstMoment;
    } else {
      const next = links[i + 1]!.A;
      M[i] = link.mass.add(M[i + 1]!);
      u[i] = vadd(
        vadd(link.firstMoment, matVec(next.R, u[i + 1]!)),
        next.p.map((x) => x.mul(M[i + 1]!)) as unknown as Vec3,
      );
    }
  }
  return links.map((link, i) => {
    tick(control, 'gravity', i, n);
    const k = standard ? EZ : link.axis;
    const gj = standard ? (i === 0 ? robot.gravity : g[i - 1]!) : g[i]!;
    if (link.joint.type !== 'R')
      return dot([...gj], [...k])
        .mul(M[i]!)
        .neg();
    const h = standard
      ? vadd(matVec(link.A.R, u[i]!), link.A.p.map((x) => x.mul(M[i]!)) as unknown as Vec3)
      : u[i]!;
    return dot([...cross(gj, k)], [...h]).neg();
  });
}
