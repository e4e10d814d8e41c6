/**
 * The generated derivatives' speed (issue 22): C of the UR5 and the Panda (the fixture
 * URDFs, tests/fixtures/urdf; the Panda to panda_hand, fingers locked, as the Pinocchio
 * fixtures), at -O2 and -O3: tau, fd, tau_derivatives and fd_derivatives per call, best of
 * 7 runs of 0.2 s each with q moving so that nothing is hoisted. Beside them, Pinocchio's
 * computeRNEADerivatives and computeABADerivatives: measured in this run through its Python
 * bindings when `pin` is importable by DYNAGEN_PYTHON (or python3) — which adds the binding's
 * call overhead — and the issue's C++ figures from the same machine.
 *
 *   npx tsx bench/derivatives.ts   (also part of npm run bench)
 */
import { execFileSync, spawnSync } from 'node:child_process';
import { mkdtempSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';
import type { FunctionName } from '../src/codegen/functions';
import { generateCode } from '../src/codegen/generate';
import { parseRobotOrThrow } from '../src/robot/parse';
import { importUrdf } from '../src/urdf/urdf-import';

const FUNCTIONS: FunctionName[] = ['tau', 'fd', 'dtau', 'dfd'];

/** Pinocchio 3.x C++ at -O3 on this machine, as issue 22 gives them (µs per call). */
const PINOCCHIO_CPP: Record<string, { rnea: number; aba: number }> = {
  ur5: { rnea: 3.6, aba: 4.4 },
  panda: { rnea: 4.1, aba: 5.4 },
};
const TARGETS: Record<string, { dtau: number; dfd: number }> = {
  ur5: { dtau: 1.2, dfd: 1.5 },
  panda: { dtau: 1.4, dfd: 1.8 },
};

function timeC(dir: string, id: string, n: number, flag: string): number[] {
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
  execFileSync('gcc', ['-std=gnu99', flag, '-o', 'bench', 'main.c', `${id}.c`, '-lm'], {
    cwd: dir,
  });
  return execFileSync(join(dir, 'bench'), { encoding: 'utf8' }).trim().split(' ').map(Number);
}

/** Pinocchio through Python, µs per call (best of 5 × 2,000 calls), or undefined. */
function pinocchioPython(
  urdfDir: string,
): Record<string, { rnea: number; aba: number }> | undefined {
  const python = process.env.DYNAGEN_PYTHON ?? 'python3';
  const script = `
import json, time, numpy as np, pinocchio as pin
def model(f, locked):
    m = pin.buildModelFromUrdf(f)
    if locked:
        m = pin.buildReducedModel(m, [m.getJointId(j) for j in locked], pin.neutral(m))
    return m
out = {}
for name, f, locked in (("ur5", "ur5_robot.urdf", []), ("panda", "panda.urdf", ["panda_finger_joint1", "panda_finger_joint2"])):
    m = model(${JSON.stringify(urdfDir)} + "/" + f, locked); d = m.createData()
    q = np.sin(np.arange(m.nq) * 1.7 + 0.4); v = 0.3 - 0.07 * np.arange(m.nv); a = 1 - 0.2 * np.arange(m.nv)
    tau = pin.rnea(m, d, q, v, a)
    def best(f):
        t = []
        for _ in range(5):
            t0 = time.perf_counter()
            for _ in range(2000): f()
            t.append((time.perf_counter() - t0) / 2000 * 1e6)
        return min(t)
    out[name] = {"rnea": best(lambda: pin.computeRNEADerivatives(m, d, q, v, a)),
                 "aba": best(lambda: pin.computeABADerivatives(m, d, q, v, tau)),
                 "empty": best(lambda: None)}
print(json.dumps(out))
`;
  const r = spawnSync(python, ['-c', script], { encoding: 'utf8' });
  if (r.status !== 0) return undefined;
  return JSON.parse(r.stdout) as Record<string, { rnea: number; aba: number }>;
}

export function derivativeRates(urdfDir: string): string[] {
  const dir = mkdtempSync(join(tmpdir(), 'dynagen-bench-d-'));
  const robots = [
    [
      'ur5',
      'UR5 (ur5_robot.urdf, 6 joints)',
      parseRobotOrThrow(importUrdf(readFileSync(join(urdfDir, 'ur5_robot.urdf'), 'utf8')).doc),
    ],
    [
      'panda',
      'Panda (panda.urdf to panda_hand, 7 joints)',
      parseRobotOrThrow(
        importUrdf(readFileSync(join(urdfDir, 'panda.urdf'), 'utf8'), { tip: 'panda_hand' }).doc,
      ),
    ],
  ] as const;
  const pin = pinocchioPython(urdfDir);
  const us = (ns: number) => `${(ns / 1000).toFixed(2)} µs`;
  const lines = [
    'derivatives of the dynamics, generated C (numeric), per call; Pinocchio beside them',
  ];
  try {
    for (const [id, label, robot] of robots) {
      const code = generateCode(robot, {
        lang: 'c',
        name: id,
        functions: FUNCTIONS,
        split: true,
        version: 'bench',
      });
      for (const f of code.files) writeFileSync(join(dir, f.name), f.content);
      const c = code.counts;
      const ops = (f: string) => `${c[f]!.mul + c[f]!.add} ops`;
      lines.push(
        `  ${label}: tau ${ops('tau')}, fd ${ops('fd')}, dtau ${ops('dtau')}, dfd ${ops('dfd')}`,
      );
      const n = robot.links.length;
      for (const flag of ['-O2', '-O3']) {
        const [tau, fd, dtau, dfd] = timeC(dir, id, n, flag) as [number, number, number, number];
        const t = TARGETS[id]!;
        lines.push(
          `    gcc ${flag}: tau ${us(tau)}  fd ${us(fd)}  dtau ${us(dtau)} (target <= ${t.dtau} µs: ${dtau / 1000 <= t.dtau ? 'meets' : 'MISSES'})  dfd ${us(dfd)} (target <= ${t.dfd} µs: ${dfd / 1000 <= t.dfd ? 'meets' : 'MISSES'})`,
        );
        if (flag === '-O2') {
          const p = PINOCCHIO_CPP[id]!;
          lines.push(
            `    Pinocchio C++ (issue 22's figures): computeRNEADerivatives ${p.rnea} µs (${(p.rnea / (dtau / 1000)).toFixed(1)}x), computeABADerivatives ${p.aba} µs (${(p.aba / (dfd / 1000)).toFixed(1)}x)`,
          );
          const m = pin?.[id] as { rnea: number; aba: number; empty: number } | undefined;
          lines.push(
            m
              ? `    Pinocchio in this run, through Python (an empty call costs ${m.empty.toFixed(2)} µs): computeRNEADerivatives ${m.rnea.toFixed(2)} µs, computeABADerivatives ${m.aba.toFixed(2)} µs`
              : '    Pinocchio in this run: not measured (pin is not importable; DYNAGEN_PYTHON names a python that has it)',
          );
        }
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
