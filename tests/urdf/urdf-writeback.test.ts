/**
 * The URDF back as it came (issue 34 part 1): a robot imported from a URDF is written back
 * into that file. Unchanged, the file comes back byte for byte (every fixture, chains and
 * whole trees, and random trees with fixed links, meshes and comments); identified, a line
 * diff of the two files shows only <inertial> values, <dynamics> and the rotor inertia
 * extension (and the merged links' inertials, replaced by a comment); the written file
 * imported again gives the identified numbers, and Pinocchio loads it and reproduces the
 * identified robot's τ to 1e-9 (DYNAGEN_PYTHON with pinocchio: .ci/run installs it; without
 * it that part is skipped, except in CI). A robot whose geometry was edited gets a new file
 * and a note naming the field.
 */
import { spawnSync } from 'node:child_process';
import { mkdtempSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { afterAll, describe, expect, it } from 'vitest';
import { baseParameters } from '../../src/identification/base-params';
import { consistentFit } from '../../src/identification/consistent-fit';
import { excitationLog } from '../../src/identification/excitation';
import { fitBaseParameters } from '../../src/identification/fit';
import { identifiedRobot } from '../../src/identification/identified-robot';
import { identificationModel } from '../../src/identification/standard-params';
import { newtonEulerDynamics } from '../../src/numeric/newton-euler';
import { numericRobot, type NumericRobot } from '../../src/numeric/numeric-robot';
import { parseRobotOrThrow } from '../../src/robot/parse';
import type { RobotModel } from '../../src/robot/types';
import { importUrdf, withSource, type ImportOptions } from '../../src/urdf/urdf-import';
import { identifiedUrdf, writeBackUrdf } from '../../src/urdf/urdf-writeback';
import { xmlSpans } from '../../src/urdf/xml-spans';
import { relativeError } from '../helpers/compare';
import { URDF_DIR } from '../helpers/paths';
import { rng } from '../helpers/random';
import { randomState } from '../helpers/random-robot';

const PYTHON = process.env.DYNAGEN_PYTHON ?? 'python3';
const hasPinocchio = spawnSync(PYTHON, ['-c', 'import pinocchio']).status === 0;
const dir = mkdtempSync(join(tmpdir(), 'dynagen-writeback-'));
afterAll(() => rmSync(dir, { recursive: true, force: true }));

const read = (f: string) => readFileSync(join(URDF_DIR, f), 'utf8');
function imported(text: string, options: ImportOptions = {}): RobotModel {
  return parseRobotOrThrow(withSource(importUrdf(text, options).doc, text, options));
}

/** The lines of b that differ from a's (an LCS line diff): removed and added lines. */
function lineDiff(a: string, b: string): { removed: string[]; added: string[] } {
  const A = a.split('\n');
  const B = b.split('\n');
  const L = Array.from({ length: A.length + 1 }, () => new Int32Array(B.length + 1));
  for (let i = A.length - 1; i >= 0; i--)
    for (let j = B.length - 1; j >= 0; j--)
      L[i]![j] = A[i] === B[j] ? L[i + 1]![j + 1]! + 1 : Math.max(L[i + 1]![j]!, L[i]![j + 1]!);
  const removed: string[] = [];
  const added: string[] = [];
  let i = 0;
  let j = 0;
  while (i < A.length || j < B.length) {
    if (i < A.length && j < B.length && A[i] === B[j]) {
      i++;
      j++;
    } else if (j < B.length && (i === A.length || L[i]![j + 1]! >= L[i + 1]![j]!))
      added.push(B[j++]!);
    else removed.push(A[i++]!);
  }
  return { removed, added };
}

/** An identified robot: the consistent fit (friction too) of a noisy log of the robot itself. */
function identify(model: RobotModel): NumericRobot {
  const b = baseParameters(identificationModel(model, { friction: true }));
  const log = excitationLog(numericRobot(model), { samples: 400, dt: 0.025, noise: 0.05, seed: 7 });
  const c = consistentFit(b, fitBaseParameters(b, log));
  return identifiedRobot(b.idm, numericRobot(model), c.consistent.standard);
}

/** A random URDF tree with the habits of real files: fixed links with bodies, meshes, comments. */
function randomUrdf(seed: number): string {
  const r = rng(seed);
  const n = (lo: number, hi: number) => (lo + (hi - lo) * r()).toFixed(4);
  const v = (lo: number, hi: number) => `${n(lo, hi)} ${n(lo, hi)} ${n(lo, hi)}`;
  const inertial = () => {
    const a = 0.02 + 0.05 * r();
    const b = 0.02 + 0.05 * r();
    const c = Math.abs(a - b) + 0.01 + 0.03 * r();
    return `    <inertial>\n      <origin xyz="${v(-0.1, 0.1)}" rpy="${v(-1, 1)}"/>\n      <mass value="${n(0.5, 3)}"/>\n      <inertia ixx="${a.toFixed(4)}" ixy="0.001" ixz="-0.002" iyy="${b.toFixed(4)}" iyz="0.0005" izz="${c.toFixed(4)}"/>\n    </inertial>`;
  };
  const out = [
    '<?xml version="1.0"?>',
    '<!-- a robot no test has seen -->',
    '<robot name="random">',
    '  <link name="base"/>',
  ];
  const links = ['base'];
  for (let k = 1; k <= 6; k++) {
    const parent = links[Math.floor(r() * links.length)]!;
    const fixed = r() < 0.3;
    out.push(
      `  <link name="l${k}">`,
      `    <visual><geometry><mesh filename="package://random/meshes/l${k}.stl" scale="0.001 0.001 0.001"/></geometry></visual>`,
      inertial(),
      `    <collision><geometry><cylinder radius="0.05" length="0.2"/></geometry></collision>`,
      '  </link>',
      `  <joint name="j${k}" type="${fixed ? 'fixed' : r() < 0.2 ? 'prismatic' : r() < 0.5 ? 'continuous' : 'revolute'}">`,
      `    <parent link="${parent}"/>`,
      `    <child link="l${k}"/>`,
      `    <origin xyz="${v(-0.3, 0.3)}" rpy="${r() < 0.5 ? '1.5708 0 -1.5708' : v(-1.2, 1.2)}"/>`,
      `    <axis xyz="${r() < 0.5 ? '0 0 1' : v(-1, 1)}"/>`,
      `    <limit lower="-2.5" upper="2.5" effort="87" velocity="2.175"/>`,
      ...(r() < 0.5 ? [`    <dynamics damping="${n(0, 2)}" friction="${n(0, 0.1)}"/>`] : []),
      '  </joint>',
    );
    links.push(`l${k}`);
  }
  out.push('  <gazebo reference="l1"><material>Gazebo/Grey</material></gazebo>', '</robot>', '');
  return out.join('\n');
}

const CASES: { id: string; text: string; options: ImportOptions; locked?: string[] }[] = [
  // each finger its own joint: identification is for independent joints so far (issue 33)
  { id: 'panda, the whole tree', text: read('panda.urdf'), options: { mimic: false } },
  {
    id: 'panda, the chain to the hand (modified DH)',
    text: read('panda.urdf'),
    options: { tip: 'panda_hand' },
    locked: ['panda_finger_joint1', 'panda_finger_joint2'],
  },
  { id: 'ur5 (modified DH)', text: read('ur5_robot.urdf'), options: {} },
  { id: 'ur5 (urdf)', text: read('ur5_robot.urdf'), options: { convention: 'urdf' } },
  { id: 'dual panda tree', text: read('dual-panda.urdf'), options: { mimic: false } },
  { id: 'xarm7-like', text: read('xarm7-like.urdf'), options: {} },
  { id: 'so101-like', text: read('so101-like.urdf'), options: {} },
  { id: 'random tree 1', text: randomUrdf(341), options: {} },
  { id: 'random tree 2 (numbers as written)', text: randomUrdf(342), options: { snap: false } },
  { id: 'random tree 3 (numbers as written)', text: randomUrdf(343), options: { snap: false } },
];

describe('the URDF back as it came', () => {
  it.each(CASES)('$id: unchanged, byte for byte', ({ text, options }) => {
    const model = imported(text, options);
    const back = identifiedUrdf(model, numericRobot(model));
    expect(back.writtenBack).toBe(true);
    expect(back.urdf).toBe(text);
  });

  it.each(CASES)(
    '$id: identified, only inertials, dynamics and rotor inertias change; read back, the same numbers',
    ({ text, options }) => {
      const model = imported(text, options);
      const id = identify(model);
      const written = writeBackUrdf(model.source!, id);
      const { removed, added } = lineDiff(text, written);
      expect(added.length).toBeGreaterThan(0);
      const allowed =
        /<(origin|mass|inertia|dynamics|dynagen:rotor_inertia)\b|<robot\b|<!-- dynagen: /;
      for (const line of added) expect(line).toMatch(allowed);
      for (const line of removed)
        expect(line).toMatch(/<(origin|mass|inertia|dynamics)\b|<robot\b|<\/?inertial>/);
      // names, meshes, limits as they came
      for (const kept of text.match(
        /<(visual|mesh|limit|joint|child|parent|collision|gazebo)\b[^>]*>/g,
      ) ?? [])
        expect(written).toContain(kept);
      // read again with the same options: the identified numbers, to the 12 digits (and the
      // 1e-12 floor) that import writes, a centre of mass to the 1e-9 m that its snap reads as
      // CAD noise
      const again = numericRobot(parseRobotOrThrow(importUrdf(written, options).doc));
      const near = (a: number, b: number, floor = 1e-12) =>
        Math.abs(a - b) <= 1e-11 * Math.abs(b) + floor;
      again.links.forEach((l, i) => {
        const w = id.links[i]!;
        expect(
          relativeError([l.mass, ...l.inertiaCom.flat()], [w.mass, ...w.inertiaCom.flat()]),
        ).toBeLessThan(1e-11);
        l.com.forEach((x, k) => expect(near(x, w.com[k]!, 2e-9)).toBe(true));
        for (const k of ['viscous', 'coulomb', 'Ia'] as const) {
          expect(near(l[k], w[k])).toBe(true);
          expect(w[k]).toBeGreaterThanOrEqual(0);
        }
      });
    },
  );

  it('merged links: the body goes on the joint’s child link, their inertials become a comment', () => {
    const text = read('panda.urdf');
    const model = imported(text, { tip: 'panda_hand' });
    const written = writeBackUrdf(model.source!, identify(model));
    const root = xmlSpans(written);
    const link = (name: string) =>
      root.children.find((c) => c.name === 'link' && c.attrs.get('name')?.value === name)!;
    const hasInertial = (name: string) => link(name).children.some((c) => c.name === 'inertial');
    expect(hasInertial('panda_link7')).toBe(true);
    for (const merged of ['panda_hand', 'panda_leftfinger', 'panda_rightfinger']) {
      expect(hasInertial(merged)).toBe(false);
      expect(written.slice(link(merged).start, link(merged).end)).toMatch(
        /<!-- dynagen: this link's inertial is identified as part of the body of link "panda_link7" \(joint "panda_joint7"\)/,
      );
    }
  });

  it('a robot whose geometry was edited gets a new URDF and a note naming the field', () => {
    const text = read('ur5_robot.urdf');
    const doc = withSource(importUrdf(text).doc, text) as { links: { d: number }[] };
    doc.links[2]!.d = 0.25;
    const model = parseRobotOrThrow(doc);
    const back = identifiedUrdf(model, numericRobot(model));
    expect(back.writtenBack).toBe(false);
    expect(back.note).toMatch(/geometry is no longer its source file's \(links\[2\]\.d\)/);
    expect(back.urdf).toMatch(/exported by dynagen/);
  });

  it('a source that is not a URDF object is refused, naming the field', () => {
    const doc = importUrdf(read('ur5_robot.urdf')).doc;
    for (const [source, path] of [
      ['panda.urdf', 'source'],
      [{ format: 'mjcf', text: '' }, 'source.format'],
      [{ format: 'urdf', text: 3 }, 'source.text'],
      [{ format: 'urdf', text: '', import: { tip: 3 } }, 'source.import.tip'],
      [{ format: 'urdf', text: '', import: { flip: true } }, 'source.import.flip'],
    ] as const)
      expect(() => parseRobotOrThrow({ ...doc, source })).toThrow(
        new RegExp(`^${path.replace(/\./g, '\\.')}:`),
      );
  });

  describe.skipIf(!hasPinocchio && !process.env.CI)('Pinocchio', () => {
    it.each(CASES)(
      '$id: Pinocchio loads the identified file and reproduces its τ to 1e-9',
      ({ id, text, options: asked, locked }) => {
        // the file's numbers as written (1.5708 as 1.5708), as Pinocchio reads them
        const options = { ...asked, snap: false };
        const model = imported(text, options);
        const robot = identify(model);
        const urdf = join(dir, `${id.replace(/\W+/g, '_')}.urdf`);
        writeFileSync(urdf, writeBackUrdf(model.source!, robot));
        const r = rng(91);
        const states = Array.from({ length: 4 }, () => randomState(r, robot.links.length));
        const statesPath = `${urdf}.states.json`;
        writeFileSync(statesPath, JSON.stringify({ states }));
        const py = spawnSync(
          PYTHON,
          [join(__dirname, 'pinocchio', 'urdf_tau.py'), urdf, statesPath, ...(locked ?? [])],
          { encoding: 'utf8' },
        );
        expect(py.stderr).toBe('');
        const pin = JSON.parse(py.stdout) as {
          names: string[];
          damping: number[];
          friction: number[];
          tau: number[][];
        };
        expect(pin.names).toEqual(importUrdf(text, options).bodies.map((b) => b.joint));
        states.forEach((s, k) =>
          expect(
            relativeError(pin.tau[k]!, newtonEulerDynamics(robot, s.q, s.qd, s.qdd).tau),
          ).toBeLessThan(1e-9),
        );
      },
    );
  });
});
