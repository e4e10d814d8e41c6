/**
 * Canonical polynomials as a field of scalars (spatial/field.ts) for the algorithms written
 * once over any field (issue 21). Exact where the coefficients are rational; division only
 * by a constant (a polynomial's quotient by another is not a polynomial).
 */
import type { Field } from '../spatial/field';
import { Poly } from './poly';
import { Rational } from './rational';

export const polyField: Field<Poly> = {
  zero: Poly.ZERO,
  one: Poly.ONE,
  constant: (x) => Poly.constant(x),
  add: (a, b) => a.add(b),
  sub: (a, b) => a.sub(b),
  mul: (a, b) => a.mul(b),
  neg: (a) => a.neg(),
  div: (a, b) => {
    const c = b.constantValue();
    if (c === undefined || c.isZero())
      throw new RangeError('a polynomial divides only by a nonzero constant');
    return a.scale(Rational.ONE.div(c));
  },
};
