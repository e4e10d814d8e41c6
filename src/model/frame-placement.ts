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

/** The frame on link `link` (−1: the base) at `placement` (algorithms' FrameOnLink). */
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
  const { link, frame } = findFrame(model, name);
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
