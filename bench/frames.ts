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
import { execFileSync, spawnSync } from 'node:child_process';
import { mkdtempSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { generateCode } from '../src/codegen/generate';
import { parseRobotOrThrow } from '../src/robot/parse';
import { importUrdf } from '../src/urdf/urdf-import';

const FRAME = 'panda_hand_tcp';

/** The Panda (to panda_hand, fingers locked) as C++ building a pinocchio::Model, from Python. */
const MODEL_SCRIPT = `
import sys, pinocchio as pin
m = pin.buildModelFromUrdf(sys.argv[1])
m = pin.buildReducedModel(m, [m.getJointId(j) for j in ("panda_finger_joint1", "panda_finger_joint2")], pin.neutral(m))
f = lambda x: "%.17g" % x
def se3(M):
    R, p = M.rotation, M.translation
    return ("[] { pinocchio::SE3 M; M.rotation() << " + ", ".join(f(R[i, j]) for i in range(3) for j in range(3))
            + "; M.translation() << " + ", ".join(f(x) for x in p) + "; return M; }()")
out = ["#include <pinocchio/multibody.hpp>", "inline pinocchio::Model pandaModel() {", "  pinocchio::Model m;"]
for i in range(1, m.njoints):
    j = m.joints[i]
    kind = j.shortname()
    assert kind in ("JointModelRX", "JointModelRY", "JointModelRZ"), kind
    I = m.inertias[i]
    out.append("  { auto id = m.addJoint(%d, pinocchio::%s(), %s, \\"%s\\");" % (m.parents[i], kind, se3(m.jointPlacements[i]), m.names[i]))
    out.append("    Eigen::Matrix3d I; I << %s;" % ", ".join(f(I.inertia[a, b]) for a in range(3) for b in range(3)))
    out.append("    m.appendBodyToJoint(id, pinocchio::Inertia(%s, Eigen::Vector3d(%s), I)); }" % (f(I.mass), ", ".join(f(x) for x in I.lever)))
fr = m.frames[m.getFrameId("${FRAME}")]
out.append("  m.addFrame(pinocchio::Frame(\\"${FRAME}\\", %d, %s, pinocchio::OP_FRAME));" % (fr.parentJoint, se3(fr.placement)))
out += ["  return m;", "}"]
print("\\n".join(out))
import os
d = os.path.dirname(pin.__file__)
while d != "/" and not os.path.isdir(os.path.join(d, "include", "pinocchio")):
    d = os.path.dirname(d)
print("// prefix " + d)
`;

const TIMER = `
#include <time.h>
static double now(void) { struct timespec t; clock_gettime(CLOCK_MONOTONIC, &t); return t.tv_sec + 1e-9 * t.tv_nsec; }
/* best ns per call of body(mode) over 7 runs of 0.2 s */
#define BEST(result, body) do { result = 1e30; for (int r = 0; r < 7; r++) { long count = 0; double t0 = now(), t; \\
  do { for (int k = 0; k < 200; k++) { q[0] += 1e-9; body; } count += 200; t = now(); } while (t - t0 < 0.2); \\
  if (1e9 * (t - t0) / count < result) result = 1e9 * (t - t0) / count; } } while (0)
`;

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
  const python = process.env.DYNAGEN_PYTHON ?? 'python3';
  const made = spawnSync(python, ['-c', MODEL_SCRIPT, urdfPath], { encoding: 'utf8' });
  if (made.status !== 0) return 'pin is not importable (DYNAGEN_PYTHON names a python that has it)';
  const prefix = /prefix (.*)$/m.exec(made.stdout)![1]!;
  writeFileSync(join(dir, 'model.hpp'), made.stdout);
  writeFileSync(
    join(dir, 'pin.cpp'),
    `#include <cstdio>
#include "model.hpp"
#include <pinocchio/algorithm/kinematics.hpp>
#include <pinocchio/algorithm/frames.hpp>
#include <pinocchio/algorithm/jacobian.hpp>
#include <pinocchio/algorithm/aba.hpp>
${TIMER}
int main() {
  const pinocchio::Model m = pandaModel();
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
  const cc = spawnSync(
    'g++',
    [
      '-std=c++17',
      '-O2',
      '-DNDEBUG',
      '-DBOOST_MPL_LIMIT_LIST_SIZE=30',
      '-DBOOST_MPL_LIMIT_VECTOR_SIZE=30',
      '-DBOOST_MPL_CFG_NO_PREPROCESSED_HEADERS',
      `-I${join(prefix, 'include')}`,
      '-I/usr/include/eigen3',
      '-o',
      'pin',
      'pin.cpp',
      `-L${join(prefix, 'lib')}`,
      `-Wl,-rpath,${join(prefix, 'lib')}`,
      '-lpinocchio_default',
    ],
    { cwd: dir, encoding: 'utf8' },
  );
  if (cc.status !== 0)
    return `Pinocchio's C++ did not compile: ${cc.stderr.split('\n').find((l) => l.includes('error')) ?? cc.stderr.slice(0, 200)}`;
  const [fkJ, lambda] = execFileSync(join(dir, 'pin'), { encoding: 'utf8' })
    .trim()
    .split(' ')
    .map(Number) as [number, number];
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
