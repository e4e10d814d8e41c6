/**
 * The Denavit-Hartenberg joints (model/joint-model.ts).
 *
 * Standard DH (Paul 1981; Fu, Gonzalez & Lee 1987 §3.3): frame i from frame i − 1 by
 *   A_i = Rz(θ_i) Tz(d_i) Tx(a_i) Rx(α_i),
 * joint i turning about or sliding along z_{i−1} through O_{i−1}. The outward step works in
 * frame i − 1 and rotates into frame i; O_{i−1} → O_i in frame i is (a, d sin α, d cos α).
 *
 * Modified DH (Craig 2005 §3.4, §6.5; Khalil & Kleinfinger 1986): frame i from frame i − 1 by
 *   A_i = Rx(α_{i−1}) Tx(a_{i−1}) Rz(θ_i) Tz(d_i),
 * joint i about or along z_i through O_i; O_{i−1} → O_i in frame i − 1 is
 * (a, −sin α d, cos α d). The urdf joint (urdf-joint.ts) steps as this one does.
 *
 * θ = θ0 + q (revolute) or d = d0 + q (prismatic). With θ0 a multiple of π/2,
 * sin(q + kπ/2) and cos(q + kπ/2) are sin q and cos q with signs.
 */
import { quarterTurns } from '../robot/to-poly';
import type { TrigField } from '../spatial/field';
import { rigid } from '../spatial/rigid-motion';
import { rotationXZ, rotationZX, type Rotation } from '../spatial/rotation';
import { vec3Ops, type Vec3 } from '../spatial/vec3';
import type { JointAt, JointModel, JointType } from './joint-model';

/** A DH row's scalars. For modified DH, alpha and a are α_{i−1} and a_{i−1}. */
export interface DhRow<T> {
  readonly type: JointType;
  readonly theta: T;
  readonly d: T;
  readonly a: T;
  readonly alpha: T;
}

/** sin θ, cos θ and d of a joint at q: θ = θ0 + q (R) or d = d0 + q (P). */
export function jointTrig<T>(F: TrigField<T>, row: DhRow<T>, q: T): { sinT: T; cosT: T; d: T } {
  if (row.type === 'P')
    return { sinT: F.sin(row.theta), cosT: F.cos(row.theta), d: F.add(row.d, q) };
  const th0 = F.known?.(row.theta);
  const k = th0 === undefined ? undefined : quarterTurns(th0);
  if (k !== undefined) {
    const s = F.sin(q);
    const c = F.cos(q);
    const turns = [
      [s, c],
      [c, F.neg(s)],
      [F.neg(s), F.neg(c)],
      [F.neg(c), s],
    ][((k % 4) + 4) % 4]!;
    return { sinT: turns[0]!, cosT: turns[1]!, d: row.d };
  }
  const th = F.add(q, row.theta);
  return { sinT: F.sin(th), cosT: F.cos(th), d: row.d };
}

export function standardDhJoint<T>(F: TrigField<T>, row: DhRow<T>): JointModel<T> {
  const V = vec3Ops(F);
  return {
    type: row.type,
    at(q) {
      const { sinT, cosT, d } = jointTrig(F, row, q);
      const sa = F.sin(row.alpha);
      const ca = F.cos(row.alpha);
      const R = rotationZX(F, sinT, cosT, sa, ca);
      let offset: Vec3<T> | undefined; // O_{i−1} → O_i in frame i
      const offsetOf = () => (offset ??= [row.a, F.mul(d, sa), F.mul(d, ca)]);
      const joint: JointAt<T> = {
        R,
        translation: () => [F.mul(row.a, cosT), F.mul(row.a, sinT), d],
        unitMotion() {
          // z_{i−1} in frame i; a turn about it through O_{i−1} moves O_i by z × (O_i − O_{i−1})
          const z = R.applyT([F.zero, F.zero, F.one]);
          return row.type === 'R' ? { w: z, v: V.cross(z, offsetOf()) } : { w: V.zero, v: z };
        },
        motion({ w, dw, acc }, qd, qdd) {
          const p = offsetOf();
          if (row.type === 'R') {
            const wp: Vec3<T> = [w[0], w[1], F.add(w[2], qd)];
            // ω̇ + z q̈ + ω × z q̇
            const dwp: Vec3<T> = [
              F.add(dw[0], F.mul(w[1], qd)),
              F.sub(dw[1], F.mul(w[0], qd)),
              F.add(dw[2], qdd),
            ];
            const wi = R.applyT(wp);
            const dwi = R.applyT(dwp);
            return { w: wi, dw: dwi, acc: V.add(R.applyT(acc), rigid(F, dwi, wi, p)) };
          }
          const wi = R.applyT(w);
          const dwi = R.applyT(dw);
          const u: Vec3<T> = [F.zero, sa, ca]; // z_{i−1} in frame i
          const acci = V.add(
            V.add(R.applyT([acc[0], acc[1], F.add(acc[2], qdd)]), rigid(F, dwi, wi, p)),
            V.scale(V.cross(wi, u), F.mul(F.constant(2), qd)),
          );
          return { w: wi, dw: dwi, acc: acci };
        },
        project(f, n) {
          // about O_{i−1}, still in frame i; the joint axis z_{i−1} is (0, sin α, cos α) here
          const moment = V.add(n, V.cross(offsetOf(), f));
          const along = row.type === 'R' ? moment : f;
          return { tau: F.add(F.mul(sa, along[1]), F.mul(ca, along[2])), moment };
        },
        addTo: (fSum, nSum, f, moment) => [V.add(fSum, R.apply(f)), V.add(nSum, R.apply(moment))],
      };
      return joint;
    },
  };
}

export function modifiedDhJoint<T>(F: TrigField<T>, row: DhRow<T>): JointModel<T> {
  return {
    type: row.type,
    at(q) {
      const { sinT, cosT, d } = jointTrig(F, row, q);
      const sa = F.sin(row.alpha);
      const ca = F.cos(row.alpha);
      const R = rotationXZ(F, sinT, cosT, sa, ca);
      const p: Vec3<T> = [row.a, F.neg(F.mul(sa, d)), F.mul(ca, d)];
      return jointAtItsFrame(F, row.type, R, p);
    },
  };
}

/**
 * A joint at its link's frame (modified DH, urdf), turning about or sliding along k in
 * frame i (z_i when `axis` is absent), with O_{i−1} → O_i = p in frame i − 1:
 *   R: ω = Rᵀω + q̇ k,  ω̇ = Rᵀω̇ + q̈ k + Rᵀω × q̇ k,  v̇ = Rᵀ ap
 *   P: ω = Rᵀω,  ω̇ = Rᵀω̇,  v̇ = Rᵀ ap + 2 Rᵀω × q̇ k + q̈ k
 * with ap = v̇_{i−1} + ω̇ × p + ω × (ω × p), the acceleration of O_i in frame i − 1.
 */
export function jointAtItsFrame<T>(
  F: TrigField<T>,
  type: JointType,
  R: Rotation<T>,
  p: Vec3<T>,
  axis?: Vec3<T>,
): JointAt<T> {
  const V = vec3Ops(F);
  return {
    R,
    translation: () => p,
    unitMotion() {
      const k: Vec3<T> = axis ?? [F.zero, F.zero, F.one];
      return type === 'R' ? { w: k, v: V.zero } : { w: V.zero, v: k };
    },
    motion({ w, dw, acc }, qd, qdd) {
      const ap = V.add(acc, rigid(F, dw, w, p));
      const wr = R.applyT(w);
      const dwr = R.applyT(dw);
      const a0 = R.applyT(ap);
      if (axis) {
        if (type === 'R')
          return {
            w: V.add(wr, V.scale(axis, qd)),
            dw: V.add(V.add(dwr, V.scale(axis, qdd)), V.scale(V.cross(wr, axis), qd)),
            acc: a0,
          };
        return {
          w: wr,
          dw: dwr,
          acc: V.add(
            V.add(a0, V.scale(V.cross(wr, axis), F.mul(F.constant(2), qd))),
            V.scale(axis, qdd),
          ),
        };
      }
      if (type === 'R')
        return {
          w: [wr[0], wr[1], F.add(wr[2], qd)],
          dw: [
            F.add(dwr[0], F.mul(wr[1], qd)),
            F.sub(dwr[1], F.mul(wr[0], qd)),
            F.add(dwr[2], qdd),
          ],
          acc: a0,
        };
      const two = F.mul(F.constant(2), qd);
      return {
        w: wr,
        dw: dwr,
        acc: [F.add(a0[0], F.mul(wr[1], two)), F.sub(a0[1], F.mul(wr[0], two)), F.add(a0[2], qdd)],
      };
    },
    project(f, n) {
      const along = type === 'R' ? n : f;
      return { tau: axis ? V.dot(along, axis) : along[2], moment: n };
    },
    addTo(fSum, nSum, f, moment) {
      const fr = R.apply(f);
      return [V.add(fSum, fr), V.add(V.add(nSum, R.apply(moment)), V.cross(p, fr))];
    },
  };
}
