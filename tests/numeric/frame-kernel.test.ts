/**
 * The page's frame kernel (issue 31 part 6): the generated pose and Jacobian of a frame
 * (codegen/frame-spec.ts) equal the numeric frames; the manipulability ellipsoid's axes are
 * J_p J_pᵀ's eigenvectors; damped least squares brings the Panda's tool to a reachable point
 * within 1 mm, inside the joint limits; τ_ext = Jᵀ w equals the numeric wrenches'.
 */
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import { frameSpec } from '../../src/codegen/frame-spec';
import {
  dlsStep,
  instantiateFrameKernel,
  manipulabilityEllipsoid,
  wrenchTorque,
} from '../../src/numeric/frame-kernel';
import { framesAtState } from '../../src/numeric/frames';
import { numericRobot } from '../../src/numeric/numeric-robot';
import { externalTorques, resolveWrenches } from '../../src/numeric/wrenches';
import { parseRobotOrThrow } from '../../src/robot/parse';
import { importUrdf } from '../../src/urdf/urdf-import';
import { relativeError } from '../helpers/compare';
import { URDF_DIR } from '../helpers/paths';
import { rng, uniform } from '../helpers/random';
import { randomRobot, randomState } from '../helpers/random-robot';

const panda = parseRobotOrThrow(
  importUrdf(readFileSync(join(URDF_DIR, 'panda.urdf'), 'utf8'), { tip: 'panda_hand' }).doc,
);

describe('the frame kernel', () => {
  it('pose and Jacobian equal the numeric frames (the Panda, random robots with symbols)', () => {
    const robots = [
      [panda, 'panda_hand_tcp'],
      [
        parseRobotOrThrow({
          ...randomRobot(rng(61), { n: 5, convention: 'modified', symbolic: 0.5 }),
          tool: { xyz: [0.1, 0, 0.05], rpy: [0.2, 0, 0] },
        }),
        'tool',
      ],
      [parseRobotOrThrow(randomRobot(rng(62), { n: 4, convention: 'urdf', tree: true })), 'link3'],
    ] as const;
    for (const [model, frame] of robots) {
      const k = instantiateFrameKernel(frameSpec(model, frame));
      const nr = numericRobot(model);
      for (let s = 0; s < 3; s++) {
        const st = randomState(rng(s), model.links.length);
        const x = framesAtState(model, nr, [frame], st.q, st.qd).frames[frame]!;
        const { R, pos, J } = k.at(st.q);
        expect(
          relativeError(
            Array.from(R),
            x.pose.slice(0, 3).flatMap((r) => r.slice(0, 3)),
          ),
        ).toBeLessThan(1e-12);
        expect(
          relativeError(
            Array.from(pos),
            x.pose.slice(0, 3).map((r) => r[3]!),
          ),
        ).toBeLessThan(1e-12);
        expect(relativeError(Array.from(J), x.J.local_world_aligned.flat())).toBeLessThan(1e-12);
      }
    }
  });

  it('the ellipsoid: J_p J_pᵀ a = r² a for each axis; r1 r2 r3 is Yoshikawa’s measure', () => {
    const k = instantiateFrameKernel(frameSpec(panda, 'panda_hand_tcp'));
    const q = randomState(rng(4), 7).q;
    const { J } = k.at(q);
    const e = manipulabilityEllipsoid(J, 7);
    for (let a = 0; a < 3; a++) {
      const v = e.axes[a]!;
      const Av = [0, 1, 2].map((r) =>
        [0, 1, 2].reduce(
          (s, c) =>
            s +
            v[c]! *
              Array.from({ length: 7 }, (_, j) => J[r * 7 + j]! * J[c * 7 + j]!).reduce(
                (x, y) => x + y,
              ),
          0,
        ),
      );
      expect(
        relativeError(
          Av,
          v.map((x) => x * e.radii[a]! ** 2),
        ),
      ).toBeLessThan(1e-10);
    }
    const m = framesAtState(panda, numericRobot(panda), ['panda_hand_tcp'], q, q).frames
      .panda_hand_tcp!.manipulability;
    expect(e.radii[0]! * e.radii[1]! * e.radii[2]!).toBeCloseTo(m.yoshikawa, 10);
  });

  it('damped least squares: the tool reaches reachable points within 1 mm, inside the limits', () => {
    const k = instantiateFrameKernel(frameSpec(panda, 'panda_hand_tcp'));
    const lower = panda.links.map((l) => l.limits![0]);
    const upper = panda.links.map((l) => l.limits![1]);
    const r = rng(9);
    for (let t = 0; t < 10; t++) {
      // a point the arm reaches: the tool at a random q within the limits
      const goal = Float64Array.from(lower, (lo, i) => uniform(r, lo, upper[i]!));
      const target = Array.from(k.at(goal).pos);
      const q = Float64Array.from(lower, (lo, i) =>
        Math.min(upper[i]!, Math.max(lo, goal[i]! + uniform(r, -0.3, 0.3))),
      );
      let left = Infinity;
      for (let step = 0; step < 100 && left > 1e-4; step++)
        left = dlsStep(k, q, target, lower, upper, 0.02);
      const reached = Math.hypot(...Array.from(k.at(q).pos, (x, i) => x - target[i]!));
      expect(reached).toBeLessThan(1e-3);
      q.forEach((x, i) => {
        expect(x).toBeGreaterThanOrEqual(lower[i]!);
        expect(x).toBeLessThanOrEqual(upper[i]!);
      });
    }
  });

  it('τ_ext = Jᵀ w equals the numeric wrenches’ torques', () => {
    const k = instantiateFrameKernel(frameSpec(panda, 'panda_hand_tcp'));
    const q = randomState(rng(12), 7).q;
    const w = [3, -2, 5, 0.4, -0.1, 0.2];
    const out = new Float64Array(7);
    wrenchTorque(k, q, w, out);
    const ext = externalTorques(
      numericRobot(panda),
      resolveWrenches(panda, [
        {
          frame: 'panda_hand_tcp',
          force: [3, -2, 5],
          moment: [0.4, -0.1, 0.2],
          reference: 'local_world_aligned',
        },
      ]),
      q,
    );
    expect(relativeError(Array.from(out), ext)).toBeLessThan(1e-12);
  });
});
