/**
 * Floating-point polynomial coefficients: the numbers of a measured robot.
 *
 * A decimal parameter (0.4318, a URDF's 0.649262481663582) is a measurement, not an exact
 * number, so a robot's decimals and the sines and cosines of its constant angles are
 * doubles in its polynomials (see to-poly.ts; `--exact` keeps them as BigInt rationals).
 * Exact input (integers, fractions of integers, quarter turns, symbols) stays Rational,
 * and a Rational meeting a Real makes a Real.
 *
 * Each Real carries a scale s ≥ |v|: the sum of the magnitudes of everything that went
 * into it (s(a ± b) = s(a) + s(b), s(a·b) = s(a)·s(b)), so s·2⁻⁵³ bounds the rounding error
 * of each operation that made it. A result with |v| ≤ CANCELLATION_TOLERANCE · s is a
 * cancellation (cos²α + sin²α − 1, or the same term reached by two routes) and is exactly
 * zero: the term disappears, as it would in exact arithmetic, and the closed form stays
 * as small as the physics allows. The error this admits is at most 10⁻¹² of the
 * magnitudes that met, far inside the 10⁻⁹ the tests ask.
 */
import { Rational, type Coef } from './rational';

/** |v| ≤ this · scale counts as an exact cancellation (the module comment). */
export const CANCELLATION_TOLERANCE = 1e-12;

/** Significant digits of a Real in printed equations (the double itself is kept whole). */
export const PRINTED_DIGITS = 12;

export class Real {
  private constructor(
    /** the value */
    readonly v: number,
    /** the magnitude of what made it, ≥ |v| */
    readonly s: number,
  ) {}

  /** v as a coefficient: Rational.ZERO when it is a cancellation against scale s. */
  static of(v: number, s: number = Math.abs(v)): Coef {
    if (!Number.isFinite(v)) throw new RangeError(`not a finite number: ${v}`);
    const scale = Math.max(s, Math.abs(v));
    if (Math.abs(v) <= CANCELLATION_TOLERANCE * scale || v === 0) return Rational.ZERO;
    return new Real(v, scale);
  }

  isZero(): boolean {
    return false;
  }
  isOne(): boolean {
    return false;
  }
  isInteger(): boolean {
    return false;
  }
  sign(): number {
    return this.v > 0 ? 1 : -1;
  }

  add(o: Coef): Coef {
    return o instanceof Real
      ? Real.of(this.v + o.v, this.s + o.s)
      : Real.of(this.v + o.toNumber(), this.s + Math.abs(o.toNumber()));
  }
  sub(o: Coef): Coef {
    return this.add(o.neg());
  }
  mul(o: Coef): Coef {
    if (o instanceof Real) return Real.of(this.v * o.v, this.s * o.s);
    if (o.isZero()) return Rational.ZERO;
    const x = o.toNumber();
    return Real.of(this.v * x, this.s * Math.abs(x));
  }
  div(o: Coef): Coef {
    if (o.isZero()) throw new RangeError('division by zero');
    // relative error bounds add: s(a/b) = s(a)/|b| · (1 + s(b)/|b|) to first order
    if (o instanceof Real)
      return Real.of(this.v / o.v, (this.s / Math.abs(o.v)) * (o.s / Math.abs(o.v)));
    const x = o.toNumber();
    return Real.of(this.v / x, this.s / Math.abs(x));
  }
  neg(): Real {
    return new Real(-this.v, this.s);
  }
  abs(): Real {
    return this.v < 0 ? this.neg() : this;
  }
  /**
   * Equal to within the cancellation tolerance: the same number reached by two routes of
   * rounding. (Real never equals a Rational: exact and measured numbers are kept apart.)
   */
  equals(o: Coef): boolean {
    return o instanceof Real && Math.abs(this.v - o.v) <= CANCELLATION_TOLERANCE * (this.s + o.s);
  }
  pow(k: number): Coef {
    if (k < 0) return Real.of(1 / this.v, 1 / this.s).pow(-k);
    return Real.of(this.v ** k, this.s ** k);
  }

  toNumber(): number {
    return this.v;
  }

  /**
   * PRINTED_DIGITS significant digits, trailing zeros dropped: "0.18645124", "0.00012",
   * "9.54e-5" (below 10⁻⁴ the exponent form is the shorter: "0.0000954" hides its digits).
   */
  toDisplayString(): string {
    // printed twice per entry (text and LaTeX), and a shared coefficient more often
    return (this.shown ??= this.displayText());
  }

  private shown: string | undefined;

  private displayText(): string {
    const small = this.v !== 0 && Math.abs(this.v) < 1e-4;
    const text = small
      ? this.v.toExponential(PRINTED_DIGITS - 1)
      : this.v.toPrecision(PRINTED_DIGITS);
    const [mantissa, exponent] = text.split('e');
    const m = mantissa!.includes('.') ? mantissa!.replace(/0+$/, '').replace(/\.$/, '') : mantissa!;
    return exponent === undefined ? m : `${m}e${Number(exponent)}`;
  }

  /** The double in full (round-trip) precision: what generated code and eval use. */
  toString(): string {
    return String(this.v);
  }
}
