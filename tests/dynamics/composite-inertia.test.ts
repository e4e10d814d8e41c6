import fc from 'fast-check';
import { describe, expect, it } from 'vitest';
import { Poly } from '../../src/cas/poly';
import { Rational } from '../../src/cas/rational';
import { paramVar, trigPair } from '../../src/cas/variables';
import { conjugateByPlanes } from '../../src/dynamics/composite-inertia';
import { dhTransform } from '../../src/dynamics/robot-polys';
import { column, matMul, type Mat3 } from '../../src/dynamics/vec';
import { quarterTurn, type Trig } from '../../src/robot/to-poly';

/**
 * moveInertia conjugates the composite body's tensor by a DH rotation in two plane
 * rotations (conjugateByPlanes); it must be the same canonical polynomial as R S Rᵀ by
 * 3×3 products, for either DH convention, joint angles and quarter or symbolic twists.
 */
const q = trigPair('q601', { joint: 601 });
const alpha = trigPair('ci_alpha', {});
const params = ['ci_a', 'ci_b', 'ci_c', 'ci_d'].map((n) => Poly.variable(paramVar(n)));
const atoms = [...params, Poly.variable(q.sin), Poly.variable(q.cos)];

const entry = fc
  .array(
    fc.tuple(
      fc.integer({ min: -3, max: 3 }),
      fc.array(fc.nat({ max: atoms.length - 1 }), { maxLength: 3 }),
    ),
    { maxLength: 4 },
  )
  .map((terms) =>
    Poly.sum(terms.map(([k, f]) => f.reduce((p, i) => p.mul(atoms[i]!), Poly.constant(k)))),
  );
const symmetric = fc
  .array(entry, { minLength: 6, maxLength: 6 })
  .map(([xx, xy, xz, yy, yz, zz]): Mat3 => [
    [xx!, xy!, xz!],
    [xy!, yy!, yz!],
    [xz!, yz!, zz!],
  ]);
const theta: Trig = { cos: Poly.variable(q.cos), sin: Poly.variable(q.sin) };
const twists: Trig[] = [0, 1, 2, 3].map(quarterTurn);
twists.push({ cos: Poly.variable(alpha.cos), sin: Poly.variable(alpha.sin) });
twists.push({ cos: Poly.constant(Rational.of(3, 5)), sin: Poly.constant(Rational.of(4, 5)) });

const transposed = (R: Mat3): Mat3 => [column(R, 0), column(R, 1), column(R, 2)];

describe('the composite body moved by a DH rotation', () => {
  for (const convention of ['standard', 'modified'] as const) {
    it(`conjugates by plane rotations as by 3×3 products (${convention} DH)`, () => {
      fc.assert(
        fc.property(symmetric, fc.nat({ max: twists.length - 1 }), fc.boolean(), (S, k, turn) => {
          // the joint angle itself, or shifted by a quarter turn (an offset of π/2)
          const th = turn ? { cos: theta.sin.neg(), sin: theta.cos } : theta;
          const A = dhTransform(convention, th, params[0]!, params[1]!, twists[k]!);
          const expected = matMul(matMul(A.R, S), transposed(A.R));
          const got = conjugateByPlanes(S, A.planes!);
          for (let r = 0; r < 3; r++)
            for (let s = 0; s < 3; s++) expect(got[r]![s]!.equals(expected[r]![s]!)).toBe(true);
        }),
        { numRuns: 150 },
      );
    });
  }
});
