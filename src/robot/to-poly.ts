/**
 * From a parameter's ExprNode to a canonical Poly, in one of two arithmetics:
 *
 * - `float` (what `derive` uses unless told `exact`): a decimal that is not an integer
 *   (0.4318, 9.81, 1e-3) is a measured number, a double (cas/real.ts); integers, fractions
 *   of integers (1/3), π and symbols stay exact. sin and cos of a constant angle (no
 *   symbol in it, π allowed) are doubles, except at a multiple of π/2 (within
 *   SNAP_TOLERANCE), where they are exact 0 and ±1. A symbolic angle (`alpha2`,
 *   `alpha2 + 0.1`) is a variable pair as below.
 * - `exact`: numbers are exact decimals (0.4318 = 4318/10000), π is the variable `pi`,
 *   deg = π/180. sin and cos of a constant angle: the angle is split into k·π/2 plus a
 *   rest; the quarter turns are applied exactly (cos(π/2) = 0) and the rest, if any,
 *   becomes the variable pair sin(rest), cos(rest), with its own relation
 *   sin² + cos² = 1. So a twist of −π/2 gives exact 0 and −1, while a twist `alpha2` or
 *   0.3 rad stays exact as sin(alpha2), cos(alpha2).
 * - sqrt of a perfect rational square is exact; otherwise sqrt(x) and a division by a
 *   non-constant expression are opaque atoms, evaluated numerically from `values`.
 */
import { Rational } from '../cas/rational';
import { Real } from '../cas/real';
import { Poly } from '../cas/poly';
import { expanded, toText } from '../cas/display';
import { atomVar, paramVar, piVar, trigPair } from '../cas/variables';
import { monomialOf } from '../cas/monomial';
import type { ExprNode } from './expr';

export class ConversionError extends Error {
  override readonly name = 'ConversionError';
}

/** cos and sin of an angle, as Polys. */
export interface Trig {
  readonly cos: Poly;
  readonly sin: Poly;
}

const MAX_POWER = 12;

/**
 * Numeric angles this close to a multiple of π/2 are taken as that multiple. Real files
 * write π/2 as `1.57079632679` (5·10⁻¹² off) or `1.5707963267949`; 10⁻¹⁰ rad takes those,
 * and moves τ by at most ~10⁻¹⁰ relative, far inside the 10⁻⁹ the tests ask.
 */
export const SNAP_TOLERANCE = 1e-10;

/**
 * k when x is within SNAP_TOLERANCE (relative to max(1, |x|)) of k·π/2, else undefined:
 * the quarter-turn test of the generated code and of the simulation's choice of equations.
 */
export function quarterTurns(x: number): number | undefined {
  const k = Math.round(x / (Math.PI / 2));
  return Math.abs(x - (k * Math.PI) / 2) <= SNAP_TOLERANCE * Math.max(1, Math.abs(x))
    ? k
    : undefined;
}

/** How numbers are kept: exact BigInt rationals, or measured decimals as doubles. */
export type Arithmetic = 'exact' | 'float';

export function toPoly(e: ExprNode, arithmetic: Arithmetic = 'exact'): Poly {
  switch (e.k) {
    case 'num': {
      const r = Rational.parseDecimal(e.text);
      if (!r) throw new ConversionError(`not a number: ${e.text}`);
      if (arithmetic === 'float' && !r.isInteger()) return Poly.constant(Real.of(Number(e.text)));
      return Poly.constant(r);
    }
    case 'sym':
      if (e.name === 'pi') return Poly.variable(piVar());
      if (e.name === 'deg') return Poly.variable(piVar()).scale(Rational.of(1n, 180n));
      return Poly.variable(paramVar(e.name));
    case 'neg':
      return toPoly(e.a, arithmetic).neg();
    case 'add':
      return toPoly(e.a, arithmetic).add(toPoly(e.b, arithmetic));
    case 'sub':
      return toPoly(e.a, arithmetic).sub(toPoly(e.b, arithmetic));
    case 'mul':
      return toPoly(e.a, arithmetic).mul(toPoly(e.b, arithmetic));
    case 'div': {
      const num = toPoly(e.a, arithmetic);
      const den = toPoly(e.b, arithmetic);
      const c = den.constantValue();
      if (c !== undefined) {
        if (c.isZero()) throw new ConversionError('division by zero');
        return num.scale(Rational.ONE.div(c));
      }
      return num.mul(reciprocal(den));
    }
    case 'pow': {
      const base = toPoly(e.a, arithmetic);
      const ex = toPoly(e.b, arithmetic).constantValue();
      if (!(ex instanceof Rational) || !ex.isInteger()) {
        throw new ConversionError(
          'an exponent must be a constant integer (use sqrt for square roots)',
        );
      }
      const k = Number(ex.n);
      if (Math.abs(k) > MAX_POWER)
        throw new ConversionError(`exponent ${k} is too large (at most ${MAX_POWER})`);
      if (k >= 0) return base.pow(k);
      const c = base.constantValue();
      if (c !== undefined) {
        if (c.isZero()) throw new ConversionError('division by zero');
        return Poly.constant(c.pow(k));
      }
      return reciprocal(base).pow(-k);
    }
    case 'call': {
      const arg = toPoly(e.a, arithmetic);
      if (e.fn === 'sqrt') return sqrtOf(arg, arithmetic);
      const t = trigOf(arg, arithmetic);
      return e.fn === 'sin' ? t.sin : t.cos;
    }
  }
}

function reciprocal(den: Poly): Poly {
  return Poly.variable(atomVar(`1/(${canonicalText(den)})`, 'inv', den));
}

function sqrtOf(arg: Poly, arithmetic: Arithmetic): Poly {
  const c = arg.constantValue();
  if (c !== undefined) {
    if (c.sign() < 0) throw new ConversionError('square root of a negative number');
    if (!(c instanceof Rational)) return Poly.constant(Real.of(Math.sqrt(c.toNumber())));
    const n = isqrt(c.n);
    const d = isqrt(c.d);
    if (n * n === c.n && d * d === c.d) return Poly.constant(Rational.of(n, d));
    if (arithmetic === 'float') return Poly.constant(Real.of(Math.sqrt(c.toNumber())));
  }
  return Poly.variable(atomVar(`sqrt(${canonicalText(arg)})`, 'sqrt', arg));
}

function isqrt(n: bigint): bigint {
  if (n < 2n) return n;
  let x = BigInt(Math.floor(Math.sqrt(Number(n))));
  while (x * x > n) x--;
  while ((x + 1n) * (x + 1n) <= n) x++;
  return x;
}

/** A stable text for a constant Poly, used to name the variables made from it. */
export function canonicalText(p: Poly): string {
  return toText(expanded(p), { trig: 'long', fullPrecision: true });
}

const QUARTER: ReadonlyArray<readonly [number, number]> = [
  [1, 0],
  [0, 1],
  [-1, 0],
  [0, -1],
];

/** An angle split as k·π/2 + rest (k in 0…3). */
export interface SplitAngle {
  readonly quarters: number;
  readonly rest: Poly;
}

export function splitAngle(angle: Poly, arithmetic: Arithmetic = 'exact'): SplitAngle {
  const piMono = monomialOf(piVar().index, 1);
  let quarters = 0;
  let rest = angle;
  const piCoef = angle.terms.get(piMono);
  if (piCoef instanceof Rational) {
    const twice = piCoef.mul(Rational.int(2n));
    if (twice.isInteger()) {
      quarters = Number(((twice.n % 4n) + 4n) % 4n);
      rest = angle.sub(Poly.variable(piVar()).scale(piCoef));
    }
  }
  const numeric = arithmetic === 'float' ? constantAngle(rest) : rest.constantValue()?.toNumber();
  if (numeric !== undefined && numeric !== 0) {
    // A decimal within SNAP_TOLERANCE of a multiple of π/2 (such as 1.5707963267948966,
    // the double nearest π/2) means that multiple: its cosine is 0, not 6e-17.
    const k = Math.round(numeric / (Math.PI / 2));
    if (Math.abs(numeric - (k * Math.PI) / 2) < SNAP_TOLERANCE) {
      quarters = (((quarters + k) % 4) + 4) % 4;
      rest = Poly.ZERO;
    }
  }
  return { quarters, rest };
}

/** cos and sin of k·π/2. */
export function quarterTurn(quarters: number): Trig {
  const [qc, qs] = QUARTER[quarters]!;
  return { cos: Poly.constant(qc), sin: Poly.constant(qs) };
}

/** The value of an angle made of numbers and π only, else undefined. */
function constantAngle(p: Poly): number | undefined {
  const piMono = monomialOf(piVar().index, 1);
  let x = 0;
  for (const [m, c] of p.terms) {
    if (m === '') x += c.toNumber();
    else if (m === piMono) x += c.toNumber() * Math.PI;
    else return undefined;
  }
  return x;
}

/** cos and sin of a constant angle given as a Poly (see the module comment). */
export function trigOf(angle: Poly, arithmetic: Arithmetic = 'exact'): Trig {
  const { quarters, rest } = splitAngle(angle, arithmetic);
  const [qc, qs] = QUARTER[quarters]!;
  if (rest.isZero()) return { cos: Poly.constant(qc), sin: Poly.constant(qs) };
  const measured = arithmetic === 'float' ? constantAngle(rest) : undefined;
  const { cos: c, sin: s } =
    measured !== undefined
      ? {
          cos: Poly.constant(Real.of(Math.cos(measured))),
          sin: Poly.constant(Real.of(Math.sin(measured))),
        }
      : trigPairOf(rest);
  // cos(x + kπ/2) = cos x·cos kπ/2 − sin x·sin kπ/2;  sin(x + kπ/2) = sin x·cos kπ/2 + cos x·sin kπ/2
  return {
    cos: c.scale(Rational.fromNumber(qc)).sub(s.scale(Rational.fromNumber(qs))),
    sin: s.scale(Rational.fromNumber(qc)).add(c.scale(Rational.fromNumber(qs))),
  };
}

/** The variable pair of a symbolic angle, named by its form whose first term is positive. */
function trigPairOf(rest: Poly): Trig {
  // sin(−x) = −sin x
  const text = canonicalText(rest);
  const negative = text.startsWith('-');
  const arg = negative ? rest.neg() : rest;
  const pair = trigPair(negative ? canonicalText(arg) : text, { arg });
  const s = Poly.variable(pair.sin);
  return { cos: Poly.variable(pair.cos), sin: negative ? s.neg() : s };
}

/** cos(a + b), sin(a + b). */
export function addAngles(a: Trig, b: Trig): Trig {
  return {
    cos: a.cos.mul(b.cos).sub(a.sin.mul(b.sin)),
    sin: a.sin.mul(b.cos).add(a.cos.mul(b.sin)),
  };
}
