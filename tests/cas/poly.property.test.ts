import fc from 'fast-check';
import { describe, expect, it } from 'vitest';
import { Poly } from '../../src/cas/poly';
import { Rational } from '../../src/cas/rational';
import { paramVar, trigPair, fillDerivedValues, variableCount } from '../../src/cas/variables';
import {
  divides,
  monomialOf,
  multiplyMonomials,
  quotient,
  reduceMonomial,
  swapFactors,
} from '../../src/cas/monomial';

// A small ring: two parameters a, b and the trigonometric pairs of x and y.
const a = Poly.variable(paramVar('pa'));
const b = Poly.variable(paramVar('pb'));
const X = trigPair('q901', { joint: 901 });
const Y = trigPair('q902', { joint: 902 });
const atoms = [
  a,
  b,
  Poly.variable(X.sin),
  Poly.variable(X.cos),
  Poly.variable(Y.sin),
  Poly.variable(Y.cos),
];
const dx = new Map([
  [X.sin.index, Poly.variable(X.cos)],
  [X.cos.index, Poly.variable(X.sin).neg()],
]);

const coef = fc
  .tuple(fc.integer({ min: -9, max: 9 }), fc.integer({ min: 1, max: 4 }))
  .map(([n, d]) => Rational.of(n, d));
const term = fc
  .tuple(coef, fc.array(fc.integer({ min: 0, max: atoms.length - 1 }), { maxLength: 4 }))
  .map(([c, idx]) => idx.reduce((p, i) => p.mul(atoms[i]!), Poly.constant(c)));
const poly = fc.array(term, { maxLength: 6 }).map((ts) => Poly.sum(ts));
const point = fc.tuple(
  fc.double({ min: -3, max: 3, noNaN: true }),
  fc.double({ min: -3, max: 3, noNaN: true }),
  fc.double({ min: -3, max: 3, noNaN: true }),
  fc.double({ min: -3, max: 3, noNaN: true }),
);

function valuesAt([pa, pb, x, y]: [number, number, number, number]): Float64Array {
  const v = new Float64Array(variableCount()).fill(NaN);
  v[paramVar('pa').index] = pa;
  v[paramVar('pb').index] = pb;
  v[X.sin.index] = Math.sin(x);
  v[X.cos.index] = Math.cos(x);
  v[Y.sin.index] = Math.sin(y);
  v[Y.cos.index] = Math.cos(y);
  fillDerivedValues(v);
  return v;
}

function isCanonical(p: Poly): boolean {
  for (const [m, c] of p.terms) {
    if (c.isZero()) return false;
    const r = reduceMonomial(m);
    if (r.length !== 1 || r[0]![0] !== m) return false;
  }
  return true;
}

describe('canonical polynomials', () => {
  it('are a commutative ring', () => {
    fc.assert(
      fc.property(poly, poly, poly, (p, q, r) => {
        expect(p.add(q).equals(q.add(p))).toBe(true);
        expect(p.mul(q).equals(q.mul(p))).toBe(true);
        expect(
          p
            .mul(q)
            .mul(r)
            .equals(p.mul(q.mul(r))),
        ).toBe(true);
        expect(p.mul(q.add(r)).equals(p.mul(q).add(p.mul(r)))).toBe(true);
        expect(p.sub(p).isZero()).toBe(true);
        expect(p.mul(Poly.ONE).equals(p)).toBe(true);
      }),
      { numRuns: 150 },
    );
  });

  it('reduce sin² + cos² − 1 to exactly zero', () => {
    const s = Poly.variable(X.sin);
    const c = Poly.variable(X.cos);
    expect(s.mul(s).add(c.mul(c)).sub(Poly.ONE).isZero()).toBe(true);
    expect(s.pow(4).equals(Poly.ONE.sub(c.mul(c)).pow(2))).toBe(true);
  });

  it('stay canonical and the reduction is idempotent', () => {
    fc.assert(
      fc.property(poly, poly, (p, q) => {
        const r = p.mul(q);
        expect(isCanonical(r)).toBe(true);
        expect(Poly.fromTerms(r.terms).equals(r)).toBe(true);
      }),
      { numRuns: 150 },
    );
  });

  it('are sound: operations agree with direct numeric evaluation', () => {
    fc.assert(
      fc.property(poly, poly, point, (p, q, pt) => {
        const v = valuesAt(pt);
        const [pv, qv] = [p.evaluate(v), q.evaluate(v)];
        const scale = 1 + Math.abs(pv) + Math.abs(qv) + Math.abs(pv * qv);
        expect(Math.abs(p.mul(q).evaluate(v) - pv * qv)).toBeLessThan(1e-9 * scale);
        expect(Math.abs(p.add(q).evaluate(v) - (pv + qv))).toBeLessThan(1e-9 * scale);
        expect(Math.abs(p.pow(2).evaluate(v) - pv * pv)).toBeLessThan(1e-9 * scale);
      }),
      { numRuns: 150 },
    );
  });

  it('differentiate by the Leibniz rule, and agree with finite differences', () => {
    fc.assert(
      fc.property(poly, poly, point, (p, q, pt) => {
        const lhs = p.mul(q).derivative(dx);
        const rhs = p
          .derivative(dx)
          .mul(q)
          .add(p.mul(q.derivative(dx)));
        expect(lhs.equals(rhs)).toBe(true);
        const h = 1e-6;
        const [pa, pb, x, y] = pt;
        const fd =
          (p.evaluate(valuesAt([pa, pb, x + h, y])) - p.evaluate(valuesAt([pa, pb, x - h, y]))) /
          (2 * h);
        const exact = p.derivative(dx).evaluate(valuesAt(pt));
        expect(Math.abs(fd - exact)).toBeLessThan(1e-5 * (1 + Math.abs(exact)));
      }),
      { numRuns: 100 },
    );
  });

  it('substitute a variable consistently with evaluation', () => {
    fc.assert(
      fc.property(poly, poly, point, (p, q, pt) => {
        const r = p.substitute(paramVar('pa').index, q);
        const v = valuesAt(pt);
        const v2 = Float64Array.from(v);
        v2[paramVar('pa').index] = q.evaluate(v);
        const expected = p.evaluate(v2);
        expect(Math.abs(r.evaluate(v) - expected)).toBeLessThan(1e-8 * (1 + Math.abs(expected)));
      }),
      { numRuns: 100 },
    );
  });
});

describe('Rational', () => {
  it('parses decimals exactly', () => {
    expect(Rational.parseDecimal('0.4318')!.toString()).toBe('2159/5000');
    expect(Rational.parseDecimal('-1e-3')!.toString()).toBe('-1/1000');
    expect(Rational.parseDecimal('12')!.toString()).toBe('12');
    expect(Rational.parseDecimal('abc')).toBeUndefined();
    expect(Rational.fromNumber(0.1).toString()).toBe('1/10');
    expect(Rational.of(404320000n, 10n ** 12n).toDecimalString()).toBe('0.00040432');
    expect(Rational.of(-3n, 4n).toDecimalString()).toBe('-0.75');
    expect(Rational.of(1n, 3n).toDecimalString()).toBeUndefined();
  });
});

describe('monomials', () => {
  // monomials of variables 1…6 with exponents 0…3
  const monomial = fc
    .array(fc.integer({ min: 0, max: 3 }), { minLength: 6, maxLength: 6 })
    .map((es) => es.reduce((m, e, i) => multiplyMonomials(m, monomialOf(i + 1, e)), ''));
  it('swapFactors(a, x, y) is (a / x) · y for every x dividing a', () => {
    fc.assert(
      fc.property(monomial, monomial, monomial, (x, rest, y) => {
        const a = multiplyMonomials(x, rest);
        expect(divides(x, a)).toBe(true);
        expect(swapFactors(a, x, y)).toBe(multiplyMonomials(quotient(a, x), y));
      }),
      { numRuns: 300 },
    );
  });
});
