/**
 * The mass matrix by composite rigid bodies, written once over any field (Walker & Orin
 * 1982, method 3; Featherstone 2008 §6.2, CRBA, for trees). The exact route has its own,
 * on canonical polynomials (dynamics/composite-inertia.ts); this one serves doubles and DAG
 * nodes on the joint models (model/joint-model.ts).
 *
 * Each link's composite body, the link and every link below it, about its frame origin in
 * its axes (spatial/inertia.ts's moveBody carries a child's into its parent):
 *
 *   Ic_i = I_i + Σ_{c child of i} (R_c, p_c) · Ic_c
 *
 * Joint i's unit motion (ω, v at O_i; joint-model.ts unitMotion) meets it with the wrench
 *
 *   f = M v + ω × MS,   n = J ω + MS × v   (about O_i),
 *
 * the force that moves the composite body so; M_ii is joint i's share of it (+ Ia_i), and the
 * wrench handed down through the joints to the root gives M_ji for every ancestor j (the
 * entries for joints on other branches are zero).
 */
import type { TrigField } from '../spatial/field';
import { addBodies, bodyAtOrigin, moveBody, type BodyAtOrigin } from '../spatial/inertia';
import { rotationMatrix } from '../spatial/rotation';
import { vec3Ops, type Vec3 } from '../spatial/vec3';
import { coordinatesOf } from '../model/coordinates';
import type { JointAt, UnitMotion } from '../model/joint-model';
import type { NewtonEulerLink } from './newton-euler';

/** The joints at q, each reading its own coordinates. */
export function jointsAt<T>(links: readonly NewtonEulerLink<T>[], q: ArrayLike<T>): JointAt<T>[] {
  const at = coordinatesOf(links);
  return links.map((l, i) => l.joint.at(q, at.iq[i]!));
}

/** The composite bodies Ic_i (about O_i, link i's axes) of the links with their joints at q. */
export function compositeBodies<T>(
  F: TrigField<T>,
  links: readonly NewtonEulerLink<T>[],
  joints: readonly JointAt<T>[],
): BodyAtOrigin<T>[] {
  const n = links.length;
  const own = links.map((l): BodyAtOrigin<T> => {
    const b = l.body;
    return b.kind === 'origin' ? b.body : bodyAtOrigin(F, b.mass, b.com, b.inertiaCom);
  });
  const composite: BodyAtOrigin<T>[] = new Array(n);
  for (let i = n - 1; i >= 0; i--) {
    let body = own[i]!;
    for (let c = i + 1; c < n; c++)
      if (links[c]!.parent === i) {
        const R = rotationMatrix(F, joints[c]!.R);
        body = addBodies(F, body, moveBody(F, composite[c]!, R, joints[c]!.translation()));
      }
    composite[i] = body;
  }
  return composite;
}

/**
 * The wrench (f, n about O_i, link i's axes) that moves a composite body with the unit
 * motion u: f = M v + ω × MS, n = J ω + MS × v (its spatial momentum).
 */
export function unitWrench<T>(
  F: TrigField<T>,
  { M: mass, MS, J }: BodyAtOrigin<T>,
  { w, v }: UnitMotion<T>,
): [Vec3<T>, Vec3<T>] {
  const V = vec3Ops(F);
  return [V.add(V.scale(v, mass), V.cross(w, MS)), V.add(V.apply(J, w), V.cross(MS, v))];
}

/** M (nv × nv, rows) at q; entries of joints on different branches are F.zero. */
export function compositeMassMatrix<T>(
  F: TrigField<T>,
  links: readonly NewtonEulerLink<T>[],
  q: ArrayLike<T>,
): T[][] {
  const V = vec3Ops(F);
  const at = coordinatesOf(links);
  const joints = jointsAt(links, q);
  const composite = compositeBodies(F, links, joints);
  const nv = at.nv;
  const M: T[][] = Array.from({ length: nv }, () => new Array<T>(nv).fill(F.zero));
  links.forEach((li, i) => {
    joints[i]!.unitMotions().forEach((u, a) => {
      const r = at.iv[i]! + a;
      let [f, m] = unitWrench(F, composite[i]!, u);
      for (let j = i; j >= 0; j = links[j]!.parent) {
        const { tau, moment } = joints[j]!.project(f, m);
        const c0 = at.iv[j]!;
        tau.forEach((t, b) => {
          const c = c0 + b;
          if (c === r) M[r]![r] = F.add(t, li.Ia);
          else if (c < r || j !== i) M[r]![c] = M[c]![r] = t;
        });
        if (links[j]!.parent >= 0) [f, m] = joints[j]!.addTo(V.zero, V.zero, f, moment);
      }
    });
  });
  return M;
}
