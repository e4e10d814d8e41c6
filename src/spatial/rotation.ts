/**
 * Rotations as the maps they are, R v and Rᵀ v, over any field (field.ts). A joint's
 * rotation is applied as its elementary factors (Rz(θ) Rx(α) for standard DH, Rx(α) Rz(θ)
 * for modified DH, F·Rot(k, q) for a urdf joint) rather than as a multiplied-out matrix:
 * with a twist of a quarter turn, Rx is a signed permutation and costs nothing on a DAG.
 */
import type { Field } from './field';
import type { Mat3, Vec3 } from './vec3';
import { vec3Ops } from './vec3';

export interface Rotation<T> {
  /** R v */
  apply(v: Vec3<T>): Vec3<T>;
  /** Rᵀ v */
  applyT(v: Vec3<T>): Vec3<T>;
}

/** Rz(θ) v (or Rzᵀ v), with s = sin θ, c = cos θ. */
export function rotZ<T>(F: Field<T>, s: T, c: T, v: Vec3<T>, transpose: boolean): Vec3<T> {
  return transpose
    ? [F.add(F.mul(c, v[0]), F.mul(s, v[1])), F.sub(F.mul(c, v[1]), F.mul(s, v[0])), v[2]]
    : [F.sub(F.mul(c, v[0]), F.mul(s, v[1])), F.add(F.mul(s, v[0]), F.mul(c, v[1])), v[2]];
}

/** Rx(α) v (or Rxᵀ v), with s = sin α, c = cos α. */
export function rotX<T>(F: Field<T>, s: T, c: T, v: Vec3<T>, transpose: boolean): Vec3<T> {
  return transpose
    ? [v[0], F.add(F.mul(c, v[1]), F.mul(s, v[2])), F.sub(F.mul(c, v[2]), F.mul(s, v[1]))]
    : [v[0], F.sub(F.mul(c, v[1]), F.mul(s, v[2])), F.add(F.mul(s, v[1]), F.mul(c, v[2]))];
}

/** Ry(β) v (or Ryᵀ v), with s = sin β, c = cos β. */
export function rotY<T>(F: Field<T>, s: T, c: T, v: Vec3<T>, transpose: boolean): Vec3<T> {
  return transpose
    ? [F.sub(F.mul(c, v[0]), F.mul(s, v[2])), v[1], F.add(F.mul(s, v[0]), F.mul(c, v[2]))]
    : [F.add(F.mul(c, v[0]), F.mul(s, v[2])), v[1], F.sub(F.mul(c, v[2]), F.mul(s, v[0]))];
}

// The rotations are classes, not closures: the numeric recursion makes several per joint on
// every call, and a class's methods are made once.

const TURNS = [rotX, rotY, rotZ] as const;

/** The rotation by an angle (s = its sine, c its cosine) about coordinate axis 0, 1 or 2. */
class AxisRotation<T> implements Rotation<T> {
  constructor(
    private readonly F: Field<T>,
    private readonly axis: 0 | 1 | 2,
    private readonly s: T,
    private readonly c: T,
  ) {}
  apply(v: Vec3<T>): Vec3<T> {
    return TURNS[this.axis](this.F, this.s, this.c, v, false);
  }
  applyT(v: Vec3<T>): Vec3<T> {
    return TURNS[this.axis](this.F, this.s, this.c, v, true);
  }
}

export function axisRotation<T>(F: Field<T>, axis: 0 | 1 | 2, s: T, c: T): Rotation<T> {
  return new AxisRotation(F, axis, s, c);
}

/** R = Rz(θ) Rx(α) (zFirst, standard DH) or Rx(α) Rz(θ) (modified DH). */
class DhRotation<T> implements Rotation<T> {
  constructor(
    private readonly F: Field<T>,
    private readonly zFirst: boolean,
    private readonly st: T,
    private readonly ct: T,
    private readonly sa: T,
    private readonly ca: T,
  ) {}
  apply(v: Vec3<T>): Vec3<T> {
    const { F, st, ct, sa, ca } = this;
    return this.zFirst
      ? rotZ(F, st, ct, rotX(F, sa, ca, v, false), false)
      : rotX(F, sa, ca, rotZ(F, st, ct, v, false), false);
  }
  applyT(v: Vec3<T>): Vec3<T> {
    const { F, st, ct, sa, ca } = this;
    return this.zFirst
      ? rotX(F, sa, ca, rotZ(F, st, ct, v, true), true)
      : rotZ(F, st, ct, rotX(F, sa, ca, v, true), true);
  }
}

/** R = Rz(θ) Rx(α) (standard DH). */
export function rotationZX<T>(F: Field<T>, st: T, ct: T, sa: T, ca: T): Rotation<T> {
  return new DhRotation(F, true, st, ct, sa, ca);
}

/** R = Rx(α) Rz(θ) (modified DH). */
export function rotationXZ<T>(F: Field<T>, st: T, ct: T, sa: T, ca: T): Rotation<T> {
  return new DhRotation(F, false, st, ct, sa, ca);
}

class MatrixRotation<T> implements Rotation<T> {
  constructor(
    private readonly F: Field<T>,
    private readonly R: Mat3<T>,
  ) {}
  apply(v: Vec3<T>): Vec3<T> {
    return vec3Ops(this.F).apply(this.R, v);
  }
  applyT(v: Vec3<T>): Vec3<T> {
    return vec3Ops(this.F).applyT(this.R, v);
  }
}

/** The rotation of a matrix (rows). */
export function matrixRotation<T>(F: Field<T>, R: Mat3<T>): Rotation<T> {
  return new MatrixRotation(F, R);
}

/** A after B: (A B) v = A (B v). */
class Composed<T> implements Rotation<T> {
  constructor(
    private readonly A: Rotation<T>,
    private readonly B: Rotation<T>,
  ) {}
  apply(v: Vec3<T>): Vec3<T> {
    return this.A.apply(this.B.apply(v));
  }
  applyT(v: Vec3<T>): Vec3<T> {
    return this.B.applyT(this.A.applyT(v));
  }
}

/** The rotation A B (B applied first). */
export function composed<T>(A: Rotation<T>, B: Rotation<T>): Rotation<T> {
  return new Composed(A, B);
}

/** The matrix (rows) of a rotation: its columns are R e_x, R e_y, R e_z. */
export function rotationMatrix<T>(F: Field<T>, R: Rotation<T>): Mat3<T> {
  const [o, l] = [F.zero, F.one];
  const [c0, c1, c2] = [R.apply([l, o, o]), R.apply([o, l, o]), R.apply([o, o, l])];
  return [
    [c0[0], c1[0], c2[0]],
    [c0[1], c1[1], c2[1]],
    [c0[2], c1[2], c2[2]],
  ];
}
