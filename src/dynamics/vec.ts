/**
 * Small dense linear algebra over Polys: 3-vectors, 3×3 matrices, rigid transforms.
 * Every entry stays canonical; dot products accumulate into one term map.
 */
import { dot, Poly } from '../cas/poly';

export type Vec3 = readonly [Poly, Poly, Poly];
/** Row-major 3×3. */
export type Mat3 = readonly [Vec3, Vec3, Vec3];

/** A rigid transform: rotation R and translation p (the 4×4 [[R, p], [0, 1]]). */
export interface Transform {
  readonly R: Mat3;
  readonly p: Vec3;
  /**
   * A DH transform's rotation as two plane rotations: R = Rz(θ) Rx(α) (standard DH) or
   * Rx(α) Rz(θ) (modified DH), for conjugating by R in two cheap steps (composite-inertia.ts).
   */
  readonly planes?: {
    readonly theta: { readonly cos: Poly; readonly sin: Poly };
    readonly alpha: { readonly cos: Poly; readonly sin: Poly };
    readonly zFirst: boolean;
  };
}

const Z = Poly.ZERO;
const I = Poly.ONE;

export const ZERO3: Vec3 = [Z, Z, Z];
export const EZ: Vec3 = [Z, Z, I];
export const IDENTITY3: Mat3 = [
  [I, Z, Z],
  [Z, I, Z],
  [Z, Z, I],
];
export const IDENTITY: Transform = { R: IDENTITY3, p: ZERO3 };

export function vadd(a: Vec3, b: Vec3): Vec3 {
  return [a[0].add(b[0]), a[1].add(b[1]), a[2].add(b[2])];
}

/** k v */
export function vscale(v: Vec3, k: Poly): Vec3 {
  return [v[0].mul(k), v[1].mul(k), v[2].mul(k)];
}

/** a × b */
export function cross(a: Vec3, b: Vec3): Vec3 {
  return [
    dot([a[1], a[2].neg()], [b[2], b[1]]),
    dot([a[2], a[0].neg()], [b[0], b[2]]),
    dot([a[0], a[1].neg()], [b[1], b[0]]),
  ];
}

/** R v */
export function matVec(R: Mat3, v: Vec3): Vec3 {
  return [dot(R[0], v), dot(R[1], v), dot(R[2], v)];
}

/** Rᵀ v */
export function matTVec(R: Mat3, v: Vec3): Vec3 {
  return [
    dot([R[0][0], R[1][0], R[2][0]], v),
    dot([R[0][1], R[1][1], R[2][1]], v),
    dot([R[0][2], R[1][2], R[2][2]], v),
  ];
}

export function column(R: Mat3, j: 0 | 1 | 2): Vec3 {
  return [R[0][j], R[1][j], R[2][j]];
}

/** A B */
export function matMul(A: Mat3, B: Mat3): Mat3 {
  const cols = [column(B, 0), column(B, 1), column(B, 2)] as const;
  const row = (r: Vec3): Vec3 => [dot(r, cols[0]), dot(r, cols[1]), dot(r, cols[2])];
  return [row(A[0]), row(A[1]), row(A[2])];
}

/** T_a T_b = [[Ra Rb, Ra pb + pa], [0, 1]] */
export function compose(a: Transform, b: Transform): Transform {
  return { R: matMul(a.R, b.R), p: vadd(matVec(a.R, b.p), a.p) };
}
