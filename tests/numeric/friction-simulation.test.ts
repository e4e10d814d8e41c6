/**
 * Stiff joint friction in the simulation (numeric/simulate.ts, `implicit`): a URDF's joint
 * damping and Coulomb friction on light links must not blow a simulation up at the
 * default 1 ms step. Every fixture URDF and every example simulates 5 s from rest at a
 * random pose with τ = 0; the friction only takes energy out; the trajectory converges to
 * a fine-step solution of the same model (first order) as the step shrinks.
 */
import { readdirSync, readFileSync } from 'node:fs';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import { instantiate } from '../../src/numeric/compiled-dynamics';
import { simulationSpec } from '../../src/codegen/simulation-spec';
import { frictionOptions, numericRobot } from '../../src/numeric/numeric-robot';
import {
  chooseIntegrator,
  simulate,
  SimulationError,
  type SimulationOptions,
} from '../../src/numeric/simulate';
import { parseRobotOrThrow } from '../../src/robot/parse';
import type { RobotModel } from '../../src/robot/types';
import { importUrdf } from '../../src/urdf/urdf-import';
import { EXAMPLES_DIR, URDF_DIR, fixedBaseExamples } from '../helpers/paths';
import { couplingOf } from '../../src/model/coupling';
import { coupledFrictionOptions } from '../../src/numeric/coupled';
import { rng } from '../helpers/random';

/**
 * A random pose within the joint limits (or ±π, prismatic ±0.1 m); a coupled robot's
 * independent joints (issue 33).
 */
function pose(robot: RobotModel, seed: number): number[] {
  const r = rng(seed);
  const c = couplingOf(robot);
  const joints = c ? c.independent!.map((i) => robot.links[i]!) : robot.links;
  return joints.map((l) => {
    const [lo, hi] = l.limits ?? (l.type === 'P' ? [-0.1, 0.1] : [-Math.PI, Math.PI]);
    return lo + (hi - lo) * (0.1 + 0.8 * r());
  });
}

function optionsFor(robot: RobotModel, dt = 1e-3): SimulationOptions {
  const own = frictionOptions(numericRobot(robot));
  const c = couplingOf(robot);
  const f = c ? coupledFrictionOptions(c, own.friction, own.coulomb) : own;
  return {
    dt,
    torque: 'zero',
    integrator: chooseIntegrator('auto', f.friction, f.coulomb),
    ...f,
  };
}

const urdfRobots = readdirSync(URDF_DIR)
  .filter((f) => f.endsWith('.urdf'))
  .map((f) => {
    const text = readFileSync(join(URDF_DIR, f), 'utf8');
    const tip = f === 'panda.urdf' ? { tip: 'panda_hand' } : {};
    return [f, parseRobotOrThrow(importUrdf(text, tip).doc)] as const;
  });
const examples = fixedBaseExamples()
  .filter((f) => f.endsWith('.json'))
  .map(
    (f) => [f, parseRobotOrThrow(JSON.parse(readFileSync(join(EXAMPLES_DIR, f), 'utf8')))] as const,
  );

/** The xArm7-like case: a light wrist link (10⁻⁴ kg m²), damping 10 and Coulomb 1 N m. */
function stiffWrist(): RobotModel {
  const text = readFileSync(join(URDF_DIR, 'xarm7-like.urdf'), 'utf8').replace(
    /<dynamics damping="[^"]*" friction="[^"]*"\/>/g,
    '<dynamics damping="10" friction="1"/>',
  );
  return parseRobotOrThrow(importUrdf(text).doc);
}

describe('stiff joint friction', () => {
  it('the xArm7-like wrist (damping 10, Coulomb 1 on a 0.2 kg link): RK4 blows up at 1 ms, the implicit step does not', () => {
    const robot = stiffWrist();
    const model = instantiate(simulationSpec(robot));
    const q0 = pose(robot, 1);
    const zero = new Array<number>(robot.links.length).fill(0);
    const o = optionsFor(robot);
    expect(o.integrator).toBe('implicit');
    expect(() => simulate(model, q0, zero, { ...o, integrator: 'rk4' }, 0.1, 100)).toThrow(
      SimulationError,
    );
    const tr = simulate(model, q0, zero, o, 5, 100);
    expect(tr.t.at(-1)).toBeCloseTo(5, 9);
    // damped: it comes to rest (Coulomb friction holds it, up to the smoothing's creep)
    expect(Math.max(...tr.qd.at(-1)!.map(Math.abs))).toBeLessThan(0.5);
  });

  it.each([...urdfRobots, ...examples])(
    '%s: 5 s from rest at a random pose, τ = 0, 1 ms, without stopping',
    (_name, robot) => {
      const model = instantiate(simulationSpec(robot));
      const n = model.n;
      const tr = simulate(model, pose(robot, 3), new Array(n).fill(0), optionsFor(robot), 5, 500);
      expect(tr.t.at(-1)).toBeCloseTo(5, 9);
      for (const q of tr.q) for (const x of q) expect(Number.isFinite(x)).toBe(true);
    },
  );

  it('the friction only takes energy out: with it, the energy never rises past the same integrator’s drift without it', () => {
    const robot = stiffWrist();
    const model = instantiate(simulationSpec(robot));
    const n = robot.links.length;
    const q0 = pose(robot, 5);
    const qd0 = Array.from({ length: n }, (_, i) => 0.5 * Math.cos(i));
    const o = optionsFor(robot);
    const free = simulate(
      model,
      q0,
      qd0,
      { ...o, friction: new Array(n).fill(0), coulomb: new Array(n).fill(0) },
      2,
      10,
    );
    const drift = Math.max(...free.energy.map((e) => Math.abs(e - free.energy[0]!)));
    const damped = simulate(model, q0, qd0, o, 2, 10);
    for (let k = 1; k < damped.energy.length; k++)
      expect(damped.energy[k]! - damped.energy[0]!).toBeLessThanOrEqual(drift + 1e-9);
    // and it did take energy out
    expect(damped.energy.at(-1)!).toBeLessThan(damped.energy[0]! - 1);
  });

  it('converges to the fine-step solution as the step shrinks (first order)', () => {
    const robot = stiffWrist();
    const model = instantiate(simulationSpec(robot));
    const n = robot.links.length;
    const q0 = pose(robot, 7);
    const qd0 = Array.from({ length: n }, (_, i) => Math.sin(i + 1));
    const T = 0.2;
    const run = (dt: number) => simulate(model, q0, qd0, optionsFor(robot, dt), T, 1e9);
    const fine = run(1e-5);
    const err = (dt: number) => {
      const tr = run(dt);
      const a = tr.q.at(-1)!;
      const b = fine.q.at(-1)!;
      return Math.max(...a.map((x, i) => Math.abs(x - b[i]!)));
    };
    const errors = [4e-3, 2e-3, 1e-3, 5e-4].map(err);
    for (let k = 1; k < errors.length; k++) expect(errors[k]!).toBeLessThan(errors[k - 1]!);
    // first order: halving the step about halves the error
    expect(errors[3]! / errors[2]!).toBeLessThan(0.75);
    expect(errors[3]!).toBeLessThan(1e-2);
  });
});
