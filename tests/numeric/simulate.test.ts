import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import { derive } from '../../src/dynamics/derive';
import { instantiate, SingularInertiaError } from '../../src/numeric/compiled-dynamics';
import { compileDynamics } from '../../src/numeric/dynamics-spec';
import { simulationSpec } from '../../src/codegen/simulation-spec';
import type { ForwardModel } from '../../src/numeric/forward-model';
import type { Trajectory } from '../../src/numeric/simulate';
import { newtonEulerModel } from '../../src/numeric/forward-model';
import { frictionOptions, numericRobot } from '../../src/numeric/numeric-robot';
import { simulate, SimulationError, Simulator } from '../../src/numeric/simulate';
import { parseRobotOrThrow } from '../../src/robot/parse';
import { VECTORS_DIR } from '../helpers/paths';

const EX = join(__dirname, '../../examples');
const load = (path: string) => parseRobotOrThrow(JSON.parse(readFileSync(path, 'utf8')));

const robots = [
  ['planar 2R', join(VECTORS_DIR, 'planar2r.numeric.json')],
  ['Stanford 3-joint', join(EX, 'stanford-1988.json')],
  ['PUMA 560', join(EX, 'puma560.json')],
  ['7-joint arm', join(EX, 'panda7-symbolic.json')],
] as const;

const start = (n: number) => ({
  q0: Array.from({ length: n }, (_, i) => 0.3 + 0.2 * Math.sin(i + 1)),
  qd0: Array.from({ length: n }, (_, i) => 0.5 * Math.cos(2 * i + 1)),
});

describe.each(robots)('simulation of the %s', (_name, path) => {
  const model = load(path);
  const compiled = instantiate(simulationSpec(model));
  const n = model.links.length;
  // keep the prismatic joint of the Stanford arm inside its stroke
  const { q0, qd0 } = start(n);

  it('conserves energy with τ = 0 (RK4, dt = 1 ms, 2 s): relative drift < 1e-6', () => {
    const tr = simulate(compiled, q0, qd0, { dt: 1e-3, torque: 'zero', integrator: 'rk4' }, 2, 10);
    const drift = relativeDrift(tr, compiled);
    expect(tr.t.at(-1)).toBeCloseTo(2, 12);
    expect(drift).toBeLessThan(1e-6);
    // and the arm did move
    expect(Math.max(...tr.q.at(-1)!.map((x, i) => Math.abs(x - q0[i]!)))).toBeGreaterThan(1e-3);
  });

  it('floats under gravity compensation: |q̇| < 1e-9 after 1 s from rest', () => {
    const tr = simulate(
      compiled,
      q0,
      new Array(n).fill(0),
      { dt: 1e-3, torque: 'gravity', integrator: 'rk4' },
      1,
      1000,
    );
    expect(Math.max(...tr.qd.at(-1)!.map(Math.abs))).toBeLessThan(1e-9);
  });

  it('follows the Newton-Euler trajectory to 1e-8 over 1 s', () => {
    const ne = newtonEulerModel(numericRobot(model));
    const opts = {
      dt: 1e-3,
      torque: 'zero' as const,
      integrator: 'rk4' as const,
      friction: new Array(n).fill(0.05),
    };
    const a = simulate(compiled, q0, qd0, opts, 1, 100);
    const b = simulate(ne, q0, qd0, opts, 1, 100);
    a.q.forEach((row, k) =>
      row.forEach((x, i) => expect(Math.abs(x - b.q[k]![i]!)).toBeLessThan(1e-8)),
    );
    a.qd.forEach((row, k) =>
      row.forEach((x, i) => expect(Math.abs(x - b.qd[k]![i]!)).toBeLessThan(1e-8)),
    );
  });
});

/**
 * max |E(t) − E(0)| relative to the energy in play, max(|E(0)|, max_t T(t)): the zero of V
 * is arbitrary, so |E(0)| alone can be near zero while the arm swings.
 */
function relativeDrift(tr: Trajectory, model: ForwardModel): number {
  const e0 = tr.energy[0]!;
  const ke = Math.max(...tr.q.map((q, k) => model.energy(q, tr.qd[k]!).kinetic));
  return Math.max(...tr.energy.map((e) => Math.abs(e - e0))) / Math.max(Math.abs(e0), ke, 1e-12);
}

describe('simulation options and failures', () => {
  const model = load(join(EX, 'planar-2r.json'));
  const compiled = compileDynamics(derive(model));

  it('the symplectic integrator keeps the energy error bounded', () => {
    const tr = simulate(
      compiled,
      [0.5, -0.3],
      [0, 0],
      { dt: 1e-3, torque: 'zero', integrator: 'symplectic' },
      5,
      50,
    );
    const drift = relativeDrift(tr, compiled);
    expect(drift).toBeLessThan(1e-2);
    expect(drift).toBeGreaterThan(0);
  });

  it('viscous friction dissipates energy', () => {
    const tr = simulate(
      compiled,
      [0.5, -0.3],
      [1, 0],
      { dt: 1e-3, torque: 'zero', integrator: 'rk4', friction: [0.5, 0.5] },
      2,
      100,
    );
    for (let k = 1; k < tr.energy.length; k++)
      expect(tr.energy[k]!).toBeLessThanOrEqual(tr.energy[k - 1]! + 1e-9);
  });

  it("the robot's Coulomb friction stops a free joint; its viscous friction dissipates", () => {
    // a pendulum-free case: the planar arm in its plane with gravity off, spinning
    const doc = JSON.parse(readFileSync(join(VECTORS_DIR, 'planar2r.numeric.json'), 'utf8'));
    doc.gravity = [0, 0, 0];
    doc.links = doc.links.map((l: object) => ({ ...l, friction: { viscous: 0.1, coulomb: 5 } }));
    const robot = parseRobotOrThrow(doc);
    const model = instantiate(simulationSpec(robot));
    const tr = simulate(
      model,
      [0.5, -0.3],
      [2, -1],
      { dt: 1e-3, torque: 'zero', integrator: 'rk4', ...frictionOptions(numericRobot(robot)) },
      6,
      100,
    );
    // dissipation, up to the integrator's error once the smoothed sgn q̇ is stiff (|q̇| ≲ v_s)
    for (let k = 1; k < tr.energy.length; k++)
      expect(tr.energy[k]!).toBeLessThanOrEqual(tr.energy[k - 1]! + 1e-6 * tr.energy[0]!);
    // Coulomb friction ends the motion in finite time (viscous alone only decays)
    const last = tr.qd[tr.qd.length - 1]!;
    expect(Math.max(...last.map(Math.abs))).toBeLessThan(0.02);
  });

  it('the PD controller with gravity compensation reaches its target', () => {
    const tr = simulate(
      compiled,
      [0, 0],
      [0, 0],
      {
        dt: 1e-3,
        torque: 'pd',
        integrator: 'rk4',
        kp: [200, 100],
        kd: [40, 20],
        target: [0.8, -0.4],
      },
      4,
      1000,
    );
    expect(tr.q.at(-1)![0]).toBeCloseTo(0.8, 4);
    expect(tr.q.at(-1)![1]).toBeCloseTo(-0.4, 4);
  });

  it('stops with a message when D is not positive definite', () => {
    const bad = parseRobotOrThrow({
      links: [
        { type: 'R', a: 1, mass: 1 },
        { type: 'R', a: 1, mass: 0 },
      ],
    });
    const c = compileDynamics(derive(bad));
    const sim = new Simulator(c, [0, 0], [0, 0], { dt: 1e-3, torque: 'zero', integrator: 'rk4' });
    expect(() => sim.step()).toThrow(SingularInertiaError);
    expect(() => sim.step()).toThrow(/not positive definite/);
  });

  it('stops with a message when it blows up', () => {
    const sim = new Simulator(compiled, [0, 0], [2000, 0], {
      dt: 1e-3,
      torque: 'zero',
      integrator: 'rk4',
    });
    expect(() => sim.step()).toThrow(SimulationError);
    expect(() => sim.step()).toThrow(/blew up at t = 0.0000 s: joint 1/);
  });
});
