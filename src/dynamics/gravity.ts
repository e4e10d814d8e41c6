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
import type { SpatialInertia } from './composite-inertia';
import { cross, EZ, matTVec, matVec, vadd, vscale, type Vec3 } from './vec';

/**
 * G from the first moments of the subchains (Khalil & Dombre's gravity by composite
 * links): with u_j the first moment of links j…n about O_j in frame j and M_j their mass
 * (composite-inertia.ts's bodies, h and M), a revolute joint about axis k through O turns
 * the subchain's centre of mass at k × (first moment about O), so
 * G_j = ∂V/∂q_j = −g·(k × h) = −(g × k)·h, and a prismatic one moves it along k:
 * G_j = −M_j g·k. For standard DH, joint j acts about z_{j−1} in frame j−1, where
 * h = R_j u_j + M_j p_j; for modified DH and urdf about its axis in frame j, where h = u_j.
 * Each product is of polynomials in disjoint joints (gravity through the joints before,
 * the moment through those after), so nothing is built to cancel.
 */
export function gravityFromMoments(
  robot: RobotPolys,
  bodies: readonly SpatialInertia[],
  control?: RunControl,
): Poly[] {
  const n = robot.n;
  const standard = robot.model.convention === 'standard';
  /** g[i]: gravity in frame i */
  const g: Vec3[] = [];
  robot.links.forEach((link, i) => {
    const parent = robot.parents[i]!;
    g.push(matTVec(link.A.R, parent < 0 ? robot.gravity : g[parent]!));
  });
  return robot.links.map((link, i) => {
    tick(control, 'gravity', i, n);
    const { M, h: u } = bodies[i]!;
    const k = standard ? EZ : link.axis;
    const parent = robot.parents[i]!;
    const gj = standard ? (parent < 0 ? robot.gravity : g[parent]!) : g[i]!;
    if (link.joint.type !== 'R')
      return dot([...gj], [...k])
        .mul(M)
        .neg();
    const h = standard ? vadd(matVec(link.A.R, u), vscale(link.A.p, M)) : u;
    return dot([...cross(gj, k)], [...h]).neg();
  });
}
