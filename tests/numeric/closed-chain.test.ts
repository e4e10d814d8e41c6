/**
 * Closed loops (issue 33 part 2, numeric/closed-chain.ts, closed-chain-dynamics.ts):
 * - a four-bar's passive angles against the cosine rule, the example's and random crank-rockers'
 *   in planes turned every way, over whole turns of the crank;
 * - its actuated torque against Lagrange's equation built from that analytic geometry alone
 *   (T = Σ ½ m |ċ|² + ½ I φ̇², V = −Σ m g·c, their derivatives by central differences);
 * - the palletizer's parallelogram against the same tree coupled linearly (a "coupling"
 *   matrix: the equivalent coupled model);
 * - the constrained (KKT), reduced and inverse dynamics agree with each other on the Delta;
 * - the bad loops get one message naming the loop, frame, row or joint.
 * Pinocchio's constraintDynamics: closed-chain-pinocchio.test.ts; simulation:
 * closed-chain-simulation.test.ts.
 */
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import { closedChainOf, assemble, loopError } from '../../src/numeric/closed-chain';
import { closedFormPose } from '../../src/numeric/closed-chain-geometry';
import {
  closedChainInverse,
  constrainedForward,
  reducedDynamics,
} from '../../src/numeric/closed-chain-dynamics';
import { coupledDynamicsAtState } from '../../src/numeric/coupled';
import { couplingOf } from '../../src/model/coupling';
import { numericRobot } from '../../src/numeric/numeric-robot';
import { parseRobot, parseRobotOrThrow } from '../../src/robot/parse';
import { RobotConfigError } from '../../src/robot/types';
import { EXAMPLES_DIR } from '../helpers/paths';
import { rng, uniform } from '../helpers/random';
import {
  analyticPassive,
  apply,
  EXAMPLE,
  fourBarDoc,
  fourBarGeometry,
  randomFourBar,
  wrap,
  type Doc,
} from '../helpers/four-bar';

const loopExample = (f: string): Doc =>
  JSON.parse(readFileSync(join(EXAMPLES_DIR, 'loops', f), 'utf8')) as Doc;

describe('a four-bar against the cosine rule', () => {
  it('the example file is the four-bar above', () => {
    const file = loopExample('four-bar.json');
    const mine = fourBarDoc(EXAMPLE);
    const q = (d: Doc) => closedChainOf(parseRobotOrThrow(d))!;
    for (const q1 of [0.4, -1.1, 2.5])
      expect(assemble(q(file), [q1])).toEqual(
        assemble(q(mine), [q1]).map((x) => expect.closeTo(x, 12)),
      );
  });

  it.each(['in closed form', "by Newton's method"])(
    'the passive angles over whole turns of the crank %s, the example and random ones',
    (route) => {
      const r = rng(3301);
      for (const fb of [EXAMPLE, ...Array.from({ length: 12 }, () => randomFourBar(r))]) {
        const found = closedChainOf(parseRobotOrThrow(fourBarDoc(fb)))!;
        expect(found.notes.join()).toMatch(/row z: implied by the other rows/);
        expect(found.notes.join()).toMatch(/loop "c" is a planar four-bar: .* by the cosine rule/);
        expect(found.closedForm?.kind).toBe('four-bar');
        const chain = route === 'in closed form' ? found : { ...found, closedForm: undefined };
        let guess = chain.reference;
        let worst = 0;
        // forward and back over two turns, as a motion would go (each pose from the last)
        for (let k = 0; k <= 400; k++) {
          const q1 = 4 * Math.PI * Math.sin((k / 400) * Math.PI);
          const q = assemble(chain, [q1], guess);
          // (the closed form itself gave it, not Newton after it)
          if (chain.closedForm)
            expect(closedFormPose(chain, chain.closedForm, [q1], guess)).toEqual(q);
          // whole turns followed: each passive angle moves little from the last pose
          q.forEach((x, i) => expect(Math.abs(x - guess[i]!)).toBeLessThan(1));
          guess = q;
          const [q2, q3] = analyticPassive(fb, q1)!;
          worst = Math.max(worst, Math.abs(wrap(q[1]! - q2)), Math.abs(wrap(q[2]! - q3)));
          // (every row: a turned plane's out-of-plane row, dropped as implied, is round-off)
          expect(loopError(chain, q).position).toBeLessThan(1e-13);
        }
        expect(worst).toBeLessThan(1e-11);
      }
    },
  );

  it("the crank's torque is Lagrange's equation of the analytic geometry", () => {
    const r = rng(3302);
    for (const fb of [EXAMPLE, ...Array.from({ length: 6 }, () => randomFourBar(r))]) {
      const chain = closedChainOf(parseRobotOrThrow(fourBarDoc(fb)))!;
      // each link's centre of mass (base axes) and absolute angle in its plane, at q1
      const bodies = (q1: number) => {
        const [q2, q3] = analyticPassive(fb, q1)!;
        const th = fb.theta0 + q1;
        const g0 = fourBarGeometry(fb, fb.theta0)!;
        const B0 = [fb.a * Math.cos(fb.theta0), fb.a * Math.sin(fb.theta0)];
        const phi = Math.atan2(g0.C[1]! - B0[1]!, g0.C[0]! - B0[0]!) + q1 + q2;
        const psi = Math.atan2(g0.C[1]!, g0.C[0]! - fb.d) + q3;
        const B = [fb.a * Math.cos(th), fb.a * Math.sin(th)];
        const inPlane = [
          [(fb.a / 2) * Math.cos(th), (fb.a / 2) * Math.sin(th)],
          [B[0]! + (fb.b / 2) * Math.cos(phi), B[1]! + (fb.b / 2) * Math.sin(phi)],
          [fb.d + (fb.c / 2) * Math.cos(psi), (fb.c / 2) * Math.sin(psi)],
        ];
        return { c: inPlane.map(([x, y]) => apply(fb.plane, [x!, y!, 0])), angle: [th, phi, psi] };
      };
      const lengths = [fb.a, fb.b, fb.c];
      const inertia = lengths.map((l, i) => (fb.masses[i]! * l * l) / 12);
      // 4th-order central differences
      const h = 1e-3;
      const d1 = (f: (x: number) => number, x: number) =>
        (f(x - 2 * h) - 8 * f(x - h) + 8 * f(x + h) - f(x + 2 * h)) / (12 * h);
      const vec = (f: (x: number) => number[], x: number) =>
        f(x).map((_, i) => d1((y) => f(y)[i]!, x));
      const mass = (x: number) => {
        let m = 0;
        for (let i = 0; i < 3; i++) {
          const dc = vec((y) => bodies(y).c[i]!, x);
          const dphi = d1((y) => unwrapNear(bodies(y).angle[i]!, bodies(x).angle[i]!), x);
          m += fb.masses[i]! * (dc[0]! ** 2 + dc[1]! ** 2 + dc[2]! ** 2) + inertia[i]! * dphi ** 2;
        }
        return m;
      };
      const potential = (x: number) =>
        bodies(x).c.reduce(
          (V, c, i) =>
            V -
            fb.masses[i]! *
              (fb.gravity[0]! * c[0]! + fb.gravity[1]! * c[1]! + fb.gravity[2]! * c[2]!),
          0,
        );
      for (const [q1, qd1, qdd1] of [
        [0.3, 1.2, -0.7],
        [2.1, -2, 1.5],
        [-2.6, 0.5, 3],
      ] as const) {
        const lagrange = mass(q1) * qdd1 + 0.5 * d1(mass, q1) * qd1 * qd1 + d1(potential, q1);
        const ours = closedChainInverse(chain, [q1], [qd1], [qdd1]).tau[0]!;
        expect(Math.abs(ours - lagrange)).toBeLessThan(1e-8 * Math.max(1, Math.abs(lagrange)));
        expect(reducedDynamics(chain, [q1], [0]).M[0]![0]).toBeCloseTo(mass(q1), 9);
      }
    }
  });
});

/** x + 2πk nearest to `near` (the angles are differentiated without their wrap). */
function unwrapNear(x: number, near: number): number {
  return near + wrap(x - near);
}

describe('a parallelogram', () => {
  it("the palletizer's parallelogram is its tree coupled linearly, q_e = q2 − q1, q_r = q1 − q2", () => {
    const doc = loopExample('palletizer.json');
    const chain = closedChainOf(parseRobotOrThrow(doc))!;
    // the equivalent coupled model: the same tree, no loop, q = G [q1; q2]
    const coupledDoc = {
      ...doc,
      links: doc.links.map((l) => {
        const open = { ...l };
        delete open.actuated;
        return open;
      }),
      loops: undefined,
      coupling: {
        matrix: [
          [1, 0],
          [-1, 1],
          [0, 1],
          [1, -1],
        ],
        offset: [0, 0, 0, 0],
      },
    };
    delete coupledDoc.loops;
    // found linear, and solved so
    expect(chain.closedForm?.kind).toBe('linear');
    expect(chain.notes.join()).toMatch(
      /passive joints linear in the actuated ones \(a parallelogram\): elbow = -shoulder \+ crank, link_rod = shoulder - crank/,
    );
    const coupled = parseRobotOrThrow(coupledDoc);
    const nr = numericRobot(coupled);
    const G = couplingOf(coupled)!;
    const r = rng(3303);
    for (let k = 0; k < 10; k++) {
      const y = [uniform(r, -0.8, 0.8), uniform(r, -0.8, 0.8)];
      if (Math.abs(y[0]! - y[1]!) > 1.2) continue; // away from the parallelogram's flat pose
      const yd = [uniform(r, -2, 2), uniform(r, -2, 2)];
      const ydd = [uniform(r, -3, 3), uniform(r, -3, 3)];
      const inv = closedChainInverse(chain, y, yd, ydd);
      expect(inv.q).toEqual(
        [y[0], y[1]! - y[0]!, y[1], y[0]! - y[1]!].map((x) => expect.closeTo(x!, 13)),
      );
      const ref = coupledDynamicsAtState(nr, G, y, yd, ydd);
      const red = reducedDynamics(chain, y, yd);
      const scale = Math.max(...ref.tau.map(Math.abs));
      for (let i = 0; i < 2; i++) {
        expect(Math.abs(inv.tau[i]! - ref.tau[i]!)).toBeLessThan(1e-9 * scale);
        expect(Math.abs(red.G[i]! - ref.G[i]!)).toBeLessThan(1e-9 * scale);
        for (let j = 0; j < 2; j++)
          expect(Math.abs(red.M[i]![j]! - ref.M[i]![j]!)).toBeLessThan(
            1e-9 * Math.abs(ref.M[0]![0]!),
          );
      }
    }
  });
});

describe('constrained, reduced and inverse dynamics agree', () => {
  it('on the Delta: the torques of a motion drive that motion through the KKT system', () => {
    const chain = closedChainOf(parseRobotOrThrow(loopExample('delta.json')))!;
    expect(chain.active.map((j) => chain.model.links[j]!.name)).toEqual(['hip1', 'hip2', 'hip3']);
    expect(chain.rows.length).toBe(9);
    // three loops: Newton's method
    expect(chain.closedForm).toBeUndefined();
    const r = rng(3304);
    let guess = chain.reference;
    for (let k = 0; k < 10; k++) {
      const qa = [0, 0, 0].map(() => uniform(r, -0.6, 0.6));
      const qda = [0, 0, 0].map(() => uniform(r, -2, 2));
      const qdda = [0, 0, 0].map(() => uniform(r, -5, 5));
      const inv = closedChainInverse(chain, qa, qda, qdda, guess);
      guess = inv.q;
      // τ without friction (constrainedForward's τ is the joints' torque, friction apart)
      const friction = chain.active.map((j) => chain.robot.links[j]!.viscous * inv.qd[j]!);
      const tau = new Array<number>(chain.n).fill(0);
      chain.active.forEach((j, i) => (tau[j] = inv.tau[i]! - friction[i]!));
      const f = constrainedForward(chain, inv.q, inv.qd, tau);
      const scale = Math.max(1, ...inv.qdd.map(Math.abs));
      f.qdd.forEach((x, i) => expect(Math.abs(x - inv.qdd[i]!)).toBeLessThan(1e-9 * scale));
      f.lambda.forEach((x, i) => expect(x).toBeCloseTo(inv.lambda[i]!, 8));
      // and the reduced equations: M_a q̈_a + h_a = τ_a − friction
      const red = reducedDynamics(chain, qa, qda, guess);
      red.M.forEach((row, i) => {
        const lhs = row.reduce((s, m, j) => s + m * qdda[j]!, red.h[i]!);
        expect(Math.abs(lhs - (inv.tau[i]! - friction[i]!))).toBeLessThan(
          1e-9 * Math.max(1, Math.abs(lhs)),
        );
      });
    }
  });
});

describe('bad loops get one message naming what is wrong', () => {
  const message = (doc: unknown): string => {
    const p = parseRobot(doc);
    if (!p.ok) return p.errors.map((e) => `${e.path}: ${e.message}`).join('\n');
    try {
      closedChainOf(p.robot);
      return '';
    } catch (e) {
      if (!(e instanceof RobotConfigError)) throw e;
      return e.message;
    }
  };
  const fourBar = loopExample('four-bar.json');
  const withLink = (i: number, patch: Record<string, unknown>): Doc => ({
    ...fourBar,
    links: fourBar.links.map((l, k) => (k === i ? { ...l, ...patch } : l)),
  });

  it('frames that do not meet at q = 0, saying by how much', () => {
    expect(message(withLink(2, { xyz: [0.41, 0, 0] }))).toMatch(
      /loops\[0\]\.frames: loop "coupler-rocker": frames "coupler_tip" and "rocker_tip" do not meet at q = 0: 10 mm apart/,
    );
  });
  it('π/2 written as 1.5708 still assembles (Newton closes the rounding)', () => {
    const doc = withLink(0, { rpy: [0, 0, 1.5708] });
    expect(message(doc)).toBe('');
    const chain = closedChainOf(parseRobotOrThrow(doc))!;
    expect(loopError(chain, chain.reference).position).toBeLessThan(1e-15);
  });
  it('a weld on a four-bar over-constrains it: the row that would hold the crank is named', () => {
    // the rocker's tip frame turned as the coupler's at q = 0, so that the weld meets there
    const fb = fourBarDoc(EXAMPLE);
    const turn = (fb.links[0]!.rpy as number[])[2]! + (fb.links[1]!.rpy as number[])[2]!;
    const weld = {
      ...fb,
      frames: [
        { name: 'coupler_tip', link: 'coupler', xyz: [EXAMPLE.b, 0, 0] },
        {
          name: 'rocker_tip',
          link: 'rocker',
          xyz: [EXAMPLE.c, 0, 0],
          rpy: [0, 0, turn - (fb.links[2]!.rpy as number[])[2]!],
        },
      ],
      loops: [{ name: 'weld', frames: ['coupler_tip', 'rocker_tip'], type: '6D' }],
    };
    expect(message(weld)).toMatch(
      /over-constrain the mechanism: loop "weld" row ωz would hold the actuated joints/,
    );
  });
  it('a passive joint the loops do not hold is named', () => {
    const doc = {
      ...fourBar,
      links: [
        ...fourBar.links,
        { name: 'dangling', type: 'R', xyz: [0.1, 0, 0], mass: 1, com: [0, 0, 0], actuated: false },
      ],
    };
    expect(message(doc)).toMatch(/do not hold passive joint "dangling" \(joint 4\)/);
  });
  it('a passive joint without loops, a missing frame, a loop on one link', () => {
    const open: Doc = { ...fourBar };
    delete open.loops;
    expect(message(open)).toMatch(/links\[1\]\.actuated: a passive joint .* needs a loop/);
    expect(
      message({ ...fourBar, loops: [{ name: 'x', frames: ['coupler_tip', 'nowhere'] }] }),
    ).toMatch(/loops\[0\]\.frames\[1\]: loop "x": there is no frame "nowhere"/);
    expect(
      message({
        ...fourBar,
        loops: [{ name: 'x', frames: ['coupler_tip', 'coupler'], type: '3D' }],
      }),
    ).toMatch(/loop "x": both frames are fixed to link 2/);
    expect(
      message({
        ...fourBar,
        loops: [{ name: 'x', frames: ['coupler_tip', 'rocker_tip'], type: '2D' }],
      }),
    ).toMatch(/loops\[0\]\.type: loop "x": must be "6D" \(a weld\) or "3D"/);
  });
  it('a pose the mechanism cannot reach is an error, not a wrong pose', () => {
    // a crank longer than the rocker can follow: no assembly beyond some angle
    const doc = withLink(0, {});
    const chain = closedChainOf(parseRobotOrThrow(doc))!;
    const long = { ...EXAMPLE, a: 0.3, c: 0.25 };
    const c2 = closedChainOf(parseRobotOrThrow(fourBarDoc(long)))!;
    expect(() => assemble(c2, [Math.PI])).toThrow(/cannot close|singular/);
    expect(chain.n).toBe(3);
  });
});
