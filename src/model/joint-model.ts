/**
 * A joint as the multibody algorithms see it (issue 21): the one place where the robot
 * file's conventions (standard DH, modified DH, urdf joints) live. Each convention gives,
 * at a joint value q, the rotation from the link's frame to its parent's, and the three
 * things Newton-Euler asks of a joint (Luh, Walker & Paul 1980; Craig 2005 §6.5; Khalil &
 * Dombre 2002 ch. 9):
 *
 * - outward, the link's motion (ω, ω̇, v̇ of its frame origin, in its frame) from its
 *   parent's and the joint's rate and acceleration;
 * - inward, the joint's generalized force from the link's total wrench (f, n about its
 *   origin, in its frame), and the moment the parent receives;
 * - the parent's wrench sums with that wrench added, in the parent's frame about its origin.
 *
 * Over a DAG the nodes are made in the order the code generator has always made them (the
 * generated code follows that order): each method makes its nodes when it is called.
 *
 * A joint has nq position coordinates and nv velocity coordinates (issue 32; Pinocchio's
 * JointModel nq, nv): 1 and 1 for R and P, 7 and 6 for the free-flyer (model/free-flyer.ts).
 * It reads its own q at `iq` and q̇, q̈ at `iv` (the index tables of model/coordinates.ts,
 * Pinocchio's idx_q, idx_v), and its motion subspace S (6 × nv) is `unitMotions`.
 */
import type { Rotation } from '../spatial/rotation';
import type { Motion } from '../spatial/rigid-motion';
import type { Vec3 } from '../spatial/vec3';

export type JointType = 'R' | 'P';
/** What a joint model is: a revolute or prismatic joint, or the free-flyer (six, floating). */
export type JointKind = JointType | 'free';

/** A column of a joint's motion subspace: ω and the velocity of O_i, link axes. */
export interface UnitMotion<T> {
  readonly w: Vec3<T>;
  readonly v: Vec3<T>;
}

export interface JointAt<T> {
  /** ^{parent}R_i: the link's frame axes in its parent's frame */
  readonly R: Rotation<T>;
  /** O_parent → O_i, in the parent's frame */
  translation(): Vec3<T>;
  /**
   * The joint's unit motions in the link's frame, one per velocity coordinate: ω and the
   * velocity of O_i when that q̇ is 1, the others 0 and the parent still (the columns of S,
   * the joint's columns of the link's Jacobian).
   */
  unitMotions(): readonly UnitMotion<T>[];
  /**
   * The link's motion from its parent's (the base's: ω = ω̇ = 0, v̇ = −g), with the joint's
   * rates and accelerations q̇[iv …], q̈[iv …].
   */
  motion(parent: Motion<T>, qd: ArrayLike<T>, qdd: ArrayLike<T>, iv: number): Motion<T>;
  /**
   * The joint's forces, one per velocity coordinate, Sᵀ of the link's total wrench (f, n
   * about O_i, frame i): revolute, the moment about its axis; prismatic, the force along it;
   * free-flyer, [f; n]. Without actuator or friction; and the moment `addTo` hands on.
   */
  project(f: Vec3<T>, n: Vec3<T>): { readonly tau: readonly T[]; readonly moment: Vec3<T> };
  /** the parent's wrench sums (its frame, about its origin) with this link's (f, moment) added */
  addTo(fSum: Vec3<T>, nSum: Vec3<T>, f: Vec3<T>, moment: Vec3<T>): readonly [Vec3<T>, Vec3<T>];
}

export interface JointModel<T> {
  readonly type: JointKind;
  /** position and velocity coordinates */
  readonly nq: number;
  readonly nv: number;
  /** the joint at q[iq …] (its sines and cosines made here) */
  at(q: ArrayLike<T>, iq: number): JointAt<T>;
}
