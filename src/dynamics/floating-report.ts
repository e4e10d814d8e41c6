/**
 * The printed closed form of a floating robot (issue 32): the joints' report (report.ts, for
 * the bolted robot: D = M_jj, its Christoffel symbols, T_0i, frames) with every row of τ in
 * full and the base's blocks. Each entry of τ, C ν and G is printed grouped by what it
 * multiplies, as the 1988 paper groups F_i by q̈_k, q̇_j q̇_k and gravity:
 *
 *   τ_a = Σ_b M_ab ν̇_b + Σ_{b ≤ c} k_abc ν_b ν_c + Σ_k G_ak g_k (+ friction),
 *
 * every coefficient (a function of the joints) factored on its own.
 */
import { add, monomialExpr, mul, type DExpr } from '../cas/display';
import type { Monomial } from '../cas/monomial';
import { Poly, type Terms } from '../cas/poly';
import { Rational, type Coef } from '../cas/rational';
import { floatingSize, type FloatingDerivation } from './floating-derive';
import { cachedPrinter, displayOf, nameStyleFor, printDisplay, type Printed } from './present';
import type { RunControl } from './progress';
import {
  buildReport,
  type DerivationReport,
  type DroppedTerms,
  type ReportOptions,
} from './report';
import { entryFilter, type FilteredEntry } from './significance';

export interface FloatingReport {
  /** the rows' names: f_x f_y f_z n_x n_y n_z (the base's wrench), then τ_1 … τ_n */
  readonly rows: readonly Printed[];
  /** ν: v_x … ω_z, q̇_1 … q̇_n */
  readonly velocities: readonly Printed[];
  /** gravity in base axes: the symbols g_x, g_y, g_z, or absent in zero gravity */
  readonly gravity?: readonly Printed[];
  /** M_bb: the whole robot's mass, first moment h = m c about the base origin, tensor I_O */
  readonly mass: Printed;
  readonly firstMoment: readonly Printed[];
  readonly inertia: readonly (readonly Printed[])[];
  /** M_bj: 6 × n, rows v_x … ω_z */
  readonly coupling: readonly (readonly Printed[])[];
  /** C ν, G and τ: 6 + n rows each */
  readonly Cv: readonly Printed[];
  readonly G: readonly Printed[];
  readonly equations: readonly Printed[];
  /**
   * With a significance threshold (report.ts's `significance` for the joints' block): what
   * each printed entry of the base's blocks dropped, and each row's bound.
   */
  readonly significance?: {
    readonly firstMoment: readonly DroppedTerms[];
    readonly inertia: readonly (readonly DroppedTerms[])[];
    readonly coupling: readonly (readonly DroppedTerms[])[];
    readonly tau: readonly RowBound[];
    readonly Cv: readonly RowBound[];
    readonly G: readonly RowBound[];
  };
}

const ROWS: readonly Printed[] = ['f_x', 'f_y', 'f_z', 'n_x', 'n_y', 'n_z'].map((t) => ({
  text: t,
  latex: `${t[0]}_{${t[2]}}`,
}));

/**
 * The report of a floating robot: report.ts's for its joints' block (D = M_jj, c_ijk of the
 * q̇ q̇ terms, T_0i, frames), its equations, tau and G the joints' full rows, and `floating`.
 */
export function buildFloatingReport(
  f: FloatingDerivation,
  control?: RunControl,
  options: ReportOptions = {},
): DerivationReport {
  const joints = buildReport(f.joints, control, options);
  const style = nameStyleFor(f.joints);
  const pr = cachedPrinter(style);
  const order = rateOrder(f);
  const sig =
    options.significance === undefined ? undefined : entryFilter(f.joints, options.significance);
  const filter = sig?.filter;
  const bounds: RowBound[][] = [];
  const grouped = (ps: readonly Poly[]) => {
    const rows = ps.map((p) => groupedDisplay(p, order, filter));
    bounds.push(rows.map((r) => r.bound));
    return rows.map((r) => printDisplay(r.display, style));
  };
  const entry = (p: Poly): Printed => pr(filter ? filter(p).poly : p);
  const entryBound = (p: Poly): DroppedTerms => {
    const e = filter?.(p);
    return { dropped: e?.dropped ?? 0, bound: e?.bound ?? 0 };
  };
  const equations = grouped(f.tau);
  const Cv = grouped(f.Cv);
  const G = grouped(f.G);
  const { whole } = f;
  const floating: FloatingReport = {
    rows: [
      ...ROWS,
      ...f.joints.joints.map((j) => ({ text: `tau${j.joint}`, latex: `\\tau_{${j.joint}}` })),
    ],
    velocities: f.nu.map(pr),
    ...(f.gravity[0].isZero() ? {} : { gravity: f.gravity.map(pr) }),
    mass: entry(whole.M),
    firstMoment: whole.h.map(entry),
    inertia: whole.J.map((row) => row.map(entry)),
    coupling: f.M.slice(0, 6).map((row) => row.slice(6).map(entry)),
    Cv,
    G,
    equations,
    ...(sig
      ? {
          significance: {
            firstMoment: whole.h.map(entryBound),
            inertia: whole.J.map((row) => row.map(entryBound)),
            coupling: f.M.slice(0, 6).map((row) => row.slice(6).map(entryBound)),
            tau: bounds[0]!,
            Cv: bounds[1]!,
            G: bounds[2]!,
          },
        }
      : {}),
  };
  return {
    ...joints,
    terms: floatingSize(f),
    equations: equations.slice(6),
    tau: equations.slice(6),
    G: G.slice(6),
    floating,
  };
}

/** What a rate variable is, in the printed order: ν̇ first, then ν, gravity, sgn q̇. */
type Role = 'acceleration' | 'velocity' | 'gravity' | 'sign';
type RateOrder = ReadonlyMap<number, { readonly at: number; readonly role: Role }>;

/**
 * Each rate variable's place in the printed order: ν̇ first (as the paper's q̈), then ν, then
 * gravity's components, then sgn q̇ (Coulomb friction).
 */
function rateOrder(f: FloatingDerivation): RateOrder {
  const order = new Map<number, { at: number; role: Role }>();
  const add = (role: Role) => (p: Poly) => {
    for (const v of p.variables()) if (!order.has(v)) order.set(v, { at: order.size, role });
  };
  f.nuDot.forEach(add('acceleration'));
  f.nu.forEach(add('velocity'));
  f.gravity.forEach(add('gravity'));
  f.joints.joints.forEach((j) => add('sign')(j.sgn));
  return order;
}

/**
 * A printed row's bound on what the significance filter left out (|Δ| ≤ accel ‖ν̇‖₁ +
 * rate ‖ν‖₁² + gravity ‖g‖₁), and how many terms it dropped.
 */
export interface RowBound {
  readonly dropped: number;
  readonly accel: number;
  readonly rate: number;
  readonly gravity: number;
}

/**
 * p as Σ coefficient(q) × rate monomial, the groups in `order`, each coefficient factored;
 * with `filter`, each coefficient (a function of q) without its insignificant terms.
 */
export function groupedDisplay(
  p: Poly,
  order: RateOrder,
  filter?: (p: Poly) => FilteredEntry,
): { display: DExpr; bound: RowBound } {
  const groups = new Map<Monomial, Terms>();
  p.terms.forEach((c: Coef, m: Monomial) => {
    let rate = '';
    let rest = '';
    for (let k = 0; k < m.length; k++) {
      const ch = m[k]!;
      if (order.has(m.charCodeAt(k) >> 4)) rate += ch;
      else rest += ch;
    }
    let g = groups.get(rate);
    if (!g) groups.set(rate, (g = new Map()));
    g.set(rest, c);
  });
  const key = (m: Monomial): number[] => {
    const out: number[] = [];
    for (let k = 0; k < m.length; k++) {
      const x = m.charCodeAt(k);
      for (let e = 0; e < (x & 15); e++) out.push(order.get(x >> 4)!.at);
    }
    return out.sort((a, b) => a - b);
  };
  const before = (a: number[], b: number[]) => {
    for (let k = 0; k < Math.min(a.length, b.length); k++) if (a[k] !== b[k]) return a[k]! - b[k]!;
    return a.length - b.length;
  };
  const sorted = [...groups.keys()].map((m) => ({ m, k: key(m) })).sort((a, b) => before(a.k, b.k));
  const bound = { dropped: 0, accel: 0, rate: 0, gravity: 0 };
  const terms: DExpr[] = [];
  for (const { m } of sorted) {
    let coef = Poly.fromCanonicalTerms(groups.get(m)!);
    const role = m === '' ? 'sign' : order.get(m.charCodeAt(0) >> 4)!.role;
    if (filter && role !== 'sign') {
      const e = filter(coef);
      coef = e.poly;
      bound.dropped += e.dropped;
      const at = role === 'acceleration' ? 'accel' : role === 'velocity' ? 'rate' : 'gravity';
      bound[at] = Math.max(bound[at], e.bound);
    }
    if (coef.isZero()) continue;
    const shown = displayOf(coef);
    terms.push(m === '' ? shown : mul(Rational.ONE, [shown, monomialExpr(Rational.ONE, m)]));
  }
  return { display: add(terms), bound };
}
