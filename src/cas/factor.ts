/**
 * Factoring for display (the 1988 paper's FCTR): pulls out the numeric content and the
 * common monomial, finds binomial factors such as (Q3 + Z3) by exact division, and
 * collects terms by their kinematic part (sines, cosines, prismatic q) with factored
 * coefficients, keeping whichever form prints shorter. Every rewrite is bounded (term
 * counts, depth), and the result denotes the same polynomial (tests re-expand it).
 *
 * Factoring works in the plain polynomial ring (products are not reduced modulo
 * sin² + cos² − 1), so the factored form equals the canonical one as a function.
 */
import { Rational, gcd, type Coef } from './rational';
import { Real } from './real';
import { add, expanded, monomialExpr, mul, num, type DExpr } from './display';
import {
  divides,
  exponentOf,
  gcdMonomial,
  monomialOf,
  multiplyMonomials,
  quotient,
  type Monomial,
} from './monomial';
import {
  compareLex,
  compareMonomialsForDisplay,
  compareVarsForDisplay,
  byDisplayKey,
  decorate,
  inDisplayOrder,
} from './order';
import { Poly, type Terms } from './poly';
import { shorterTrigForm } from './trig-forms';
import { compactAngleSums } from './angle-sums';
import { MAX_EXPONENT, MAX_VARIABLES, varInfo } from './variables';

/** Polynomials with more terms than this are grouped, but not searched for factors. */
const MAX_TERMS_TO_FACTOR = 200;
const MAX_DEPTH = 6;
/** The memo's level for whole entries (factorForDisplay), apart from factorRec's depths. */
const TOP = -1;

/**
 * c · (the factored form of p / c), with c the numeric content splitContent would pull
 * out of p (sign included). The display's rewrites (angle sums, the cos² mirror, the
 * search) decide by term counts and exact coefficient matches, so they commute with
 * scaling: p and k·p print alike. D, the Christoffel symbols and G repeat one another up
 * to such factors (Γ_ijk = −Γ_jik when ∂D_ij/∂q_k = 0; ½ ∂D/∂q in several places): a
 * third of the symbolic PUMA's printed terms. Each is factored once (memo depth TOP).
 */
export function factorForDisplay(p: Poly): DExpr {
  if (p.size <= 1) return factorRec(p, 0);
  const content = numericContent(p);
  const unit = content.isOne() ? p : p.scale(Rational.ONE.div(content));
  return mul(content, [memoized(unit, TOP, () => factorUnscaled(unit))]);
}

/** The display's search on p as given, without the scaling above (tests compare them). */
export function factorUnscaled(p: Poly): DExpr {
  return factorRec(shorterTrigForm(compactAngleSums(inMonomialOrder(p))), 0);
}

/**
 * p with its terms in display order. Every choice the display makes (which pair to mirror
 * first, which binomial factor, which angle sums pair up) follows the order it meets
 * terms in; sorting them by their variables' names first makes the printed form a
 * function of the polynomial alone: the same whatever route built it, and whatever the
 * process derived before (variable indices depend on that history; names do not).
 */
function inMonomialOrder(p: Poly): Poly {
  const ordered: Terms = new Map();
  const sorted = inDisplayOrder(p.terms);
  for (let k = 0; k < sorted.length; k++) ordered.set(sorted[k]!.m, sorted[k]!.c);
  return Poly.fromCanonicalTerms(ordered);
}

/**
 * The factored forms already found, by polynomial and depth. The search tries a binomial
 * split and a kinematic grouping at every level, so the same sub-polynomials come back
 * again and again (the symbolic PUMA's 130 entries made 37,601 calls on 586 distinct
 * polynomials): each is factored once. Looked up by a hash of the terms (independent of
 * their order) and confirmed by exact equality of every term, so no key strings are
 * built. Emptied when it holds MEMO_LIMIT entries or MEMO_TERMS terms, so memory stays
 * bounded in a worker that derives robot after robot.
 */
interface MemoEntry {
  readonly depth: number;
  readonly poly: Poly;
  readonly found: DExpr;
  /** how many levels below `depth` its search went */
  readonly height: number;
  /** whether its search stopped somewhere at MAX_DEPTH (then it holds at `depth` only) */
  readonly cut: boolean;
}
const memo = new Map<number, MemoEntry[]>();
const MEMO_LIMIT = 20_000;
/** and at most this many terms in the polynomials kept (a generic arm's entries are long) */
const MEMO_TERMS = 2_000_000;
let memoEntries = 0;
let memoTerms = 0;

const hashFloat = new Float64Array(1);
const hashWords = new Int32Array(hashFloat.buffer);

function numberHash(x: number): number {
  hashFloat[0] = x;
  return Math.imul(hashWords[0]! ^ 0x9e3779b9, 0x85ebca6b) ^ hashWords[1]!;
}

function coefHash(c: Coef): number {
  return c instanceof Rational
    ? Math.imul(numberHash(Number(c.n)), 31) ^ numberHash(Number(c.d))
    : numberHash(c.v) ^ 0x5bd1e995;
}

/** A hash of the terms that does not depend on their order in the map. */
function termsHash(p: Poly): number {
  let total = p.size;
  p.terms.forEach((c, m) => {
    let h = 0x811c9dc5;
    for (let k = 0; k < m.length; k++) h = Math.imul(h ^ m.charCodeAt(k), 0x01000193);
    h = Math.imul(h ^ coefHash(c), 0xc2b2ae35);
    total = (total + (h ^ (h >>> 15))) | 0;
  });
  return total;
}

/** Exact equality of coefficients (Real's equals allows rounding; the memo must not). */
function sameTerms(a: Poly, b: Poly): boolean {
  if (a.size !== b.size) return false;
  // forEach, not for…of: no [m, c] array per term (a hash match is nearly always equal)
  let same = true;
  a.terms.forEach((c, m) => {
    if (!same) return;
    const d = b.terms.get(m);
    if (d === undefined) same = false;
    else if (c instanceof Rational ? !c.equals(d) : !(d instanceof Real && d.v === c.v))
      same = false;
  });
  return same;
}

/**
 * The deepest level the search in progress has reached, and whether it stopped anywhere
 * at MAX_DEPTH: depth matters to the search only there, so a form found at depth d
 * without a stop is also the form at any depth d' with d' + its height < MAX_DEPTH (the
 * same calls, shifted). The symbolic PUMA's search met its polynomials at 3 depths each
 * on average: 759 searches of 263 polynomials before, 251 now (with findBinomialFactor no
 * longer splitting a binomial as itself times 1, which went down to MAX_DEPTH each time).
 */
let reach = 0;
let cutSeen = false;

function factorRec(p: Poly, depth: number): DExpr {
  if (p.isZero()) return num(Rational.ZERO);
  if (p.size === 1) {
    let e: DExpr | undefined;
    p.terms.forEach((c, m) => (e = monomialExpr(c, m)));
    return e!;
  }
  const level = Math.min(depth, MAX_DEPTH);
  const hash = termsHash(p);
  const known = lookUp(hash, p, level);
  if (known) {
    reach = Math.max(reach, level + known.height);
    cutSeen ||= known.cut;
    return known.found;
  }
  const [outerReach, outerCut] = [reach, cutSeen];
  reach = level;
  cutSeen = false;
  const found = factorFresh(p, depth);
  const height = reach - level;
  const cut = cutSeen;
  reach = Math.max(outerReach, reach);
  cutSeen = outerCut || cut;
  remember(hash, { depth: level, poly: p, found, height, cut });
  return found;
}

/** An entry that holds for p at `level` (TOP entries only at TOP). */
function lookUp(hash: number, p: Poly, level: number): MemoEntry | undefined {
  const bucket = memo.get(hash);
  if (!bucket) return undefined;
  for (const e of bucket) {
    const holds =
      e.depth === level || (level >= 0 && e.depth >= 0 && !e.cut && level + e.height < MAX_DEPTH);
    if (holds && sameTerms(e.poly, p)) return e;
  }
  return undefined;
}

/** Empties the memo (tests compare a fresh search with one that reuses its entries). */
export function clearFactorMemo(): void {
  memo.clear();
  memoEntries = 0;
  memoTerms = 0;
}

function remember(hash: number, entry: MemoEntry): void {
  if (memoEntries >= MEMO_LIMIT || memoTerms + entry.poly.size > MEMO_TERMS) clearFactorMemo();
  const list = memo.get(hash);
  if (list) list.push(entry);
  else memo.set(hash, [entry]);
  memoEntries++;
  memoTerms += entry.poly.size;
}

/** The memo's entry for (p, level), made by `find` when there is none. */
function memoized(p: Poly, level: number, find: () => DExpr): DExpr {
  const hash = termsHash(p);
  const known = lookUp(hash, p, level);
  if (known) return known.found;
  const found = find();
  remember(hash, { depth: level, poly: p, found, height: 0, cut: true });
  return found;
}

function factorFresh(p: Poly, depth: number): DExpr {
  const { content, common, rest } = splitContent(p);
  const head = monomialExpr(content, common);
  if (depth >= MAX_DEPTH) cutSeen = true;
  const inner = depth >= MAX_DEPTH ? expanded(rest) : factorPrimitive(rest, depth);
  return mul(Rational.ONE, [head, inner]);
}

/** p = content · common · rest, with rest primitive and its leading coefficient positive. */
function splitContent(p: Poly): { content: Rational; common: Monomial; rest: Poly } {
  let common: Monomial | undefined;
  p.terms.forEach((_, m) => {
    common = common === undefined ? m : common === '' ? '' : gcdMonomial(common, m);
  });
  const content = numericContent(p);
  if (common === '' && content.isOne()) return { content, common, rest: p };
  const acc: Terms = new Map();
  p.terms.forEach((c, m) => acc.set(quotient(m, common!), c.div(content)));
  return { content, common: common!, rest: Poly.fromCanonicalTerms(acc) };
}

/**
 * The number pulled out of p's terms: the gcd of the numerators over the lcm of small
 * denominators (halves, thirds: up to 24; decimals, and measured floating numbers, stay in
 * their terms), negative when most terms are (ties: when the first shown is).
 */
function numericContent(p: Poly): Rational {
  let numGcd = 0n;
  let denLcm = 1n;
  let negative = 0;
  let measured = false;
  p.terms.forEach((c) => {
    if (c instanceof Rational) {
      if (numGcd !== 1n) numGcd = gcd(numGcd, c.n);
      if (c.d !== 1n && denLcm <= 24n) denLcm = (denLcm / gcd(denLcm, c.d)) * c.d;
    } else measured = true;
    if (c.sign() < 0) negative++;
  });
  const content = denLcm <= 24n && !measured ? Rational.of(numGcd, denLcm) : Rational.ONE;
  const minus =
    2 * negative > p.size ||
    (2 * negative === p.size && (expandedFirstCoefficient(p)?.sign() ?? 1) < 0);
  return minus ? content.neg() : content;
}

/** The coefficient of the term shown first (the least in display order). */
function expandedFirstCoefficient(p: Poly): Coef | undefined {
  let best: Monomial | undefined;
  let coef: Coef | undefined;
  p.terms.forEach((c, m) => {
    if (best === undefined || compareMonomialsForDisplay(m, best) < 0) {
      best = m;
      coef = c;
    }
  });
  return coef;
}

/** A printed-length estimate: symbols, numbers and operators (cheaper than printing). */
function cost(d: DExpr): number {
  switch (d.t) {
    case 'num':
      return 1;
    case 'var':
      return d.exp === 1 ? 1 : 2;
    case 'pow':
      return cost(d.base) + 3;
    case 'add':
      return d.terms.reduce((s, t) => s + cost(t) + 1, -1);
    case 'mul':
      return d.factors.reduce(
        (s, f) => s + cost(f) + (f.t === 'add' ? 3 : 1),
        d.c.abs().isOne() ? -1 : 1,
      );
  }
}

/**
 * cost(expanded(q)) without building it (sorting every level's terms for display was a
 * third of the printing time): each term c·m costs as monomialExpr's DExpr would.
 */
function expandedCost(q: Poly): number {
  let total = q.size - 1;
  q.terms.forEach((c, m) => {
    if (m.length === 0) {
      total += 1;
      return;
    }
    let vars = 0;
    for (let k = 0; k < m.length; k++) vars += (m.charCodeAt(k) & 15) === 1 ? 1 : 2;
    if (m.length === 1 && c.isOne()) total += vars;
    else total += (c.abs().isOne() ? -1 : 1) + vars + m.length;
  });
  return total;
}

function factorPrimitive(q: Poly, depth: number): DExpr {
  const candidates: DExpr[] = [];
  if (q.size <= MAX_TERMS_TO_FACTOR) {
    const split = findBinomialFactor(q);
    if (split) {
      candidates.push(
        mul(Rational.ONE, [
          factorRec(split.factor, depth + 1),
          factorRec(split.cofactor, depth + 1),
        ]),
      );
    }
  }
  const grouped = groupByKinematics(q, depth);
  if (grouped) candidates.push(grouped);
  else {
    const nested = nestByVariable(q);
    if (nested) candidates.push(nested);
  }
  // the expanded form wins ties (it came first)
  let best: DExpr | undefined;
  let bestLen = expandedCost(q);
  for (const c of candidates) {
    const len = cost(c);
    if (len < bestLen) {
      best = c;
      bestLen = len;
    }
  }
  return best ?? expanded(q);
}

/** By variable index: 0 not yet known, 1 not kinematic, 2 a joint's sine or cosine. */
const kinematicFlag = new Uint8Array(MAX_VARIABLES);

/** Joint sines and cosines: the parts terms are collected by. */
function isKinematic(index: number): boolean {
  let f = kinematicFlag[index]!;
  if (f === 0) {
    const v = varInfo(index);
    f = v.joint !== undefined && (v.kind === 'sin' || v.kind === 'cos') ? 2 : 1;
    kinematicFlag[index] = f;
  }
  return f === 2;
}

/**
 * m as (its sines and cosines, the rest). Slices when the kinematic factors are one run
 * of m (the usual case: variables are sorted by index, and a joint's pair is made before
 * the parameters of the links after it), else built factor by factor.
 */
function splitKinematic(m: Monomial): [Monomial, Monomial] {
  let first = -1;
  let last = -1;
  let count = 0;
  for (let k = 0; k < m.length; k++) {
    if (!isKinematic(m.charCodeAt(k) >> 4)) continue;
    if (first < 0) first = k;
    last = k;
    count++;
  }
  if (count === 0) return ['', m];
  if (last - first + 1 === count)
    return [m.slice(first, last + 1), m.slice(0, first) + m.slice(last + 1)];
  let kin = '';
  let par = '';
  for (let k = 0; k < m.length; k++) {
    if (isKinematic(m.charCodeAt(k) >> 4)) kin += m[k];
    else par += m[k];
  }
  return [kin, par];
}

/** Σ_k (factored coefficient_k) · trigonometric monomial_k, when that groups anything. */
function groupByKinematics(q: Poly, depth: number): DExpr | undefined {
  const groups = new Map<Monomial, Terms>();
  q.terms.forEach((c, m) => {
    const [kin, par] = splitKinematic(m);
    let g = groups.get(kin);
    if (!g) groups.set(kin, (g = new Map()));
    g.set(par, c);
  });
  if (groups.size <= 1 || groups.size === q.size) return undefined;
  // the largest groups first, ties in display order (compareMonomialsForDisplay), each
  // kinematic part's degree and key found once
  const parts = decorate(groups).sort((a, b) => b.c.size - a.c.size || byDisplayKey(a, b));
  return add(
    parts.map(({ m: kin, c: terms }) => {
      const coef = Poly.fromCanonicalTerms(terms);
      return mul(Rational.ONE, [factorRec(coef, depth + 1), monomialExpr(Rational.ONE, kin)]);
    }),
  );
}

/**
 * Horner's rule over the joints' sines and cosines (greedy): with x the one in the most
 * terms, q = x^e · (those terms / x^e) + (the others), e the least power of x among them,
 * each part nested again after its common monomial (and the sign most of its terms have)
 * is taken out. For a numeric robot, whose terms all have distinct kinematic parts (so
 * groupByKinematics collects nothing), it shares the long products of sines and cosines:
 * the real xArm7's significance-filtered text went from 226 kB to 155 kB. Parameters are
 * not nested (a symbolic coefficient reads best collected, as groupByKinematics leaves
 * it). Inside a nest the kinematic parts stay distinct (dividing by x^e keeps them so), so
 * no other search is tried there, and the terms are not rebuilt at each level: each keeps
 * its monomial, and `taken[v]` is the power of v the enclosing levels have taken out.
 */
function nestByVariable(q: Poly): DExpr | undefined {
  const ms: Monomial[] = [];
  const cs: Coef[] = [];
  q.terms.forEach((c, m) => {
    ms.push(m);
    cs.push(c);
  });
  if (nestVariable(ms, Array.from(ms.keys())) < 0) return undefined;
  return nestTerms(ms, cs, Array.from(ms.keys()));
}

/** The power of each variable the enclosing levels of the nest have taken out. */
const taken = new Uint8Array(MAX_VARIABLES);
const termCount = new Uint32Array(MAX_VARIABLES);
const leastPower = new Uint8Array(MAX_VARIABLES);

/**
 * Counts, into termCount and leastPower, the variables (kinematic ones only, if asked)
 * with a power left in the terms `at` after what the enclosing levels took out: in how
 * many terms each is, and its least power there. Returns them; the caller resets
 * termCount for them.
 */
function tally(ms: readonly Monomial[], at: readonly number[], kinematicOnly: boolean): number[] {
  const seen: number[] = [];
  for (const t of at) {
    const m = ms[t]!;
    for (let k = 0; k < m.length; k++) {
      const x = m.charCodeAt(k);
      const v = x >> 4;
      const e = (x & 15) - taken[v]!;
      if (e <= 0 || (kinematicOnly && !isKinematic(v))) continue;
      if (termCount[v] === 0) {
        seen.push(v);
        leastPower[v] = e;
      } else leastPower[v] = Math.min(leastPower[v]!, e);
      termCount[v]!++;
    }
  }
  return seen;
}

/** The kinematic variable in the most of the terms `at` (ties in display order), if in ≥ 2. */
function nestVariable(ms: readonly Monomial[], at: readonly number[]): number {
  const seen = tally(ms, at, true);
  // one pass, names compared only on ties
  let best = -1;
  let bestCount = 1;
  for (const v of seen) {
    const c = termCount[v]!;
    if (c > bestCount || (c === bestCount && best >= 0 && compareVarsForDisplay(v, best) < 0)) {
      best = v;
      bestCount = c;
    }
  }
  for (const v of seen) termCount[v] = 0;
  return best;
}

/** m without the powers taken out. */
function remaining(m: Monomial): Monomial {
  let out = '';
  for (let k = 0; k < m.length; k++) {
    const x = m.charCodeAt(k);
    const e = (x & 15) - taken[x >> 4]!;
    if (e > 0) out += String.fromCharCode((x & ~15) | e);
  }
  return out;
}

function nestTerms(ms: readonly Monomial[], cs: readonly Coef[], at: readonly number[]): DExpr {
  const out: DExpr[] = [];
  nestInto(ms, cs, at, out);
  return out.length === 1 ? out[0]! : add(out);
}

/**
 * Appends the nested form of the terms `at` to `out` as summands: x^e·(…) and then the
 * others' summands in the same list (not a sum within a sum, whose flattening would copy
 * the list again at every level), or one product when the terms share a monomial.
 */
function nestInto(
  ms: readonly Monomial[],
  cs: readonly Coef[],
  at: readonly number[],
  out: DExpr[],
): void {
  if (at.length === 1) {
    out.push(monomialExpr(cs[at[0]!]!, remaining(ms[at[0]!]!)));
    return;
  }
  // the common monomial: the variables in every term, to their least power
  const seen = tally(ms, at, false);
  const common: [number, number][] = [];
  for (const v of seen) {
    if (termCount[v] === at.length) common.push([v, leastPower[v]!]);
    termCount[v] = 0;
  }
  common.sort((a, b) => a[0] - b[0]);
  let commonMonomial = '';
  for (const [v, e] of common) {
    commonMonomial += monomialOf(v, e);
    taken[v]! += e;
  }
  const head = monomialExpr(Rational.ONE, commonMonomial);
  const x = nestVariable(ms, at);
  if (x < 0) {
    // a leaf: its terms expanded, the sign most of them have in front
    let negative = 0;
    for (const t of at) if (cs[t]!.sign() < 0) negative++;
    const minus = 2 * negative > at.length;
    const terms: Terms = new Map();
    for (const t of at) terms.set(remaining(ms[t]!), minus ? cs[t]!.neg() : cs[t]!);
    for (const [v, e] of common) taken[v]! -= e;
    out.push(
      mul(minus ? Rational.MINUS_ONE : Rational.ONE, [
        head,
        expanded(Poly.fromCanonicalTerms(terms)),
      ]),
    );
    return;
  }
  const into = commonMonomial === '' ? out : [];
  const inner: number[] = [];
  const outer: number[] = [];
  let e = MAX_EXPONENT;
  for (const t of at) {
    const k = exponentOf(ms[t]!, x) - taken[x]!;
    if (k > 0) {
      inner.push(t);
      e = Math.min(e, k);
    } else outer.push(t);
  }
  taken[x]! += e;
  into.push(
    mul(Rational.ONE, [monomialExpr(Rational.ONE, monomialOf(x, e)), nestTerms(ms, cs, inner)]),
  );
  taken[x]! -= e;
  if (outer.length > 0) nestInto(ms, cs, outer, into);
  for (const [v, e2] of common) taken[v]! -= e2;
  if (into !== out) out.push(mul(Rational.ONE, [head, add(into)]));
}

const maxExponent = new Uint8Array(MAX_VARIABLES);
const topCount = new Uint32Array(MAX_VARIABLES);

/**
 * The variables x (in display order) whose highest power x^d, d ≥ 2, is in exactly one
 * term, with that d: the only ones findBinomialFactor can use (with d = 1, q = a x + b is
 * its own binomial). One pass over the terms instead of one per variable.
 */
function singleTopVariables(q: Poly): [number, number][] {
  const seen: number[] = [];
  q.terms.forEach((_, m) => {
    for (let k = 0; k < m.length; k++) {
      const x = m.charCodeAt(k);
      const v = x >> 4;
      const e = x & 15;
      const top = maxExponent[v]!;
      if (top === 0) seen.push(v);
      if (e > top) {
        maxExponent[v] = e;
        topCount[v] = 1;
      } else if (e === top) topCount[v]!++;
    }
  });
  const out: number[] = [];
  // x^1 in one term and x^0 in all others: the factor would be q itself (x + b/a)
  for (const v of seen) if (topCount[v] === 1 && maxExponent[v]! >= 2) out.push(v);
  // in the order of their names, not of their indices (the process's history)
  out.sort(compareVarsForDisplay);
  const found = out.map((v): [number, number] => [v, maxExponent[v]!]);
  for (const v of seen) {
    maxExponent[v] = 0;
    topCount[v] = 0;
  }
  return found;
}

/**
 * What findBinomialFactor asks of x^d before it builds anything: with a·x^d the one term
 * of x^d, some term has x^(d−1), each such term is a multiple of a·x^(d−1), and those are
 * not all the other terms (a binomial is its own factor). One pass, no monomial built per
 * term: nearly every candidate fails here (the symbolic PUMA's 248 searches found none).
 */
function mayHaveBinomialFactor(q: Poly, index: number, d: number): boolean {
  let top: Monomial | undefined;
  q.terms.forEach((_, m) => {
    if (top === undefined && exponentOf(m, index) === d) top = m;
  });
  if (top === undefined) return false;
  // d ≥ 2 (singleTopVariables)
  const ax = multiplyMonomials(quotient(top, monomialOf(index, d)), monomialOf(index, d - 1));
  let next = 0;
  let multiples = true;
  q.terms.forEach((_, m) => {
    if (!multiples || exponentOf(m, index) !== d - 1) return;
    if (divides(ax, m)) next++;
    else multiples = false;
  });
  return multiples && next > 0 && next + 1 < q.size;
}

/**
 * Looks for a factor x + b/(d·a) from q = a x^d + b x^(d−1) + … with a a single term (the
 * linear factor of a perfect power or of an exact product), confirmed by exact division.
 */
function findBinomialFactor(q: Poly): { factor: Poly; cofactor: Poly } | undefined {
  for (const [index, d] of singleTopVariables(q)) {
    // the pre-check settles everything but the division, building nothing
    if (!mayHaveBinomialFactor(q, index, d)) continue;
    // q = a·x^d + b·x^(d−1) + …: the factor x + b/(d·a), each term of b a multiple of a
    let am: Monomial = '';
    let ac: Coef = Rational.ONE;
    const lower: [Monomial, Coef][] = [];
    q.terms.forEach((c, m) => {
      const e = exponentOf(m, index);
      if (e === d) {
        am = quotient(m, monomialOf(index, d));
        ac = c;
      } else if (e === d - 1) lower.push([quotient(m, monomialOf(index, d - 1)), c]);
    });
    const scale = ac.mul(Rational.int(BigInt(d)));
    const lin: Terms = new Map([[monomialOf(index, 1), Rational.ONE]]);
    for (const [m, c] of lower) {
      // a measured quotient may be zero within its rounding (Real.isZero): not a term
      const x = c.div(scale);
      if (!x.isZero()) lin.set(quotient(m, am), x);
    }
    const factor = Poly.fromCanonicalTerms(lin);
    const cofactor = exactDivide(q, factor);
    if (cofactor) return { factor, cofactor };
  }
  return undefined;
}

function leadingTerm(p: Terms): [Monomial, Coef] | undefined {
  let best: [Monomial, Coef] | undefined;
  p.forEach((c, m) => {
    if (!best || compareLex(m, best[0]) > 0) best = [m, c];
  });
  return best;
}

/** q / f in the plain polynomial ring when f divides q exactly, else undefined. */
export function exactDivide(q: Poly, f: Poly): Poly | undefined {
  const lf = leadingTerm(f.terms);
  if (!lf || lf[1].isZero()) return undefined;
  const rem: Terms = new Map(q.terms);
  const quo: Terms = new Map();
  let steps = 0;
  while (rem.size > 0) {
    if (++steps > 10_000) return undefined;
    const lr = leadingTerm(rem)!;
    if (!divides(lf[0], lr[0])) return undefined;
    const qm = quotient(lr[0], lf[0]);
    const qc = lr[1].div(lf[1]);
    quo.set(qm, (quo.get(qm) ?? Rational.ZERO).add(qc));
    const t = Poly.fromCanonicalTerms(new Map([[qm, qc]])).mulPlain(f);
    for (const [m, c] of t.terms) {
      const s = (rem.get(m) ?? Rational.ZERO).sub(c);
      if (s.isZero()) rem.delete(m);
      else rem.set(m, s);
    }
  }
  for (const [m, c] of quo) if (c.isZero()) quo.delete(m);
  return Poly.fromCanonicalTerms(quo);
}

/** Re-expands a display expression as a plain polynomial (for tests and checks). */
export function expandDisplay(d: DExpr): Poly {
  switch (d.t) {
    case 'num':
      return Poly.constant(d.r);
    case 'var':
      return Poly.fromCanonicalTerms(new Map([[monomialOf(d.index, d.exp), Rational.ONE]]));
    case 'pow':
      return expandDisplay(d.base).pow(d.exp);
    case 'add':
      return Poly.sum(d.terms.map(expandDisplay));
    case 'mul':
      return d.factors.reduce((acc, f) => acc.mulPlain(expandDisplay(f)), Poly.constant(d.c));
  }
}
