/**
 * Contacts with the ground (issue 33 part 3, numeric/contact-dynamics.ts, contact-model.ts):
 * Solo-12 on a free-flyer standing on four point contacts against Pinocchio's constraintDynamics
 * (tests/fixtures/loops: q̈ and the contact forces to 1e-9); standing still, the contact forces
 * of least norm carry m·g and the torques they leave hold the robot (forward dynamics gives
 * v̇ = 0); a fixed arm pushing on a wall keeps its tool still and balances its equations; the
 * simulation keeps the feet where they were; each bad contact's message.
 */
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import {
  contactError,
  contactForward,
  contactInverse,
  contactRowsAt,
  contactsOf,
} from '../../src/numeric/contact-dynamics';
import { contactModel } from '../../src/numeric/contact-model';
import { massMatrixN, rnea } from '../../src/numeric/newton-euler';
import { numericRobot } from '../../src/numeric/numeric-robot';
import { simulate } from '../../src/numeric/simulate';
import { instantiate } from '../../src/numeric/compiled-dynamics';
import { simulationSpec } from '../../src/codegen/simulation-spec';
import { parseRobot, parseRobotOrThrow } from '../../src/robot/parse';
import { importUrdf } from '../../src/urdf/urdf-import';
import { EXAMPLES_DIR, URDF_DIR } from '../helpers/paths';
import { rng, uniform } from '../helpers/random';

interface Fixture {
  feet: string[];
  joints: string[];
  mass: number;
  states: { q: number[]; v: number[]; tau: number[]; ddq: number[]; lambda: number[] }[];
}
const fixture = JSON.parse(
  readFileSync(
    join(__dirname, '..', 'fixtures', 'loops', 'pinocchio-contact-dynamics.json'),
    'utf8',
  ),
) as Fixture;

const soloDoc = (type = '3D') => {
  const doc = importUrdf(readFileSync(join(URDF_DIR, 'solo12.urdf'), 'utf8'), { floating: true })
    .doc as Record<string, unknown>;
  return { ...doc, contacts: fixture.feet.map((f) => ({ name: f, frame: f, type })) };
};
const solo = parseRobotOrThrow(soloDoc());
const nr = numericRobot(solo);
const feet = contactsOf(solo)!;
const STANDING = [0, 0, 0.3, 0, 0, 0, 1, 0, 0.8, -1.6, 0, 0.8, -1.6, 0, -0.8, 1.6, 0, -0.8, 1.6];

describe('Solo-12 on four point contacts', () => {
  it("the joints in Pinocchio's order", () => {
    expect(solo.links.map((l) => l.name)).toEqual(fixture.joints);
  });

  it('against pinocchio.constraintDynamics: v̇ and the contact forces to 1e-9', () => {
    for (const s of fixture.states) {
      const f = contactForward(nr, feet, s.q, s.v, s.tau);
      const scale = Math.max(1, ...s.ddq.map(Math.abs));
      f.qdd.forEach((x, i) => expect(Math.abs(x - s.ddq[i]!)).toBeLessThan(1e-9 * scale));
      const big = Math.max(1, ...s.lambda.map(Math.abs));
      f.lambda.forEach((x, i) => expect(Math.abs(x - s.lambda[i]!)).toBeLessThan(1e-9 * big));
    }
  });

  it('standing still: the forces of least norm carry m·g, and their torques hold it', () => {
    const zero = new Array<number>(18).fill(0);
    const inv = contactInverse(nr, feet, STANDING, zero, zero, 6);
    const lift = inv.lambda.filter((_, i) => i % 3 === 2).reduce((a, b) => a + b, 0);
    expect(lift).toBeCloseTo(fixture.mass * 9.81, 9);
    expect(inv.unbalanced).toBeLessThan(1e-12);
    // the base's rows need nothing: the contacts carry it
    inv.tau.slice(0, 6).forEach((t) => expect(Math.abs(t)).toBeLessThan(1e-12));
    // the same torques, forward: the robot stays still
    const f = contactForward(nr, feet, STANDING, zero, inv.tau);
    f.qdd.forEach((a) => expect(Math.abs(a)).toBeLessThan(1e-9));
    f.lambda.forEach((l, i) => expect(l).toBeCloseTo(inv.lambda[i]!, 9));
  });

  it('random motions: inverse then forward gives the motion back', () => {
    const r = rng(3306);
    for (const s of fixture.states.slice(1)) {
      // a motion the feet allow (Pinocchio's)
      const vdot = s.ddq;
      const inv = contactInverse(nr, feet, s.q, s.v, vdot, 6);
      expect(inv.unbalanced).toBeLessThan(1e-9 * Math.max(1, ...inv.tau.map(Math.abs)));
      // (friction apart for forward)
      const f = contactForward(nr, feet, s.q, s.v, inv.tau);
      const scale = Math.max(1, ...vdot.map(Math.abs));
      f.qdd.forEach((x, i) => expect(Math.abs(x - vdot[i]!)).toBeLessThan(1e-8 * scale));
      // (the four feet span the base's six freedoms: any base motion is balanced, pulls too)
      const pushed = vdot.map((x, i) => (i < 6 ? x + uniform(r, 1, 2) : x));
      expect(contactInverse(nr, feet, s.q, s.v, pushed, 6).unbalanced).toBeLessThan(1e-9);
    }
    // on one foot the base cannot be held: the rows left unbalanced say by how much
    const zero = new Array<number>(18).fill(0);
    const one = contactInverse(nr, feet.slice(0, 1), STANDING, zero, zero, 6);
    expect(one.unbalanced).toBeGreaterThan(0.1);
  });

  it('in simulation the feet stay where they were (Baumgarte), the robot held by PD', () => {
    const free = instantiate(simulationSpec(solo));
    const model = contactModel(free, nr, feet, STANDING);
    const t = simulate(
      model,
      STANDING,
      new Array<number>(18).fill(0),
      {
        dt: 1e-3,
        torque: 'pd',
        integrator: 'rk4',
        target: [...new Array<number>(6).fill(0), ...STANDING.slice(7)],
        kp: [...new Array<number>(6).fill(0), ...new Array<number>(12).fill(3)],
        kd: [...new Array<number>(6).fill(0), ...new Array<number>(12).fill(0.05)],
      },
      0.5,
      50,
    );
    for (const q of t.q) {
      const { poses } = contactRowsAt(nr, feet, q);
      const drift = contactError(feet, poses, model.anchors);
      drift.forEach((d) => expect(Math.abs(d)).toBeLessThan(1e-6));
    }
    // it stands: the base sinks a little under the soft PD, and does not fall
    expect(t.q.at(-1)![2]!).toBeGreaterThan(0.2);
  });
});

describe('a fixed arm pushing on a wall', () => {
  const doc = JSON.parse(readFileSync(join(EXAMPLES_DIR, 'panda.json'), 'utf8')) as Record<
    string,
    unknown
  >;
  const panda = parseRobotOrThrow({
    ...doc,
    contacts: [{ name: 'wall', frame: 'link7', type: '3D' }],
  });
  const pr = numericRobot(panda);
  const wall = contactsOf(panda)!;
  it('its tool does not accelerate and its equations balance with the wall force', () => {
    const r = rng(3307);
    for (let k = 0; k < 5; k++) {
      const q = Array.from({ length: 7 }, () => uniform(r, -1, 1));
      const v = Array.from({ length: 7 }, () => uniform(r, -1, 1));
      const tau = Array.from({ length: 7 }, () => uniform(r, -5, 5));
      const f = contactForward(pr, wall, q, v, tau);
      const { J, gamma } = contactRowsAt(pr, wall, q, v);
      J.forEach((row, i) =>
        expect(row.reduce((s, x, j) => s + x * f.qdd[j]!, gamma[i]!)).toBeCloseTo(0, 9),
      );
      const M = massMatrixN(pr, q);
      const h = rnea(pr, q, v, new Array<number>(7).fill(0), true);
      M.forEach((row, i) => {
        const lhs = row.reduce((s, m, j) => s + m * f.qdd[j]!, h[i]!);
        const rhs = tau[i]! + J.reduce((s, jr, k2) => s + jr[i]! * f.lambda[k2]!, 0);
        expect(lhs).toBeCloseTo(rhs, 9);
      });
      // on a fixed base every row has an actuator: the least-norm force is none
      const inv = contactInverse(pr, wall, q, v, f.qdd, 0);
      inv.lambda.forEach((l) => expect(l).toBe(0));
    }
  });
});

describe('bad contacts get one message naming them', () => {
  const message = (doc: unknown): string => {
    const p = parseRobot(doc);
    return p.ok ? '' : p.errors.map((e) => `${e.path}: ${e.message}`).join('\n');
  };
  it('a missing frame, a frame on the fixed base, an unknown type', () => {
    const doc = JSON.parse(readFileSync(join(EXAMPLES_DIR, 'panda.json'), 'utf8')) as Record<
      string,
      unknown
    >;
    expect(message({ ...doc, contacts: [{ frame: 'nowhere' }] })).toMatch(
      /contacts\[0\]\.frame: contact "nowhere": there is no frame "nowhere"/,
    );
    expect(
      message({ ...doc, frames: [{ name: 'floor', link: 0 }], contacts: [{ frame: 'floor' }] }),
    ).toMatch(/contact "floor": the frame is on the fixed base/);
    expect(message({ ...doc, contacts: [{ frame: 'link7', type: '2D' }] })).toMatch(
      /contacts\[0\]\.type: contact "link7": must be "3D" \(a point\) or "6D"/,
    );
  });
  it('flat feet on three-joint legs hold more than the robot can move: singular, said', () => {
    const flat = parseRobotOrThrow(soloDoc('6D'));
    const zero = new Array<number>(18).fill(0);
    expect(() =>
      contactForward(numericRobot(flat), contactsOf(flat)!, STANDING, zero, zero),
    ).toThrow(/the contacts are singular here/);
  });
});
