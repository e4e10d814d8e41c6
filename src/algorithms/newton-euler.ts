/**
 * Recursive Newton-Euler inverse dynamics, written once over any field (issue 21): the
 * numeric check (numeric/newton-euler.ts, on doubles), the generated code (codegen/rne.ts
 * and codegen/grouped-rne.ts, on DAG nodes: Khalil & Kleinfinger's "customized"
 * Newton-Euler, every product with a zero or a one of the geometry vanishing as it is
 * built) are its instances.
 *
 *   τ = D(q) q̈ + C(q, q̇) q̇ + G(q) + Ia q̈   (friction apart)
 *
 * Luh, Walker & Paul (1980); Featherstone (2008) ch. 5 for trees. Outward, each link's motion
 * from its parent's through its joint (model/joint-model.ts), the base moving with v̇ = −g so
 * that gravity needs no term of its own; the link's wrench about its frame origin
 *
 *   about the centre of mass c:  F = m (v̇ + ω̇ × c + ω × (ω × c)),  N = I_c ω̇ + ω × I_c ω,
 *                                 n = N + c × F;
 *   about the origin (MS = m c, J = I_O):  F = M v̇ + U MS,  n = J ω̇ + ω × J ω + MS × v̇
 *
 * (U = [ω̇]× + [ω]×², spatial/rigid-motion.ts). Inward, each link's total wrench is its own
 * plus its children's, each child's handed over by the child's joint, and the joint's force
 * is its projection. The links are visited depth first (a link, its subtrees, then its
 * inward step); a chain is a tree with one child per link.
 */
import type { TrigField } from '../spatial/field';
import type { BodyAtOrigin } from '../spatial/inertia';
import { rigid, rigidMatrix, type Motion } from '../spatial/rigid-motion';
import { vec3Ops, type Mat3, type Vec3 } from '../spatial/vec3';
import type { JointAt, JointModel } from '../model/joint-model';
import { jointOf, type RobotScalars } from '../model/robot-scalars';
import { coordinatesOf, type Coordinates } from '../model/coordinates';
import { freeFlyerJoint } from '../model/free-flyer';

/** A body about its centre of mass (the robot file's), or about its frame origin (grouped). */
export type LinkBody<T> =
  | { readonly kind: 'com'; readonly mass: T; readonly com: Vec3<T>; readonly inertiaCom: Mat3<T> }
  | { readonly kind: 'origin'; readonly body: BodyAtOrigin<T> };

/** A link of the tree: its joint and its parent. */
export interface TreeLink<T> {
  readonly joint: JointModel<T>;
  /** the parent link's index, −1 for the base, always before this link */
  readonly parent: number;
}

export interface NewtonEulerLink<T> extends TreeLink<T> {
  readonly body: LinkBody<T>;
  /** actuator inertia reflected to the joint: + Ia q̈ */
  readonly Ia: T;
}

export interface NewtonEulerInputs<T> {
  readonly q: ArrayLike<T>;
  readonly qd: ArrayLike<T>;
  readonly qdd: ArrayLike<T>;
  /** gravity's acceleration in the base frame; absent, none (the motion terms only) */
  readonly gravity?: Vec3<T>;
  /** names the recursion's quantities (ω_i as `w1x` …) where the field keeps names (a DAG) */
  readonly label?: (x: T, name: string) => void;
}

/** The base's motion: at rest, accelerating with −g so that gravity needs no term of its own. */
function baseMotion<T>(F: TrigField<T>, inputs: NewtonEulerInputs<T>): Motion<T> {
  const V = vec3Ops(F);
  return { w: V.zero, dw: V.zero, acc: inputs.gravity ? V.neg(inputs.gravity) : V.zero };
}

/** Link i's joint at its q and its motion from its parent's (already made). */
function outwardStep<T>(
  links: readonly TreeLink<T>[],
  at: Coordinates,
  inputs: NewtonEulerInputs<T>,
  base: Motion<T>,
  motions: Motion<T>[],
  i: number,
): { joint: JointAt<T>; motion: Motion<T> } {
  const l = links[i]!;
  const joint = l.joint.at(inputs.q, at.iq[i]!);
  const parent = l.parent < 0 ? base : motions[l.parent]!;
  const m = joint.motion(parent, inputs.qd, inputs.qdd, at.iv[i]!);
  labelVec(inputs, m.w, `w${i + 1}`);
  labelVec(inputs, m.dw, `dw${i + 1}`);
  labelVec(inputs, m.acc, `dv${i + 1}`);
  motions[i] = m;
  return { joint, motion: m };
}

/** The outward pass in index order: each link's joint at q and its motion. */
export function outwardPass<T>(
  F: TrigField<T>,
  links: readonly TreeLink<T>[],
  inputs: NewtonEulerInputs<T>,
): { joints: JointAt<T>[]; motions: Motion<T>[] } {
  const base = baseMotion(F, inputs);
  const motions: Motion<T>[] = [];
  const at = coordinatesOf(links);
  const joints = links.map((_, i) => outwardStep(links, at, inputs, base, motions, i).joint);
  return { joints, motions };
}

/**
 * The order of the steps: depth first, a link's outward step (i), each of its subtrees whole,
 * then its inward step (~i). A chain runs all its outward steps, then all its inward ones; on
 * a tree each branch's quantities are made together (a DAG numbers its nodes as they are made
 * and the generated code follows that order, so a branch's values are not kept through the
 * other branches). Made once per list of links.
 */
interface Schedule {
  readonly steps: Int32Array;
  /** children[i]: the links whose parent is i, in index order */
  readonly children: readonly (readonly number[])[];
}
const schedules = new WeakMap<readonly TreeLink<unknown>[], Schedule>();
function schedule<T>(links: readonly TreeLink<T>[]): Schedule {
  const known = schedules.get(links as readonly TreeLink<unknown>[]);
  if (known) return known;
  const children: number[][] = links.map(() => []);
  links.forEach((l, i) => {
    if (l.parent >= 0) children[l.parent]!.push(i);
  });
  const steps: number[] = [];
  const visit = (i: number): void => {
    steps.push(i);
    for (const c of children[i]!) visit(c);
    steps.push(~i);
  };
  links.forEach((l, i) => {
    if (l.parent < 0) visit(i);
  });
  const s = { steps: Int32Array.from(steps), children };
  schedules.set(links as readonly TreeLink<unknown>[], s);
  return s;
}

/** τ for every velocity coordinate (with Ia q̈; a free-flyer's six: the base's wrench). */
export function newtonEuler<T>(
  F: TrigField<T>,
  links: readonly NewtonEulerLink<T>[],
  inputs: NewtonEulerInputs<T>,
): T[] {
  const V = vec3Ops(F);
  const n = links.length;
  const at = coordinatesOf(links);
  const base = baseMotion(F, inputs);
  const motions: Motion<T>[] = new Array(n);
  const joints: JointAt<T>[] = new Array(n);
  // each link's wrench about its origin: its own (about the COM: N first and c × F after),
  // then its children's added
  const forces: Vec3<T>[] = new Array(n);
  const moments: Vec3<T>[] = new Array(n);
  const tau: T[] = new Array<T>(at.nv);
  const handed: Vec3<T>[] = new Array(n); // the moment each link hands to its parent
  const { steps, children } = schedule(links);
  for (const step of steps) {
    if (step >= 0) {
      const i = step;
      const { joint, motion } = outwardStep(links, at, inputs, base, motions, i);
      joints[i] = joint;
      const { w, dw, acc } = motion;
      const b = links[i]!.body;
      if (b.kind === 'origin') {
        const U = rigidMatrix(F, dw, w);
        forces[i] = V.add(V.scale(acc, b.body.M), V.apply(U, b.body.MS));
        const Jw = V.apply(b.body.J, w);
        moments[i] = V.add(V.add(V.apply(b.body.J, dw), V.cross(w, Jw)), V.cross(b.body.MS, acc));
      } else {
        const ac = V.add(acc, rigid(F, dw, w, b.com));
        forces[i] = labelVec(inputs, V.scale(ac, b.mass), `F${i + 1}`);
        const I = b.inertiaCom;
        const Iw: Vec3<T> = [V.dot(I[0], w), V.dot(I[1], w), V.dot(I[2], w)];
        const Idw: Vec3<T> = [V.dot(I[0], dw), V.dot(I[1], dw), V.dot(I[2], dw)];
        moments[i] = labelVec(inputs, V.add(Idw, V.cross(w, Iw)), `N${i + 1}`);
      }
      continue;
    }
    const i = ~step;
    const l = links[i]!;
    let f = forces[i]!;
    let m = moments[i]!;
    if (l.body.kind === 'com') m = V.add(m, V.cross(l.body.com, f));
    for (const c of children[i]!) [f, m] = joints[c]!.addTo(f, m, forces[c]!, handed[c]!);
    labelVec(inputs, f, `f${i + 1}`);
    labelVec(inputs, m, `n${i + 1}`);
    const { tau: t, moment } = joints[i]!.project(f, m);
    forces[i] = f;
    handed[i] = moment;
    const iv = at.iv[i]!;
    t.forEach((x, k) => (tau[iv + k] = F.add(x, F.mul(l.Ia, inputs.qdd[iv + k]!))));
  }
  return tau;
}

function labelVec<T>(inputs: NewtonEulerInputs<T>, v: Vec3<T>, name: string): Vec3<T> {
  if (inputs.label) v.forEach((x, k) => inputs.label!(x, `${name}${'xyz'[k]}`));
  return v;
}

/**
 * The robot's links for the recursion: its joints, parents and bodies about their COMs. A
 * floating base is the tree's first link (issue 32), its joint the free-flyer and its body
 * frame 0's, as Pinocchio's root_joint: the robot's link i is then the tree's link i + 1.
 */
export function newtonEulerLinks<T>(F: TrigField<T>, robot: RobotScalars<T>): NewtonEulerLink<T>[] {
  const b = robot.floating;
  const shift = b ? 1 : 0;
  const links: NewtonEulerLink<T>[] = robot.links.map((l, i) => ({
    joint: jointOf(F, robot.convention, l),
    parent: robot.parents[i]! < 0 ? shift - 1 : robot.parents[i]! + shift,
    body: { kind: 'com', mass: l.mass, com: l.com, inertiaCom: l.inertiaCom },
    Ia: l.Ia,
  }));
  if (!b) return links;
  const base: NewtonEulerLink<T> = {
    joint: freeFlyerJoint(F),
    parent: -1,
    body: { kind: 'com', mass: b.mass, com: b.com, inertiaCom: b.inertiaCom },
    Ia: F.zero,
  };
  return [base, ...links];
}
