/**
 * Display-only compaction of angle sums (OpenSYMORO's CS12_simp; the textbook's C23):
 *   k·M·C_A·C_B − k·M·S_A·S_B → k·M·C_{A+B},   k·M·S_A·C_B + k·M·C_A·S_B → k·M·S_{A+B},
 * for angles A = q_i + … + q_j and B = q_{j+1} + … + q_k of consecutive joints, repeated
 * until nothing pairs (bounded). Works in the plain polynomial ring over the canonical form;
 * `expandAngleSums` undoes it exactly (tests check the round trip).
 */
import { Rational, type Coef } from './rational';
import {
  divides,
  exponentOf,
  monomialOf,
  multiplyMonomials,
  swapFactors,
  type Monomial,
} from './monomial';
import { Poly, type Terms } from './poly';
import {
  angleSumPair,
  findAbsolutePair,
  findVar,
  madeChainAngles,
  MAX_VARIABLES,
  trigPair,
  varInfo,
} from './variables';

interface Angle {
  readonly joints: readonly number[];
  readonly sin: number;
  readonly cos: number;
}

const MAX_ROUNDS = 8;

/**
 * Angles by their joints (first joint, then length): the order rewrites are tried in,
 * so that the result does not depend on the variables' indices (the process's history).
 */
function byJoints(a: { joints: readonly number[] }, b: { joints: readonly number[] }): number {
  return a.joints[0]! - b.joints[0]! || a.joints.length - b.joints.length;
}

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

/**
 * The joints of a chain's absolute angle (variables.ts absoluteAnglePair), or [j] for a
 * plain joint angle q_j (no offset), which may begin a chain; else undefined.
 */
function absoluteJoints(index: number): readonly number[] | undefined {
  const v = varInfo(index);
  if (v.kind !== 'sin' && v.kind !== 'cos') return undefined;
  if (v.absolute) return v.absolute;
  if (v.joint !== undefined && v.arg === undefined && !v.angleSum && !/\+/.test(v.name))
    return [v.joint];
  return undefined;
}

const relativePairs = new Map<number, { sin: number; cos: number }>();

/** The display pair of the relative angle q_f + … + q_k (a joint's own pair when f = k). */
function relativePair(joints: readonly number[]): { sin: number; cos: number } {
  // joints are consecutive: q_f … q_k is keyed by (f, k); variables never change once made
  const key = joints[0]! * MAX_VARIABLES + joints[joints.length - 1]!;
  let pair = relativePairs.get(key);
  if (!pair) relativePairs.set(key, (pair = makeRelativePair(joints)));
  return pair;
}

function makeRelativePair(joints: readonly number[]): { sin: number; cos: number } {
  if (joints.length === 1) {
    const p = trigPair(`q${joints[0]}`, { joint: joints[0]! });
    return { sin: p.sin.index, cos: p.cos.index };
  }
  const p = angleSumPair(joints);
  return { sin: p.sin.index, cos: p.cos.index };
}

interface Absolute {
  readonly joints: readonly number[];
  readonly sin: number;
  readonly cos: number;
}

/** absoluteJoints' angle by variable index, one object for its sine and cosine (null: none). */
const absolutes: (Absolute | null | undefined)[] = [];

function absoluteOf(index: number): Absolute | undefined {
  let a = absolutes[index];
  if (a === undefined) {
    a = null;
    const joints = absoluteJoints(index);
    const v = varInfo(index);
    if (joints && v.partner !== undefined) {
      const [sin, cos] = v.kind === 'sin' ? [index, v.partner] : [v.partner, index];
      a = { joints, sin, cos };
      absolutes[v.partner] = a;
    }
    absolutes[index] = a;
  }
  return a ?? undefined;
}

/** B extends A: the same chain, A's joints a proper prefix of B's */
function extendsAngle(b: Absolute, a: Absolute): boolean {
  return (
    b.joints.length > a.joints.length &&
    b.joints[0] === a.joints[0] &&
    b.joints[a.joints.length - 1] === a.joints[a.joints.length - 1]
  );
}

/** The distinct absolute angles among m's factors. */
function absoluteFactors(m: Monomial): Absolute[] {
  const factors: Absolute[] = [];
  for (let k = 0; k < m.length; k++) {
    const a = absoluteOf(m.charCodeAt(k) >> 4);
    if (a && !factors.includes(a)) factors.push(a);
  }
  return factors;
}

const IS_ABSOLUTE_COS = 1;
const IS_CHAIN_ANGLE = 2;
const FLAGS_KNOWN = 128;
/** By variable index: what holdsDifference needs of it, once known (FLAGS_KNOWN set). */
const differenceFlagsByVar = new Uint8Array(MAX_VARIABLES);

function differenceFlags(index: number): number {
  let f = differenceFlagsByVar[index]!;
  if (f === 0) {
    const a = absoluteOf(index);
    f = FLAGS_KNOWN;
    if (a?.cos === index) f |= IS_ABSOLUTE_COS;
    if (a && a.joints.length >= 2) f |= IS_CHAIN_ANGLE;
    differenceFlagsByVar[index] = f;
  }
  return f;
}

/**
 * Whether m holds C_A and an angle B extending A: what compactDifferences rewrites from
 * (a term without one is passed over). Looks at m's factors in place, building nothing.
 */
function holdsDifference(m: Monomial): boolean {
  // first by flags: it needs some C_A, and some angle of two joints or more
  let flags = 0;
  for (let k = 0; k < m.length; k++) flags |= differenceFlags(m.charCodeAt(k) >> 4);
  if ((flags & (IS_ABSOLUTE_COS | IS_CHAIN_ANGLE)) !== (IS_ABSOLUTE_COS | IS_CHAIN_ANGLE))
    return false;
  for (let k = 0; k < m.length; k++) {
    const x = m.charCodeAt(k) >> 4;
    const a = absoluteOf(x);
    if (!a || a.cos !== x) continue;
    for (let l = 0; l < m.length; l++) {
      const b = absoluteOf(m.charCodeAt(l) >> 4);
      if (b && extendsAngle(b, a)) return true;
    }
  }
  return false;
}

/** The monomials of both rewrites of the pair (A, B), by a.sin and b.sin: made once. */
const differencePatterns = new Map<
  number,
  readonly [Monomial, Monomial, number, Monomial, Monomial, number]
>();

function patternsOf(a: Absolute, b: Absolute) {
  const key = a.sin * MAX_VARIABLES + b.sin;
  let found = differencePatterns.get(key);
  if (!found) {
    const d = relativePair(b.joints.slice(a.joints.length));
    found = [
      mono(a.cos, b.cos),
      mono(a.sin, b.sin),
      d.cos,
      mono(a.cos, b.sin),
      mono(a.sin, b.cos),
      d.sin,
    ];
    differencePatterns.set(key, found);
  }
  return found;
}

/**
 * Differences of a chain's absolute angles back to relative ones, for display (the
 * canonical form of a chain of parallel axes is in φ_k = q_a + … + q_k, robot-polys.ts):
 *   c·M·C_A·C_B + c·M·S_A·S_B → c·M·C_D,   c·M·S_B·C_A − c·M·C_B·S_A → c·M·S_D,
 * for A = q_a + … + q_j, B = q_a + … + q_k (j < k) and D = q_{j+1} + … + q_k: so the planar
 * arm's D_11 shows cos q_2, as in the textbooks, not C_1 C_12 + S_1 S_12.
 */
export function compactDifferences(p: Poly): Poly {
  // B extends A needs B to be some chain's absolute angle of two joints or more, and a
  // term holding C_A and such a B
  if (!madeChainAngles()) return p;
  let pairs = false;
  p.terms.forEach((_, m) => {
    pairs ||= holdsDifference(m);
  });
  if (!pairs) return p;
  const terms: Terms = new Map(p.terms);
  // each term is looked at for its own pairs of absolute factors (there are few), and a
  // term made by a rewrite is looked at again: it may hold another pair
  const queue = [...terms.keys()];
  while (queue.length > 0) {
    const m = queue.pop()!;
    const c = terms.get(m);
    if (c === undefined || !holdsDifference(m)) continue;
    const factors = absoluteFactors(m);
    factors.sort(byJoints); // an order of the angles, not of their variables' indices
    rewrite: for (const a of factors) {
      if (exponentOf(m, a.cos) === 0) continue;
      for (const b of factors) {
        if (!extendsAngle(b, a)) continue;
        const [cc, ss, dcos, cs, sc, dsin] = patternsOf(a, b);
        const made =
          // C_A C_B + S_A S_B → C_D
          combine(terms, m, c, cc, ss, 1, dcos) ??
          // S_B C_A − C_B S_A → S_D
          combine(terms, m, c, cs, sc, -1, dsin);
        if (made !== undefined) {
          queue.push(made);
          break rewrite;
        }
      }
    }
  }
  return Poly.fromCanonicalTerms(terms);
}

/**
 * An order-free hash of a monomial, a sum over its factors: a factor's exponent changing
 * from e to e' changes it by factorHash(v, e') − factorHash(v, e), so the hash of a
 * rewrite's partner comes from m's exponents without building the partner.
 */
function factorHash(v: number, e: number): number {
  if (e === 0) return 0;
  const x = Math.imul((v << 4) | e, 0x9e3779b1);
  return x ^ (x >>> 15);
}

function monomialHash(m: Monomial): number {
  let h = 0;
  for (let k = 0; k < m.length; k++) {
    const x = m.charCodeAt(k);
    h = (h + factorHash(x >> 4, x & 15)) | 0;
  }
  return h;
}

/** monomialHash(m / x · y) for monomials x, y of distinct variables with x dividing m. */
function swappedHash(h: number, m: Monomial, x: Monomial, y: Monomial): number {
  for (let k = 0; k < x.length; k++) {
    const v = x.charCodeAt(k) >> 4;
    const e = exponentOf(m, v);
    h = (h - factorHash(v, e) + factorHash(v, e - (x.charCodeAt(k) & 15))) | 0;
  }
  for (let k = 0; k < y.length; k++) {
    const v = y.charCodeAt(k) >> 4;
    const e = exponentOf(m, v);
    h = (h - factorHash(v, e) + factorHash(v, e + (y.charCodeAt(k) & 15))) | 0;
  }
  return h;
}

/**
 * Whether two of the terms could be a rewrite's pair (c·M·C_A·C_B with −c·M·S_A·S_B, or
 * c·M·S_A·C_B with c·M·C_A·S_B): such a pair has the same coefficient up to sign and, angle
 * by angle, the same total exponent of its sine and cosine. pairKey is a hash of exactly
 * those, so a pair has one key twice; when every key differs, no rewrite can happen and a
 * round would change nothing (an arm without parallel axes: every round of every entry).
 */
function mayHoldPair(terms: Terms): boolean {
  const keys = new Set<number>();
  let found = false;
  terms.forEach((c, m) => {
    if (found) return;
    const k = pairKey(m, c);
    if (keys.has(k)) found = true;
    else keys.add(k);
  });
  return found;
}

/** Σ over m's factors of weight(x) · exponent, x the angle of a sine or cosine (else the
 * variable), plus a hash of |c| when exact (a measured c matches within rounding). */
function pairKey(m: Monomial, c: Coef): number {
  let h =
    c instanceof Rational
      ? Math.imul(magnitudeHash(c.n < 0n ? -c.n : c.n), 31) + magnitudeHash(c.d)
      : 0x5bd1e995;
  for (let k = 0; k < m.length; k++) {
    const x = m.charCodeAt(k);
    const v = x >> 4;
    const id = angleOf(v)?.sin ?? v;
    h = (h + Math.imul(weight(id), x & 15)) | 0;
  }
  return h;
}

function weight(id: number): number {
  const x = Math.imul(id + 1, 0x9e3779b1);
  return (x ^ (x >>> 16)) | 1;
}

function magnitudeHash(n: bigint): number {
  // small integers (nearly every coefficient) exactly, others by their low 32 bits and size
  return n < 0x7fffffffn ? Number(n) : Number(BigInt.asIntN(32, n)) ^ n.toString(16).length;
}

export function compactAngleSums(p: Poly): Poly {
  const q = compactDifferences(p);
  // nothing to pair (every entry of an arm without parallel axes): q as it is, uncopied
  if (!mayHoldPair(q.terms)) return q;
  let terms: Terms = new Map(q.terms);
  for (let round = 0; round < MAX_ROUNDS; round++) {
    if (round > 0 && !mayHoldPair(terms)) break;
    // the angles present, by their sine's index (one entry for S_A and C_A)
    const angles = new Map<number, Angle>();
    for (const m of terms.keys()) {
      for (let k = 0; k < m.length; k++) {
        const a = angleOf(m.charCodeAt(k) >> 4);
        if (a && !angles.has(a.sin)) angles.set(a.sin, a);
      }
    }
    const list = [...angles.values()].sort(byJoints);
    // adjacent pairs: A ends where B begins
    const pairs: [Angle, Angle][] = [];
    for (const a of list)
      for (const b of list)
        if (b.joints[0] === a.joints[a.joints.length - 1]! + 1) pairs.push([a, b]);
    let changed = false;
    // both patterns hold C_B: the terms by the angle cosines they hold, kept up to date;
    // each rewrite needs a partner term holding S_A S_B or C_A S_B, both with S_B: the
    // terms by the sines they hold now (a rewrite keeps the rest of its term, so it makes
    // no partner the terms did not already hold)
    const byCos = new Map<number, Set<Monomial>>();
    const bySin = new Map<number, Set<Monomial>>();
    for (const [, b] of pairs) {
      byCos.set(b.cos, new Set());
      bySin.set(b.sin, new Set());
    }
    const index = (m: Monomial, by: Map<number, Set<Monomial>>) => {
      for (let k = 0; k < m.length; k++) by.get(m.charCodeAt(k) >> 4)?.add(m);
    };
    // the hashes of every monomial the terms have held this round: a rewrite's partner
    // whose hash is not here is not a term (most candidates of an arm without parallel
    // axes stop here, without building the partner)
    const hashes = new Set<number>();
    for (const m of terms.keys()) {
      index(m, byCos);
      index(m, bySin);
      hashes.add(monomialHash(m));
    }
    for (const [a, b] of pairs) {
      const candidates = byCos.get(b.cos)!;
      if (candidates.size === 0) continue;
      const ss = mono(a.sin, b.sin);
      const cs = mono(a.cos, b.sin);
      let partners = false;
      for (const m of bySin.get(b.sin)!) if ((partners = divides(ss, m) || divides(cs, m))) break;
      if (!partners) continue;
      const sum = sumPair(a, b);
      const cc = mono(a.cos, b.cos);
      const sc = mono(a.sin, b.cos);
      for (const m of [...candidates]) {
        const c = terms.get(m);
        if (c === undefined) {
          candidates.delete(m);
          continue;
        }
        const h = monomialHash(m);
        const made =
          // C_A C_B · rest  with  −S_A S_B · rest
          (divides(cc, m) && hashes.has(swappedHash(h, m, cc, ss))
            ? combine(terms, m, c, cc, ss, -1, sum.cos)
            : undefined) ??
          // S_A C_B · rest  with  C_A S_B · rest
          (divides(sc, m) && hashes.has(swappedHash(h, m, sc, cs))
            ? combine(terms, m, c, sc, cs, 1, sum.sin)
            : undefined);
        if (made !== undefined) {
          index(made, byCos);
          hashes.add(monomialHash(made));
          changed = true;
        }
      }
    }
    if (!changed) break;
    terms = new Map(terms);
  }
  return Poly.fromCanonicalTerms(terms);
}

/**
 * The rewrite both compactions make: the term c·x·rest with its partner ±c·y·rest becomes
 * c·z·rest. Returns the monomial made, or undefined when m is not such a pair's first term.
 */
function combine(
  terms: Terms,
  m: Monomial,
  c: Coef,
  x: Monomial,
  y: Monomial,
  sign: 1 | -1,
  z: number,
): Monomial | undefined {
  if (!divides(x, m)) return undefined;
  const partner = swapFactors(m, x, y);
  const pc = terms.get(partner);
  if (!pc || partner === m || !pc.equals(sign > 0 ? c : c.neg())) return undefined;
  terms.delete(m);
  terms.delete(partner);
  const made = swapFactors(m, x, monomialOf(z));
  add(terms, made, c);
  return made;
}

function add(terms: Terms, m: Monomial, c: Coef): void {
  const s = (terms.get(m) ?? Rational.ZERO).add(c);
  if (s.isZero()) terms.delete(m);
  else terms.set(m, s);
}

/**
 * Rewrites every angle-sum variable back into its joints' sines and cosines (canonical).
 * With `canonical` (the variables of the canonical form it came from), a relative angle
 * of a chain of parallel axes whose own variables are not canonical goes back to the
 * chain's absolute angles: cos D = C_A C_B + S_A S_B, sin D = S_B C_A − C_B S_A.
 */
export function expandAngleSums(p: Poly, canonical?: ReadonlySet<number>): Poly {
  let out = Poly.fromTerms(p.terms);
  const done = new Set<number>();
  for (;;) {
    const index = [...out.variables()].find((i) => {
      if (done.has(i)) return false;
      const v = varInfo(i);
      return (
        v.angleSum !== undefined ||
        (canonical !== undefined && !canonical.has(i) && absoluteJoints(i)?.length === 1)
      );
    });
    if (index === undefined) return out;
    const v = varInfo(index);
    const joints = v.angleSum ?? [v.joint!];
    const difference = canonical && chainDifference(joints, canonical);
    if (difference) {
      out = out.substitute(index, v.kind === 'cos' ? difference.cos : difference.sin);
      continue;
    }
    if (!v.angleSum) {
      done.add(index);
      continue;
    }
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

/** cos and sin of q_f + … + q_k as C_A C_B + S_A S_B, S_B C_A − C_B S_A over canonical φ's. */
function chainDifference(
  joints: readonly number[],
  canonical: ReadonlySet<number>,
): { cos: Poly; sin: Poly } | undefined {
  const f = joints[0]!;
  const k = joints[joints.length - 1]!;
  const pair = (js: number[]) => {
    const found = findAbsolutePair(js);
    return found && canonical.has(found.sin.index) && canonical.has(found.cos.index)
      ? { s: Poly.variable(found.sin), c: Poly.variable(found.cos) }
      : undefined;
  };
  const range = (from: number, to: number) =>
    Array.from({ length: to - from + 1 }, (_, i) => from + i);
  for (let a = f - 1; a >= 1; a--) {
    const A = pair(range(a, f - 1));
    const B = pair(range(a, k));
    if (A && B) return { cos: A.c.mul(B.c).add(A.s.mul(B.s)), sin: B.s.mul(A.c).sub(B.c.mul(A.s)) };
  }
  return undefined;
}
