/**
 * Sparse polynomials with exact rational coefficients over the variables of
 * `variables.ts`, always in canonical form: no zero coefficients, and every sine of
 * exponent ≤ 1 (the ring is reduced modulo sin² + cos² − 1 on every product).
 *
 * Two Polys denote the same function exactly when their term maps are equal, so `equals`
 * is structural and `isZero` is exact.
 */
import { Rational, type Coef } from './rational';
import {
  divideByVariable,
  exponentOf,
  lastProductNeedsReduction,
  monomialOf,
  multiplyMonomials,
  ONE_MONOMIAL,
  reduceMonomial,
  type Monomial,
} from './monomial';
import { spendTerms } from './term-budget';
import { isSine, type Evaluable, type VarInfo } from './variables';

export type Terms = Map<Monomial, Coef>;

function addTo(acc: Terms, m: Monomial, c: Coef): void {
  const old = acc.get(m);
  if (old === undefined) acc.set(m, c);
  else {
    const s = old.add(c);
    if (s.isZero()) acc.delete(m);
    else acc.set(m, s);
  }
}

/** Adds c·m to acc, reducing m first when `reduce` says it needs it. */
function addReduced(acc: Terms, m: Monomial, c: Coef, reduce: boolean): void {
  if (!reduce) {
    addTo(acc, m, c);
    return;
  }
  for (const [mm, k] of reduceMonomial(m)) addTo(acc, mm, k === 1n ? c : c.mul(Rational.int(k)));
}

export class Poly implements Evaluable {
  /** Do not mutate: Polys are values. */
  readonly terms: Terms;

  private constructor(terms: Terms) {
    this.terms = terms;
  }

  static readonly ZERO = new Poly(new Map());
  static readonly ONE = Poly.constant(Rational.ONE);

  /** Wraps a term map that is already canonical (used by builders in this module family). */
  static fromCanonicalTerms(terms: Terms): Poly {
    return terms.size === 0 ? Poly.ZERO : new Poly(terms);
  }

  /** Builds a Poly from arbitrary (possibly unreduced) terms. */
  static fromTerms(terms: Iterable<[Monomial, Coef]>): Poly {
    const acc: Terms = new Map();
    for (const [m, c] of terms) if (!c.isZero()) addReduced(acc, m, c, true);
    return Poly.fromCanonicalTerms(acc);
  }

  static constant(c: Coef | number | bigint): Poly {
    const r =
      typeof c === 'bigint' ? Rational.int(c) : typeof c === 'number' ? Rational.fromNumber(c) : c;
    if (r.isZero()) return Poly.ZERO;
    return new Poly(new Map([[ONE_MONOMIAL, r]]));
  }

  static variable(v: VarInfo | number, exponent = 1): Poly {
    const index = typeof v === 'number' ? v : v.index;
    if (isSine[index] === 1 && exponent >= 2)
      return Poly.fromTerms([[monomialOf(index, exponent), Rational.ONE]]);
    return new Poly(new Map([[monomialOf(index, exponent), Rational.ONE]]));
  }

  static sum(polys: Iterable<Poly>): Poly {
    const acc: Terms = new Map();
    for (const p of polys) {
      spendTerms(p.terms.size);
      p.terms.forEach((c, m) => addTo(acc, m, c));
    }
    return Poly.fromCanonicalTerms(acc);
  }

  get size(): number {
    return this.terms.size;
  }

  isZero(): boolean {
    return this.terms.size === 0;
  }

  /** The constant value if this Poly has no variables, else undefined. */
  constantValue(): Coef | undefined {
    if (this.terms.size === 0) return Rational.ZERO;
    if (this.terms.size === 1) {
      const c = this.terms.get(ONE_MONOMIAL);
      if (c) return c;
    }
    return undefined;
  }

  /** Whether every coefficient is an exact rational (no measured, floating-point number). */
  isExact(): boolean {
    let exact = true;
    this.terms.forEach((c) => {
      if (exact && !(c instanceof Rational)) exact = false;
    });
    return exact;
  }

  equals(o: Poly): boolean {
    if (this === o) return true;
    if (this.terms.size !== o.terms.size) return false;
    for (const [m, c] of this.terms) {
      const d = o.terms.get(m);
      if (!d || !d.equals(c)) return false;
    }
    return true;
  }

  add(o: Poly): Poly {
    if (o.terms.size === 0) return this;
    if (this.terms.size === 0) return o;
    spendTerms(this.terms.size + o.terms.size);
    const acc: Terms = new Map(this.terms);
    o.terms.forEach((c, m) => addTo(acc, m, c));
    return Poly.fromCanonicalTerms(acc);
  }

  sub(o: Poly): Poly {
    if (o.terms.size === 0) return this;
    spendTerms(this.terms.size + o.terms.size);
    const acc: Terms = new Map(this.terms);
    o.terms.forEach((c, m) => addTo(acc, m, c.neg()));
    return Poly.fromCanonicalTerms(acc);
  }

  neg(): Poly {
    const acc: Terms = new Map();
    this.terms.forEach((c, m) => acc.set(m, c.neg()));
    return Poly.fromCanonicalTerms(acc);
  }

  scale(r: Coef): Poly {
    if (r.isZero()) return Poly.ZERO;
    if (r.isOne()) return this;
    const acc: Terms = new Map();
    this.terms.forEach((c, m) => acc.set(m, c.mul(r)));
    return Poly.fromCanonicalTerms(acc);
  }

  /** The product, reduced modulo sin² + cos² − 1. */
  mul(o: Poly): Poly {
    return Poly.fromCanonicalTerms(multiplyInto(new Map(), this, o, true));
  }

  /** The product as plain polynomials, without the trigonometric reduction. */
  mulPlain(o: Poly): Poly {
    return Poly.fromCanonicalTerms(multiplyInto(new Map(), this, o, false));
  }

  pow(k: number): Poly {
    if (!Number.isInteger(k) || k < 0)
      throw new RangeError(`pow: exponent must be a natural number, got ${k}`);
    let result: Poly = Poly.ONE;
    let base = this as Poly;
    while (k > 0) {
      if (k & 1) result = result.mul(base);
      k >>= 1;
      if (k > 0) base = base.mul(base);
    }
    return result;
  }

  /**
   * ∂/∂x where `rules` gives the derivative of each variable that depends on x
   * (for a revolute q_i: sin q_i ↦ cos q_i, cos q_i ↦ −sin q_i; for a prismatic q_i: q_i ↦ 1).
   */
  derivative(rules: ReadonlyMap<number, Poly>): Poly {
    spendTerms(this.terms.size);
    const acc: Terms = new Map();
    // forEach rather than for…of over entries: no [m, c] array per term before the JIT
    this.terms.forEach((c, m) => {
      for (let k = 0; k < m.length; k++) {
        const x = m.charCodeAt(k);
        const index = x >> 4;
        const exponent = x & 15;
        const dv = rules.get(index);
        if (!dv) continue;
        const rest = divideByVariable(m, index, 1);
        const ce = exponent === 1 ? c : c.mul(Rational.int(BigInt(exponent)));
        dv.terms.forEach((dc, dm) => {
          const prod = multiplyMonomials(rest, dm);
          // the rules' coefficients are ±1 (sin ↦ cos, cos ↦ −sin, q ↦ 1)
          const k = dc === Rational.ONE ? ce : dc === Rational.MINUS_ONE ? ce.neg() : ce.mul(dc);
          addReduced(acc, prod, k, lastProductNeedsReduction);
        });
      }
    });
    return Poly.fromCanonicalTerms(acc);
  }

  /** Replaces variable `index` by the polynomial `value`. */
  substitute(index: number, value: Poly): Poly {
    const acc: Terms = new Map();
    const powers: Poly[] = [Poly.ONE];
    for (const [m, c] of this.terms) {
      const e = exponentOf(m, index);
      if (e === 0) {
        addTo(acc, m, c);
        continue;
      }
      while (powers.length <= e) powers.push(powers[powers.length - 1]!.mul(value));
      const rest = Poly.fromCanonicalTerms(new Map([[divideByVariable(m, index, e), c]]));
      multiplyInto(acc, rest, powers[e]!, true);
    }
    return Poly.fromCanonicalTerms(acc);
  }

  /** The value at `values[index]` for each variable (a dense vector by variable index). */
  evaluate(values: ArrayLike<number>): number {
    let sum = 0;
    for (const [m, c] of this.terms) {
      let t = c.toNumber();
      for (let k = 0; k < m.length; k++) {
        const x = m.charCodeAt(k);
        const v = values[x >> 4]!;
        const e = x & 15;
        t *= e === 1 ? v : e === 2 ? v * v : v ** e;
      }
      sum += t;
    }
    return sum;
  }

  /** Indices of the variables that occur. */
  variables(): Set<number> {
    const out = new Set<number>();
    for (const m of this.terms.keys())
      for (let k = 0; k < m.length; k++) out.add(m.charCodeAt(k) >> 4);
    return out;
  }
}

/** acc += a·b, returning acc. */
export function multiplyInto(acc: Terms, a: Poly, b: Poly, reduce: boolean): Terms {
  if (a.terms.size > b.terms.size) [a, b] = [b, a];
  spendTerms(a.terms.size * b.terms.size);
  // forEach rather than for…of over entries: no [m, c] array per term before the JIT
  a.terms.forEach((ca, ma) => {
    const unit = ca.isOne();
    b.terms.forEach((cb, mb) => {
      const m = multiplyMonomials(ma, mb);
      const c = unit ? cb : ca.mul(cb);
      addReduced(acc, m, c, reduce && lastProductNeedsReduction);
    });
  });
  return acc;
}

/** Σ_k c_k p_k, accumulated into one term map (no intermediate sums). */
export function linearCombination(parts: readonly (readonly [Coef, Poly])[]): Poly {
  const acc: Terms = new Map();
  for (const [k, p] of parts) {
    if (k.isZero() || p.isZero()) continue;
    spendTerms(p.terms.size);
    const unit = k.isOne();
    p.terms.forEach((c, m) => addTo(acc, m, unit ? c : c.mul(k)));
  }
  return Poly.fromCanonicalTerms(acc);
}

/** Σ a_k·b_k, accumulated in one map (no intermediate Polys). */
export function dot(a: readonly Poly[], b: readonly Poly[]): Poly {
  const acc: Terms = new Map();
  for (let k = 0; k < a.length; k++) {
    if (a[k]!.isZero() || b[k]!.isZero()) continue;
    multiplyInto(acc, a[k]!, b[k]!, true);
  }
  return Poly.fromCanonicalTerms(acc);
}
