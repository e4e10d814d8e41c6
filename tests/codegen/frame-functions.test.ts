/**
 * Generated code for frames and forces from outside (issue 31 part 5): NAME_fk_F,
 * NAME_jacobian_F, NAME_drift_F, NAME_lambda_F, NAME_lambda_position_F, NAME_com,
 * NAME_tau_ext, NAME_fd_ext and their derivatives. The JavaScript, imported and run, against
 * the numeric frames and wrenches (numeric/frames.ts, numeric/wrenches.ts) to 1e-9 on random
 * robots (both DH conventions, urdf joints, trees, prismatic joints) and the Panda, and its
 * derivatives against central differences; C, C++, Python, Octave and CasADi against the
 * JavaScript to 1e-12; a frame with no 6 × 6 Λ refused in each language with the message.
 */
import { spawnSync } from 'node:child_process';
import { mkdirSync, mkdtempSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { pathToFileURL } from 'node:url';
import { afterAll, describe, expect, it } from 'vitest';
import { FRAME_FUNCTION_NAMES } from '../../src/codegen/frame-functions';
import { generateCode } from '../../src/codegen/generate';
import type { Language } from '../../src/codegen/languages';
import { newtonEulerModel } from '../../src/numeric/forward-model';
import { framesAtState } from '../../src/numeric/frames';
import { rnea } from '../../src/numeric/newton-euler';
import { numericRobot } from '../../src/numeric/numeric-robot';
import { externalTorques, resolveWrenches } from '../../src/numeric/wrenches';
import { parseRobotOrThrow } from '../../src/robot/parse';
import type { RobotModel } from '../../src/robot/types';
import { importUrdf } from '../../src/urdf/urdf-import';
import { relativeError } from '../helpers/compare';
import { buildStrictC } from '../helpers/strict-c';
import { URDF_DIR } from '../helpers/paths';
import { rng, uniform } from '../helpers/random';
import { randomRobot } from '../helpers/random-robot';

const dir = mkdtempSync(join(tmpdir(), 'dynagen-frame-code-'));
afterAll(() => rmSync(dir, { recursive: true, force: true }));
const has = (cmd: string, ...args: string[]) => spawnSync(cmd, args).status === 0;
const hasOctave = has('octave', '--version');
const PYTHON = process.env.DYNAGEN_PYTHON ?? 'python3';
const hasCasadi = spawnSync(PYTHON, ['-c', 'import casadi']).status === 0;
const hasEigen = has('test', '-d', '/usr/include/eigen3');

const ALL = FRAME_FUNCTION_NAMES;

interface Case {
  readonly id: string;
  readonly robot: RobotModel;
  readonly frames: readonly string[];
}

const withFrames = (doc: Record<string, unknown>, n: number): Record<string, unknown> => ({
  ...doc,
  frames: [
    { name: 'tool', link: n, xyz: [0.05, -0.02, 0.12], rpy: [0.3, -0.2, 1.1] },
    { name: 'mid', link: 2, xyz: [0.1, 0, -0.05], rpy: [0, 0.4, 0] },
  ],
});

const CASES: Case[] = [
  ...(
    [
      ['standard', 7, false],
      ['modified', 7, false],
      ['urdf', 6, true],
      ['standard', 6, true],
    ] as const
  ).map(([convention, n, tree], k) => ({
    id: `random_${convention}_${n}${tree ? '_tree' : ''}`,
    robot: parseRobotOrThrow(
      withFrames(randomRobot(rng(3100 + k), { n, convention, tree, friction: k % 2 === 0 }), n),
    ),
    frames: ['tool', 'mid'],
  })),
  {
    id: 'panda_tree',
    robot: parseRobotOrThrow(
      importUrdf(readFileSync(join(URDF_DIR, 'panda.urdf'), 'utf8'), {
        convention: 'urdf',
        mimic: false,
      }).doc,
    ),
    frames: ['panda_hand_tcp', 'panda_leftfinger', 'panda_link3'],
  },
];

function writeAll(sub: string, files: readonly { name: string; content: string }[]): string {
  const d = join(dir, sub);
  mkdirSync(d, { recursive: true });
  for (const f of files) writeFileSync(join(d, f.name), f.content);
  return d;
}

function generate(c: Case, lang: Language, functions: readonly string[] = ALL) {
  return generateCode(c.robot, {
    lang,
    name: c.id,
    version: 'test',
    functions: functions as (typeof ALL)[number][],
    frames: c.frames,
    split: lang === 'c',
  });
}

type Vec = ArrayLike<number>;
type Fn = (...args: Vec[]) => Float64Array | Record<string, Float64Array>;

async function jsModule(c: Case, functions?: readonly string[]): Promise<Record<string, Fn>> {
  const d = writeAll(
    // (one module per robot, functions and frames: import caches by path)
    `js-${c.id}-${functions?.join('_') ?? 'all'}-${c.frames.map(ident).join('_')}`,
    generate(c, 'js', functions).files,
  );
  return (await import(pathToFileURL(join(d, `${c.id}.js`)).href)) as Record<string, Fn>;
}

interface State {
  q: number[];
  qd: number[];
  qdd: number[];
  tau: number[];
  w: number[];
}

function states(n: number, frames: number, seed: number): State[] {
  const r = rng(seed);
  const v = (m: number, lo: number, hi: number) =>
    Array.from({ length: m }, () => uniform(r, lo, hi));
  // away from q̇ = 0 (Coulomb friction's sgn jumps there)
  const away = () => v(n, 0.2, 1.2).map((x) => (r() < 0.5 ? -x : x));
  return [0, 1].map(() => ({
    q: v(n, -2, 2),
    qd: away(),
    qdd: v(n, -1, 1),
    tau: v(n, -5, 5),
    w: v(6 * frames, -10, 10),
  }));
}

const ident = (f: string) => f.replace(/[^A-Za-z0-9_]/g, '_');
/** p: the robot's symbols' numbers */
const P = (c: Case) => c.robot.symbols.map((s) => c.robot.values[s]!);

describe.each(CASES)('frame functions of $id in JavaScript', (c) => {
  const n = c.robot.links.length;
  const nr = numericRobot(c.robot);
  const p = P(c);
  it('fk, jacobian, drift, lambda and com against the numeric frames to 1e-9', async () => {
    const m = await jsModule(c);
    for (const s of states(n, c.frames.length, 7)) {
      const ours = framesAtState(c.robot, nr, c.frames, s.q, s.qd);
      for (const f of c.frames) {
        const x = ours.frames[f]!;
        const id = ident(f);
        const fk = m[`fk_${id}`]!(s.q, p) as Record<string, Float64Array>;
        const pose = x.pose.slice(0, 3);
        expect(
          relativeError(
            Array.from(fk.R!),
            pose.flatMap((r) => r.slice(0, 3)),
          ),
        ).toBeLessThan(1e-9);
        expect(
          relativeError(
            Array.from(fk.pos!),
            pose.map((r) => r[3]!),
          ),
        ).toBeLessThan(1e-9);
        const J = m[`jacobian_${id}`]!(s.q, p) as Float64Array;
        expect(relativeError(Array.from(J), x.J.local_world_aligned.flat()), `${f} J`).toBeLessThan(
          1e-9,
        );
        const a = m[`drift_${id}`]!(s.q, s.qd, p) as Float64Array;
        expect(relativeError(Array.from(a), x.drift, 1), `${f} drift`).toBeLessThan(1e-9);
        if (x.Lambda)
          expect(
            relativeError(Array.from(m[`lambda_${id}`]!(s.q, p) as Float64Array), x.Lambda.flat()),
            `${f} Lambda`,
          ).toBeLessThan(1e-8);
        else
          expect(() => m[`lambda_${id}`]!(s.q, p)).toThrow(
            new RegExp(`frame "${f}": 6 x 6 J M\\^-1 J\\^T is singular \\(smallest LDL\\^T pivot`),
          );
        if (x.LambdaPosition)
          expect(
            relativeError(
              Array.from(m[`lambda_position_${id}`]!(s.q, p) as Float64Array),
              x.LambdaPosition.flat(),
            ),
            `${f} LambdaPosition`,
          ).toBeLessThan(1e-8);
      }
      const com = m.com!(s.q, p) as Record<string, Float64Array>;
      expect(relativeError(Array.from(com.com!), ours.com)).toBeLessThan(1e-9);
      expect(relativeError(Array.from(com.Jcom!), ours.Jcom.flat())).toBeLessThan(1e-9);
    }
  });

  it('tau_ext and fd_ext against the numeric wrenches; their derivatives against central differences', async () => {
    const m = await jsModule(c);
    const forward = newtonEulerModel(nr);
    for (const s of states(n, c.frames.length, 11)) {
      const wrenches = resolveWrenches(
        c.robot,
        c.frames.map((frame, k) => ({
          frame,
          force: s.w.slice(6 * k, 6 * k + 3) as [number, number, number],
          moment: s.w.slice(6 * k + 3, 6 * k + 6) as [number, number, number],
          reference: 'local_world_aligned' as const,
        })),
      );
      const ext = externalTorques(nr, wrenches, s.q);
      const friction = c.robot.links.map(
        (_, i) => nr.links[i]!.viscous * s.qd[i]! + nr.links[i]!.coulomb * Math.sign(s.qd[i]!),
      );
      const tau = rnea(nr, s.q, s.qd, s.qdd).map((t, i) => t + friction[i]! - ext[i]!);
      const got = m.tau_ext!(s.q, s.qd, s.qdd, s.w, p) as Float64Array;
      expect(relativeError(Array.from(got), tau), 'tau_ext').toBeLessThan(1e-9);
      const qdd = new Float64Array(n);
      forward.forward(
        s.q,
        s.qd,
        s.tau.map((t, i) => t + ext[i]! - friction[i]!),
        qdd,
      );
      const fd = m.fd_ext!(s.q, s.qd, s.tau, s.w, p) as Float64Array;
      expect(relativeError(Array.from(fd), Array.from(qdd)), 'fd_ext').toBeLessThan(1e-9);
      // derivatives
      const central = (f: (x: number[]) => ArrayLike<number>, x: number[]) => {
        const cols = x.map((xj, j) => {
          const h = 1e-5 * Math.max(1, Math.abs(xj));
          const [up, dn] = [[...x], [...x]];
          up[j] = xj + h;
          dn[j] = xj - h;
          const [a, b] = [f(up), f(dn)];
          return Array.from(a, (v, i) => (v - b[i]!) / (2 * h));
        });
        return Array.from(
          { length: n * x.length },
          (_, k) => cols[k % x.length]![Math.floor(k / x.length)]!,
        );
      };
      const d = m.tau_ext_derivatives!(s.q, s.qd, s.qdd, s.w, p) as Record<string, Float64Array>;
      const scale = Math.max(1, ...Array.from(got, Math.abs));
      expect(
        relativeError(
          Array.from(d.dtau_dq!),
          central((q) => m.tau_ext!(q, s.qd, s.qdd, s.w, p) as Float64Array, s.q),
          scale,
        ),
        'dtau_dq (with d(J^T w)/dq)',
      ).toBeLessThan(1e-6);
      expect(
        relativeError(
          Array.from(d.dtau_dqd!),
          central((qd) => m.tau_ext!(s.q, qd, s.qdd, s.w, p) as Float64Array, s.qd),
          scale,
        ),
      ).toBeLessThan(1e-6);
      const e = m.fd_ext_derivatives!(s.q, s.qd, s.tau, s.w, p) as Record<string, Float64Array>;
      const fdScale = Math.max(1, ...Array.from(fd, Math.abs));
      expect(
        relativeError(
          Array.from(e.dqdd_dq!),
          central((q) => m.fd_ext!(q, s.qd, s.tau, s.w, p) as Float64Array, s.q),
          fdScale,
        ),
        'dqdd_dq',
      ).toBeLessThan(1e-6);
      expect(
        relativeError(
          Array.from(e.dqdd_dqd!),
          central((qd) => m.fd_ext!(s.q, qd, s.tau, s.w, p) as Float64Array, s.qd),
          fdScale,
        ),
      ).toBeLessThan(1e-6);
      expect(
        relativeError(
          Array.from(e.Minv!),
          central((t) => m.fd_ext!(s.q, s.qd, t, s.w, p) as Float64Array, s.tau),
        ),
      ).toBeLessThan(1e-6);
    }
  });
});

// ---- the other languages against the JavaScript

/** The calls every harness makes, in order: a function, its arguments, its outputs' sizes. */
function calls(c: Case): { fn: string; args: string[]; outs: [string, number][] }[] {
  const n = c.robot.links.length;
  return [
    ...c.frames.flatMap((f) => {
      const id = ident(f);
      return [
        {
          fn: `fk_${id}`,
          args: ['q'],
          outs: [
            ['R', 9],
            ['pos', 3],
          ] as [string, number][],
        },
        { fn: `jacobian_${id}`, args: ['q'], outs: [['J', 6 * n]] as [string, number][] },
        { fn: `drift_${id}`, args: ['q', 'qd'], outs: [['a', 6]] as [string, number][] },
        { fn: `lambda_${id}`, args: ['q'], outs: [['Lambda', 36]] as [string, number][] },
        {
          fn: `lambda_position_${id}`,
          args: ['q'],
          outs: [['LambdaPosition', 9]] as [string, number][],
        },
      ];
    }),
    {
      fn: 'com',
      args: ['q'],
      outs: [
        ['com', 3],
        ['Jcom', 3 * n],
      ],
    },
    { fn: 'tau_ext', args: ['q', 'qd', 'qdd', 'w'], outs: [['tau', n]] },
    { fn: 'fd_ext', args: ['q', 'qd', 'tau', 'w'], outs: [['qdd', n]] },
    {
      fn: 'tau_ext_derivatives',
      args: ['q', 'qd', 'qdd', 'w'],
      outs: [
        ['dtau_dq', n * n],
        ['dtau_dqd', n * n],
      ],
    },
    {
      fn: 'fd_ext_derivatives',
      args: ['q', 'qd', 'tau', 'w'],
      outs: [
        ['dqdd_dq', n * n],
        ['dqdd_dqd', n * n],
        ['Minv', n * n],
      ],
    },
  ];
}

async function expectedOf(c: Case, list: State[]): Promise<number[]> {
  const m = await jsModule(c);
  return list.flatMap((s) =>
    calls(c).flatMap((call) => {
      const r = m[call.fn]!(...call.args.map((a) => s[a as keyof State]), P(c));
      return r instanceof Float64Array
        ? Array.from(r)
        : call.outs.flatMap(([name]) => Array.from((r as Record<string, Float64Array>)[name]!));
    }),
  );
}

const stdin = (list: State[]) =>
  list.map((s) => [...s.q, ...s.qd, ...s.qdd, ...s.tau, ...s.w].join(' ')).join('\n') + '\n';

/** C (and C++: `cpp`) harness: reads states, calls each function, prints every output. */
function cHarness(c: Case, cpp: boolean): string {
  const n = c.robot.links.length;
  const nw = 6 * c.frames.length;
  const call = (x: ReturnType<typeof calls>[number], k: number) => {
    const outs = x.outs.map(([o, size]) => [`${o}${k}`, size] as const);
    const fn = cpp ? `${c.id}::${x.fn}<double>` : `${c.id}_${x.fn}`;
    return [
      `    { double ${outs.map(([o, size]) => `${o}[${size}]`).join(', ')};`,
      `      ${fn}(${[...x.args, 'p', ...outs.map(([o]) => o)].join(', ')});`,
      ...outs.map(([o, size]) => `      for (i = 0; i < ${size}; i++) printf("%.17g ", ${o}[i]);`),
      '    }',
    ].join('\n');
  };
  return `#include <stdio.h>
#include "${c.id}.${cpp ? 'hpp' : 'h'}"
int main(void) {
  double q[${n}], qd[${n}], qdd[${n}], tau[${n}], w[${nw}], p[${Math.max(1, P(c).length)}] = {${
    P(c)
      .map((x) => x.toPrecision(17))
      .join(', ') || '0'
  }};
  int i;
  for (;;) {
    for (i = 0; i < ${n}; i++) if (scanf("%lf", &q[i]) != 1) return 0;
    for (i = 0; i < ${n}; i++) if (scanf("%lf", &qd[i]) != 1) return 1;
    for (i = 0; i < ${n}; i++) if (scanf("%lf", &qdd[i]) != 1) return 1;
    for (i = 0; i < ${n}; i++) if (scanf("%lf", &tau[i]) != 1) return 1;
    for (i = 0; i < ${nw}; i++) if (scanf("%lf", &w[i]) != 1) return 1;
${calls(c).map(call).join('\n')}
    printf("\\n");
  }
}
`;
}

const pyHarness = (c: Case, casadi: boolean) => {
  const n = c.robot.links.length;
  return [
    'import sys, json',
    ...(casadi ? ['import casadi as ca'] : []),
    `import ${c.id} as r`,
    `p = [${P(c)
      .map((x) => x.toPrecision(17))
      .join(', ')}]`,
    'def flat(x):',
    casadi
      ? '    return [float(v) for v in ca.DM(x).full().flatten()]'
      : '    return [v for row in x for v in row] if x and isinstance(x[0], list) else list(x)',
    'out = []',
    'for line in sys.stdin.read().split("\\n"):',
    '    v = [float(x) for x in line.split()]',
    '    if not v: continue',
    `    n = ${n}`,
    '    s = {"q": v[:n], "qd": v[n:2*n], "qdd": v[2*n:3*n], "tau": v[3*n:4*n], "w": v[4*n:]}',
    ...calls(c).flatMap((x) => [
      `    res = r.${x.fn}(${[...x.args.map((a) => `s["${a}"]`), 'p'].join(', ')})`,
      `    for part in (${x.outs.length === 1 ? '(res,)' : 'res'}): out.extend(flat(part))`,
    ]),
    'print(json.dumps(out))',
  ].join('\n');
};

// the Panda tree: a frame on link 3 has no 6 × 6 Λ (every language refuses it: below)
const LANGUAGE_CASES = CASES.filter(
  (c) => c.id === 'random_standard_7' || c.id === 'random_modified_7',
).map((c) => ({ ...c, frames: ['tool'] }));

describe.each(LANGUAGE_CASES)('frame functions of $id in every language', (c) => {
  const list = states(c.robot.links.length, c.frames.length, 23);
  it('C (gcc -Wall -Wextra -pedantic -Werror) equals the JavaScript to 1e-12', async () => {
    const d = writeAll(`c-${c.id}`, generate(c, 'c').files);
    writeFileSync(join(d, 'main.c'), cHarness(c, false));
    expect(buildStrictC(d, `${c.id}.c`)).toBe('');
    const run = spawnSync(join(d, 'run'), { input: stdin(list), encoding: 'utf8' });
    expect(run.status).toBe(0);
    const got = run.stdout.trim().split(/\s+/).map(Number);
    expect(relativeError(got, await expectedOf(c, list))).toBeLessThan(1e-12);
  });

  it('C++ (templates on double, -Wall -Wextra -Werror) equals the JavaScript to 1e-12', async () => {
    const d = writeAll(`cpp-${c.id}`, generate(c, 'cpp').files);
    writeFileSync(join(d, 'main.cpp'), cHarness(c, true));
    const cc = spawnSync(
      'g++',
      ['-std=c++17', '-O1', '-Wall', '-Wextra', '-Werror', '-o', 'run', 'main.cpp'],
      { cwd: d, encoding: 'utf8' },
    );
    expect(cc.stderr).toBe('');
    const run = spawnSync(join(d, 'run'), { input: stdin(list), encoding: 'utf8' });
    expect(run.status).toBe(0);
    const got = run.stdout.trim().split(/\s+/).map(Number);
    expect(relativeError(got, await expectedOf(c, list))).toBeLessThan(1e-12);
  });

  it.skipIf(!hasEigen && !process.env.CI)(
    'C++ with Eigen: the overloads compile and agree',
    async () => {
      const d = writeAll(`eigen-${c.id}`, generate(c, 'cpp').files);
      const n = c.robot.links.length;
      writeFileSync(
        join(d, 'main.cpp'),
        `#include <Eigen/Core>
#include <cstdio>
#include "${c.id}.hpp"
int main() {
  Eigen::VectorXd q(${n}), p(${P(c).length});
  ${P(c)
    .map((x, i) => `p[${i}] = ${x.toPrecision(17)};`)
    .join(' ')}
  for (int i = 0; i < ${n}; i++) q[i] = 0.1 * (i + 1);
  Eigen::MatrixXd J(6, ${n}), L(6, 6);
  ${c.id}::jacobian_tool(q, p, J);
  const int status = ${c.id}::lambda_tool(q, p, L);
  std::printf("%d %.17g %.17g\\n", status, J(0, ${n - 1}), L(2, 1));
}
`,
      );
      const cc = spawnSync(
        'g++',
        [
          '-std=c++17',
          '-I/usr/include/eigen3',
          '-Wall',
          '-Wextra',
          '-Werror',
          '-o',
          'run',
          'main.cpp',
        ],
        { cwd: d, encoding: 'utf8' },
      );
      expect(cc.stderr).toBe('');
      const [status, j, l] = spawnSync(join(d, 'run'), { encoding: 'utf8' })
        .stdout.trim()
        .split(' ')
        .map(Number);
      const m = await jsModule(c);
      const q = Array.from({ length: n }, (_, i) => 0.1 * (i + 1));
      expect(status).toBe(0);
      expect(j).toBeCloseTo((m.jacobian_tool!(q, P(c)) as Float64Array)[n - 1]!, 12);
      expect(l).toBeCloseTo((m.lambda_tool!(q, P(c)) as Float64Array)[2 * 6 + 1]!, 9);
    },
  );

  it('Python equals the JavaScript to 1e-12', async () => {
    const d = writeAll(`py-${c.id}`, generate(c, 'python').files);
    writeFileSync(join(d, 'run.py'), pyHarness(c, false));
    const run = spawnSync('python3', ['run.py'], { cwd: d, input: stdin(list), encoding: 'utf8' });
    expect(run.stderr).toBe('');
    expect(relativeError(JSON.parse(run.stdout), await expectedOf(c, list))).toBeLessThan(1e-12);
  });

  it.skipIf(!hasCasadi && !process.env.CI)('CasADi equals the JavaScript to 1e-12', async () => {
    const d = writeAll(`casadi-${c.id}`, generate(c, 'casadi').files);
    writeFileSync(join(d, 'run.py'), pyHarness(c, true));
    const run = spawnSync(PYTHON, ['run.py'], { cwd: d, input: stdin(list), encoding: 'utf8' });
    expect(run.stderr).toBe('');
    expect(relativeError(JSON.parse(run.stdout), await expectedOf(c, list))).toBeLessThan(1e-12);
  });

  it.skipIf(!hasOctave && !process.env.CI)('Octave equals the JavaScript to 1e-12', async () => {
    const n = c.robot.links.length;
    const d = writeAll(`m-${c.id}`, generate(c, 'matlab').files);
    writeFileSync(join(d, 'input.txt'), stdin(list));
    const script = [
      `n = ${n};`,
      `p = [${P(c)
        .map((x) => x.toPrecision(17))
        .join('; ')}];`,
      'f = fopen("input.txt"); out = [];',
      'while true',
      '  l = fgetl(f); if ~ischar(l) || isempty(l), break; end',
      "  v = str2num(l)';",
      '  q = v(1:n); qd = v(n+1:2*n); qdd = v(2*n+1:3*n); tau = v(3*n+1:4*n); w = v(4*n+1:end);',
      ...calls(c).map((x) => {
        // (named apart: tau_ext's output tau must not overwrite the input tau)
        const outs = x.outs.map(([o]) => `o_${o}`);
        return `  [${outs.join(', ')}] = ${c.id}_${x.fn}(${[...x.args, 'p'].join(', ')}); for m = {${outs.join(', ')}}, x = m{1}'; out = [out; x(:)]; end`;
      }),
      'end',
      'printf("%.17g ", out);',
    ].join('\n');
    writeFileSync(join(d, 'frames_harness.m'), script);
    const run = spawnSync('octave', ['--no-gui', '--quiet', 'frames_harness.m'], {
      cwd: d,
      encoding: 'utf8',
    });
    expect(run.status, run.stderr).toBe(0);
    const got = run.stdout.trim().split(/\s+/).map(Number);
    expect(relativeError(got, await expectedOf(c, list))).toBeLessThan(1e-12);
  });
});

describe('a frame with no 6 × 6 Λ (a planar arm’s tool)', () => {
  const planar: Case = {
    id: 'planar_tool',
    robot: parseRobotOrThrow({
      convention: 'standard',
      links: [
        { type: 'R', a: 0.7, mass: 1, com: [-0.35, 0, 0], inertia: { zz: 0.01 } },
        { type: 'R', a: 0.4, mass: 1, com: [-0.2, 0, 0], inertia: { zz: 0.01 } },
      ],
      frames: [{ name: 'tool', link: 2, xyz: [0.1, 0, 0] }],
    }),
    frames: ['tool'],
  };
  // (the pivot is 0 up to round-off: the arm's J M⁻¹ Jᵀ has rank 2, one pivot of its three
  // nonzero rows is a difference of equal numbers)
  const message =
    /frame "tool": 6 x 6 J M\^-1 J\^T is singular \(smallest LDL\^T pivot (-?\d(\.\d+)?e-1\d|0)\): the frame cannot move in every direction there, so there is no Lambda/;

  it('JavaScript throws, naming the frame and the pivot; LambdaPosition is fine', async () => {
    const m = await jsModule(planar, ['lambda']);
    expect(() => m.lambda_tool!([0.3, 0.4], [])).toThrow(message);
    // the position part is singular too (a planar arm cannot move along z)
    expect(() => m.lambda_position_tool!([0.3, 0.4], [])).toThrow(/3 x 3 J M\^-1 J\^T is singular/);
  });

  it('Python raises a ValueError; C returns −1 and NaN entries', () => {
    const py = writeAll('py-planar', generate(planar, 'python', ['lambda']).files);
    writeFileSync(join(py, 'run.py'), 'import planar_tool as r\nr.lambda_tool([0.3, 0.4])\n');
    const run = spawnSync('python3', ['run.py'], { cwd: py, encoding: 'utf8' });
    expect(run.status).not.toBe(0);
    expect(run.stderr).toMatch(
      /ValueError: frame "tool": 6 x 6 J M\^-1 J\^T is singular \(smallest LDL\^T pivot (-?\d(\.\d+)?e-1\d|0)\)/,
    );
    const d = writeAll('c-planar', generate(planar, 'c', ['lambda']).files);
    writeFileSync(
      join(d, 'main.c'),
      `#include <stdio.h>
#include "planar_tool.h"
int main(void) {
  double q[2] = {0.3, 0.4}, p[1] = {0}, L[36];
  int status = planar_tool_lambda_tool(q, p, L);
  printf("%d %g\\n", status, L[0]);
  return 0;
}
`,
    );
    expect(buildStrictC(d, 'planar_tool.c', [])).toBe('');
    expect(spawnSync(join(d, 'run'), { encoding: 'utf8' }).stdout.trim()).toMatch(/^-1 -?nan$/);
  });

  it.skipIf(!hasOctave && !process.env.CI)('Octave stops with the message', () => {
    const d = writeAll('m-planar', generate(planar, 'matlab', ['lambda']).files);
    writeFileSync(join(d, 'planar_harness.m'), 'planar_tool_lambda_tool([0.3; 0.4], []);\n');
    const run = spawnSync('octave', ['--no-gui', '--quiet', 'planar_harness.m'], {
      cwd: d,
      encoding: 'utf8',
    });
    expect(run.status).not.toBe(0);
    expect(run.stderr).toMatch(
      /frame "tool": 6 x 6 J M\^-1 J\^T is singular \(smallest LDL\^T pivot (-?\d(\.\d+)?e-1\d|0)\)/,
    );
  });
});
