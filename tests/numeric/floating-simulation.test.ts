/**
 * Simulating a floating base (issue 32 part 3): RK4 on the configuration's group (the base's
 * orientation by the exponential map, numeric/configuration.ts). In zero gravity the momentum
 * about the centre of mass is conserved to 1e-9 (relative) over 10 s, and with τ = 0 the
 * energy to 1e-8; joint torques (internal forces) turn the base but keep the momentum; under
 * gravity the centre of mass falls at g; the quaternion stays unit.
 */
import { describe, expect, it } from 'vitest';
import { newtonEulerModel } from '../../src/numeric/forward-model';
import { centroidalN } from '../../src/numeric/newton-euler';
import { numericRobot } from '../../src/numeric/numeric-robot';
import { Simulator } from '../../src/numeric/simulate';
import { parseRobotOrThrow } from '../../src/robot/parse';
import { relativeError } from '../helpers/compare';

/** A satellite (a 200 kg box) with a three-joint arm, in the urdf convention, gravity as given. */
function satellite(gravity: [number, number, number]) {
  const link = (xyz: number[], axis: number[], parent?: number) => ({
    type: 'R',
    ...(parent !== undefined ? { parent } : {}),
    xyz,
    rpy: [0.2, -0.1, 0.3],
    axis,
    mass: 8,
    com: [0.25, 0.02, -0.01],
    inertia: { xx: 0.05, yy: 0.4, zz: 0.42, xy: 0.01 },
  });
  return parseRobotOrThrow({
    name: 'satellite with an arm',
    convention: 'urdf',
    base: 'floating',
    baseBody: {
      name: 'bus',
      mass: 200,
      com: [0.01, -0.02, 0.03],
      inertia: { xx: 30, yy: 40, zz: 35, xy: 0.5, xz: -0.3, yz: 0.2 },
    },
    gravity,
    links: [
      link([0.6, 0, 0.4], [0, 0, 1]),
      link([0.5, 0, 0], [0, 1, 0]),
      link([0.5, 0, 0], [0.6, 0, 0.8]),
    ],
  });
}

function run(
  gravity: [number, number, number],
  torque: 'zero' | 'pd',
  seconds: number,
  sample: (sim: Simulator) => void,
): Simulator {
  const nr = numericRobot(satellite(gravity));
  const model = newtonEulerModel(nr);
  const q0 = [0.1, 0.2, -0.3, 0.1, -0.2, 0.3, Math.sqrt(1 - 0.14), 0.3, -0.5, 0.8];
  const v0 = [0.05, -0.02, 0.03, 0.2, -0.1, 0.15, 0.8, -0.6, 1.1];
  const sim = new Simulator(model, q0, v0, {
    dt: 1e-3,
    torque,
    integrator: 'rk4',
    ...(torque === 'pd'
      ? {
          kp: [0, 0, 0, 0, 0, 0, 40, 40, 40],
          kd: [0, 0, 0, 0, 0, 0, 5, 5, 5],
          target: new Array(9).fill(0),
        }
      : {}),
  });
  const steps = Math.round(seconds / 1e-3);
  for (let s = 0; s < steps; s++) {
    sim.step();
    if (s % 100 === 0) sample(sim);
  }
  return sim;
}

describe('floating-base simulation', () => {
  it('zero gravity, τ = 0: momentum about the COM to 1e-9 and energy to 1e-8 over 10 s', () => {
    const nr = numericRobot(satellite([0, 0, 0]));
    const h = (sim: Simulator) => centroidalN(nr, Array.from(sim.q), Array.from(sim.qd)).hg;
    let h0: number[] | undefined;
    let e0 = 0;
    let worstH = 0;
    let worstE = 0;
    let worstUnit = 0;
    const sim = run([0, 0, 0], 'zero', 10, (s) => {
      if (!h0) {
        h0 = h(s);
        e0 = s.energy();
      }
      worstH = Math.max(worstH, relativeError(h(s), h0));
      worstE = Math.max(worstE, Math.abs(s.energy() - e0) / Math.abs(e0));
      worstUnit = Math.max(worstUnit, Math.abs(Math.hypot(...Array.from(s.q.subarray(3, 7))) - 1));
    });
    expect(sim.t).toBeCloseTo(10, 9);
    expect(worstH).toBeLessThan(1e-9);
    expect(worstE).toBeLessThan(1e-8);
    expect(worstUnit).toBeLessThan(1e-14);
  });

  it('zero gravity, joint torques: the base turns in response and the momentum is kept', () => {
    const nr = numericRobot(satellite([0, 0, 0]));
    const h = (sim: Simulator) => centroidalN(nr, Array.from(sim.q), Array.from(sim.qd)).hg;
    let h0: number[] | undefined;
    let worst = 0;
    let q0: number[] | undefined;
    const sim = run([0, 0, 0], 'pd', 5, (s) => {
      h0 ??= h(s);
      q0 ??= Array.from(s.q);
      worst = Math.max(worst, relativeError(h(s), h0));
    });
    expect(worst).toBeLessThan(1e-9);
    // the arm was driven to 0 and the base's orientation changed
    const turn = Math.abs(
      q0![3]! * sim.q[3]! + q0![4]! * sim.q[4]! + q0![5]! * sim.q[5]! + q0![6]! * sim.q[6]!,
    );
    expect(turn).toBeLessThan(0.9999);
  });

  it('under gravity, τ = 0: the centre of mass falls at g', () => {
    const g: [number, number, number] = [0, 0, -9.81];
    const nr = numericRobot(satellite(g));
    const com = (sim: Simulator) => centroidalN(nr, Array.from(sim.q), Array.from(sim.qd));
    let start: { c: number[]; v: number[]; t: number } | undefined;
    let worst = 0;
    run(g, 'zero', 2, (s) => {
      const c = com(s);
      const v = c.hg.slice(0, 3).map((x) => x / c.mass);
      start ??= { c: [...c.com], v, t: s.t };
      const t = s.t - start.t;
      const expected = start.c.map((x, k) => x + start!.v[k]! * t + 0.5 * g[k]! * t * t);
      worst = Math.max(worst, relativeError([...c.com], expected, 1));
    });
    expect(worst).toBeLessThan(1e-9);
  });
});

describe('floating-base simulation with joint stops', () => {
  it("a joint hitting its stop keeps the robot's momentum (the impulse is internal); no limit passed", () => {
    const nr = numericRobot(satellite([0, 0, 0]));
    const model = newtonEulerModel(nr);
    const q0 = [0, 0, 0, 0, 0, 0, 1, 0.3, -0.5, 0.8];
    const v0 = [0, 0, 0, 0, 0, 0, 0.8, -0.6, 3];
    const limits: [number, number][] = [
      [-1, 1],
      [-1, 1],
      [-1, 1.2],
    ];
    const sim = new Simulator(model, q0, v0, {
      dt: 1e-3,
      torque: 'zero',
      integrator: 'rk4',
      limits,
    });
    const cen = () => centroidalN(nr, Array.from(sim.q), Array.from(sim.qd));
    const h = () => cen().hg;
    const h0 = h();
    const c0 = [...cen().com];
    const e0 = sim.energy();
    let worstH = 0;
    let worstC = 0;
    let worstPast = 0;
    let stopped = false;
    for (let s = 0; s < 2000; s++) {
      sim.step();
      worstH = Math.max(worstH, relativeError(h(), h0));
      // the centre of mass moves on a straight line at L/m (zero gravity), stops or not
      const c = cen();
      const t = sim.t;
      for (let k = 0; k < 3; k++)
        worstC = Math.max(worstC, Math.abs(c.com[k]! - (c0[k]! + (t * h0[k]!) / c.mass)));
      limits.forEach(([lo, hi], k) => {
        const x = sim.q[7 + k]!;
        worstPast = Math.max(worstPast, lo - x, x - hi);
        if (x === lo || x === hi) stopped = true;
      });
      expect(sim.energy()).toBeLessThanOrEqual(e0 * (1 + 1e-9));
    }
    expect(stopped).toBe(true);
    expect(worstPast).toBeLessThanOrEqual(1e-6);
    expect(worstH).toBeLessThan(1e-9);
    expect(worstC).toBeLessThan(1e-9);
    expect(sim.energy()).toBeLessThan(e0 * 0.99); // the impacts took energy out
  });
});
