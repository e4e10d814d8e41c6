/**
 * URDFs for the frame and wrench tests against Pinocchio (tests/model/frames.test.ts,
 * wrenches.test.ts): the fixtures (a tree, urdf joints, a dual arm, a chain), random trees
 * with a fixed tool link, and a 101-joint mobile manipulator, each with frames to ask for.
 */
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import type { ImportOptions } from '../../src/urdf/urdf-import';
import { mobileManipulatorUrdf } from './mobile-manipulator';
import { URDF_DIR } from './paths';
import { rng } from './random';

const read = (f: string) => readFileSync(join(URDF_DIR, f), 'utf8');

/** A random URDF tree with a fixed tool link (the frame a user asks for). */
export function randomTree(seed: number): string {
  const r = rng(seed);
  const n = (lo: number, hi: number) => (lo + (hi - lo) * r()).toFixed(4);
  const v = (lo: number, hi: number) => `${n(lo, hi)} ${n(lo, hi)} ${n(lo, hi)}`;
  const out = ['<robot name="t">', '<link name="base"/>'];
  const links = ['base'];
  for (let k = 1; k <= 7; k++) {
    const parent = links[Math.floor(r() * links.length)]!;
    const type =
      k === 7 ? 'fixed' : r() < 0.25 ? 'prismatic' : r() < 0.3 ? 'continuous' : 'revolute';
    out.push(
      `<link name="l${k}"><inertial><origin xyz="${v(-0.1, 0.1)}" rpy="${v(-1, 1)}"/><mass value="${n(0.5, 2)}"/><inertia ixx="0.03" iyy="0.04" izz="0.05" ixy="0.001" ixz="0" iyz="0.002"/></inertial></link>`,
      `<joint name="j${k}" type="${type}"><parent link="${parent}"/><child link="l${k}"/><origin xyz="${v(-0.3, 0.3)}" rpy="${v(-1.5, 1.5)}"/><axis xyz="${v(-1, 1)}"/><limit lower="-2" upper="2" effort="1" velocity="1"/></joint>`,
    );
    links.push(`l${k}`);
  }
  out.push('</robot>');
  return out.join('\n');
}

export const FRAME_URDF_CASES: {
  id: string;
  text: string;
  options?: ImportOptions;
  frames: string[];
}[] = [
  {
    id: 'panda (tree)',
    text: read('panda.urdf'),
    options: { mimic: false },
    frames: ['panda_hand_tcp', 'panda_link4', 'panda_leftfinger', 'panda_link0'],
  },
  {
    id: 'ur5 (urdf joints)',
    text: read('ur5_robot.urdf'),
    options: { convention: 'urdf' },
    frames: ['tool0', 'ee_link', 'wrist_2_link'],
  },
  { id: 'dual panda', text: read('dual-panda.urdf'), options: { mimic: false }, frames: [] },
  // a chain: in the urdf convention, whose base frame is the URDF's root (modified DH's is frame 0)
  { id: 'xarm7-like', text: read('xarm7-like.urdf'), options: { convention: 'urdf' }, frames: [] },
  { id: 'random tree 1', text: randomTree(71), frames: ['l7', 'l3'] },
  { id: 'random tree 2', text: randomTree(72), frames: ['l7', 'l5'] },
  {
    id: '101-joint mobile manipulator',
    text: mobileManipulatorUrdf(101),
    frames: ['camera', 'left_tool', 'right_finger_1_3'],
  },
];
