/**
 * The C++ backend (issue 22 part 3) compiled for real with g++ -std=c++17 -Wall -Wextra
 * -pedantic -Werror: on double against the JavaScript of the same robot (1e-12); on a small
 * forward-mode dual number written here, whose derivative part must equal the generated
 * tau_derivatives (1e-12); and through the Eigen overloads (VectorXd, column-major MatrixXd)
 * when Debian's libeigen3-dev is installed (always in CI).
 */
import { couplingOf } from '../../src/model/coupling';
import { spawnSync } from 'node:child_process';
import { existsSync, mkdirSync, mkdtempSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { pathToFileURL } from 'node:url';
import { afterAll, describe, expect, it } from 'vitest';
import type { FunctionName } from '../../src/codegen/functions';
import { generateCode } from '../../src/codegen/generate';
import { withBaseParameters } from '../../src/identification/base-code';
import { parseRobotOrThrow } from '../../src/robot/parse';
import type { RobotModel } from '../../src/robot/types';
import { importUrdf } from '../../src/urdf/urdf-import';
import { relativeError } from '../helpers/compare';
import { URDF_DIR } from '../helpers/paths';
import { rng } from '../helpers/random';
import { randomRobot } from '../helpers/random-robot';

const EXAMPLES = join(__dirname, '..', '..', 'examples');
const dir = mkdtempSync(join(tmpdir(), 'dynagen-cpp-'));
afterAll(() => rmSync(dir, { recursive: true, force: true }));
const EIGEN = '/usr/include/eigen3';
const hasEigen = existsSync(join(EIGEN, 'Eigen', 'Core'));

const example = (f: string) =>
  parseRobotOrThrow(JSON.parse(readFileSync(join(EXAMPLES, f), 'utf8')));
const CASES: { id: string; robot: RobotModel; params?: 'grouped' }[] = [
  { id: 'puma', robot: example('puma560-symbolic.json') },
  { id: 'stanford', robot: example('stanford-1988.json'), params: 'grouped' },
  { id: 'twobranch', robot: example('two-branch.json') },
  {
    id: 'xarm',
    robot: parseRobotOrThrow(
      importUrdf(readFileSync(join(URDF_DIR, 'xarm7-like.urdf'), 'utf8'), { convention: 'urdf' })
        .doc,
    ),
  },
  {
    id: 'randomarm',
    robot: parseRobotOrThrow(
      randomRobot(rng(4242), { n: 4, convention: 'modified', friction: true, symbolic: 0.5 }),
    ),
  },
  // coupled joints (issue 33): five mimics of one knuckle, and a coupling matrix
  {
    id: 'gripper',
    robot: parseRobotOrThrow(
      importUrdf(readFileSync(join(URDF_DIR, 'gripper-mimic.urdf'), 'utf8')).doc,
    ),
  },
  {
    id: 'differential',
    robot: parseRobotOrThrow({
      ...randomRobot(rng(4343), { n: 3, convention: 'urdf', friction: true }),
      coupling: {
        matrix: [
          [1, 0],
          [0.5, 0.5],
          [0.5, -0.5],
        ],
        offset: [0, 0.1, 0],
      },
    }),
  },
];
const ALL: FunctionName[] = ['tau', 'M', 'G', 'Cqd', 'C', 'fd', 'dtau', 'dfd'];

/** `parts`: every function past 40 statements in parts of 25 (lang/parts.ts), as a humanoid's. */
const PARTS = { from: 40, size: 25 };

function files(c: (typeof CASES)[number], lang: 'cpp' | 'js', parts?: typeof PARTS) {
  return generateCode(
    c.robot,
    withBaseParameters(c.robot, {
      lang,
      name: c.id,
      version: 'test',
      functions: ALL,
      ...(c.params ? { params: c.params } : {}),
      ...(parts ? { parts } : {}),
    }),
  ).files;
}

function write(sub: string, fs: readonly { name: string; content: string }[]): string {
  const d = join(dir, sub);
  mkdirSync(d, { recursive: true });
  for (const f of fs) writeFileSync(join(d, f.name), f.content);
  return d;
}

function compile(d: string, extra: string[] = []) {
  const cc = spawnSync(
    'g++',
    [
      '-std=c++17',
      '-O1',
      '-Wall',
      '-Wextra',
      '-pedantic',
      '-Werror',
      ...extra,
      '-o',
      'run',
      'main.cpp',
    ],
    { cwd: d, encoding: 'utf8' },
  );
  expect(cc.stderr).toBe('');
  expect(cc.status).toBe(0);
}

/** Outputs of every function at a state, one after the other, by the JS module. */
type Js = Record<
  string,
  (...a: ArrayLike<number>[]) => Float64Array | Record<string, Float64Array>
>;
function jsOutputs(m: Js, s: State, p: number[]): number[] {
  const flat = (x: Float64Array | Record<string, Float64Array>) =>
    x instanceof Float64Array ? Array.from(x) : Object.values(x).flatMap((v) => Array.from(v));
  return [
    m.tau!(s.q, s.qd, s.qdd, p),
    m.M!(s.q, p),
    m.G!(s.q, p),
    m.Cqd!(s.q, s.qd, p),
    m.C!(s.q, s.qd, p),
    m.fd!(s.q, s.qd, s.tau, p),
    m.tau_derivatives!(s.q, s.qd, s.qdd, p),
    m.fd_derivatives!(s.q, s.qd, s.tau, p),
  ].flatMap(flat);
}

interface State {
  q: number[];
  qd: number[];
  qdd: number[];
  tau: number[];
}

const cppArray = (name: string, v: readonly number[], type = 'double') =>
  `  const ${type} ${name}[] = {${v.length ? v.map((x) => x.toPrecision(17)).join(', ') : '0'}};`;

describe('C++ names', () => {
  it('a namespace that would clash with C++ or its C library is refused, naming it', () => {
    for (const name of ['random', 'class', 'sin', 'std'])
      expect(() => generateCode(CASES[0]!.robot, { lang: 'cpp', name, version: 'test' })).toThrow(
        new RegExp(`"${name}".*C\\+\\+`),
      );
  });
});

describe.each(CASES)('C++ for $id', (c) => {
  const n = couplingOf(c.robot)?.m ?? c.robot.links.length;
  const nn = n * n;
  const setup = async () => {
    const jsDir = write(`js-${c.id}`, files(c, 'js'));
    const m = (await import(pathToFileURL(join(jsDir, `${c.id}.js`)).href)) as Js & {
      grouped?: (ps: number[]) => Float64Array;
    };
    const own = c.robot.symbols.map((s) => c.robot.values[s]!);
    const p = m.grouped ? Array.from(m.grouped(own)) : own;
    const r = rng(n * 7 + 1);
    const v = (k: number) => Array.from({ length: n }, () => k * (2 * r() - 1) + (k > 2 ? 0 : 0.3));
    const q = v(3);
    const qd = v(1);
    const qdd = v(1);
    const tau = Array.from(m.tau!(q, qd, qdd, p) as Float64Array);
    return { m, p, s: { q, qd, qdd, tau } };
  };
  const stateArrays = (s: State, p: number[], type = 'double') =>
    [
      cppArray('q', s.q, type),
      cppArray('qd', s.qd, type),
      cppArray('qdd', s.qdd, type),
      cppArray('tau_in', s.tau, type),
      cppArray('p', p, type),
    ].join('\n');

  for (const parts of [undefined, PARTS])
    it(`on double${parts ? ', in parts' : ''}: every function equals the JavaScript`, async () => {
      const { m, p, s } = await setup();
      const code = files(c, 'cpp', parts);
      if (parts && n >= 4) expect(code[0]!.content).toMatch(/_part1<S>\(/);
      const d = write(`double-${c.id}${parts ? '-parts' : ''}`, code);
      const calls = [
        `${c.id}::tau(q, qd, qdd, p, v); print(v, ${n});`,
        `${c.id}::M(q, p, a); print(a, ${nn});`,
        `${c.id}::G(q, p, v); print(v, ${n});`,
        `${c.id}::Cqd(q, qd, p, v); print(v, ${n});`,
        `${c.id}::C(q, qd, p, a); print(a, ${nn});`,
        `${c.id}::fd(q, qd, tau_in, p, v); print(v, ${n});`,
        `${c.id}::tau_derivatives(q, qd, qdd, p, a, b); print(a, ${nn}); print(b, ${nn});`,
        `${c.id}::fd_derivatives(q, qd, tau_in, p, a, b, e); print(a, ${nn}); print(b, ${nn}); print(e, ${nn});`,
      ];
      writeFileSync(
        join(d, 'main.cpp'),
        `#include <cstdio>
#include "${c.id}.hpp"
static void print(const double *x, int k) { for (int i = 0; i < k; i++) std::printf("%.17g ", x[i]); }
int main() {
${stateArrays(s, p)}
  double v[${n}], a[${nn}], b[${nn}], e[${nn}];
  ${calls.join('\n  ')}
  return 0;
}
`,
      );
      compile(d);
      const run = spawnSync(join(d, 'run'), { encoding: 'utf8' });
      expect(run.status).toBe(0);
      const got = run.stdout.trim().split(/\s+/).map(Number);
      expect(relativeError(got, jsOutputs(m, s, p))).toBeLessThan(1e-12);
    });

  for (const parts of [undefined, PARTS])
    it(`on a dual number${parts ? ', in parts' : ''}: the derivative part of tau equals tau_derivatives`, async () => {
      const { m, p, s } = await setup();
      const d = write(`dual-${c.id}${parts ? '-parts' : ''}`, files(c, 'cpp', parts));
      const D = 2 * n;
      writeFileSync(
        join(d, 'main.cpp'),
        `#include <cmath>
#include <cstdio>
/* forward-mode dual number with ${D} directions: the test's own, not a library's */
struct Dual {
  double v;
  double d[${D}];
  Dual(double x = 0) : v(x), d{} {}
};
inline Dual operator+(const Dual &a, const Dual &b) { Dual r(a.v + b.v); for (int k = 0; k < ${D}; k++) r.d[k] = a.d[k] + b.d[k]; return r; }
inline Dual operator-(const Dual &a, const Dual &b) { Dual r(a.v - b.v); for (int k = 0; k < ${D}; k++) r.d[k] = a.d[k] - b.d[k]; return r; }
inline Dual operator-(const Dual &a) { Dual r(-a.v); for (int k = 0; k < ${D}; k++) r.d[k] = -a.d[k]; return r; }
inline Dual operator*(const Dual &a, const Dual &b) { Dual r(a.v * b.v); for (int k = 0; k < ${D}; k++) r.d[k] = a.d[k] * b.v + a.v * b.d[k]; return r; }
inline Dual operator/(const Dual &a, const Dual &b) { Dual r(a.v / b.v); for (int k = 0; k < ${D}; k++) r.d[k] = (a.d[k] - r.v * b.d[k]) / b.v; return r; }
inline bool operator<(const Dual &a, const Dual &b) { return a.v < b.v; }
inline bool operator>(const Dual &a, const Dual &b) { return a.v > b.v; }
inline Dual sin(const Dual &a) { Dual r(std::sin(a.v)); for (int k = 0; k < ${D}; k++) r.d[k] = std::cos(a.v) * a.d[k]; return r; }
inline Dual cos(const Dual &a) { Dual r(std::cos(a.v)); for (int k = 0; k < ${D}; k++) r.d[k] = -std::sin(a.v) * a.d[k]; return r; }
inline Dual sqrt(const Dual &a) { Dual r(std::sqrt(a.v)); for (int k = 0; k < ${D}; k++) r.d[k] = a.d[k] / (2 * r.v); return r; }
#include "${c.id}.hpp"
int main() {
${stateArrays(s, p)}
  Dual Q[${n}], QD[${n}], QDD[${n}], P[${Math.max(p.length, 1)}], T[${n}];
  for (int i = 0; i < ${n}; i++) {
    Q[i] = Dual(q[i]); Q[i].d[i] = 1;
    QD[i] = Dual(qd[i]); QD[i].d[${n} + i] = 1;
    QDD[i] = Dual(qdd[i]);
  }
  for (int k = 0; k < ${p.length}; k++) P[k] = Dual(p[k]);
  ${c.id}::tau(Q, QD, QDD, P, T);
  /* dtau/dq row-major, then dtau/dqd */
  for (int half = 0; half < 2; half++)
    for (int i = 0; i < ${n}; i++)
      for (int j = 0; j < ${n}; j++) std::printf("%.17g ", T[i].d[half * ${n} + j]);
  (void)tau_in;
  return 0;
}
`,
      );
      compile(d);
      const run = spawnSync(join(d, 'run'), { encoding: 'utf8' });
      expect(run.status).toBe(0);
      const got = run.stdout.trim().split(/\s+/).map(Number);
      const { dtau_dq, dtau_dqd } = m.tau_derivatives!(s.q, s.qd, s.qdd, p) as Record<
        string,
        Float64Array
      >;
      expect(relativeError(got, [...dtau_dq!, ...dtau_dqd!])).toBeLessThan(1e-12);
    });

  it.skipIf(!hasEigen && !process.env.CI)(
    'through the Eigen overloads (VectorXd, MatrixXd)',
    async () => {
      const { m, p, s } = await setup();
      const d = write(`eigen-${c.id}`, files(c, 'cpp'));
      const vec = (name: string, v: number[]) =>
        `  Eigen::VectorXd ${name}(${v.length}); ${v.map((x, i) => `${name}(${i}) = ${x.toPrecision(17)};`).join(' ')}`;
      writeFileSync(
        join(d, 'main.cpp'),
        `#include <Eigen/Core>
#include <cstdio>
#include "${c.id}.hpp"
static void print(const Eigen::MatrixXd &x) {
  for (int i = 0; i < x.rows(); i++) for (int j = 0; j < x.cols(); j++) std::printf("%.17g ", x(i, j));
}
int main() {
${vec('q', s.q)}
${vec('qd', s.qd)}
${vec('qdd', s.qdd)}
${vec('tau_in', s.tau)}
${vec('p', p)}
  Eigen::VectorXd v(${n});
  Eigen::MatrixXd a(${n}, ${n}), b(${n}, ${n}), e(${n}, ${n});
  ${c.id}::tau(q, qd, qdd, p, v); print(v);
  ${c.id}::M(q, p, a); print(a);
  ${c.id}::G(q, p, v); print(v);
  ${c.id}::Cqd(q, qd, p, v); print(v);
  ${c.id}::C(q, qd, p, a); print(a);
  ${c.id}::fd(q, qd, tau_in, p, v); print(v);
  ${c.id}::tau_derivatives(q, qd, qdd, p, a, b); print(a); print(b);
  ${c.id}::fd_derivatives(q, qd, tau_in, p, a, b, e); print(a); print(b); print(e);
  return 0;
}
`,
      );
      compile(d, [`-I${EIGEN}`]);
      const run = spawnSync(join(d, 'run'), { encoding: 'utf8' });
      expect(run.status).toBe(0);
      const got = run.stdout.trim().split(/\s+/).map(Number);
      expect(relativeError(got, jsOutputs(m, s, p))).toBeLessThan(1e-12);
    },
  );
});
