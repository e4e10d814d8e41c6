/**
 * Monomials as strings: one UTF-16 code unit per variable, `(index << 4) | exponent`,
 * sorted by index. The empty string is the monomial 1. A string is its own hash key, so a
 * polynomial is a `Map<Monomial, Rational>` and structural equality is map equality.
 */
import { isSine, MAX_EXPONENT, varInfo } from './variables';

export type Monomial = string;

export const ONE_MONOMIAL: Monomial = '';

const scratch: number[] = [];

export function monomialOf(index: number, exponent = 1): Monomial {
  if (exponent === 0) return '';
  if (exponent > MAX_EXPONENT) throw new RangeError(`exponent ${exponent} is too large`);
  return String.fromCharCode((index << 4) | exponent);
}

/** The variable index and exponent of the k-th factor of m. */
export function factorAt(m: Monomial, k: number): { index: number; exponent: number } {
  const x = m.charCodeAt(k);
  return { index: x >> 4, exponent: x & 15 };
}

export function exponentOf(m: Monomial, index: number): number {
  for (let k = 0; k < m.length; k++) {
    const x = m.charCodeAt(k);
    if (x >> 4 === index) return x & 15;
    if (x >> 4 > index) return 0;
  }
  return 0;
}

export function degree(m: Monomial): number {
  let d = 0;
  for (let k = 0; k < m.length; k++) d += m.charCodeAt(k) & 15;
  return d;
}

function build(len: number): Monomial {
  if (len === 0) return '';
  if (len === 1) return String.fromCharCode(scratch[0]!);
  if (len === 2) return String.fromCharCode(scratch[0]!, scratch[1]!);
  if (len === 3) return String.fromCharCode(scratch[0]!, scratch[1]!, scratch[2]!);
  scratch.length = len;
  return String.fromCharCode.apply(null, scratch);
}

/**
 * The plain product a·b (no reduction). Sets `lastProductNeedsReduction` when a sine
 * reached exponent 2 or more.
 */
export let lastProductNeedsReduction = false;

export function multiplyMonomials(a: Monomial, b: Monomial): Monomial {
  lastProductNeedsReduction = false;
  if (a.length === 0) return b;
  if (b.length === 0) return a;
  const la = a.length;
  const lb = b.length;
  let i = 0;
  let j = 0;
  let n = 0;
  while (i < la && j < lb) {
    const x = a.charCodeAt(i);
    const y = b.charCodeAt(j);
    const vx = x >> 4;
    const vy = y >> 4;
    if (vx < vy) {
      scratch[n++] = x;
      i++;
    } else if (vy < vx) {
      scratch[n++] = y;
      j++;
    } else {
      const e = (x & 15) + (y & 15);
      if (e > MAX_EXPONENT)
        throw new RangeError(`exponent of ${varInfo(vx).name} exceeds ${MAX_EXPONENT}`);
      if (e >= 2 && isSine[vx] === 1) lastProductNeedsReduction = true;
      scratch[n++] = (vx << 4) | e;
      i++;
      j++;
    }
  }
  while (i < la) scratch[n++] = a.charCodeAt(i++);
  while (j < lb) scratch[n++] = b.charCodeAt(j++);
  return build(n);
}

/** m with the exponent of `index` lowered by `by` (which must not exceed it). */
export function divideByVariable(m: Monomial, index: number, by = 1): Monomial {
  let n = 0;
  for (let k = 0; k < m.length; k++) {
    const x = m.charCodeAt(k);
    if (x >> 4 === index) {
      const e = (x & 15) - by;
      if (e < 0) throw new RangeError('divideByVariable: exponent would be negative');
      if (e > 0) scratch[n++] = (index << 4) | e;
    } else scratch[n++] = x;
  }
  return build(n);
}

/** True when b divides a. */
export function divides(b: Monomial, a: Monomial): boolean {
  let i = 0;
  for (let j = 0; j < b.length; j++) {
    const y = b.charCodeAt(j);
    const vy = y >> 4;
    while (i < a.length && a.charCodeAt(i) >> 4 < vy) i++;
    if (i >= a.length) return false;
    const x = a.charCodeAt(i);
    if (x >> 4 !== vy || (x & 15) < (y & 15)) return false;
  }
  return true;
}

/** a / b, assuming b divides a. */
export function quotient(a: Monomial, b: Monomial): Monomial {
  let n = 0;
  let j = 0;
  for (let i = 0; i < a.length; i++) {
    const x = a.charCodeAt(i);
    const v = x >> 4;
    let e = x & 15;
    if (j < b.length && b.charCodeAt(j) >> 4 === v) {
      e -= b.charCodeAt(j) & 15;
      j++;
    }
    if (e > 0) scratch[n++] = (v << 4) | e;
  }
  return build(n);
}

/** (a / x) · y in one pass, assuming x divides a (quotient then multiplyMonomials, unreduced). */
export function swapFactors(a: Monomial, x: Monomial, y: Monomial): Monomial {
  let n = 0;
  let i = 0;
  let j = 0;
  let k = 0;
  const la = a.length;
  const lx = x.length;
  const ly = y.length;
  while (i < la || k < ly) {
    const va = i < la ? a.charCodeAt(i) >> 4 : Infinity;
    const vy = k < ly ? y.charCodeAt(k) >> 4 : Infinity;
    const v = va < vy ? va : vy;
    let e = 0;
    if (va === v) {
      e = a.charCodeAt(i++) & 15;
      if (j < lx && x.charCodeAt(j) >> 4 === v) e -= x.charCodeAt(j++) & 15;
    }
    if (vy === v) e += y.charCodeAt(k++) & 15;
    if (e > MAX_EXPONENT)
      throw new RangeError(`exponent of ${varInfo(v).name} exceeds ${MAX_EXPONENT}`);
    if (e > 0) scratch[n++] = (v << 4) | e;
  }
  return build(n);
}

/** The greatest common divisor of two monomials. */
export function gcdMonomial(a: Monomial, b: Monomial): Monomial {
  let i = 0;
  let j = 0;
  let n = 0;
  while (i < a.length && j < b.length) {
    const x = a.charCodeAt(i);
    const y = b.charCodeAt(j);
    if (x >> 4 < y >> 4) i++;
    else if (y >> 4 < x >> 4) j++;
    else {
      scratch[n++] = ((x >> 4) << 4) | Math.min(x & 15, y & 15);
      i++;
      j++;
    }
  }
  return build(n);
}

/**
 * Rewrites every sine of exponent e ≥ 2 as sin^(e mod 2) (1 − cos²)^⌊e/2⌋, returning the
 * resulting monomials with integer coefficients. This is the normal form modulo
 * sin² + cos² − 1 (a Gröbner basis: the leading terms sin² are pairwise coprime).
 */
export function reduceMonomial(m: Monomial): Array<[Monomial, bigint]> {
  for (let k = 0; k < m.length; k++) {
    const x = m.charCodeAt(k);
    const v = x >> 4;
    const e = x & 15;
    if (e >= 2 && isSine[v] === 1) {
      const c = varInfo(v).partner!;
      const rest = divideByVariable(m, v, e - (e % 2));
      // (1 - c²)^h = Σ_j C(h, j) (-1)^j c^(2j)
      const h = e >> 1;
      const out: Array<[Monomial, bigint]> = [];
      let binom = 1n;
      for (let jj = 0; jj <= h; jj++) {
        const term = jj === 0 ? rest : multiplyMonomials(rest, monomialOf(c, 2 * jj));
        const sign = jj % 2 === 0 ? binom : -binom;
        for (const [mm, cc] of reduceMonomial(term)) out.push([mm, cc * sign]);
        binom = (binom * BigInt(h - jj)) / BigInt(jj + 1);
      }
      return out;
    }
  }
  return [[m, 1n]];
}
