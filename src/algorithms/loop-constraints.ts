/**
 * Loop-closure constraints, written once over any field (issue 33 part 2): a loop holds two
 * frames A and B of the tree together, a weld ("6D") or a ball joint ("3D"). In base axes,
 *
 *   residual  Φ = [ p_A − p_B ;  ½ vee(R_A R_Bᵀ − R_B R_Aᵀ) ]   (0 when the loop is closed;
 *             the second part is sin θ · axis of the relative turn, its rate ω_A − ω_B at Φ = 0)
 *   Jacobian  J_c = J_A − J_B, the frames' LOCAL_WORLD_ALIGNED Jacobians (frame-kinematics.ts):
 *             J_c q̇ = [v_A − v_B; ω_A − ω_B], the velocity of the cut joint
 *   drift     γ = J̇_c q̇ = drift_A − drift_B, the classical accelerations at q̈ = 0, so that
 *             d²Φ/dt² = J_c q̈ + γ on the closed loop (Φ = 0, J_c q̇ = 0: the LOCAL and the
 *             base-axes forms agree there, as Pinocchio's CONTACT_3D/6D relative constraints)
 *
 * a "3D" loop keeps the three linear rows. Featherstone (2008) ch. 8; Pinocchio's
 * RigidConstraintModel; Wittenburg's cut joints (SYMORO: Khalil & Dombre 2002 ch. 7).
 */
import type { Field } from '../spatial/field';
import type { Motion } from '../spatial/rigid-motion';
import { vec3Ops } from '../spatial/vec3';
import {
  frameDrift,
  frameJacobian,
  framePose,
  type FrameOnLink,
  type TreePoses,
} from './frame-kinematics';

export type LoopKind = '3D' | '6D';

/** A loop on the tree: its two frames, placed on their links. */
export interface LoopOnTree<T> {
  readonly a: FrameOnLink<T>;
  readonly b: FrameOnLink<T>;
  readonly type: LoopKind;
}

/** The rows a loop constrains, by name: the cut joint's linear and angular velocity. */
export const LOOP_ROWS: Readonly<Record<LoopKind, readonly string[]>> = {
  '3D': ['x', 'y', 'z'],
  '6D': ['x', 'y', 'z', 'ωx', 'ωy', 'ωz'],
};

export function loopResidual<T>(F: Field<T>, kin: TreePoses<T>, loop: LoopOnTree<T>): T[] {
  const V = vec3Ops(F);
  const A = framePose(F, kin, loop.a);
  const B = framePose(F, kin, loop.b);
  const dp = V.sub(A.p, B.p);
  if (loop.type === '3D') return [...dp];
  // R_A R_Bᵀ, its skew part's axial vector halved
  const R = V.matMul(A.R, V.transpose(B.R));
  const half = (x: T, y: T) => F.mul(F.sub(x, y), F.constant(0.5));
  return [
    ...dp,
    half(R[2]![1]!, R[1]![2]!),
    half(R[0]![2]!, R[2]![0]!),
    half(R[1]![0]!, R[0]![1]!),
  ];
}

export function loopJacobian<T>(F: Field<T>, kin: TreePoses<T>, loop: LoopOnTree<T>): T[][] {
  const JA = frameJacobian(F, kin, loop.a, 'local_world_aligned');
  const JB = frameJacobian(F, kin, loop.b, 'local_world_aligned');
  const rows = loop.type === '3D' ? 3 : 6;
  return JA.slice(0, rows).map((row, r) => row.map((x, j) => F.sub(x, JB[r]![j]!)));
}

/** γ = J̇_c q̇ from the links' motions at q̈ = 0 without gravity (motionsWithoutAcceleration). */
export function loopDrift<T>(
  F: Field<T>,
  kin: TreePoses<T>,
  motions: readonly Motion<T>[],
  loop: LoopOnTree<T>,
): T[] {
  const a = frameDrift(F, kin, motions, loop.a);
  const b = frameDrift(F, kin, motions, loop.b);
  const rows = loop.type === '3D' ? 3 : 6;
  return a.slice(0, rows).map((x, r) => F.sub(x, b[r]!));
}
