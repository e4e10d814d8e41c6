/**
 * Which frame a name means (issue 31): one of the robot's `frames` (a URDF's links, a tool),
 * else `link<i>` (link i's own frame), else a link's (joint's) name; and the frame a command
 * uses when none is named.
 */
import { RobotConfigError, type FrameModel, type RobotModel } from './types';

export interface NamedFrame {
  /** the link it is fixed to (−1: the base) */
  readonly link: number;
  /** its placement on the link, when it is one of the robot's frames (else at the link's frame) */
  readonly frame?: FrameModel;
}

export function findFrame(model: RobotModel, name: string): NamedFrame {
  const own = model.frames?.find((f) => f.name === name);
  if (own) return { link: own.link, frame: own };
  const m = /^link(\d+)$/.exec(name);
  const byNumber = m ? Number(m[1]) - 1 : -2;
  const link =
    byNumber >= 0 && byNumber < model.links.length
      ? byNumber
      : model.links.findIndex((l) => l.name === name);
  if (link < 0)
    throw new RobotConfigError([
      {
        path: 'frames',
        message: `there is no frame "${name}" (frames: ${[...(model.frames ?? []).map((f) => f.name), `link1 … link${model.links.length}`].slice(0, 12).join(', ')})`,
      },
    ]);
  return { link };
}

/**
 * The frame a command means when none is named: a frame called `tool`; else the last of the
 * robot's frames on its last link (an imported URDF's tip, such as panda_hand_tcp); else the
 * last link's own frame.
 */
export function defaultFrameName(model: RobotModel): string {
  const frames = model.frames ?? [];
  if (frames.some((f) => f.name === 'tool')) return 'tool';
  const last = model.links.length - 1;
  const onLast = frames.filter((f) => f.link === last);
  return onLast.length > 0 ? onLast[onLast.length - 1]!.name : `link${last + 1}`;
}
