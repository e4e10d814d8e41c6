/**
 * The regressor Y(q, q̇, q̈) of τ = Y π, read off the canonical polynomials of τ over the
 * standard parameters π (standard-params.ts): τ_i is linear in them, so every term holds
 * exactly one parameter to the first power, and Y_ik is the sum of τ_i's terms holding π_k,
 * each divided by π_k. Σ_k Y_ik π_k is then τ_i term for term (a structural identity).
 */
import { divideByVariable, factorAt, type Monomial } from '../cas/monomial';
import { Poly } from '../cas/poly';
import type { Coef } from '../cas/rational';
import type { Derivation, DeriveOptions } from '../dynamics/derive';
import { deriveIdentification, type IdentificationModel } from './standard-params';

export interface Regressor {
  readonly derivation: Derivation;
  /** n × P: row i, column k = ∂τ_i/∂π_k */
  readonly Y: readonly (readonly Poly[])[];
}

export class NotLinearError extends Error {
  override readonly name = 'NotLinearError';
}

export function regressor(idm: IdentificationModel, options: DeriveOptions = {}): Regressor {
  const d = deriveIdentification(idm, options);
  const column = new Map(idm.params.map((p, k) => [p.variable.index, k]));
  const P = idm.params.length;
  const Y = d.tau.map((tau, i) => {
    const cols: Map<Monomial, Coef>[] = Array.from({ length: P }, () => new Map());
    for (const [m, c] of tau.terms) {
      let found = -1;
      let index = -1;
      for (let f = 0; f < m.length; f++) {
        const { index: v, exponent } = factorAt(m, f);
        const k = column.get(v);
        if (k === undefined) continue;
        if (found >= 0 || exponent !== 1)
          throw new NotLinearError(`τ${i + 1} is not linear in the standard parameters`);
        found = k;
        index = v;
      }
      if (found < 0)
        throw new NotLinearError(`τ${i + 1} has a term free of the standard parameters`);
      cols[found]!.set(divideByVariable(m, index), c);
    }
    return cols.map((t) => Poly.fromCanonicalTerms(t));
  });
  return { derivation: d, Y };
}
