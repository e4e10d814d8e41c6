/**
 * Presentation of a derivation: every entry as plain text and LaTeX, the coefficients
 * factored (factor.ts), and the equations of motion in the 1988 paper's form (2.5):
 *   F_i = Σ_k D_ik q̈_k + Σ_{j ≤ k} h_ijk q̇_j q̇_k + G_i,
 * where h_ijk = c_ijk for j = k and 2 c_ijk for j < k (c the Christoffel symbols).
 */
import { Rational } from '../cas/rational';
import { add, monomialExpr, mul, toLatex, toText, type DExpr } from '../cas/display';
import { factorForDisplay } from '../cas/factor';
import { multiplyMonomials } from '../cas/monomial';
import type { NameStyle } from '../cas/names';
import type { Poly } from '../cas/poly';
import type { Derivation } from './derive';

export interface Printed {
  readonly text: string;
  readonly latex: string;
}

/**
 * S1, C1, C23 unless a parameter has such a name, or the arm has 10 joints or more (where
 * S12 could be joint 12 or q1 + q2): then sin(q1), cos(q2 + q3).
 */
export function nameStyleFor(d: Derivation): NameStyle {
  const clash = d.robot.model.symbols.some((s) => /^[SC]\d+$/.test(s));
  return { trig: clash || d.n >= 10 ? 'long' : 'short' };
}

const factored = new WeakMap<Poly, DExpr>();

/** factorForDisplay, once per Poly (entries recur: D_ik in F_i, c_ijk in C_ij). */
export function displayOf(p: Poly): DExpr {
  let e = factored.get(p);
  if (!e) factored.set(p, (e = factorForDisplay(p)));
  return e;
}

export function printDisplay(e: DExpr, style: NameStyle): Printed {
  return { text: toText(e, style), latex: toLatex(e, style) };
}

export function printPoly(p: Poly, style: NameStyle): Printed {
  return printDisplay(displayOf(p), style);
}

/** C_ij = Σ_k c_ijk q̇_k, shown as that sum of factored Christoffel symbols. */
export function coriolisEntryDisplay(d: Derivation, i: number, j: number): DExpr {
  const terms: DExpr[] = [];
  for (let k = 0; k < d.n; k++) {
    const c = d.christoffel[i]![j]![k]!;
    if (!c.isZero())
      terms.push(
        mul(Rational.ONE, [
          displayOf(c),
          monomialExpr(Rational.ONE, monomialOfVariable(d.joints[k]!.qd)),
        ]),
      );
  }
  return add(terms);
}

/** The monomial of a one-variable Poly such as q̈_k. */
function monomialOfVariable(p: Poly): string {
  return [...p.terms.keys()][0]!;
}

/**
 * The display form of F_i grouped by q̈_k, q̇_j q̇_k, gravity and friction:
 * τ_i = Σ_k D_ik q̈_k + Σ_{j≤k} (2 − δ_jk) c_ijk q̇_j q̇_k + G_i + Fv_i q̇_i + Fc_i sgn(q̇_i)
 */
export function equationDisplay(d: Derivation, i: number): DExpr {
  const terms: DExpr[] = [];
  const withFactor = (coef: Poly, monomial: string, scale: Rational) => {
    if (coef.isZero()) return;
    terms.push(mul(scale, [displayOf(coef), monomialExpr(Rational.ONE, monomial)]));
  };
  for (let k = 0; k < d.n; k++)
    withFactor(d.D[i]![k]!, monomialOfVariable(d.joints[k]!.qdd), Rational.ONE);
  for (let j = 0; j < d.n; j++) {
    for (let k = j; k < d.n; k++) {
      const m = multiplyMonomials(
        monomialOfVariable(d.joints[j]!.qd),
        monomialOfVariable(d.joints[k]!.qd),
      );
      withFactor(d.christoffel[i]![j]![k]!, m, j === k ? Rational.ONE : Rational.of(2n));
    }
  }
  if (!d.G[i]!.isZero()) terms.push(displayOf(d.G[i]!));
  // friction: Fv_i q̇_i + Fc_i sgn(q̇_i)
  const f = d.robot.links[i]!.friction;
  withFactor(f.viscous, monomialOfVariable(d.joints[i]!.qd), Rational.ONE);
  withFactor(f.coulomb, monomialOfVariable(d.joints[i]!.sgn), Rational.ONE);
  return add(terms);
}

export function printEquation(
  d: Derivation,
  i: number,
  style: NameStyle = nameStyleFor(d),
): Printed {
  const e = equationDisplay(d, i);
  return { text: toText(e, style), latex: toLatex(e, style) };
}
