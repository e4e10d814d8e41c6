/**
 * G = ∂V/∂q with V = −Σ_i m_i g·p_ci (the potential energy; derive.ts's sign convention:
 * the torque that holds the arm still). With the inertias about the frame origins it uses
 * the first moments m_i r_i and never m and r apart, so a robot given by its standard
 * parameters (identification) derives linearly.
 */
import { dot, type Poly } from '../cas/poly';
import type { RunControl } from './progress';
import { tick } from './progress';
import type { RobotPolys } from './robot-polys';
import { cross, EZ, matTVec, matVec, vadd, type Vec3 } from './vec';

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
