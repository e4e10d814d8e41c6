/**
 * C q̇ from the compiled derivatives of the inertia matrix, by the Christoffel symbols of
 * the first kind (Spong, Hutchinson & Vidyasagar 7.3):
 *   (C q̇)_i = Σ_j Σ_k c_ijk q̇_j q̇_k,   c_ijk = ½ (∂_k D_ij + ∂_j D_ik − ∂_i D_jk)
 *           = Σ_j Σ_k ∂_k D_ij q̇_j q̇_k − ½ Σ_j Σ_k ∂_i D_jk q̇_j q̇_k
 * (the first two halves are equal, by swapping j and k). So each non-zero x = ∂_k D_ab
 * (a ≤ b) adds
 *   x q̇_k q̇_b to (C q̇)_a,  x q̇_k q̇_a to (C q̇)_b when a ≠ b,
 *   −x q̇_a q̇_b to (C q̇)_k  (−½ x q̇_a² when a = b).
 * Generated as straight-line code (numbers and indices only), with a loop over the same
 * terms where the Function constructor is unavailable.
 */

/** [k, a, b], a ≤ b: the entry ∂D_ab/∂q_k. */
export type DerivativeEntry = readonly [k: number, a: number, b: number];

/** Writes C q̇ from x[offset + e] = the value of entries[e] and the joint velocities. */
export type Contraction = (x: ArrayLike<number>, qd: ArrayLike<number>, Cqd: Float64Array) => void;

interface Term {
  /** (C q̇)_out += coef · x[at] · q̇_r q̇_s */
  readonly out: number;
  readonly at: number;
  readonly coef: number;
  readonly r: number;
  readonly s: number;
}

function contractionTerms(entries: readonly DerivativeEntry[], offset: number): Term[] {
  const terms: Term[] = [];
  entries.forEach(([k, a, b], e) => {
    const at = offset + e;
    const pair = (r: number, s: number) => (r <= s ? { r, s } : { r: s, s: r });
    terms.push({ out: a, at, coef: 1, ...pair(k, b) });
    if (a !== b) terms.push({ out: b, at, coef: 1, ...pair(k, a) });
    terms.push({ out: k, at, coef: a === b ? -0.5 : -1, r: a, s: b });
  });
  return terms;
}

/** Source of a factory returning the Contraction for n joints (compile.ts's rules). */
export function contractionSource(
  n: number,
  entries: readonly DerivativeEntry[],
  offset: number,
): string {
  const terms = contractionTerms(entries, offset);
  const products = new Set<string>();
  const sums: string[][] = Array.from({ length: n }, () => []);
  for (const t of terms) {
    const p = `p${t.r}_${t.s}`;
    products.add(p);
    const c = t.coef === 1 ? '' : t.coef === -1 ? '-' : `${t.coef}*`;
    sums[t.out]!.push(`${c}x[${t.at}]*${p}`);
  }
  const lines = [
    ...Array.from({ length: n }, (_, i) => `const d${i} = qd[${i}];`),
    ...[...products].map((p) => {
      const [r, s] = p.slice(1).split('_');
      return `const ${p} = d${r}*d${s};`;
    }),
    ...sums.map((s, i) => `C[${i}] = ${s.length ? s.join(' + ').replace(/\+ -/g, '- ') : '0'};`),
  ];
  return `'use strict';\nreturn function (x, qd, C) {\n${lines.join('\n')}\n};`;
}

/** Builds the Contraction from contractionSource's text (numbers and indices only). */
export function contractionFromSource(source: string): Contraction {
  // eslint-disable-next-line no-new-func
  return new Function(source)() as Contraction;
}

/** The same sums by a loop (where generated code is unavailable). */
export function interpretedContraction(
  n: number,
  entries: readonly DerivativeEntry[],
  offset: number,
): Contraction {
  const terms = contractionTerms(entries, offset);
  const out = Int32Array.from(terms, (t) => t.out);
  const at = Int32Array.from(terms, (t) => t.at);
  const coef = Float64Array.from(terms, (t) => t.coef);
  const r = Int32Array.from(terms, (t) => t.r);
  const s = Int32Array.from(terms, (t) => t.s);
  return (x, qd, C) => {
    C.fill(0, 0, n);
    for (let t = 0; t < out.length; t++) {
      C[out[t]!] = C[out[t]!]! + coef[t]! * x[at[t]!]! * qd[r[t]!]! * qd[s[t]!]!;
    }
  };
}
