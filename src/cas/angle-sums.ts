/**
 * Display-only compaction of angle sums (OpenSYMORO's CS12_simp; the textbook's C23):
 *   k·M·C_A·C_B − k·M·S_A·S_B → k·M·C_{A+B},   k·M·S_A·C_B + k·M·C_A·S_B → k·M·S_{A+B},
 * for angles A = q_i + … + q_j and B = q_{j+1} + … + q_k of consecutive joints, repeated
 * until nothing pairs (bounded). Works in the plain polynomial ring over the canonical form;
 * `expandAngleSums` undoes it exactly (tests check the round trip).
 */
import { Rational, type Coef } from './rational';
import { divides, monomialOf, multiplyMonomials, quotient, type Monomial } from './monomial';
import { Poly, type Terms } from './poly';
import { angleSumPair, findVar, varInfo } from './variables';

interface Angle {
  readonly joints: readonly number[];
  readonly sin: number;
  readonly cos: number;
}

const MAX_ROUNDS = 8;

/** angleOf by variable index (null: not an angle); variables never change once made. */
const angles: (Angle | null | undefined)[] = [];

function angleOf(index: number): Angle | undefined {
  let a = angles[index];
  if (a === undefined) angles[index] = a = angleOfVar(index) ?? null;
  return a ?? undefined;
}

function angleOfVar(index: number): Angle | undefined {
  const v = varInfo(index);
  if (v.kind !== 'sin' && v.kind !== 'cos') return undefined;
  let joints: readonly number[] | undefined;
  if (v.angleSum) joints = v.angleSum;
  else if (v.joint !== undefined && v.arg === undefined && !/\+/.test(v.name)) joints = [v.joint];
  if (!joints) return undefined;
  const other = v.partner!;
  return v.kind === 'sin' ? { joints, sin: index, cos: other } : { joints, sin: other, cos: index };
}

function sumPair(a: Angle, b: Angle): Angle {
  const joints = [...a.joints, ...b.joints];
  const p = angleSumPair(joints);
  return { joints, sin: p.sin.index, cos: p.cos.index };
}

const mono = (...ix: number[]) =>
  ix.reduce<Monomial>((m, i) => multiplyMonomials(m, monomialOf(i)), '');

export function compactAngleSums(p: Poly): Poly {
  let terms: Terms = new Map(p.terms);
  for (let round = 0; round < MAX_ROUNDS; round++) {
    const angles = new Map<string, Angle>();
    for (const m of terms.keys()) {
      for (let k = 0; k < m.length; k++) {
        const a = angleOf(m.charCodeAt(k) >> 4);
        if (a) angles.set(a.joints.join(','), a);
      }
    }
    const list = [...angles.values()];
    // adjacent pairs: A ends where B begins
    const pairs: [Angle, Angle][] = [];
    for (const a of list)
      for (const b of list)
        if (b.joints[0] === a.joints[a.joints.length - 1]! + 1) pairs.push([a, b]);
    let changed = false;
    for (const [a, b] of pairs) {
      const sum = sumPair(a, b);
      const cc = mono(a.cos, b.cos);
      const ss = mono(a.sin, b.sin);
      const sc = mono(a.sin, b.cos);
      const cs = mono(a.cos, b.sin);
      for (const [m, c] of [...terms]) {
        if (!terms.has(m)) continue;
        // C_A C_B · rest  with  −S_A S_B · rest
        if (divides(cc, m)) {
          const rest = quotient(m, cc);
          const partner = multiplyMonomials(rest, ss);
          const pc = terms.get(partner);
          if (pc && pc.equals(c.neg()) && partner !== m) {
            terms.delete(m);
            terms.delete(partner);
            add(terms, multiplyMonomials(rest, monomialOf(sum.cos)), c);
            changed = true;
            continue;
          }
        }
        // S_A C_B · rest  with  C_A S_B · rest
        if (divides(sc, m)) {
          const rest = quotient(m, sc);
          const partner = multiplyMonomials(rest, cs);
          const pc = terms.get(partner);
          if (pc && pc.equals(c) && partner !== m) {
            terms.delete(m);
            terms.delete(partner);
            add(terms, multiplyMonomials(rest, monomialOf(sum.sin)), c);
            changed = true;
          }
        }
      }
    }
    if (!changed) break;
    terms = new Map(terms);
  }
  return Poly.fromCanonicalTerms(terms);
}

function add(terms: Terms, m: Monomial, c: Coef): void {
  const s = (terms.get(m) ?? Rational.ZERO).add(c);
  if (s.isZero()) terms.delete(m);
  else terms.set(m, s);
}

/** Rewrites every angle-sum variable back into its joints' sines and cosines (canonical). */
export function expandAngleSums(p: Poly): Poly {
  let out = Poly.fromTerms(p.terms);
  for (;;) {
    const index = [...out.variables()].find((i) => varInfo(i).angleSum);
    if (index === undefined) return out;
    const v = varInfo(index);
    const joints = v.angleSum!;
    let c = Poly.ONE;
    let s = Poly.ZERO;
    for (const j of joints) {
      const cj = Poly.variable(findVar(`cos(q${j})`)!);
      const sj = Poly.variable(findVar(`sin(q${j})`)!);
      [c, s] = [c.mul(cj).sub(s.mul(sj)), s.mul(cj).add(c.mul(sj))];
    }
    out = out.substitute(index, v.kind === 'cos' ? c : s);
  }
}
