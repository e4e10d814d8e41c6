/**
 * The numeric kernels (codegen/numeric-kernels.ts): the recursion and the regressor written
 * out as straight-line JavaScript per robot, against the same algorithms run on doubles
 * (numeric/newton-euler.ts, algorithms/regressor.ts over numberField), on random chains and
 * trees of every convention with friction, and the regressor's Y π against τ.
 */
import { describe, expect, it } from 'vitest';
import { newtonEulerLinks } from '../../src/algorithms/newton-euler';
import { LINK_PARAMETERS, regressor } from '../../src/algorithms/regressor';
import { inverseDynamicsKernel, regressorKernel } from '../../src/codegen/numeric-kernels';
import { frictionTorque, rnea } from '../../src/numeric/newton-euler';
import { numericRobot, type NumericRobot } from '../../src/numeric/numeric-robot';
import { parseRobotOrThrow } from '../../src/robot/parse';
import { numberField } from '../../src/spatial/field';
import { relativeError } from '../helpers/compare';
import { rng } from '../helpers/random';
import { randomRobot, randomState } from '../helpers/random-robot';

const CASES = (['standard', 'modified', 'urdf'] as const).flatMap((convention) =>
  [false, true].map((tree) => ({ convention, tree })),
);
const PER_LINK = LINK_PARAMETERS + 3;

/** π of each link about its frame origin: XX XY XZ YY YZ ZZ MX MY MZ M, then Ia, Fv, Fc. */
function standardParameters(robot: NumericRobot): number[] {
  return robot.links.flatMap((l) => {
    const [c, m, I] = [l.com, l.mass, l.inertiaCom];
    const r2 = c[0] ** 2 + c[1] ** 2 + c[2] ** 2;
    // I_O = I_c + m (|c|² E − c cᵀ)
    const J = (a: number, b: number) => I[a]![b]! + m * ((a === b ? r2 : 0) - c[a]! * c[b]!);
    const inertial = [J(0, 0), J(0, 1), J(0, 2), J(1, 1), J(1, 2), J(2, 2)];
    return [...inertial, m * c[0], m * c[1], m * c[2], m, l.Ia, l.viscous, l.coulomb];
  });
}

describe.each(CASES)('numeric kernels, $convention joints, tree: $tree', ({ convention, tree }) => {
  const seeds = [1, 2, 3, 4, 5, 6];
  it.each(seeds)('τ equals the recursion on doubles (seed %i)', (seed) => {
    const r = rng(seed * 97 + (tree ? 7 : 0));
    const n = 2 + Math.floor(r() * 6);
    const robot = numericRobot(
      parseRobotOrThrow(randomRobot(r, { n, convention, tree, friction: true, symbolic: 0.3 })),
    );
    const k = inverseDynamicsKernel(robot);
    const out = new Float64Array(n);
    for (let t = 0; t < 5; t++) {
      const { q, qd, qdd } = randomState(r, n);
      k(q, qd, qdd, out);
      expect(relativeError(Array.from(out), rnea(robot, q, qd, qdd, true))).toBeLessThan(1e-12);
    }
  });

  it.each(seeds)('Y equals the regressor on doubles, and Y π = τ (seed %i)', (seed) => {
    const r = rng(seed * 31 + (tree ? 3 : 0));
    const n = 2 + Math.floor(r() * 5);
    const robot = numericRobot(
      parseRobotOrThrow(randomRobot(r, { n, convention, tree, friction: true })),
    );
    const k = regressorKernel(robot, true);
    expect(k.P).toBe(n * PER_LINK);
    const Y = new Float64Array(n * k.P);
    const pi = standardParameters(robot);
    const links = newtonEulerLinks(numberField, robot);
    for (let t = 0; t < 4; t++) {
      const { q, qd, qdd } = randomState(r, n);
      k.evaluate(q, qd, qdd, Y);
      const reference = new Float64Array(n * k.P);
      regressor(numberField, links, { q, qd, qdd, gravity: robot.gravity }, (i, j, c, y) => {
        reference[i * k.P + j * PER_LINK + c] = y;
      });
      for (let j = 0; j < n; j++) {
        const o = j * k.P + j * PER_LINK + LINK_PARAMETERS;
        [reference[o], reference[o + 1], reference[o + 2]] = [qdd[j]!, qd[j]!, Math.sign(qd[j]!)];
      }
      // the kernel writes the structurally non-zero entries: a stale entry would show here
      expect(relativeError(Array.from(Y), Array.from(reference))).toBeLessThan(1e-12);
      const tau = Array.from({ length: n }, (_, i) =>
        pi.reduce((s, p, c) => s + Y[i * k.P + c]! * p, 0),
      );
      const F = frictionTorque(robot, qd);
      const expected = rnea(robot, q, qd, qdd, true).map((x, i) => x + F[i]!);
      expect(relativeError(tau, expected)).toBeLessThan(1e-10);
    }
  });
});
