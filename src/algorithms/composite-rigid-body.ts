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
import type { JointAt } from '../model/joint-model';
import type { NewtonEulerLink } from './newton-euler';

/** M (n × n, rows) at q; entries of joints on different branches are F.zero. */
export function compositeMassMatrix<T>(
  F: TrigField<T>,
  links: readonly NewtonEulerLink<T>[],
  q: ArrayLike<T>,
): T[][] {
  const V = vec3Ops(F);
  const n = links.length;
  const joints: JointAt<T>[] = links.map((l, i) => l.joint.at(q[i]!));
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
  const M: T[][] = Array.from({ length: n }, () => new Array<T>(n).fill(F.zero));
  for (let i = 0; i < n; i++) {
    const { M: mass, MS, J } = composite[i]!;
    const { w, v } = joints[i]!.unitMotion();
    let f: Vec3<T> = V.add(V.scale(v, mass), V.cross(w, MS));
    let m: Vec3<T> = V.add(V.apply(J, w), V.cross(MS, v));
    for (let j = i; j >= 0; j = links[j]!.parent) {
      const { tau, moment } = joints[j]!.project(f, m);
      if (j === i) M[i]![i] = F.add(tau, links[i]!.Ia);
      else M[i]![j] = M[j]![i] = tau;
      if (links[j]!.parent >= 0) [f, m] = joints[j]!.addTo(V.zero, V.zero, f, moment);
    }
  }
  return M;
}
