import fc from 'fast-check';
import { describe, expect, it } from 'vitest';
import { compactAngleSums, expandAngleSums } from '../../src/cas/angle-sums';
import { Poly } from '../../src/cas/poly';
import { Rational } from '../../src/cas/rational';
import { Real } from '../../src/cas/real';
import { paramVar, trigPair, varInfo } from '../../src/cas/variables';

/**
 * The compaction C_A C_B − S_A S_B → C_{A+B}, S_A C_B + C_A S_B → S_{A+B} rules rounds out
 * by a hash of each term's coefficient and per-angle exponents (mayHoldPair): a pair it
 * can make must never be missed, and whatever it makes must expand back exactly.
 */
const joints = [701, 702, 703].map((j) => trigPair(`q${j}`, { joint: j }));
const [J1, J2] = joints;
const params = ['as_a', 'as_b', 'as_c'].map((n) => Poly.variable(paramVar(n)));
const atoms = [...params, ...joints.flatMap((p) => [Poly.variable(p.sin), Poly.variable(p.cos)])];

const term = fc
  .tuple(
    fc.integer({ min: -4, max: 4 }).filter((k) => k !== 0),
    fc.array(fc.nat({ max: atoms.length - 1 }), { maxLength: 4 }),
  )
  .map(([k, factors]) => factors.reduce((acc, i) => acc.mul(atoms[i]!), Poly.constant(k)));
const poly = fc.array(term, { maxLength: 12 }).map((ts) => Poly.sum(ts));

const planter = Poly.variable(paramVar('as_planted'));

const angleSumVariables = (p: Poly) =>
  [...p.variables()].filter((i) => varInfo(i).angleSum !== undefined).length;

describe('angle-sum compaction', () => {
  it('expands back to the polynomial exactly', () => {
    fc.assert(
      fc.property(poly, (p) => {
        expect(expandAngleSums(compactAngleSums(p)).equals(p)).toBe(true);
      }),
      { numRuns: 300 },
    );
  });

  it('always finds a pair c·M·(C1 C2 − S1 S2) planted among other terms', () => {
    const [s1, c1, s2, c2] = [J1!.sin, J1!.cos, J2!.sin, J2!.cos].map((v) => Poly.variable(v));
    const pair = c1!.mul(c2!).sub(s1!.mul(s2!));
    fc.assert(
      fc.property(poly, fc.nat({ max: 2 }), fc.integer({ min: -9, max: 9 }), (rest, i, k) => {
        // M holds a parameter the other terms never do: they can neither add to the pair's
        // terms nor take one of them into another pair
        const planted = pair
          .mul(params[i]!)
          .mul(planter)
          .scale(Rational.of(k === 0 ? 1 : k))
          .add(rest);
        const compact = compactAngleSums(planted);
        expect(angleSumVariables(compact)).toBeGreaterThan(0);
        expect(expandAngleSums(compact).equals(planted)).toBe(true);
      }),
      { numRuns: 200 },
    );
  });

  it('finds a pair of measured coefficients equal only within rounding', () => {
    const [s1, c1, s2, c2] = [J1!.sin, J1!.cos, J2!.sin, J2!.cos].map((v) => Poly.variable(v));
    const a = params[0]!;
    // 0.1 + 0.2 and 0.3 differ in the last bit: the same number, as Real.equals has it
    const p = s1!
      .mul(c2!)
      .mul(a)
      .scale(Real.of(0.1 + 0.2))
      .add(c1!.mul(s2!).mul(a).scale(Real.of(0.3)));
    expect(angleSumVariables(compactAngleSums(p))).toBe(1);
  });
});
