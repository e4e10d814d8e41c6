/**
 * The code-generation figures: operation counts of the generated functions for the arms
 * the SymPy figures were measured on (tests/helpers/sympy-robots.ts), and evaluations per
 * second of the generated C tau and fd for the PUMA 560 (gcc -O2) beside the project's
 * numeric Newton-Euler in TypeScript.
 */
import { execFileSync } from 'node:child_process';
import { mkdtempSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { countOps } from '../src/codegen/dag';
import { FUNCTION_NAMES, generatedFunctions } from '../src/codegen/functions';
import { generateCode } from '../src/codegen/generate';
import { inverseDynamicsKernel } from '../src/codegen/numeric-kernels';
import { newtonEulerModel } from '../src/numeric/forward-model';
import { rnea } from '../src/numeric/newton-euler';
import { numericRobot } from '../src/numeric/numeric-robot';
import { parseRobotOrThrow } from '../src/robot/parse';
import { baseParameters } from '../src/identification/base-params';
import { identificationModel } from '../src/identification/standard-params';
import { importUrdf } from '../src/urdf/urdf-import';
import { SYMPY_CASES } from '../tests/helpers/sympy-robots';

export function codegenCounts(): string[] {
  const others = FUNCTION_NAMES.filter((f) => f !== 'tau');
  const out = [
    'generated code: operations (mul / add) per function, every parameter a symbol, gravity [gx, gy, gz]',
    `  ${'robot, p'.padEnd(46)} ${'SymPy tau'.padStart(10)} ${'tau'.padStart(10)} ${'ratio'.padStart(11)}  ${[
      ...others,
      'grouped',
    ]
      .map((f) => f.padStart(11))
      .join(' ')}`,
  ];
  for (const c of SYMPY_CASES) {
    for (const params of ['standard', 'grouped', 'base'] as const) {
      const robot = parseRobotOrThrow(c.doc);
      const base = params === 'base' ? { base: baseParameters(identificationModel(robot)) } : {};
      const g = generatedFunctions(robot, FUNCTION_NAMES, { params, ...base });
      const k = (f: (typeof FUNCTION_NAMES)[number]) => countOps(g.outputs[f]);
      const tau = k('tau');
      const grouping = g.grouping ? countOps(g.grouping.p) : undefined;
      out.push(
        `  ${`${c.label}, ${params}`.padEnd(46)} ${`${c.sympy[0]}/${c.sympy[1]}`.padStart(10)} ${`${tau.mul}/${tau.add}`.padStart(10)} ${`${(tau.mul / c.sympy[0]).toFixed(2)}/${(tau.add / c.sympy[1]).toFixed(2)}`.padStart(11)}  ${[
          ...others.map((f) => `${k(f).mul}/${k(f).add}`),
          grouping ? `${grouping.mul}/${grouping.add}` : '-',
        ]
          .map((x) => x.padStart(11))
          .join(' ')}`,
      );
    }
  }
  out.push(
    '  (target: tau at most 0.8x SymPy in both; "grouped": p holds the grouped inertial parameters,',
    '   "base": the base parameters of dynagen identify; the generated grouped(ps) computes either',
    '   once from the robot parameters, at the cost shown)',
  );
  return out;
}

export function codegenRates(examples: string): string[] {
  const robot = parseRobotOrThrow(JSON.parse(readFileSync(join(examples, 'puma560.json'), 'utf8')));
  const dir = mkdtempSync(join(tmpdir(), 'dynagen-bench-c-'));
  try {
    const code = generateCode(robot, {
      lang: 'c',
      name: 'puma',
      functions: ['tau', 'fd'],
      version: 'bench',
    });
    writeFileSync(join(dir, 'puma.c'), code.files[0]!.content);
    writeFileSync(
      join(dir, 'main.c'),
      `#include <stdio.h>
#include <time.h>
void puma_tau(const double *q, const double *qd, const double *qdd, const double *p, double *tau);
void puma_fd(const double *q, const double *qd, const double *tau, const double *p, double *qdd);
static double now(void) { struct timespec t; clock_gettime(CLOCK_MONOTONIC, &t); return t.tv_sec + 1e-9 * t.tv_nsec; }
int main(void) {
  double q[6] = {0.1, 0.2, 0.3, 0.4, 0.5, 0.6}, qd[6] = {0.2, 0.15, 0.1, 0.05, 0, -0.05}, qdd[6] = {1, 0.5, 0, -0.5, 1, 2}, out[6];
  volatile double sink = 0;
  for (int f = 0; f < 2; f++) {
    long n = 0; double t0 = now(), t;
    do {
      for (int k = 0; k < 1000; k++) {
        q[0] += 1e-9;
        if (f == 0) puma_tau(q, qd, qdd, 0, out); else puma_fd(q, qd, qdd, 0, out);
        sink += out[0];
      }
      n += 1000; t = now();
    } while (t - t0 < 1.0);
    printf("%.0f\\n", n / (t - t0));
  }
  return sink == 12345.0;
}
`,
    );
    execFileSync('gcc', ['-std=gnu99', '-O2', '-o', 'bench', 'main.c', 'puma.c', '-lm'], {
      cwd: dir,
    });
    const [tauRate, fdRate] = execFileSync(join(dir, 'bench'), { encoding: 'utf8' })
      .trim()
      .split('\n')
      .map(Number);
    const nr = numericRobot(robot);
    const q = [0.1, 0.2, 0.3, 0.4, 0.5, 0.6];
    const qd = [0.2, 0.15, 0.1, 0.05, 0, -0.05];
    const qdd = [1, 0.5, 0, -0.5, 1, 2];
    const rate = (f: () => void) => {
      for (let t0 = performance.now(); performance.now() - t0 < 1000;) f(); // warm-up
      let n = 0;
      const t0 = performance.now();
      while (performance.now() - t0 < 1000) {
        for (let k = 0; k < 100; k++) f();
        n += 100;
      }
      return n / ((performance.now() - t0) / 1000);
    };
    const neTau = rate(() => rnea(nr, q, qd, qdd, true));
    const kernel = inverseDynamicsKernel(nr);
    const tauOut = new Float64Array(6);
    const kernelTau = rate(() => kernel(q, qd, qdd, tauOut));
    const model = newtonEulerModel(nr);
    const out = new Float64Array(6);
    const neFd = rate(() => model.forward(q, qd, qdd, out));
    const f = (x: number) => Math.round(x).toLocaleString('en');
    return [
      'generated C for the PUMA 560 (numeric, gcc -O2) against the numeric Newton-Euler in TypeScript',
      `  tau: ${f(tauRate!)} evaluations/s (C)  vs  ${f(kernelTau)} (the recursion as straight-line JavaScript, codegen/numeric-kernels.ts: what the fit and the excitation log run): ${(tauRate! / kernelTau).toFixed(1)}x`,
      `       vs  ${f(neTau)} (TypeScript RNEA on doubles, the numeric check, in this process after the DAG runs above: V8's type feedback is shared with them): ${(tauRate! / neTau).toFixed(1)}x`,
      `  fd:  ${f(fdRate!)} evaluations/s (C)  vs  ${f(neFd)} (TypeScript, RNEA + composite-body M + Cholesky): ${(fdRate! / neFd).toFixed(1)}x`,
    ];
  } finally {
    rmSync(dir, { recursive: true, force: true });
  }
}

/**
 * A tree's generated C tau against its branch's (issue 21): two Panda arms on a torso
 * (tests/fixtures/urdf/dual-panda.urdf, imported whole) beside one Panda arm (panda.urdf to
 * panda_link7, the same arm), per call and per joint: operation counts, and the time per
 * call (gcc -O2) of the arm, of the arm called twice (each arm of the tree at its own state)
 * and of the tree, measured in one program, best of 9 runs of 0.2 s each, interleaved. Both
 * arms meet the same joint angles (glibc's sin and cos cost more beyond π/4).
 */
export function treeCodegenRates(urdfDir: string): string[] {
  const load = (file: string, tip?: string) =>
    parseRobotOrThrow(
      importUrdf(readFileSync(join(urdfDir, file), 'utf8'), tip ? { tip } : {}).doc,
    );
  const arm = load('panda.urdf', 'panda_link7');
  const tree = load('dual-panda.urdf');
  const dir = mkdtempSync(join(tmpdir(), 'dynagen-bench-c-'));
  try {
    for (const [name, robot] of [
      ['arm', arm],
      ['tree', tree],
    ] as const)
      writeFileSync(
        join(dir, `${name}.c`),
        generateCode(robot, { lang: 'c', name, functions: ['tau'], version: 'bench' }).files[0]!
          .content,
      );
    const v = (f: (i: number) => number) =>
      Array.from({ length: 14 }, (_, i) => f(i % 7).toFixed(6)).join(', ');
    writeFileSync(
      join(dir, 'main.c'),
      `#include <stdio.h>
#include <time.h>
void arm_tau(const double *q, const double *qd, const double *qdd, const double *p, double *tau);
void tree_tau(const double *q, const double *qd, const double *qdd, const double *p, double *tau);
static double now(void) { struct timespec t; clock_gettime(CLOCK_MONOTONIC, &t); return t.tv_sec + 1e-9 * t.tv_nsec; }
int main(void) {
  double q[14] = {${v((i) => 1.3 * Math.sin(1.7 * i + 0.4))}}, qd[14] = {${v((i) => 0.2 - 0.03 * i)}}, qdd[14] = {${v((i) => 1 - 0.2 * i)}}, out[14];
  volatile double sink = 0;
  double best[3] = {1e30, 1e30, 1e30};
  for (int r = 0; r < 9; r++)
    for (int mode = 0; mode < 3; mode++) {
      long count = 0; double t0 = now(), t;
      do {
        for (int k = 0; k < 1000; k++) {
          q[0] += 1e-9; q[7] += 1e-9;
          if (mode == 0) arm_tau(q, qd, qdd, 0, out);
          else if (mode == 1) { arm_tau(q, qd, qdd, 0, out); arm_tau(q + 7, qd + 7, qdd + 7, 0, out + 7); }
          else tree_tau(q, qd, qdd, 0, out);
          sink += out[0];
        }
        count += 1000; t = now();
      } while (t - t0 < 0.2);
      if (1e9 * (t - t0) / count < best[mode]) best[mode] = 1e9 * (t - t0) / count;
    }
  printf("%.1f %.1f %.1f\\n", best[0], best[1], best[2]);
  return sink == 12345.0;
}
`,
    );
    execFileSync('gcc', ['-std=gnu99', '-O2', '-o', 'bench', 'main.c', 'arm.c', 'tree.c', '-lm'], {
      cwd: dir,
    });
    const [one, twice, whole] = execFileSync(join(dir, 'bench'), { encoding: 'utf8' })
      .trim()
      .split(' ')
      .map(Number) as [number, number, number];
    const ops = (robot: typeof arm) => countOps(generatedFunctions(robot, ['tau']).outputs.tau);
    const [a, t] = [ops(arm), ops(tree)];
    return [
      'generated C tau of a tree (gcc -O2, numeric): two Panda arms on a torso against one arm',
      `  one Panda arm (panda.urdf to panda_link7, 7 joints)   ${a.mul} mul ${a.add} add ${a.trig} sin/cos  ${one.toFixed(0).padStart(4)} ns  ${(one / 7).toFixed(1)} ns/joint`,
      `  the arm called twice (14 joints)                       ${2 * a.mul} mul ${2 * a.add} add ${2 * a.trig} sin/cos  ${twice.toFixed(0).padStart(4)} ns  ${(twice / 14).toFixed(1)} ns/joint`,
      `  the tree (dual-panda.urdf imported whole, 14 joints)   ${t.mul} mul ${t.add} add ${t.trig} sin/cos  ${whole.toFixed(0).padStart(4)} ns  ${(whole / 14).toFixed(1)} ns/joint`,
      `  (target: the tree's cost per joint no more than the single arm's: operations ${(t.mul + t.add) / 14 <= (a.mul + a.add) / 7 ? 'meet' : 'MISS'} it (${((t.mul + t.add) / 14 / ((a.mul + a.add) / 7)).toFixed(2)}x); time ${(whole / twice).toFixed(2)}x the arm called twice, ${(whole / 14 / (one / 7)).toFixed(2)}x the arm's per joint)`,
    ];
  } finally {
    rmSync(dir, { recursive: true, force: true });
  }
}
