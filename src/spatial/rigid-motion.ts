/**
 * A link's motion and the acceleration of a point fixed in it, over any field.
 *
 * For a body turning with ω, ω̇, a point x fixed in it (measured from the frame's origin)
 * accelerates by
 *
 *   ω̇ × x + ω × (ω × x) = U x,   U = [ω̇]× + [ω]×²
 *
 * (Khalil & Dombre 2002 §9.5): U's products ω_a ω_b are made once per link and U serves
 * the centre of mass and the next link's origin alike.
 */
import type { Field } from './field';
import { vec3Ops, type Mat3, type Vec3 } from './vec3';

/** A link's ω, ω̇ and its frame origin's acceleration v̇ (gravity as the base's −g), in its frame. */
export interface Motion<T> {
  readonly w: Vec3<T>;
  readonly dw: Vec3<T>;
  readonly acc: Vec3<T>;
}

/** U = [ω̇]× + [ω]×² */
export function rigidMatrix<T>(F: Field<T>, dw: Vec3<T>, w: Vec3<T>): Mat3<T> {
  const sq = [F.mul(w[0], w[0]), F.mul(w[1], w[1]), F.mul(w[2], w[2])] as const;
  const xy = F.mul(w[0], w[1]);
  const xz = F.mul(w[0], w[2]);
  const yz = F.mul(w[1], w[2]);
  return [
    [F.neg(F.add(sq[1], sq[2])), F.sub(xy, dw[2]), F.add(xz, dw[1])],
    [F.add(xy, dw[2]), F.neg(F.add(sq[0], sq[2])), F.sub(yz, dw[0])],
    [F.sub(xz, dw[1]), F.add(yz, dw[0]), F.neg(F.add(sq[0], sq[1]))],
  ];
}

/** ω̇ × x + ω × (ω × x) = U x */
export function rigid<T>(F: Field<T>, dw: Vec3<T>, w: Vec3<T>, x: Vec3<T>): Vec3<T> {
  return vec3Ops(F).apply(rigidMatrix(F, dw, w), x);
}
