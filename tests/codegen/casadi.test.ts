/**
 * The CasADi module (issue 22 part 2) run by Python with casadi (from the package index:
 * .ci/run installs it in a virtual environment and names its python in DYNAGEN_PYTHON;
 * without casadi the tests are skipped, except in CI). Every function, evaluated through
 * functions()'s casadi.Function objects, against the generated C (1e-12); CasADi's own
 * jacobian of tau against the generated tau_derivatives (1e-9); and a 2R arm swung up under
 * torque limits by Opti and IPOPT (casadi/swing_up.py), whose solution the generated
 * dynamics reproduce.
 */
import { couplingOf } from '../../src/model/coupling';
import { spawnSync } from 'node:child_process';
import { copyFileSync, mkdirSync, mkdtempSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { afterAll, describe, expect, it } from 'vitest';
import type { FunctionName } from '../../src/codegen/functions';
import { generateCode } from '../../src/codegen/generate';
import type { Language } from '../../src/codegen/languages';
import { parseRobotOrThrow } from '../../src/robot/parse';
import type { RobotModel } from '../../src/robot/types';
import { importUrdf } from '../../src/urdf/urdf-import';
import { relativeError } from '../helpers/compare';
import { URDF_DIR, fixedBaseExamples } from '../helpers/paths';
import { rng } from '../helpers/random';
import { randomRobot } from '../helpers/random-robot';

const EXAMPLES = join(__dirname, '..', '..', 'examples');
const PYTHON = process.env.DYNAGEN_PYTHON ?? 'python3';
const hasCasadi = spawnSync(PYTHON, ['-c', 'import casadi']).status === 0;
const dir = mkdtempSync(join(tmpdir(), 'dynagen-casadi-'));
afterAll(() => rmSync(dir, { recursive: true, force: true }));

const ALL: FunctionName[] = ['tau', 'M', 'G', 'Cqd', 'C', 'fd', 'dtau', 'dfd'];
const example = (f: string) =>
  parseRobotOrThrow(JSON.parse(readFileSync(join(EXAMPLES, f), 'utf8')));
const urdf = (f: string, o = {}) =>
  parseRobotOrThrow(importUrdf(readFileSync(join(URDF_DIR, f), 'utf8'), o).doc);

const CASES: { id: string; robot: RobotModel }[] = [
  ...fixedBaseExamples()
    .filter((f) => f.endsWith('.json'))
    .map((f) => ({ id: f.replace(/\.json$/, '').replace(/\W/g, '_'), robot: example(f) })),
  { id: 'ur5_urdf', robot: urdf('ur5_robot.urdf') },
  { id: 'panda_urdf', robot: urdf('panda.urdf', { tip: 'panda_link7', convention: 'urdf' }) },
  { id: 'xarm7_like', robot: urdf('xarm7-like.urdf') },
  // coupled joints (issue 33): five mimics of one knuckle
  { id: 'gripper_mimic', robot: urdf('gripper-mimic.urdf') },
  ...(['standard', 'modified', 'urdf'] as const).map((convention, k) => ({
    id: `random_${convention}`,
    robot: parseRobotOrThrow(
      randomRobot(rng(530 + k), {
        n: 3 + k,
        convention,
        friction: true,
        symbolic: 0.5,
        tree: k === 2,
      }),
    ),
  })),
];

function write(sub: string, lang: Language, c: (typeof CASES)[number], functions = ALL) {
  const d = join(dir, sub);
  mkdirSync(d, { recursive: true });
  const code = generateCode(c.robot, {
    lang,
    name: c.id,
    version: 'test',
    functions,
    split: lang === 'c',
  });
  for (const f of code.files) writeFileSync(join(d, f.name), f.content);
  return d;
}

function states(n: number, seed: number) {
  const r = rng(seed);
  const v = (k: number) => Array.from({ length: n }, () => k * (2 * r() - 1));
  return [0, 1].map(() => ({ q: v(3), qd: v(1), qdd: v(1), tau: v(5) }));
}

const cHarness = (id: string, n: number, np: number) => `#include <stdio.h>
#include "${id}.h"
static void print(const double *x, int k) { int i; for (i = 0; i < k; i++) printf("%.17g ", x[i]); }
int main(void) {
  double q[${n}], qd[${n}], qdd[${n}], tau[${n}], p[${Math.max(np, 1)}] = {0};
  double v[${n}], a[${n * n}], b[${n * n}], e[${n * n}];
  int i;
  for (i = 0; i < ${np}; i++) if (scanf("%lf", &p[i]) != 1) return 1;
  for (;;) {
    for (i = 0; i < ${n}; i++) if (scanf("%lf", &q[i]) != 1) return 0;
    for (i = 0; i < ${n}; i++) if (scanf("%lf", &qd[i]) != 1) return 1;
    for (i = 0; i < ${n}; i++) if (scanf("%lf", &qdd[i]) != 1) return 1;
    for (i = 0; i < ${n}; i++) if (scanf("%lf", &tau[i]) != 1) return 1;
    ${id}_tau(q, qd, qdd, p, v); print(v, ${n});
    ${id}_M(q, p, a); print(a, ${n * n});
    ${id}_G(q, p, v); print(v, ${n});
    ${id}_Cqd(q, qd, p, v); print(v, ${n});
    ${id}_C(q, qd, p, a); print(a, ${n * n});
    ${id}_fd(q, qd, tau, p, v); print(v, ${n});
    ${id}_tau_derivatives(q, qd, qdd, p, a, b); print(a, ${n * n}); print(b, ${n * n});
    ${id}_fd_derivatives(q, qd, tau, p, a, b, e); print(a, ${n * n}); print(b, ${n * n}); print(e, ${n * n});
    printf("\\n");
  }
}
`;

/** Every function through functions(), row-major, then CasADi's jacobian against dtau. */
const pyHarness = (id: string) => `import json, sys
import casadi as ca
import ${id} as r
f = r.functions()
lines = [l for l in sys.stdin.read().split("\\n") if l.strip()]
p = [] if lines[0] == "#" else [float(x) for x in lines[0].split()]
n = r.N
sym = {a: ca.SX.sym(a, n) for a in ("q", "qd", "qdd")}
ps = ca.SX.sym("p", len(r.PARAM_NAMES))
tau = r.tau(sym["q"], sym["qd"], sym["qdd"], ps)
J = ca.Function("J", [sym["q"], sym["qd"], sym["qdd"], ps],
                [ca.jacobian(tau, sym["q"]), ca.jacobian(tau, sym["qd"])])
out, jac = [], 0.0
for line in lines[1:]:
    v = [float(x) for x in line.split()]
    q, qd, qdd, t = v[:n], v[n:2*n], v[2*n:3*n], v[3*n:]
    res = [f["tau"](q, qd, qdd, p), f["M"](q, p), f["G"](q, p), f["Cqd"](q, qd, p),
           f["C"](q, qd, p), f["fd"](q, qd, t, p),
           *f["tau_derivatives"](q, qd, qdd, p), *f["fd_derivatives"](q, qd, t, p)]
    for m in res:
        out.extend(float(x) for x in ca.DM(m).full().ravel())  # row-major, as the C
    dq, dqd = f["tau_derivatives"](q, qd, qdd, p)
    for a, b in zip((dq, dqd), J(q, qd, qdd, p)):
        a, b = ca.DM(a).full(), ca.DM(b).full()
        jac = max(jac, abs(a - b).max() / max(1.0, abs(b).max()))
print(json.dumps({"out": out, "jacobian": jac}))
`;

describe.skipIf(!hasCasadi && !process.env.CI)('CasADi', () => {
  it.each(CASES)('$id: every function equals the C, and CasADi’s jacobian dtau', (c) => {
    const n = couplingOf(c.robot)?.m ?? c.robot.links.length;
    const p = c.robot.symbols.map((s) => c.robot.values[s]!);
    const input =
      [
        p.join(' ') || '#',
        ...states(n, 11 * n).map((s) => [...s.q, ...s.qd, ...s.qdd, ...s.tau].join(' ')),
      ].join('\n') + '\n';
    const cd = write(`c-${c.id}`, 'c', c);
    writeFileSync(join(cd, 'main.c'), cHarness(c.id, n, p.length));
    const cc = spawnSync('gcc', ['-std=c99', '-O1', '-o', 'run', 'main.c', `${c.id}.c`, '-lm'], {
      cwd: cd,
      encoding: 'utf8',
    });
    expect(cc.stderr).toBe('');
    const cRun = spawnSync(join(cd, 'run'), {
      input: input.replace(/^#\n/, ''),
      encoding: 'utf8',
    });
    expect(cRun.status).toBe(0);
    const fromC = cRun.stdout.trim().split(/\s+/).map(Number);

    const pd = write(`py-${c.id}`, 'casadi', c);
    writeFileSync(join(pd, 'run.py'), pyHarness(c.id));
    const py = spawnSync(PYTHON, ['run.py'], { cwd: pd, input, encoding: 'utf8' });
    expect(py.status, py.stderr).toBe(0);
    const got = JSON.parse(py.stdout) as { out: number[]; jacobian: number };
    expect(relativeError(got.out, fromC)).toBeLessThan(1e-12);
    expect(got.jacobian).toBeLessThan(1e-9);
  });

  it('a 2R arm swings up under torque limits (Opti, IPOPT, 50 knots), and the generated dynamics reproduce it', () => {
    const c = { id: 'planar', robot: example('planar-2r.json') };
    const d = join(dir, 'swing');
    mkdirSync(d, { recursive: true });
    for (const [lang, name] of [
      ['casadi', 'planar_casadi'],
      ['python', 'planar_plain'],
    ] as const)
      for (const f of generateCode(c.robot, { lang, name, version: 'test', functions: ['fd'] })
        .files)
        writeFileSync(join(d, f.name), f.content);
    copyFileSync(join(__dirname, 'casadi', 'swing_up.py'), join(d, 'swing_up.py'));
    const run = spawnSync(PYTHON, ['swing_up.py'], { cwd: d, encoding: 'utf8' });
    expect(run.status, run.stderr).toBe(0);
    const r = JSON.parse(run.stdout.trim().split('\n').pop()!) as {
      status: string;
      final: number[];
      maxTau: number[];
      limit: number[];
      dynamicsError: number;
    };
    expect(r.status).toBe('Solve_Succeeded');
    expect(relativeError(r.final, [Math.PI / 2, 0, 0, 0])).toBeLessThan(1e-9);
    // the limits hold (to IPOPT's bound tolerance) and bind: holding the arm out takes more
    r.maxTau.forEach((t, i) => {
      expect(t).toBeLessThan(r.limit[i]! * (1 + 1e-6));
      expect(t).toBeGreaterThan(r.limit[i]! * 0.999);
    });
    expect(r.dynamicsError).toBeLessThan(1e-9);
  });
});
