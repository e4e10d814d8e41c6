/**
 * Forces from outside (issue 31 part 3): τ = M q̈ + C q̇ + G − Σ J_Fᵀ w_F and the forward
 * dynamics M q̈ = τ + Σ J_Fᵀ w_F − C q̇ − G agree with Pinocchio's rnea and aba with `fext` to
 * 1e-9 on the fixture URDFs, random URDF trees and a 101-joint robot, in the three references;
 * on random robots of both DH conventions with prismatic joints, τ_ext equals J_refᵀ w with the
 * frame's Jacobian in the wrench's own reference; a force that carries a pendulum's weight at
 * its tip holds it still in `simulate --wrench`; eval prints tauExt; bad wrenches name the field.
 */
import { spawnSync } from 'node:child_process';
import { mkdtempSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { afterAll, describe, expect, it } from 'vitest';
import type { JacobianReference } from '../../src/algorithms/frame-kinematics';
import { newtonEulerModel } from '../../src/numeric/forward-model';
import { framesAtState } from '../../src/numeric/frames';
import { rnea } from '../../src/numeric/newton-euler';
import { numericRobot } from '../../src/numeric/numeric-robot';
import {
  externalTorques,
  resolveWrenches,
  WRENCH_REFERENCES,
  type ExternalWrench,
} from '../../src/numeric/wrenches';
import { parseRobotOrThrow } from '../../src/robot/parse';
import { exportUrdf } from '../../src/urdf/urdf-export';
import { importUrdf } from '../../src/urdf/urdf-import';
import { cli } from '../helpers/cli';
import { hasPinocchio, PYTHON, runPinocchioScript } from '../helpers/pinocchio';
import { relativeError } from '../helpers/compare';
import { FRAME_URDF_CASES } from '../helpers/frame-urdfs';
import { rng, uniform } from '../helpers/random';
import { randomRobot, randomState } from '../helpers/random-robot';

const dir = mkdtempSync(join(tmpdir(), 'dynagen-wrenches-'));
afterAll(() => rmSync(dir, { recursive: true, force: true }));

/** One to three wrenches on frames drawn from `frames`, each in a random reference. */
function randomWrenches(r: () => number, frames: readonly string[]): ExternalWrench[] {
  const v = (): [number, number, number] => [
    uniform(r, -20, 20),
    uniform(r, -20, 20),
    uniform(r, -20, 20),
  ];
  return Array.from({ length: 1 + Math.floor(r() * 3) }, () => ({
    frame: frames[Math.floor(r() * frames.length)]!,
    force: v(),
    moment: v(),
    reference: WRENCH_REFERENCES[Math.floor(r() * 3)]!,
  }));
}

describe('wrenches from outside', () => {
  describe.skipIf(!hasPinocchio && !process.env.CI)('against Pinocchio', () => {
    it.each(FRAME_URDF_CASES)(
      '$id: rnea and aba with fext to 1e-9, in the three references',
      ({ id, text, options, frames }) => {
        const model = parseRobotOrThrow(importUrdf(text, { ...options, snap: false }).doc);
        const nr = numericRobot(model);
        const n = model.links.length;
        const names =
          frames.length > 0
            ? frames
            : model.frames!.filter((_, k) => k % 3 === 1).map((f) => f.name);
        const r = rng(31);
        const states = Array.from({ length: 4 }, () => ({
          ...randomState(r, n),
          wrenches: randomWrenches(r, names),
        }));
        // every reference at least once
        states[0]!.wrenches = WRENCH_REFERENCES.map((reference, k) => ({
          ...states[0]!.wrenches[0]!,
          frame: names[k % names.length]!,
          reference,
        }));
        const file = join(dir, id.replace(/\W+/g, '_'));
        const py = runPinocchioScript('urdf_wrench.py', file, text, {
          states,
          names: model.links.map((l) => l.name),
        });
        expect(py.stderr).toBe('');
        const pin = JSON.parse(py.stdout).results as { tau: number[]; qdd: number[] }[];
        const forward = newtonEulerModel(nr);
        states.forEach((s, k) => {
          const ext = externalTorques(nr, resolveWrenches(model, s.wrenches), s.q);
          const tau0 = rnea(nr, s.q, s.qd, s.qdd);
          const tau = tau0.map((t, i) => t - ext[i]!);
          expect(relativeError(tau, pin[k]!.tau), `state ${k} tau`).toBeLessThan(1e-9);
          const qdd = new Float64Array(n);
          forward.forward(
            s.q,
            s.qd,
            tau0.map((t, i) => t + ext[i]!),
            qdd,
          );
          expect(relativeError(Array.from(qdd), pin[k]!.qdd), `state ${k} qdd`).toBeLessThan(1e-9);
        });
      },
    );
  });

  describe.skipIf(!hasPinocchio && !process.env.CI)('DH robots against Pinocchio', () => {
    it.each([
      ['standard', 6, false],
      ['standard', 5, true],
      ['modified', 6, false],
      ['modified', 7, true],
    ] as const)(
      'random %s-DH robots (%s joints, tree %s) with prismatic joints, loaded by Pinocchio as their exported URDF: frames and wrenches to 1e-9',
      (convention, n, tree) => {
        const plain = parseRobotOrThrow(randomRobot(rng(4400 + n), { n, convention, tree }));
        const nr0 = numericRobot(plain);
        // Pinocchio's link i is the joint frame: DH frame i in modified DH; in standard DH frame
        // i-1 · Rz(θ0) Tz(d0), which is at Rx(-α_i), Rx(-α_i)·(-a_i, 0, 0) in DH frame i
        // (urdf/urdf-export.ts)
        const model = parseRobotOrThrow({
          ...randomRobot(rng(4400 + n), { n, convention, tree }),
          frames: nr0.links.map((l, i) => ({
            name: `u${i + 1}`,
            link: i + 1,
            xyz: convention === 'standard' ? [-l.a, 0, 0] : [0, 0, 0],
            rpy: [convention === 'standard' ? -l.alpha : 0, 0, 0],
          })),
        });
        const nr = numericRobot(model);
        const file = join(dir, `dh_${convention}_${n}_${tree}`);
        writeFileSync(`${file}.urdf`, exportUrdf(plain));
        const names = model.frames!.map((f) => f.name);
        const pinNames = names.map((f) => f.replace(/^u/, 'link'));
        const r = rng(19);
        const states = Array.from({ length: 3 }, () => ({
          ...randomState(r, n),
          wrenches: randomWrenches(r, pinNames),
        }));
        writeFileSync(
          `${file}.json`,
          JSON.stringify({
            states,
            names: model.links.map((_, i) => `joint${i + 1}`),
            gravity: nr.gravity,
          }),
        );
        const run = (script: string, ...args: string[]) => {
          const py = spawnSync(
            PYTHON,
            [
              join(__dirname, '..', 'urdf', 'pinocchio', script),
              `${file}.urdf`,
              `${file}.json`,
              ...args,
            ],
            { encoding: 'utf8', maxBuffer: 1 << 28 },
          );
          expect(py.stderr).toBe('');
          return JSON.parse(py.stdout).results;
        };
        const pinFrames = run('urdf_frames.py', ...pinNames) as {
          frames: Record<
            string,
            { pose: number[][]; J: Record<string, number[][]>; drift: number[] }
          >;
          com: number[];
        }[];
        const pinWrench = run('urdf_wrench.py') as { tau: number[]; qdd: number[] }[];
        states.forEach((s, k) => {
          const ours = framesAtState(model, nr, names, s.q, s.qd);
          names.forEach((f, i) => {
            const a = ours.frames[f]!;
            const b = pinFrames[k]!.frames[pinNames[i]!]!;
            expect(relativeError(a.pose, b.pose), `${f} pose`).toBeLessThan(1e-9);
            for (const ref of ['local', 'world', 'local_world_aligned'] as const)
              expect(relativeError(a.J[ref], b.J[ref]!), `${f} J ${ref}`).toBeLessThan(1e-9);
            expect(relativeError(a.drift, b.drift, 1), `${f} drift`).toBeLessThan(1e-9);
          });
          expect(relativeError(ours.com, pinFrames[k]!.com)).toBeLessThan(1e-9);
          const ws = s.wrenches.map((w) => ({ ...w, frame: w.frame.replace(/^link/, 'u') }));
          const ext = externalTorques(nr, resolveWrenches(model, ws), s.q);
          const tau0 = rnea(nr, s.q, s.qd, s.qdd);
          expect(
            relativeError(
              tau0.map((t, i) => t - ext[i]!),
              pinWrench[k]!.tau,
            ),
            `state ${k} tau`,
          ).toBeLessThan(1e-9);
          const qdd = new Float64Array(n);
          newtonEulerModel(nr).forward(
            s.q,
            s.qd,
            tau0.map((t, i) => t + ext[i]!),
            qdd,
          );
          expect(relativeError(Array.from(qdd), pinWrench[k]!.qdd), `state ${k} qdd`).toBeLessThan(
            1e-9,
          );
        });
      },
    );
  });

  it.each([
    ['standard', 5, false],
    ['modified', 6, false],
    ['urdf', 4, true],
  ] as const)(
    'random %s-convention robots (trees: %s) with prismatic joints: τ_ext = J_refᵀ w in each reference',
    (convention, n, tree) => {
      for (let seed = 0; seed < 3; seed++) {
        const model = parseRobotOrThrow({
          ...randomRobot(rng(500 + seed * 11 + n), { n, convention, tree }),
          frames: [
            { name: 'tool', link: n, xyz: [0.1, -0.05, 0.2], rpy: [0.3, -0.2, 1.1] },
            { name: 'mid', link: 2, xyz: [-0.2, 0.1, 0], rpy: [1, 0, 0.5] },
          ],
        });
        const nr = numericRobot(model);
        const r = rng(700 + seed);
        const s = randomState(r, n);
        for (const reference of WRENCH_REFERENCES) {
          for (const frame of ['tool', 'mid', 'link1']) {
            const w = { ...randomWrenches(r, [frame])[0]!, reference };
            const J = framesAtState(model, nr, [frame], s.q, s.qd).frames[frame]!.J[
              reference as JacobianReference
            ];
            const wv = [...w.force, ...w.moment];
            const expected = J[0]!.map((_, j) => J.reduce((a, row, k) => a + row[j]! * wv[k]!, 0));
            const ext = externalTorques(nr, resolveWrenches(model, [w]), s.q);
            expect(relativeError(ext, expected, 1), `${frame} ${reference}`).toBeLessThan(1e-12);
          }
        }
        // two wrenches add
        const ws = randomWrenches(rng(seed), ['tool', 'mid']);
        const sum = ws
          .map((w) => externalTorques(nr, resolveWrenches(model, [w]), s.q))
          .reduce((a, b) => a.map((x, i) => x + b[i]!));
        expect(
          relativeError(externalTorques(nr, resolveWrenches(model, ws), s.q), sum),
        ).toBeLessThan(1e-14);
      }
    },
  );

  // a 1 m, 1 kg pendulum about z, its mass at its tip, gravity −y: a force m g up at the tip
  // (base axes) carries its weight at every angle
  const pendulum = {
    convention: 'standard',
    gravity: [0, -9.81, 0],
    links: [
      { type: 'R', a: 1, mass: 1, com: [0, 0, 0], inertia: { xx: 0.01, yy: 0.01, zz: 0.01 } },
    ],
    frames: [{ name: 'tip', link: 1 }],
  };

  it('eval: a force carrying the weight makes the holding torque 0; tauExt is printed', () => {
    const robot = join(dir, 'pendulum.json');
    writeFileSync(robot, JSON.stringify(pendulum));
    const states = join(dir, 'pendulum-states.json');
    const up = { frame: 'tip', force: [0, 9.81, 0] };
    writeFileSync(
      states,
      JSON.stringify({
        states: [
          { q: [0.4], wrenches: [up] },
          // the same force in the tip's own axes (x along the link, y across it, at q = 0.4)
          {
            q: [0.4],
            wrenches: [
              {
                frame: 'tip',
                force: [9.81 * Math.sin(0.4), 9.81 * Math.cos(0.4), 0],
                reference: 'local',
              },
            ],
          },
          // in the base frame about the base origin: the moment of the force at the tip
          {
            q: [0.4],
            wrenches: [
              {
                frame: 'tip',
                force: [0, 9.81, 0],
                moment: [0, 0, Math.cos(0.4) * 9.81],
                reference: 'world',
              },
            ],
          },
          { q: [0.4] },
        ],
      }),
    );
    for (const method of ['symbolic', 'recursion', 'newton-euler']) {
      const out = cli('eval', robot, states, '--method', method);
      expect(out.status, out.err).toBe(0);
      const r = JSON.parse(out.out).results as { tau: number[]; tauExt?: number[] }[];
      for (const k of [0, 1, 2]) {
        expect(r[k]!.tau[0]).toBeCloseTo(0, 12);
        expect(r[k]!.tauExt![0]).toBeCloseTo(9.81 * Math.cos(0.4), 12);
      }
      expect(r[3]!.tauExt).toBeUndefined();
      expect(r[3]!.tau[0]).toBeCloseTo(9.81 * Math.cos(0.4), 12);
    }
  });

  it('simulate --wrench: the weight carried, the pendulum stays; pushed, it moves', () => {
    const robot = join(dir, 'pendulum.json');
    writeFileSync(robot, JSON.stringify(pendulum));
    const held = cli(
      'simulate',
      robot,
      '--q0',
      '0.4',
      '--t',
      '0.5',
      '--wrench',
      'tip:0,9.81,0,0,0,0',
    );
    expect(held.status, held.err).toBe(0);
    const q = JSON.parse(held.out).q as number[][];
    expect(Math.abs(q[q.length - 1]![0]! - 0.4)).toBeLessThan(1e-9);
    // the same in the tip's axes, and without it the pendulum falls
    const local = cli(
      'simulate',
      robot,
      '--q0',
      '0.4',
      '--t',
      '0.5',
      '--wrench',
      `tip:${9.81 * Math.sin(0.4)},${9.81 * Math.cos(0.4)},0,0,0,0:local`,
    );
    expect(local.status, local.err).toBe(0);
    // (local axes turn with the pendulum: the force is only vertical at q = 0.4)
    const ql = JSON.parse(local.out).q as number[][];
    expect(Math.abs(ql[1]![0]! - 0.4)).toBeLessThan(1e-9);
    const free = JSON.parse(cli('simulate', robot, '--q0', '0.4', '--t', '0.5').out)
      .q as number[][];
    expect(free[free.length - 1]![0]!).toBeLessThan(0);
    // two wrenches: a moment about z of +2 N·m turns it up
    const two = cli(
      'simulate',
      robot,
      '--q0',
      '0.4',
      '--t',
      '0.2',
      '--wrench',
      'tip:0,9.81,0,0,0,0',
      '--wrench',
      'link1:0,0,0,0,0,2',
    );
    const q2 = JSON.parse(two.out).q as number[][];
    expect(q2[q2.length - 1]![0]!).toBeGreaterThan(0.4);
  });

  it('bad wrenches: one message naming the field', () => {
    const robot = join(dir, 'pendulum.json');
    writeFileSync(robot, JSON.stringify(pendulum));
    const states = join(dir, 'bad-states.json');
    const cases: [unknown, RegExp][] = [
      [[{ frame: 'hand', force: [1, 0, 0] }], /frames: there is no frame "hand"/],
      [
        [{ frame: 'tip', force: [1, 0] }],
        /states\[0\]\.wrenches\[0\]\.force: must be an array of 3/,
      ],
      [
        [{ frame: 'tip', reference: 'base' }],
        /states\[0\]\.wrenches\[0\]\.reference: must be one of local, world, local_world_aligned/,
      ],
      [[{ frame: 'tip', torque: [0, 0, 1] }], /states\[0\]\.wrenches\[0\]\.torque: unknown field/],
      [[{ force: [0, 0, 1] }], /states\[0\]\.wrenches\[0\]\.frame: must be the name of a frame/],
      [{ frame: 'tip' }, /states\[0\]\.wrenches: must be an array/],
    ];
    for (const [wrenches, re] of cases) {
      writeFileSync(states, JSON.stringify({ states: [{ q: [0], wrenches }] }));
      const out = cli('eval', robot, states);
      expect(out.status).toBe(2);
      expect(out.err.trim().split('\n')).toHaveLength(1);
      expect(out.err).toMatch(re);
    }
    for (const [arg, re] of [
      ['tip:1,2,3', /--wrench must be FRAME:fx,fy,fz,mx,my,mz/],
      [':1,2,3,4,5,6', /--wrench must be FRAME/],
      ['tip:1,2,3,4,5,x', /--wrench must be FRAME/],
      ['hand:1,2,3,4,5,6', /there is no frame "hand"/],
    ] as const) {
      const out = cli('simulate', robot, '--wrench', arg);
      expect(out.status).toBe(2);
      expect(out.err).toMatch(re);
    }
    writeFileSync(
      states,
      JSON.stringify({ states: [{ q: [0], wrenches: [{ frame: 'tip', force: [1, 0, 0] }] }] }),
    );
    const identify = cli('identify', robot, states);
    expect(identify.status).toBe(2);
    expect(identify.err).toMatch(/states\[0\]\.wrenches: identify .* remove the wrenches/);
  });
});
