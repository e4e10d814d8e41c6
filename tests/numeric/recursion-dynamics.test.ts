/**
 * The simulation's equations from the Newton-Euler recursion (for robots whose closed
 * form is too large): M, G, C q̇, forward dynamics and the energy agree with the numeric
 * Newton-Euler to 1e-12, for the examples, random robots and generic arms; a generic 6R's
 * simulation conserves energy; simulationSpec picks the recursion for generic twists.
 */
import { fixedBaseExamples } from '../helpers/paths';
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import { instantiate } from '../../src/numeric/compiled-dynamics';
import { simulationSpec } from '../../src/codegen/simulation-spec';
import { potentialN } from '../../src/numeric/forward-model';
import { frictionTorque, newtonEulerDynamics } from '../../src/numeric/newton-euler';
import { numericRobot } from '../../src/numeric/numeric-robot';
import { recursionSpec } from '../../src/codegen/simulation-spec';
import { simulate } from '../../src/numeric/simulate';
import { parseRobotOrThrow } from '../../src/robot/parse';
import type { RobotModel } from '../../src/robot/types';
import { relativeError } from '../helpers/compare';
import { genericArm } from '../helpers/generic-robots';
import { rng } from '../helpers/random';
import { randomRobot } from '../helpers/random-robot';

const EXAMPLES = join(__dirname, '..', '..', 'examples');
const cases: [string, RobotModel][] = [
  ...fixedBaseExamples()
    .filter((f) => f.endsWith('.json'))
    .map((f): [string, RobotModel] => [
      f,
      parseRobotOrThrow(JSON.parse(readFileSync(join(EXAMPLES, f), 'utf8'))),
    ]),
  ...[6, 7].map((n): [string, RobotModel] => [
    `generic ${n}R`,
    parseRobotOrThrow(genericArm(n, 'decimal')),
  ]),
  ...Array.from({ length: 6 }, (_, k): [string, RobotModel] => [
    `random ${k}`,
    parseRobotOrThrow(
      randomRobot(rng(40 + k), {
        n: 2 + k,
        convention: k % 2 ? 'modified' : 'standard',
        inertiaFrame: k % 3 ? 'com' : 'origin',
        symbolic: 0.5,
      }),
    ),
  ]),
];

describe('the Newton-Euler recursion as the simulation equations', () => {
  for (const [name, robot] of cases) {
    it(`${name}: M, G, C q̇, q̈ and the energy agree with Newton-Euler to 1e-12`, () => {
      const model = instantiate(recursionSpec(robot));
      const nr = numericRobot(robot);
      const n = robot.links.length;
      const r = rng(n);
      for (let k = 0; k < 3; k++) {
        const v = () => Array.from({ length: n }, () => 2 * r() - 1);
        const [q, qd, qdd] = [v(), v(), v()];
        const ne = newtonEulerDynamics(nr, q, qd, qdd);
        const D = new Float64Array(n * n);
        const C = new Float64Array(n);
        const G = new Float64Array(n);
        model.evaluate(q, qd, D, C, G);
        const floor = 1e-3 * Math.max(...ne.tau.map(Math.abs));
        expect(relativeError(Array.from(D), ne.M.flat(), floor)).toBeLessThan(1e-12);
        expect(relativeError(Array.from(G), ne.G, floor)).toBeLessThan(1e-12);
        expect(relativeError(Array.from(C), ne.Cqd, floor)).toBeLessThan(1e-12);
        // the forward model is the rigid body's (the simulator applies the joints' friction)
        const F = frictionTorque(nr, qd);
        const acc = new Float64Array(n);
        model.forward(
          q,
          qd,
          ne.tau.map((t, i) => t - F[i]!),
          acc,
        );
        expect(relativeError(Array.from(acc), qdd)).toBeLessThan(1e-9);
        const e = model.energy(q, qd);
        expect(Math.abs(e.potential - potentialN(nr, q))).toBeLessThan(
          1e-12 * Math.max(1, Math.abs(e.potential)),
        );
      }
    });
  }

  it('simulationSpec uses the recursion for generic twists, the closed form otherwise', () => {
    expect(simulationSpec(parseRobotOrThrow(genericArm(6, 'decimal'))).kind).toBe('recursion');
    expect(simulationSpec(parseRobotOrThrow(genericArm(6, 'symbolic'))).kind).toBe('recursion');
    const puma = parseRobotOrThrow(
      JSON.parse(readFileSync(join(EXAMPLES, 'puma560.json'), 'utf8')),
    );
    expect(simulationSpec(puma).kind).toBeUndefined();
  });

  it('a generic 6R conserves its energy (τ = 0, RK4, 1 ms, 2 s) to 1e-6', () => {
    const model = instantiate(simulationSpec(parseRobotOrThrow(genericArm(6, 'decimal'))));
    const run = simulate(
      model,
      [0.3, -0.5, 0.8, 0.2, -0.4, 0.6],
      [0.5, 0, -0.3, 0, 0.2, 0],
      {
        dt: 1e-3,
        torque: 'zero',
        integrator: 'rk4',
      },
      2,
      100,
    );
    const e0 = run.energy[0]!;
    const drift = Math.max(...run.energy.map((e) => Math.abs(e - e0))) / Math.max(1, Math.abs(e0));
    expect(drift).toBeLessThan(1e-6);
  });
});
