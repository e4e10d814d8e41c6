/**
 * Display-only choice between the two equivalent normal forms of a trigonometric pair.
 * The canonical form keeps sines to exponent ≤ 1 (sin² → 1 − cos²); for showing, the
 * mirror form (cos² → 1 − sin²) is often shorter and is the textbook's habit
 * (the 1988 paper's D11 has (sin Q2)²). Each pair takes whichever form has fewer terms.
 */
import { Rational, type Coef } from './rational';
import {
  divideByVariable,
  exponentOf,
  monomialOf,
  multiplyMonomials,
  type Monomial,
} from './monomial';
import { Poly, type Terms } from './poly';
import { compareVarsForDisplay } from './order';
import { varInfo } from './variables';

/**
 * What the mirror form of pair `cosIndex` changes in p, as additions to its terms: every
 * cos^e rewritten as cos^(e mod 2) (1 − sin²)^⌊e/2⌋ (plain ring). `squared` are the terms
 * of p with a cos² of the pair, in p's order: only they are touched, so weighing a pair
 * costs what it changes.
 */
function mirrorChanges(p: Poly, cosIndex: number, squared: readonly Monomial[]): Terms {
  const sinIndex = varInfo(cosIndex).partner!;
  const changes: Terms = new Map();
  const put = (m: Monomial, c: Coef) => {
    const old = changes.get(m);
    changes.set(m, old === undefined ? c : old.add(c));
  };
  for (const m of squared) {
    const c = p.terms.get(m)!;
    const e = exponentOf(m, cosIndex);
    const minus = c.neg();
    put(m, minus);
    const h = e >> 1;
    const rest = divideByVariable(m, cosIndex, 2 * h);
    if (h === 1) {
      // cos² → 1 − sin², the usual case
      put(rest, c);
      put(multiplyMonomials(rest, monomialOf(sinIndex, 2)), minus);
      continue;
    }
    let binom = 1n;
    for (let j = 0; j <= h; j++) {
      const mono = j === 0 ? rest : multiplyMonomials(rest, monomialOf(sinIndex, 2 * j));
      put(mono, c.mul(Rational.int(j % 2 === 0 ? binom : -binom)));
      binom = (binom * BigInt(h - j)) / BigInt(j + 1);
    }
  }
  return changes;
}

/**
 * By cosine index (of a pair): the monomials holding its square, in the order given,
 * appended to `out`.
 */
function squaredCosines(
  monomials: Iterable<Monomial>,
  out = new Map<number, Monomial[]>(),
): Map<number, Monomial[]> {
  for (const m of monomials) {
    for (let k = 0; k < m.length; k++) {
      const x = m.charCodeAt(k);
      if ((x & 15) < 2) continue;
      const v = varInfo(x >> 4);
      if (v.kind !== 'cos' || v.partner === undefined) continue;
      let list = out.get(x >> 4);
      if (!list) out.set(x >> 4, (list = []));
      list.push(m);
    }
  }
  return out;
}

/** The number of terms p would have with `changes` added. */
function sizeWith(p: Poly, changes: Terms): number {
  let size = p.size;
  changes.forEach((d, m) => {
    const old = p.terms.get(m);
    const now = old === undefined ? d : old.add(d);
    size += (now.isZero() ? 0 : 1) - (old === undefined ? 0 : 1);
  });
  return size;
}

function withChanges(p: Poly, changes: Terms): Poly {
  const acc: Terms = new Map(p.terms);
  changes.forEach((d, m) => {
    const old = acc.get(m);
    const now = old === undefined ? d : old.add(d);
    if (now.isZero()) acc.delete(m);
    else acc.set(m, now);
  });
  return Poly.fromCanonicalTerms(acc);
}

/** For each sine/cosine pair in p, the form with fewer terms (ties keep the canonical one). */
export function shorterTrigForm(p: Poly): Poly {
  let best = p;
  // the terms of best holding each cos², in best's order
  const squares = squaredCosines(p.terms.keys());
  // pairs in the order of their names, not of their indices (the process's history)
  for (const index of [...squares.keys()].sort(compareVarsForDisplay)) {
    const squared = squares.get(index)!;
    if (squared.length === 0) continue; // without a cos² there is nothing to mirror
    const changes = mirrorChanges(best, index, squared);
    if (sizeWith(best, changes) < best.size) {
      const before = best;
      best = withChanges(best, changes);
      // best's order is before's, less the terms that cancelled, then the new terms in
      // the order of `changes` (withChanges): the lists follow it without a rescan
      for (const [i, list] of squares)
        squares.set(
          i,
          list.filter((m) => best.terms.has(m)),
        );
      const made = [...changes.keys()].filter((m) => !before.terms.has(m) && best.terms.has(m));
      squaredCosines(made, squares);
    }
  }
  return best;
}
