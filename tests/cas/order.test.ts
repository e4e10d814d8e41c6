import fc from 'fast-check';
import { describe, expect, it } from 'vitest';
import { monomialOf, multiplyMonomials, type Monomial } from '../../src/cas/monomial';
import { compareMonomialsForDisplay, inDisplayOrder } from '../../src/cas/order';
import { paramVar, trigPair } from '../../src/cas/variables';

/**
 * inDisplayOrder ranks the tokens of one call and compares packed ranks; the order must
 * be exactly that of the key strings (compareMonomialsForDisplay) it replaces.
 */
function monomialsOver(indices: readonly number[]) {
  const factor = fc.tuple(fc.constantFrom(...indices), fc.integer({ min: 1, max: 15 }));
  return fc
    .uniqueArray(fc.array(factor, { maxLength: 9 }), { minLength: 1, maxLength: 60 })
    .map((list) => {
      const terms = new Map<Monomial, number>();
      list.forEach((factors, k) => {
        // a variable once per monomial (its exponent the first drawn)
        const seen = new Set<number>();
        let m: Monomial = '';
        for (const [v, e] of factors) {
          if (seen.has(v)) continue;
          seen.add(v);
          m = multiplyMonomials(m, monomialOf(v, e));
        }
        terms.set(m, k);
      });
      return terms;
    });
}

function expectKeyOrder(terms: ReadonlyMap<Monomial, number>) {
  const expected = [...terms.keys()].sort(compareMonomialsForDisplay);
  expect(inDisplayOrder(terms).map((x) => x.m)).toEqual(expected);
}

describe('display order of monomials', () => {
  // names that share prefixes (a, a1, a11, ab), exponents of one and two digits, and more
  // tokens than one packed number holds (up to 9 factors)
  const names = ['a', 'a1', 'a11', 'ab', 'b', 'B', 'Ixx3', 'Ixy3', 'm2', 'm10', 'g'];
  const params = names.map((n) => paramVar(`ord_${n}`).index);
  const trig = [trigPair('q801', { joint: 801 }), trigPair('q802', { joint: 802 })];
  const all = [...params, ...trig.flatMap((p) => [p.sin.index, p.cos.index])];

  it('sorts as the key strings do', () => {
    fc.assert(fc.property(monomialsOver(all), expectKeyOrder), { numRuns: 300 });
  });

  it('sorts as the key strings do when a token is a prefix going on before "*"', () => {
    // "ord_z^1" is a prefix of "ord_z^1 x^1", which goes on with a space: ranks would put
    // it after "ord_z^12", the key strings before; the strings must decide
    const odd = [paramVar('ord_z').index, paramVar('ord_z^1 x').index, paramVar('ord_y').index];
    fc.assert(fc.property(monomialsOver(odd), expectKeyOrder), { numRuns: 300 });
  });

  it('puts higher degrees first and the empty monomial last', () => {
    const [x, y] = params;
    const terms = new Map<Monomial, number>([
      ['', 0],
      [monomialOf(x!, 1), 1],
      [monomialOf(y!, 3), 2],
      [multiplyMonomials(monomialOf(x!, 1), monomialOf(y!, 1)), 3],
    ]);
    expect(inDisplayOrder(terms).map((x) => x.c)).toEqual([2, 3, 1, 0]);
  });
});
