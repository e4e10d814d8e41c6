/**
 * Significance filtering for display (issue 20, part 2; Armstrong, Khatib & Burdick 1986,
 * "The explicit dynamic model and inertial parameters of the PUMA 560 arm", who printed
 * the PUMA's model without the terms below 1% of their entry).
 *
 * For each entry E(q) of D, the Christoffel symbols and G (functions of q alone), written
 * E = Σ_t c_t m_t(q) in canonical form:
 *
 * - each term's bound over the joint ranges: b_t = |c_t| Π |x|^e over its factors, with
 *   |sin^a q cos^b q| ≤ √(a^a b^b / (a + b)^(a + b)) per joint (1 for a power of one of
 *   them), a prismatic |q| ≤ max(|lower|, |upper|) of its range, and every other variable
 *   (a parameter, a constant angle's sine) its number: a true upper bound of |c_t m_t(q)|
 *   over the ranges;
 * - the entry's magnitude: max |E(q)| over SAMPLES states drawn uniformly in the ranges
 *   (and the zero pose), an estimate from below of its largest magnitude there;
 * - the terms with b_t < ε · max|E| are dropped, and the entry's stated bound is Σ b_t of
 *   the dropped terms: |E(q) − E_shown(q)| ≤ that bound at every q in the ranges, whatever
 *   the estimate.
 * - The Christoffel symbols printed are those of the printed D, c'_ijk = ½(∂D'_ij/∂q_k +
 *   ∂D'_ik/∂q_j − ∂D'_jk/∂q_i), filtered again the same way, so that the printed D, C, G
 *   are one mechanical model (Ḋ' − 2C' skew-symmetric); the bound stated for c_ijk is Σ b_t
 *   over the terms of c_ijk − c'_ijk (full minus printed), again true over the ranges.
 * - A kept measured coefficient is printed to max(3, ⌈−log₁₀ ε⌉ + 1) significant digits
 *   (4 for ε = 10⁻³): the digits past that say nothing the filter has not already given up.
 *   Every stated bound is Σ b_t over the terms of full − printed, so it covers the
 *   rounding as well as the dropped terms.
 *
 * Ranges: the links' `limits`, else ±π (revolute) and [0, 1] m (prismatic), as the robot
 * format documents. A term holding a symbol without a number is never dropped. C and τ are
 * printed from the filtered entries; their bounds follow: |ΔC_ij| ≤ Σ_k δc_ijk |q̇_k|,
 * |Δτ_i| ≤ Σ_k δD_ik |q̈_k| + Σ_jk δc_ijk |q̇_j q̇_k| + δG_i. Only the display uses this:
 * evaluation, simulation, code and identification use the full model.
 */
import { factorAt, type Monomial } from '../cas/monomial';
import { Poly, type Terms } from '../cas/poly';
import type { Coef } from '../cas/rational';
import { Real } from '../cas/real';
import { fillDerivedValues } from '../cas/variables';
import { mulberry32 } from '../numeric/seeded-random';
import { jointOffsets, parameterValues, setJointValues } from '../numeric/state-values';
import { christoffelSymbols, massMatrixDerivatives } from './christoffel';
import { RobotConfigError } from '../robot/types';
import type { Derivation } from './derive';

/** The page's `auto` significance: a numeric robot this large is printed filtered. */
export const AUTO_SIGNIFICANCE = 1e-3;
export const AUTO_SIGNIFICANCE_TERMS = 10_000;

/**
 * The significance `auto` means for this derivation: AUTO_SIGNIFICANCE when every
 * parameter is a number, the closed form is in the joint angles and it has more than
 * AUTO_SIGNIFICANCE_TERMS terms; else none (the exact equations).
 */
export function autoSignificance(d: Derivation, terms: number): number | undefined {
  if (d.absolute || terms <= AUTO_SIGNIFICANCE_TERMS) return undefined;
  return d.robot.model.symbols.length === 0 ? AUTO_SIGNIFICANCE : undefined;
}

/** States sampled per robot to estimate each entry's largest magnitude. */
export const SIGNIFICANCE_SAMPLES = 64;

export interface FilteredEntry {
  /** the entry as printed: without its insignificant terms, coefficients rounded */
  readonly poly: Poly;
  /** how many terms fewer than the full entry it has */
  readonly dropped: number;
  /** Σ of the bounds of the terms of full − printed: |full − printed| ≤ bound over the ranges */
  readonly bound: number;
}

export interface SignificantForm {
  readonly eps: number;
  readonly D: readonly (readonly FilteredEntry[])[];
  readonly christoffel: readonly (readonly (readonly FilteredEntry[])[])[];
  readonly G: readonly FilteredEntry[];
  /** the joint ranges used: [lower, upper] per joint */
  readonly ranges: readonly (readonly [number, number])[];
}

export class SignificanceError extends Error {
  override readonly name = 'SignificanceError';
}

/** The ranges the robot format documents: `limits`, else ±π or [0, 1] m. */
export function jointRanges(d: Derivation): [number, number][] {
  return d.robot.model.links.map((l) =>
    l.limits ? [l.limits[0], l.limits[1]] : l.type === 'P' ? [0, 1] : [-Math.PI, Math.PI],
  );
}

export function significantForm(d: Derivation, eps: number): SignificantForm {
  if (!(eps > 0 && eps < 1)) throw new SignificanceError('the significance must be in (0, 1)');
  if (d.absolute)
    throw new SignificanceError(
      'the significance filter works in the joint angles q: use --coordinates joint',
    );
  const ranges = jointRanges(d);
  let values: Float64Array;
  try {
    values = parameterValues(d.robot.model);
  } catch (e) {
    if (!(e instanceof RobotConfigError)) throw e;
    // symbols without numbers: nothing can be bounded, every term stays
    values = new Float64Array(0);
  }
  const numeric = values.length > 0;
  if (numeric) fillDerivedValues(values);
  // |x| bounds per variable: joint sines and cosines 1, prismatic q its range, others their number
  const mag = Float64Array.from(values, (x) => (Number.isFinite(x) ? Math.abs(x) : Infinity));
  d.joints.forEach((j, k) => {
    const s = j.slots;
    if (s.sin >= 0) {
      mag[s.sin] = 1;
      mag[s.cos] = 1;
    } else mag[s.q] = Math.max(Math.abs(ranges[k]![0]), Math.abs(ranges[k]![1]));
  });
  // a joint's sine and cosine: max |sin^a cos^b| = sqrt(a^a b^b / (a + b)^(a + b)) (at
  // tan² = a/b), a bound over any range, tighter than 1 for a product of both
  const trigOf = new Map<number, { joint: number; sin: boolean }>();
  d.joints.forEach((j, k) => {
    if (j.slots.sin < 0) return;
    trigOf.set(j.slots.sin, { joint: k, sin: true });
    trigOf.set(j.slots.cos, { joint: k, sin: false });
  });
  const a = new Int32Array(d.n);
  const b = new Int32Array(d.n);
  const termBound = (m: Monomial, c: Coef): number => {
    let bound = Math.abs(c.toNumber());
    a.fill(0);
    b.fill(0);
    for (let k = 0; k < m.length; k++) {
      const f = factorAt(m, k);
      const t = trigOf.get(f.index);
      if (t) (t.sin ? a : b)[t.joint] += f.exponent;
      else bound *= (mag[f.index] ?? Infinity) ** f.exponent;
    }
    for (let k = 0; k < d.n; k++) {
      const x = a[k]!;
      const y = b[k]!;
      if (x > 0 && y > 0) bound *= Math.sqrt((x ** x * y ** y) / (x + y) ** (x + y));
    }
    return bound;
  };
  // sampled states within the ranges, and the zero pose
  const samples: Float64Array[] = [];
  if (numeric) {
    const r = mulberry32(20_20);
    const offsets = jointOffsets(d.joints, values);
    for (let s = 0; s <= SIGNIFICANCE_SAMPLES; s++) {
      const q = ranges.map(([lo, hi]) =>
        s === 0 ? Math.min(hi, Math.max(lo, 0)) : lo + (hi - lo) * r(),
      );
      const v = Float64Array.from(values);
      setJointValues(v, d.joints, { q }, offsets);
      samples.push(v);
    }
  }
  const largestOf = (p: Poly): number => {
    let largest = 0;
    if (numeric && !p.isZero())
      for (const v of samples) largest = Math.max(largest, Math.abs(p.evaluate(v)));
    return largest;
  };
  // a measured coefficient is printed to the digits the filter leaves meaningful
  const digits = Math.max(3, Math.ceil(-Math.log10(eps)) + 1);
  const rounded = (c: Coef): Coef =>
    c instanceof Real ? Real.of(Number(c.toNumber().toPrecision(digits))) : c;
  const boundOf = (difference: Poly): number => {
    let bound = 0;
    difference.terms.forEach((c, m) => (bound += termBound(m, c)));
    return bound;
  };
  /**
   * `p` without its insignificant terms, the others' measured coefficients rounded; its
   * bound against `full` (the entry of the full model: p itself for D and G).
   */
  const filter = (p: Poly, full: Poly = p): FilteredEntry => {
    if (!numeric || p.isZero()) return { poly: p, dropped: 0, bound: boundOf(full.sub(p)) };
    const threshold = eps * largestOf(p);
    const kept: Terms = new Map();
    p.terms.forEach((c, m) => {
      if (termBound(m, c) >= threshold) {
        const r = rounded(c);
        if (!r.isZero()) kept.set(m, r);
      }
    });
    const shown = Poly.fromCanonicalTerms(kept);
    return {
      poly: shown,
      dropped: Math.max(0, full.size - shown.size),
      bound: boundOf(full.sub(shown)),
    };
  };
  // D is symmetric: each entry once, mirrored
  const D = d.D.map((row) => new Array<FilteredEntry>(row.length));
  for (let i = 0; i < d.n; i++)
    for (let k = i; k < d.n; k++) D[i]![k] = D[k]![i] = filter(d.D[i]![k]!);
  // the Christoffel symbols of the printed D (so that the printed model is one: Ḋ − 2C
  // skew-symmetric), filtered again; their bound is that of what differs from the full c
  const shownD = D.map((row) => row.map((e) => e.poly));
  const ofShown = numeric
    ? christoffelSymbols(massMatrixDerivatives(shownD, d.joints))
    : d.christoffel;
  const christoffel = ofShown.map((ci, i) => {
    const row = ci.map(() => new Array<FilteredEntry>(d.n));
    for (let j = 0; j < d.n; j++)
      for (let k = j; k < d.n; k++) {
        const e = filter(ci[j]![k]!, d.christoffel[i]![j]![k]!);
        row[j]![k] = e;
        row[k]![j] = e;
      }
    return row;
  });
  return {
    eps,
    D,
    christoffel,
    G: d.G.map((p) => filter(p)),
    ranges,
  };
}
