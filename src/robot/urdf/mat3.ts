/** 3-vectors and 3×3 matrices of numbers, for the URDF importer and exporter. */
import type { Mat3n, Vec3n } from '../../numeric/numeric-robot';

export const add = (a: Vec3n, b: Vec3n): Vec3n => [a[0] + b[0], a[1] + b[1], a[2] + b[2]];
export const sub = (a: Vec3n, b: Vec3n): Vec3n => [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
export const scale = (a: Vec3n, s: number): Vec3n => [a[0] * s, a[1] * s, a[2] * s];
export const dot = (a: Vec3n, b: Vec3n) => a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
export const cross = (a: Vec3n, b: Vec3n): Vec3n => [
  a[1] * b[2] - a[2] * b[1],
  a[2] * b[0] - a[0] * b[2],
  a[0] * b[1] - a[1] * b[0],
];
export const norm = (a: Vec3n) => Math.hypot(a[0], a[1], a[2]);
export const unit = (a: Vec3n) => scale(a, 1 / norm(a));
export const matVec = (R: Mat3n, v: Vec3n): Vec3n => [dot(R[0], v), dot(R[1], v), dot(R[2], v)];
export const matMul = (A: Mat3n, B: Mat3n): Mat3n =>
  A.map((row) =>
    [0, 1, 2].map((c) => row[0] * B[0][c] + row[1] * B[1][c] + row[2] * B[2][c]),
  ) as Mat3n;
export const transpose = (A: Mat3n): Mat3n =>
  [0, 1, 2].map((r) => [A[0][r], A[1][r], A[2][r]]) as Mat3n;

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
