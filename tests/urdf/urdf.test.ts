/**
 * URDF import: the UR5 and the Panda (example-robot-data 6.0.0) agree with Pinocchio's
 * values to 1e-9 after `dynagen import`, by the derived closed form and by Newton-Euler;
 * URDFs of our own (fixed joints, off-chain branches, odd axes and origins, prismatic
 * joints) agree with a Newton-Euler written here directly on the URDF tree (joint axes
 * anywhere, Rodrigues rotations), independent of the DH conversion; bad files give one
 * clear error naming the element.
 */
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import { run } from '../../src/cli/main';
import { derive } from '../../src/dynamics/derive';
import { evaluateDerivation } from '../../src/numeric/evaluate-derivation';
import { newtonEulerDynamics } from '../../src/numeric/newton-euler';
import { numericRobot } from '../../src/numeric/numeric-robot';
import { parseRobotOrThrow } from '../../src/robot/parse';
import { importUrdf } from '../../src/urdf/urdf-import';
import { UrdfError } from '../../src/urdf/urdf-model';
import { relativeError } from '../helpers/compare';
import { URDF_DIR } from '../helpers/paths';
import { rng } from '../helpers/random';
import { urdfPieces } from '../helpers/random-urdf';
import { urdfDynamics, type V } from '../helpers/urdf-tree';

const FIXTURE = (f: string) => readFileSync(join(URDF_DIR, f), 'utf8');

describe('URDF import: the reference robots', () => {
  for (const [name, file, tip, convention] of [
    ['ur5', 'ur5_robot.urdf', undefined, 'modified'],
    ['panda', 'panda.urdf', 'panda_hand', 'modified'],
    ['ur5', 'ur5_robot.urdf', undefined, 'urdf'],
    ['panda', 'panda.urdf', 'panda_hand', 'urdf'],
  ] as const) {
    it(`${name}: import (${convention} convention) then eval agrees with Pinocchio to 1e-9 (closed form and Newton-Euler)`, () => {
      const { doc } = importUrdf(FIXTURE(file), { ...(tip ? { tip } : {}), convention });
      expect(doc.convention).toBe(convention);
      const robot = parseRobotOrThrow(doc);
      const states = JSON.parse(FIXTURE(`${name}.states.json`)).states;
      const expected = JSON.parse(FIXTURE(`${name}.expected.json`)).results;
      const d = derive(robot);
      const nr = numericRobot(robot);
      // the URDF's <dynamics damping> becomes viscous friction (the Panda's 0.003 per joint)
      const damping = name === 'panda' ? 0.003 : 0;
      for (const l of doc.links as { friction?: { viscous: number; coulomb: number } }[])
        expect(l.friction ?? { viscous: 0, coulomb: 0 }).toEqual({ viscous: damping, coulomb: 0 });
      states.forEach((s: { q: number[]; qd: number[]; qdd: number[] }, k: number) => {
        const sym = evaluateDerivation(d, s);
        const ne = newtonEulerDynamics(nr, s.q, s.qd, s.qdd);
        // Pinocchio's rnea has no joint friction: its τ plus the damping's is ours
        const ref = {
          ...expected[k],
          tau: expected[k].tau.map((t: number, i: number) => t + damping * s.qd[i]!),
        };
        for (const x of ['tau', 'M', 'G', 'Cqd'] as const) {
          expect(relativeError(sym[x], ref[x]), `${name} ${x} state ${k}`).toBeLessThan(1e-9);
          expect(relativeError(ne[x], ref[x]), `${name} ${x} state ${k}`).toBeLessThan(1e-9);
        }
      });
    });
  }

  it('the command line: import prints the robot and its notes; eval on it matches', () => {
    let out = '';
    let err = '';
    const status = run(['import', join(URDF_DIR, 'panda.urdf'), '--tip', 'panda_hand'], {
      out: (s) => (out += s),
      err: (s) => (err += s),
    });
    expect(status).toBe(0);
    expect(err).toContain(
      'dynagen: note: locked at 0 and merged into the chain: panda_finger_joint1, panda_finger_joint2',
    );
    // the page's Panda example is this import
    const example = JSON.parse(
      readFileSync(join(__dirname, '..', '..', 'examples', 'panda.json'), 'utf8'),
    );
    expect(JSON.parse(out).links).toEqual(example.links);
  });
});

/** A URDF of our own with a fixed joint, an off-chain branch, odd axes and a prismatic joint. */
function ourUrdf(seed: number): { text: string; chain: string[] } {
  const r = rng(seed);
  const { vec, inertial } = urdfPieces(r);
  const types = ['revolute', 'continuous', 'prismatic', 'revolute'];
  const parts = [`<robot name="ours${seed}">`, '<link name="base"/>'];
  const chain: string[] = [];
  let parent = 'base';
  types.forEach((t, i) => {
    const link = `l${i + 1}`;
    parts.push(`<link name="${link}">${inertial()}</link>`);
    const axis = i % 2 === 0 ? vec(-1, 1) : '0 0 1';
    parts.push(
      `<joint name="j${i + 1}" type="${t}"><parent link="${parent}"/><child link="${link}"/><origin xyz="${vec(-0.3, 0.3)}" rpy="${vec(-1.5, 1.5)}"/><axis xyz="${axis}"/>${t !== 'continuous' ? '<limit lower="-2" upper="2" effort="1" velocity="1"/>' : ''}</joint>`,
    );
    chain.push(`j${i + 1}`);
    parent = link;
    if (i === 1) {
      // a fixed sensor and an off-chain gripper joint hanging from l2
      parts.push(`<link name="sensor">${inertial()}</link>`);
      parts.push(
        `<joint name="fix" type="fixed"><parent link="l2"/><child link="sensor"/><origin xyz="${vec(-0.1, 0.1)}" rpy="${vec(-1, 1)}"/></joint>`,
      );
      parts.push(`<link name="finger">${inertial()}</link>`);
      parts.push(
        `<joint name="grip" type="prismatic"><parent link="sensor"/><child link="finger"/><origin xyz="${vec(-0.1, 0.1)}"/><axis xyz="0 1 0"/><limit lower="0" upper="0.04" effort="1" velocity="1"/></joint>`,
      );
    }
  });
  parts.push(`<link name="tool">${inertial()}</link>`);
  parts.push(
    `<joint name="tool_fix" type="fixed"><parent link="${parent}"/><child link="tool"/><origin xyz="0 0 0.1" rpy="0.3 0 0"/></joint>`,
  );
  parts.push('</robot>');
  return { text: parts.join('\n'), chain };
}

describe('URDF import: our own files against Newton-Euler on the URDF tree', () => {
  for (const seed of [1, 2, 3, 4, 5]) {
    it(`random URDF ${seed}: fixed joints, a locked branch, odd axes, a prismatic joint`, () => {
      const { text, chain } = ourUrdf(seed);
      const g: V = [0.3, -1.2, -9.6];
      const { doc, notes } = importUrdf(text, { tip: 'l4', gravity: g });
      expect(notes.join('\n')).toContain('locked at 0 and merged into the chain: grip');
      const robot = parseRobotOrThrow(doc);
      const nr = numericRobot(robot);
      const r = rng(100 + seed);
      for (let k = 0; k < 3; k++) {
        const v = () => Array.from({ length: 4 }, () => 2 * r() - 1);
        const [q, qd, qdd] = [v(), v(), v()];
        const ref = urdfDynamics(text, chain, q, qd, qdd, g);
        const ne = newtonEulerDynamics(nr, q, qd, qdd);
        expect(relativeError(ne.tau, ref.tau), 'tau').toBeLessThan(1e-9);
        expect(relativeError(ne.M, ref.M), 'M').toBeLessThan(1e-9);
        expect(relativeError(ne.G, ref.G), 'G').toBeLessThan(1e-9);
      }
    });
    it(`random URDF ${seed} in the urdf convention: closed form and Newton-Euler against the tree`, () => {
      const { text, chain } = ourUrdf(seed);
      const g: V = [0.3, -1.2, -9.6];
      const { doc } = importUrdf(text, { tip: 'l4', gravity: g, convention: 'urdf' });
      const robot = parseRobotOrThrow(doc);
      const d = derive(robot);
      const nr = numericRobot(robot);
      const r = rng(200 + seed);
      for (let k = 0; k < 3; k++) {
        const v = () => Array.from({ length: 4 }, () => 2 * r() - 1);
        const [q, qd, qdd] = [v(), v(), v()];
        const ref = urdfDynamics(text, chain, q, qd, qdd, g);
        for (const got of [
          evaluateDerivation(d, { q, qd, qdd }),
          newtonEulerDynamics(nr, q, qd, qdd),
        ]) {
          expect(relativeError(got.tau, ref.tau), 'tau').toBeLessThan(1e-9);
          expect(relativeError(got.M, ref.M), 'M').toBeLessThan(1e-9);
          expect(relativeError(got.G, ref.G), 'G').toBeLessThan(1e-9);
        }
      }
    });
  }
});

describe('URDF import: bad files', () => {
  const wrap = (body: string) => `<robot name="x"><link name="a"/><link name="b"/>${body}</robot>`;
  // a "billion laughs" file: ten entities, each ten of the one before
  const laughs =
    '<?xml version="1.0"?><!DOCTYPE robot [<!ENTITY lol0 "lol">' +
    Array.from({ length: 9 }, (_, k) => `<!ENTITY lol${k + 1} "${`&lol${k};`.repeat(10)}">`).join(
      '',
    ) +
    ']><robot name="&lol9;"><link name="a"/></robot>';
  const external =
    '<?xml version="1.0"?><!DOCTYPE robot [<!ENTITY x SYSTEM "file:///etc/passwd">]><robot name="&x;"><link name="a"/></robot>';
  const cases: [string, string, RegExp][] = [
    ['not XML', '<robot><link name="a">', /not well-formed XML/],
    ['a billion laughs', laughs, /declares XML entities .* does not expand/],
    ['an external entity', external, /declares XML entities .* does not expand/],
    ['no robot', '<thing/>', /no <robot> element/],
    [
      'floating on the chain',
      wrap('<joint name="f" type="floating"><parent link="a"/><child link="b"/></joint>'),
      /joint "f": a floating joint cannot be part/,
    ],
    [
      'planar on the chain',
      wrap('<joint name="p" type="planar"><parent link="a"/><child link="b"/></joint>'),
      /joint "p": a planar joint/,
    ],
    [
      'mimic on the chain',
      wrap(
        '<joint name="m" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/><mimic joint="x"/></joint>',
      ),
      /joint "m": <mimic> on the chain is read in the urdf convention \(--convention urdf\), or each joint its own with --no-mimic/,
    ],
    [
      'unknown type',
      wrap('<joint name="u" type="ball"><parent link="a"/><child link="b"/></joint>'),
      /joint "u": type "ball" is not one of/,
    ],
    [
      'bad origin',
      wrap(
        '<joint name="o" type="revolute"><parent link="a"/><child link="b"/><origin xyz="0 1"/></joint>',
      ),
      /joint "o" <origin xyz>: "0 1" is not three numbers/,
    ],
    [
      'missing link',
      wrap('<joint name="k" type="revolute"><parent link="a"/><child link="zz"/></joint>'),
      /joint "k": <child link="zz"> names no link/,
    ],
    [
      'negative mass',
      '<robot name="x"><link name="a"><inertial><mass value="-1"/><inertia ixx="1" iyy="1" izz="1"/></inertial></link></robot>',
      /link "a" <inertial> <mass>: value -1 is negative/,
    ],
  ];
  for (const [what, text, re] of cases) {
    it(what, () => {
      expect(() => importUrdf(text)).toThrow(UrdfError);
      expect(() => importUrdf(text)).toThrow(re);
    });
  }
  it('hostile files: nesting too deep, a chain too long', () => {
    const deep = `<robot name="x">${'<a>'.repeat(200_000)}${'</a>'.repeat(200_000)}</robot>`;
    expect(() => importUrdf(deep)).toThrow(UrdfError);
    const links = Array.from({ length: 3000 }, (_, i) => `<link name="l${i}"/>`).join('');
    const joints = Array.from(
      { length: 2999 },
      (_, i) =>
        `<joint name="j${i}" type="revolute"><parent link="l${i}"/><child link="l${i + 1}"/><axis xyz="0 0 1"/></joint>`,
    ).join('');
    expect(() => importUrdf(`<robot name="x">${links}${joints}</robot>`)).toThrow(
      /the chain has 2999 joints; dynagen takes at most 512/,
    );
  });

  it('several chains: the whole tree, in the urdf convention; modified DH refuses, listing the tips', () => {
    const { doc, tips, notes } = importUrdf(FIXTURE('panda.urdf'));
    expect(doc.convention).toBe('urdf');
    expect(tips).toEqual(expect.arrayContaining(['panda_leftfinger', 'panda_rightfinger']));
    expect(notes).toContain(
      'coupled: panda_finger_joint2 follows its <mimic> joint (q = multiplier · q_joint + offset); the equations are in the 8 independent joints',
    );
    expect((doc.links as { mimic?: unknown }[])[8]!.mimic).toEqual({
      joint: 'panda_finger_joint1',
      multiplier: 1,
      offset: 0,
    });
    expect(importUrdf(FIXTURE('panda.urdf'), { mimic: false }).notes).toContain(
      '<mimic> not modelled (--no-mimic): panda_finger_joint2, each a joint of its own',
    );
    expect((doc.links as { name: string }[]).map((l) => l.name)).toEqual([
      ...[1, 2, 3, 4, 5, 6, 7].map((k) => `panda_joint${k}`),
      'panda_finger_joint1',
      'panda_finger_joint2',
    ]);
    expect(() => importUrdf(FIXTURE('panda.urdf'), { convention: 'modified' })).toThrow(
      /the robot is a tree of 3 chains, which DH rows cannot describe: .*choose one chain with --tip: .*panda_leftfinger/,
    );
  });
  it('the command line imports a tree whole unless asked for DH rows', () => {
    const out = (argv: string[]) => {
      let o = '';
      let e = '';
      const status = run(argv, { out: (s) => (o += s), err: (s) => (e += s) });
      return { status, o, e };
    };
    const whole = out(['import', join(URDF_DIR, 'panda.urdf')]);
    expect(whole.status).toBe(0);
    expect(JSON.parse(whole.o).links).toHaveLength(9);
    expect(whole.e).toContain('dynagen: note: the whole tree: 9 joints');
    const dh = out(['import', join(URDF_DIR, 'panda.urdf'), '--convention', 'modified']);
    expect(dh.status).toBe(2);
    expect(dh.e).toMatch(/which DH rows cannot describe/);
  });
  it('the command line names the file, exit 2', () => {
    let err = '';
    const status = run(['import', join(URDF_DIR, 'panda.urdf'), '--tip', 'nope'], {
      out: () => {},
      err: (s) => (err += s),
    });
    expect(status).toBe(2);
    expect(err).toMatch(/^dynagen: .*panda\.urdf: --tip: there is no link "nope"\n$/);
  });
});
