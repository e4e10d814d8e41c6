/**
 * Centroidal dynamics, written once over any field (issue 32): the robot's momentum about its
 * centre of mass G, in world (frame 0) axes, as Pinocchio's ccrba and dccrba give it (Orin &
 * Goswami 2008; Orin, Goswami & Lee 2013):
 *
 *   h_G = A_G(q) v = [l; k_G],   A_G (6 × nv),   ḣ_G = A_G v̇ + Ȧ_G v.
 *
 * Column (i, a) of A_G is the momentum of the composite body below link i (Ic_i, about O_i in
 * link i's axes: composite-rigid-body.ts) moving with joint i's unit motion u_a: the wrench
 * (f, n) = Ic_i u_a (unitWrench), turned to world axes and moved to G:
 *
 *   l = ⁰R_i f,   k_G = ⁰R_i n + (⁰p_i − c) × l.
 *
 * Ȧ_G v is ḣ_G at v̇ = 0 without gravity: the sum of every body's rate of momentum (the
 * Newton-Euler wrench of its motion at q̈ = 0, about O_i: f = M v̇ + U MS, n = J ω̇ + ω × J ω +
 * MS × v̇), moved to G the same way (the rate of the momentum about the moving centre of mass
 * is the net wrench about it). The composite inertia I_G is the whole robot's about G, world
 * axes; the mass and c come from the roots' composite bodies.
 */
import type { TrigField } from '../spatial/field';
import {
  addBodies,
  bodyAtOrigin,
  inertiaAboutCom,
  moveBody,
  type BodyAtOrigin,
} from '../spatial/inertia';
import { rigidMatrix } from '../spatial/rigid-motion';
import { vec3Ops, type Mat3, type Vec3 } from '../spatial/vec3';
import { coordinatesOf } from '../model/coordinates';
import { compositeBodies, unitWrench } from './composite-rigid-body';
import { motionsWithoutAcceleration, treeKinematics } from './frame-kinematics';
import type { NewtonEulerLink } from './newton-euler';

export interface Centroidal<T> {
  readonly mass: T;
  /** the centre of mass, world */
  readonly com: Vec3<T>;
  /** 6 × nv, rows [l; k_G] */
  readonly Ag: T[][];
  /** A_G v */
  readonly hg: T[];
  /** Ȧ_G v */
  readonly dAgV: T[];
  /** the inertia about G, world axes (the rotational block of Pinocchio's Ig) */
  readonly Ig: Mat3<T>;
}

export function centroidal<T>(
  F: TrigField<T>,
  links: readonly NewtonEulerLink<T>[],
  q: ArrayLike<T>,
  v: ArrayLike<T>,
): Centroidal<T> {
  const V = vec3Ops(F);
  const at = coordinatesOf(links);
  const kin = treeKinematics(F, links, q);
  const joints = kin.joints;
  const composite = compositeBodies(F, links, joints);
  let whole: BodyAtOrigin<T> | undefined;
  links.forEach((l, i) => {
    if (l.parent >= 0) return;
    const b = moveBody(F, composite[i]!, kin.poses[i]!.R, kin.poses[i]!.p);
    whole = whole ? addBodies(F, whole, b) : b;
  });
  const body = whole!;
  const c = V.scale(body.MS, F.div(F.one, body.M));
  /** (f, n) about O_i in link i's axes → [l; k_G] */
  const toG = (i: number, f: Vec3<T>, n: Vec3<T>): T[] => {
    const { R, p } = kin.poses[i]!;
    const l = V.apply(R, f);
    return [...l, ...V.add(V.apply(R, n), V.cross(V.sub(p, c), l))];
  };
  const columns: T[][] = new Array(at.nv);
  links.forEach((_, i) =>
    joints[i]!.unitMotions().forEach((u, a) => {
      const [f, n] = unitWrench(F, composite[i]!, u);
      columns[at.iv[i]! + a] = toG(i, f, n);
    }),
  );
  const Ag = [0, 1, 2, 3, 4, 5].map((r) => columns.map((col) => col[r]!));
  const hg = Ag.map((row) => row.reduce((s, x, k) => F.add(s, F.mul(x, v[k]!)), F.zero));
  const motions = motionsWithoutAcceleration(F, kin, v);
  let dAgV = new Array<T>(6).fill(F.zero);
  links.forEach((l, i) => {
    const b = l.body;
    const own = b.kind === 'origin' ? b.body : bodyAtOrigin(F, b.mass, b.com, b.inertiaCom);
    const { w, dw, acc } = motions[i]!;
    const f = V.add(V.scale(acc, own.M), V.apply(rigidMatrix(F, dw, w), own.MS));
    const n = V.add(V.add(V.apply(own.J, dw), V.cross(w, V.apply(own.J, w))), V.cross(own.MS, acc));
    dAgV = toG(i, f, n).map((x, k) => F.add(dAgV[k]!, x));
  });
  return { mass: body.M, com: c, Ag, hg, dAgV, Ig: inertiaAboutCom(F, body.MS, c, body.J) };
}
