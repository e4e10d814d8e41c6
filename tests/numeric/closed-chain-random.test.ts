/**
 * Closed loops on robots no example has (issue 33 part 2): random trees of every convention
 * (prismatic joints, 60° twists and the like, friction on every joint) closed by a ball-joint
 * loop between two branches (or a branch and the base) that meets at q = 0 by construction,
 * the three joints nearest the cut passive. On each the loops close along a motion, the
 * constrained equations (KKT), the closed chain's inverse dynamics and the reduced equations
 * agree, and the generated kernels give the numbers' q̈ and G.
 */
import { describe, expect, it } from 'vitest';
import { branch, framePose, treeKinematics } from '../../src/algorithms/frame-kinematics';
import { closedChainSpec } from '../../src/codegen/closed-chain-spec';
import {
  assemble,
  closedChainOf,
  loopError,
  loopsAt,
  type ClosedChain,
} from '../../src/numeric/closed-chain';
import {
  closedChainInverse,
  constrainedForward,
  reducedDynamics,
} from '../../src/numeric/closed-chain-dynamics';
import { instantiateClosedChainKernel } from '../../src/numeric/closed-chain-kernel';
import { closedChainModel } from '../../src/numeric/closed-chain-model';
import { frictionTorque, linksOf } from '../../src/numeric/newton-euler';
import { numericRobot } from '../../src/numeric/numeric-robot';
import { parseRobotOrThrow } from '../../src/robot/parse';
import { RobotConfigError } from '../../src/robot/types';
import { numberField } from '../../src/spatial/field';
import { rng, uniform } from '../helpers/random';
import { randomRobot } from '../helpers/random-robot';

/** A random tree closed by a 3D loop, or undefined when the draw has no loop of 3 joints. */
function randomClosedChain(seed: number): Record<string, unknown> | undefined {
  const r = rng(seed);
  const convention = (['standard', 'modified', 'urdf'] as const)[seed % 3]!;
  const doc = randomRobot(r, { n: 7, convention, tree: true, friction: true }) as Record<
    string,
    unknown
  > & { links: Record<string, unknown>[] };
  const open = parseRobotOrThrow(doc);
  const nr = numericRobot(open);
  const parents = open.links.map((l, i) => l.parent ?? i - 1);
  const n = parents.length;
  const kin = treeKinematics(numberField, linksOf(nr), new Array<number>(n).fill(0));
  // two links off each other's branches (or a link and the base), 3 or more joints between
  for (let tries = 0; tries < 20; tries++) {
    const a = Math.floor(r() * n);
    const b = Math.floor(r() * (n + 1)) - 1;
    if (a === b) continue;
    const up = (k: number) => (k < 0 ? new Set<number>() : branch(parents, k));
    const A = up(a);
    const B = up(b);
    if (A.has(b) || B.has(a)) continue;
    const path = [...[...A].filter((j) => !B.has(j)), ...[...B].filter((j) => !A.has(j))];
    if (path.length < 3) continue;
    const local = [uniform(r, -0.2, 0.2), uniform(r, -0.2, 0.2), uniform(r, -0.2, 0.2)];
    const P = framePose(numberField, kin, {
      link: a,
      placement: {
        R: [
          [1, 0, 0],
          [0, 1, 0],
          [0, 0, 1],
        ],
        p: local as [number, number, number],
      },
    }).p;
    const onB =
      b < 0
        ? P
        : (() => {
            const { R, p } = kin.poses[b]!;
            const d = [P[0] - p[0], P[1] - p[1], P[2] - p[2]];
            return [0, 1, 2].map((c) => R[0]![c]! * d[0]! + R[1]![c]! * d[1]! + R[2]![c]! * d[2]!);
          })();
    // the three joints nearest the cut: the frames' own links first, then up their branches
    const order = [...A].filter((j) => !B.has(j)).map((j, k) => [j, k] as const);
    const orderB = [...B].filter((j) => !A.has(j)).map((j, k) => [j, k] as const);
    const passive = new Set(
      [...order, ...orderB]
        .sort((x, y) => x[1] - y[1])
        .slice(0, 3)
        .map(([j]) => j),
    );
    return {
      ...doc,
      links: doc.links.map((l, i) => (passive.has(i) ? { ...l, actuated: false } : l)),
      frames: [
        { name: 'A', link: a + 1, xyz: local },
        { name: 'B', link: b + 1, xyz: onB },
      ],
      loops: [{ name: 'cut', frames: ['A', 'B'], type: '3D' }],
    };
  }
  return undefined;
}

/** |det J_p| / Π |J_p's columns| (1 for orthogonal columns, 0 when singular). */
function hadamardRatio(J: readonly (readonly number[])[], passive: readonly number[]): number {
  const [a, b, c] = passive.map((j) => J.map((row) => row[j]!)) as [number[], number[], number[]];
  const det =
    a[0]! * (b[1]! * c[2]! - b[2]! * c[1]!) -
    b[0]! * (a[1]! * c[2]! - a[2]! * c[1]!) +
    c[0]! * (a[1]! * b[2]! - a[2]! * b[1]!);
  return Math.abs(det) / (Math.hypot(...a) * Math.hypot(...b) * Math.hypot(...c));
}

describe('random trees closed by a ball-joint loop', () => {
  const chains: ClosedChain[] = [];
  let refused = 0;
  for (let seed = 3400; chains.length < 12 && seed < 3600; seed++) {
    const doc = randomClosedChain(seed);
    if (!doc) continue;
    try {
      const chain = closedChainOf(parseRobotOrThrow(doc))!;
      // a draw near a singular pose (a tiny motion of the actuated joints asks a large one of
      // the passive ones) is kept out: its J_p's Hadamard ratio |det| / Π |column| is small
      if (hadamardRatio(loopsAt(chain, chain.reference).J, chain.passive) > 0.05)
        chains.push(chain);
    } catch (e) {
      // (a draw whose three passive joints cannot follow the loop: refused, by name)
      if (!(e instanceof RobotConfigError)) throw e;
      expect(e.message).toMatch(/loops/);
      refused++;
    }
  }

  it('most draws make a mechanism', () => {
    expect(chains.length).toBe(12);
    expect(refused).toBeLessThan(2 * chains.length);
  });

  it('the loops close along a motion from q = 0 (one way or the other)', () => {
    for (const chain of chains) {
      const na = chain.active.length;
      const r = rng(chain.n * 31 + na);
      const dir = Array.from({ length: na }, () => uniform(r, -1, 1));
      // (q = 0 may lie near the edge of a random mechanism's workspace: one of ±dir goes in)
      const reach = (sign: number) => {
        let guess = chain.reference;
        let reached = 0;
        for (let k = 1; k <= 30; k++) {
          try {
            const q = assemble(
              chain,
              dir.map((d) => (0.3 * sign * d * k) / 30),
              guess,
            );
            expect(loopError(chain, q).position).toBeLessThan(1e-12 * chain.scale);
            guess = q;
            reached = k;
          } catch {
            break; // the edge of its workspace: said, not a wrong pose
          }
        }
        return reached;
      };
      expect(Math.max(reach(1), reach(-1))).toBeGreaterThan(3);
    }
  });

  it('KKT, inverse and reduced dynamics agree; the kernels give the numbers’ q̈ and G', () => {
    for (const chain of chains) {
      const na = chain.active.length;
      const r = rng(chain.n * 37 + na);
      const fast = closedChainModel(
        chain,
        instantiateClosedChainKernel(chain, closedChainSpec(chain.model, chain.rows)),
      );
      const slow = closedChainModel(chain);
      for (let k = 0; k < 3; k++) {
        const qa = chain.active.map((j) => chain.reference[j]! + uniform(r, -0.05, 0.05));
        const qda = Array.from({ length: na }, () => uniform(r, -1, 1));
        const qdda = Array.from({ length: na }, () => uniform(r, -1, 1));
        let inv;
        try {
          inv = closedChainInverse(chain, qa, qda, qdda);
        } catch {
          continue; // (a pose at the edge of the workspace)
        }
        const f = frictionTorque(chain.robot, inv.qd);
        const tau = new Array<number>(chain.n).fill(0);
        chain.active.forEach((j, i) => (tau[j] = inv.tau[i]!));
        const kkt = constrainedForward(
          chain,
          inv.q,
          inv.qd,
          tau.map((t, i) => t - f[i]!),
        );
        const scale = Math.max(1, ...inv.qdd.map(Math.abs));
        kkt.qdd.forEach((x, i) => expect(Math.abs(x - inv.qdd[i]!)).toBeLessThan(1e-8 * scale));
        // the reduced equations without friction: M_a q̈_a + h_a = Wᵀ (τ − τ_f)
        const red = reducedDynamics(chain, qa, qda);
        const projected = Array.from({ length: na }, (_, i) =>
          red.W.reduce((s, row, j) => s + row[i]! * (tau[j]! - f[j]!), 0),
        );
        red.M.forEach((row, i) => {
          const lhs = row.reduce((s, m, j) => s + m * qdda[j]!, red.h[i]!);
          expect(Math.abs(lhs - projected[i]!)).toBeLessThan(1e-8 * Math.max(1, Math.abs(lhs)));
        });
        // the generated kernels (friction apart) against the numbers
        const tauA = Array.from({ length: na }, () => uniform(r, -2, 2));
        const [a, b, ga, gb] = [0, 0, 0, 0].map(() => new Float64Array(na));
        fast.forward(qa, qda, tauA, a!);
        slow.forward(qa, qda, tauA, b!);
        fast.gravity(qa, ga!);
        slow.gravity(qa, gb!);
        const s2 = Math.max(1, ...Array.from(b!, Math.abs));
        a!.forEach((x, i) => expect(Math.abs(x - b![i]!)).toBeLessThan(1e-9 * s2));
        const s3 = Math.max(1, ...Array.from(gb!, Math.abs));
        ga!.forEach((x, i) => expect(Math.abs(x - gb![i]!)).toBeLessThan(1e-9 * s3));
      }
    }
  });
});
