/**
 * Numeric forward kinematics for drawing: every frame T_0i (4×4, row-major Float64Array,
 * from the one forward kinematics of algorithms/frame-kinematics.ts) and the points a link
 * body runs through, from the numeric DH table. Pure (no three.js),
 * so it is tested in Node; the view reads its results.
 *
 * Standard DH: link i runs from O_{i−1} along z_{i−1} by d_i, then along x_i by a_i to O_i,
 * and joint i sits at O_{i−1} on z_{i−1}. Modified DH: link i runs from O_{i−1} along
 * x_{i−1} by a_{i−1}, then along z_i by d_i to O_i, and joint i sits on z_i. On a tree,
 * "i − 1" is link i's parent: every branch is drawn from its parent's frame.
 */
import { treeKinematics, type Pose } from '../algorithms/frame-kinematics';
import { linksOf } from '../numeric/newton-euler';
import { numberField } from '../spatial/field';
import type { NumericRobot } from '../numeric/numeric-robot';

export type Mat4 = Float64Array;

export interface ArmPose {
  /** T_0i for i = 0…n (T_00 = identity; a floating base's pose in the world). */
  readonly frames: Mat4[];
  /** Per link: [start, corner, end] of its body in base coordinates. */
  readonly bodies: [number, number, number][][];
  /** Per joint: the point and unit axis it acts on, in base coordinates. */
  readonly joints: {
    point: [number, number, number];
    axis: [number, number, number];
    type: 'R' | 'P';
  }[];
  /** Per link: its centre of mass in base coordinates. */
  readonly coms: [number, number, number][];
}

export function identity4(): Mat4 {
  const m = new Float64Array(16);
  m[0] = m[5] = m[10] = m[15] = 1;
  return m;
}

function apply(m: Mat4, p: readonly number[]): [number, number, number] {
  return [0, 1, 2].map(
    (r) => m[r * 4]! * p[0]! + m[r * 4 + 1]! * p[1]! + m[r * 4 + 2]! * p[2]! + m[r * 4 + 3]!,
  ) as [number, number, number];
}

function axisZ(m: Mat4): [number, number, number] {
  return [m[2]!, m[6]!, m[10]!];
}

export function armPose(robot: NumericRobot, q: ArrayLike<number>): ArmPose {
  // the one forward kinematics (algorithms/frame-kinematics.ts), each pose as a 4 × 4
  const kin = treeKinematics(numberField, linksOf(robot), q);
  // a floating base is the tree's first link: frame 0 moves with it (q of 7 + n)
  const frames: Mat4[] = robot.floating
    ? kin.poses.map(mat4)
    : [identity4(), ...kin.poses.map(mat4)];
  const bodies: ArmPose['bodies'] = [];
  const joints: ArmPose['joints'] = [];
  const coms: ArmPose['coms'] = [];
  const standard = robot.convention === 'standard';
  robot.links.forEach((l, i) => {
    const prev = frames[robot.parents[i]! + 1]!; // the parent's frame (the base's: T_00)
    const T = frames[i + 1]!;
    const start = apply(prev, [0, 0, 0]);
    const end = apply(T, [0, 0, 0]);
    if (l.origin) {
      // urdf: a straight body from the previous joint to this one, the axis k in frame i
      const k = l.origin.axis;
      const axis = [0, 1, 2].map(
        (r) => T[4 * r]! * k[0] + T[4 * r + 1]! * k[1] + T[4 * r + 2]! * k[2],
      );
      bodies.push([start, end, end]);
      joints.push({ point: end, axis: axis as [number, number, number], type: l.type });
      coms.push(apply(T, l.com));
      return;
    }
    const d = l.type === 'P' ? l.d + q[i + (robot.floating ? 7 : 0)]! : l.d;
    const corner = standard ? apply(prev, [0, 0, d]) : apply(prev, [l.a, 0, 0]);
    bodies.push([start, corner, end]);
    joints.push(
      standard
        ? { point: start, axis: axisZ(prev), type: l.type }
        : { point: corner, axis: axisZ(T), type: l.type },
    );
    coms.push(apply(T, l.com));
  });
  return { frames, bodies, joints, coms };
}

/** A pose (R, p) as a row-major 4 × 4. */
function mat4({ R, p }: Pose<number>): Mat4 {
  return Float64Array.from([...R[0], p[0], ...R[1], p[1], ...R[2], p[2], 0, 0, 0, 1]);
}

/** A typical length of the arm (for sizing bodies and the camera). */
export function armScale(robot: NumericRobot): number {
  // the longest path from the base: on a chain, the sum over its links
  const reach: number[] = [];
  robot.links.forEach((l, i) => {
    const parent = robot.parents[i]!;
    const own =
      (l.origin ? Math.hypot(...l.origin.xyz) : Math.abs(l.a) + Math.abs(l.d)) +
      (l.type === 'P' ? 0.3 : 0);
    reach.push((parent < 0 ? 0 : reach[parent]!) + own);
  });
  return Math.max(0.2, ...reach);
}
