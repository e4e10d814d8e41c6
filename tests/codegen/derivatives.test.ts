/**
 * The generated derivatives (issue 22): NAME_tau_derivatives (∂τ/∂q, ∂τ/∂q̇) and
 * NAME_fd_derivatives (∂q̈/∂q, ∂q̈/∂q̇, M⁻¹) in JavaScript, imported and run, for every
 * example, every reference robot and random robots (R/P, both DH conventions, urdf joints,
 * friction, trees) with standard, grouped and base parameters: against central finite
 * differences of the generated τ and fd (relative 1e-6), M⁻¹ against M, and the same
 * functions in C, Python and Octave against the JavaScript (1e-12) for a subset.
 */
import { spawnSync } from 'node:child_process';
import { mkdirSync, mkdtempSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { pathToFileURL } from 'node:url';
import { afterAll, describe, expect, it } from 'vitest';
import { generateCode } from '../../src/codegen/generate';
import type { FunctionName } from '../../src/codegen/functions';
import type { Language } from '../../src/codegen/languages';
import { withBaseParameters } from '../../src/identification/base-code';
import { parseRobotOrThrow } from '../../src/robot/parse';
import type { RobotModel } from '../../src/robot/types';
import { importUrdf } from '../../src/urdf/urdf-import';
import { relativeError } from '../helpers/compare';
import { buildStrictC } from '../helpers/strict-c';
import { URDF_DIR, VECTORS_DIR, fixedBaseExamples } from '../helpers/paths';
import { rng } from '../helpers/random';
import { randomRobot } from '../helpers/random-robot';
import { couplingOf } from '../../src/model/coupling';

const EXAMPLES = join(__dirname, '..', '..', 'examples');
const dir = mkdtempSync(join(tmpdir(), 'dynagen-derivatives-'));
afterAll(() => rmSync(dir, { recursive: true, force: true }));
const has = (cmd: string, arg = '--version') => spawnSync(cmd, [arg]).status === 0;
const hasOctave = has('octave', '--version');

interface Case {
  readonly id: string;
  readonly robot: RobotModel;
}

const load = (file: string) => parseRobotOrThrow(JSON.parse(readFileSync(file, 'utf8')));
const urdf = (file: string, options = {}) =>
  parseRobotOrThrow(importUrdf(readFileSync(join(URDF_DIR, file), 'utf8'), options).doc);

export const DERIVATIVE_CASES: Case[] = [
  ...fixedBaseExamples()
    .filter((f) => f.endsWith('.json'))
    .map((f) => ({
      id: f.replace(/\.json$/, '').replace(/\W/g, '_'),
      robot: load(join(EXAMPLES, f)),
    })),
  ...['planar2r', 'stanford3', 'puma560'].flatMap((v) =>
    ['numeric', 'symbolic'].map((k) => ({
      id: `vec_${v}_${k}`,
      robot: load(join(VECTORS_DIR, `${v}.${k}.json`)),
    })),
  ),
  { id: 'ur5_urdf', robot: urdf('ur5_robot.urdf') },
  { id: 'panda_urdf', robot: urdf('panda.urdf', { tip: 'panda_link7' }) },
  {
    id: 'panda_urdf_joints',
    robot: urdf('panda.urdf', { tip: 'panda_link7', convention: 'urdf' }),
  },
  { id: 'xarm7_like_urdf', robot: urdf('xarm7-like.urdf') },
  { id: 'so101_like_urdf', robot: urdf('so101-like.urdf') },
  { id: 'dual_panda_tree', robot: urdf('dual-panda.urdf', { convention: 'urdf' }) },
  // coupled joints (issue 33): the derivatives with respect to y, through q(y)
  { id: 'gripper_mimic', robot: urdf('gripper-mimic.urdf') },
  ...Array.from({ length: 12 }, (_, k) => {
    const n = 1 + (k % 7);
    const convention = (['standard', 'modified', 'urdf'] as const)[k % 3]!;
    const doc = randomRobot(rng(900 + k), {
      n,
      convention,
      inertiaFrame: k % 4 < 2 ? 'com' : 'origin',
      symbolic: k % 3 === 1 ? 0.6 : 0,
      friction: k % 2 === 0,
      tree: k >= 8,
    });
    return {
      id: `random${k}_${convention}_${n}${k >= 8 ? '_tree' : ''}`,
      robot: parseRobotOrThrow(doc),
    };
  }),
];

type Mode = 'standard' | 'grouped' | 'base';
/** the coordinates: the joints, or a coupled robot's independent ones */
const coordinates = (c: Case) => couplingOf(c.robot)?.m ?? c.robot.links.length;
const FUNCTIONS: FunctionName[] = ['tau', 'M', 'fd', 'dtau', 'dfd'];

function generate(c: Case, lang: Language, params: Mode, parts?: { from: number; size: number }) {
  return generateCode(
    c.robot,
    withBaseParameters(c.robot, {
      lang,
      name: c.id,
      version: 'test',
      functions: FUNCTIONS,
      params,
      split: lang === 'c',
      ...(parts ? { parts } : {}),
    }),
  );
}

function writeAll(sub: string, files: readonly { name: string; content: string }[]): string {
  const d = join(dir, sub);
  mkdirSync(d, { recursive: true });
  for (const f of files) writeFileSync(join(d, f.name), f.content);
  return d;
}

type Vec = ArrayLike<number>;
interface Module {
  tau(q: Vec, qd: Vec, qdd: Vec, p: Vec): Float64Array;
  M(q: Vec, p: Vec): Float64Array;
  fd(q: Vec, qd: Vec, tau: Vec, p: Vec): Float64Array;
  tau_derivatives(
    q: Vec,
    qd: Vec,
    qdd: Vec,
    p: Vec,
  ): { dtau_dq: Float64Array; dtau_dqd: Float64Array };
  fd_derivatives(
    q: Vec,
    qd: Vec,
    tau: Vec,
    p: Vec,
  ): { dqdd_dq: Float64Array; dqdd_dqd: Float64Array; Minv: Float64Array };
  grouped?(ps: Vec): Float64Array;
}

/** ∂f/∂x_j by central differences, as an n × m row-major matrix (m = x's length). */
function centralJacobian(f: (x: number[]) => ArrayLike<number>, x: readonly number[]): number[] {
  const cols = x.map((xj, j) => {
    const h = 1e-5 * Math.max(1, Math.abs(xj));
    const up = [...x];
    const down = [...x];
    up[j] = xj + h;
    down[j] = xj - h;
    const [a, b] = [f(up), f(down)];
    return Array.from(a, (v, i) => (v - b[i]!) / (2 * h));
  });
  const n = cols[0]!.length;
  return Array.from(
    { length: n * x.length },
    (_, k) => cols[k % x.length]![Math.floor(k / x.length)]!,
  );
}

/** States away from q̇ = 0 (Coulomb friction's sgn jumps there). */
function states(n: number, seed: number) {
  const r = rng(seed);
  const away = () => (r() < 0.5 ? -1 : 1) * (0.2 + r());
  return [0, 1].map(() => ({
    q: Array.from({ length: n }, () => 3 * (2 * r() - 1)),
    qd: Array.from({ length: n }, away),
    qdd: Array.from({ length: n }, () => 2 * r() - 1),
  }));
}

function paramsOf(c: Case, m: Module): number[] {
  const own = c.robot.symbols.map((s) => c.robot.values[s]!);
  return m.grouped ? Array.from(m.grouped(own)) : own;
}

async function jsModule(c: Case, params: Mode): Promise<Module> {
  const code = generate(c, 'js', params);
  const d = writeAll(`js-${params}-${c.id}`, code.files);
  return (await import(pathToFileURL(join(d, `${c.id}.js`)).href)) as Module;
}

describe.each(DERIVATIVE_CASES)('derivatives of $id', (c) => {
  const n = coordinates(c);
  // base parameters of random robots past 4 joints take identification's slow route (tens of
  // seconds for generic axes); the examples and fixtures have them all (a coupled robot's
  // code is over its own parameters only)
  const modes = couplingOf(c.robot)
    ? ['standard']
    : ['standard', 'grouped', ...(c.id.startsWith('random') && n > 4 ? [] : ['base'])];
  it.each(modes as Mode[])(
    'JavaScript, %s parameters: against central differences of τ and fd',
    async (params) => {
      const m = await jsModule(c, params);
      const p = paramsOf(c, m);
      for (const s of states(n, 17 + n)) {
        const { dtau_dq, dtau_dqd } = m.tau_derivatives(s.q, s.qd, s.qdd, p);
        const scale = Math.max(1e-3, ...Array.from(m.tau(s.q, s.qd, s.qdd, p), Math.abs));
        const fdq = centralJacobian((q) => m.tau(q, s.qd, s.qdd, p), s.q);
        const fdqd = centralJacobian((qd) => m.tau(s.q, qd, s.qdd, p), s.qd);
        expect(relativeError(Array.from(dtau_dq), fdq, scale), 'dtau_dq').toBeLessThan(1e-6);
        expect(relativeError(Array.from(dtau_dqd), fdqd, scale), 'dtau_dqd').toBeLessThan(1e-6);

        const tau = Array.from(m.tau(s.q, s.qd, s.qdd, p));
        const { dqdd_dq, dqdd_dqd, Minv } = m.fd_derivatives(s.q, s.qd, tau, p);
        const qddScale = Math.max(1, ...s.qdd.map(Math.abs));
        const fq = centralJacobian((q) => m.fd(q, s.qd, tau, p), s.q);
        const fqd = centralJacobian((qd) => m.fd(s.q, qd, tau, p), s.qd);
        const ft = centralJacobian((t) => m.fd(s.q, s.qd, t, p), tau);
        expect(relativeError(Array.from(dqdd_dq), fq, qddScale), 'dqdd_dq').toBeLessThan(1e-6);
        expect(relativeError(Array.from(dqdd_dqd), fqd, qddScale), 'dqdd_dqd').toBeLessThan(1e-6);
        expect(relativeError(Array.from(Minv), ft), 'Minv against dfd/dtau').toBeLessThan(1e-6);
        // M M⁻¹ = I
        const M = m.M(s.q, p);
        const I = Array.from({ length: n * n }, (_, k) => {
          const [i, j] = [Math.floor(k / n), k % n];
          let x = 0;
          for (let l = 0; l < n; l++) x += M[i * n + l]! * Minv[l * n + j]!;
          return x;
        });
        const eye = Array.from({ length: n * n }, (_, k) => (k % (n + 1) === 0 ? 1 : 0));
        expect(relativeError(I, eye), 'M Minv = I').toBeLessThan(1e-9);
      }
    },
  );
});

/** Per state q, qd, qdd, tau on stdin; dtau_dq, dtau_dqd, dqdd_dq, dqdd_dqd, Minv on stdout. */
function harnessStates(c: Case, m: Module, p: number[]) {
  const n = coordinates(c);
  return states(n, 5 + n).map((s) => ({ ...s, tau: Array.from(m.tau(s.q, s.qd, s.qdd, p)) }));
}

function expected(m: Module, p: number[], list: ReturnType<typeof harnessStates>): number[] {
  return list.flatMap((s) => {
    const a = m.tau_derivatives(s.q, s.qd, s.qdd, p);
    const b = m.fd_derivatives(s.q, s.qd, s.tau, p);
    return [a.dtau_dq, a.dtau_dqd, b.dqdd_dq, b.dqdd_dqd, b.Minv].flatMap((x) => Array.from(x));
  });
}

const cHarness = (id: string, n: number, np: number) => `#include <stdio.h>
#include "${id}.h"
int main(void) {
  double q[${n}], qd[${n}], qdd[${n}], tau[${n}], p[${Math.max(np, 1)}] = {0};
  double a[${n * n}], b[${n * n}], c[${n * n}], d[${n * n}], e[${n * n}];
  int i;
  for (i = 0; i < ${np}; i++) if (scanf("%lf", &p[i]) != 1) return 1;
  for (;;) {
    for (i = 0; i < ${n}; i++) if (scanf("%lf", &q[i]) != 1) return 0;
    for (i = 0; i < ${n}; i++) if (scanf("%lf", &qd[i]) != 1) return 1;
    for (i = 0; i < ${n}; i++) if (scanf("%lf", &qdd[i]) != 1) return 1;
    for (i = 0; i < ${n}; i++) if (scanf("%lf", &tau[i]) != 1) return 1;
    ${id}_tau_derivatives(q, qd, qdd, p, a, b);
    ${id}_fd_derivatives(q, qd, tau, p, c, d, e);
    for (i = 0; i < ${n * n}; i++) printf("%.17g %.17g ", a[i], b[i]);
    for (i = 0; i < ${n * n}; i++) printf("%.17g %.17g %.17g ", c[i], d[i], e[i]);
    printf("\\n");
  }
}
`;

/** The C harness prints the five matrices interleaved; back to one after the other. */
function uninterleave(nums: number[], n: number): number[] {
  const per = 5 * n * n;
  const out: number[] = [];
  for (let k = 0; k < nums.length; k += per) {
    const s = nums.slice(k, k + per);
    const a = (m: number, stride: number, off: number) =>
      Array.from({ length: n * n }, (_, i) => s[m + i * stride + off]!);
    out.push(
      ...a(0, 2, 0),
      ...a(0, 2, 1),
      ...a(2 * n * n, 3, 0),
      ...a(2 * n * n, 3, 1),
      ...a(2 * n * n, 3, 2),
    );
  }
  return out;
}

// every third case (the 14-joint tree in JavaScript only: its C takes 20 s to compile)
const SUBSET = DERIVATIVE_CASES.filter((c, k) => k % 3 === 0 && c.robot.links.length <= 7);

describe.each(SUBSET)('derivatives of $id in C, Python and Octave', (c) => {
  const n = coordinates(c);
  const stdin = (p: number[], list: ReturnType<typeof harnessStates>) =>
    [p.join(' '), ...list.map((s) => [...s.q, ...s.qd, ...s.qdd, ...s.tau].join(' '))].join('\n') +
    '\n';

  // the same code whole and in parts of 25 statements (lang/parts.ts: what a humanoid's
  // derivatives are written as), every temporary crossing parts through the workspace
  for (const parts of [undefined, { from: 40, size: 25 }, { from: 40, size: 25, stack: 4 }])
    it(`C (gcc -Wall -Wextra -pedantic -Werror)${parts ? `, in parts${parts.stack ? ' on the heap' : ''},` : ''} equals the JavaScript`, async () => {
      const m = await jsModule(c, 'standard');
      const p = paramsOf(c, m);
      const list = harnessStates(c, m, p);
      const code = generate(c, 'c', 'standard', parts);
      // (a robot of four joints or more has functions past 40 statements)
      if (parts && n >= 4)
        expect(code.files.find((f) => f.name.endsWith('.c'))!.content).toMatch(/_part1\(/);
      const d = writeAll(`c-${c.id}${parts ? `-parts${parts.stack ?? ''}` : ''}`, code.files);
      writeFileSync(join(d, 'main.c'), cHarness(c.id, n, p.length));
      expect(buildStrictC(d, `${c.id}.c`)).toBe('');
      const run = spawnSync(join(d, 'run'), { input: stdin(p, list), encoding: 'utf8' });
      expect(run.status).toBe(0);
      const got = uninterleave(run.stdout.trim().split(/\s+/).map(Number), n);
      expect(relativeError(got, expected(m, p, list))).toBeLessThan(1e-12);
    });

  it('Python equals the JavaScript', async () => {
    const m = await jsModule(c, 'standard');
    const p = paramsOf(c, m);
    const list = harnessStates(c, m, p);
    const d = writeAll(`py-${c.id}`, generate(c, 'python', 'standard').files);
    const script = [
      'import sys, json',
      `import ${c.id} as r`,
      'lines = sys.stdin.read().split("\\n")',
      'p = [float(x) for x in lines[0].split()]',
      'out = []',
      'for line in lines[1:]:',
      '    v = [float(x) for x in line.split()]',
      '    if not v: continue',
      `    n = ${n}`,
      '    q, qd, qdd, tau = v[:n], v[n:2*n], v[2*n:3*n], v[3*n:]',
      '    a, b = r.tau_derivatives(q, qd, qdd, p)',
      '    c, d, e = r.fd_derivatives(q, qd, tau, p)',
      '    for m in (a, b, c, d, e):',
      '        out.extend(x for row in m for x in row)',
      'print(json.dumps(out))',
    ].join('\n');
    writeFileSync(join(d, 'run.py'), script);
    const run = spawnSync('python3', ['run.py'], {
      cwd: d,
      input: stdin(p, list),
      encoding: 'utf8',
    });
    expect(run.stderr).toBe('');
    expect(relativeError(JSON.parse(run.stdout), expected(m, p, list))).toBeLessThan(1e-12);
  });

  it.skipIf(!hasOctave && !process.env.CI)('Octave equals the JavaScript', async () => {
    const m = await jsModule(c, 'standard');
    const p = paramsOf(c, m);
    const list = harnessStates(c, m, p);
    const d = writeAll(`m-${c.id}`, generate(c, 'matlab', 'standard').files);
    writeFileSync(join(d, 'input.txt'), stdin(p, list));
    const script = [
      `n = ${n};`,
      'f = fopen("input.txt"); p = str2num(fgetl(f)); out = [];',
      'while true',
      '  l = fgetl(f); if ~ischar(l) || isempty(l), break; end',
      '  v = str2num(l);',
      "  q = v(1:n)'; qd = v(n+1:2*n)'; qdd = v(2*n+1:3*n)'; tau = v(3*n+1:4*n)';",
      `  [a, b] = ${c.id}_tau_derivatives(q, qd, qdd, p');`,
      `  [c, d, e] = ${c.id}_fd_derivatives(q, qd, tau, p');`,
      "  for m = {a, b, c, d, e}, x = m{1}'; out = [out; x(:)]; end",
      'end',
      'printf("%.17g ", out);',
    ].join('\n');
    writeFileSync(join(d, 'run.m'), script);
    const run = spawnSync('octave', ['--no-gui', '--quiet', 'run.m'], { cwd: d, encoding: 'utf8' });
    expect(run.status, run.stderr).toBe(0);
    const got = run.stdout.trim().split(/\s+/).map(Number);
    expect(relativeError(got, expected(m, p, list))).toBeLessThan(1e-12);
  });
});

describe('derivatives against Pinocchio (tests/fixtures/urdf/*.derivatives.json)', () => {
  for (const [name, file, tip, convention, states] of [
    ['ur5', 'ur5_robot.urdf', undefined, 'modified', 'ur5'],
    ['ur5', 'ur5_robot.urdf', undefined, 'urdf', 'ur5'],
    ['panda', 'panda.urdf', 'panda_hand', 'modified', 'panda'],
    ['panda', 'panda.urdf', 'panda_hand', 'urdf', 'panda'],
    ['panda-tree', 'panda.urdf', undefined, 'urdf', 'panda-tree'],
    ['dual-panda-tree', 'dual-panda.urdf', undefined, 'urdf', 'dual-panda-tree'],
  ] as const) {
    it(`${name} (${convention} joints): dtau and dfd to 1e-9`, async () => {
      const { doc } = importUrdf(readFileSync(join(URDF_DIR, file), 'utf8'), {
        ...(tip ? { tip } : {}),
        convention,
        mimic: false, // the fixtures are Pinocchio's without mimic=True
      });
      // Pinocchio's dynamics have no joint friction: the same robot without the URDF's damping
      const links = (doc.links as Record<string, unknown>[]).map(({ friction: _, ...l }) => l);
      const robot = parseRobotOrThrow({ ...doc, links });
      const c = { id: `pin_${name.replace(/\W/g, '_')}_${convention}`, robot };
      const m = await jsModule(c, 'standard');
      const fixture = (f: string) => JSON.parse(readFileSync(join(URDF_DIR, f), 'utf8'));
      const list = fixture(`${states}.states.json`).states as {
        q: number[];
        qd: number[];
        qdd: number[];
      }[];
      const ref = fixture(`${name}.derivatives.json`).results as Record<
        string,
        number[] | number[][]
      >[];
      list.forEach((s, k) => {
        const r = ref[k]!;
        const a = m.tau_derivatives(s.q, s.qd, s.qdd, []);
        const b = m.fd_derivatives(s.q, s.qd, r.tau as number[], []);
        const check = (got: Float64Array, want: number[][], what: string) =>
          expect(relativeError(Array.from(got), want.flat()), `${what} state ${k}`).toBeLessThan(
            1e-9,
          );
        check(a.dtau_dq, r.dtau_dq as number[][], 'dtau_dq');
        check(a.dtau_dqd, r.dtau_dqd as number[][], 'dtau_dqd');
        check(b.dqdd_dq, r.dqdd_dq as number[][], 'dqdd_dq');
        check(b.dqdd_dqd, r.dqdd_dqd as number[][], 'dqdd_dqd');
        check(b.Minv, r.Minv as number[][], 'Minv');
      });
    });
  }
});
