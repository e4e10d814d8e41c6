/**
 * The closed form of a floating robot (issue 32, dynamics/floating-derive.ts): its M, C ν, G
 * and τ evaluated at random states agree with the numeric Newton-Euler recursion (which agrees
 * with Pinocchio's free-flyer: tests/model/floating-base.test.ts) to 1e-9, in Pinocchio's q
 * and v conventions; M's base block is the whole robot's spatial inertia about the base origin.
 */
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import { derive } from '../../src/dynamics/derive';
import { deriveFloating } from '../../src/dynamics/floating-derive';
import { evaluateFloating } from '../../src/numeric/evaluate-derivation';
import { TermBudgetExceeded } from '../../src/cas/term-budget';
import { quaternionMatrix } from '../../src/model/free-flyer';
import { numberField } from '../../src/spatial/field';
import { newtonEulerDynamics, centroidalN } from '../../src/numeric/newton-euler';
import { numericRobot } from '../../src/numeric/numeric-robot';
import { parseRobotOrThrow } from '../../src/robot/parse';
import type { RobotModel } from '../../src/robot/types';
import { importUrdf } from '../../src/urdf/urdf-import';
import { relativeError } from '../helpers/compare';
import { randomTree } from '../helpers/frame-urdfs';
import { EXAMPLES_DIR } from '../helpers/paths';
import { rng, uniform } from '../helpers/random';

const example = (f: string) =>
  parseRobotOrThrow(JSON.parse(readFileSync(join(EXAMPLES_DIR, f), 'utf8')));
const floatingUrdf = (text: string) => parseRobotOrThrow(importUrdf(text, { floating: true }).doc);

/** A random floating tree whose root has a body (randomTree's root has none). */
function randomFloatingTree(seed: number): string {
  return randomTree(seed).replace(
    '<link name="base"/>',
    `<link name="base"><inertial><origin xyz="0.02 -0.03 0.05" rpy="0.3 -0.2 0.1"/><mass value="3.1"/><inertia ixx="0.05" iyy="0.06" izz="0.07" ixy="0.002" ixz="-0.001" iyz="0.003"/></inertial></link>`,
  );
}

interface Case {
  readonly id: string;
  readonly model: () => RobotModel;
}

/** The satellite with symbols for its base's mass and its arm's first length. */
function symbolicSatellite(): RobotModel {
  const doc = JSON.parse(readFileSync(join(EXAMPLES_DIR, 'satellite-arm.json'), 'utf8'));
  doc.baseBody.mass = 'mb';
  doc.links[2].xyz = ['l2', 0, 0];
  doc.gravity = [0, 0, '-g'];
  doc.values = { mb: 150, l2: 0.75, g: 9.81 };
  return parseRobotOrThrow(doc);
}

const CASES: Case[] = [
  { id: 'satellite with symbols, under gravity', model: symbolicSatellite },
  { id: 'free-flying satellite arm (zero gravity)', model: () => example('satellite-arm.json') },
  { id: 'Solo-12 quadruped', model: () => example('solo12-floating.json') },
  { id: 'random floating tree', model: () => floatingUrdf(randomFloatingTree(91)) },
  { id: 'random floating tree, massless root', model: () => floatingUrdf(randomTree(92)) },
];

function randomState(r: () => number, n: number) {
  const x = [0, 1, 2, 3].map(() => uniform(r, -1, 1));
  const norm = Math.hypot(...x);
  const q = [
    ...[0, 1, 2].map(() => uniform(r, -1, 1)),
    ...x.map((c) => c / norm),
    ...Array.from({ length: n }, () => uniform(r, -Math.PI, Math.PI)),
  ];
  const v = Array.from({ length: 6 + n }, () => uniform(r, -2, 2));
  const a = Array.from({ length: 6 + n }, () => uniform(r, -3, 3));
  return { q, v, a };
}

describe('the closed form of a floating robot agrees with the recursion', () => {
  for (const c of CASES)
    it(c.id, () => {
      const model = c.model();
      const f = deriveFloating(model);
      const robot = numericRobot(model);
      const r = rng(7);
      for (let s = 0; s < 5; s++) {
        const { q, v, a } = randomState(r, f.n);
        const got = evaluateFloating(f, robot.gravity, { q, qd: v, qdd: a });
        const want = newtonEulerDynamics(robot, q, v, a);
        expect(relativeError(got.M.flat(), want.M.flat())).toBeLessThan(1e-9);
        expect(relativeError(got.G, want.G)).toBeLessThan(1e-9);
        expect(relativeError(got.Cqd, want.Cqd)).toBeLessThan(1e-9);
        expect(relativeError(got.tau, want.tau)).toBeLessThan(1e-9);
        // the base block: the whole robot's mass and centre of mass (about the base origin)
        const cen = centroidalN(robot, q, v);
        expect(got.M[0]![0]).toBeCloseTo(cen.mass, 9);
      }
    });
});

describe('the closed form of a floating robot: its blocks, budget and names', () => {
  it("M's base block is the whole robot about the base origin: m, h = m c, I_O", () => {
    const model = example('solo12-floating.json');
    const f = deriveFloating(model);
    const robot = numericRobot(model);
    const { q, v } = randomState(rng(3), f.n);
    const M = evaluateFloating(f, robot.gravity, { q, qd: v }).M;
    const c = centroidalN(robot, q, v);
    // h_G = A_G v with A_G's first block m E: the base block's mass is the robot's
    expect(M[0]![0]).toBeCloseTo(c.mass, 12);
    expect(M[1]![1]).toBeCloseTo(c.mass, 12);
    // the first moment about the base origin in base axes: h = m Rᵀ (c_world − p_base)
    const R = quaternionMatrix(numberField, q[3]!, q[4]!, q[5]!, q[6]!);
    const d = [0, 1, 2].map((k) => c.com[k]! - q[k]!);
    const h = [0, 1, 2].map(
      (k) => c.mass * (R[0]![k]! * d[0]! + R[1]![k]! * d[1]! + R[2]![k]! * d[2]!),
    );
    // M_bb = [m E, −[h]×; [h]×, I_O]: M[4][2] = h_x, M[5][0] = h_y... ([h]× rows n, columns v)
    expect(relativeError([M[5]![1]!, M[3]![2]!, M[4]![0]!], h)).toBeLessThan(1e-9);
    // symmetric, and the joints' block is the bolted robot's D
    for (let a = 0; a < 18; a++) for (let b = 0; b < 18; b++) expect(M[a]![b]).toBe(M[b]![a]);
    expect(f.M[6]![6]).toBe(f.joints.D[0]![0]);
  });

  it('stops at the term budget with the advice, as a fixed robot does', () => {
    const model = example('solo12-floating.json');
    expect(() => deriveFloating(model, { maxTerms: 2000 })).toThrow(TermBudgetExceeded);
    try {
      deriveFloating(model, { maxTerms: 2000 });
    } catch (e) {
      expect((e as TermBudgetExceeded).advice?.remedy).toMatch(/significance|--tip/);
    }
  });

  it("refuses a parameter named as the base's symbols", () => {
    const doc = JSON.parse(readFileSync(join(EXAMPLES_DIR, 'satellite-arm.json'), 'utf8'));
    doc.baseBody.mass = 'w_x';
    doc.values = { w_x: 100 };
    expect(() => deriveFloating(parseRobotOrThrow(doc))).toThrow(
      /base: is "floating": its closed form names the base's velocities .* rename the parameter w_x/,
    );
  });

  it("a fixed robot's parameter named as a base symbol does not trouble a floating one after it", () => {
    const doc = JSON.parse(readFileSync(join(EXAMPLES_DIR, 'planar-2r.json'), 'utf8'));
    doc.gravity = [0, '-g_x', 0];
    doc.values = { ...doc.values, g_x: 9.81 };
    expect(derive(parseRobotOrThrow(doc)).G[0]!.isZero()).toBe(false);
    const f = deriveFloating(example('solo12-floating.json'));
    expect(f.G[2]!.variables().size).toBe(1);
  });

  it('zero gravity has no G; gravity gives G = [−m g; −h × g; G_q] in g_x, g_y, g_z', () => {
    expect(deriveFloating(example('satellite-arm.json')).G.every((g) => g.isZero())).toBe(true);
    const f = deriveFloating(example('solo12-floating.json'));
    expect(f.G[2]!.variables().size).toBe(1); // −m g_z
    expect(f.G.slice(6).some((g) => !g.isZero())).toBe(true);
  });
});
