/**
 * The printed derivation as plain JSON: every entry of T_0i, D, the Christoffel symbols,
 * C, G and τ as text and LaTeX, plus the equations of motion in the paper's form. This is
 * what `dynagen derive --format json` prints and what the worker sends to the page.
 */
import { coordinateJoints } from '../model/coupling';
import type { Poly } from '../cas/poly';
import type { Derivation } from './derive';
import { derivationSize } from './derive';
import {
  absoluteAngles,
  coriolisEntryDisplay,
  shownForm,
  torqueInAbsoluteAngles,
  nameStyleFor,
  printDisplay,
  printEquation,
  namedEquation,
  cachedPrinter,
  printPolySpread,
  type Printed,
} from './present';
import { tick, type RunControl } from './progress';
import { coupledNote } from './coupled-derive';
import { significantForm, type FilteredEntry, type SignificantForm } from './significance';
import { repeatedEntries } from './entry-references';
import { frameClosedForm } from './frame-polys';
import type { Transform } from './vec';
import type { FloatingReport } from './floating-report';

export interface DerivationReport {
  readonly name: string;
  readonly n: number;
  readonly method: string;
  readonly convention: string;
  readonly inertiaFrame: string;
  readonly jointTypes: string;
  /** mimic joints (issue 33): what the equations are in (coupled-derive.ts's coupledNote) */
  readonly coupling?: string;
  /** Terms in canonical form (D, Christoffel j ≤ k, G, τ). */
  readonly terms: number;
  /** τ_i = F_i in the paper's form, grouped by q̈_k, q̇_j q̇_k and gravity. */
  readonly equations: readonly Printed[];
  readonly D: readonly (readonly Printed[])[];
  /** christoffel[i][j][k] (symmetric in j, k). */
  readonly christoffel: readonly (readonly (readonly Printed[])[])[];
  readonly C: readonly (readonly Printed[])[];
  readonly G: readonly Printed[];
  /** τ_f,i = Fv_i q̇_i + Fc_i sgn(q̇_i), when some joint has friction (absent otherwise) */
  readonly friction?: readonly Printed[];
  /**
   * The same as `equations` (τ_i = F_i); in absolute angles τ_i as the sum of the
   * generalized forces τ^φ_k of the angles that contain q_i, plus its friction.
   */
  readonly tau: readonly Printed[];
  /**
   * Present when the equations are shown in the absolute angles of chains of parallel axes
   * (dynamics/absolute-angles.ts): `angles[k]` is φ_{k+1}: q_a + … + q_{k+1}. Then D, the
   * Christoffel symbols, C and G are those of φ, `equations` are the generalized forces
   * τ^φ_k (in φ̈, φ̇), and `tau` gives τ = Aᵀ τ^φ + τ_f.
   */
  readonly coordinates?: { readonly kind: 'absolute'; readonly angles: readonly Printed[] };
  /** T_0i as 4×4 (rows). */
  readonly T0: readonly (readonly (readonly Printed[])[])[];
  /**
   * Present when the entries were printed with their insignificant terms dropped
   * (significance.ts, `derive --significance EPS`): what each entry lost, and the bound
   * that guarantees |full − printed| over the joint ranges.
   */
  readonly significance?: SignificanceReport;
  /** The frames asked for (`derive --frames`): each one's ⁰T_F and Jacobian (frame-polys.ts). */
  readonly frames?: readonly FrameReport[];
  /**
   * A floating base (floating-report.ts): the base's rows and blocks. Then D, the Christoffel
   * symbols, C and T_0i are the joints' block (the robot bolted at its base), and `equations`,
   * `tau` and `G` the joints' rows of the floating robot's, in full.
   */
  readonly floating?: FloatingReport;
}

export interface FrameReport {
  readonly name: string;
  /** the link it is fixed to, 1-based (0: the base) */
  readonly link: number;
  /** ⁰T_F, 4 × 4 (rows) */
  readonly T: readonly (readonly Printed[])[];
  /** J_F, 6 × n (rows vx vy vz ωx ωy ωz): base axes, about F's origin */
  readonly J: readonly (readonly Printed[])[];
}

export interface DroppedTerms {
  readonly dropped: number;
  /** |full − printed| ≤ bound at every q in the ranges */
  readonly bound: number;
}

export interface SignificanceReport {
  readonly eps: number;
  /** [lower, upper] per joint: the ranges the bounds hold over */
  readonly ranges: readonly (readonly [number, number])[];
  readonly D: readonly (readonly DroppedTerms[])[];
  readonly christoffel: readonly (readonly (readonly DroppedTerms[])[])[];
  readonly G: readonly DroppedTerms[];
  /**
   * christoffelSame[i][j][k]: the printed c_ijk is ± the earlier symbol with these indices
   * (from 0; in a serial chain c_jik = −c_ijk whenever k ≤ min(i, j), entry-references.ts),
   * and `christoffel` holds the reference (`-c112`) instead of the polynomial again; null
   * when it is printed in full.
   */
  readonly christoffelSame: readonly (readonly (readonly (ChristoffelReference | null)[])[])[];
  /** |ΔC_ij| ≤ rate · ‖q̇‖₁ (rate = max_k of the dropped bounds of c_ijk) */
  readonly C: readonly (readonly { readonly rate: number }[])[];
  /** |Δτ_i| ≤ gravity + accel · ‖q̈‖₁ + rate · ‖q̇‖₁² */
  readonly tau: readonly {
    readonly gravity: number;
    readonly accel: number;
    readonly rate: number;
  }[];
}

export interface ChristoffelReference {
  readonly i: number;
  readonly j: number;
  readonly k: number;
  readonly negated: boolean;
}

export interface ReportOptions {
  /** drop from D, the Christoffel symbols and G the terms below this share of their entry */
  readonly significance?: number;
  /** frames whose pose and Jacobian to print (robot/frame-names.ts) */
  readonly frames?: readonly string[];
}

/**
 * For each c_ijk (j ≤ k, mirrored), the earlier printed symbol it equals up to sign, in
 * the order they are printed (i, then j, then k ≥ j).
 */
function christoffelReferences(
  c: readonly (readonly (readonly Poly[])[])[],
): (ChristoffelReference | null)[][][] {
  const n = c.length;
  const at: [number, number, number][] = [];
  const polys: Poly[] = [];
  for (let i = 0; i < n; i++)
    for (let j = 0; j < n; j++)
      for (let k = j; k < n; k++) {
        at.push([i, j, k]);
        polys.push(c[i]![j]![k]!);
      }
  const out = c.map((ci) => ci.map((cij) => cij.map((): ChristoffelReference | null => null)));
  repeatedEntries(polys).forEach((r, x) => {
    if (!r) return;
    const [i, j, k] = at[x]!;
    const [a, b, e] = at[r.of]!;
    out[i]![j]![k] = out[i]![k]![j] = { i: a, j: b, k: e, negated: r.negated };
  });
  return out;
}

/** `-c112`: the reference printed in place of an entry that repeats another. */
function referencePrinted(r: ChristoffelReference): Printed {
  const ix = `${r.i + 1}${r.j + 1}${r.k + 1}`;
  const sign = r.negated ? '-' : '';
  return { text: `${sign}c${ix}`, latex: `${sign}c_{${ix}}` };
}

function significanceReport(
  s: SignificantForm,
  same: readonly (readonly (readonly (ChristoffelReference | null)[])[])[],
): SignificanceReport {
  const note = (e: FilteredEntry): DroppedTerms => ({ dropped: e.dropped, bound: e.bound });
  const maxOf = (xs: readonly FilteredEntry[]) => Math.max(0, ...xs.map((e) => e.bound));
  return {
    eps: s.eps,
    ranges: s.ranges,
    D: s.D.map((row) => row.map(note)),
    christoffel: s.christoffel.map((ci) => ci.map((cij) => cij.map(note))),
    G: s.G.map(note),
    christoffelSame: same,
    C: s.christoffel.map((ci) => ci.map((cij) => ({ rate: maxOf(cij) }))),
    tau: s.G.map((g, i) => ({
      gravity: g.bound,
      accel: maxOf(s.D[i]!),
      rate: Math.max(0, ...s.christoffel[i]!.map(maxOf)),
    })),
  };
}

/** Prints the derivation; `control` reports the 'simplification' stage per row and can cancel. */
export function buildReport(
  d: Derivation,
  control?: RunControl,
  options: ReportOptions = {},
): DerivationReport {
  const style = nameStyleFor(d);
  const pr = cachedPrinter(style);
  const n = d.n;
  const model = d.robot.model;
  const full = shownForm(d);
  const sig =
    options.significance === undefined ? undefined : significantForm(d, options.significance);
  const f = sig
    ? {
        ...full,
        D: sig.D.map((row) => row.map((e) => e.poly)),
        christoffel: sig.christoffel.map((ci) => ci.map((cij) => cij.map((e) => e.poly))),
        G: sig.G.map((e) => e.poly),
      }
    : full;
  // Factor every entry once, row by row, so progress and cancellation are fine-grained.
  for (let i = 0; i < n; i++) {
    tick(control, 'simplification', i, n);
    f.D[i]!.forEach(pr);
    f.christoffel[i]!.forEach((row) => row.forEach(pr));
    pr(f.G[i]!);
  }
  tick(control, 'simplification', n, n);
  // filtered: a symbol that repeats an earlier one (up to sign) is printed as its name
  const same = sig ? christoffelReferences(f.christoffel) : undefined;
  // filtered: τ by the names of its entries (printed below it), as the paper's F_i
  const equations = Array.from({ length: n }, (_, i) =>
    sig ? namedEquation(d, i, f, style) : printEquation(d, i, style, f),
  );
  return {
    name: model.name,
    n,
    method: d.method,
    convention: model.convention,
    inertiaFrame: model.inertiaFrame,
    jointTypes: coordinateJoints(model.links, d.coupled?.coupling)
      .map((l) => l.type)
      .join(''),
    ...(d.coupled ? { coupling: coupledNote(d, model) } : {}),
    terms: derivationSize(d),
    equations,
    D: f.D.map((row) => row.map(pr)),
    christoffel: f.christoffel.map((ci, i) =>
      ci.map((cij, j) =>
        cij.map((c, k) => {
          const r = same?.[i]![j]![k];
          return r ? referencePrinted(r) : pr(c);
        }),
      ),
    ),
    C: f.D.map((row, i) => row.map((_, j) => printDisplay(coriolisEntryDisplay(f, i, j), style))),
    G: f.G.map(pr),
    ...(d.friction.some((x) => !x.isZero()) ? { friction: d.friction.map(pr) } : {}),
    tau: f.absolute
      ? Array.from({ length: n }, (_, i) => torqueInAbsoluteAngles(d, i, style))
      : equations,
    ...(f.absolute
      ? { coordinates: { kind: 'absolute' as const, angles: absoluteAngles(d) } }
      : {}),
    ...(sig ? { significance: significanceReport(sig, same!) } : {}),
    T0: d.T0.map((T) => transformPrinted(T, pr)),
    ...(options.frames
      ? {
          frames: options.frames.map((name): FrameReport => {
            const f = frameClosedForm(d, name);
            // a minus in front of a whole sum spread over it: −l1·S1 − l2·S12
            const entry = (p: Poly) => printPolySpread(p, style);
            return {
              name,
              link: f.link + 1,
              T: transformPrinted(f.T, entry),
              J: f.J.map((row) => row.map(entry)),
            };
          }),
        }
      : {}),
  };
}

/** A transform as its printed 4 × 4 rows. */
function transformPrinted(T: Transform, pr: (p: Poly) => Printed): Printed[][] {
  return [
    [...T.R[0], T.p[0]].map(pr),
    [...T.R[1], T.p[1]].map(pr),
    [...T.R[2], T.p[2]].map(pr),
    ['0', '0', '0', '1'].map((x) => ({ text: x, latex: x })),
  ];
}

/** "standard DH", "modified DH", "URDF joints (xyz, rpy, axis)": for report headers. */
export function conventionText(convention: string): string {
  return convention === 'urdf' ? 'URDF joints (xyz, rpy, axis)' : `${convention} DH`;
}
