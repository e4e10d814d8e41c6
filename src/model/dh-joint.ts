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
import { rigid, type Motion } from '../spatial/rigid-motion';
import { rotationXZ, rotationZX, type Rotation } from '../spatial/rotation';
import { vec3Ops, type Vec3, type Vec3Ops } from '../spatial/vec3';
import type { JointAt, JointModel, JointType, UnitMotion } from './joint-model';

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
    const ns = F.neg(s);
    const nc = F.neg(c);
    const turn = ((k % 4) + 4) % 4;
    const [sinT, cosT] =
      turn === 0 ? [s, c] : turn === 1 ? [c, ns] : turn === 2 ? [ns, nc] : [nc, s];
    return { sinT, cosT, d: row.d };
  }
  const th = F.add(q, row.theta);
  return { sinT: F.sin(th), cosT: F.cos(th), d: row.d };
}

/** A standard DH joint at q (a class: the numeric recursion makes one per joint per call). */
class StandardDhAt<T> implements JointAt<T> {
  readonly R: Rotation<T>;
  private readonly sinT: T;
  private readonly cosT: T;
  private readonly d: T;
  private readonly sa: T;
  private readonly ca: T;
  /** O_{i−1} → O_i in frame i, made when first asked for */
  private offset: Vec3<T> | undefined;

  constructor(
    private readonly F: TrigField<T>,
    private readonly V: Vec3Ops<T>,
    private readonly row: DhRow<T>,
    q: T,
  ) {
    const { sinT, cosT, d } = jointTrig(F, row, q);
    this.sinT = sinT;
    this.cosT = cosT;
    this.d = d;
    this.sa = F.sin(row.alpha);
    this.ca = F.cos(row.alpha);
    this.R = rotationZX(F, sinT, cosT, this.sa, this.ca);
  }

  private offsetOf(): Vec3<T> {
    const { F } = this;
    return (this.offset ??= [this.row.a, F.mul(this.d, this.sa), F.mul(this.d, this.ca)]);
  }

  translation(): Vec3<T> {
    const { F, row } = this;
    return [F.mul(row.a, this.cosT), F.mul(row.a, this.sinT), this.d];
  }

  unitMotions(): UnitMotion<T>[] {
    const { F, V } = this;
    // z_{i−1} in frame i; a turn about it through O_{i−1} moves O_i by z × (O_i − O_{i−1})
    const z = this.R.applyT([F.zero, F.zero, F.one]);
    return [this.row.type === 'R' ? { w: z, v: V.cross(z, this.offsetOf()) } : { w: V.zero, v: z }];
  }

  motion({ w, dw, acc }: Motion<T>, qds: ArrayLike<T>, qdds: ArrayLike<T>, iv: number): Motion<T> {
    const { F, V, R } = this;
    const qd = qds[iv]!;
    const qdd = qdds[iv]!;
    const p = this.offsetOf();
    if (this.row.type === 'R') {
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
    const u: Vec3<T> = [F.zero, this.sa, this.ca]; // z_{i−1} in frame i
    const acci = V.add(
      V.add(R.applyT([acc[0], acc[1], F.add(acc[2], qdd)]), rigid(F, dwi, wi, p)),
      V.scale(V.cross(wi, u), F.mul(F.constant(2), qd)),
    );
    return { w: wi, dw: dwi, acc: acci };
  }

  project(f: Vec3<T>, n: Vec3<T>): { tau: T[]; moment: Vec3<T> } {
    const { F, V } = this;
    // about O_{i−1}, still in frame i; the joint axis z_{i−1} is (0, sin α, cos α) here
    const moment = V.add(n, V.cross(this.offsetOf(), f));
    const along = this.row.type === 'R' ? moment : f;
    return { tau: [F.add(F.mul(this.sa, along[1]), F.mul(this.ca, along[2]))], moment };
  }

  addTo(fSum: Vec3<T>, nSum: Vec3<T>, f: Vec3<T>, moment: Vec3<T>): [Vec3<T>, Vec3<T>] {
    const { V } = this;
    return [V.add(fSum, this.R.apply(f)), V.add(nSum, this.R.apply(moment))];
  }
}

export function standardDhJoint<T>(F: TrigField<T>, row: DhRow<T>): JointModel<T> {
  const V = vec3Ops(F);
  return { type: row.type, nq: 1, nv: 1, at: (q, iq) => new StandardDhAt(F, V, row, q[iq]!) };
}

export function modifiedDhJoint<T>(F: TrigField<T>, row: DhRow<T>): JointModel<T> {
  const V = vec3Ops(F);
  return {
    type: row.type,
    nq: 1,
    nv: 1,
    at(q, iq) {
      const { sinT, cosT, d } = jointTrig(F, row, q[iq]!);
      const sa = F.sin(row.alpha);
      const ca = F.cos(row.alpha);
      const R = rotationXZ(F, sinT, cosT, sa, ca);
      const p: Vec3<T> = [row.a, F.neg(F.mul(sa, d)), F.mul(ca, d)];
      return new FrameJointAt(F, V, row.type, R, p);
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
  return new FrameJointAt(F, vec3Ops(F), type, R, p, axis);
}

class FrameJointAt<T> implements JointAt<T> {
  constructor(
    private readonly F: TrigField<T>,
    private readonly V: Vec3Ops<T>,
    private readonly type: JointType,
    readonly R: Rotation<T>,
    private readonly p: Vec3<T>,
    private readonly axis?: Vec3<T>,
  ) {}

  translation(): Vec3<T> {
    return this.p;
  }

  unitMotions(): UnitMotion<T>[] {
    const { F } = this;
    const k: Vec3<T> = this.axis ?? [F.zero, F.zero, F.one];
    const zero = this.V.zero;
    return [this.type === 'R' ? { w: k, v: zero } : { w: zero, v: k }];
  }

  motion({ w, dw, acc }: Motion<T>, qds: ArrayLike<T>, qdds: ArrayLike<T>, iv: number): Motion<T> {
    const { F, V, R, type, axis } = this;
    const qd = qds[iv]!;
    const qdd = qdds[iv]!;
    const ap = V.add(acc, rigid(F, dw, w, this.p));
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
        dw: [F.add(dwr[0], F.mul(wr[1], qd)), F.sub(dwr[1], F.mul(wr[0], qd)), F.add(dwr[2], qdd)],
        acc: a0,
      };
    const two = F.mul(F.constant(2), qd);
    return {
      w: wr,
      dw: dwr,
      acc: [F.add(a0[0], F.mul(wr[1], two)), F.sub(a0[1], F.mul(wr[0], two)), F.add(a0[2], qdd)],
    };
  }

  project(f: Vec3<T>, n: Vec3<T>): { tau: T[]; moment: Vec3<T> } {
    const along = this.type === 'R' ? n : f;
    return { tau: [this.axis ? this.V.dot(along, this.axis) : along[2]], moment: n };
  }

  addTo(fSum: Vec3<T>, nSum: Vec3<T>, f: Vec3<T>, moment: Vec3<T>): [Vec3<T>, Vec3<T>] {
    const { V } = this;
    const fr = this.R.apply(f);
    return [V.add(fSum, fr), V.add(V.add(nSum, this.R.apply(moment)), V.cross(this.p, fr))];
  }
}
