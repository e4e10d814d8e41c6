/**
 * A coupled mechanism's equations from its tree's (issue 33 part 1), written once over any
 * field (numbers, DAG nodes, polynomials): model/coupling.ts's q = G y + q0, and
 *
 *   τ_y = Gᵀ τ,   M_y = Gᵀ M G
 *
 * (virtual work: the coupling's constraint forces do no work along q̇ = G ẏ). A floating base's
 * coordinates come first and pass through unchanged (`lead`: its 7 of q, or 6 of q̇, q̈, τ).
 * Products with the zeros of G are skipped, so that a mimic's G (one entry per row) costs one
 * multiplication per joint.
 */
import type { Field } from '../spatial/field';
import type { Coupling } from '../model/coupling';

/** The tree's q (withOffset: q = G y + q0), or its q̇ or q̈ (G ẏ), from the coupled ones. */
export function treeCoordinates<T>(
  F: Field<T>,
  c: Coupling,
  y: ArrayLike<T>,
  withOffset: boolean,
  lead = 0,
): T[] {
  const out: T[] = [];
  for (let k = 0; k < lead; k++) out.push(y[k]!);
  c.G.forEach((row, i) => {
    let s: T | undefined;
    row.forEach((g, j) => {
      if (g === 0) return;
      const term = g === 1 ? y[lead + j]! : F.mul(F.constant(g), y[lead + j]!);
      s = s === undefined ? term : F.add(s, term);
    });
    const o = withOffset ? c.offset[i]! : 0;
    if (o !== 0) s = s === undefined ? F.constant(o) : F.add(s, F.constant(o));
    out.push(s ?? F.zero);
  });
  return out;
}

/** Gᵀ τ: the tree's joint forces (and a floating base's wrench first) as the coupled ones. */
export function coupledForces<T>(F: Field<T>, c: Coupling, tau: readonly T[], lead = 0): T[] {
  const out = tau.slice(0, lead);
  for (let j = 0; j < c.m; j++) {
    let s: T = F.zero;
    c.G.forEach((row, i) => {
      const g = row[j]!;
      if (g !== 0) s = F.add(s, g === 1 ? tau[lead + i]! : F.mul(F.constant(g), tau[lead + i]!));
    });
    out.push(s);
  }
  return out;
}

/**
 * Gᵀ M G of the tree's M (N × N row-major, N = lead + n), as the coupled (lead + m)² matrix,
 * row-major: the columns M G first, then their rows by Gᵀ.
 */
export function coupledMatrix<T>(F: Field<T>, c: Coupling, M: readonly T[], lead = 0): T[] {
  const N = lead + c.n;
  const m = lead + c.m;
  // M G: column j of the coupled side is Σ_i G_ij (column lead + i of M)
  const MG: T[][] = Array.from({ length: N }, (_, r) =>
    treeColumnsTimesG(F, c, (k) => M[r * N + k]!, lead),
  );
  const out = new Array<T>(m * m);
  for (let j = 0; j < m; j++) {
    const col = coupledForces(
      F,
      c,
      MG.map((row) => row[j]!),
      lead,
    );
    for (let i = 0; i < m; i++) out[i * m + j] = col[i]!;
  }
  return out;
}

/** One row of M G from the row's entries `at(k)`, k < lead + n. */
function treeColumnsTimesG<T>(F: Field<T>, c: Coupling, at: (k: number) => T, lead: number): T[] {
  const out: T[] = [];
  for (let k = 0; k < lead; k++) out.push(at(k));
  for (let j = 0; j < c.m; j++) {
    let s: T = F.zero;
    c.G.forEach((row, i) => {
      const g = row[j]!;
      if (g !== 0) s = F.add(s, g === 1 ? at(lead + i) : F.mul(F.constant(g), at(lead + i)));
    });
    out.push(s);
  }
  return out;
}
