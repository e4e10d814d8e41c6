/**
 * Where a joint's frame sits in its parent's at q = 0 (issue 31: one placement, written once
 * over any field), in the pieces Khalil's grouping (algorithms/grouping.ts) and a URDF
 * `<origin>` (urdf/urdf-export.ts) both want:
 *
 *   DH, read as modified DH (frame j−1 → j = Rx(α) Tx(a) Rz(θ0) Tz(d0)):
 *     rotX = Rx(α),  rotZ = Rz(θ0),  origin = (a, −sin α d0, cos α d0)
 *   a URDF joint: rotX = F (its rpy),  rotZ = E,  origin = xyz
 *
 * so that frame j's axes at q = 0 are rotX · rotZ and its origin is `origin`. A standard-DH
 * row is read as modified by `asModified`: joint i turns about z_{i−1}, so its joint frame
 * takes a, α of its parent's row (the base's: 0) and θ0, d0 of its own. Each piece is made when
 * asked for (a DAG numbers its nodes as they are made; the generated code follows that order).
 */
import type { TrigField } from '../spatial/field';
import type { Mat3, Vec3 } from '../spatial/vec3';

export interface PlacementRow<T> {
  readonly theta: T;
  readonly d: T;
  readonly a: T;
  readonly alpha: T;
  /** a URDF joint: its fixed rotation F (from rpy) and xyz */
  readonly origin?: { readonly F: Mat3<T>; readonly xyz: Vec3<T> };
}

export interface JointPlacement<T> {
  rotX(): Mat3<T>;
  rotZ(): Mat3<T>;
  origin(): Vec3<T>;
}

export function jointPlacement<T>(F: TrigField<T>, row: PlacementRow<T>): JointPlacement<T> {
  const o = row.origin;
  if (o)
    return {
      rotX: () => o.F,
      rotZ: () => rotationZ(F, F.zero, F.one),
      origin: () => o.xyz,
    };
  return {
    rotX: () => rotationX(F, F.sin(row.alpha), F.cos(row.alpha)),
    rotZ: () => rotationZ(F, F.sin(row.theta), F.cos(row.theta)),
    origin: () => {
      const sa = F.sin(row.alpha);
      const ca = F.cos(row.alpha);
      return [row.a, F.neg(F.mul(sa, row.d)), F.mul(ca, row.d)];
    },
  };
}

/** A standard-DH row's joint frame as a modified-DH row: a, α of the parent's row (`prev`). */
export function asModified<T>(
  F: TrigField<T>,
  row: PlacementRow<T>,
  prev: Pick<PlacementRow<T>, 'a' | 'alpha'> | undefined,
): PlacementRow<T> {
  return { ...row, a: prev ? prev.a : F.zero, alpha: prev ? prev.alpha : F.zero };
}

/** Rx(α) from its sine and cosine. */
export function rotationX<T>(F: { zero: T; one: T; neg(a: T): T }, sin: T, cos: T): Mat3<T> {
  return [
    [F.one, F.zero, F.zero],
    [F.zero, cos, F.neg(sin)],
    [F.zero, sin, cos],
  ];
}

/** Rz(θ) from its sine and cosine. */
export function rotationZ<T>(F: { zero: T; one: T; neg(a: T): T }, sin: T, cos: T): Mat3<T> {
  return [
    [cos, F.neg(sin), F.zero],
    [sin, cos, F.zero],
    [F.zero, F.zero, F.one],
  ];
}
