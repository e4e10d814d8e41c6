/**
 * The generated derivatives' speed (issues 22 and 32): C of the UR5 and the Panda (the fixture
 * URDFs, tests/fixtures/urdf; the Panda to panda_hand, fingers locked, as the Pinocchio
 * fixtures): tau, fd, tau_derivatives and fd_derivatives per call, best of 7 runs of 0.2 s each
 * with q moving so that nothing is hoisted. Beside them, in the same run and compiled with the
 * same flags, Pinocchio's C++ computeRNEADerivatives and computeABADerivatives (the headers of
 * the `pin` wheel that DYNAGEN_PYTHON, or python3, imports); at -O2 for any x86-64, and at
 * -O3 -march=native for this machine's own instructions (FMA, AVX2).
 *
 *   npx tsx bench/derivatives.ts   (also part of npm run bench)
 */
import { execFileSync } from 'node:child_process';
import { mkdtempSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';
import type { FunctionName } from '../src/codegen/functions';
import { generateCode } from '../src/codegen/generate';
import { parseRobotOrThrow } from '../src/robot/parse';
import { importUrdf } from '../src/urdf/urdf-import';
import { runPinocchioCpp, timer } from './pinocchio-cpp';

const FUNCTIONS: FunctionName[] = ['tau', 'fd', 'dtau', 'dfd'];

const TARGETS: Record<string, { dtau: number; dfd: number }> = {
  ur5: { dtau: 1.2, dfd: 1.5 },
  panda: { dtau: 1.4, dfd: 1.8 },
};

function timeC(dir: string, id: string, n: number, flags: readonly string[]): number[] {
  const v = (f: (i: number) => number) =>
    Array.from({ length: n }, (_, i) => f(i).toFixed(6)).join(', ');
  const nn = n * n;
  writeFileSync(
    join(dir, 'main.c'),
    `#include <stdio.h>
#include <time.h>
#include "${id}.h"
static double now(void) { struct timespec t; clock_gettime(CLOCK_MONOTONIC, &t); return t.tv_sec + 1e-9 * t.tv_nsec; }
int main(void) {
  double q[${n}] = {${v((i) => 1.1 * Math.sin(1.7 * i + 0.4))}}, qd[${n}] = {${v((i) => 0.3 - 0.07 * i)}};
  double qdd[${n}] = {${v((i) => 1 - 0.2 * i)}}, tau[${n}] = {${v((i) => 2 - 0.5 * i)}};
  double v[${n}], a[${nn}], b[${nn}], c[${nn}];
  volatile double sink = 0;
  double best[4] = {1e30, 1e30, 1e30, 1e30};
  for (int r = 0; r < 7; r++)
    for (int mode = 0; mode < 4; mode++) {
      long count = 0; double t0 = now(), t;
      do {
        for (int k = 0; k < 200; k++) {
          q[0] += 1e-9;
          if (mode == 0) { ${id}_tau(q, qd, qdd, 0, v); sink += v[0]; }
          else if (mode == 1) { ${id}_fd(q, qd, tau, 0, v); sink += v[0]; }
          else if (mode == 2) { ${id}_tau_derivatives(q, qd, qdd, 0, a, b); sink += a[0] + b[${nn - 1}]; }
          else { ${id}_fd_derivatives(q, qd, tau, 0, a, b, c); sink += a[0] + b[${nn - 1}] + c[0]; }
        }
        count += 200; t = now();
      } while (t - t0 < 0.2);
      if (1e9 * (t - t0) / count < best[mode]) best[mode] = 1e9 * (t - t0) / count;
    }
  printf("%.1f %.1f %.1f %.1f\\n", best[0], best[1], best[2], best[3]);
  return sink == 12345.0;
}
`,
  );
  execFileSync('gcc', ['-std=gnu99', ...flags, '-o', 'bench', 'main.c', `${id}.c`, '-lm'], {
    cwd: dir,
  });
  return execFileSync(join(dir, 'bench'), { encoding: 'utf8' }).trim().split(' ').map(Number);
}

/**
 * Pinocchio's C++ computeRNEADerivatives and computeABADerivatives on the same robot (its model
 * from its own reading of the URDF, `lock`ed joints at 0), compiled with the same `flags` as
 * the generated C: ns per call, or why there are none.
 */
function pinocchioDerivatives(
  dir: string,
  urdfPath: string,
  lock: readonly string[],
  n: number,
  flags: readonly string[],
): { rnea: number; aba: number } | string {
  const v = (f: (i: number) => number) =>
    Array.from({ length: n }, (_, i) => f(i).toFixed(6)).join(', ');
  const out = runPinocchioCpp(
    dir,
    urdfPath,
    { lock },
    `#include <cstdio>
#include "model.hpp"
#include <pinocchio/algorithm/rnea-derivatives.hpp>
#include <pinocchio/algorithm/aba-derivatives.hpp>
${timer('q[0] += 1e-9', 200)}
int main() {
  const pinocchio::Model m = robotModel();
  pinocchio::Data d(m);
  double q0[] = {${v((i) => 1.1 * Math.sin(1.7 * i + 0.4))}}, v0[] = {${v((i) => 0.3 - 0.07 * i)}};
  double a0[] = {${v((i) => 1 - 0.2 * i)}}, t0[] = {${v((i) => 2 - 0.5 * i)}};
  Eigen::VectorXd q(m.nq), v(m.nv), a(m.nv), tau(m.nv);
  for (int i = 0; i < m.nq; i++) { q[i] = q0[i]; v[i] = v0[i]; a[i] = a0[i]; tau[i] = t0[i]; }
  volatile double sink = 0;
  double x, y;
  BEST(x, (pinocchio::computeRNEADerivatives(m, d, q, v, a), sink += d.dtau_dq(0, 0) + d.dtau_dv(1, 1)));
  BEST(y, (pinocchio::computeABADerivatives(m, d, q, v, tau), sink += d.ddq_dq(0, 0) + d.Minv(1, 1)));
  std::printf("%.1f %.1f\\n", x, y);
  return sink == 12345.0;
}
`,
    flags,
  );
  if (typeof out === 'string') return out;
  return { rnea: out[0]!, aba: out[1]! };
}

/** The compilers' settings timed: the default, and the machine's own instructions (FMA, AVX). */
const FLAGS: readonly (readonly string[])[] = [['-O2'], ['-O3', '-march=native']];

export function derivativeRates(urdfDir: string): string[] {
  const dir = mkdtempSync(join(tmpdir(), 'dynagen-bench-d-'));
  const robots = [
    { id: 'ur5', label: 'UR5 (ur5_robot.urdf, 6 joints)', file: 'ur5_robot.urdf', lock: [] },
    {
      id: 'panda',
      label: 'Panda (panda.urdf to panda_hand, 7 joints)',
      file: 'panda.urdf',
      tip: 'panda_hand',
      lock: ['panda_finger_joint1', 'panda_finger_joint2'],
    },
  ] as const;
  const us = (ns: number) => `${(ns / 1000).toFixed(2)} µs`;
  const lines = [
    "derivatives of the dynamics, generated C (numeric), per call, beside Pinocchio's C++ compiled alike in the same run",
  ];
  try {
    for (const r of robots) {
      const text = readFileSync(join(urdfDir, r.file), 'utf8');
      const robot = parseRobotOrThrow(importUrdf(text, 'tip' in r ? { tip: r.tip } : {}).doc);
      const code = generateCode(robot, {
        lang: 'c',
        name: r.id,
        functions: FUNCTIONS,
        split: true,
        version: 'bench',
      });
      for (const f of code.files) writeFileSync(join(dir, f.name), f.content);
      const c = code.counts;
      const ops = (f: string) => `${c[f]!.mul + c[f]!.add} ops`;
      lines.push(
        `  ${r.label}: tau ${ops('tau')}, fd ${ops('fd')}, dtau ${ops('dtau')}, dfd ${ops('dfd')}`,
      );
      const n = robot.links.length;
      const t = TARGETS[r.id]!;
      for (const flags of FLAGS) {
        const [tau, fd, dtau, dfd] = timeC(dir, r.id, n, flags) as [number, number, number, number];
        const pin = pinocchioDerivatives(dir, join(urdfDir, r.file), r.lock, n, flags);
        const ratio = (p: number, g: number) =>
          `${(p / g).toFixed(1)}x${p / g >= 3 ? '' : ' (target >= 3x: MISSES)'}`;
        lines.push(
          `    ${flags.join(' ')}: tau ${us(tau)}  fd ${us(fd)}  dtau ${us(dtau)} (target <= ${t.dtau} µs: ${dtau / 1000 <= t.dtau ? 'meets' : 'MISSES'})  dfd ${us(dfd)} (target <= ${t.dfd} µs: ${dfd / 1000 <= t.dfd ? 'meets' : 'MISSES'})`,
          typeof pin === 'string'
            ? `      Pinocchio: not measured: ${pin}`
            : `      Pinocchio: computeRNEADerivatives ${us(pin.rnea)} (${ratio(pin.rnea, dtau)}), computeABADerivatives ${us(pin.aba)} (${ratio(pin.aba, dfd)})`,
        );
      }
    }
  } finally {
    rmSync(dir, { recursive: true, force: true });
  }
  return lines;
}

if (process.argv[1] === fileURLToPath(import.meta.url))
  for (const line of derivativeRates(join(import.meta.dirname, '..', 'tests', 'fixtures', 'urdf')))
    console.log(line);
