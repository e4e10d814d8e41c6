/**
 * 3-vectors and 3×3 matrices (rows) over any field (field.ts): the products the
 * Newton-Euler recursion, the parallel-axis theorem and the frame changes are made of.
 * Each operation is written with the same order of operations whatever the field, so that
 * doubles computed here and the generated code's doubles round alike.
 */
import type { Field } from './field';

export type Vec3<T> = readonly [T, T, T];
/** rows */
export type Mat3<T> = readonly [Vec3<T>, Vec3<T>, Vec3<T>];

export interface Vec3Ops<T> {
  readonly F: Field<T>;
  readonly zero: Vec3<T>;
  add(a: Vec3<T>, b: Vec3<T>): Vec3<T>;
  sub(a: Vec3<T>, b: Vec3<T>): Vec3<T>;
  neg(a: Vec3<T>): Vec3<T>;
  scale(a: Vec3<T>, s: T): Vec3<T>;
  /** a₀b₀ + a₁b₁ + a₂b₂ */
  dot(a: Vec3<T>, b: Vec3<T>): T;
  cross(a: Vec3<T>, b: Vec3<T>): Vec3<T>;
  /** R v */
  apply(R: Mat3<T>, v: Vec3<T>): Vec3<T>;
  /** Rᵀ v */
  applyT(R: Mat3<T>, v: Vec3<T>): Vec3<T>;
  /** A B */
  matMul(A: Mat3<T>, B: Mat3<T>): Mat3<T>;
  transpose(A: Mat3<T>): Mat3<T>;
  /** the symmetric matrix whose (r, c) entry, r ≤ c, is entry(r, c) */
  symmetric(entry: (r: number, c: number) => T): Mat3<T>;
}

const made = new WeakMap<Field<unknown>, Vec3Ops<unknown>>();

/** The operations over F (made once per field: the algorithms ask for them on every call). */
export function vec3Ops<T>(F: Field<T>): Vec3Ops<T> {
  let ops = made.get(F as Field<unknown>) as Vec3Ops<T> | undefined;
  if (!ops) made.set(F as Field<unknown>, (ops = makeVec3Ops(F)) as Vec3Ops<unknown>);
  return ops;
}

function makeVec3Ops<T>(F: Field<T>): Vec3Ops<T> {
  const dot = (a: Vec3<T>, b: Vec3<T>): T =>
    F.add(F.add(F.mul(a[0], b[0]), F.mul(a[1], b[1])), F.mul(a[2], b[2]));
  const transpose = (A: Mat3<T>): Mat3<T> => [
    [A[0][0], A[1][0], A[2][0]],
    [A[0][1], A[1][1], A[2][1]],
    [A[0][2], A[1][2], A[2][2]],
  ];
  return {
    F,
    zero: [F.zero, F.zero, F.zero],
    add: (a, b) => [F.add(a[0], b[0]), F.add(a[1], b[1]), F.add(a[2], b[2])],
    sub: (a, b) => [F.sub(a[0], b[0]), F.sub(a[1], b[1]), F.sub(a[2], b[2])],
    neg: (a) => [F.neg(a[0]), F.neg(a[1]), F.neg(a[2])],
    scale: (a, s) => [F.mul(a[0], s), F.mul(a[1], s), F.mul(a[2], s)],
    dot,
    cross: (a, b) => [
      F.sub(F.mul(a[1], b[2]), F.mul(a[2], b[1])),
      F.sub(F.mul(a[2], b[0]), F.mul(a[0], b[2])),
      F.sub(F.mul(a[0], b[1]), F.mul(a[1], b[0])),
    ],
    apply: (R, v) => [dot(R[0], v), dot(R[1], v), dot(R[2], v)],
    applyT: (R, v) => {
      const Rt = transpose(R);
      return [dot(Rt[0], v), dot(Rt[1], v), dot(Rt[2], v)];
    },
    matMul: (A, B) => {
      const Bt = transpose(B);
      const row = (r: Vec3<T>): Vec3<T> => [dot(r, Bt[0]), dot(r, Bt[1]), dot(r, Bt[2])];
      return [row(A[0]), row(A[1]), row(A[2])];
    },
    transpose,
    symmetric,
  };
}

/**
 * The symmetric matrix whose (r, c) entry, r ≤ c, is entry(r, c), made row by row (0,0),
 * (0,1), (0,2), (1,1), (1,2), (2,2): a DAG numbers its nodes in the order they are made,
 * and the generated code follows that order.
 */
export function symmetric<T>(entry: (r: number, c: number) => T): Mat3<T> {
  const e00 = entry(0, 0);
  const e01 = entry(0, 1);
  const e02 = entry(0, 2);
  const e11 = entry(1, 1);
  const e12 = entry(1, 2);
  const e22 = entry(2, 2);
  return [
    [e00, e01, e02],
    [e01, e11, e12],
    [e02, e12, e22],
  ];
}
