/**
 * The order in which variables and terms are shown: kinematic variables (accelerations,
 * velocities, joint sines/cosines, prismatic q) after the parameters inside a product,
 * and terms sorted by degree, then alphabetically, so output is stable and readable.
 */
import { degree, type Monomial } from './monomial';
import { MAX_VARIABLES, varInfo } from './variables';

const KIND_RANK: Record<string, number> = {
  pi: 0,
  param: 1,
  atom: 2,
  q: 3,
  sin: 4,
  cos: 5,
  qd: 6,
  phid: 6,
  qdd: 7,
  phidd: 7,
  sgn: 8,
};

const ranks: number[] = [];

function rank(index: number): number {
  return (ranks[index] ??= computeRank(index));
}

function computeRank(index: number): number {
  const v = varInfo(index);
  if ((v.kind === 'sin' || v.kind === 'cos') && v.joint === undefined) return 2;
  // a floating base's: gravity with the parameters, v and ω with the rates, v̇ and ω̇ after
  if (v.kind === 'base') return v.role === 'gravity' ? 1 : v.role === 'velocity' ? 6 : 7;
  return KIND_RANK[v.kind] ?? 9;
}

export function compareVarsForDisplay(a: number, b: number): number {
  const ra = rank(a);
  const rb = rank(b);
  if (ra !== rb) return ra - rb;
  const va = varInfo(a);
  const vb = varInfo(b);
  if (va.joint !== undefined && vb.joint !== undefined && va.joint !== vb.joint)
    return va.joint - vb.joint;
  return va.name < vb.name ? -1 : va.name > vb.name ? 1 : 0;
}

const sortKeys = new Map<Monomial, string>();

/**
 * The key that orders monomials of one degree for display. Monomials recur across
 * entries: their keys are computed once per process.
 */
function sortKey(m: Monomial): string {
  const cached = sortKeys.get(m);
  if (cached !== undefined) return cached;
  const key = computeSortKey(m);
  if (sortKeys.size > 1_000_000) sortKeys.clear();
  sortKeys.set(m, key);
  return key;
}

/** "name^e" by a monomial's factor code (index << 4 | exponent): variables never change. */
const tokens = new Array<string | undefined>(MAX_VARIABLES << 4);

function computeSortKey(m: Monomial): string {
  if (m.length === 1) return token(m.charCodeAt(0));
  const names: string[] = [];
  for (let k = 0; k < m.length; k++) names.push(token(m.charCodeAt(k)));
  return names.sort().join('*');
}

function token(x: number): string {
  return (tokens[x] ??= `${varInfo(x >> 4).name}^${x & 15}`);
}

export function compareMonomialsForDisplay(a: Monomial, b: Monomial): number {
  const da = degree(a);
  const db = degree(b);
  if (da !== db) return db - da;
  const ka = sortKey(a);
  const kb = sortKey(b);
  return ka < kb ? -1 : ka > kb ? 1 : 0;
}

/**
 * Entries sorted by their monomials in display order (compareMonomialsForDisplay), with
 * each monomial's degree and packed key.
 *
 * A key string compares token by token ("name^e", in string order) with a shorter key
 * first when it is a prefix: '*' sorts before every character a token goes on with (a
 * digit of its exponent). So the order is that of the sorted token sequences, and the
 * tokens present in one call can be ranked 1 … k among themselves (localRanks) and a
 * monomial's first few ranks packed into one number: comparing those numbers decides
 * most pairs, and the key strings are compared only when the packed prefixes tie.
 * (When some token present is a prefix of another that goes on with a character at or
 * before '*', which no variable name this program makes can give, the strings decide.)
 */
export function inDisplayOrder<T>(terms: ReadonlyMap<Monomial, T>): DisplayKeyed<T>[] {
  return decorate(terms).sort(byDisplayKey);
}

/** A monomial with its degree and packed key, for sorting in display order. */
export interface DisplayKeyed<T> {
  readonly m: Monomial;
  readonly c: T;
  readonly d: number;
  /** the first ranks of its sorted tokens, packed (−1: compare the key strings only) */
  readonly p: number;
  /** whether p holds every token of m, so that equal p means equal tokens */
  readonly whole: boolean;
}

/** Display order of decorated monomials: degree (highest first), then the key. */
export function byDisplayKey<T>(a: DisplayKeyed<T>, b: DisplayKeyed<T>): number {
  if (a.d !== b.d) return b.d - a.d;
  if (a.p !== b.p) return a.p - b.p;
  if (a.whole && b.whole && a.p >= 0) return 0;
  const ka = sortKey(a.m);
  const kb = sortKey(b.m);
  return ka < kb ? -1 : ka > kb ? 1 : 0;
}

/** By factor code: the rank of its token among those of one decorate() call, 0 outside. */
const localRanks = new Uint16Array(MAX_VARIABLES << 4);
const scratchRanks: number[] = [];

/** The entries with their degrees and packed keys (see inDisplayOrder). */
export function decorate<T>(terms: ReadonlyMap<Monomial, T>): DisplayKeyed<T>[] {
  const codes: number[] = [];
  try {
    return decorateWithRanks(terms, codes);
  } finally {
    for (const x of codes) localRanks[x] = 0;
  }
}

/** decorate(), with `codes` the factor codes it marks in localRanks (its caller clears them). */
function decorateWithRanks<T>(terms: ReadonlyMap<Monomial, T>, codes: number[]): DisplayKeyed<T>[] {
  terms.forEach((_, m) => {
    for (let k = 0; k < m.length; k++) {
      const x = m.charCodeAt(k);
      if (localRanks[x] === 0) {
        localRanks[x] = 1;
        codes.push(x);
      }
    }
  });
  const names = codes.map(token);
  const order = codes.map((_, i) => i).sort((i, j) => (names[i]! < names[j]! ? -1 : 1));
  let packable = true;
  order.forEach((i, r) => {
    localRanks[codes[i]!] = r + 1;
    const next = order[r + 1];
    if (next !== undefined && names[next]!.startsWith(names[i]!)) {
      // a token that is a prefix of the next: the key strings agree with the ranks only
      // when the longer one goes on after '*' (a digit does)
      if (names[next]!.charCodeAt(names[i]!.length) <= 42) packable = false;
    }
  });
  // ranks of b bits, as many as fit in a double's 52-bit mantissa
  const bits = Math.max(1, Math.ceil(Math.log2(codes.length + 1)));
  const perKey = Math.floor(52 / bits);
  const radix = 2 ** bits;
  const out: DisplayKeyed<T>[] = [];
  terms.forEach((c, m) => {
    let d = 0;
    scratchRanks.length = 0;
    for (let k = 0; k < m.length; k++) {
      const x = m.charCodeAt(k);
      d += x & 15;
      scratchRanks.push(localRanks[x]!);
    }
    let p = -1;
    if (packable) {
      // insertion sort: a monomial has a few factors
      for (let i = 1; i < scratchRanks.length; i++) {
        const r = scratchRanks[i]!;
        let j = i - 1;
        for (; j >= 0 && scratchRanks[j]! > r; j--) scratchRanks[j + 1] = scratchRanks[j]!;
        scratchRanks[j + 1] = r;
      }
      p = 0;
      for (let k = 0; k < perKey; k++) p = p * radix + (scratchRanks[k] ?? 0);
    }
    out.push({ m, c, d, p, whole: m.length <= perKey });
  });
  return out;
}

/**
 * Pure lexicographic monomial order (the variable of smallest index most significant):
 * positive when a > b. A true monomial order, used by exact division.
 */
export function compareLex(a: Monomial, b: Monomial): number {
  const n = Math.min(a.length, b.length);
  for (let k = 0; k < n; k++) {
    const x = a.charCodeAt(k);
    const y = b.charCodeAt(k);
    if (x === y) continue;
    if (x >> 4 !== y >> 4) return x >> 4 < y >> 4 ? 1 : -1;
    return (x & 15) - (y & 15);
  }
  return a.length - b.length;
}
