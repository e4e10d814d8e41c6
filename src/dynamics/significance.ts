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
 *   (and the zero pose), refined by a compass search from the best of them, an estimate
 *   from below of its largest magnitude there;
 * - the terms with b_t < ε · max|E| are dropped, and the entry's stated bound is Σ b_t of
 *   the dropped terms: |E(q) − E_shown(q)| ≤ that bound at every q in the ranges, whatever
 *   the estimate.
 * - The Christoffel symbols printed are those of the printed D, c'_ijk = ½(∂D'_ij/∂q_k +
 *   ∂D'_ik/∂q_j − ∂D'_jk/∂q_i), filtered again the same way, so that the printed D, C, G
 *   are one mechanical model (Ḋ' − 2C' skew-symmetric); the bound stated for c_ijk is Σ b_t
 *   over the terms of c_ijk − c'_ijk (full minus printed), again true over the ranges.
 * - A kept measured coefficient c_t is rounded to the coarsest decimal step that moves its
 *   term by at most half the threshold, |Δc_t| · b_t/|c_t| ≤ ε · max|E| / 2 (rounding a
 *   term changes the entry less than dropping a term at the threshold would), or to
 *   max(3, ⌈−log₁₀ ε⌉ + 1) significant digits (4 for ε = 10⁻³) when that step is coarser:
 *   the digits past those say nothing the filter has not already given up. An entry's coefficients are then
 *   printed to about one absolute precision, as tables of measured models are (G2 = … +
 *   0.97*S6 + 11.08 … for a gravity term of 35 N·m). Every stated bound is Σ b_t over the
 *   terms of full − printed, so it covers the rounding as well as the dropped terms.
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
import { coupledMassMatrixDerivatives } from './coupled-derive';
import type { JointSymbols } from './joint';
import { coordinateJoints, jointValues } from '../model/coupling';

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
/** Rounds of the compass search that refines each entry's largest sample. */
const REFINE_ROUNDS = 5;

export interface FilteredEntry {
  /** the entry as printed: without its insignificant terms, coefficients rounded */
  readonly poly: Poly;
  /** how many terms fewer than the full entry it has */
  readonly dropped: number;
  /** Σ of the bounds of the terms of full − printed: |full − printed| ≤ bound over the ranges */
  readonly bound: number;
  /** ε × the entry's estimated largest magnitude: the terms kept have bounds at least this */
  readonly threshold: number;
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
  // mimic joints (issue 33): the independent joints' ranges, the coordinates of the equations
  return coordinateJoints(d.robot.model.links, d.coupled?.coupling).map((l) =>
    l.limits ? [l.limits[0], l.limits[1]] : l.type === 'P' ? [0, 1] : [-Math.PI, Math.PI],
  );
}

/**
 * Each of the tree's joints' ranges from the coordinates' (interval arithmetic on q = G y +
 * q0; the coordinates' own where the derivation is not coupled), and the joints they are of.
 */
function treeRanges(
  d: Derivation,
  ranges: readonly (readonly [number, number])[],
): { joints: readonly JointSymbols[]; ranges: (readonly [number, number])[] } {
  const f = d.coupled;
  if (!f) return { joints: d.joints, ranges: [...ranges] };
  return {
    joints: f.treeJoints,
    ranges: f.coupling.G.map((row, i) => {
      let [lo, hi] = [f.coupling.offset[i]!, f.coupling.offset[i]!];
      row.forEach((g, j) => {
        const [a, b] = [g * ranges[j]![0], g * ranges[j]![1]];
        lo += Math.min(a, b);
        hi += Math.max(a, b);
      });
      return [lo, hi] as const;
    }),
  };
}

/**
 * b_t of the header for a term c·m: |c| times the bound of each factor over the ranges
 * (a joint's sin^a cos^b as one, a prismatic q its range's end, a parameter its number;
 * Infinity for a symbol without one). `values` are the parameters' numbers.
 */
export function termBoundOf(
  d: Derivation,
  ranges: readonly (readonly [number, number])[],
  values: Float64Array,
): (m: Monomial, c: Coef) => number {
  // |x| bounds per variable: joint sines and cosines 1, prismatic q its range, others their number
  const mag = Float64Array.from(values, (x) => (Number.isFinite(x) ? Math.abs(x) : Infinity));
  const tree = treeRanges(d, ranges);
  const joints = tree.joints;
  joints.forEach((j, k) => {
    const s = j.slots;
    if (s.sin >= 0) {
      mag[s.sin] = 1;
      mag[s.cos] = 1;
    } else mag[s.q] = Math.max(Math.abs(tree.ranges[k]![0]), Math.abs(tree.ranges[k]![1]));
  });
  // a joint's sine and cosine: max |sin^a cos^b| = sqrt(a^a b^b / (a + b)^(a + b)) (at
  // tan² = a/b), a bound over any range, tighter than 1 for a product of both
  const trigOf = new Map<number, { joint: number; sin: boolean }>();
  joints.forEach((j, k) => {
    if (j.slots.sin < 0) return;
    trigOf.set(j.slots.sin, { joint: k, sin: true });
    trigOf.set(j.slots.cos, { joint: k, sin: false });
  });
  const a = new Int32Array(joints.length);
  const b = new Int32Array(joints.length);
  return (m: Monomial, c: Coef): number => {
    let bound = Math.abs(c.toNumber());
    a.fill(0);
    b.fill(0);
    for (let k = 0; k < m.length; k++) {
      const f = factorAt(m, k);
      const t = trigOf.get(f.index);
      if (t) (t.sin ? a : b)[t.joint] += f.exponent;
      else bound *= (mag[f.index] ?? Infinity) ** f.exponent;
    }
    for (let k = 0; k < joints.length; k++) {
      const x = a[k]!;
      const y = b[k]!;
      if (x > 0 && y > 0) bound *= Math.sqrt((x ** x * y ** y) / (x + y) ** (x + y));
    }
    return bound;
  };
}

/**
 * The filter of the header for the entries of a derivation's joints (functions of q): each
 * entry without its insignificant terms and its bound; `numeric` false when some symbol has
 * no number (then nothing is dropped). Used for D, c and G here and for a floating base's
 * blocks (floating-report.ts).
 */
export function entryFilter(
  d: Derivation,
  eps: number,
): {
  readonly filter: (p: Poly, full?: Poly) => FilteredEntry;
  readonly numeric: boolean;
  readonly ranges: readonly (readonly [number, number])[];
} {
  if (!(eps > 0 && eps < 1)) throw new SignificanceError('the significance must be in (0, 1)');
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
  const termBound = termBoundOf(d, ranges, values);
  // sampled states within the ranges, and the zero pose
  const poses: number[][] = [];
  const samples: Float64Array[] = [];
  const offsets = numeric ? jointOffsets(d.joints, values) : [];
  const treeOffsets = numeric && d.coupled ? jointOffsets(d.coupled.treeJoints, values) : [];
  const stateAt = (q: readonly number[]): Float64Array => {
    const v = Float64Array.from(values);
    // mimic joints (issue 33): the tree's joints at q = G y + q0
    const c = d.coupled;
    if (c) setJointValues(v, c.treeJoints, { q: jointValues(c.coupling, q) }, treeOffsets);
    setJointValues(v, d.joints, { q: [...q] }, offsets);
    return v;
  };
  if (numeric) {
    const r = mulberry32(20_20);
    for (let s = 0; s <= SIGNIFICANCE_SAMPLES; s++) {
      const q = ranges.map(([lo, hi]) =>
        s === 0 ? Math.min(hi, Math.max(lo, 0)) : lo + (hi - lo) * r(),
      );
      poses.push(q);
      samples.push(stateAt(q));
    }
  }
  // max |E| over the samples, then a compass search from the best of them (each joint
  // moved by ± a step within its range, the steps halved REFINE_ROUNDS times): still an
  // estimate from below, closer to the largest magnitude the criterion names
  const largestOf = (p: Poly): number => {
    if (!numeric || p.isZero()) return 0;
    let largest = 0;
    let at = 0;
    samples.forEach((v, s) => {
      const x = Math.abs(p.evaluate(v));
      if (x > largest) [largest, at] = [x, s];
    });
    const q = [...poses[at]!];
    const step = ranges.map(([lo, hi]) => (hi - lo) / 8);
    for (let round = 0; round < REFINE_ROUNDS; round++) {
      for (let j = 0; j < q.length; j++)
        for (const sign of [1, -1]) {
          const [lo, hi] = ranges[j]!;
          const was = q[j]!;
          q[j] = Math.min(hi, Math.max(lo, was + sign * step[j]!));
          const x = Math.abs(p.evaluate(stateAt(q)));
          if (x > largest) largest = x;
          else q[j] = was;
        }
      for (let j = 0; j < step.length; j++) step[j]! /= 2;
    }
    return largest;
  };
  // a measured coefficient is printed to the digits the filter leaves meaningful: at most
  // `digits` significant ones, and none below what moves its term by half the threshold
  const digits = Math.max(3, Math.ceil(-Math.log10(eps)) + 1);
  const rounded = (c: Coef, bound: number, threshold: number): Coef => {
    if (!(c instanceof Real)) return c;
    const v = c.toNumber();
    // |Δc| ≤ 10^p / 2 ≤ (threshold / 2) / (bound / |c|): the term moves by ≤ threshold / 2
    const allowed = threshold > 0 ? (threshold / 2) * (Math.abs(v) / bound) : 0;
    const p = allowed > 0 ? Math.floor(Math.log10(2 * allowed)) : -Infinity;
    const significant = Math.floor(Math.log10(Math.abs(v))) - p + 1;
    const keep = Math.min(digits, Math.max(1, Number.isFinite(significant) ? significant : digits));
    return Real.of(Number(v.toPrecision(keep)));
  };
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
    if (!numeric || p.isZero())
      return { poly: p, dropped: 0, bound: boundOf(full.sub(p)), threshold: 0 };
    const threshold = eps * largestOf(p);
    const kept: Terms = new Map();
    p.terms.forEach((c, m) => {
      const bound = termBound(m, c);
      if (bound >= threshold) {
        const r = rounded(c, bound, threshold);
        if (!r.isZero()) kept.set(m, r);
      }
    });
    const shown = Poly.fromCanonicalTerms(kept);
    return {
      poly: shown,
      dropped: Math.max(0, full.size - shown.size),
      bound: boundOf(full.sub(shown)),
      threshold,
    };
  };
  return { filter, numeric, ranges };
}

export function significantForm(d: Derivation, eps: number): SignificantForm {
  if (!(eps > 0 && eps < 1)) throw new SignificanceError('the significance must be in (0, 1)');
  if (d.absolute)
    throw new SignificanceError(
      'the significance filter works in the joint angles q: use --coordinates joint',
    );
  const { filter, numeric, ranges } = entryFilter(d, eps);
  // D is symmetric: each entry once, mirrored
  const D = d.D.map((row) => new Array<FilteredEntry>(row.length));
  for (let i = 0; i < d.n; i++)
    for (let k = i; k < d.n; k++) D[i]![k] = D[k]![i] = filter(d.D[i]![k]!);
  // the Christoffel symbols of the printed D (so that the printed model is one: Ḋ − 2C
  // skew-symmetric), filtered again; their bound is that of what differs from the full c
  const shownD = D.map((row) => row.map((e) => e.poly));
  const ofShown = numeric
    ? christoffelSymbols(
        d.coupled
          ? coupledMassMatrixDerivatives(shownD, d.coupled)
          : massMatrixDerivatives(shownD, d.joints),
      )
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
