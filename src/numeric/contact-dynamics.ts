/**
 * Contacts with the ground in numbers (issue 33 part 3): each contact holds a frame where it
 * is, its origin ("3D") or its whole pose ("6D"), on a fixed arm pushing on a wall or a
 * floating robot's feet. The same constrained equations as a closed loop's, the ground as the
 * loop's second body (constrained-solve.ts), with the frames' LOCAL_WORLD_ALIGNED Jacobians
 * and drifts (algorithms/frame-kinematics.ts), rows [x y z] or [x y z ωx ωy ωz] per contact:
 *
 *   forward   [M J_cᵀ; J_c 0] [v̇; −λ] = [τ − h; −γ − 2α J_c v − β² Φ]
 *             (Φ: each frame's drift from where it was held, `anchors`; α = β = 0 exactly)
 *   inverse   M v̇ + h = Sᵀ τ + J_cᵀ λ: the rows no actuator drives (a floating base's six)
 *             give J_c,uᵀ λ = (M v̇ + h)_u, which holds many λ where the contacts are more than
 *             the base's six freedoms (a quadruped's twelve rows): the distribution stated is
 *             the least-squares one, λ of least norm (J_c,uᵀ's pseudo-inverse), and then
 *             τ = (M v̇ + h − J_cᵀ λ) on the joints. On a fixed base every row has an actuator,
 *             and λ of least norm is 0: give the forces as wrenches instead.
 *
 * λ is the ground's wrench on the frame, [f; m] at its origin, base (world) axes. v, v̇, τ in
 * the velocity coordinates (a floating base's six first, model/free-flyer.ts). Featherstone
 * (2008) §11.3; Pinocchio's constraintDynamics with RigidConstraintModel(CONTACT_3D/6D, joint,
 * placement, LOCAL_WORLD_ALIGNED).
 */
import {
  frameDrift,
  frameJacobian,
  framePose,
  motionsWithoutAcceleration,
  treeKinematics,
  type FrameOnLink,
  type Pose,
} from '../algorithms/frame-kinematics';
import { RobotConfigError, type RobotModel } from '../robot/types';
import { numberField } from '../spatial/field';
import { constrainedSolve, dot } from './constrained-solve';
import { resolveFrame } from './frames';
import { frictionTorque, linksOf, massMatrixN, rnea } from './newton-euler';
import type { NumericRobot } from './numeric-robot';
import { symmetricEigen } from './symmetric-eigenvalues';

export interface Contact {
  readonly name: string;
  readonly frame: FrameOnLink<number>;
  readonly type: '3D' | '6D';
}

/** A contact's rows: 3 (a point), 6 (a flat foot). */
export const contactRows = (c: Contact): number => (c.type === '3D' ? 3 : 6);

/** The robot's contacts on its tree, or undefined when it has none. */
export function contactsOf(model: RobotModel): Contact[] | undefined {
  if (!model.contacts || model.contacts.length === 0) return undefined;
  if (model.loops?.length)
    throw new RobotConfigError([
      { path: 'contacts', message: 'contacts together with closed loops are not written yet' },
    ]);
  if (model.coupling || model.links.some((l) => l.mimic))
    throw new RobotConfigError([
      {
        path: 'contacts',
        message: 'contacts together with coupled joints ("mimic", "coupling") are not written yet',
      },
    ]);
  return model.contacts.map((c) => ({
    name: c.name,
    frame: resolveFrame(model, c.frame),
    type: c.type,
  }));
}

/** The contacts' rows at (q, v): J_c, γ, and the frames' poses. */
export function contactRowsAt(
  robot: NumericRobot,
  contacts: readonly Contact[],
  q: ArrayLike<number>,
  v?: ArrayLike<number>,
): { J: number[][]; gamma: number[]; poses: Pose<number>[] } {
  const kin = treeKinematics(numberField, linksOf(robot), q);
  const motions = v && motionsWithoutAcceleration(numberField, kin, v);
  const J: number[][] = [];
  const gamma: number[] = [];
  const poses: Pose<number>[] = [];
  for (const c of contacts) {
    const rows = contactRows(c);
    J.push(...frameJacobian(numberField, kin, c.frame, 'local_world_aligned').slice(0, rows));
    if (motions) gamma.push(...frameDrift(numberField, kin, motions, c.frame).slice(0, rows));
    poses.push(framePose(numberField, kin, c.frame));
  }
  return { J, gamma, poses };
}

/**
 * Each contact's position error from its anchor (the pose it is held at), the rows' Φ:
 * p − p₀ and, for 6D, ½ vee(R R₀ᵀ − R₀ Rᵀ).
 */
export function contactError(
  contacts: readonly Contact[],
  poses: readonly Pose<number>[],
  anchors: readonly Pose<number>[],
): number[] {
  return contacts.flatMap((c, k) => {
    const { R, p } = poses[k]!;
    const { R: R0, p: p0 } = anchors[k]!;
    const dp = [p[0] - p0[0], p[1] - p0[1], p[2] - p0[2]];
    if (c.type === '3D') return dp;
    const A = (i: number, j: number) =>
      R[i]![0]! * R0[j]![0]! + R[i]![1]! * R0[j]![1]! + R[i]![2]! * R0[j]![2]!;
    return [...dp, (A(2, 1) - A(1, 2)) / 2, (A(0, 2) - A(2, 0)) / 2, (A(1, 0) - A(0, 1)) / 2];
  });
}

export class ContactError extends Error {
  override readonly name = 'ContactError';
}

/** v̇ and λ for the generalized forces τ (friction apart), Baumgarte's terms against `anchors`. */
export function contactForward(
  robot: NumericRobot,
  contacts: readonly Contact[],
  q: ArrayLike<number>,
  v: ArrayLike<number>,
  tau: ArrayLike<number>,
  stabilization?: { alpha: number; beta: number; anchors: readonly Pose<number>[] },
): { qdd: number[]; lambda: number[] } {
  const qa = Array.from(q);
  const nv = v.length;
  const h = rnea(robot, qa, Array.from(v), new Array<number>(nv).fill(0), true);
  const { J, gamma, poses } = contactRowsAt(robot, contacts, q, v);
  const phi = stabilization ? contactError(contacts, poses, stabilization.anchors) : undefined;
  const a = J.map((row, i) => {
    if (!stabilization) return -gamma[i]!;
    const { alpha, beta } = stabilization;
    return -gamma[i]! - 2 * alpha * dot(row, v) - beta * beta * phi![i]!;
  });
  const s = constrainedSolve(massMatrixN(robot, qa), h, tau, J, a);
  if ('singular' in s)
    throw new ContactError(
      s.singular === 'M'
        ? 'M is not positive definite (a massless link?): no M⁻¹'
        : 'the contacts are singular here (J_c M⁻¹ J_cᵀ is not positive definite): they hold more than the robot can move (a leg stretched straight, or contacts that say the same)',
    );
  return s;
}

/**
 * The joints' torques (friction included) and the contact forces λ of least norm for the
 * motion (q, v, v̇), `unactuated` the leading coordinates no actuator drives (a floating
 * base's 6), with the residual of their rows where the contacts cannot balance them.
 */
export function contactInverse(
  robot: NumericRobot,
  contacts: readonly Contact[],
  q: ArrayLike<number>,
  v: ArrayLike<number>,
  vdot: ArrayLike<number>,
  unactuated: number,
): { tau: number[]; lambda: number[]; unbalanced: number; J: number[][] } {
  const f = frictionTorque(robot, v);
  const tree = rnea(robot, Array.from(q), Array.from(v), Array.from(vdot), true).map(
    (t, i) => t + f[i]!,
  );
  const { J } = contactRowsAt(robot, contacts, q);
  const r = J.length;
  let lambda = new Array<number>(r).fill(0);
  if (unactuated > 0 && r > 0) {
    // λ of least norm with J_uᵀ λ = τ_u
    lambda = leastNorm(
      J.map((row) => row.slice(0, unactuated)),
      tree.slice(0, unactuated),
    );
  }
  const tau = tree.map((t, i) => J.reduce((s, row, k) => s - row[i]! * lambda[k]!, t));
  const unbalanced = Math.max(0, ...tau.slice(0, unactuated).map(Math.abs));
  return { tau, lambda, unbalanced, J };
}

/**
 * x of least norm with Aᵀ x = b (A: r × u, the rows of J_u), or the least-squares one where
 * no x balances b: x = A (Aᵀ A)⁺ b, x in A's column space (so of least norm), the
 * pseudo-inverse of the u × u Gram matrix by its eigenvalues (u = 6: small).
 */
function leastNorm(A: readonly (readonly number[])[], b: readonly number[]): number[] {
  const u = b.length;
  const G = Array.from({ length: u }, (_, i) =>
    Array.from({ length: u }, (_, j) => A.reduce((s, row) => s + row[i]! * row[j]!, 0)),
  );
  const y = pseudoSolve(G, b);
  return A.map((row) => dot(row, y));
}

/** G⁺ b for a symmetric positive semidefinite G, by its eigen-decomposition. */
function pseudoSolve(G: readonly (readonly number[])[], b: readonly number[]): number[] {
  const n = G.length;
  const { values, vectors } = symmetricEigen(G.flat(), n);
  const top = Math.max(0, ...values);
  const y = new Array<number>(n).fill(0);
  values.forEach((e, k) => {
    if (!(e > 1e-12 * top)) return;
    const v = vectors.subarray(k * n, (k + 1) * n);
    const c = dot(Array.from(v), b) / e;
    for (let i = 0; i < n; i++) y[i] = y[i]! + c * v[i]!;
  });
  return y;
}
