/**
 * The robot file's closed loops (issue 33 part 2; docs/robot-format.md):
 *   "loops": [{ "name": "knee", "frames": ["shin_tip", "thigh_pin"], "type": "3D" }]
 * and each passive joint's `"actuated": false`; and its contacts with the ground. A frame is
 * named as anywhere else
 * (robot/frame-names.ts). Each problem names its field.
 */
import { findFrame } from './frame-names';
import type { ContactModel, FrameModel, LinkModel, LoopModel, LoopType, RobotModel } from './types';

type Err = (path: string, message: string) => void;

/** The most loops a robot may close (a Delta has three; a hexapod walking on six feet, six). */
export const MAX_LOOPS = 64;
const LOOP_KEYS = new Set(['name', 'frames', 'type']);

function isRecord(x: unknown): x is Record<string, unknown> {
  return typeof x === 'object' && x !== null && !Array.isArray(x);
}

export function readLoops(
  raw: unknown,
  links: readonly LinkModel[],
  frames: readonly FrameModel[] | undefined,
  err: Err,
): LoopModel[] | undefined {
  if (raw === undefined) {
    const passive = links.findIndex((l) => l.actuated === false);
    if (passive >= 0)
      err(
        `links[${passive}].actuated`,
        'a passive joint ("actuated": false) needs a loop to hold it, and the robot has no "loops"',
      );
    return undefined;
  }
  if (!Array.isArray(raw)) {
    err('loops', 'must be an array of loops {"name", "frames": [F1, F2], "type": "6D" | "3D"}');
    return undefined;
  }
  if (raw.length > MAX_LOOPS) {
    err('loops', `at most ${MAX_LOOPS} loops are supported, got ${raw.length}`);
    return undefined;
  }
  // the frames are found as every command finds them (a stand-in model: links and frames)
  const model = { links, ...(frames ? { frames } : {}) } as unknown as RobotModel;
  const seen = new Set<string>();
  const out: LoopModel[] = [];
  raw.forEach((l, k) => {
    const p = `loops[${k}]`;
    if (!isRecord(l)) return err(p, 'must be an object {"name", "frames", "type"}');
    for (const key of Object.keys(l)) if (!LOOP_KEYS.has(key)) err(`${p}.${key}`, 'unknown field');
    const name = l.name ?? `loop${k + 1}`;
    if (typeof name !== 'string' || name === '' || name.length > 200 || /[<>\p{Cc}]/u.test(name))
      return err(`${p}.name`, 'must be a name (text of 1 to 200 characters, no markup)');
    if (seen.has(name)) return err(`${p}.name`, `loop "${name}": another loop has this name`);
    seen.add(name);
    const type = l.type ?? '6D';
    if (type !== '3D' && type !== '6D')
      return err(
        `${p}.type`,
        `loop "${name}": must be "6D" (a weld) or "3D" (a ball joint), not ${JSON.stringify(type)}`,
      );
    const f = l.frames;
    if (!Array.isArray(f) || f.length !== 2 || !f.every((x) => typeof x === 'string'))
      return err(`${p}.frames`, `loop "${name}": must be two frames' names, [F1, F2]`);
    const at: number[] = [];
    for (const [i, fname] of (f as string[]).entries()) {
      try {
        at.push(findFrame(model, fname).link);
      } catch (e) {
        return err(
          `${p}.frames[${i}]`,
          `loop "${name}": ${(e as Error).message.replace(/^frames: /, '')}`,
        );
      }
    }
    if (at[0] === at[1])
      return err(
        `${p}.frames`,
        `loop "${name}": both frames are fixed to ${at[0]! < 0 ? 'the base' : `link ${at[0]! + 1}`}, so the loop closes nothing (one frame must be on another branch or link)`,
      );
    out.push({ name, frames: [f[0] as string, f[1] as string], type: type as LoopType });
  });
  if (out.length === raw.length && links.every((l) => l.actuated !== false))
    err(
      'loops',
      'no joint is passive: mark the joints the loops move ("actuated": false on each link whose joint no motor drives)',
    );
  return out;
}

const CONTACT_KEYS = new Set(['name', 'frame', 'type']);

/**
 * The robot file's contacts (issue 33 part 3):
 *   "contacts": [{ "name": "FL", "frame": "FL_FOOT", "type": "3D" }]
 */
export function readContacts(
  raw: unknown,
  links: readonly LinkModel[],
  frames: readonly FrameModel[] | undefined,
  floating: boolean,
  err: Err,
): ContactModel[] | undefined {
  if (raw === undefined) return undefined;
  if (!Array.isArray(raw)) {
    err('contacts', 'must be an array of contacts {"name", "frame", "type": "3D" | "6D"}');
    return undefined;
  }
  if (raw.length > MAX_LOOPS) {
    err('contacts', `at most ${MAX_LOOPS} contacts are supported, got ${raw.length}`);
    return undefined;
  }
  const model = { links, ...(frames ? { frames } : {}) } as unknown as RobotModel;
  const seen = new Set<string>();
  const out: ContactModel[] = [];
  raw.forEach((c, k) => {
    const p = `contacts[${k}]`;
    if (!isRecord(c)) return err(p, 'must be an object {"name", "frame", "type"}');
    for (const key of Object.keys(c))
      if (!CONTACT_KEYS.has(key)) err(`${p}.${key}`, 'unknown field');
    const frame = c.frame;
    if (typeof frame !== 'string') return err(`${p}.frame`, "required: the frame's name");
    const name = c.name ?? frame;
    if (typeof name !== 'string' || name === '' || name.length > 200 || /[<>\p{Cc}]/u.test(name))
      return err(`${p}.name`, 'must be a name (text of 1 to 200 characters, no markup)');
    if (seen.has(name)) return err(`${p}.name`, `contact "${name}": another contact has this name`);
    seen.add(name);
    const type = c.type ?? '3D';
    if (type !== '3D' && type !== '6D')
      return err(
        `${p}.type`,
        `contact "${name}": must be "3D" (a point) or "6D" (a flat foot), not ${JSON.stringify(type)}`,
      );
    let link: number;
    try {
      link = findFrame(model, frame).link;
    } catch (e) {
      return err(
        `${p}.frame`,
        `contact "${name}": ${(e as Error).message.replace(/^frames: /, '')}`,
      );
    }
    if (link < 0 && !floating)
      return err(
        `${p}.frame`,
        `contact "${name}": the frame is on the fixed base, which never moves`,
      );
    out.push({ name, frame, type: type as LoopType });
  });
  return out;
}
