/**
 * Display-only choice between the two equivalent normal forms of a trigonometric pair.
 * The canonical form keeps sines to exponent ≤ 1 (sin² → 1 − cos²); for showing, the
 * mirror form (cos² → 1 − sin²) is often shorter and is the textbook's habit
 * (the 1988 paper's D11 has (sin Q2)²). Each pair takes whichever form has fewer terms.
 */
import { Rational, type Coef } from './rational';
import { divideByVariable, exponentOf, monomialOf, multiplyMonomials } from './monomial';
import { Poly, type Terms } from './poly';
import { varInfo } from './variables';

/** p with every cos^e of pair `cosIndex` rewritten as cos^(e mod 2) (1 − sin²)^⌊e/2⌋ (plain ring). */
export function mirrorForm(p: Poly, cosIndex: number): Poly {
  const sinIndex = varInfo(cosIndex).partner!;
  const acc: Terms = new Map();
  const put = (m: string, c: Coef) => {
    const s = (acc.get(m) ?? Rational.ZERO).add(c);
    if (s.isZero()) acc.delete(m);
    else acc.set(m, s);
  };
  for (const [m, c] of p.terms) {
    const e = exponentOf(m, cosIndex);
    if (e < 2) {
      put(m, c);
      continue;
    }
    const h = e >> 1;
    const rest = divideByVariable(m, cosIndex, 2 * h);
    let binom = 1n;
    for (let j = 0; j <= h; j++) {
      const mono = j === 0 ? rest : multiplyMonomials(rest, monomialOf(sinIndex, 2 * j));
      put(mono, c.mul(Rational.int(j % 2 === 0 ? binom : -binom)));
      binom = (binom * BigInt(h - j)) / BigInt(j + 1);
    }
  }
  return Poly.fromCanonicalTerms(acc);
}

/** For each sine/cosine pair in p, the form with fewer terms (ties keep the canonical one). */
export function shorterTrigForm(p: Poly): Poly {
  let best = p;
  for (const index of p.variables()) {
    const v = varInfo(index);
    if (v.kind !== 'cos' || v.partner === undefined) continue;
    // without a cos² there is nothing to mirror
    let squared = false;
    for (const m of best.terms.keys()) if (exponentOf(m, index) >= 2) squared = true;
    if (!squared) continue;
    const alt = mirrorForm(best, index);
    if (alt.size < best.size) best = alt;
  }
  return best;
}
