/**
 * The printed derivation as plain JSON: every entry of T_0i, D, the Christoffel symbols,
 * C, G and τ as text and LaTeX, plus the equations of motion in the paper's form. This is
 * what `dynagen derive --format json` prints and what the worker sends to the page.
 */
import type { Poly } from '../cas/poly';
import type { Derivation } from './derive';
import { derivationSize } from './derive';
import {
  coriolisEntryDisplay,
  nameStyleFor,
  printDisplay,
  printEquation,
  printPoly,
  type Printed,
} from './present';
import { tick, type RunControl } from './progress';

export interface DerivationReport {
  readonly name: string;
  readonly n: number;
  readonly method: string;
  readonly convention: string;
  readonly inertiaFrame: string;
  readonly jointTypes: string;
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
  /** The same as `equations` (τ_i = F_i). */
  readonly tau: readonly Printed[];
  /** T_0i as 4×4 (rows). */
  readonly T0: readonly (readonly (readonly Printed[])[])[];
}

/** Prints the derivation; `control` reports the 'simplification' stage per row and can cancel. */
export function buildReport(d: Derivation, control?: RunControl): DerivationReport {
  const style = nameStyleFor(d);
  const cache = new Map<Poly, Printed>();
  const pr = (p: Poly): Printed => {
    let v = cache.get(p);
    if (!v) cache.set(p, (v = printPoly(p, style)));
    return v;
  };
  const n = d.n;
  const model = d.robot.model;
  // Factor every entry once, row by row, so progress and cancellation are fine-grained.
  for (let i = 0; i < n; i++) {
    tick(control, 'simplification', i, n);
    d.D[i]!.forEach(pr);
    d.christoffel[i]!.forEach((row) => row.forEach(pr));
    pr(d.G[i]!);
  }
  tick(control, 'simplification', n, n);
  const equations = Array.from({ length: n }, (_, i) => printEquation(d, i, style));
  return {
    name: model.name,
    n,
    method: d.method,
    convention: model.convention,
    inertiaFrame: model.inertiaFrame,
    jointTypes: model.links.map((l) => l.type).join(''),
    terms: derivationSize(d),
    equations,
    D: d.D.map((row) => row.map(pr)),
    christoffel: d.christoffel.map((ci) => ci.map((cij) => cij.map(pr))),
    C: d.D.map((row, i) => row.map((_, j) => printDisplay(coriolisEntryDisplay(d, i, j), style))),
    G: d.G.map(pr),
    ...(d.friction.some((f) => !f.isZero()) ? { friction: d.friction.map(pr) } : {}),
    tau: equations,
    T0: d.T0.map((T) => [
      [...T.R[0], T.p[0]].map(pr),
      [...T.R[1], T.p[1]].map(pr),
      [...T.R[2], T.p[2]].map(pr),
      ['0', '0', '0', '1'].map((x) => ({ text: x, latex: x })),
    ]),
  };
}

/** "standard DH", "modified DH", "URDF joints (xyz, rpy, axis)": for report headers. */
export function conventionText(convention: string): string {
  return convention === 'urdf' ? 'URDF joints (xyz, rpy, axis)' : `${convention} DH`;
}
