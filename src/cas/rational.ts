/**
 * Exact rational numbers n/d with BigInt parts, d > 0, gcd(n, d) = 1.
 *
 * The coefficients of a canonical polynomial are Rationals (or, for measured numbers,
 * Reals: cas/real.ts), so that a zero is exactly zero and two equal expressions are
 * structurally equal. Integers (d = 1) take fast paths
 * that skip the gcd, which is what nearly all symbolic dynamics coefficients are.
 */
import { Real } from './real';

/** A polynomial coefficient: exact (Rational) or measured (Real, cas/real.ts). */
export type Coef = Rational | Real;

export class Rational {
  private constructor(
    readonly n: bigint,
    readonly d: bigint,
  ) {}

  static readonly ZERO = new Rational(0n, 1n);
  static readonly ONE = new Rational(1n, 1n);
  static readonly MINUS_ONE = new Rational(-1n, 1n);
  static readonly HALF = new Rational(1n, 2n);

  /** n/d reduced to lowest terms; throws on d = 0. */
  static of(n: bigint | number, d: bigint | number = 1n): Rational {
    let nn = BigInt(n);
    let dd = BigInt(d);
    if (dd === 0n) throw new RangeError('division by zero');
    if (dd < 0n) {
      nn = -nn;
      dd = -dd;
    }
    if (dd === 1n) return Rational.int(nn);
    const g = gcd(nn < 0n ? -nn : nn, dd);
    return g === 1n ? new Rational(nn, dd) : new Rational(nn / g, dd / g);
  }

  static int(n: bigint): Rational {
    if (n === 0n) return Rational.ZERO;
    if (n === 1n) return Rational.ONE;
    if (n === -1n) return Rational.MINUS_ONE;
    return new Rational(n, 1n);
  }

  /**
   * The exact value of a decimal literal such as "0.4318", "-1e-3" or "12".
   * Returns undefined for anything that is not a finite decimal.
   */
  static parseDecimal(text: string): Rational | undefined {
    const m = /^([+-]?)(\d*)(?:\.(\d*))?(?:[eE]([+-]?\d+))?$/.exec(text.trim());
    if (!m || (m[2] === '' && (m[3] ?? '') === '')) return undefined;
    const digits = (m[2] ?? '') + (m[3] ?? '');
    let exp = (m[4] ? Number(m[4]) : 0) - (m[3] ?? '').length;
    if (!Number.isFinite(exp) || Math.abs(exp) > 400) return undefined;
    let n = BigInt(digits === '' ? '0' : digits);
    if (m[1] === '-') n = -n;
    if (exp >= 0) return Rational.int(n * 10n ** BigInt(exp));
    exp = -exp;
    return Rational.of(n, 10n ** BigInt(exp));
  }

  /**
   * The rational a user meant by a JavaScript number: its shortest round-trip decimal
   * (0.1 is 1/10, not the binary double nearest to it).
   */
  static fromNumber(x: number): Rational {
    if (!Number.isFinite(x)) throw new RangeError(`not a finite number: ${x}`);
    if (Number.isInteger(x) && Math.abs(x) <= Number.MAX_SAFE_INTEGER)
      return Rational.int(BigInt(x));
    const r = Rational.parseDecimal(String(x));
    if (!r) throw new RangeError(`not a finite number: ${x}`);
    return r;
  }

  isZero(): boolean {
    return this.n === 0n;
  }
  isOne(): boolean {
    return this.n === 1n && this.d === 1n;
  }
  isInteger(): boolean {
    return this.d === 1n;
  }
  sign(): number {
    return this.n > 0n ? 1 : this.n < 0n ? -1 : 0;
  }

  add(o: Rational): Rational;
  add(o: Coef): Coef;
  add(o: Coef): Coef {
    if (o instanceof Real) return o.add(this);
    if (this.d === 1n && o.d === 1n) return Rational.int(this.n + o.n);
    if (this.d === o.d) return Rational.of(this.n + o.n, this.d);
    return Rational.of(this.n * o.d + o.n * this.d, this.d * o.d);
  }
  sub(o: Rational): Rational;
  sub(o: Coef): Coef;
  sub(o: Coef): Coef {
    return this.add(o.neg());
  }
  mul(o: Rational): Rational;
  mul(o: Coef): Coef;
  mul(o: Coef): Coef {
    if (o instanceof Real) return o.mul(this);
    if (this.d === 1n && o.d === 1n) return Rational.int(this.n * o.n);
    return Rational.of(this.n * o.n, this.d * o.d);
  }
  div(o: Rational): Rational;
  div(o: Coef): Coef;
  div(o: Coef): Coef {
    if (o instanceof Real) return this.isZero() ? this : Real.of(this.toNumber()).div(o);
    return Rational.of(this.n * o.d, this.d * o.n);
  }
  neg(): Rational {
    return this.n === 0n ? this : new Rational(-this.n, this.d);
  }
  abs(): Rational {
    return this.n < 0n ? this.neg() : this;
  }
  equals(o: Coef): boolean {
    return o instanceof Rational && this.n === o.n && this.d === o.d;
  }
  pow(k: number): Rational {
    if (k < 0) return Rational.ONE.div(this).pow(-k);
    return Rational.of(this.n ** BigInt(k), this.d ** BigInt(k));
  }

  toNumber(): number {
    if (this.d === 1n) return Number(this.n);
    const q = Number(this.n) / Number(this.d);
    if (Number.isFinite(q)) return q;
    // Huge parts: scale both down to keep the quotient's precision.
    const shift = BigInt(Math.max(this.n.toString(2).length, this.d.toString(2).length) - 1000);
    return Number(this.n >> shift) / Number(this.d >> shift);
  }

  /**
   * The exact decimal expansion when the denominator is 2^a·5^b ("0.00040432"), else
   * undefined.
   */
  toDecimalString(): string | undefined {
    let d = this.d;
    let twos = 0;
    let fives = 0;
    while (d % 2n === 0n) {
      d /= 2n;
      twos++;
    }
    while (d % 5n === 0n) {
      d /= 5n;
      fives++;
    }
    if (d !== 1n) return undefined;
    const k = Math.max(twos, fives);
    const scaled =
      (this.n < 0n ? -this.n : this.n) * (this.d === 1n ? 1n : 10n ** BigInt(k) / this.d);
    const digits = scaled.toString().padStart(k + 1, '0');
    const int = digits.slice(0, digits.length - k);
    const frac = digits.slice(digits.length - k).replace(/0+$/, '');
    return (this.n < 0n ? '-' : '') + int + (frac ? `.${frac}` : '');
  }

  /** "3", "-1/2", "1/3"; decimals such as "0.4318" when the denominator is 2^a·5^b above 8. */
  toDisplayString(): string {
    if (this.d <= 8n) return this.toString();
    return this.toDecimalString() ?? this.toString();
  }

  /** "3", "-1/2". */
  toString(): string {
    return this.d === 1n ? this.n.toString() : `${this.n}/${this.d}`;
  }
}

export function gcd(a: bigint, b: bigint): bigint {
  if (a < 0n) a = -a;
  if (b < 0n) b = -b;
  while (b !== 0n) {
    const t = a % b;
    a = b;
    b = t;
  }
  return a;
}
