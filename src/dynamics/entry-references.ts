/**
 * Entries that are another entry or its negative, found so that the filtered print can say
 * `c211 = -c112` instead of printing the same polynomial twice. For a serial chain,
 * c_ijk + c_jik = ∂D_ij/∂q_k (from c_ijk = ½(∂D_ij/∂q_k + ∂D_ik/∂q_j − ∂D_jk/∂q_i)), and
 * D_ij does not depend on q_k for k ≤ min(i, j) (turning joint k moves every body the
 * entry involves as one), so c_jik = −c_ijk whenever k ≤ min(i, j): c211 = −c112,
 * c312 = −c213, … (54 of the real xArm7's 168 printed symbols, among them its largest;
 * 226 kB of filtered text became 155 kB with the nested form of factor.ts and 114 kB with
 * these names). The search does not rely on the identity: it compares the polynomials
 * themselves, so any exact repetition is found and no other.
 */
import type { Poly } from '../cas/poly';

/** Entry `index` equals `negated ? −1 : 1` times the entry at `of` (an earlier one). */
export interface EntryReference {
  readonly of: number;
  readonly negated: boolean;
}

/**
 * For each entry, the first earlier entry it equals up to sign (exact equality of terms),
 * else undefined. Zero entries are never references. Linear in the total number of terms
 * (a sorted key per entry), plus one exact comparison per key match.
 */
export function repeatedEntries(entries: readonly Poly[]): (EntryReference | undefined)[] {
  const firstByKey = new Map<string, number[]>();
  return entries.map((p, index) => {
    if (p.isZero()) return undefined;
    const key = signFreeKey(p);
    const earlier = firstByKey.get(key);
    if (earlier) {
      for (const of of earlier) {
        const q = entries[of]!;
        if (p.equals(q)) return { of, negated: false };
        if (p.equals(q.neg())) return { of, negated: true };
      }
      earlier.push(index);
    } else firstByKey.set(key, [index]);
    return undefined;
  });
}

/**
 * A key equal for p and −p: the terms sorted by monomial, coefficients to 12 digits,
 * negated when the first one is negative. Equal keys are confirmed by `Poly.equals`.
 */
function signFreeKey(p: Poly): string {
  const terms = [...p.terms].sort(([a], [b]) => (a < b ? -1 : a > b ? 1 : 0));
  const sign = terms[0]![1].sign() < 0 ? -1 : 1;
  return terms.map(([m, c]) => `${m}:${(sign * c.toNumber()).toPrecision(12)}`).join(';');
}
