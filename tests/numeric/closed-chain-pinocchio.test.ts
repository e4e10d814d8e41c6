/**
 * Closed loops against Pinocchio (issue 33 part 2): the four-bar and the Delta robot (three
 * loops) of examples/loops, pinocchio.constraintDynamics with RigidConstraintModel CONTACT_3D
 * and tight proximal settings (tests/fixtures/loops: the script that made the numbers, and its
 * own check against an exact KKT solve). At each stored state (q, v on the constraint, τ on the
 * actuated joints): q̈ to 1e-9, the loops' forces (Pinocchio's in frame A's axes, ours in the
 * base's), and the inverse dynamics of the closed chain giving back τ.
 */
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import { closedChainOf, loopError } from '../../src/numeric/closed-chain';
import { closedChainInverse, constrainedForward } from '../../src/numeric/closed-chain-dynamics';
import { parseRobotOrThrow } from '../../src/robot/parse';
import { EXAMPLES_DIR } from '../helpers/paths';

interface Fixture {
  robots: Record<
    string,
    {
      active: number[];
      passive: number[];
      states: {
        q: number[];
        v: number[];
        tau: number[];
        ddq: number[];
        lambda: number[];
        frameRotations: number[][][];
      }[];
    }
  >;
}

const fixture = JSON.parse(
  readFileSync(
    join(__dirname, '..', 'fixtures', 'loops', 'pinocchio-constraint-dynamics.json'),
    'utf8',
  ),
) as Fixture;

describe.each(['four-bar', 'delta'])('%s against pinocchio.constraintDynamics', (name) => {
  const robot = parseRobotOrThrow(
    JSON.parse(readFileSync(join(EXAMPLES_DIR, 'loops', `${name}.json`), 'utf8')),
  );
  const chain = closedChainOf(robot)!;
  const { states, active, passive } = fixture.robots[name]!;

  it('the same actuated and passive joints', () => {
    expect(chain.active).toEqual(active);
    expect(chain.passive).toEqual(passive);
    expect(states.length).toBeGreaterThanOrEqual(8);
  });

  it('q̈ to 1e-9 and the loops forces, at each state', () => {
    for (const s of states) {
      expect(loopError(chain, s.q).position).toBeLessThan(1e-13);
      const f = constrainedForward(chain, s.q, s.v, s.tau);
      const scale = Math.max(1, ...s.ddq.map(Math.abs));
      f.qdd.forEach((x, i) => expect(Math.abs(x - s.ddq[i]!)).toBeLessThan(1e-9 * scale));
      // Pinocchio's λ is in frame A's axes (LOCAL): ours is R_A λ, row by imposed row
      const world = s.frameRotations.flatMap((R, k) =>
        R.map((row) => row.reduce((acc, x, j) => acc + x * s.lambda[3 * k + j]!, 0)),
      );
      const big = Math.max(1, ...world.map(Math.abs));
      chain.rows.forEach((r, i) =>
        expect(Math.abs(f.lambda[i]! - world[3 * r.loop + r.row]!)).toBeLessThan(1e-9 * big),
      );
    }
  });

  it("the closed chain's inverse dynamics gives Pinocchio's τ back", () => {
    let guess = chain.reference;
    for (const s of states) {
      const inv = closedChainInverse(
        chain,
        active.map((j) => s.q[j]!),
        active.map((j) => s.v[j]!),
        active.map((j) => s.ddq[j]!),
        guess,
      );
      guess = inv.q;
      inv.q.forEach((x, i) => expect(x).toBeCloseTo(s.q[i]!, 11));
      inv.qdd.forEach((x, i) =>
        expect(Math.abs(x - s.ddq[i]!)).toBeLessThan(1e-9 * Math.max(1, Math.abs(s.ddq[i]!))),
      );
      // (ours includes the joints' friction, Pinocchio's τ none)
      active.forEach((j, i) => {
        const friction = chain.robot.links[j]!.viscous * s.v[j]!;
        expect(Math.abs(inv.tau[i]! - friction - s.tau[j]!)).toBeLessThan(
          1e-9 * Math.max(1, Math.abs(s.tau[j]!)),
        );
      });
    }
  });
});
