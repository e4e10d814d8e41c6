/**
 * "Check an answer" (issue 24 part 2): a student's expression for one entry of the
 * derivation (D12, c123 or H123, C12, G1, tau1 or F1, and the steps' U21, U211, A1, T2, J1,
 * whole or one element such as U21[1,4]) against dynagen's, decided exactly: both are
 * brought to the canonical polynomial of cas/poly.ts (sin and cos of each joint angle,
 * q̇, q̈, the parameters; reduced modulo sin² + cos² = 1), where equal functions have equal
 * terms. Angle sums (sin(q1 + q2), C12, S23), multiple angles (cos(2*q2)), products and
 * powers are expanded on the way, and Coulomb friction's sign(qd_i) is read; an unknown symbol or function, q_i outside sin and cos
 * of a revolute joint, or a division by a non-constant cannot be brought to that form and
 * get a message saying which.
 *
 * When they differ, the difference (yours − dynagen's) is printed, and where it can tell,
 * what part is off: a torque's terms are grouped by the q̈_k, q̇_j q̇_k or gravity (the
 * rest) they carry, and in each group the terms missing from the answer, the extra ones,
 * a flipped sign or a constant factor (2×) are named in words.
 */
import { refuseCoupled } from '../robot/coupling-support';
import { Rational, type Coef } from '../cas/rational';
import { Real } from '../cas/real';
import { factorAt } from '../cas/monomial';
import { Poly } from '../cas/poly';
import { budgetStage, TermBudgetExceeded, withTermBudget } from '../cas/term-budget';
import { paramVar, piVar, varInfo } from '../cas/variables';
import { freeSymbols, type ExprNode } from '../robot/expr';
import { ExpressionError, parseExpression } from '../robot/mathjs-adapter';
import { addAngles, toPoly, trigOf, type Trig } from '../robot/to-poly';
import type { Derivation } from './derive';
import { nameStyleFor, printEquation, printPoly, type Printed } from './present';
import { LagrangeEulerSteps, type Matrix4 } from './steps';
import { defaultFrameName } from '../robot/frame-names';
import { frameClosedForm } from './frame-polys';

export class CheckError extends Error {
  override readonly name = 'CheckError';
}

/**
 * The most terms an answer may expand to (the work allowed is the term budget's measure of it):
 * ten times the symbolic PUMA 560's largest entry.
 */
export const ANSWER_TERMS = 100_000;

/** The longest answer read, in characters (a PUMA's D11 by hand is a few hundred). */
export const MAX_ANSWER_LENGTH = 20_000;

/** JF: the frame's Jacobian (6 × n), TF: its pose ⁰T_F (issue 31; frame-polys.ts) */
export type EntryKind = 'D' | 'c' | 'C' | 'G' | 'tau' | 'U' | 'A' | 'T' | 'J' | 'JF' | 'TF';

export interface EntryName {
  readonly kind: EntryKind;
  /** 0-based */
  readonly indices: readonly number[];
  /** one element of a matrix, 0-based [row, column] */
  readonly element?: readonly [number, number];
  /** as printed: D12, tau1, U21[1,4] */
  readonly label: string;
}

const ARITY: Record<EntryKind, number[]> = {
  D: [2],
  c: [3],
  C: [2],
  G: [1],
  tau: [1],
  U: [2, 3],
  A: [1],
  T: [1],
  J: [1],
  JF: [0, 2],
  TF: [0],
};

/**
 * D12, D1,2, H123, c123, C12, G1, tau1, F1, U21, U211, A1, T01, J1 (the pseudo-inertia), each
 * with [r,c]; and a frame's T0F (its pose) and Jacobian: J (whole), J[2,3] or J23 (J2,3 from 10
 * joints on), row 1-6 (vx vy vz wx wy wz), column 1-n.
 */
export function parseEntryName(text: string, n: number): EntryName {
  const frame = frameEntry(text, n);
  if (frame) return frame;
  const m =
    /^\s*(tau|D|H|c|C|G|F|U|A|T0?|J)\s*_?\s*([\d,\s]+?)\s*(?:\[\s*(\d+)\s*,\s*(\d+)\s*\])?\s*$/.exec(
      text,
    );
  if (!m)
    throw new CheckError(
      `the entry "${text}" is not one dynagen prints: write D12, c123 (or H123), C12, G1, tau1 (or F1), U21, U211, A1, T1 or J1, an element as U21[1,4], or a frame's T0F and Jacobian J, J[2,3]`,
    );
  const letter = m[1]!;
  const kind: EntryKind =
    letter === 'H'
      ? 'c'
      : letter === 'F'
        ? 'tau'
        : letter.startsWith('T')
          ? 'T'
          : (letter as EntryKind);
  const digits = m[2]!.replace(/\s/g, '');
  const indices = digits.includes(',')
    ? digits.split(',').map(Number)
    : n < 10
      ? [...digits].map(Number)
      : [Number(digits)];
  // J with two indices: an element of the frame's Jacobian (J1 is link 1's pseudo-inertia)
  if (kind === 'J' && indices.length === 2 && m[3] === undefined)
    return frameElement('JF', text, indices[0]! - 1, indices[1]! - 1, n);
  if (!ARITY[kind].includes(indices.length))
    throw new CheckError(
      `${text}: ${letter} takes ${ARITY[kind].join(' or ')} ind${ARITY[kind][0] === 1 ? 'ex' : 'ices'}${n >= 10 ? ' separated by commas (D10,11)' : ''}`,
    );
  for (const i of indices)
    if (!(Number.isInteger(i) && i >= 1 && i <= n))
      throw new CheckError(`${text}: index ${i} is not a joint of this ${n}-joint robot (1…${n})`);
  const matrix = kind === 'U' || kind === 'A' || kind === 'T' || kind === 'J';
  if (m[3] !== undefined && !matrix)
    throw new CheckError(`${text}: ${letter} is a number, not a matrix: leave out [row, column]`);
  const element = m[3] !== undefined ? ([Number(m[3]) - 1, Number(m[4]) - 1] as const) : undefined;
  if (element && !element.every((x) => x >= 0 && x < 4))
    throw new CheckError(`${text}: rows and columns of a 4×4 matrix run from 1 to 4`);
  const name = `${kind}${indices.join(n >= 10 ? ',' : '')}`;
  return {
    kind,
    indices: indices.map((i) => i - 1),
    ...(element ? { element } : {}),
    label: element ? `${name}[${element[0] + 1},${element[1] + 1}]` : name,
  };
}

/** T0F, T0F[1,4], J, J[2,3]: the frame's entries, or undefined for any other name. */
function frameEntry(text: string, n: number): EntryName | undefined {
  const m = /^\s*(T_?0F|J)\s*(?:\[\s*(\d+)\s*,\s*(\d+)\s*\])?\s*$/.exec(text);
  if (!m) return undefined;
  const kind = m[1] === 'J' ? 'JF' : 'TF';
  if (m[2] === undefined) return { kind, indices: [], label: kind === 'JF' ? 'J' : 'T0F' };
  return frameElement(kind, text, Number(m[2]) - 1, Number(m[3]) - 1, n);
}

function frameElement(kind: 'JF' | 'TF', text: string, r: number, c: number, n: number): EntryName {
  const [rows, cols] = kind === 'JF' ? [6, n] : [4, 4];
  if (!(r >= 0 && r < rows && c >= 0 && c < cols))
    throw new CheckError(
      kind === 'JF'
        ? `${text}: the frame's Jacobian has rows 1 to 6 (vx vy vz wx wy wz) and columns 1 to ${n} (the joints)`
        : `${text}: rows and columns of a 4×4 matrix run from 1 to 4`,
    );
  return {
    kind,
    indices: [],
    element: [r, c],
    label: `${kind === 'JF' ? 'J' : 'T0F'}[${r + 1},${c + 1}]`,
  };
}

/** dynagen's value of an entry: a polynomial, or a matrix of them (4×4; the Jacobian 6×n). */
export function entryValue(
  d: Derivation,
  steps: LagrangeEulerSteps,
  e: EntryName,
  frame: string = defaultFrameName(d.robot.model),
): Poly | Matrix4 {
  const [i, j, k] = e.indices as [number, number, number];
  let v: Poly | Matrix4 | undefined;
  switch (e.kind) {
    case 'JF':
      v = frameClosedForm(d, frame).J as Matrix4;
      break;
    case 'TF': {
      const { R, p } = frameClosedForm(d, frame).T;
      v = [
        [...R[0], p[0]],
        [...R[1], p[1]],
        [...R[2], p[2]],
        [Poly.ZERO, Poly.ZERO, Poly.ZERO, Poly.ONE],
      ];
      break;
    }
    case 'D':
      v = d.D[i]![j]!;
      break;
    case 'c':
      v = d.christoffel[i]![j]![k]!;
      break;
    case 'C':
      v = d.C[i]![j]!;
      break;
    case 'G':
      v = d.G[i]!;
      break;
    case 'tau':
      v = d.tau[i]!;
      break;
    case 'A':
      v = steps.A(i);
      break;
    case 'T':
      v = steps.T(i);
      break;
    case 'J':
      v = steps.pseudoInertia(i);
      break;
    case 'U':
      // U_ij = 0 for j > i, U_ijk = U_ikj
      v =
        (e.indices.length === 2 ? steps.U(i, j) : steps.U2(i, Math.min(j, k), Math.max(j, k))) ??
        ZERO_MATRIX;
      break;
  }
  if (e.element && !(v instanceof Poly)) return v[e.element[0]]![e.element[1]]!;
  return v;
}

const ZERO_MATRIX: Matrix4 = Array.from({ length: 4 }, () => [
  Poly.ZERO,
  Poly.ZERO,
  Poly.ZERO,
  Poly.ZERO,
]);

/** sign(qd3) is read as the symbol sign__qd3 (a robot parameter of that name would be taken as it) */
const SIGN_PREFIX = 'sign__qd';

/** How the answer's names map to the derivation's variables. */
interface AnswerContext {
  readonly d: Derivation;
  readonly symbols: ReadonlySet<string>;
}

/** An angle Σ a_i q_i + rest: integer multiples of revolute joint angles and a constant. */
interface Angle {
  readonly joints: Map<number, number>;
  readonly rest: Poly;
}

function angleOf(e: ExprNode, ctx: AnswerContext): Angle {
  switch (e.k) {
    case 'sym': {
      const j = revoluteJoint(e.name, ctx);
      if (j !== undefined) return { joints: new Map([[j, 1]]), rest: Poly.ZERO };
      return { joints: new Map(), rest: answerPoly(e, ctx) };
    }
    case 'neg': {
      const a = angleOf(e.a, ctx);
      return { joints: new Map([...a.joints].map(([j, c]) => [j, -c])), rest: a.rest.neg() };
    }
    case 'add':
    case 'sub': {
      const a = angleOf(e.a, ctx);
      const b = angleOf(e.b, ctx);
      const s = e.k === 'add' ? 1 : -1;
      const joints = new Map(a.joints);
      for (const [j, c] of b.joints) joints.set(j, (joints.get(j) ?? 0) + s * c);
      return { joints, rest: e.k === 'add' ? a.rest.add(b.rest) : a.rest.sub(b.rest) };
    }
    case 'mul': {
      const a = angleOf(e.a, ctx);
      const b = angleOf(e.b, ctx);
      const [k, x] = a.joints.size === 0 ? [a.rest, b] : [b.rest, a];
      if ((a.joints.size > 0 && b.joints.size > 0) || !(k.constantValue() instanceof Rational))
        return nonLinear();
      const c = k.constantValue() as Rational;
      if (x.joints.size > 0 && !c.isInteger())
        throw new CheckError(
          `sin or cos of ${c.toString()} times a joint angle: dynagen's canonical form has whole multiples of the joint angles only`,
        );
      return {
        joints: new Map([...x.joints].map(([j, m]) => [j, m * Number(c.n)])),
        rest: x.rest.mul(k),
      };
    }
    case 'div': {
      const a = angleOf(e.a, ctx);
      const c = answerPoly(e.b, ctx).constantValue();
      if (!(c instanceof Rational) || c.isZero()) return nonLinear();
      const k = Rational.ONE.div(c);
      const joints = new Map<number, number>();
      for (const [j, m] of a.joints) {
        const x = Rational.int(BigInt(m)).mul(k);
        if (!x.isInteger())
          throw new CheckError(
            `sin or cos of a fraction of a joint angle: dynagen's canonical form has whole multiples of the joint angles only`,
          );
        joints.set(j, Number(x.n));
      }
      return { joints, rest: a.rest.scale(k) };
    }
    default:
      return { joints: new Map(), rest: answerPoly(e, ctx) };
  }
}

function nonLinear(): never {
  throw new CheckError(
    'the angle of a sin or cos must be a sum of joint angles and constants (q1 + q2, 2*q3, q1 - pi/2)',
  );
}

/** The joint (0-based) a name is the angle of, when the joint is revolute. */
function revoluteJoint(name: string, ctx: AnswerContext): number | undefined {
  const m = /^q(\d+)$/.exec(name);
  if (!m) return undefined;
  const j = Number(m[1]) - 1;
  const joint = ctx.d.joints[j];
  if (!joint) throw new CheckError(`${name}: this robot has joints q1 … q${ctx.d.n}`);
  return joint.type === 'R' ? j : undefined;
}

/** cos(k q_j), sin(k q_j) in the joint's canonical variables. */
function jointTrig(ctx: AnswerContext, j: number, k: number): Trig {
  const joint = ctx.d.joints[j]!;
  let one = joint.trig!;
  const chain = joint.slots.sum;
  if (chain && chain.length > 1) {
    // in a chain of parallel axes the variables are the absolute angle's,
    // φ_j = φ_{j−1} + q_j (robot-polys.ts parallelGroups): q_j = φ_j − φ_{j−1}
    const prev = ctx.d.joints[chain[chain.length - 2]!]!.trig!;
    one = addAngles(one, { cos: prev.cos, sin: prev.sin.neg() });
  } else if (joint.offset)
    // a joint whose variables are sin(q + θ0), cos(q + θ0): q = (q + θ0) − θ0
    one = addAngles(one, trigOf(joint.offset.neg(), 'exact'));
  let t: Trig = { cos: Poly.ONE, sin: Poly.ZERO };
  for (let r = 0; r < Math.abs(k); r++) t = addAngles(t, one);
  return k < 0 ? { cos: t.cos, sin: t.sin.neg() } : t;
}

function trigOfAngle(a: Angle, ctx: AnswerContext): Trig {
  for (const v of a.rest.variables()) {
    const kind = varInfo(v).kind;
    if (kind === 'q' || kind === 'qd' || kind === 'qdd')
      throw new CheckError(
        `sin or cos of ${varInfo(v).name}: ${kind === 'q' ? 'a prismatic joint’s equations are polynomials in its q' : 'a joint rate'}, not an angle`,
      );
  }
  let t = trigOf(a.rest, 'exact');
  for (const [j, k] of a.joints) if (k !== 0) t = addAngles(t, jointTrig(ctx, j, k));
  return t;
}

/** S12 = sin(q1 + q2), C3 = cos(q3): the short names dynagen prints. */
function shortTrig(name: string, ctx: AnswerContext): Poly | undefined {
  const m = /^([SC])(\d+)$/.exec(name);
  if (!m || ctx.symbols.has(name) || ctx.d.n >= 10) return undefined;
  const joints = new Map<number, number>();
  for (const ch of m[2]!) {
    const j = Number(ch) - 1;
    if (!ctx.d.joints[j] || ctx.d.joints[j]!.type !== 'R')
      throw new CheckError(`${name}: joint ${ch} is not a revolute joint of this robot`);
    joints.set(j, (joints.get(j) ?? 0) + 1);
  }
  const t = trigOfAngle({ joints, rest: Poly.ZERO }, ctx);
  return m[1] === 'S' ? t.sin : t.cos;
}

function answerPoly(e: ExprNode, ctx: AnswerContext): Poly {
  switch (e.k) {
    case 'num':
      return toPoly(e, 'exact');
    case 'sym': {
      const name = e.name;
      if (name === 'pi') return Poly.variable(piVar());
      if (name === 'deg') return Poly.variable(piVar()).scale(Rational.of(1n, 180n));
      const joint = /^(q|qd|qdd)(\d+)$/.exec(name);
      if (joint) {
        const j = Number(joint[2]) - 1;
        const js = ctx.d.joints[j];
        if (!js) throw new CheckError(`${name}: this robot has joints 1 … ${ctx.d.n}`);
        if (joint[1] === 'qd') return js.qd;
        if (joint[1] === 'qdd') return js.qdd;
        if (js.type === 'P') return js.q!;
        throw new CheckError(
          `${name} outside sin and cos: joint ${j + 1} is revolute, and its equations are polynomials in sin(${name}) and cos(${name})`,
        );
      }
      const sign = name.startsWith(SIGN_PREFIX) ? Number(name.slice(SIGN_PREFIX.length)) : 0;
      if (sign) {
        const js = ctx.d.joints[sign - 1];
        if (!js) throw new CheckError(`sign(qd${sign}): this robot has joints 1 … ${ctx.d.n}`);
        return js.sgn;
      }
      const short = shortTrig(name, ctx);
      if (short) return short;
      if (ctx.symbols.has(name)) return Poly.variable(paramVar(name));
      const known = [...ctx.symbols];
      throw new CheckError(
        `unknown symbol "${name}": the robot's symbols are ${known.length ? known.join(', ') : '(none: every parameter is a number)'}; the joint variables q1…, qd1…, qdd1…; S12, C3 for sin(q1 + q2), cos(q3)`,
      );
    }
    case 'neg':
      return answerPoly(e.a, ctx).neg();
    case 'add':
      return answerPoly(e.a, ctx).add(answerPoly(e.b, ctx));
    case 'sub':
      return answerPoly(e.a, ctx).sub(answerPoly(e.b, ctx));
    case 'mul':
      return answerPoly(e.a, ctx).mul(answerPoly(e.b, ctx));
    case 'div': {
      const den = answerPoly(e.b, ctx).constantValue();
      if (den === undefined)
        throw new CheckError(
          'a division by an expression that is not a number: dynagen compares polynomials in sin q, cos q, q̇, q̈ and the parameters; multiply it out',
        );
      if (den.isZero()) throw new CheckError('a division by zero');
      return answerPoly(e.a, ctx).scale(Rational.ONE.div(den));
    }
    case 'pow': {
      const ex = freeSymbols(e.b).size > 0 ? undefined : answerPoly(e.b, ctx).constantValue();
      if (!(ex instanceof Rational) || !ex.isInteger() || ex.sign() < 0 || ex.n > 12n)
        throw new CheckError('a power must be a whole number from 0 to 12 (sin(q2)^2, l1^2)');
      return answerPoly(e.a, ctx).pow(Number(ex.n));
    }
    case 'call': {
      if (e.fn === 'sqrt') return toPoly(e, 'exact');
      const t = trigOfAngle(angleOf(e.a, ctx), ctx);
      return e.fn === 'sin' ? t.sin : t.cos;
    }
  }
}

/** The answer's text as a canonical polynomial of the derivation's variables. */
export function answerToPoly(d: Derivation, text: string): Poly {
  if (text.length > MAX_ANSWER_LENGTH)
    throw new CheckError(`the answer is longer than ${MAX_ANSWER_LENGTH} characters`);
  // Coulomb friction's sign(qd_i) (as dynagen prints it; sgn too): a symbol of its own here,
  // since robot files have no sign()
  const signs = text.replace(/\b(?:sign|sgn)\s*\(\s*qd(\d+)\s*\)/g, `${SIGN_PREFIX}$1`);
  if (/\b(?:sign|sgn)\s*\(/.test(signs))
    throw new CheckError('sign() takes one joint rate only, as sign(qd1) (Coulomb friction)');
  let node: ExprNode;
  try {
    node = parseExpression(signs, {
      maxLength: MAX_ANSWER_LENGTH,
      maxDepth: 5000,
      jointVariables: true,
    });
  } catch (e) {
    if (e instanceof ExpressionError) throw new CheckError(e.message);
    throw e;
  }
  // bounded as the derivation is: an answer whose expansion would pass the budget (a sum of
  // 16 terms to the 12th) is refused within a second, not expanded for minutes and gigabytes
  try {
    return withTermBudget(ANSWER_TERMS, () => {
      budgetStage('your answer');
      return answerPoly(node, { d, symbols: new Set(d.robot.model.symbols) });
    });
  } catch (e) {
    if (e instanceof TermBudgetExceeded)
      throw new CheckError(
        `your answer expands to more than ${ANSWER_TERMS.toLocaleString('en')} terms, more than any entry of this robot can have: multiply out less of it (a sum to a high power)`,
      );
    if (e instanceof RangeError && /^exponent of /.test(e.message))
      throw new CheckError(
        `your answer has a power the canonical form cannot hold (${e.message}): sin and cos of multiples of an angle up to 15 (sin(15*q1)) are read`,
      );
    throw e;
  }
}

/** What the check says about one entry. */
export interface CheckResult {
  readonly entry: string;
  readonly equal: boolean;
  /** yours − dynagen's, simplified (absent when equal) */
  readonly difference?: Printed;
  /** in words, one line each: what is missing, extra, of the wrong sign or factor */
  readonly findings: readonly string[];
  /** dynagen's entry, when the answer is not equal */
  readonly expected?: Printed;
}

/** The sines and cosines of constant angles (not multiples of π/2) a polynomial holds. */
function constantAngles(p: Poly): string[] {
  const names = new Set<string>();
  for (const v of p.variables()) {
    const info = varInfo(v);
    if ((info.kind === 'sin' || info.kind === 'cos') && info.joint === undefined)
      names.add(info.name);
  }
  return [...names].sort();
}

/** Splits a polynomial by the q̈_k, q̇_j q̇_k (and sgn q̇) factors its terms carry. */
function byRates(p: Poly): Map<string, Poly> {
  const groups = new Map<string, Map<string, Coef>>();
  for (const [m, c] of p.terms) {
    let key = '';
    let rest = '';
    for (let k = 0; k < m.length; k++) {
      const { index } = factorAt(m, k);
      const kind = varInfo(index).kind;
      if (kind === 'qd' || kind === 'qdd' || kind === 'sgn') key += m[k];
      else rest += m[k];
    }
    let g = groups.get(key);
    if (!g) groups.set(key, (g = new Map()));
    g.set(rest, c);
  }
  return new Map([...groups].map(([k, g]) => [k, Poly.fromCanonicalTerms(g)]));
}

/** The factor a rate key stands for, in words: "the qdd2 term", "the qd1*qd2 term". */
function rateWords(key: string, style: ReturnType<typeof nameStyleFor>): string {
  if (key === '') return 'the gravity term (no q̇ or q̈)';
  return `the ${printPoly(Poly.fromCanonicalTerms(new Map([[key, Rational.ONE]])), style).text} term`;
}

/** One group of terms compared: missing, extra, sign, factor or a different coefficient. */
function compareGroup(
  mine: Poly,
  theirs: Poly,
  what: string,
  style: ReturnType<typeof nameStyleFor>,
): string[] {
  const pr = (p: Poly) => printPoly(p, style).text;
  if (mine.equals(theirs)) return [];
  if (mine.isZero()) return [`misses ${what}: ${pr(theirs)}`];
  if (theirs.isZero()) return [`has ${what} extra: ${pr(mine)} (dynagen's has none)`];
  // a constant factor: mine = k · theirs
  const [m0, c0] = theirs.terms.entries().next().value as [string, Coef];
  const c1 = mine.terms.get(m0);
  if (c1 !== undefined && c0 instanceof Rational && c1 instanceof Rational) {
    const k = c1.div(c0);
    if (mine.equals(theirs.scale(k)))
      return [
        k.equals(Rational.of(-1n, 1n))
          ? `has the sign of ${what} flipped`
          : `has ${what} ${k.toString()} times dynagen's (${pr(theirs)})`,
      ];
  }
  // term by term: missing from the answer, only in it, of the other sign, a multiple
  const missing = new Map<string, Coef>();
  const extra = new Map<string, Coef>();
  const flipped = new Map<string, Coef>();
  const other = new Map<string, Coef>();
  for (const [m, c] of theirs.terms) if (!mine.terms.has(m)) missing.set(m, c);
  for (const [m, c] of mine.terms) {
    const t = theirs.terms.get(m);
    if (t === undefined) extra.set(m, c);
    else if (t.add(c).isZero()) flipped.set(m, t);
    else if (!t.sub(c).isZero()) other.set(m, c.sub(t));
  }
  const poly = (terms: Map<string, Coef>) => pr(Poly.fromCanonicalTerms(terms));
  const out: string[] = [];
  if (missing.size) out.push(`misses in ${what}: ${poly(missing)}`);
  if (extra.size) out.push(`has in ${what} what dynagen's has not: ${poly(extra)}`);
  if (flipped.size) out.push(`has in ${what} the sign of ${poly(flipped)} flipped`);
  if (other.size)
    out.push(`has in ${what} a different coefficient: yours − dynagen's = ${poly(other)}`);
  return out;
}

/**
 * How close an answer in the Equations panel's own decimals counts as equal, for a robot with
 * measured numbers: the panel prints each coefficient to 12 significant digits (factored, so
 * expanding multiplies a few of them), and the check's closed form keeps them exact. Within
 * Σ|yours − dynagen's| ≤ PRINTED_PRECISION · Σ|dynagen's| over the coefficients, the answer is
 * the printed entry; a robot of exact numbers (integers, fractions, symbols) is compared exactly.
 */
export const PRINTED_PRECISION = 1e-9;

/** Whether the robot has a measured number (a decimal such as 0.4318 or 1e-3) in its file. */
function hasMeasuredNumbers(x: unknown, depth = 0): boolean {
  if (depth > 12 || typeof x !== 'object' || x === null) return false;
  const o = x as Record<string, unknown>;
  if (o.k === 'num' && typeof o.text === 'string') return /[.eE]/.test(o.text);
  return Object.values(o).some((v) => hasMeasuredNumbers(v, depth + 1));
}
const measuredRobots = new WeakMap<object, boolean>();

/**
 * p with the sines and cosines of its constant angles (a 60° twist kept exact as
 * cos(1.0471975512)), π and numeric atoms (sqrt(2)) replaced by their doubles, as the Equations
 * panel prints them; a constant of a symbol stays a variable.
 */
function withNumericConstants(p: Poly): Poly {
  const values = new Map<number, number | undefined>();
  const valueOf = (index: number): number | undefined => {
    if (values.has(index)) return values.get(index);
    const v = varInfo(index);
    const arg = v.arg as Poly | undefined;
    const x =
      v.kind === 'pi'
        ? Math.PI
        : arg === undefined || arg.variables().size > 0 || v.joint !== undefined
          ? undefined
          : v.kind === 'sin'
            ? Math.sin(arg.evaluate([]))
            : v.kind === 'cos'
              ? Math.cos(arg.evaluate([]))
              : v.kind === 'atom'
                ? v.atomFn === 'sqrt'
                  ? Math.sqrt(arg.evaluate([]))
                  : 1 / arg.evaluate([])
                : undefined;
    values.set(index, x);
    return x;
  };
  const terms: [string, Coef][] = [];
  p.terms.forEach((c, m) => {
    let k = c.toNumber();
    let rest = '';
    for (let j = 0; j < m.length; j++) {
      const f = factorAt(m, j);
      const x = valueOf(f.index);
      if (x === undefined) rest += m[j]!;
      else k *= x ** f.exponent;
    }
    terms.push([rest, Real.of(k)]);
  });
  return Poly.fromTerms(terms);
}

/** Σ |c| over the coefficients of p (a measure of its size for PRINTED_PRECISION). */
function coefficientSum(p: Poly): number {
  let s = 0;
  p.terms.forEach((c) => (s += Math.abs(c.toNumber())));
  return s;
}

/** The check of one answer against one entry (a number entry, or one matrix element). */
function checkPoly(
  d: Derivation,
  label: string,
  expected: Poly,
  answer: Poly,
  shown: Printed = printPoly(expected, nameStyleFor(d)),
): CheckResult {
  const style = nameStyleFor(d);
  const diff = answer.sub(expected);
  if (diff.isZero()) return { entry: label, equal: true, findings: [] };
  // the panel's decimal form of a measured robot's entry: equal to its printed precision
  const model = d.robot.model;
  let measured = measuredRobots.get(model);
  if (measured === undefined) measuredRobots.set(model, (measured = hasMeasuredNumbers(model)));
  if (measured) {
    // the constant angles' sines and cosines as the panel prints them, as doubles
    const theirs = withNumericConstants(expected);
    const gap = coefficientSum(withNumericConstants(answer).sub(theirs));
    const size = coefficientSum(theirs);
    if (gap <= PRINTED_PRECISION * size)
      return {
        entry: label,
        equal: true,
        findings: [
          `equal to the 12 digits the Equations panel prints (the coefficients differ by ${(gap / size).toExponential(1)} of the entry's)`,
        ],
      };
  }
  const mine = byRates(answer);
  const theirs = byRates(expected);
  const keys = [...new Set([...theirs.keys(), ...mine.keys()])].sort(
    (a, b) => b.length - a.length || (a < b ? -1 : 1),
  );
  const grouped = keys.length > 1 || (keys.length === 1 && keys[0] !== '');
  const findings = grouped
    ? keys.flatMap((k) =>
        compareGroup(
          mine.get(k) ?? Poly.ZERO,
          theirs.get(k) ?? Poly.ZERO,
          rateWords(k, style),
          style,
        ),
      )
    : compareGroup(answer, expected, 'the terms', style);
  const exactAngles = constantAngles(expected);
  return {
    entry: label,
    equal: false,
    difference: printPoly(diff, style),
    findings: [
      ...findings.map((f) => `your ${label} ${f}`),
      // a 60° twist is kept as cos(1.0471975512), not 0.5: a decimal answer cannot match it
      ...(exactAngles.length
        ? [
            `note: the check keeps this robot's constant angles exact, as ${exactAngles.join(', ')}: write them so, not as their decimal values`,
          ]
        : []),
    ],
    expected: shown,
  };
}

/** Splits "[[a, b], [c, d]]" (or "[a, b, c, d]") at its top-level commas. */
function matrixCells(text: string): string[][] | undefined {
  const t = text.trim();
  if (!t.startsWith('[')) return undefined;
  const parse = (s: string): (string | string[])[] => {
    const inner = s.trim().slice(1, -1);
    const parts: string[] = [];
    let depth = 0;
    let start = 0;
    for (let k = 0; k < inner.length; k++) {
      const ch = inner[k];
      if (ch === '[' || ch === '(') depth++;
      else if (ch === ']' || ch === ')') depth--;
      else if (ch === ',' && depth === 0) {
        parts.push(inner.slice(start, k));
        start = k + 1;
      }
    }
    parts.push(inner.slice(start));
    return parts.map((p) => (p.trim().startsWith('[') ? (parse(p) as string[]) : p.trim()));
  };
  if (!t.endsWith(']')) throw new CheckError('a matrix answer ends with "]"');
  const rows = parse(t);
  if (rows.every((r) => Array.isArray(r))) return rows as string[][];
  throw new CheckError('a matrix answer is a list of rows: [[a, b, c, d], [e, f, g, h], …]');
}

/**
 * Checks `answer` against `entry` of `d` (derived exactly, in joint coordinates). A matrix
 * entry takes a matrix answer (its four rows, or its top three: the last is 0 0 0 1) or one
 * element (U21[1,4]). Throws CheckError for input it cannot read.
 */
export function checkAnswer(
  d: Derivation,
  entry: string,
  answer: string,
  options: { readonly frame?: string } = {},
): CheckResult {
  if (d.coupled) refuseCoupled(d.robot.model, 'the answer checker');
  const e = parseEntryName(entry, d.n);
  const steps = new LagrangeEulerSteps(d, 400_000);
  const expected = entryValue(d, steps, e, options.frame);
  if (expected instanceof Poly) {
    if (answer.trim().startsWith('['))
      throw new CheckError(`${e.label} is one expression, not a matrix`);
    // a torque as the Equations panel shows it: by q̈, q̇q̇ and gravity (2.5)
    const shown = e.kind === 'tau' ? printEquation(d, e.indices[0]!) : undefined;
    return checkPoly(d, e.label, expected, answerToPoly(d, answer), shown);
  }
  const cells = matrixCells(answer);
  if (!cells && expected.every((row) => row.every((x) => x.isZero()))) {
    // U_ij = 0 for j > i: "0" is the answer
    const zero = answerToPoly(d, answer).isZero();
    return zero
      ? { entry: e.label, equal: true, findings: [] }
      : {
          entry: e.label,
          equal: false,
          findings: [`your ${e.label} is not zero; dynagen's is the zero matrix`],
          difference: printPoly(answerToPoly(d, answer), nameStyleFor(d)),
        };
  }
  const [rows, cols] = [expected.length, expected[0]!.length];
  const jacobian = e.kind === 'JF';
  const shape = jacobian ? `6×${cols} matrix (rows vx vy vz wx wy wz)` : '4×4 matrix';
  if (!cells)
    throw new CheckError(
      `${e.label} is a ${shape}: answer [[…], …], or one element as ${e.label}[1,${jacobian ? 1 : 4}]`,
    );
  // the top 3 rows: a transform's R and p, a Jacobian's linear part (the position Jacobian)
  if (!(cells.length === rows || cells.length === 3) || cells.some((r) => r.length !== cols))
    throw new CheckError(
      `${e.label} is a ${shape}: give ${rows} rows (or the top 3) of ${cols} entries`,
    );
  const results = cells.flatMap((row, r) =>
    row.map((cell, c) =>
      checkPoly(d, `${e.label}[${r + 1},${c + 1}]`, expected[r]![c]!, answerToPoly(d, cell)),
    ),
  );
  const wrong = results.filter((x) => !x.equal);
  if (wrong.length === 0) return { entry: e.label, equal: true, findings: [] };
  return {
    entry: e.label,
    equal: false,
    findings: wrong.flatMap((w) =>
      w.findings.length ? w.findings : [`your ${w.entry} differs by ${w.difference!.text}`],
    ),
    difference: {
      text: wrong.map((w) => `${w.entry}: ${w.difference!.text}`).join('; '),
      latex: wrong
        .map((w) => `${w.entry.replace(/\[.*/, '')}: ${w.difference!.latex}`)
        .join(';\\; '),
    },
  };
}
