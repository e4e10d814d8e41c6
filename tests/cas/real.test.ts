/**
 * Measured numbers as doubles (cas/real.ts, robot/to-poly.ts `float`), and the dropping of
 * negligible terms (cas/negligible.ts).
 */
import { describe, expect, it } from 'vitest';
import { withoutNegligible } from '../../src/cas/negligible';
import { Poly } from '../../src/cas/poly';
import { Rational } from '../../src/cas/rational';
import { Real } from '../../src/cas/real';
import { paramVar } from '../../src/cas/variables';
import { derive } from '../../src/dynamics/derive';
import { buildReport } from '../../src/dynamics/report';
import { evaluateDerivation } from '../../src/numeric/evaluate-derivation';
import { newtonEulerDynamics } from '../../src/numeric/newton-euler';
import { numericRobot } from '../../src/numeric/numeric-robot';
import { parseExpression as parseExpr } from '../../src/robot/mathjs-adapter';
import { parseRobotOrThrow } from '../../src/robot/parse';
import { toPoly, trigOf } from '../../src/robot/to-poly';
import { relativeError } from '../helpers/compare';

const float = (text: string) => toPoly(parseExpr(text), 'float');

describe('Real coefficients', () => {
  it('a cancellation is an exact zero, measured against what met', () => {
    const a = 0.7;
    const c = Real.of(Math.cos(a));
    const s = Real.of(Math.sin(a));
    const one = c.mul(c).add(s.mul(s));
    expect(one.sub(Rational.ONE).isZero()).toBe(true);
    // a true difference far above the rounding stays
    expect(
      Real.of(1)
        .add(Real.of(-1 + 1e-9))
        .isZero(),
    ).toBe(false);
  });

  it('Rational with Real makes Real; Rational with Rational stays exact', () => {
    expect(Rational.of(1n, 3n).add(Real.of(0.5))).toBeInstanceOf(Real);
    expect(Rational.of(1n, 3n).mul(Rational.of(3n))).toEqual(Rational.ONE);
    expect(Real.of(0.25).mul(Rational.int(4n)).toNumber()).toBe(1);
  });

  it('prints 12 significant digits, keeps the double whole for code', () => {
    const x = Real.of(0.4318).mul(Real.of(0.4318));
    expect(x.toDisplayString()).toBe('0.18645124');
    expect(Number(x.toString())).toBe(0.4318 * 0.4318);
    expect((Real.of(1.5e-7) as Real).toDisplayString()).toBe('1.5e-7');
    // below 1e-4 the exponent form (shorter, its digits in view); from 1e-4 on plain
    expect((Real.of(0.0000954) as Real).toDisplayString()).toBe('9.54e-5');
    expect((Real.of(-0.00004209) as Real).toDisplayString()).toBe('-4.209e-5');
    expect((Real.of(0.0001) as Real).toDisplayString()).toBe('0.0001');
    expect((Real.of(0.000421) as Real).toDisplayString()).toBe('0.000421');
  });
});

describe('toPoly in floating point', () => {
  it('decimals are doubles; integers, fractions and symbols stay exact', () => {
    expect(float('0.4318').constantValue()).toBeInstanceOf(Real);
    expect(float('2').constantValue()).toEqual(Rational.of(2n));
    expect(float('1/3').constantValue()).toEqual(Rational.of(1n, 3n));
    expect(float('m1*2').equals(Poly.variable(paramVar('m1')).scale(Rational.of(2n)))).toBe(true);
  });

  it('sin and cos of constant angles are numbers, quarter turns exact', () => {
    const t = trigOf(float('0.3'), 'float');
    expect(t.cos.constantValue()!.toNumber()).toBe(Math.cos(0.3));
    expect(t.sin.constantValue()!.toNumber()).toBe(Math.sin(0.3));
    for (const q of ['pi/2', '1.57079632679', '0.5*pi', '90*deg', '-1.5707963267949']) {
      const r = trigOf(float(q), 'float');
      expect(r.cos.isZero(), q).toBe(true);
      expect(Math.abs(r.sin.constantValue()!.toNumber()), q).toBe(1);
      expect(r.sin.constantValue(), q).toBeInstanceOf(Rational);
    }
    // 30° is a measured angle in floating point, a variable pair in exact arithmetic
    expect(trigOf(float('30*deg'), 'float').sin.constantValue()!.toNumber()).toBeCloseTo(0.5, 15);
    expect(trigOf(toPoly(parseExpr('0.3')), 'exact').sin.constantValue()).toBeUndefined();
  });
});

describe('negligible terms', () => {
  const x = Poly.variable(paramVar('negx'));
  const y = Poly.variable(paramVar('negy'));
  it('a term far below the largest of its kind is dropped, exact ones never', () => {
    const p = x
      .scale(Real.of(2))
      .add(x.scale(Real.of(1e-13)).mul(float('sin(0.2)')).mul(x).mul(x)) // other kind: kept
      .add(Poly.constant(Real.of(3)))
      .add(Poly.constant(Real.of(3e-12)).mul(float('cos(0.4)'))) // same constant: folds
      .add(y.scale(Real.of(1e-20))) // only one of its kind: kept
      .add(y.mul(x).scale(Rational.of(1n, 1000000000000000n)));
    expect(withoutNegligible(p).equals(p)).toBe(true);
  });

  it('drops exactly the negligible floating terms within a group', () => {
    const q1 = derive(
      parseRobotOrThrow({
        convention: 'standard',
        links: [{ type: 'R', a: 1, mass: 1, com: [1, 0, 0] }],
      }),
    ).joints[0]!;
    const c1 = q1.trig!.cos;
    const s1 = q1.trig!.sin;
    const p = x
      .mul(c1)
      .scale(Real.of(2))
      .add(x.mul(s1).scale(Real.of(1e-13)));
    expect(withoutNegligible(p).equals(x.mul(c1).scale(Real.of(2)))).toBe(true);
    expect(withoutNegligible(p, 1e-14).equals(p)).toBe(true);
  });
});

describe('deriving in floating point', () => {
  const arm = (theta: string, alpha: string) => ({
    convention: 'standard',
    gravity: [0.3, -0.2, -9.81],
    links: [
      { type: 'R', theta, a: 0.31, alpha, mass: 1.7, com: [0.1, 0.02, -0.03] },
      {
        type: 'R',
        theta: 0.2,
        a: 0.27,
        d: 0.05,
        alpha: 0.9,
        mass: 1.1,
        com: [0.12, -0.01, 0.02],
        inertia: { xx: 0.01, yy: 0.02, zz: 0.015, xy: 0.001 },
      },
    ],
  });

  it('two offsets equal to 12 digits are two different angles', () => {
    const a = parseRobotOrThrow(arm('0.11', '0.3'));
    const b = parseRobotOrThrow(arm('0.1100000000004', '0.3'));
    const state = { q: [0.4, -0.7], qd: [0.3, 0.2], qdd: [0.1, -0.5] };
    for (const model of [a, b, a]) {
      const got = evaluateDerivation(derive(model), state);
      const ref = newtonEulerDynamics(numericRobot(model), state.q, state.qd, state.qdd);
      expect(relativeError(got.tau, ref.tau)).toBeLessThan(1e-9);
    }
  });

  it('has no sin/cos variables of constant angles, and prints its numbers in 12 digits', () => {
    const d = derive(parseRobotOrThrow(arm('0.11', '0.3')));
    const text = JSON.stringify(buildReport(d));
    expect(text).not.toMatch(/sin\(0\.3\)|cos\(0\.3\)/);
    const digits = (x: string) => x.replace('.', '').replace(/^0+/, '').length;
    const longest = Math.max(...(text.match(/\d+\.\d+/g) ?? []).map(digits));
    expect(longest).toBeGreaterThan(6);
    expect(longest).toBeLessThanOrEqual(12);
    const exact = JSON.stringify(
      buildReport(derive(parseRobotOrThrow(arm('0.11', '0.3')), { exact: true })),
    );
    expect(exact).toMatch(/0\.3/);
  });
});
