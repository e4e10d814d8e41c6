/**
 * Presentation of a derivation: every entry as plain text and LaTeX, the coefficients
 * factored (factor.ts), and the equations of motion in the 1988 paper's form (2.5):
 *   F_i = Σ_k D_ik q̈_k + Σ_{j ≤ k} h_ijk q̇_j q̇_k + G_i,
 * where h_ijk = c_ijk for j = k and 2 c_ijk for j < k (c the Christoffel symbols).
 */
import { Rational } from '../cas/rational';
import { add, monomialExpr, mul, spreadSign, toLatex, toText, type DExpr } from '../cas/display';
import { factorForDisplay } from '../cas/factor';
import { monomialOf, multiplyMonomials, type Monomial } from '../cas/monomial';
import { absoluteAccelerationVar, absoluteVelocityVar } from '../cas/variables';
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

/** printPoly with a cache: entries recur (D_ik in F_i, a trace term in two sums). */
export function cachedPrinter(style: NameStyle): (p: Poly) => Printed {
  const cache = new Map<Poly, Printed>();
  return (p) => {
    let v = cache.get(p);
    if (!v) cache.set(p, (v = printPoly(p, style)));
    return v;
  };
}

export function printPoly(p: Poly, style: NameStyle): Printed {
  return printDisplay(displayOf(p), style);
}

/** printPoly with a minus in front of a whole sum spread over it (a frame's −l1·S1 − l2·S12). */
export function printPolySpread(p: Poly, style: NameStyle): Printed {
  return printDisplay(spreadSign(displayOf(p)), style);
}

/**
 * What the report shows: D, the Christoffel symbols and G, with the rates they multiply:
 * in q (q̇_k, q̈_k), or in the absolute angles φ when the derivation was built in them
 * (φ̇_k, φ̈_k; absolute-angles.ts).
 */
export interface ShownForm {
  readonly absolute: boolean;
  readonly D: readonly (readonly Poly[])[];
  readonly christoffel: readonly (readonly (readonly Poly[])[])[];
  readonly G: readonly Poly[];
  /** the monomials q̇_k (or φ̇_k) and q̈_k (or φ̈_k) */
  readonly rate: readonly Monomial[];
  readonly acceleration: readonly Monomial[];
}

export function shownForm(d: Derivation): ShownForm {
  const f = d.absolute;
  if (!f)
    return {
      absolute: false,
      D: d.D,
      christoffel: d.christoffel,
      G: d.G,
      rate: d.joints.map((j) => monomialOfVariable(j.qd)),
      acceleration: d.joints.map((j) => monomialOfVariable(j.qdd)),
    };
  const one = (v: { index: number }) => monomialOf(v.index, 1);
  return {
    absolute: true,
    D: f.D,
    christoffel: f.christoffel,
    G: f.G,
    rate: d.joints.map((j) => one(absoluteVelocityVar(j.joint))),
    acceleration: d.joints.map((j) => one(absoluteAccelerationVar(j.joint))),
  };
}

/** C_ij = Σ_k c_ijk q̇_k, shown as that sum of factored Christoffel symbols. */
export function coriolisEntryDisplay(f: ShownForm, i: number, j: number): DExpr {
  const terms: DExpr[] = [];
  f.rate.forEach((rate, k) => {
    const c = f.christoffel[i]![j]![k]!;
    if (!c.isZero())
      terms.push(mul(Rational.ONE, [displayOf(c), monomialExpr(Rational.ONE, rate)]));
  });
  return add(terms);
}

/** The monomial of a one-variable Poly such as q̈_k. */
function monomialOfVariable(p: Poly): string {
  return [...p.terms.keys()][0]!;
}

/**
 * The display form of F_i grouped by q̈_k, q̇_j q̇_k, gravity and friction:
 * τ_i = Σ_k D_ik q̈_k + Σ_{j≤k} (2 − δ_jk) c_ijk q̇_j q̇_k + G_i + Fv_i q̇_i + Fc_i sgn(q̇_i);
 * in absolute angles the generalized force of φ_i, without the joints' friction (which
 * acts on q: τ_q = Aᵀ τ_φ + τ_f, torqueInAbsoluteAngles).
 */
export function equationDisplay(d: Derivation, i: number, f: ShownForm = shownForm(d)): DExpr {
  const terms: DExpr[] = [];
  const withFactor = (coef: Poly, monomial: string, scale: Rational) => {
    if (coef.isZero()) return;
    terms.push(mul(scale, [displayOf(coef), monomialExpr(Rational.ONE, monomial)]));
  };
  for (let k = 0; k < d.n; k++) withFactor(f.D[i]![k]!, f.acceleration[k]!, Rational.ONE);
  for (let j = 0; j < d.n; j++) {
    for (let k = j; k < d.n; k++) {
      const m = multiplyMonomials(f.rate[j]!, f.rate[k]!);
      withFactor(f.christoffel[i]![j]![k]!, m, j === k ? Rational.ONE : Rational.of(2n));
    }
  }
  if (!f.G[i]!.isZero()) terms.push(displayOf(f.G[i]!));
  if (!f.absolute) terms.push(frictionDisplay(d, i));
  return add(terms);
}

/**
 * τ_i by the names of the entries it is made of, as the 1988 paper writes F_i:
 * τ_i = Σ_k D_ik q̈_k + Σ_{j≤k} (2 − δ_jk) c_ijk q̇_j q̇_k + G_i + friction, zero entries
 * left out (the filtered print of significance.ts, whose entries follow it).
 */
export function namedEquation(d: Derivation, i: number, f: ShownForm, style: NameStyle): Printed {
  const two = (a: number) => (d.n >= 10 ? `${a + 1},` : `${a + 1}`);
  const ix = (...xs: number[]) => xs.map(two).join('').replace(/,$/, '');
  const text: string[] = [];
  const latex: string[] = [];
  for (let k = 0; k < d.n; k++)
    if (!f.D[i]![k]!.isZero()) {
      text.push(`D${ix(i, k)}*qdd${k + 1}`);
      latex.push(`D_{${ix(i, k)}} \\ddot q_{${k + 1}}`);
    }
  for (let j = 0; j < d.n; j++)
    for (let k = j; k < d.n; k++)
      if (!f.christoffel[i]![j]![k]!.isZero()) {
        const c = ix(i, j, k);
        if (j === k) {
          text.push(`c${c}*qd${j + 1}^2`);
          latex.push(`c_{${c}} \\dot q_{${j + 1}}^2`);
        } else {
          text.push(`2*c${c}*qd${j + 1}*qd${k + 1}`);
          latex.push(`2 c_{${c}} \\dot q_{${j + 1}} \\dot q_{${k + 1}}`);
        }
      }
  if (!f.G[i]!.isZero()) {
    text.push(`G${i + 1}`);
    latex.push(`G_{${i + 1}}`);
  }
  const friction = printDisplay(frictionDisplay(d, i), style);
  if (friction.text !== '0') {
    text.push(friction.text);
    latex.push(friction.latex);
  }
  const join = (xs: string[]) => (xs.length === 0 ? '0' : xs.join(' + ').replace(/\+ -/g, '- '));
  return { text: join(text), latex: join(latex) };
}

/** Fv_i q̇_i + Fc_i sgn(q̇_i) */
function frictionDisplay(d: Derivation, i: number): DExpr {
  const f = d.robot.links[i]!.friction;
  const terms: DExpr[] = [];
  const withFactor = (coef: Poly, p: Poly) => {
    if (!coef.isZero())
      terms.push(
        mul(Rational.ONE, [displayOf(coef), monomialExpr(Rational.ONE, monomialOfVariable(p))]),
      );
  };
  withFactor(f.viscous, d.joints[i]!.qd);
  withFactor(f.coulomb, d.joints[i]!.sgn);
  return add(terms);
}

/**
 * τ_i in absolute angles: τ_q = Aᵀ τ_φ + τ_f, that is τ_i = τ^φ_i + τ^φ_{i+1} + … over the
 * joints of i's chain from i on (absolute-angles.ts), plus joint i's friction.
 */
export function torqueInAbsoluteAngles(d: Derivation, i: number, style: NameStyle): Printed {
  const chain = d.absolute!.chain;
  const forces = chain.flatMap((c, a) => (c.includes(i) ? [a + 1] : []));
  const friction = printDisplay(frictionDisplay(d, i), style);
  const join = (parts: string[], extra: string) =>
    extra === '0'
      ? parts.join(' + ')
      : `${parts.join(' + ')} ${extra.startsWith('-') ? `- ${extra.slice(1)}` : `+ ${extra}`}`;
  return {
    text: join(
      forces.map((a) => `tauphi${a}`),
      friction.text,
    ),
    latex: join(
      forces.map((a) => `\\tau^{\\varphi}_{${a}}`),
      friction.latex,
    ),
  };
}

/** φ_k = q_a + … + q_k for every joint (φ_k = q_k outside a chain of parallel axes). */
export function absoluteAngles(d: Derivation): Printed[] {
  return d.absolute!.chain.map((c) => ({
    text: c.map((j) => `q${j + 1}`).join(' + '),
    latex: c.map((j) => `q_{${j + 1}}`).join(' + '),
  }));
}

export function printEquation(
  d: Derivation,
  i: number,
  style: NameStyle = nameStyleFor(d),
  f: ShownForm = shownForm(d),
): Printed {
  const e = equationDisplay(d, i, f);
  return { text: toText(e, style), latex: toLatex(e, style) };
}
