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
import { newtonEulerModel } from '../src/numeric/forward-model';
import { rnea } from '../src/numeric/newton-euler';
import { numericRobot } from '../src/numeric/numeric-robot';
import { parseRobotOrThrow } from '../src/robot/parse';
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
      const g = generatedFunctions(parseRobotOrThrow(c.doc), FUNCTION_NAMES, { params });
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
    const model = newtonEulerModel(nr);
    const out = new Float64Array(6);
    const neFd = rate(() => model.forward(q, qd, qdd, out));
    const f = (x: number) => Math.round(x).toLocaleString('en');
    return [
      'generated C for the PUMA 560 (numeric, gcc -O2) against the numeric Newton-Euler in TypeScript',
      `  tau: ${f(tauRate!)} evaluations/s (C)  vs  ${f(neTau)} (TypeScript RNEA): ${(tauRate! / neTau).toFixed(1)}x`,
      `  fd:  ${f(fdRate!)} evaluations/s (C)  vs  ${f(neFd)} (TypeScript, n+1 RNEA + Cholesky): ${(fdRate! / neFd).toFixed(1)}x`,
    ];
  } finally {
    rmSync(dir, { recursive: true, force: true });
  }
}
