/**
 * The equations in a chain's absolute angles (Part 3 of the real-robots issue). Along a
 * chain of parallel revolute axes a … e (robot-polys.ts parallelGroups) the canonical
 * variables are already sin φ_k, cos φ_k of the absolute angles φ_k = q_a + … + q_k; every
 * other joint keeps φ_k = q_k. That is a constant linear change of coordinates φ = A q,
 * A lower-triangular with A_kj = 1 for a ≤ j ≤ k in a chain, and A⁻¹ bidiagonal:
 * q_k = φ_k − φ_{k−1} inside a chain.
 *
 * In φ the equations of a chain are small: coordinate φ_k alone (the others held) turns
 * link k about axis k and translates the links after it (q_k += δ, q_{k+1} −= δ), so
 *   D_φ = A⁻ᵀ D_q A⁻¹,   D_φ,kl = Σ_{i ≥ max(k, l)} ⟨S^φ_i,k, I_i S^φ_i,l⟩
 * with the φ-columns of link i's Jacobian S^φ_i,k = S_i,k − S_i,k+1 (k + 1 in k's chain
 * and ≤ i) or S_i,k, a term or two each; for a planar arm (k < l, link l's centre of mass
 * at s_l from its joint) D_φ,kl = l_k (l_l Σ_{i>l} m_i + m_l s_l) cos(φ_l − φ_k): O(n)
 * terms, where D_q,kl has O(n³). With ∂/∂φ_k acting
 * on φ_k's own pair only, the Christoffel symbols and G = ∂V/∂φ follow as in q, and
 * everything maps back exactly (A is constant; Christoffel symbols of the first kind
 * are covariant in each index):
 *   D_q = Aᵀ D_φ A,   c_q,ijk = Σ_{a,b,c} A_ai A_bj A_ck c_φ,abc,   G_q = Aᵀ G_φ,
 *   τ_q = Aᵀ τ_φ (+ the joints' friction, which acts on q),
 * where applying Aᵀ along an index is a sum over the chain's later joints:
 * (Aᵀ x)_i = x_i + (Aᵀ x)_{i+1} while joint i + 1 continues i's chain.
 */
import { Poly } from '../cas/poly';
import { christoffelSymbols } from './christoffel';
import { kineticPairing, type SpatialInertia } from './composite-inertia';
import type { JointSymbols } from './joint';
import type { LinkJacobians } from './link-jacobians';
import { tick, type RunControl } from './progress';
import type { RobotPolys } from './robot-polys';
import { vadd, vscale, type Vec3 } from './vec';

/** The closed form in the absolute angles φ (0-based indices, as in derive.ts). */
export interface AbsoluteForm {
  /**
   * chain[k]: the joints (0-based) whose angles φ_k sums, [k] for a joint outside any
   * chain of parallel axes or first in one.
   */
  readonly chain: readonly (readonly number[])[];
  /** continues[k]: joint k + 1 continues joint k's chain (φ_{k+1} = φ_k + q_{k+1}). */
  readonly continues: readonly boolean[];
  /** D_φ = A⁻ᵀ D_q A⁻¹ */
  readonly D: readonly (readonly Poly[])[];
  /** c_φ[k][l][m], symmetric in l, m */
  readonly christoffel: readonly (readonly (readonly Poly[])[])[];
  /** G_φ = ∂V/∂φ */
  readonly G: readonly Poly[];
}

/** The chains' structure: chain[k] and continues[k] of AbsoluteForm. */
export type Chains = Pick<AbsoluteForm, 'chain' | 'continues'>;

/** The chains of a robot's parallel axes (robot-polys.ts parallelGroups). */
export function absoluteChains(robot: RobotPolys): Chains {
  const groups = robot.parallel;
  const chain = groups.map((start, k) =>
    Array.from({ length: k - (start ?? k) + 1 }, (_, j) => (start ?? k) + j),
  );
  const continues = groups.map((_, k) => groups[k + 1] !== undefined);
  return { chain, continues };
}

/** ∂/∂φ_k: on φ_k's own variables only (a joint's dRules also reach its chain's later φ). */
function ownRules(joint: JointSymbols): ReadonlyMap<number, Poly> {
  if (joint.trig) {
    const [s] = joint.trig.sin.variables();
    const [c] = joint.trig.cos.variables();
    return new Map([
      [s!, joint.trig.cos],
      [c!, joint.trig.sin.neg()],
    ]);
  }
  return new Map([[joint.positionVars[0]!, Poly.ONE]]);
}

const vsub = (a: Vec3, b: Vec3): Vec3 => vadd(a, vscale(b, Poly.ONE.neg()));

/**
 * D_φ, the Christoffel symbols and G in φ. `V` is the potential energy (derive.ts), `prune`
 * drops negligible floating-point terms as derive does for D and G.
 */
export function absoluteForm(
  robot: RobotPolys,
  { chain, continues }: Chains,
  J: LinkJacobians,
  V: Poly,
  prune: (p: Poly) => Poly,
  control?: RunControl,
): AbsoluteForm {
  const n = robot.n;
  // φ-columns of link i's Jacobian (frame i): S_i,k − S_i,k+1 when k + 1 continues k's chain
  const column = (i: number, k: number): [Vec3, Vec3] =>
    continues[k] && k + 1 <= i
      ? [vsub(J.W[i]![k]!, J.W[i]![k + 1]!), vsub(J.V[i]![k]!, J.V[i]![k + 1]!)]
      : [J.W[i]![k]!, J.V[i]![k]!];
  const cols = Array.from({ length: n }, (_, i) =>
    Array.from({ length: i + 1 }, (_, k) => column(i, k)),
  );
  const bodies: SpatialInertia[] = robot.links.map((l) => ({
    M: l.mass,
    h: l.firstMoment,
    J: l.inertiaOrigin,
  }));
  const D: Poly[][] = Array.from({ length: n }, () => new Array<Poly>(n));
  for (let l = 0; l < n; l++) {
    tick(control, 'inertia', l, n);
    for (let k = 0; k <= l; k++) {
      const parts: Poly[] = [];
      for (let i = l; i < n; i++) {
        const [wk, vk] = cols[i]![k]!;
        const [wl, vl] = cols[i]![l]!;
        parts.push(kineticPairing(wk, vk, bodies[i]!, wl, vl));
      }
      D[k]![l] = D[l]![k] = Poly.sum(parts);
    }
  }
  // actuators: ½ Ia_j q̇_j² with q̇_j = φ̇_j − φ̇_{j−1} inside a chain
  for (let j = 0; j < n; j++) {
    const Ia = robot.links[j]!.Ia;
    if (Ia.isZero()) continue;
    D[j]![j] = D[j]![j]!.add(Ia);
    if (j > 0 && continues[j - 1]) {
      D[j - 1]![j - 1] = D[j - 1]![j - 1]!.add(Ia);
      D[j - 1]![j] = D[j]![j - 1] = D[j]![j - 1]!.sub(Ia);
    }
  }
  for (let k = 0; k < n; k++) for (let l = k; l < n; l++) D[k]![l] = D[l]![k] = prune(D[k]![l]!);
  const rules = robot.links.map((l) => ownRules(l.joint));
  // ∂D_φ,kl/∂φ_m = 0 for m < min(k, l): φ_m alone moves links m + 1 … rigidly (a turn, or a
  // translation inside a chain), and with them both motions and every inertia D_φ,kl pairs
  const dD: Poly[][][] = [];
  for (let m = 0; m < n; m++) {
    tick(control, 'christoffel', m, 2 * n);
    const rows: Poly[][] = Array.from({ length: n }, () => new Array<Poly>(n));
    for (let k = 0; k < n; k++)
      for (let l = k; l < n; l++)
        rows[k]![l] = rows[l]![k] = m < k ? Poly.ZERO : D[k]![l]!.derivative(rules[m]!);
    dD.push(rows);
  }
  const christoffel = christoffelSymbols(dD);
  const G = rules.map((r) => prune(V.derivative(r)));
  return { chain, continues, D, christoffel, G };
}

/** (Aᵀ x)_i = x_i + (Aᵀ x)_{i+1} while joint i + 1 continues i's chain, along one index. */
export function chainSums<T>(
  xs: readonly T[],
  continues: readonly boolean[],
  add: (a: T, b: T) => T,
): T[] {
  const out = xs.slice();
  for (let i = xs.length - 2; i >= 0; i--) if (continues[i]) out[i] = add(out[i]!, out[i + 1]!);
  return out;
}

/** (A x)_k = x_k + (A x)_{k−1} while joint k continues k − 1's chain: φ̇ = A q̇. */
export function chainPrefixSums(xs: ArrayLike<number>, continues: readonly boolean[]): number[] {
  const out = Array.from(xs);
  for (let k = 1; k < out.length; k++) if (continues[k - 1]) out[k] = out[k]! + out[k - 1]!;
  return out;
}

const addPolys = (a: Poly, b: Poly) => a.add(b);

/** D_q = Aᵀ D_φ A, c_q = c_φ with Aᵀ along each index, G_q = Aᵀ G_φ: exact. */
export function inJointCoordinates(f: AbsoluteForm): {
  D: Poly[][];
  christoffel: Poly[][][];
  G: Poly[];
} {
  const c = f.continues;
  const rows = (m: readonly (readonly Poly[])[]) =>
    chainSums(
      m.map((r) => chainSums(r, c, addPolys)),
      c,
      (a, b) => a.map((x, j) => x.add(b[j]!)),
    );
  const D = rows(f.D);
  const inner = f.christoffel.map((ci) => rows(ci));
  const christoffel = chainSums(inner, c, (a, b) =>
    a.map((r, j) => r.map((x, k) => x.add(b[j]![k]!))),
  );
  return { D, christoffel, G: chainSums(f.G, c, addPolys) };
}
