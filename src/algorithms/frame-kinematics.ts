/**
 * Frame kinematics, written once over any field (issue 31): the poses of a tree's links by
 * one outward pass, and for a frame F fixed to link k with placement ᵏT_F (robot/frames):
 *
 *   pose      ⁰T_F = ⁰T_k ᵏT_F,  ⁰T_i = ⁰T_λ(i) · ^{λ(i)}T_i(q_i)    (model/joint-model.ts)
 *   Jacobian  column j (j = k or an ancestor of k), joint j's unit motion (ω_j, v_j at O_j,
 *             link j's axes: JointAt.unitMotion) moved to F's origin in base axes:
 *               ω = ⁰R_j ω_j,   v = ⁰R_j v_j + ω × (⁰p_F − ⁰p_j)
 *             a column of 0 for the joints off F's branch; rows [v; ω] (linear first, as
 *             Pinocchio orders them), in its three references:
 *               LOCAL_WORLD_ALIGNED  base axes, about F's origin (the above; the textbook
 *                                    [z_{j} × (p_F − p_j); z_j] for a revolute joint);
 *               WORLD                base axes, about the base origin: v − ω × ⁰p_F;
 *               LOCAL                F's axes, about F's origin: ⁰R_Fᵀ v, ⁰R_Fᵀ ω;
 *   drift     the classical acceleration of F's origin at q̈ = 0 (J̇ q̇, Pinocchio's
 *             getFrameClassicalAcceleration), base axes: from the Newton-Euler outward pass
 *             without gravity (ω_k, ω̇_k, v̇_k of O_k), a_F = v̇_k + ω̇_k × r + ω_k × (ω_k × r),
 *             r = ᵏp_F, rotated by ⁰R_k; its angular part ⁰R_k ω̇_k;
 *   centre of mass  c = Σ m_i ⁰c_i / Σ m_i, and its Jacobian Σ m_i J_v(⁰c_i) / Σ m_i.
 *
 * Craig (2005) §5.6-5.8; Featherstone (2008) §4.3; Pinocchio's frames.hpp and its
 * ReferenceFrame (LOCAL, WORLD, LOCAL_WORLD_ALIGNED).
 */
import type { Field, TrigField } from '../spatial/field';
import { rotationMatrix } from '../spatial/rotation';
import type { Motion } from '../spatial/rigid-motion';
import { vec3Ops, type Mat3, type Vec3 } from '../spatial/vec3';
import { coordinatesOf } from '../model/coordinates';
import type { JointAt, UnitMotion } from '../model/joint-model';
import type { LinkBody, TreeLink } from './newton-euler';

/** A pose: axes R (columns: the frame's axes in the reference frame) and origin p. */
export interface Pose<T> {
  readonly R: Mat3<T>;
  readonly p: Vec3<T>;
}

/** A frame fixed to link `link` (−1: the base), at `placement` in that link's frame. */
export interface FrameOnLink<T> {
  readonly link: number;
  readonly placement: Pose<T>;
}

export type JacobianReference = 'local' | 'world' | 'local_world_aligned';

/**
 * What the poses, Jacobians and wrenches need of the tree at q: each link's pose in the base
 * frame and its joint's unit motion (ω_j, v_j at O_j, link j's axes: JointAt.unitMotion). The
 * closed form makes it from its transforms T_0i (dynamics/frame-polys.ts).
 */
export interface TreePoses<T> {
  readonly poses: readonly Pose<T>[];
  /** each link's joint's unit motions (one per velocity coordinate, in order) */
  readonly units: readonly (readonly UnitMotion<T>[])[];
  /** O_λ(i) → O_i in the parent's axes (at q): for lever arms without cancellation */
  readonly translations: readonly Vec3<T>[];
  readonly parents: readonly number[];
}

/** The tree at q with its joints (for the motions: the drift). */
export interface TreeKinematics<T> extends TreePoses<T> {
  readonly joints: readonly JointAt<T>[];
}

export function treeKinematics<T>(
  F: TrigField<T>,
  links: readonly TreeLink<T>[],
  q: ArrayLike<T>,
): TreeKinematics<T> {
  const V = vec3Ops(F);
  const joints: JointAt<T>[] = [];
  const poses: Pose<T>[] = [];
  const translations: Vec3<T>[] = [];
  const at = coordinatesOf(links);
  links.forEach((l, i) => {
    const joint = l.joint.at(q, at.iq[i]!);
    const R = rotationMatrix(F, joint.R);
    const up = l.parent < 0 ? undefined : poses[l.parent]!;
    const t = joint.translation();
    joints.push(joint);
    translations.push(t);
    poses.push(up ? { R: V.matMul(up.R, R), p: V.add(up.p, V.apply(up.R, t)) } : { R, p: t });
  });
  return {
    joints,
    poses,
    units: joints.map((j) => j.unitMotions()),
    translations,
    parents: links.map((l) => l.parent),
  };
}

const identity = <T>(F: Field<T>): Mat3<T> => [
  [F.one, F.zero, F.zero],
  [F.zero, F.one, F.zero],
  [F.zero, F.zero, F.one],
];

/** ⁰T_F. */
export function framePose<T>(F: Field<T>, kin: TreePoses<T>, frame: FrameOnLink<T>): Pose<T> {
  const V = vec3Ops(F);
  const on: Pose<T> = frame.link < 0 ? { R: identity(F), p: V.zero } : kin.poses[frame.link]!;
  return {
    R: V.matMul(on.R, frame.placement.R),
    p: V.add(on.p, V.apply(on.R, frame.placement.p)),
  };
}

/** The joints whose motion moves link k: k and its ancestors. */
export function branch(parents: readonly number[], k: number): Set<number> {
  const out = new Set<number>();
  for (let j = k; j >= 0; j = parents[j]!) out.add(j);
  return out;
}

/**
 * The velocity of a point moving with link k, per joint: ω and v columns in base axes (zero
 * off k's branch). The point is given by r, its offset from O_k in base axes; each joint's lever
 * arm r_j = p − O_j is summed down the branch, r_λ(j) = r_j + ⁰R_λ(j) t_j (t_j: O_λ(j) → O_j),
 * so that no p − O_j is formed as a difference of two positions (exact cancellation the DAG
 * would not see, and round-off on long arms).
 */
export function pointColumns<T>(
  F: Field<T>,
  kin: TreePoses<T>,
  k: number,
  r: Vec3<T>,
): { w: Vec3<T>; v: Vec3<T> }[] {
  const V = vec3Ops(F);
  const lever = new Map<number, Vec3<T>>();
  for (let j = k, rj = r; j >= 0;) {
    lever.set(j, rj);
    const parent = kin.parents[j]!;
    if (parent < 0) break;
    rj = V.add(rj, V.apply(kin.poses[parent]!.R, kin.translations[j]!));
    j = parent;
  }
  return kin.units.flatMap((us, j) => {
    const rj = lever.get(j);
    if (!rj) return us.map(() => ({ w: V.zero, v: V.zero }));
    const R = kin.poses[j]!.R;
    return us.map((u) => {
      const w = V.apply(R, u.w);
      return { w, v: V.add(V.apply(R, u.v), V.cross(w, rj)) };
    });
  });
}

/** F's origin relative to its link's origin, base axes (0 for a frame on the base: no columns). */
export function frameLever<T>(F: Field<T>, kin: TreePoses<T>, frame: FrameOnLink<T>): Vec3<T> {
  const V = vec3Ops(F);
  return frame.link < 0 ? V.zero : V.apply(kin.poses[frame.link]!.R, frame.placement.p);
}

/** The frame's 6 × n Jacobian (rows vx vy vz ωx ωy ωz) in `reference`. */
export function frameJacobian<T>(
  F: Field<T>,
  kin: TreePoses<T>,
  frame: FrameOnLink<T>,
  reference: JacobianReference,
): T[][] {
  const V = vec3Ops(F);
  const pose = framePose(F, kin, frame);
  const columns = pointColumns(F, kin, frame.link, frameLever(F, kin, frame)).map(({ w, v }) => {
    if (reference === 'local_world_aligned') return { w, v };
    if (reference === 'world') return { w, v: V.sub(v, V.cross(w, pose.p)) };
    return { w: V.applyT(pose.R, w), v: V.applyT(pose.R, v) };
  });
  return [0, 1, 2, 3, 4, 5].map((r) => columns.map((c) => (r < 3 ? c.v[r]! : c.w[r - 3]!)));
}

/**
 * The classical acceleration of F's origin at q̈ = 0 and its angular acceleration, base axes
 * ([a; ω̇], J̇ q̇ in LOCAL_WORLD_ALIGNED), from the outward pass's motions of the links
 * without gravity (`motions[i]`: ω, ω̇, v̇ of O_i in link i's axes).
 */
export function frameDrift<T>(
  F: Field<T>,
  kin: TreePoses<T>,
  motions: readonly Motion<T>[],
  frame: FrameOnLink<T>,
): T[] {
  const V = vec3Ops(F);
  if (frame.link < 0) return new Array<T>(6).fill(F.zero);
  const m = motions[frame.link]!;
  const r = frame.placement.p;
  const a = V.add(V.add(m.acc, V.cross(m.dw, r)), V.cross(m.w, V.cross(m.w, r)));
  const R = kin.poses[frame.link]!.R;
  return [...V.apply(R, a), ...V.apply(R, m.dw)];
}

/** The links' motions at (q, q̇) and q̈ = 0 without gravity (for frameDrift). */
export function motionsWithoutAcceleration<T>(
  F: TrigField<T>,
  kin: TreeKinematics<T>,
  qd: ArrayLike<T>,
): Motion<T>[] {
  const V = vec3Ops(F);
  const base: Motion<T> = { w: V.zero, dw: V.zero, acc: V.zero };
  const motions: Motion<T>[] = [];
  const zeros = new Array<T>(qd.length).fill(F.zero);
  let iv = 0;
  kin.joints.forEach((joint, i) => {
    const parent = kin.parents[i]!;
    motions.push(joint.motion(parent < 0 ? base : motions[parent]!, qd, zeros, iv));
    iv += kin.units[i]!.length;
  });
  return motions;
}

/** The whole robot's mass, centre of mass (base frame) and its 3 × n Jacobian. */
export function centreOfMass<T>(
  F: Field<T>,
  kin: TreePoses<T>,
  bodies: readonly LinkBody<T>[],
): { mass: T; com: Vec3<T>; J: T[][] } {
  const V = vec3Ops(F);
  let mass = F.zero;
  let first = V.zero;
  let Jm: Vec3<T>[] = kin.units.flatMap((us) => us.map(() => V.zero));
  bodies.forEach((b, i) => {
    const [m, c] =
      b.kind === 'com' ? [b.mass, b.com] : [b.body.M, V.scale(b.body.MS, F.div(F.one, b.body.M))];
    const pose = kin.poses[i]!;
    const r = V.apply(pose.R, c);
    const at = V.add(pose.p, r);
    mass = F.add(mass, m);
    first = V.add(first, V.scale(at, m));
    Jm = pointColumns(F, kin, i, r).map(({ v }, j) => V.add(Jm[j]!, V.scale(v, m)));
  });
  const inv = F.div(F.one, mass);
  return {
    mass,
    com: V.scale(first, inv),
    J: [0, 1, 2].map((r) => Jm.map((c) => F.mul(c[r]!, inv))),
  };
}
