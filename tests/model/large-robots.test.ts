/**
 * Robots of any size (issue 32 part 1): a 101-joint dual-arm mobile manipulator (a generated
 * URDF with the habits of real files, tests/helpers/mobile-manipulator.ts) imports whole with
 * its joints named; eval takes the recursion by itself, with a note; its τ, M, G and C q̇ agree
 * with the independent numeric Newton-Euler to 1e-12 and τ with Pinocchio to 1e-9 (pin from
 * DYNAGEN_PYTHON; skipped without it, except in CI); the generated C of tau, M and fd
 * (compiled at -O0: the straight-line code of a 101-joint tree is 1 MB) agrees with them to
 * 1e-12, and its JavaScript C(q, q̇) gives C q̇; 512 links is the guard on memory, named in the message.
 */
import { spawnSync } from 'node:child_process';
import { mkdtempSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { pathToFileURL } from 'node:url';
import { afterAll, describe, expect, it } from 'vitest';
import { generateCode } from '../../src/codegen/generate';
import { newtonEulerDynamics } from '../../src/numeric/newton-euler';
import { numericRobot } from '../../src/numeric/numeric-robot';
import { parseRobot, parseRobotOrThrow } from '../../src/robot/parse';
import { importUrdf } from '../../src/urdf/urdf-import';
import { cli } from '../helpers/cli';
import { relativeError } from '../helpers/compare';
import { mobileManipulatorUrdf } from '../helpers/mobile-manipulator';
import { rng } from '../helpers/random';
import { randomState } from '../helpers/random-robot';

const PYTHON = process.env.DYNAGEN_PYTHON ?? 'python3';
const hasPinocchio = spawnSync(PYTHON, ['-c', 'import pinocchio']).status === 0;
const dir = mkdtempSync(join(tmpdir(), 'dynagen-large-'));
afterAll(() => rmSync(dir, { recursive: true, force: true }));

const N = 101;
const text = mobileManipulatorUrdf(N);
const urdfPath = join(dir, 'dual_arm_mobile.urdf');
writeFileSync(urdfPath, text);
// the file's numbers as written (1.5708 as 1.5708), as Pinocchio reads them
const imported = importUrdf(text, { snap: false });
const robot = parseRobotOrThrow(imported.doc);
const nr = numericRobot(robot);
const r = rng(3201);
const states = Array.from({ length: 3 }, () => randomState(r, N));
const statesPath = join(dir, 'states.json');
writeFileSync(statesPath, JSON.stringify({ states }));
// for Pinocchio, which numbers a tree's joints in its own order: the states' joint names
const namedStatesPath = join(dir, 'named-states.json');
writeFileSync(namedStatesPath, JSON.stringify({ states, names: robot.links.map((l) => l.name) }));

describe('a 101-joint dual-arm mobile manipulator', () => {
  it('imports whole, every joint a coordinate named as in the URDF', () => {
    expect(robot.links).toHaveLength(N);
    expect(robot.links.map((l) => l.name)).toEqual(imported.bodies.map((b) => b.joint));
    expect(robot.links[0]!.name).toBe('wheel_left_joint');
    expect(robot.links.map((l) => l.name)).toContain('arm_right_7_joint');
  });

  it('eval takes the recursion by itself, says so, and agrees with Newton-Euler to 1e-12', () => {
    // as import reads it (1.5708 as π/2: no generic angle, only the size routes it)
    const snapped = importUrdf(text).doc;
    const nr = numericRobot(parseRobotOrThrow(snapped));
    const doc = join(dir, 'robot.json');
    writeFileSync(doc, JSON.stringify(snapped));
    const out = cli('eval', doc, statesPath);
    expect(out.status).toBe(0);
    expect(out.err).toMatch(/note: 101 joints .*evaluated by the generated Newton-Euler recursion/);
    const { results } = JSON.parse(out.out) as {
      results: { tau: number[]; M: number[][]; G: number[]; Cqd: number[] }[];
    };
    states.forEach((s, k) => {
      const ref = newtonEulerDynamics(nr, s.q, s.qd, s.qdd);
      for (const key of ['tau', 'M', 'G', 'Cqd'] as const)
        expect(relativeError(results[k]![key], ref[key]), key).toBeLessThan(1e-12);
    });
  });

  it.skipIf(!hasPinocchio && !process.env.CI)('τ agrees with Pinocchio to 1e-9', () => {
    const py = spawnSync(
      PYTHON,
      [join(__dirname, '..', 'urdf', 'pinocchio', 'urdf_tau.py'), urdfPath, namedStatesPath],
      { encoding: 'utf8' },
    );
    expect(py.stderr).toBe('');
    const pin = JSON.parse(py.stdout) as { names: string[]; tau: number[][] };
    expect(pin.names).toEqual(robot.links.map((l) => l.name));
    states.forEach((s, k) =>
      expect(
        relativeError(pin.tau[k]!, newtonEulerDynamics(nr, s.q, s.qd, s.qdd).tau),
      ).toBeLessThan(1e-9),
    );
  });

  it('its generated C (tau, M, fd; gcc -O0) agrees with Newton-Euler to 1e-12', () => {
    const code = generateCode(robot, {
      lang: 'c',
      name: 'big',
      functions: ['tau', 'M', 'fd'],
      split: false,
      version: 'test',
    });
    for (const f of code.files) writeFileSync(join(dir, f.name), f.content);
    writeFileSync(
      join(dir, 'main.c'),
      `#include <stdio.h>
void big_tau(const double *q, const double *qd, const double *qdd, const double *p, double *tau);
void big_M(const double *q, const double *p, double *M);
void big_fd(const double *q, const double *qd, const double *tau, const double *p, double *qdd);
enum { n = ${N} };
static double q[n], qd[n], qdd[n], tau[n], M[n * n], a[n];
int main(void) {
  while (1) {
    for (int k = 0; k < n; k++) if (scanf("%lf", &q[k]) != 1) return 0;
    for (int k = 0; k < n; k++) if (scanf("%lf", &qd[k]) != 1) return 1;
    for (int k = 0; k < n; k++) if (scanf("%lf", &qdd[k]) != 1) return 1;
    big_tau(q, qd, qdd, 0, tau);
    big_M(q, 0, M);
    big_fd(q, qd, tau, 0, a);
    for (int k = 0; k < n; k++) printf("%.17g ", tau[k]);
    for (int k = 0; k < n * n; k++) printf("%.17g ", M[k]);
    for (int k = 0; k < n; k++) printf("%.17g ", a[k]);
    printf("\\n");
  }
}
`,
    );
    const cc = spawnSync('gcc', ['-std=c99', '-O0', '-o', 'run', 'main.c', 'big.c', '-lm'], {
      cwd: dir,
      encoding: 'utf8',
    });
    expect(cc.stderr).toBe('');
    const input = states.map((s) => [...s.q, ...s.qd, ...s.qdd].join(' ')).join('\n') + '\n';
    const run = spawnSync(join(dir, 'run'), [], { input, encoding: 'utf8' });
    expect(run.status).toBe(0);
    run.stdout
      .trim()
      .split('\n')
      .forEach((line, k) => {
        const v = line.trim().split(' ').map(Number);
        const s = states[k]!;
        const ref = newtonEulerDynamics(nr, s.q, s.qd, s.qdd);
        expect(relativeError(v.slice(0, N), ref.tau)).toBeLessThan(1e-12);
        expect(relativeError(v.slice(N, N + N * N), ref.M.flat())).toBeLessThan(1e-12);
        // fd of its own τ: q̈ back
        expect(relativeError(v.slice(N + N * N), s.qdd)).toBeLessThan(1e-9);
      });
  });

  it('its generated JavaScript C(q, q̇) gives C q̇ as Newton-Euler does, to 1e-12', async () => {
    const code = generateCode(robot, {
      lang: 'js',
      name: 'big',
      functions: ['C'],
      version: 'test',
    });
    for (const f of code.files) writeFileSync(join(dir, f.name), f.content);
    const m = await import(pathToFileURL(join(dir, 'big.js')).href);
    for (const s of states) {
      const C = m.C(s.q, s.qd, []) as ArrayLike<number>; // row-major
      const Cqd = Array.from({ length: N }, (_, i) =>
        s.qd.reduce((a, x, j) => a + C[i * N + j]! * x, 0),
      );
      const zero = new Array<number>(N).fill(0);
      const ref = newtonEulerDynamics(nr, s.q, s.qd, zero);
      expect(relativeError(Cqd, ref.Cqd)).toBeLessThan(1e-12);
    }
  });

  it('512 links is the guard on memory, said with the field', () => {
    const link = { type: 'R', mass: '1' };
    const ok = parseRobot({ links: Array.from({ length: 512 }, () => link) });
    expect(ok.ok).toBe(true);
    const refused = parseRobot({ links: Array.from({ length: 513 }, () => link) });
    expect(refused.ok).toBe(false);
    if (!refused.ok)
      expect(refused.errors[0]).toEqual({
        path: 'links',
        message: expect.stringMatching(/^at most 512 links are supported, got 513/),
      });
  });
});
