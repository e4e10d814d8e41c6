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
 */
import type { Rotation } from '../spatial/rotation';
import type { Motion } from '../spatial/rigid-motion';
import type { Vec3 } from '../spatial/vec3';

export type JointType = 'R' | 'P';

export interface JointAt<T> {
  /** ^{parent}R_i: the link's frame axes in its parent's frame */
  readonly R: Rotation<T>;
  /** O_parent → O_i, in the parent's frame */
  translation(): Vec3<T>;
  /**
   * The joint's unit motion in the link's frame: ω and the velocity of O_i when q̇_i = 1 and
   * the parent is still (the joint's column of the link's Jacobian).
   */
  unitMotion(): { readonly w: Vec3<T>; readonly v: Vec3<T> };
  /** the link's motion from its parent's (the base's: ω = ω̇ = 0, v̇ = −g) */
  motion(parent: Motion<T>, qd: T, qdd: T): Motion<T>;
  /**
   * The joint's force (revolute: the moment about its axis; prismatic: the force along it)
   * from the link's total wrench (f, n about O_i, frame i), without actuator or friction,
   * and the moment that `addTo` hands to the parent.
   */
  project(f: Vec3<T>, n: Vec3<T>): { readonly tau: T; readonly moment: Vec3<T> };
  /** the parent's wrench sums (its frame, about its origin) with this link's (f, moment) added */
  addTo(fSum: Vec3<T>, nSum: Vec3<T>, f: Vec3<T>, moment: Vec3<T>): readonly [Vec3<T>, Vec3<T>];
}

export interface JointModel<T> {
  readonly type: JointType;
  /** the joint at q (its sines and cosines made here) */
  at(q: T): JointAt<T>;
}
