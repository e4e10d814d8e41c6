/**
 * Generated code of a floating-base robot (issue 32): tau, M, G, Cqd, C, fd, centroidal, com,
 * a frame's Jacobian, tau_ext and fd_ext, in Pinocchio's coordinates (q of 7 + n, the rest
 * 6 + n). The JavaScript, imported and run, against the numeric recursion (itself checked
 * against Pinocchio: tests/model/floating-base.test.ts, with the tangent-space derivatives) to
 * 1e-9; C, C++, Python, Octave and CasADi against the JavaScript to 1e-12, dtau and dfd among
 * them; the grouped and base parameters refused with a message naming the base.
 */
import { spawnSync } from 'node:child_process';
import { mkdirSync, mkdtempSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { pathToFileURL } from 'node:url';
import { afterAll, describe, expect, it } from 'vitest';
import { generateCode } from '../../src/codegen/generate';
import type { Language } from '../../src/codegen/languages';
import { configurationSizes } from '../../src/numeric/configuration';
import { framesAtState } from '../../src/numeric/frames';
import {
  centroidalN,
  forwardDynamicsN,
  frictionTorque,
  massMatrixN,
  rnea,
} from '../../src/numeric/newton-euler';
import { numericRobot } from '../../src/numeric/numeric-robot';
import { externalTorques, resolveWrenches } from '../../src/numeric/wrenches';
import { parseRobotOrThrow } from '../../src/robot/parse';
import type { RobotModel } from '../../src/robot/types';
import { importUrdf } from '../../src/urdf/urdf-import';
import { relativeError } from '../helpers/compare';
import { buildStrictC } from '../helpers/strict-c';
import { EXAMPLES_DIR, URDF_DIR } from '../helpers/paths';
import { rng, uniform } from '../helpers/random';

const dir = mkdtempSync(join(tmpdir(), 'dynagen-floating-code-'));
afterAll(() => rmSync(dir, { recursive: true, force: true }));
const has = (cmd: string, ...args: string[]) => spawnSync(cmd, args).status === 0;
const hasOctave = has('octave', '--version');
const PYTHON = process.env.DYNAGEN_PYTHON ?? 'python3';
const hasCasadi = spawnSync(PYTHON, ['-c', 'import casadi']).status === 0;

interface Case {
  readonly id: string;
  readonly robot: RobotModel;
  readonly frame: string;
}

const CASES: Case[] = [
  {
    id: 'satellite',
    robot: parseRobotOrThrow(
      JSON.parse(readFileSync(join(EXAMPLES_DIR, 'satellite-arm.json'), 'utf8')),
    ),
    frame: 'tool',
  },
  {
    id: 'solo12',
    robot: parseRobotOrThrow(
      importUrdf(readFileSync(join(URDF_DIR, 'solo12.urdf'), 'utf8'), { floating: true }).doc,
    ),
    frame: 'FL_FOOT',
  },
];

const FUNCTIONS = [
  'tau',
  'M',
  'G',
  'Cqd',
  'C',
  'fd',
  'dtau',
  'dfd',
  'jacobian',
  'com',
  'tau_ext',
  'fd_ext',
  'centroidal',
] as const;

function writeAll(sub: string, files: readonly { name: string; content: string }[]): string {
  const d = join(dir, sub);
  mkdirSync(d, { recursive: true });
  for (const f of files) writeFileSync(join(d, f.name), f.content);
  return d;
}

const generate = (c: Case, lang: Language) =>
  generateCode(c.robot, {
    lang,
    name: c.id,
    version: 'test',
    functions: [...FUNCTIONS],
    frames: [c.frame],
    split: lang === 'c',
  });

type Vec = ArrayLike<number>;
type Fn = (...args: Vec[]) => Float64Array | Record<string, Float64Array>;

interface State {
  q: number[];
  qd: number[];
  qdd: number[];
  tau: number[];
  w: number[];
}

function states(c: Case, seed: number): State[] {
  const { nq, nv } = configurationSizes(numericRobot(c.robot));
  const r = rng(seed);
  const v = (m: number, lo: number, hi: number) =>
    Array.from({ length: m }, () => uniform(r, lo, hi));
  return [0, 1].map(() => {
    const quat = v(4, -1, 1);
    const s = Math.hypot(...quat);
    return {
      q: [...v(3, -1, 1), ...quat.map((x) => x / s), ...v(nq - 7, -2, 2)],
      // away from q̇ = 0 (Coulomb friction's sgn jumps there)
      qd: v(nv, 0.2, 1.2).map((x) => (r() < 0.5 ? -x : x)),
      qdd: v(nv, -1, 1),
      tau: v(nv, -5, 5),
      w: v(6, -10, 10),
    };
  });
}

const P = (c: Case) => c.robot.symbols.map((s) => c.robot.values[s]!);

async function jsModule(c: Case): Promise<Record<string, Fn>> {
  const d = writeAll(`js-${c.id}`, generate(c, 'js').files);
  return (await import(pathToFileURL(join(d, `${c.id}.js`)).href)) as Record<string, Fn>;
}

describe.each(CASES)('floating-base code of $id', (c) => {
  const nr = numericRobot(c.robot);
  const { nq, nv } = configurationSizes(nr);
  const list = states(c, 19);
  const p = P(c);

  it('JavaScript: tau, M, G, Cqd, fd, centroidal, com, J and the wrench functions against the numbers to 1e-9', async () => {
    const m = await jsModule(c);
    const zero = new Array<number>(nv).fill(0);
    for (const s of list) {
      const F = frictionTorque(nr, s.qd);
      const tau = rnea(nr, s.q, s.qd, s.qdd).map((t, i) => t + F[i]!);
      expect(
        relativeError(Array.from(m.tau!(s.q, s.qd, s.qdd, p) as Float64Array), tau),
      ).toBeLessThan(1e-9);
      expect(
        relativeError(Array.from(m.M!(s.q, p) as Float64Array), massMatrixN(nr, s.q).flat()),
      ).toBeLessThan(1e-9);
      expect(
        relativeError(Array.from(m.G!(s.q, p) as Float64Array), rnea(nr, s.q, zero, zero)),
      ).toBeLessThan(1e-9);
      expect(
        relativeError(
          Array.from(m.Cqd!(s.q, s.qd, p) as Float64Array),
          rnea(nr, s.q, s.qd, zero, false),
        ),
      ).toBeLessThan(1e-9);
      const fd = forwardDynamicsN(
        nr,
        s.q,
        s.qd,
        s.tau.map((t, i) => t - F[i]!),
      );
      expect(
        relativeError(Array.from(m.fd!(s.q, s.qd, s.tau, p) as Float64Array), fd),
      ).toBeLessThan(1e-9);
      const cen = centroidalN(nr, s.q, s.qd);
      const got = m.centroidal!(s.q, s.qd, p) as Record<string, Float64Array>;
      expect(got.mass![0]).toBeCloseTo(cen.mass, 10);
      expect(relativeError(Array.from(got.com!), [...cen.com])).toBeLessThan(1e-9);
      expect(relativeError(Array.from(got.Ag!), cen.Ag.flat())).toBeLessThan(1e-9);
      expect(relativeError(Array.from(got.hg!), cen.hg)).toBeLessThan(1e-9);
      expect(relativeError(Array.from(got.dAg_v!), cen.dAgV, 1)).toBeLessThan(1e-9);
      const frames = framesAtState(c.robot, nr, [c.frame], s.q, s.qd);
      const id = c.frame.replace(/[^A-Za-z0-9_]/g, '_');
      const J = m[`jacobian_${id}`]!(s.q, p) as Float64Array;
      expect(J.length).toBe(6 * nv);
      expect(
        relativeError(Array.from(J), frames.frames[c.frame]!.J.local_world_aligned.flat()),
      ).toBeLessThan(1e-9);
      const com = m.com!(s.q, p) as Record<string, Float64Array>;
      expect(relativeError(Array.from(com.com!), [...cen.com])).toBeLessThan(1e-9);
      const wrench = resolveWrenches(c.robot, [
        {
          frame: c.frame,
          force: s.w.slice(0, 3) as never,
          moment: s.w.slice(3) as never,
          reference: 'local_world_aligned',
        },
      ]);
      const ext = externalTorques(nr, wrench, s.q);
      expect(
        relativeError(
          Array.from(m.tau_ext!(s.q, s.qd, s.qdd, s.w, p) as Float64Array),
          tau.map((t, i) => t - ext[i]!),
        ),
      ).toBeLessThan(1e-9);
      const fdExt = forwardDynamicsN(
        nr,
        s.q,
        s.qd,
        s.tau.map((t, i) => t + ext[i]! - F[i]!),
      );
      expect(
        relativeError(Array.from(m.fd_ext!(s.q, s.qd, s.tau, s.w, p) as Float64Array), fdExt),
      ).toBeLessThan(1e-9);
    }
  });

  // every output of every function at each state, in order, as the harnesses print them
  const calls = [
    { fn: 'tau', args: ['q', 'qd', 'qdd'], outs: [['tau', nv]] },
    { fn: 'M', args: ['q'], outs: [['M', nv * nv]] },
    { fn: 'G', args: ['q'], outs: [['G', nv]] },
    { fn: 'Cqd', args: ['q', 'qd'], outs: [['Cqd', nv]] },
    { fn: 'C', args: ['q', 'qd'], outs: [['C', nv * nv]] },
    { fn: 'fd', args: ['q', 'qd', 'tau'], outs: [['qdd', nv]] },
    {
      fn: 'tau_derivatives',
      args: ['q', 'qd', 'qdd'],
      outs: [
        ['dtau_dq', nv * nv],
        ['dtau_dqd', nv * nv],
      ],
    },
    {
      fn: 'fd_derivatives',
      args: ['q', 'qd', 'tau'],
      outs: [
        ['dqdd_dq', nv * nv],
        ['dqdd_dqd', nv * nv],
        ['Minv', nv * nv],
      ],
    },
    { fn: `jacobian_${c.frame}`, args: ['q'], outs: [['J', 6 * nv]] },
    {
      fn: 'com',
      args: ['q'],
      outs: [
        ['com', 3],
        ['Jcom', 3 * nv],
      ],
    },
    {
      fn: 'centroidal',
      args: ['q', 'qd'],
      outs: [
        ['mass', 1],
        ['com', 3],
        ['Ag', 6 * nv],
        ['hg', 6],
        ['dAg_v', 6],
      ],
    },
    { fn: 'tau_ext', args: ['q', 'qd', 'qdd', 'w'], outs: [['tau', nv]] },
    { fn: 'fd_ext', args: ['q', 'qd', 'tau', 'w'], outs: [['qdd', nv]] },
  ] as { fn: string; args: (keyof State)[]; outs: [string, number][] }[];

  const expected = async () => {
    const m = await jsModule(c);
    return list.flatMap((s) =>
      calls.flatMap((x) => {
        const r = m[x.fn]!(...x.args.map((a) => s[a]), p);
        return r instanceof Float64Array
          ? Array.from(r)
          : x.outs.flatMap(([o]) => Array.from((r as Record<string, Float64Array>)[o]!));
      }),
    );
  };
  const stdin =
    list.map((s) => [...s.q, ...s.qd, ...s.qdd, ...s.tau, ...s.w].join(' ')).join('\n') + '\n';
  const sizes: Record<keyof State, number> = { q: nq, qd: nv, qdd: nv, tau: nv, w: 6 };
  const order: (keyof State)[] = ['q', 'qd', 'qdd', 'tau', 'w'];

  const cHarness = (cpp: boolean) => `#include <stdio.h>
#include "${c.id}.${cpp ? 'hpp' : 'h'}"
int main(void) {
  double ${order.map((a) => `${a}[${sizes[a]}]`).join(', ')}, p[${Math.max(1, p.length)}] = {${p.map((x) => x.toPrecision(17)).join(', ') || '0'}};
  int i;
  for (;;) {
${order.map((a, k) => `    for (i = 0; i < ${sizes[a]}; i++) if (scanf("%lf", &${a}[i]) != 1) return ${k === 0 ? 0 : 1};`).join('\n')}
${calls
  .map((x, k) => {
    const outs = x.outs.map(([o, size]) => [`${o}${k}`, size] as const);
    const fn = cpp ? `${c.id}::${x.fn}<double>` : `${c.id}_${x.fn}`;
    return [
      `    { double ${outs.map(([o, size]) => `${o}[${size}]`).join(', ')};`,
      `      ${fn}(${[...x.args, 'p', ...outs.map(([o]) => o)].join(', ')});`,
      ...outs.map(([o, size]) => `      for (i = 0; i < ${size}; i++) printf("%.17g ", ${o}[i]);`),
      '    }',
    ].join('\n');
  })
  .join('\n')}
    printf("\\n");
  }
}
`;

  const pyHarness = (casadi: boolean) =>
    [
      'import sys, json',
      ...(casadi ? ['import casadi as ca'] : []),
      `import ${c.id} as r`,
      `p = [${p.map((x) => x.toPrecision(17)).join(', ')}]`,
      'def flat(x):',
      casadi
        ? '    return [float(v) for v in ca.DM(x).full().flatten()]'
        : '    return [v for row in x for v in row] if x and isinstance(x[0], list) else list(x)',
      'out = []',
      'for line in sys.stdin.read().split("\\n"):',
      '    v = [float(x) for x in line.split()]',
      '    if not v: continue',
      `    nq, nv = ${nq}, ${nv}`,
      '    s = {"q": v[:nq], "qd": v[nq:nq+nv], "qdd": v[nq+nv:nq+2*nv], "tau": v[nq+2*nv:nq+3*nv], "w": v[nq+3*nv:]}',
      ...calls.flatMap((x) => [
        `    res = r.${x.fn}(${[...x.args.map((a) => `s["${a}"]`), 'p'].join(', ')})`,
        `    for part in (${x.outs.length === 1 ? '(res,)' : 'res'}): out.extend(flat(part))`,
      ]),
      'print(json.dumps(out))',
    ].join('\n');

  it('C (gcc -Wall -Wextra -pedantic -Werror) equals the JavaScript to 1e-12', async () => {
    const d = writeAll(`c-${c.id}`, generate(c, 'c').files);
    writeFileSync(join(d, 'main.c'), cHarness(false));
    expect(buildStrictC(d, `${c.id}.c`)).toBe('');
    const run = spawnSync(join(d, 'run'), { input: stdin, encoding: 'utf8' });
    expect(run.status).toBe(0);
    expect(
      relativeError(run.stdout.trim().split(/\s+/).map(Number), await expected()),
    ).toBeLessThan(1e-12);
  });

  it('C++ (templates on double) equals the JavaScript to 1e-12', async () => {
    const d = writeAll(`cpp-${c.id}`, generate(c, 'cpp').files);
    writeFileSync(join(d, 'main.cpp'), cHarness(true));
    const cc = spawnSync(
      'g++',
      ['-std=c++17', '-O1', '-Wall', '-Wextra', '-Werror', '-o', 'run', 'main.cpp'],
      {
        cwd: d,
        encoding: 'utf8',
      },
    );
    expect(cc.stderr).toBe('');
    const run = spawnSync(join(d, 'run'), { input: stdin, encoding: 'utf8' });
    expect(run.status).toBe(0);
    expect(
      relativeError(run.stdout.trim().split(/\s+/).map(Number), await expected()),
    ).toBeLessThan(1e-12);
  });

  it('Python equals the JavaScript to 1e-12', async () => {
    const d = writeAll(`py-${c.id}`, generate(c, 'python').files);
    writeFileSync(join(d, 'run.py'), pyHarness(false));
    const run = spawnSync('python3', ['run.py'], { cwd: d, input: stdin, encoding: 'utf8' });
    expect(run.stderr).toBe('');
    expect(relativeError(JSON.parse(run.stdout), await expected())).toBeLessThan(1e-12);
  });

  it.skipIf(!hasCasadi && !process.env.CI)('CasADi equals the JavaScript to 1e-12', async () => {
    const d = writeAll(`casadi-${c.id}`, generate(c, 'casadi').files);
    writeFileSync(join(d, 'run.py'), pyHarness(true));
    const run = spawnSync(PYTHON, ['run.py'], { cwd: d, input: stdin, encoding: 'utf8' });
    expect(run.stderr).toBe('');
    expect(relativeError(JSON.parse(run.stdout), await expected())).toBeLessThan(1e-12);
  });

  it.skipIf(!hasOctave && !process.env.CI)('Octave equals the JavaScript to 1e-12', async () => {
    const d = writeAll(`m-${c.id}`, generate(c, 'matlab').files);
    writeFileSync(join(d, 'input.txt'), stdin);
    let at = 0;
    const slices = order.map((a) => {
      const s = `${a} = v(${at + 1}:${at + sizes[a]});`;
      at += sizes[a];
      return s;
    });
    const script = [
      `p = [${p.map((x) => x.toPrecision(17)).join('; ')}];`,
      'f = fopen("input.txt"); out = [];',
      'while true',
      '  l = fgetl(f); if ~ischar(l) || isempty(l), break; end',
      "  v = str2num(l)';",
      `  ${slices.join(' ')}`,
      ...calls.map((x) => {
        const outs = x.outs.map(([o]) => `o_${o}`);
        return `  [${outs.join(', ')}] = ${c.id}_${x.fn}(${[...x.args, 'p'].join(', ')}); for m = {${outs.join(', ')}}, x = m{1}'; out = [out; x(:)]; end`;
      }),
      'end',
      'printf("%.17g ", out);',
    ].join('\n');
    writeFileSync(join(d, 'floating_harness.m'), script);
    const run = spawnSync('octave', ['--no-gui', '--quiet', 'floating_harness.m'], {
      cwd: d,
      encoding: 'utf8',
    });
    expect(run.status, run.stderr).toBe(0);
    expect(
      relativeError(run.stdout.trim().split(/\s+/).map(Number), await expected()),
    ).toBeLessThan(1e-12);
  });
});

describe('what floating-base code refuses', () => {
  const c = CASES[0]!;
  it.each(['grouped', 'base'] as const)('--params %s', (params) => {
    expect(() =>
      generateCode(c.robot, {
        lang: 'c',
        name: 'x',
        version: 't',
        functions: ['tau'],
        params,
      }),
    ).toThrow(new RegExp(`--params ${params} is written for a fixed base`));
  });
});
