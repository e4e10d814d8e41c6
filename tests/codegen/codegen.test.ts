/**
 * Generated code run for real: C (gcc, warning-free as C99 and as C++), Python (python3),
 * MATLAB (Octave) and JavaScript (imported here), for every example, every reference
 * robot (both variants) and random robots of 1-7 joints (R/P mixes, both DH conventions,
 * both inertia frames) and random trees. Each function is compared with an independent reference at random
 * states: τ, M, G, C q̇ with the numeric Newton-Euler, C with the derivation's closed form,
 * fd with the q̈ that produced the Newton-Euler τ; all to 1e-9 relative. gcc and python3
 * are on every machine here; Octave (Debian's `octave`) is installed by .ci/run, and
 * without it the MATLAB check is skipped except in CI.
 */
import { spawnSync } from 'node:child_process';
import { mkdirSync, mkdtempSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { pathToFileURL } from 'node:url';
import { afterAll, describe, expect, it } from 'vitest';
import { generateCode } from '../../src/codegen/generate';
import { withBaseParameters } from '../../src/identification/base-code';
import { DEFAULT_FUNCTIONS, generatedFunctions } from '../../src/codegen/functions';
import { countOps } from '../../src/codegen/dag';
import type { Language } from '../../src/codegen/languages';
import { derive } from '../../src/dynamics/derive';
import { newtonEulerDynamics } from '../../src/numeric/newton-euler';
import { numericRobot } from '../../src/numeric/numeric-robot';
import { stateValues } from '../../src/numeric/state-values';
import { parseRobotOrThrow } from '../../src/robot/parse';
import type { RobotModel } from '../../src/robot/types';
import { relativeError } from '../helpers/compare';
import { VECTORS_DIR, fixedBaseExamples } from '../helpers/paths';
import { rng } from '../helpers/random';
import { randomRobot } from '../helpers/random-robot';
import {
  lift,
  pushDown,
  pushDownMatrix,
  randomMatrixRobot,
  randomMimicRobot,
  type CoupledCase,
} from '../helpers/coupled-robots';

const EXAMPLES = join(__dirname, '..', '..', 'examples');
const dir = mkdtempSync(join(tmpdir(), 'dynagen-codegen-'));
afterAll(() => rmSync(dir, { recursive: true, force: true }));
const has = (cmd: string, arg = '--version') => spawnSync(cmd, [arg]).status === 0;
const hasOctave = has('octave', '--version');

interface Case {
  readonly id: string;
  readonly robot: RobotModel;
  /** coupled joints (issue 33): the references are the tree's, projected explicitly */
  readonly coupled?: CoupledCase;
}

const load = (file: string) => parseRobotOrThrow(JSON.parse(readFileSync(file, 'utf8')));
const CASES: Case[] = [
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
  ...Array.from({ length: 14 }, (_, k) => {
    const r = rng(700 + k);
    const n = 1 + (k % 7);
    const doc = randomRobot(r, {
      n,
      convention: k % 2 === 0 ? 'standard' : 'modified',
      inertiaFrame: k % 4 < 2 ? 'com' : 'origin',
      symbolic: k % 3 === 0 ? 0 : 0.6,
      friction: k % 2 === 0,
    });
    return { id: `random${k}_${n}`, robot: parseRobotOrThrow(doc) };
  }),
  // URDF joints (oblique axes, random origins): Khalil's grouping on the joints about ±z
  ...Array.from({ length: 3 }, (_, k) => {
    const n = 2 + k;
    const doc = randomRobot(rng(760 + k), {
      n,
      convention: 'urdf',
      inertiaFrame: k % 2 ? 'origin' : 'com',
      symbolic: k === 1 ? 0.6 : 0,
      friction: k !== 1,
    });
    return { id: `urdf${k}_${n}`, robot: parseRobotOrThrow(doc) };
  }),
  // trees (issue 21): the recursion over a parent array, in each convention (up to 6 joints:
  // base parameters over symbolic generic angles take the closed-form regressor's route, over
  // a minute at 7 urdf joints)
  ...(['standard', 'modified', 'urdf'] as const).map((convention, k) => {
    const n = 4 + k;
    const doc = randomRobot(rng(790 + k), {
      n,
      convention,
      inertiaFrame: k % 2 ? 'origin' : 'com',
      symbolic: k === 1 ? 0.6 : 0,
      friction: k !== 1,
      tree: true,
    });
    return { id: `tree${k}_${n}`, robot: parseRobotOrThrow(doc) };
  }),
  // coupled joints (issue 33): mimic joints on chains and trees, and a coupling matrix
  ...(
    [
      [3, 'urdf', false, [2]],
      [5, 'modified', true, [1, 4]],
      [4, 'standard', false, [3]],
    ] as const
  ).map(([n, convention, tree, mimics], k) => {
    const coupled = randomMimicRobot(
      rng(820 + k),
      { n, convention, tree, friction: true, symbolic: k === 1 ? 0.5 : 0 },
      mimics,
    );
    return { id: `mimic${k}_${n}`, robot: coupled.robot, coupled };
  }),
  (() => {
    const coupled = randomMatrixRobot(
      rng(830),
      { n: 4, convention: 'urdf', tree: true },
      [
        [1, 0, 0],
        [0, 0.5, 0.5],
        [0, 0.5, -0.5],
        [0.3, 0, 1],
      ],
      [0, 0.1, -0.2, 0.05],
    );
    return { id: 'differential_4', robot: coupled.robot, coupled };
  })(),
];

interface State {
  q: number[];
  qd: number[];
  qdd: number[];
}

/** What each function must give at a state. */
function references(c: Case, states: State[]) {
  if (c.coupled) return coupledReferences(c.coupled, states);
  const robot = c.robot;
  const nr = numericRobot(robot);
  const d = derive(robot);
  const n = robot.links.length;
  return states.map((s) => {
    const ne = newtonEulerDynamics(nr, s.q, s.qd, s.qdd);
    const v = stateValues(d, s);
    return {
      tau: ne.tau,
      M: ne.M.flat(),
      G: ne.G,
      Cqd: ne.Cqd,
      C: d.C.flat().map((p) => p.evaluate(v)),
      fd: s.qdd,
      tauIn: ne.tau,
      n,
    };
  });
}

/**
 * A coupled robot's: the uncoupled tree's at q = G y + q0, q̇ = G ẏ, q̈ = G ÿ, projected by
 * hand (tests/helpers/coupled-robots.ts): τ_y = Gᵀ τ, M_y = Gᵀ M G, C_y = Gᵀ C G.
 */
function coupledReferences(c: CoupledCase, states: State[]) {
  const nr = numericRobot(c.tree);
  const d = derive(c.tree);
  return states.map((s) => {
    const q = lift(c, s.q, true);
    const qd = lift(c, s.qd, false);
    const qdd = lift(c, s.qdd, false);
    const ne = newtonEulerDynamics(nr, q, qd, qdd);
    const v = stateValues(d, { q, qd, qdd });
    const tau = pushDown(c, ne.tau);
    return {
      tau,
      M: pushDownMatrix(c, ne.M).flat(),
      G: pushDown(c, ne.G),
      Cqd: pushDown(c, ne.Cqd),
      C: pushDownMatrix(
        c,
        d.C.map((row) => row.map((p) => p.evaluate(v))),
      ).flat(),
      fd: s.qdd,
      tauIn: tau,
      n: s.q.length,
    };
  });
}

function statesFor(n: number, seed: number): State[] {
  const r = rng(seed);
  const v = () => Array.from({ length: n }, () => 2 * r() - 1);
  return [0, 1, 2].map(() => ({ q: v().map((x) => 3 * x), qd: v(), qdd: v() }));
}

/** stdin of the C, Python and Octave harnesses: per state q, qd, qdd, tau; numbers by lines. */
function harnessInput(states: State[], refs: ReturnType<typeof references>): string {
  return (
    states.map((s, k) => [...s.q, ...s.qd, ...s.qdd, ...refs[k]!.tauIn].join(' ')).join('\n') + '\n'
  );
}

/** Their stdout: per state, the outputs of every function, in DEFAULT_FUNCTIONS order. */
function parseOutput(text: string, n: number) {
  const nums = text.trim().split(/\s+/).map(Number);
  const sizes = { tau: n, M: n * n, G: n, Cqd: n, C: n * n, fd: n };
  const per = Object.values(sizes).reduce((a, b) => a + b, 0);
  expect(nums.length % per).toBe(0);
  const out = [];
  for (let k = 0; k < nums.length; k += per) {
    let at = k;
    const r: Record<string, number[]> = {};
    for (const f of DEFAULT_FUNCTIONS) {
      r[f] = nums.slice(at, at + sizes[f]);
      at += sizes[f];
    }
    out.push(r);
  }
  return out;
}

function compare(
  got: Record<string, ArrayLike<number>>[],
  refs: ReturnType<typeof references>,
  what: string,
) {
  expect(got).toHaveLength(refs.length);
  got.forEach((g, k) => {
    for (const f of DEFAULT_FUNCTIONS) {
      const ref = refs[k]![f] as number[];
      // a quantity identically zero (C q̇ of one joint) is compared at the torques' scale
      const floor = 1e-3 * Math.max(...refs[k]!.tau.map(Math.abs));
      const err = relativeError(Array.from(g[f]!), ref, floor);
      expect(err, `${what} ${f} at state ${k}`).toBeLessThan(1e-9);
    }
  });
}

type Mode = 'standard' | 'grouped' | 'base';

function generate(c: Case, lang: Language, split = false, params: Mode = 'standard') {
  return generateCode(
    c.robot,
    withBaseParameters(c.robot, { lang, name: c.id, version: 'test', split, params }),
  );
}

/** Grouped and base parameters (p computed by the generated `grouped` from the robot's own)
 * for all cases in JavaScript, and for every third case in C, Python and Octave (grouped
 * and base by turns). */
const groupedToo = (c: Case, k: number) => k % 3 === 0 && !c.coupled;
const jsModes = (c: Case): Mode[] => (c.coupled ? ['standard'] : ['standard', 'grouped', 'base']);
/** the coordinates: the joints, or a coupled robot's independent ones */
const coordinates = (c: Case) => c.coupled?.G[0]!.length ?? c.robot.links.length;

function writeAll(sub: string, files: readonly { name: string; content: string }[]): string {
  const d = join(dir, sub);
  mkdirSync(d, { recursive: true });
  for (const f of files) writeFileSync(join(d, f.name), f.content);
  return d;
}

const cHarness = (c: Case, n: number, np: number, grouped: boolean) => `#include <stdio.h>
#include "${c.id}.h"
int main(void) {
  double q[${n}], qd[${n}], qdd[${n}], tau[${n}], p[${Math.max(np, 1)}] = {0};
  double o[${n}], M[${n * n}], C[${n * n}];
  static const double values[] = {${[...c.robot.symbols.map((s) => c.robot.values[s]!), 0].join(', ')}};
  int i;
  ${grouped ? `${c.id}_grouped(values, p);` : `for (i = 0; i < ${np}; i++) p[i] = values[i];`}
  for (;;) {
    for (i = 0; i < ${n}; i++) if (scanf("%lf", &q[i]) != 1) return 0;
    for (i = 0; i < ${n}; i++) if (scanf("%lf", &qd[i]) != 1) return 1;
    for (i = 0; i < ${n}; i++) if (scanf("%lf", &qdd[i]) != 1) return 1;
    for (i = 0; i < ${n}; i++) if (scanf("%lf", &tau[i]) != 1) return 1;
    ${c.id}_tau(q, qd, qdd, p, o); for (i = 0; i < ${n}; i++) printf("%.17g ", o[i]);
    ${c.id}_M(q, p, M); for (i = 0; i < ${n * n}; i++) printf("%.17g ", M[i]);
    ${c.id}_G(q, p, o); for (i = 0; i < ${n}; i++) printf("%.17g ", o[i]);
    ${c.id}_Cqd(q, qd, p, o); for (i = 0; i < ${n}; i++) printf("%.17g ", o[i]);
    ${c.id}_C(q, qd, p, C); for (i = 0; i < ${n * n}; i++) printf("%.17g ", C[i]);
    ${c.id}_fd(q, qd, tau, p, o); for (i = 0; i < ${n}; i++) printf("%.17g ", o[i]);
    printf("\\n");
  }
}
`;

const FLAGS = ['-O1', '-Wall', '-Wextra', '-pedantic', '-Werror'];

describe('generated code', () => {
  it("a urdf robot: Khalil's grouping on its joints about ±x, ±y, ±z makes the code cheaper", () => {
    for (const c of CASES.filter((x) => x.robot.convention === 'urdf' && !x.coupled)) {
      const g = generateCode(c.robot, { lang: 'js', params: 'grouped', version: 'test' });
      expect(g.files[0]!.content).toContain('grouped');
    }
    // the UR5 in URDF joints (axes z and y): the grouped recursion is kept where cheaper,
    // and G costs what the modified-DH import's does
    const robot = (f: string) =>
      parseRobotOrThrow(JSON.parse(readFileSync(join(EXAMPLES, f), 'utf8')));
    const ops = (model: RobotModel, readable: boolean) => {
      const g = generatedFunctions(model, ['tau', 'M', 'G'], { readable });
      return (f: 'tau' | 'M' | 'G') => countOps(g.outputs[f]).mul;
    };
    const urdf = robot('ur5-urdf-joints.json');
    const [best, plain, dh] = [ops(urdf, false), ops(urdf, true), ops(robot('ur5.json'), false)];
    for (const f of ['tau', 'M', 'G'] as const) expect(best(f)).toBeLessThan(plain(f));
    expect(best('G')).toBe(dh('G'));
  });

  it('octave is installed where CI runs', () => {
    if (process.env.CI) expect(hasOctave, 'octave missing: apt-get install octave').toBe(true);
  });

  CASES.forEach((c, k) => {
    const n = coordinates(c);
    const states = statesFor(n, 9000 + k);
    const refs = references(c, states);
    const input = harnessInput(states, refs);
    const p = c.robot.symbols.map((s) => c.robot.values[s]!);

    for (const mode of jsModes(c))
      it(`${c.id}: JavaScript, ${mode} parameters`, async () => {
        const gen = generate(c, 'js', false, mode);
        const d = writeAll(`js-${mode}-${c.id}`, gen.files);
        const m = await import(pathToFileURL(join(d, `${c.id}.js`)).href);
        expect(m.N).toBe(n);
        if (mode === 'standard') expect(m.PARAM_NAMES).toEqual(c.robot.symbols);
        else expect(m.ROBOT_PARAM_NAMES).toEqual(c.robot.symbols);
        const pp: ArrayLike<number> = mode === 'standard' ? p : m.grouped(p);
        expect(pp).toHaveLength(m.PARAM_NAMES.length);
        const got = states.map((s, i) => ({
          tau: m.tau(s.q, s.qd, s.qdd, pp),
          M: m.M(s.q, pp),
          G: m.G(s.q, pp),
          Cqd: m.Cqd(s.q, s.qd, pp),
          C: m.C(s.q, s.qd, pp),
          fd: m.fd(s.q, s.qd, refs[i]!.tauIn, pp),
        }));
        compare(got, refs, `js ${mode}`);
      });

    const modes = (): Mode[] =>
      groupedToo(c, k) ? ['standard', k % 2 === 0 ? 'grouped' : 'base'] : ['standard'];
    for (const mode of modes())
      it(`${c.id}: C (gcc -std=c99 and as C++, -Wall -Wextra -pedantic -Werror), ${mode} parameters`, () => {
        const gen = generate(c, 'c', true, mode);
        const d = writeAll(`c-${mode}-${c.id}`, gen.files);
        writeFileSync(join(d, 'main.c'), cHarness(c, n, gen.params.length, mode !== 'standard'));
        const cc = spawnSync(
          'gcc',
          ['-std=c99', ...FLAGS, '-o', 'run', 'main.c', `${c.id}.c`, '-lm'],
          {
            cwd: d,
            encoding: 'utf8',
          },
        );
        expect(cc.stderr + cc.stdout).toBe('');
        expect(cc.status).toBe(0);
        if (k % 5 === 0) {
          // the self-contained single file, as C++
          const one = writeAll(`cpp-${mode}-${c.id}`, generate(c, 'c', false, mode).files);
          const cpp = spawnSync('g++', ['-x', 'c++', ...FLAGS, '-c', `${c.id}.c`], {
            cwd: one,
            encoding: 'utf8',
          });
          expect(cpp.stderr + cpp.stdout).toBe('');
          expect(cpp.status).toBe(0);
        }
        const r = spawnSync(join(d, 'run'), [], { input, encoding: 'utf8' });
        expect(r.status).toBe(0);
        compare(parseOutput(r.stdout, n), refs, `c ${mode}`);
      });

    for (const mode of modes())
      it(`${c.id}: Python, ${mode} parameters`, () => {
        const gen = generate(c, 'python', false, mode);
        const d = writeAll(`py-${mode}-${c.id}`, gen.files);
        const compiled = spawnSync('python3', ['-m', 'py_compile', `${c.id}.py`], {
          cwd: d,
          encoding: 'utf8',
        });
        expect(compiled.stderr).toBe('');
        writeFileSync(
          join(d, 'main.py'),
          `import sys
import ${c.id} as m
n = m.N
p = (${[...p, ''].join(', ')})
${mode !== 'standard' ? 'assert len(m.ROBOT_PARAM_NAMES) == len(p)\np = m.grouped(p)' : ''}
assert len(m.PARAM_NAMES) == len(p)
nums = [float(x) for x in sys.stdin.read().split()]
for k in range(0, len(nums), 4 * n):
    q, qd, qdd, tau = (tuple(nums[k + j * n:k + (j + 1) * n]) for j in range(4))
    out = m.tau(q, qd, qdd, p) + [x for row in m.M(list(q), p) for x in row] + m.G(q, p) \\
        + m.Cqd(q, qd, p) + [x for row in m.C(q, qd, p) for x in row] + m.fd(q, qd, tau, p)
    print(' '.join(repr(x) for x in out))
`,
        );
        const r = spawnSync('python3', ['main.py'], { cwd: d, input, encoding: 'utf8' });
        expect(r.stderr).toBe('');
        compare(parseOutput(r.stdout, n), refs, `python ${mode}`);
      });
  });

  it.skipIf(!hasOctave)('MATLAB/Octave, every case in one Octave run', () => {
    const script: string[] = ['1;'];
    const expected: ReturnType<typeof references>[] = [];
    const runs = CASES.flatMap((c, k) =>
      (groupedToo(c, k)
        ? (['standard', k % 2 === 0 ? 'grouped' : 'base'] as const)
        : (['standard'] as const)
      ).map((mode) => ({ c, k, mode })),
    );
    runs.forEach(({ c, k, mode }) => {
      const n = coordinates(c);
      const states = statesFor(n, 9000 + k);
      const refs = references(c, states);
      expected.push(refs);
      const gen = generate(c, 'matlab', false, mode);
      const d = writeAll(`m-${mode}-${c.id}`, gen.files);
      const p = c.robot.symbols.map((s) => c.robot.values[s]!);
      script.push(
        `addpath('${d}');`,
        `p = [${p.join('; ')}];`,
        ...(mode !== 'standard' ? [`p = ${c.id}_grouped(p);`] : []),
        `names = ${c.id}_param_names(); assert(numel(names) == ${gen.params.length}); assert(numel(p) == numel(names));`,
      );
      states.forEach((s, i) => {
        const col = (x: number[]) => `[${x.join('; ')}]`;
        script.push(
          `q = ${col(s.q)}; qd = ${col(s.qd)}; qdd = ${col(s.qdd)}; tau = ${col(refs[i]!.tauIn)};`,
          `M = ${c.id}_M(q, p); C = ${c.id}_C(q, qd, p);`,
          `o = [${c.id}_tau(q, qd, qdd, p); reshape(M.', [], 1); ${c.id}_G(q, p); ${c.id}_Cqd(q, qd, p); reshape(C.', [], 1); ${c.id}_fd(q, qd, tau, p)];`,
          `printf('%.17g ', o); printf('\\n');`,
        );
      });
      script.push(`printf('END\\n');`, `rmpath('${d}');`);
    });
    writeFileSync(join(dir, 'run_all.m'), script.join('\n') + '\n');
    const r = spawnSync(
      'octave',
      ['--no-gui', '--norc', '--quiet', '--no-window-system', 'run_all.m'],
      {
        cwd: dir,
        encoding: 'utf8',
        timeout: 300_000,
      },
    );
    expect(r.status, r.stderr).toBe(0);
    const blocks = r.stdout.split('END').slice(0, -1);
    expect(blocks).toHaveLength(runs.length);
    blocks.forEach((b, k) => {
      const { c, mode } = runs[k]!;
      compare(parseOutput(b, coordinates(c)), expected[k]!, `octave ${c.id} ${mode}`);
    });
  });
});
