/**
 * The free-flyer joint (issue 32): six degrees of freedom, a floating base's joint to the
 * world, as Pinocchio's JointModelFreeFlyer so that one can be swapped for the other:
 *
 *   q = [x y z, qx qy qz qw]  (nq = 7): the link origin in the parent's frame and its axes as a
 *                             unit quaternion, R = R(q) (Eigen's toRotationMatrix, not
 *                             normalized here: the callers check |q| = 1);
 *   v = [v; ω]                (nv = 6): the origin's velocity and the angular velocity
 *                             relative to the parent, both in the link's axes;
 *   a = v̇ (the same components' rates), and τ = [f; n] = Sᵀ (f, n), S = I₆.
 *
 * With the parent moving (ω_p, ω̇_p, v̇_p of its origin, its axes) and p its origin → O_i,
 * the link's classical motion, in its axes:
 *
 *   ω   = Rᵀω_p + ω_r
 *   ω̇   = Rᵀω̇_p + (Rᵀω_p) × ω_r + ω̇_r
 *   v̇_O = Rᵀ(v̇_p + ω̇_p × p + ω_p × (ω_p × p)) + v̇_r + ω_r × v_r + 2 (Rᵀω_p) × v_r
 *
 * (the time derivative of O_i's velocity v_p + ω_p × p + R v_r in the moving parent frame;
 * Featherstone 2008 §4.4; with the world as parent, ω = ω_r and v̇_O = Rᵀ(−g) + v̇_r + ω_r × v_r,
 * the classical acceleration from Pinocchio's spatial a = [v̇_r; ω̇_r]).
 */
import type { TrigField } from '../spatial/field';
import { rigid, type Motion } from '../spatial/rigid-motion';
import { matrixRotation, type Rotation } from '../spatial/rotation';
import { vec3Ops, type Mat3, type Vec3, type Vec3Ops } from '../spatial/vec3';
import type { JointAt, JointModel, UnitMotion } from './joint-model';

/** R of the quaternion (x, y, z, w), as Eigen computes it: exact for a unit quaternion. */
export function quaternionMatrix<T>(F: TrigField<T>, x: T, y: T, z: T, w: T): Mat3<T> {
  const two = F.constant(2);
  const m = (a: T, b: T) => F.mul(two, F.mul(a, b));
  const [xx, yy, zz, xy, xz, yz, wx, wy, wz] = [
    m(x, x),
    m(y, y),
    m(z, z),
    m(x, y),
    m(x, z),
    m(y, z),
    m(w, x),
    m(w, y),
    m(w, z),
  ];
  const one = F.one;
  return [
    [F.sub(one, F.add(yy, zz)), F.sub(xy, wz), F.add(xz, wy)],
    [F.add(xy, wz), F.sub(one, F.add(xx, zz)), F.sub(yz, wx)],
    [F.sub(xz, wy), F.add(yz, wx), F.sub(one, F.add(xx, yy))],
  ];
}

class FreeFlyerAt<T> implements JointAt<T> {
  readonly R: Rotation<T>;
  private readonly p: Vec3<T>;
  constructor(
    private readonly F: TrigField<T>,
    private readonly V: Vec3Ops<T>,
    q: ArrayLike<T>,
    iq: number,
  ) {
    this.p = [q[iq]!, q[iq + 1]!, q[iq + 2]!];
    this.R = matrixRotation(F, quaternionMatrix(F, q[iq + 3]!, q[iq + 4]!, q[iq + 5]!, q[iq + 6]!));
  }

  translation(): Vec3<T> {
    return this.p;
  }

  unitMotions(): UnitMotion<T>[] {
    const { F, V } = this;
    const e = (k: number): Vec3<T> => [0, 1, 2].map((j) => (j === k ? F.one : F.zero)) as never;
    return [
      ...[0, 1, 2].map((k) => ({ w: V.zero, v: e(k) })),
      ...[0, 1, 2].map((k) => ({ w: e(k), v: V.zero })),
    ];
  }

  motion(parent: Motion<T>, qd: ArrayLike<T>, qdd: ArrayLike<T>, iv: number): Motion<T> {
    const { F, V, R, p } = this;
    const slice = (x: ArrayLike<T>, k: number): Vec3<T> => [x[k]!, x[k + 1]!, x[k + 2]!];
    const [vr, wr, dvr, dwr] = [
      slice(qd, iv),
      slice(qd, iv + 3),
      slice(qdd, iv),
      slice(qdd, iv + 3),
    ];
    const wp = R.applyT(parent.w);
    const w = V.add(wp, wr);
    const dw = V.add(V.add(R.applyT(parent.dw), V.cross(wp, wr)), dwr);
    const carried = R.applyT(V.add(parent.acc, rigid(F, parent.dw, parent.w, p)));
    const relative = V.add(dvr, V.cross(wr, vr));
    const coriolis = V.scale(V.cross(wp, vr), F.constant(2));
    return { w, dw, acc: V.add(V.add(carried, relative), coriolis) };
  }

  project(f: Vec3<T>, n: Vec3<T>): { tau: T[]; moment: Vec3<T> } {
    return { tau: [...f, ...n], moment: n };
  }

  addTo(fSum: Vec3<T>, nSum: Vec3<T>, f: Vec3<T>, moment: Vec3<T>): [Vec3<T>, Vec3<T>] {
    const { V } = this;
    const fr = this.R.apply(f);
    return [V.add(fSum, fr), V.add(V.add(nSum, this.R.apply(moment)), V.cross(this.p, fr))];
  }
}

export function freeFlyerJoint<T>(F: TrigField<T>): JointModel<T> {
  const V = vec3Ops(F);
  return { type: 'free', nq: 7, nv: 6, at: (q, iq) => new FreeFlyerAt(F, V, q, iq) };
}
