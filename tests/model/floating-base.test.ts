/**
 * The floating base (issue 32 part 2): a free-flyer root, one more joint model, against
 * Pinocchio's buildModelFromUrdf(path, JointModelFreeFlyer()) in its own q and v conventions:
 * rnea, crba, nonLinearEffects, computeGeneralizedGravity, aba, ccrba (Ag, hg, com, mass, Ig)
 * and dccrba (dAg v) to 1e-9 on a quadruped (Solo-12), a 29-joint humanoid (Unitree G1), the
 * Panda tree, random floating trees and a 101-joint mobile manipulator; and the robot format's
 * floating base, its checks and messages.
 */
import { mkdirSync, mkdtempSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { pathToFileURL } from 'node:url';
import { afterAll, describe, expect, it } from 'vitest';
import { generateCode } from '../../src/codegen/generate';
import {
  checkConfiguration,
  configurationSizes,
  integrateConfiguration,
} from '../../src/numeric/configuration';
import { centroidalN, forwardDynamicsN, massMatrixN, rnea } from '../../src/numeric/newton-euler';
import { numericRobot } from '../../src/numeric/numeric-robot';
import { parseRobot, parseRobotOrThrow } from '../../src/robot/parse';
import { exportUrdf } from '../../src/urdf/urdf-export';
import { importUrdf } from '../../src/urdf/urdf-import';
import { hasPinocchio, runPinocchioScript } from '../helpers/pinocchio';
import { relativeError } from '../helpers/compare';
import { randomTree } from '../helpers/frame-urdfs';
import { mobileManipulatorUrdf } from '../helpers/mobile-manipulator';
import { URDF_DIR } from '../helpers/paths';
import { rng, uniform } from '../helpers/random';
import { randomRobot } from '../helpers/random-robot';

const dir = mkdtempSync(join(tmpdir(), 'dynagen-floating-'));
afterAll(() => rmSync(dir, { recursive: true, force: true }));
const read = (f: string) => readFileSync(join(URDF_DIR, f), 'utf8');

/** A random tree whose root link has a body of its own (randomTree's root has none). */
function randomFloatingTree(seed: number): string {
  return randomTree(seed).replace(
    '<link name="base"/>',
    `<link name="base"><inertial><origin xyz="0.02 -0.03 0.05" rpy="0.3 -0.2 0.1"/><mass value="${(3 + seed / 100).toFixed(3)}"/><inertia ixx="0.05" iyy="0.06" izz="0.07" ixy="0.002" ixz="-0.001" iyz="0.003"/></inertial></link>`,
  );
}

export const FLOATING_CASES: { id: string; text: string }[] = [
  { id: 'Solo-12 quadruped', text: read('solo12.urdf') },
  { id: 'Unitree G1 humanoid (29 joints)', text: read('g1_29dof.urdf') },
  { id: 'Panda tree, free-flying', text: read('panda.urdf') },
  { id: 'random floating tree 1', text: randomFloatingTree(81) },
  { id: 'random floating tree 2', text: randomFloatingTree(82) },
  { id: 'random tree with a massless root', text: randomTree(83) },
  { id: '101-joint mobile manipulator, floating', text: mobileManipulatorUrdf(101) },
];

/** A random unit quaternion (x, y, z, w). */
function unitQuaternion(r: () => number): number[] {
  const x = [0, 1, 2, 3].map(() => uniform(r, -1, 1));
  const n = Math.hypot(...x);
  return x.map((v) => v / n);
}

interface PinResult {
  rnea: number[];
  crba: number[][];
  nle: number[];
  g: number[];
  aba: number[];
  Ag: number[][];
  hg: number[];
  com: number[];
  mass: number;
  Ig: number[][];
  dAg_v: number[];
  integrate: number[];
  dtau_dq: number[][];
  dtau_dv: number[][];
  dqdd_dq: number[][];
  dqdd_dv: number[][];
  Minv: number[][];
}

/** The robot without joint friction (Pinocchio's rnea and aba have none). */
function withoutFriction(doc: Record<string, unknown>): Record<string, unknown> {
  const links = (doc.links as Record<string, unknown>[]).map((l) =>
    Object.fromEntries(Object.entries(l).filter(([k]) => k !== 'friction')),
  );
  return { ...doc, links };
}

/** The generated JavaScript of tau's and fd's derivatives, imported. */
async function derivativeModule(id: string, doc: Record<string, unknown>) {
  const code = generateCode(parseRobotOrThrow(withoutFriction(doc)), {
    lang: 'js',
    name: 'robot',
    version: 'test',
    functions: ['dtau', 'dfd'],
  });
  const d = join(dir, `js-${id.replace(/\W+/g, '_')}`);
  mkdirSync(d, { recursive: true });
  for (const f of code.files) writeFileSync(join(d, f.name), f.content);
  type Fn = (...a: number[][]) => Record<string, Float64Array>;
  return (await import(pathToFileURL(join(d, 'robot.js')).href)) as Record<string, Fn>;
}

describe('floating base', () => {
  describe.skipIf(!hasPinocchio && !process.env.CI)(
    'against Pinocchio with a free-flyer root',
    () => {
      it.each(FLOATING_CASES)(
        '$id: rnea, crba, nle, g, aba, ccrba, dccrba, integrate and the derivatives to 1e-9',
        async ({ id, text }) => {
          // each joint its own, as urdf_floating.py loads it (without mimic=True; the Panda's
          // fingers coupled are tests/model/coupling.test.ts's)
          const doc = importUrdf(text, { floating: true, snap: false, mimic: false }).doc;
          const model = parseRobotOrThrow(doc);
          // the derivatives' code is O(n²): not for the 101-joint robot
          const derivatives =
            model.links.length <= 40 ? await derivativeModule(id, doc) : undefined;
          expect(model.base).toBe('floating');
          const nr = numericRobot(model);
          const { nq, nv } = configurationSizes(nr);
          const n = model.links.length;
          expect([nq, nv]).toEqual([7 + n, 6 + n]);
          const r = rng(41);
          const vec = (k: number, s: number) => Array.from({ length: k }, () => uniform(r, -s, s));
          const states = Array.from({ length: 3 }, () => ({
            q: [...vec(3, 2), ...unitQuaternion(r), ...vec(n, 2)],
            qd: vec(nv, 1),
            qdd: vec(nv, 1),
            tau: vec(nv, 5),
          }));
          const file = join(dir, id.replace(/\W+/g, '_'));
          const py = runPinocchioScript('urdf_floating.py', file, text, {
            states,
            names: model.links.map((l) => l.name),
          });
          expect(py.stderr).toBe('');
          const pin = JSON.parse(py.stdout).results as PinResult[];
          const zero = new Array<number>(nv).fill(0);
          states.forEach((s, k) => {
            const p = pin[k]!;
            const at = `state ${k}`;
            expect(relativeError(rnea(nr, s.q, s.qd, s.qdd), p.rnea), `${at} rnea`).toBeLessThan(
              1e-9,
            );
            expect(relativeError(massMatrixN(nr, s.q), p.crba), `${at} crba`).toBeLessThan(1e-9);
            expect(relativeError(rnea(nr, s.q, s.qd, zero), p.nle), `${at} nle`).toBeLessThan(1e-9);
            expect(relativeError(rnea(nr, s.q, zero, zero), p.g), `${at} g`).toBeLessThan(1e-9);
            expect(
              relativeError(forwardDynamicsN(nr, s.q, s.qd, s.tau), p.aba),
              `${at} aba`,
            ).toBeLessThan(1e-9);
            const c = centroidalN(nr, s.q, s.qd);
            expect(relativeError(c.Ag, p.Ag), `${at} Ag`).toBeLessThan(1e-9);
            expect(relativeError(c.hg, p.hg), `${at} hg`).toBeLessThan(1e-9);
            expect(relativeError([...c.com], p.com), `${at} com`).toBeLessThan(1e-9);
            expect(relativeError([c.mass], [p.mass]), `${at} mass`).toBeLessThan(1e-12);
            expect(
              relativeError(
                c.Ig.map((row) => [...row]),
                p.Ig,
              ),
              `${at} Ig`,
            ).toBeLessThan(1e-9);
            expect(relativeError(c.dAgV, p.dAg_v), `${at} dAg v`).toBeLessThan(1e-9);
            const moved = [...s.q];
            integrateConfiguration(
              nr,
              s.q,
              s.qd.map((x) => 0.1 * x),
              1,
              moved,
            );
            // a quaternion and its negative are one orientation
            if (moved[6]! * p.integrate[6]! < 0) for (let j = 3; j < 7; j++) moved[j] = -moved[j]!;
            expect(relativeError(moved, p.integrate), `${at} integrate`).toBeLessThan(1e-12);
            if (!derivatives) return;
            const rows = (x: Float64Array) =>
              Array.from({ length: nv }, (_, r) => Array.from(x.subarray(r * nv, r * nv + nv)));
            const dt = derivatives.tau_derivatives!(s.q, s.qd, s.qdd, []);
            expect(relativeError(rows(dt.dtau_dq!), p.dtau_dq), `${at} dtau_dq`).toBeLessThan(1e-9);
            expect(relativeError(rows(dt.dtau_dqd!), p.dtau_dv), `${at} dtau_dv`).toBeLessThan(
              1e-9,
            );
            const df = derivatives.fd_derivatives!(s.q, s.qd, s.tau, []);
            expect(relativeError(rows(df.dqdd_dq!), p.dqdd_dq), `${at} dqdd_dq`).toBeLessThan(1e-9);
            expect(relativeError(rows(df.dqdd_dqd!), p.dqdd_dv), `${at} dqdd_dv`).toBeLessThan(
              1e-9,
            );
            expect(relativeError(rows(df.Minv!), p.Minv), `${at} Minv`).toBeLessThan(1e-9);
          });
        },
      );
    },
  );

  describe.skipIf(!hasPinocchio && !process.env.CI)(
    'random floating robots of every convention, exported as URDF, against Pinocchio',
    () => {
      it.each([
        ['standard', false, 'com'],
        ['modified', true, 'origin'],
        ['urdf', true, 'com'],
        ['standard', true, 'origin'],
      ] as const)('%s DH (tree %s, inertia about %s)', (convention, tree, inertiaFrame) => {
        const r = rng(convention.length * 31 + (tree ? 7 : 0));
        const doc = {
          ...randomRobot(r, { n: 6, convention, tree, inertiaFrame }),
          base: 'floating',
          baseBody: {
            name: 'hull',
            mass: 4.2,
            com: [0.03, -0.02, 0.05],
            inertia: { xx: 0.3, yy: 0.4, zz: 0.35, xy: 0.01, xz: -0.02, yz: 0.015 },
          },
        };
        const model = parseRobotOrThrow(doc);
        const nr = numericRobot(model);
        const { nv } = configurationSizes(nr);
        const n = model.links.length;
        const vec = (k: number, s: number) => Array.from({ length: k }, () => uniform(r, -s, s));
        const states = [0, 1].map(() => ({
          q: [...vec(3, 1), ...unitQuaternion(r), ...vec(n, 1.5)],
          qd: vec(nv, 1),
          qdd: vec(nv, 1),
          tau: vec(nv, 3),
        }));
        const file = join(dir, `random-${convention}-${tree}-${inertiaFrame}`);
        const py = runPinocchioScript('urdf_floating.py', file, exportUrdf(model), {
          states,
          names: model.links.map((_, i) => `joint${i + 1}`),
          gravity: nr.gravity,
        });
        expect(py.stderr).toBe('');
        const pin = JSON.parse(py.stdout).results as PinResult[];
        states.forEach((s, k) => {
          const p = pin[k]!;
          expect(relativeError(rnea(nr, s.q, s.qd, s.qdd), p.rnea), 'rnea').toBeLessThan(1e-9);
          expect(relativeError(massMatrixN(nr, s.q), p.crba), 'crba').toBeLessThan(1e-9);
          expect(relativeError(forwardDynamicsN(nr, s.q, s.qd, s.tau), p.aba), 'aba').toBeLessThan(
            1e-9,
          );
          const c = centroidalN(nr, s.q, s.qd);
          expect(relativeError(c.Ag, p.Ag), 'Ag').toBeLessThan(1e-9);
          expect(relativeError(c.dAgV, p.dAg_v), 'dAg v').toBeLessThan(1e-9);
        });
        // and back: import --floating of the export is the same robot (a tree's joints in the
        // importer's depth-first order: matched by name)
        const backModel = parseRobotOrThrow(
          importUrdf(readFileSync(`${file}.urdf`, 'utf8'), {
            floating: true,
            snap: false,
            gravity: nr.gravity,
          }).doc,
        );
        const order = backModel.links.map((l) => Number(l.name!.replace('joint', '')) - 1);
        const pick = (x: number[], base: number) => [
          ...x.slice(0, base),
          ...order.map((k) => x[base + k]!),
        ];
        const s = states[0]!;
        expect(
          relativeError(
            rnea(numericRobot(backModel), pick(s.q, 7), pick(s.qd, 6), pick(s.qdd, 6)),
            pick(rnea(nr, s.q, s.qd, s.qdd), 6),
          ),
        ).toBeLessThan(1e-9);
      });
    },
  );

  it('τ = rnea(q, v, fd(τ)) and the base needs no wrench when it floats free', () => {
    const model = parseRobotOrThrow(importUrdf(read('solo12.urdf'), { floating: true }).doc);
    const nr = numericRobot(model);
    const { nv } = configurationSizes(nr);
    const r = rng(5);
    const q = [0.1, -0.2, 0.3, ...unitQuaternion(r), ...model.links.map(() => uniform(r, -1, 1))];
    const v = Array.from({ length: nv }, () => uniform(r, -1, 1));
    const tau = [0, 0, 0, 0, 0, 0, ...model.links.map(() => uniform(r, -3, 3))];
    const a = forwardDynamicsN(nr, q, v, tau);
    expect(relativeError(rnea(nr, q, v, a), tau, 1)).toBeLessThan(1e-12);
    // a robot dropped with no torques falls at g: the base's linear acceleration is its
    // gravity in its own axes when nothing moves
    const still = forwardDynamicsN(
      nr,
      q,
      new Array<number>(nv).fill(0),
      new Array<number>(nv).fill(0),
    );
    const com = centroidalN(nr, q, new Array<number>(nv).fill(0));
    const comAcc = (() => {
      // ḣ_G = A_G a + Ȧ_G v, l̇ = m c̈
      const l = [0, 1, 2].map((row) => com.Ag[row]!.reduce((s, x, k) => s + x * still[k]!, 0));
      return l.map((x) => x / com.mass);
    })();
    expect(relativeError(comAcc, [0, 0, -9.81])).toBeLessThan(1e-12);
  });

  it('the robot format: base floating needs a baseBody, and states are checked by field', () => {
    const links = [{ type: 'R', a: 0.5, mass: 1, com: [0.1, 0, 0], inertia: { zz: 0.01 } }];
    const body = { mass: 2, com: [0, 0, 0.1], inertia: { xx: 0.1, yy: 0.1, zz: 0.1 } };
    const missing = parseRobot({ base: 'floating', links });
    expect(missing.ok).toBe(false);
    if (!missing.ok) expect(missing.errors[0]!.path).toBe('baseBody');
    const onFixed = parseRobot({ links, baseBody: body });
    expect(!onFixed.ok && onFixed.errors[0]!.path).toBe('baseBody');
    const badKind = parseRobot({ links, base: 'flying' });
    expect(!badKind.ok && badKind.errors[0]!.message).toMatch(/"fixed" or "floating"/);
    const badBody = parseRobot({ links, base: 'floating', baseBody: { ...body, spin: 1 } });
    expect(!badBody.ok && badBody.errors[0]!.path).toBe('baseBody.spin');
    const model = parseRobotOrThrow({ links, base: 'floating', baseBody: body });
    const nr = numericRobot(model);
    expect(configurationSizes(nr)).toEqual({ nq: 8, nv: 7 });
    const good = { q: [0, 0, 0, 0, 0, 0, 1, 0.3], qd: new Array(7).fill(0) };
    expect(() => checkConfiguration(nr, good)).not.toThrow();
    expect(() => checkConfiguration(nr, { q: [0, 0, 0, 0.3] })).toThrow(
      /state\.q: .*7 \+ 1 numbers/,
    );
    expect(() => checkConfiguration(nr, { q: [0, 0, 0, 0, 0, 0, 2, 0] })).toThrow(
      /state\.q\[3\.\.6\].*norm 2\.00000/,
    );
    expect(() => checkConfiguration(nr, { ...good, qd: [0, 0, 0] })).toThrow(/state\.qd: .*6 \+ 1/);
  });

  it('a massless finger leaves M singular: import says so, forward dynamics refuse naming the joint', () => {
    // a hand's joint whose link has no mass or inertia (Romeo's and iCub's URDFs have such)
    const text = randomFloatingTree(84).replace(
      '</robot>',
      '<link name="finger"/><joint name="finger_joint" type="revolute"><parent link="l6"/><child link="finger"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint></robot>',
    );
    const { doc, notes } = importUrdf(text, { floating: true });
    expect(notes.join('\n')).toMatch(
      /M is singular \(joint \d+ \(finger_joint\) moves no mass or inertia .*: there are no forward dynamics/,
    );
    const nr = numericRobot(parseRobotOrThrow(doc));
    const { nq, nv } = configurationSizes(nr);
    const q = new Array<number>(nq).fill(0.2);
    q.splice(3, 4, 0, 0, 0, 1);
    expect(() => forwardDynamicsN(nr, q, new Array(nv).fill(0), new Array(nv).fill(0))).toThrow(
      /M is singular \(joint \d+ moves no mass/,
    );
  });

  it('import --floating keeps the root body and refuses what it cannot mean', () => {
    const text = read('solo12.urdf');
    const { doc, notes } = importUrdf(text, { floating: true });
    expect(doc.base).toBe('floating');
    expect((doc.baseBody as { name: string }).name).toBe('base_link');
    expect(notes.some((n) => /floating base: the root link "base_link" is free/.test(n))).toBe(
      true,
    );
    expect(() => importUrdf(text, { floating: true, tip: 'FL_FOOT' })).toThrow(
      /--tip with --floating/,
    );
    expect(() => importUrdf(text, { floating: true, base: 'FL_SHOULDER' })).toThrow(
      /floating base is the root link "base_link"/,
    );
    expect(() => importUrdf(text, { floating: true, convention: 'modified' })).toThrow(
      /urdf convention/,
    );
  });
});
