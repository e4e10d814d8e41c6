/**
 * 3-vectors and 3×3 matrices of numbers for the URDF importer and exporter: spatial/vec3.ts
 * on doubles (the one writing of these products), typed as the importer's mutable tuples.
 */
import type { Mat3n, Vec3n } from '../numeric/numeric-robot';
import { numberField } from '../spatial/field';
import { vec3Ops } from '../spatial/vec3';

const V = vec3Ops(numberField);

export const add = (a: Vec3n, b: Vec3n) => V.add(a, b) as Vec3n;
export const sub = (a: Vec3n, b: Vec3n) => V.sub(a, b) as Vec3n;
export const scale = (a: Vec3n, s: number) => V.scale(a, s) as Vec3n;
export const dot = (a: Vec3n, b: Vec3n) => V.dot(a, b);
export const cross = (a: Vec3n, b: Vec3n) => V.cross(a, b) as Vec3n;
export const norm = (a: Vec3n) => Math.hypot(a[0], a[1], a[2]);
export const unit = (a: Vec3n) => scale(a, 1 / norm(a));
export const matVec = (R: Mat3n, v: Vec3n) => V.apply(R, v) as Vec3n;
export const matMul = (A: Mat3n, B: Mat3n) => V.matMul(A, B) as Mat3n;
export const transpose = (A: Mat3n) => V.transpose(A) as Mat3n;

export const rotX = (a: number): Mat3n => [
  [1, 0, 0],
  [0, Math.cos(a), -Math.sin(a)],
  [0, Math.sin(a), Math.cos(a)],
];
export const rotZ = (t: number): Mat3n => [
  [Math.cos(t), -Math.sin(t), 0],
  [Math.sin(t), Math.cos(t), 0],
  [0, 0, 1],
];

/** roll, pitch, yaw of R = Rz(yaw) Ry(pitch) Rx(roll). */
export function rpyOf(R: Mat3n): Vec3n {
  const pitch = Math.atan2(-R[2][0], Math.hypot(R[0][0], R[1][0]));
  if (Math.abs(Math.cos(pitch)) < 1e-12) {
    // gimbal lock: yaw 0
    return [Math.atan2(-R[1][2], R[1][1]), pitch, 0];
  }
  return [Math.atan2(R[2][1], R[2][2]), pitch, Math.atan2(R[1][0], R[0][0])];
}
