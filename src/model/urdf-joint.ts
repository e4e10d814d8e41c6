/**
 * The urdf joint (model/joint-model.ts; robot/types.ts's JointOrigin): the link frame is
 * the joint frame,
 *   T_{i−1,i}(q) = Trans(xyz) · F · Rot(k, q)   (revolute, F = Rz(yaw) Ry(pitch) Rx(roll))
 *   T_{i−1,i}(q) = Trans(xyz) · F · Trans(k q)  (prismatic),
 * so R = F·Rot(k, q) or F, and O_{i−1} → O_i in frame i − 1 is xyz or xyz + F k q.
 * Rodrigues, applied to a vector:
 *   Rot(k, q) v = cos q·v + sin q·(k × v) + (1 − cos q)(k·v) k,  Rot(k, q)ᵀ: sin q → −sin q,
 * and about a coordinate axis (URDF's usual `0 0 1`) the elementary rotation instead.
 * It steps as a modified DH joint does, about k instead of z (dh-joint.ts).
 */
import type { TrigField } from '../spatial/field';
import { axisRotation, composed, matrixRotation, type Rotation } from '../spatial/rotation';
import { vec3Ops, type Mat3, type Vec3 } from '../spatial/vec3';
import { jointAtItsFrame } from './dh-joint';
import type { JointModel, JointType } from './joint-model';

/** A urdf joint's scalars: xyz, F = Rz(yaw) Ry(pitch) Rx(roll), the unit axis k. */
export interface UrdfOrigin<T> {
  readonly xyz: Vec3<T>;
  readonly F: Mat3<T>;
  readonly axis: Vec3<T>;
}

/** Rot(k, q) v by Rodrigues' formula, after or before the fixed rotation (see the header). */
class Rodrigues<T> implements Rotation<T> {
  private readonly versine: T;
  constructor(
    private readonly F: TrigField<T>,
    private readonly fixed: Rotation<T>,
    private readonly k: Vec3<T>,
    private readonly s: T,
    private readonly c: T,
  ) {
    this.versine = F.sub(F.one, c);
  }
  private turn(v: Vec3<T>, sin: T): Vec3<T> {
    const { F, k } = this;
    const V = vec3Ops(F);
    return V.add(
      V.add(V.scale(v, this.c), V.scale(V.cross(k, v), sin)),
      V.scale(k, F.mul(this.versine, V.dot(k, v))),
    );
  }
  apply(v: Vec3<T>): Vec3<T> {
    return this.fixed.apply(this.turn(v, this.s));
  }
  applyT(v: Vec3<T>): Vec3<T> {
    return this.turn(this.fixed.applyT(v), this.F.neg(this.s));
  }
}

/**
 * The joint's frame at q: R and O_{i−1} → O_i in frame i − 1. `along`: the coordinate axis
 * k is, if it is one (coordinateAxis).
 */
function urdfFrame<T>(
  F: TrigField<T>,
  origin: UrdfOrigin<T>,
  type: JointType,
  q: T,
  along: { axis: 0 | 1 | 2; sign: 1 | -1 } | undefined,
): { R: Rotation<T>; p: Vec3<T> } {
  const V = vec3Ops(F);
  const { xyz, axis: k } = origin;
  const fixed = matrixRotation(F, origin.F);
  if (type === 'P') return { R: fixed, p: V.add(xyz, V.scale(fixed.apply(k), q)) };
  const s = F.sin(q);
  const c = F.cos(q);
  // about ±e_x, ±e_y or ±e_z: the elementary rotation (Rodrigues' terms cancel only in value)
  if (along)
    return {
      R: composed(fixed, axisRotation(F, along.axis, along.sign < 0 ? F.neg(s) : s, c)),
      p: xyz,
    };
  return { R: new Rodrigues(F, fixed, k, s, c), p: xyz };
}

/** k as ±e_x, ±e_y or ±e_z, when its entries are known to be (0, 0, ±1) in some order. */
function coordinateAxis<T>(
  F: TrigField<T>,
  k: Vec3<T>,
): { axis: 0 | 1 | 2; sign: 1 | -1 } | undefined {
  const x = k.map((e) => F.known?.(e));
  if (x.some((e) => e === undefined)) return undefined;
  const at = x.findIndex((e) => Math.abs(e!) === 1);
  if (at < 0 || x.some((e, i) => i !== at && e !== 0)) return undefined;
  return { axis: at as 0 | 1 | 2, sign: x[at]! > 0 ? 1 : -1 };
}

export function urdfJoint<T>(
  F: TrigField<T>,
  type: JointType,
  origin: UrdfOrigin<T>,
): JointModel<T> {
  const along = coordinateAxis(F, origin.axis);
  return {
    type,
    nq: 1,
    nv: 1,
    at(q, iq) {
      const { R, p } = urdfFrame(F, origin, type, q[iq]!, along);
      return jointAtItsFrame(F, type, R, p, origin.axis);
    },
  };
}

/** URDF's rpy: R = Rz(yaw) Ry(pitch) Rx(roll), multiplied out (quarter turns fold on a DAG). */
export function rpyMatrix<T>(F: TrigField<T>, [roll, pitch, yaw]: Vec3<T>): Mat3<T> {
  const [cr, sr, cp, sp, cy, sy] = [
    F.cos(roll),
    F.sin(roll),
    F.cos(pitch),
    F.sin(pitch),
    F.cos(yaw),
    F.sin(yaw),
  ];
  const m = (a: T, b: T) => F.mul(a, b);
  return [
    [m(cy, cp), F.sub(m(m(cy, sp), sr), m(sy, cr)), F.add(m(m(cy, sp), cr), m(sy, sr))],
    [m(sy, cp), F.add(m(m(sy, sp), sr), m(cy, cr)), F.sub(m(m(sy, sp), cr), m(cy, sr))],
    [F.neg(sp), m(cp, sr), m(cp, cr)],
  ];
}
