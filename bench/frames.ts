/**
 * The frame functions' speed (issue 31): the Panda hand's pose and 6 × 7 Jacobian, and its
 * operational-space inertia Λ, as generated C (gcc -O2) beside Pinocchio's C++ in the same run
 * (forwardKinematics + computeFrameJacobian; computeMinverse + computeFrameJacobian and
 * (J M⁻¹ Jᵀ)⁻¹ by Eigen's LLT), best of 7 runs of 0.2 s each with q moving. Pinocchio's C++ is
 * compiled against the headers and libraries of the `pin` wheel (cmeel) that DYNAGEN_PYTHON
 * (or python3) imports, its model built in code from Pinocchio's own reading of panda.urdf;
 * without `pin` the Pinocchio side is not measured.
 *
 *   npx tsx bench/frames.ts   (also part of npm run bench)
 */
import { execFileSync } from 'node:child_process';
import { mkdtempSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { generateCode } from '../src/codegen/generate';
import { parseRobotOrThrow } from '../src/robot/parse';
import { importUrdf } from '../src/urdf/urdf-import';
import { runPinocchioCpp, timer } from './pinocchio-cpp';

const FRAME = 'panda_hand_tcp';

const TIMER = timer('q[0] += 1e-9', 200);

const Q0 = (n: number) =>
  Array.from({ length: n }, (_, i) => (1.1 * Math.sin(1.7 * i + 0.4)).toFixed(6)).join(', ');

function generatedC(dir: string, urdf: string): { fkJ: number; lambda: number; ops: string } {
  const robot = parseRobotOrThrow(importUrdf(urdf, { tip: 'panda_hand' }).doc);
  const code = generateCode(robot, {
    lang: 'c',
    name: 'panda',
    functions: ['fk', 'jacobian', 'lambda'],
    frames: [FRAME],
    split: true,
    version: 'bench',
  });
  for (const f of code.files) writeFileSync(join(dir, f.name), f.content);
  const n = robot.links.length;
  writeFileSync(
    join(dir, 'gen.c'),
    `#include <stdio.h>
#include "panda.h"
${TIMER}
int main(void) {
  double q[${n}] = {${Q0(n)}}, R[9], pos[3], J[${6 * n}], L[36];
  volatile double sink = 0;
  double a, b;
  BEST(a, (panda_fk_${FRAME}(q, 0, R, pos), panda_jacobian_${FRAME}(q, 0, J), sink += R[0] + pos[2] + J[3]));
  BEST(b, (panda_lambda_${FRAME}(q, 0, L), sink += L[7]));
  printf("%.1f %.1f\\n", a, b);
  return sink == 12345.0;
}
`,
  );
  execFileSync('gcc', ['-std=gnu99', '-O2', '-o', 'gen', 'gen.c', 'panda.c', '-lm'], { cwd: dir });
  const [fkJ, lambda] = execFileSync(join(dir, 'gen'), { encoding: 'utf8' })
    .trim()
    .split(' ')
    .map(Number) as [number, number];
  const c = code.counts;
  const ops = (f: string) => c[f]!.mul + c[f]!.add;
  return {
    fkJ,
    lambda,
    ops: `fk ${ops(`fk_${FRAME}`)} + jacobian ${ops(`jacobian_${FRAME}`)} ops, lambda ${ops(`lambda_${FRAME}`)} ops`,
  };
}

function pinocchioCpp(dir: string, urdfPath: string): { fkJ: number; lambda: number } | string {
  const out = runPinocchioCpp(
    dir,
    urdfPath,
    { lock: ['panda_finger_joint1', 'panda_finger_joint2'], frame: FRAME },
    `#include <cstdio>
#include "model.hpp"
#include <pinocchio/algorithm/kinematics.hpp>
#include <pinocchio/algorithm/frames.hpp>
#include <pinocchio/algorithm/jacobian.hpp>
#include <pinocchio/algorithm/aba.hpp>
${TIMER}
int main() {
  const pinocchio::Model m = robotModel();
  pinocchio::Data d(m);
  const auto fid = m.getFrameId("${FRAME}");
  Eigen::VectorXd q(m.nq); double q0[] = {${Q0(7)}};
  for (int i = 0; i < m.nq; i++) q[i] = q0[i];
  Eigen::Matrix<double, 6, Eigen::Dynamic> J(6, m.nv); J.setZero();
  Eigen::Matrix<double, 6, 6> L;
  volatile double sink = 0;
  double a, b;
  BEST(a, (pinocchio::forwardKinematics(m, d, q), pinocchio::computeFrameJacobian(m, d, q, fid, pinocchio::LOCAL_WORLD_ALIGNED, J),
           sink += d.oMi[7].translation()[0] + J(0, 3)));
  BEST(b, ({ pinocchio::computeMinverse(m, d, q);
             d.Minv.triangularView<Eigen::StrictlyLower>() = d.Minv.transpose().triangularView<Eigen::StrictlyLower>();
             J.setZero(); pinocchio::computeFrameJacobian(m, d, q, fid, pinocchio::LOCAL, J);
             const Eigen::Matrix<double, 6, 6> A = J * d.Minv * J.transpose();
             L = A.llt().solve(Eigen::Matrix<double, 6, 6>::Identity()); sink += L(1, 1); }));
  std::printf("%.1f %.1f\\n", a, b);
  return sink == 12345.0;
}
`,
  );
  if (typeof out === 'string') return out;
  const [fkJ, lambda] = out as [number, number];
  return { fkJ, lambda };
}

export function frameRates(urdfDir: string): string[] {
  const dir = mkdtempSync(join(tmpdir(), 'dynagen-bench-frames-'));
  const path = join(urdfDir, 'panda.urdf');
  const us = (ns: number) => `${(ns / 1000).toFixed(3)} µs`;
  try {
    const gen = generatedC(dir, readFileSync(path, 'utf8'));
    const pin = pinocchioCpp(dir, path);
    const lines = [
      `frames: the Panda's ${FRAME} (panda.urdf to panda_hand), generated C at -O2 (${gen.ops})`,
      `  pose + 6 x 7 Jacobian: ${us(gen.fkJ)}; Lambda (6 x 6): ${us(gen.lambda)}`,
    ];
    if (typeof pin === 'string') lines.push(`  Pinocchio C++ in this run: not measured: ${pin}`);
    else {
      const ratio = (p: number, g: number) =>
        `${(p / g).toFixed(1)}x, target >= 3x: ${p / g >= 3 ? 'meets' : 'MISSES'}`;
      lines.push(
        `  Pinocchio C++ -O2 in this run: forwardKinematics + computeFrameJacobian ${us(pin.fkJ)} (${ratio(pin.fkJ, gen.fkJ)})`,
        `  Pinocchio C++: computeMinverse + computeFrameJacobian + (J Minv J^T)^-1 by LLT ${us(pin.lambda)} (${ratio(pin.lambda, gen.lambda)})`,
      );
    }
    return lines;
  } finally {
    rmSync(dir, { recursive: true, force: true });
  }
}

if (process.argv[1] === fileURLToPath(import.meta.url))
  for (const line of frameRates(join(import.meta.dirname, '..', 'tests', 'fixtures', 'urdf')))
    console.log(line);
