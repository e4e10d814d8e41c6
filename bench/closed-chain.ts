/**
 * Closed chains' speed (issue 33): the Delta robot of examples/loops (12 joints of which 3
 * actuated, three ball-joint loops: 9 rows), its constrained forward dynamics as generated C
 * (NAME_constrained_fd, gcc -O2) beside Pinocchio's C++ constraintDynamics with the same three
 * RigidConstraintModel CONTACT_3D in the same run (default ProximalSettings: one exact
 * Cholesky solve, as the loops are independent), best of 7 runs of 0.2 s with q moving; the
 * issue's target is >= 3x. And the JavaScript side `simulate` runs: an RK4 step of
 * numeric/closed-chain-model.ts on the generated kernels (Newton closing the loops, then the
 * constrained equations; the issue's target for the page: >= 1 kHz), and a call of the
 * generated JavaScript module's constrained_fd. Pinocchio's model is its own reading of the open
 * tree's URDF (dynagen's export, the loops left out), compiled against the headers and
 * libraries of the `pin` wheel that DYNAGEN_PYTHON (or python3) imports.
 *
 *   npx tsx bench/closed-chain.ts   (also part of npm run bench)
 */
import { execFileSync } from 'node:child_process';
import { mkdtempSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { fileURLToPath, pathToFileURL } from 'node:url';
import { generateCode } from '../src/codegen/generate';
import { closedChainOf, closedChainState } from '../src/numeric/closed-chain';
import { closedChainModel } from '../src/numeric/closed-chain-model';
import { instantiateClosedChainKernel } from '../src/numeric/closed-chain-kernel';
import { closedChainSpec } from '../src/codegen/closed-chain-spec';
import { simulate } from '../src/numeric/simulate';
import { parseRobotOrThrow } from '../src/robot/parse';
import type { RobotModel } from '../src/robot/types';
import { exportUrdf } from '../src/urdf/urdf-export';
import { runPinocchioCpp, timer } from './pinocchio-cpp';

const TIMER = timer('q[3] += 1e-12', 100);
const list = (x: readonly number[]) => x.map((v) => v.toPrecision(17)).join(', ');

export async function closedChainRates(examplesDir: string): Promise<string[]> {
  const doc = JSON.parse(readFileSync(join(examplesDir, 'loops', 'delta.json'), 'utf8')) as {
    links: Record<string, unknown>[];
    loops?: unknown;
  };
  const robot = parseRobotOrThrow(doc);
  const chain = closedChainOf(robot)!;
  const s = closedChainState(chain, [0.2, -0.1, 0.3], [0.5, -0.4, 0.3]);
  const tau = new Array<number>(chain.n).fill(0);
  chain.active.forEach((j, i) => (tau[j] = [1.2, -0.8, 0.5][i]!));
  const n = chain.n;
  const r = chain.rows.length;
  const lines = [
    `closed chains: the Delta robot (${n} joints, ${chain.active.length} actuated, ${r} loop rows)`,
  ];
  const dir = mkdtempSync(join(tmpdir(), 'dynagen-bench-loops-'));
  try {
    const code = generateCode(robot, { lang: 'c', name: 'robot', split: true, version: 'bench' });
    for (const f of code.files) writeFileSync(join(dir, f.name), f.content);
    writeFileSync(
      join(dir, 'gen.c'),
      `#include <stdio.h>
#include "robot.h"
${TIMER}
int main(void) {
  double q[${n}] = {${list(s.q)}}, v[${n}] = {${list(s.qd)}}, tau[${n}] = {${list(tau)}};
  double gains[2] = {0, 0}, qdd[${n}], lambda[${r}];
  volatile double sink = 0;
  double x;
  BEST(x, (robot_constrained_fd(q, v, tau, gains, 0, qdd, lambda), sink += qdd[4]));
  printf("%.1f\\n", x);
  return sink == 12345.0;
}
`,
    );
    execFileSync('gcc', ['-std=gnu99', '-O2', '-c', 'robot.c'], { cwd: dir });
    execFileSync('gcc', ['-std=gnu99', '-O2', '-o', 'gen', 'gen.c', 'robot.o', '-lm'], {
      cwd: dir,
    });
    const gen = Number(execFileSync(join(dir, 'gen'), { encoding: 'utf8' }).trim());
    lines.push(
      `  generated C constrained_fd: ${(gen / 1000).toFixed(3)} µs (${code.counts.constrained_fd!.mul + code.counts.constrained_fd!.add} operations)`,
    );
    const pin = pinocchioConstraintDynamics(dir, robot, s.q, s.qd, tau);
    if (typeof pin === 'string') lines.push(`  Pinocchio: not measured: ${pin}`);
    else {
      const ratio = pin / gen;
      lines.push(
        `  Pinocchio constraintDynamics: ${(pin / 1000).toFixed(3)} µs (${ratio.toFixed(1)}x${ratio >= 3 ? '' : ': target >= 3x MISSES'})`,
      );
    }
    // JavaScript: the reduced equations as simulate runs them, and the generated module
    const model = closedChainModel(
      chain,
      instantiateClosedChainKernel(chain, closedChainSpec(robot, chain.rows)),
    );
    const steps = 2000;
    const t0 = performance.now();
    simulate(
      model,
      [0.2, -0.1, 0.3],
      [0.5, -0.4, 0.3],
      { dt: 1e-3, torque: 'gravity', integrator: 'rk4' },
      steps * 1e-3,
      steps,
    );
    const perStep = (performance.now() - t0) / steps;
    const js = generateCode(robot, { lang: 'js', name: 'robot', version: 'bench' });
    const file = join(dir, 'robot.mjs');
    writeFileSync(file, js.files.find((f) => f.name.endsWith('.js'))!.content);
    const m = (await import(pathToFileURL(file).href)) as Record<
      string,
      (...a: unknown[]) => unknown
    >;
    const q = Float64Array.from(s.q);
    const v = Float64Array.from(s.qd);
    const t = Float64Array.from(tau);
    const calls = 20000;
    const t1 = performance.now();
    for (let k = 0; k < calls; k++) {
      q[3] = q[3]! + 1e-12;
      m.constrained_fd!(q, v, t, [0, 0], []);
    }
    const perCall = ((performance.now() - t1) / calls) * 1000;
    lines.push(
      `  JavaScript: simulate's RK4 step (Newton closing the loops, the constrained equations, both generated kernels) ${(perStep * 1000).toFixed(0)} µs (${(1000 / perStep).toFixed(0)} steps/s); generated constrained_fd ${perCall.toFixed(1)} µs per call (an RK4 step: four)`,
    );
  } finally {
    rmSync(dir, { recursive: true, force: true });
  }
  return lines;
}

/** Pinocchio's constraintDynamics on the open tree's URDF with the loops as CONTACT_3D (ns). */
function pinocchioConstraintDynamics(
  dir: string,
  robot: RobotModel,
  q: readonly number[],
  v: readonly number[],
  tau: readonly number[],
): number | string {
  // (limits on every joint: revolute joints in the URDF, not continuous ones, whose q in
  // Pinocchio is (cos, sin))
  const open = {
    ...robot,
    links: robot.links.map((l) => ({
      ...l,
      actuated: true,
      limits: l.limits ?? ([-10, 10] as const),
    })),
  };
  delete (open as { loops?: unknown }).loops;
  const urdf = join(dir, 'delta.urdf');
  writeFileSync(urdf, exportUrdf(open));
  // export names link i's joint "joint<i+1>": the loops' frames by their links and offsets
  const frames = new Map((robot.frames ?? []).map((f) => [f.name, f]));
  const contacts = robot.loops!.map((loop) => {
    const [a, b] = loop.frames.map((name) => {
      const f = frames.get(name)!;
      return { joint: `joint${f.link + 1}`, xyz: f.xyz.map((x) => Number(x.source)) };
    });
    const se3 = (p: number[]) =>
      `pinocchio::SE3(Eigen::Matrix3d::Identity(), Eigen::Vector3d(${list(p)}))`;
    return `cms.push_back(pinocchio::RigidConstraintModel(pinocchio::CONTACT_3D, m, m.getJointId("${a!.joint}"), ${se3(a!.xyz)}, m.getJointId("${b!.joint}"), ${se3(b!.xyz)}, pinocchio::LOCAL));`;
  });
  const out = runPinocchioCpp(
    dir,
    urdf,
    {},
    `#include <cstdio>
#include "model.hpp"
#include <pinocchio/algorithm/constrained-dynamics.hpp>
${TIMER}
int main() {
  const pinocchio::Model m = robotModel();
  pinocchio::Data d(m);
  PINOCCHIO_STD_VECTOR_WITH_EIGEN_ALLOCATOR(pinocchio::RigidConstraintModel) cms;
  ${contacts.join('\n  ')}
  PINOCCHIO_STD_VECTOR_WITH_EIGEN_ALLOCATOR(pinocchio::RigidConstraintData) cds;
  for (const auto & c : cms) cds.push_back(pinocchio::RigidConstraintData(c));
  pinocchio::initConstraintDynamics(m, d, cms, cds);
  pinocchio::ProximalSettings prox;
  // dynagen's joint k is Pinocchio's joint "joint<k>": its q index
  double q0[] = {${list(q)}}, v0[] = {${list(v)}}, t0[] = {${list(tau)}};
  Eigen::VectorXd q(m.nq), v(m.nv), tau(m.nv);
  for (int k = 0; k < ${q.length}; k++) {
    int i = m.idx_qs[m.getJointId("joint" + std::to_string(k + 1))];
    q[i] = q0[k]; v[i] = v0[k]; tau[i] = t0[k];
  }
  volatile double sink = 0;
  double x;
  BEST(x, (pinocchio::constraintDynamics(m, d, q, v, tau, cms, cds, prox), sink += d.ddq[4]));
  std::printf("%.1f\\n", x);
  return sink == 12345.0;
}
`,
  );
  return typeof out === 'string' ? out : out[0]!;
}

if (process.argv[1] === fileURLToPath(import.meta.url))
  for (const line of await closedChainRates(join(import.meta.dirname, '..', 'examples')))
    console.log(line);
