/**
 * The two routes (link-frame energy and the paper's Lagrange-Euler) give structurally
 * equal canonical polynomials in exact arithmetic, and the paper's H_ijk equals the
 * Christoffel symbols computed from D (both are the symmetric coefficients of the same
 * quadratic form). In floating point the two routes round differently, so they agree to
 * 1e-9 at random states instead.
 */
import { fixedBaseExamples } from '../helpers/paths';
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import { derive, type Derivation } from '../../src/dynamics/derive';
import { buildReport } from '../../src/dynamics/report';
import { parseRobotOrThrow } from '../../src/robot/parse';
import { rng } from '../helpers/random';
import { randomRobot, randomState } from '../helpers/random-robot';
import { evaluateDerivation } from '../../src/numeric/evaluate-derivation';
import { relativeError } from '../helpers/compare';
import { expectSameClosedForm } from '../helpers/same-derivation';

const EXAMPLES = join(__dirname, '../../examples');

/** Every printed entry of the report (all but its header, which names the route). */
function printed(d: Derivation): string {
  const { equations, D, christoffel, C, G, T0 } = buildReport(d);
  return JSON.stringify({ equations, D, christoffel, C, G, T0 });
}

const examples = fixedBaseExamples().filter((f) => f.endsWith('.json'));

describe('energy route = Lagrange-Euler route, structurally', () => {
  for (const file of examples) {
    const model = parseRobotOrThrow(JSON.parse(readFileSync(join(EXAMPLES, file), 'utf8')));
    if (model.links.length > 6) continue;
    it(`examples/${file}`, () => {
      const a = derive(model, { method: 'energy', exact: true });
      const b = derive(model, { method: 'lagrange-euler', exact: true });
      // a: Christoffel symbols from D; b: the paper's H from second derivatives of T
      expectSameClosedForm(a, b);
      // and print the same: the display depends on the polynomial, not on the route
      expect(printed(a)).toBe(printed(b));
    });
  }
  for (let seed = 1; seed <= 12; seed++) {
    const r = rng(seed * 7919);
    const n = 1 + (seed % 4);
    const convention = seed % 2 ? 'standard' : 'modified';
    const inertiaFrame = seed % 3 ? 'com' : 'origin';
    it(`random ${n}-joint robot, ${convention} DH, inertia about ${inertiaFrame} (seed ${seed})`, () => {
      const model = parseRobotOrThrow(
        randomRobot(r, { n, convention, inertiaFrame, symbolic: 0.6 }),
      );
      expectSameClosedForm(
        derive(model, { method: 'energy', exact: true }),
        derive(model, { method: 'lagrange-euler', exact: true }),
      );
    });
    it(`the same robot in floating point: the routes agree to 1e-9 (seed ${seed})`, () => {
      const model = parseRobotOrThrow(
        randomRobot(rng(seed * 7919), { n, convention, inertiaFrame, symbolic: 0.6 }),
      );
      const a = derive(model, { method: 'energy' });
      const b = derive(model, { method: 'lagrange-euler' });
      const s = randomState(rng(seed), n);
      const [x, y] = [evaluateDerivation(a, s), evaluateDerivation(b, s)];
      const floor = Math.max(...y.M.flat().map(Math.abs));
      for (const key of ['tau', 'M', 'G', 'Cqd'] as const)
        expect(relativeError(x[key], y[key], 1e-6 * floor), key).toBeLessThan(1e-9);
    });
  }
});

describe('the potential energy', () => {
  it('gives G = ∂V/∂q exactly', () => {
    for (let seed = 1; seed <= 6; seed++) {
      const model = parseRobotOrThrow(
        randomRobot(rng(seed * 31), {
          n: 1 + (seed % 5),
          symbolic: 0.5,
          convention: seed % 2 ? 'standard' : 'modified',
        }),
      );
      const d = derive(model, { exact: true });
      d.G.forEach((g, i) => expect(d.V.derivative(d.joints[i]!.dRules).equals(g)).toBe(true));
    }
  });
});
