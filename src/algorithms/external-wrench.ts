/**
 * Forces from outside (issue 31 part 3), written once over any field: the joint forces that
 * wrenches acting at frames produce,
 *
 *   τ_ext = Σ_F J_Fᵀ w_F,   so that   τ = M q̈ + C q̇ + G − τ_ext
 *                           and the forward dynamics solve M q̈ = τ + τ_ext − C q̇ − G,
 *
 * each wrench w_F = [f; m] in the reference of the Jacobian it is the dual of (Pinocchio's
 * ReferenceFrame, and its rnea/aba `fext` once moved to the joint's frame):
 *   local                F's axes, the moment about F's origin;
 *   local_world_aligned  base axes, the moment about F's origin (a force "at the tool" as a
 *                        world-axes vector: the default);
 *   world                base axes, the moment about the base origin (a Plücker wrench in
 *                        the base frame; a pure force f applied at F's origin p is [f; p × f]).
 * Each is first written in local_world_aligned (f' = R f, m' = R m for local; m' = m − p × f for
 * world), then τ_j += v_jᵀ f' + ω_jᵀ m' with joint j's column of the point velocity at F's
 * origin (frame-kinematics.ts). Featherstone (2008) §5.3 (external forces in the RNEA).
 */
import { vec3Ops, type Vec3 } from '../spatial/vec3';
import type { Field } from '../spatial/field';
import {
  frameLever,
  framePose,
  pointColumns,
  type FrameOnLink,
  type JacobianReference,
  type TreePoses,
} from './frame-kinematics';

/** A wrench at a frame's origin: force and moment, in `reference`. */
export interface FrameWrench<T> {
  readonly frame: FrameOnLink<T>;
  readonly force: Vec3<T>;
  readonly moment: Vec3<T>;
  readonly reference: JacobianReference;
}

/** τ_ext = Σ J_Fᵀ w_F, one entry per velocity coordinate. */
export function wrenchTorques<T>(
  F: Field<T>,
  kin: TreePoses<T>,
  wrenches: readonly FrameWrench<T>[],
): T[] {
  const V = vec3Ops(F);
  const tau = kin.units.flatMap((us) => us.map(() => F.zero));
  for (const w of wrenches) {
    const pose = framePose(F, kin, w.frame);
    const f = w.reference === 'local' ? V.apply(pose.R, w.force) : w.force;
    const m =
      w.reference === 'local'
        ? V.apply(pose.R, w.moment)
        : w.reference === 'world'
          ? V.sub(w.moment, V.cross(pose.p, w.force))
          : w.moment;
    // (a joint off the frame's branch has zero columns: no force)
    pointColumns(F, kin, w.frame.link, frameLever(F, kin, w.frame)).forEach((c, j) => {
      tau[j] = F.add(tau[j]!, F.add(V.dot(c.v, f), V.dot(c.w, m)));
    });
  }
  return tau;
}
