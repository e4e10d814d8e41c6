/**
 * The derivation step by step (issue 24), in the 1988 paper's order (its figure 2) and
 * notation, with 0-based indices as everywhere in the package (joint i is q_{i+1}):
 *
 *   ⁱ⁻¹A_i                                   the link transforms              (2.1)
 *   ⁰T_i = ⁰T_parent(i) ⁱ⁻¹A_i                 on a chain A_1 ⋯ A_i             (2.2)
 *   U_ij = ∂⁰T_i/∂q_j   (0 for j > i),   U_ijk = ∂U_ij/∂q_k
 *   J_i                                      the pseudo-inertia matrix        (2.9)
 *   D_ik = Σ_{p ≥ max(i,k)} Tr(U_pk J_p U_piᵀ)  (+ Ia_i when i = k)            (2.6)
 *   H_ikm = Σ_{p ≥ max(i,k,m)} Tr(U_pkm J_p U_piᵀ)                            (2.7)
 *   G_i = −Σ_{p ≥ i} m_p G_rᵀ U_pi r_p                                         (2.8)
 *   F_i = Σ_k D_ik q̈_k + Σ_k Σ_m H_ikm q̇_k q̇_m + G_i                          (2.5)
 *
 * (The paper prints (2.7) with the indices of the two derivatives swapped and the sums'
 * lower limits as max(i, j, k); docs/paper-errata.md.) Every term of every sum is kept,
 * the zero ones too, as a student writes them; the totals are the Equations panel's
 * entries (the energy route gives the same canonical polynomials, tested). Each quantity is
 * built when first asked for and kept, so a page can show one link at a time.
 *
 * For the modified DH convention (Craig) and URDF joints, ⁱ⁻¹A_i is that convention's
 * transform (robot-polys.ts); the formulas are the same.
 */
import { withoutNegligible } from '../cas/negligible';
import { dot, Poly } from '../cas/poly';
import { withTermBudget, budgetStage } from '../cas/term-budget';
import type { Derivation } from './derive';
import { asRows, differentiate, traceProduct, timesJ, type Rows3x4 } from './lagrange-euler';
import { pseudoInertia } from './robot-polys';
import type { Transform } from './vec';

/** A 4×4 matrix of polynomials, by rows. */
export type Matrix4 = readonly (readonly Poly[])[];

/** One sum of the paper: its terms, one per link p, and the collected entry. */
export interface SumStep {
  readonly terms: readonly { readonly p: number; readonly entry: Poly }[];
  /** + Ia_i on D's diagonal, when the joint has an actuator inertia */
  readonly actuator?: Poly;
  readonly total: Poly;
}

const ZERO_ROW: readonly Poly[] = [Poly.ZERO, Poly.ZERO, Poly.ZERO, Poly.ZERO];
const LAST_ROW: readonly Poly[] = [Poly.ZERO, Poly.ZERO, Poly.ZERO, Poly.ONE];

function transformMatrix(T: Transform): Matrix4 {
  return [...asRows(T), LAST_ROW];
}

/** The steps of one derivation; every quantity made on first use, within the term budget. */
export class LagrangeEulerSteps {
  readonly n: number;
  private readonly rows: Rows3x4[];
  private readonly J: Poly[][][];
  private readonly u = new Map<string, Rows3x4>();
  private readonly uj = new Map<string, Rows3x4>();
  private readonly sums = new Map<string, SumStep>();
  /** ancestors[i]: the joints whose q moves link i (i itself included) */
  private readonly ancestors: ReadonlySet<number>[];

  constructor(
    private readonly d: Derivation,
    private readonly maxTerms: number,
  ) {
    this.n = d.n;
    this.rows = d.T0.map(asRows);
    this.J = d.robot.links.map(pseudoInertia);
    const parents = d.robot.parents;
    this.ancestors = [];
    for (let i = 0; i < this.n; i++) {
      const s = new Set<number>([i]);
      for (let p = parents[i]!; p >= 0; p = parents[p]!) s.add(p);
      this.ancestors.push(s);
    }
  }

  /** ⁱ⁻¹A_i (for a tree, from the parent's frame) */
  A(i: number): Matrix4 {
    return transformMatrix(this.d.robot.links[i]!.A);
  }

  /** ⁰T_i */
  T(i: number): Matrix4 {
    return [...this.rows[i]!, LAST_ROW];
  }

  /** J_i, the pseudo-inertia matrix (2.9) */
  pseudoInertia(i: number): Matrix4 {
    return this.J[i]!;
  }

  /** U_ij = ∂⁰T_i/∂q_j; undefined for j > i (zero, not printed) */
  U(i: number, j: number): Matrix4 | undefined {
    if (j > i) return undefined;
    return [...this.uRows(i, j), ZERO_ROW];
  }

  /**
   * U_ijk = ∂U_ij/∂q_k = ∂²⁰T_i/∂q_j∂q_k, the second derivatives (2.7) needs; symmetric in
   * j and k, so given for j ≤ k ≤ i only (undefined otherwise).
   */
  U2(i: number, j: number, k: number): Matrix4 | undefined {
    if (j > k || k > i) return undefined;
    return [...this.uRows(i, j, k), ZERO_ROW];
  }

  /** D_ik as the sum (2.6) over p ≥ max(i, k), plus Ia_i on the diagonal. */
  D(i: number, k: number): SumStep {
    const [a, b] = i <= k ? [i, k] : [k, i];
    return this.sum(`D${a},${b}`, () => {
      const terms = this.links(Math.max(i, k)).map((p) => ({
        p,
        entry: traceProduct(this.uRows(p, k), this.ujRows(p, i)),
      }));
      const Ia = this.d.robot.links[i]!.Ia;
      const actuator = i === k && !Ia.isZero() ? Ia : undefined;
      return { terms, ...(actuator ? { actuator } : {}) };
    });
  }

  /** H_ikm as the sum (2.7) over p ≥ max(i, k, m): the Christoffel symbol c_ikm. */
  H(i: number, k: number, m: number): SumStep {
    const [a, b] = k <= m ? [k, m] : [m, k];
    return this.sum(`H${i},${a},${b}`, () => ({
      terms: this.links(Math.max(i, a, b)).map((p) => ({
        p,
        entry: traceProduct(this.uRows(p, a, b), this.ujRows(p, i)),
      })),
    }));
  }

  /** G_i as the sum (2.8) over p ≥ i: −m_p G_rᵀ U_pi r_p, with m_p r_p the first moments. */
  G(i: number): SumStep {
    return this.sum(`G${i}`, () => ({
      terms: this.links(i).map((p) => {
        const link = this.d.robot.links[p]!;
        const mr = [...link.firstMoment, link.mass];
        const Ur = this.uRows(p, i).map((row) => dot(row, mr));
        return { p, entry: dot(this.d.robot.gravity, Ur).neg() };
      }),
    }));
  }

  /** p = from … n − 1: the links of the paper's sums (a tree's other branches give zeros). */
  private links(from: number): number[] {
    return Array.from({ length: this.n - from }, (_, k) => from + k);
  }

  private sum(key: string, build: () => { terms: SumStep['terms']; actuator?: Poly }): SumStep {
    let s = this.sums.get(key);
    if (!s) {
      const built = this.budgeted(key, build);
      let total = Poly.sum(built.terms.map((t) => t.entry));
      if (built.actuator) total = total.add(built.actuator);
      // as the derivation does with measured coefficients (cas/negligible.ts)
      total = withoutNegligible(total);
      s = {
        terms: built.terms,
        ...(built.actuator ? { actuator: built.actuator } : {}),
        total,
      };
      this.sums.set(key, s);
    }
    return s;
  }

  private budgeted<T>(stage: string, build: () => T): T {
    return withTermBudget(this.maxTerms, () => {
      budgetStage(`the derivation steps (${stage})`);
      return build();
    });
  }

  /** U_ij's top three rows, or U_ijk's with k: zero unless j (and k) move link i. */
  private uRows(i: number, j: number, k?: number): Rows3x4 {
    const key = k === undefined ? `${i},${j}` : `${i},${Math.min(j, k)},${Math.max(j, k)}`;
    let u = this.u.get(key);
    if (!u) {
      const rules = (x: number) => this.d.robot.links[x]!.joint.dRules;
      u = this.budgeted(`U${key}`, () =>
        k === undefined
          ? differentiate(this.rows[i]!, rules(j))
          : differentiate(this.uRows(i, Math.min(j, k)), rules(Math.max(j, k))),
      );
      this.u.set(key, u);
    }
    return u;
  }

  /** U_pi J_p, the right factor of every trace with link p. */
  private ujRows(p: number, i: number): Rows3x4 {
    const key = `${p},${i}`;
    let v = this.uj.get(key);
    if (!v) {
      v = this.budgeted(`U${key} J${p}`, () => timesJ(this.uRows(p, i), this.J[p]!));
      this.uj.set(key, v);
    }
    return v;
  }

  /** Whether joint j moves link i (U_ij can be nonzero). */
  moves(j: number, i: number): boolean {
    return this.ancestors[i]!.has(j);
  }
}
