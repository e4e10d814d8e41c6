/**
 * Velocity Jacobians of every link, expressed in the link's own frame (where its inertia
 * is constant and the expressions are shortest), built by the outward recursion of
 * Newton-Euler with the joint rates left symbolic (Luh, Walker & Paul 1980; Khalil &
 * Dombre ch. 9): for link i and joint j ≤ i, the columns
 *   W_i[j] = ∂ω_i/∂q̇_j,   V_i[j] = ∂v_{O_i}/∂q̇_j,   Vc_i[j] = V_i[j] + W_i[j] × r_i,
 * all in frame i. With A_i = (R_i, p_i):
 *   standard DH (joint i about/along z_{i−1}):
 *     W_i[j] = R_iᵀ W_{i−1}[j],  V_i[j] = R_iᵀ (V_{i−1}[j] + W_{i−1}[j] × p_i)      (j < i)
 *     R: W_i[i] = R_iᵀ z, V_i[i] = R_iᵀ (z × p_i);   P: W_i[i] = 0, V_i[i] = R_iᵀ z
 *   modified DH (joint i about/along z_i), and urdf (about/along its axis k in frame i):
 *     same recursion for j < i;  R: W_i[i] = k, V_i[i] = 0;  P: W_i[i] = 0, V_i[i] = k
 * Gravity in frame i: g_i = R_iᵀ g_{i−1}, g_0 = g.
 * On a tree, i − 1 is link i's parent and the columns of joints that are not its
 * ancestors are zero (they do not move it).
 */
import type { RunControl } from './progress';
import { tick } from './progress';
import type { RobotPolys } from './robot-polys';
import { cross, EZ, matTVec, vadd, ZERO3, type Vec3 } from './vec';

export interface LinkJacobians {
  /** W[i][j]: angular-velocity column of joint j for link i (0-based, j ≤ i), frame i. */
  readonly W: readonly (readonly Vec3[])[];
  /** V[i][j]: linear velocity of the origin of frame i, frame i. */
  readonly V: readonly (readonly Vec3[])[];
  /** Vc[i][j]: linear velocity of the COM of link i, frame i. */
  readonly Vc: readonly (readonly Vec3[])[];
  /** Gravity expressed in frame i. */
  readonly g: readonly Vec3[];
}

export function linkJacobians(robot: RobotPolys, control?: RunControl): LinkJacobians {
  const W: Vec3[][] = [];
  const V: Vec3[][] = [];
  const Vc: Vec3[][] = [];
  const g: Vec3[] = [];
  /** path[i]: the joints from the base to link i */
  const path: Set<number>[] = [];
  robot.links.forEach((link, i) => {
    tick(control, 'jacobians', i, robot.n);
    const parent = robot.parents[i]!;
    const prevW = parent < 0 ? [] : W[parent]!;
    const prevV = parent < 0 ? [] : V[parent]!;
    const prevG = parent < 0 ? robot.gravity : g[parent]!;
    const before = parent < 0 ? new Set<number>() : path[parent]!;
    path.push(new Set([...before, i]));
    const { R, p } = link.A;
    const Wi: Vec3[] = [];
    const Vi: Vec3[] = [];
    for (let j = 0; j < i; j++) {
      if (!before.has(j)) {
        // joint j is not on the path from the base: it does not move link i
        Wi.push(ZERO3);
        Vi.push(ZERO3);
        continue;
      }
      Wi.push(matTVec(R, prevW[j]!));
      Vi.push(matTVec(R, vadd(prevV[j]!, cross(prevW[j]!, p))));
    }
    const own = jointUnitMotion(robot, i);
    Wi.push(own.w);
    Vi.push(own.v);
    const gi = matTVec(R, prevG);
    W.push(Wi);
    V.push(Vi);
    Vc.push(Wi.map((w, j) => vadd(Vi[j]!, cross(w, link.com))));
    g.push(gi);
  });
  return { W, V, Vc, g };
}

/**
 * Joint i's own column in link i's frame (ω and the velocity of O_i for q̇_i = 1, the parent
 * still): standard DH R: (R_iᵀ z, R_iᵀ (z × p_i)), P: (0, R_iᵀ z); modified DH and urdf
 * R: (k, 0), P: (0, k).
 */
export function jointUnitMotion(robot: RobotPolys, i: number): { w: Vec3; v: Vec3 } {
  const link = robot.links[i]!;
  const revolute = link.joint.type === 'R';
  if (robot.model.convention !== 'standard')
    return revolute ? { w: link.axis, v: ZERO3 } : { w: ZERO3, v: link.axis };
  const { R, p } = link.A;
  return revolute
    ? { w: matTVec(R, EZ), v: matTVec(R, cross(EZ, p)) }
    : { w: ZERO3, v: matTVec(R, EZ) };
}
