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
export function sortKey(m: Monomial): string {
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
 * each monomial's degree and key looked up once rather than at every comparison.
 */
export function sortedForDisplay<T>(terms: ReadonlyMap<Monomial, T>): [Monomial, T][] {
  const decorated: { m: Monomial; c: T; d: number; k: string }[] = [];
  terms.forEach((c, m) => decorated.push({ m, c, d: degree(m), k: sortKey(m) }));
  decorated.sort((a, b) => b.d - a.d || (a.k < b.k ? -1 : a.k > b.k ? 1 : 0));
  return decorated.map((x) => [x.m, x.c]);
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
