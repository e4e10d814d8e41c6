/**
 * Forces from outside in numbers (issue 31 part 3): the wrenches a user names by frame (a
 * state's `"wrenches"` in STATES.json, `simulate --wrench`, the page's simulation), checked,
 * resolved to frames on links, and their joint forces τ_ext = Σ J_Fᵀ w_F at q
 * (algorithms/external-wrench.ts on doubles):
 *
 *   τ = M q̈ + C q̇ + G + τ_friction − τ_ext,   M q̈ = τ + τ_ext − C q̇ − G − τ_friction.
 */
import type { FrameWrench } from '../algorithms/external-wrench';
import { wrenchTorques } from '../algorithms/external-wrench';
import { treeKinematics, type JacobianReference } from '../algorithms/frame-kinematics';
import type { RobotModel } from '../robot/types';
import { numberField } from '../spatial/field';
import type { Vec3 } from '../spatial/vec3';
import { resolveFrame } from './frames';
import { linksOf } from './newton-euler';
import type { NumericRobot } from './numeric-robot';

export const WRENCH_REFERENCES: readonly JacobianReference[] = [
  'local',
  'world',
  'local_world_aligned',
];
/** A wrench's reference when none is given: base axes, about the frame's origin. */
export const DEFAULT_WRENCH_REFERENCE: JacobianReference = 'local_world_aligned';
/** More wrenches than this in one state is a mistake (one per frame is the use). */
export const MAX_WRENCHES = 4096;

/** A wrench as the user gives it: at the origin of the frame named `frame`. */
export interface ExternalWrench {
  readonly frame: string;
  /** N (or the robot's force unit), in `reference`'s axes */
  readonly force: Vec3<number>;
  /** N·m, about the origin `reference` names */
  readonly moment: Vec3<number>;
  readonly reference: JacobianReference;
}

/**
 * Reads a list of wrenches `[{frame, force?, moment?, reference?}]` (force and moment default
 * to zeros, reference to local_world_aligned); `fail(path, message)` throws.
 */
export function readWrenches(
  value: unknown,
  path: string,
  fail: (path: string, message: string) => never,
): ExternalWrench[] {
  if (!Array.isArray(value))
    return fail(path, 'must be an array of {"frame", "force", "moment", "reference"}');
  if (value.length > MAX_WRENCHES)
    fail(path, `has ${value.length} wrenches; at most ${MAX_WRENCHES}`);
  return value.map((w, k): ExternalWrench => {
    const p = `${path}[${k}]`;
    if (typeof w !== 'object' || w === null || Array.isArray(w))
      return fail(p, 'must be an object {"frame", "force", "moment", "reference"}');
    const o = w as Record<string, unknown>;
    for (const key of Object.keys(o))
      if (!['frame', 'force', 'moment', 'reference'].includes(key))
        fail(`${p}.${key}`, 'unknown field (frame, force, moment, reference)');
    if (typeof o.frame !== 'string' || o.frame === '')
      fail(`${p}.frame`, 'must be the name of a frame');
    const vector = (key: 'force' | 'moment'): Vec3<number> => {
      const v = o[key];
      if (v === undefined) return [0, 0, 0];
      if (!Array.isArray(v) || v.length !== 3 || !v.every((x) => Number.isFinite(x)))
        return fail(`${p}.${key}`, 'must be an array of 3 finite numbers');
      return v as unknown as Vec3<number>;
    };
    const reference = o.reference ?? DEFAULT_WRENCH_REFERENCE;
    if (!(WRENCH_REFERENCES as readonly unknown[]).includes(reference))
      fail(`${p}.reference`, `must be one of ${WRENCH_REFERENCES.join(', ')}`);
    return {
      frame: o.frame as string,
      force: vector('force'),
      moment: vector('moment'),
      reference: reference as JacobianReference,
    };
  });
}

/** The wrenches on the robot's frames (a RobotConfigError names a frame that is not there). */
export function resolveWrenches(
  model: RobotModel,
  wrenches: readonly ExternalWrench[],
): FrameWrench<number>[] {
  const frames = new Map<string, ReturnType<typeof resolveFrame>>();
  return wrenches.map((w) => {
    let frame = frames.get(w.frame);
    if (!frame) frames.set(w.frame, (frame = resolveFrame(model, w.frame)));
    return { frame, force: w.force, moment: w.moment, reference: w.reference };
  });
}

/** τ_ext = Σ J_Fᵀ w_F at q. */
export function externalTorques(
  robot: NumericRobot,
  wrenches: readonly FrameWrench<number>[],
  q: ArrayLike<number>,
): number[] {
  const links = linksOf(robot);
  if (wrenches.length === 0) return links.map(() => 0);
  return wrenchTorques(numberField, treeKinematics(numberField, links, q), wrenches);
}
