/**
 * A named frame on its link over any field (issue 31): which link the name means
 * (robot/frame-names.ts) and its placement there, ᵏT_F = Trans(xyz) · Rz(yaw) Ry(pitch) Rx(roll)
 * (URDF's `<origin>`), each parameter turned into a scalar by `scalar(path, expr)` (a double,
 * a DAG node; it may throw naming the field). A link's own frame is at the identity.
 */
import type { ExprNode } from '../robot/expr';
import { findFrame } from '../robot/frame-names';
import type { RobotModel } from '../robot/types';
import type { TrigField } from '../spatial/field';
import type { Mat3, Vec3 } from '../spatial/vec3';
import { rpyMatrix } from './urdf-joint';

/**
 * The frame on the tree's link `link` at `placement` (algorithms' FrameOnLink): the robot's
 * link, −1 for a fixed base; with a floating base the tree's link 0 is the base and the
 * robot's link i is link i + 1 (algorithms/newton-euler.ts's newtonEulerLinks).
 */
export interface PlacedFrame<T> {
  readonly link: number;
  readonly placement: { readonly R: Mat3<T>; readonly p: Vec3<T> };
}

export function frameOnLink<T>(
  F: TrigField<T>,
  model: RobotModel,
  name: string,
  scalar: (path: string, e: ExprNode) => T,
): PlacedFrame<T> {
  const found = findFrame(model, name);
  const frame = found.frame;
  const link = model.base === 'floating' ? found.link + 1 : found.link;
  if (!frame)
    return {
      link,
      placement: {
        R: [
          [F.one, F.zero, F.zero],
          [F.zero, F.one, F.zero],
          [F.zero, F.zero, F.one],
        ],
        p: [F.zero, F.zero, F.zero],
      },
    };
  const k = model.frames!.indexOf(frame);
  const xyz = frame.xyz.map((e, i) => scalar(`frames[${k}].xyz[${i}]`, e.expr));
  const rpy = frame.rpy.map((e, i) => scalar(`frames[${k}].rpy[${i}]`, e.expr));
  return {
    link,
    placement: { R: rpyMatrix(F, rpy as unknown as Vec3<T>), p: xyz as unknown as Vec3<T> },
  };
}
