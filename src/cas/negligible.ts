/**
 * Dropping the negligible terms of an entry whose coefficients are measured numbers.
 *
 * Terms are compared only with terms of the same kind: those whose monomials agree once
 * the bounded factors (sines, cosines, signs, all of magnitude ≤ 1) are taken out, so that
 * m2·a2·C2 is weighed against m2·a2·S2·C3 and never against a q̇ term or another symbol's.
 * Within such a group, a floating-point coefficient below NEGLIGIBLE_TOLERANCE times the
 * largest one changes the entry by less than that fraction of its own scale per term:
 * it is dropped. Exact (Rational) coefficients are never dropped.
 */
import { Rational } from './rational';
import { Poly, type Terms } from './poly';
import { varInfo } from './variables';

/** A term below this fraction of the largest of its group is dropped (module comment). */
export const NEGLIGIBLE_TOLERANCE = 1e-12;

const boundedKinds = new Set(['sin', 'cos', 'sgn']);

/** The monomial without its sine, cosine and sign factors. */
function unboundedPart(m: string): string {
  let out = '';
  for (let k = 0; k < m.length; k++) {
    if (!boundedKinds.has(varInfo(m.charCodeAt(k) >> 4).kind)) out += m[k];
  }
  return out;
}

/** p without its negligible floating-point terms; p itself when it has none. */
export function withoutNegligible(p: Poly, tolerance = NEGLIGIBLE_TOLERANCE): Poly {
  let measured = false;
  for (const c of p.terms.values()) if (!(c instanceof Rational)) measured = true;
  if (!measured) return p;
  const largest = new Map<string, number>();
  for (const [m, c] of p.terms) {
    const key = unboundedPart(m);
    largest.set(key, Math.max(largest.get(key) ?? 0, Math.abs(c.toNumber())));
  }
  let kept: Terms | undefined;
  for (const [m, c] of p.terms) {
    const negligible =
      !(c instanceof Rational) &&
      Math.abs(c.toNumber()) < tolerance * largest.get(unboundedPart(m))!;
    if (negligible && !kept) {
      kept = new Map();
      for (const [m2, c2] of p.terms) {
        if (m2 === m) break;
        kept.set(m2, c2);
      }
    } else if (!negligible && kept) kept.set(m, c);
  }
  return kept ? Poly.fromCanonicalTerms(kept) : p;
}
