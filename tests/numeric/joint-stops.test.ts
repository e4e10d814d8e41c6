/**
 * Joint limits as stops (issue 33 part 4, numeric/joint-stops.ts): the cylindrical example's
 * vertical prismatic joint, which fell through its floor to −80 m in 4 s, rests on its lower
 * stop; no joint of the examples or of random arms swinging into their stops passes a limit
 * by more than 1e-6 while the energy never grows; a pendulum hitting its stop is stopped
 * there (an inelastic impact: its kinetic energy goes); without limits nothing changes.
 */
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import { simulationSpec } from '../../src/codegen/simulation-spec';
import { instantiate } from '../../src/numeric/compiled-dynamics';
import { simulate, type SimulationOptions } from '../../src/numeric/simulate';
import { parseRobotOrThrow } from '../../src/robot/parse';
import type { RobotModel } from '../../src/robot/types';
import { EXAMPLES_DIR, fixedBaseExamples } from '../helpers/paths';
import { rng } from '../helpers/random';
import { randomRobot } from '../helpers/random-robot';
import { cli } from '../helpers/cli';

const example = (f: string) =>
  parseRobotOrThrow(JSON.parse(readFileSync(join(EXAMPLES_DIR, f), 'utf8')));

const options = (robot: RobotModel, limits = true): SimulationOptions => ({
  dt: 1e-3,
  torque: 'zero',
  integrator: 'rk4',
  ...(limits ? { limits: robot.links.map((l) => l.limits) } : {}),
});

/** The largest amount a joint ends a step past its limits over the trajectory. */
function overshoot(robot: RobotModel, q: number[][], at = 0): number {
  let worst = 0;
  for (const state of q)
    robot.links.forEach((l, k) => {
      if (!l.limits) return;
      const x = state[at + k]!;
      worst = Math.max(worst, l.limits[0] - x, x - l.limits[1]);
    });
  return worst;
}

/** The largest rise of the energy over its start, relative to its scale. */
function rise(energy: number[]): number {
  const scale = Math.max(1, ...energy.map(Math.abs));
  return Math.max(...energy.map((e) => e - energy[0]!)) / scale;
}

describe('joint limits are stops in the simulation', () => {
  it('the cylindrical arm rests on its vertical stop instead of falling through the floor', () => {
    const robot = example('cylindrical.json');
    const model = instantiate(simulationSpec(robot));
    const q0 = [0.3, 0.4, 0.4];
    const free = simulate(model, q0, [0, 0, 0], options(robot, false), 4, 100);
    expect(Math.min(...free.q.map((q) => q[1]!))).toBeLessThan(-10); // fell through
    const held = simulate(model, q0, [0, 0, 0], options(robot), 4, 10);
    expect(overshoot(robot, held.q)).toBeLessThanOrEqual(1e-6);
    expect(held.q.at(-1)![1]).toBe(robot.links[1]!.limits![0]); // on its stop
    expect(Math.abs(held.qd.at(-1)![1]!)).toBeLessThan(1e-9);
    expect(rise(held.energy)).toBeLessThan(1e-9);
  });

  it('a pendulum swinging into its stop stops there, its kinetic energy taken out', () => {
    const doc = {
      name: 'pendulum with a stop',
      convention: 'standard',
      gravity: [0, -9.81, 0],
      links: [
        {
          type: 'R',
          a: 0.5,
          mass: 1,
          com: [-0.25, 0, 0],
          inertia: { yy: 0.02, zz: 0.02 },
          limits: [-0.5, 0.5],
        },
      ],
    };
    const robot = parseRobotOrThrow(doc);
    const model = instantiate(simulationSpec(robot));
    const run = simulate(model, [0.4], [0], options(robot), 1, 1);
    // it falls from 0.4 rad onto the lower stop and stays: the impact removed its speed
    expect(overshoot(robot, run.q)).toBeLessThanOrEqual(1e-6);
    const hit = run.q.findIndex((q) => q[0] === -0.5);
    expect(hit).toBeGreaterThan(0);
    for (let k = hit; k < run.q.length; k++) {
      expect(run.q[k]![0]).toBe(-0.5);
      expect(run.qd[k]![0]).toBe(0);
    }
    // the energy before the stop was kept (RK4), then dropped by the kinetic energy at impact
    expect(rise(run.energy)).toBeLessThan(1e-9);
    expect(run.energy.at(-1)!).toBeLessThan(run.energy[0]! - 0.1);
  });

  // the examples with limits and numbers for every symbol
  const limited = fixedBaseExamples().filter((f) => {
    const robot = example(f);
    return robot.links.some((l) => l.limits) && robot.symbols.every((s) => s in robot.values);
  });
  it('some examples have limits to test', () => expect(limited.length).toBeGreaterThan(2));
  for (const file of limited)
    it(`${file}: thrown into its stops, no joint passes a limit and the energy never grows`, () => {
      const robot = example(file);
      const model = instantiate(simulationSpec(robot));
      const q0 = robot.links.map((l) => (l.limits ? l.limits[0] + 0.02 : 0.3));
      const qd0 = robot.links.map((_, k) => (k % 2 ? 2 : -2));
      const run = simulate(model, q0, qd0, options(robot), 2, 5);
      // some joint reached a stop (the test is about them), none passed one
      const touched = run.q.some((q) =>
        robot.links.some((l, k) => l.limits && (q[k] === l.limits[0] || q[k] === l.limits[1])),
      );
      expect(touched).toBe(true);
      expect(overshoot(robot, run.q)).toBeLessThanOrEqual(1e-6);
      expect(rise(run.energy)).toBeLessThan(1e-7);
    });

  it('random arms thrown into their stops: no limit passed, the energy never grows', () => {
    let touches = 0;
    for (let s = 0; s < 8; s++) {
      const r = rng(400 + s);
      const doc = randomRobot(r, {
        n: 2 + (s % 5),
        convention: (['standard', 'modified', 'urdf'] as const)[s % 3]!,
      });
      const links = (doc.links as Record<string, unknown>[]).map((l, k) => ({
        ...l,
        ...(k % 3 === 2
          ? {}
          : { limits: l.type === 'P' ? [-0.2, 0.2] : [-0.6 - 0.1 * k, 0.4 + 0.1 * k] }),
      }));
      const robot = parseRobotOrThrow({ ...doc, links });
      const model = instantiate(simulationSpec(robot));
      const n = robot.links.length;
      const q0 = new Array<number>(n).fill(0);
      const qd0 = Array.from({ length: n }, () => 6 * r() - 3);
      const run = simulate(model, q0, qd0, options(robot), 2, 5);
      expect(overshoot(robot, run.q), `seed ${s}`).toBeLessThanOrEqual(1e-6);
      expect(rise(run.energy), `seed ${s}`).toBeLessThan(1e-7);
      touches += run.q.some((q) =>
        robot.links.some((l, k) => l.limits && (q[k] === l.limits[0] || q[k] === l.limits[1])),
      )
        ? 1
        : 0;
    }
    expect(touches).toBeGreaterThan(5);
  });

  it('dynagen simulate holds the limits unless --no-limits', () => {
    const f = join(EXAMPLES_DIR, 'cylindrical.json');
    const held = JSON.parse(cli('simulate', f, '--t', '1', '--every', '100').out);
    const free = JSON.parse(cli('simulate', f, '--t', '1', '--every', '100', '--no-limits').out);
    expect(Math.min(...held.q.map((q: number[]) => q[1]!))).toBeGreaterThanOrEqual(0);
    expect(Math.min(...free.q.map((q: number[]) => q[1]!))).toBeLessThan(-1);
  });
});
