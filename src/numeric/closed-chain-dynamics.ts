/**
 * A closed chain's dynamics in numbers (issue 33 part 2), from the tree's (M by composite
 * rigid bodies, h = C q̇ + G by Newton-Euler) and the loops' J_c, γ (closed-chain.ts):
 *
 *   constrained   [M  J_cᵀ; J_c  0] [q̈; −λ] = [τ − h; −γ − 2α J_c q̇ − β² Φ]
 *                 by M⁻¹'s Schur complement: (J_c M⁻¹ J_cᵀ) λ = rhs − J_c M⁻¹ (τ − h),
 *                 q̈ = M⁻¹ (τ − h + J_cᵀ λ); α, β ≥ 0 (1/s) Baumgarte's stabilization (1972),
 *                 0 for the exact equations;
 *   reduced       in the actuated joints, with q̇ = W q̇_a, q̈ = W q̈_a + w (closed-chain.ts):
 *                 M_a = Wᵀ M W,  h_a = Wᵀ (h + M w),  G_a = Wᵀ G,  τ_a = M_a q̈_a + h_a
 *                 (virtual work: J_c W = 0, so λ does no work along the mechanism's motion);
 *   inverse       the actuated torques for a motion of the actuated joints and the loops'
 *                 forces: τ_tree = M q̈ + h + τ_f at the whole q̈, τ_a = Wᵀ τ_tree, and from
 *                 the passive joints' rows (no torque there) J_pᵀ λ = τ_tree,p.
 *
 * λ is the wrench [f; m] the loop's cut joint applies to frame A's link at A's origin, base
 * axes (−λ on B's): M q̈ + h = τ + J_cᵀ λ with J_c = J_A − J_B. Featherstone (2008) §8.3-8.5;
 * Pinocchio's constraintDynamics.
 */
import { constrainedSolve, dot } from './constrained-solve';
import { coupledForces, coupledMatrix } from '../algorithms/coupled-dynamics';
import type { Coupling } from '../model/coupling';
import { numberField } from '../spatial/field';
import {
  closedChainState,
  loopDriftAt,
  loopsAt,
  LoopClosureError,
  perSize,
  type ClosedChain,
} from './closed-chain';
import { luSolveTransposed } from './lu';
import { frictionTorque, massMatrixN, rnea } from './newton-euler';

export interface Baumgarte {
  /** the velocity error's rate (1/s): −2α J_c q̇ */
  readonly alpha: number;
  /** the position error's (1/s): −β² Φ */
  readonly beta: number;
}

/** q̈ and λ of the tree held by its loops, for the joint torques τ (passive joints' 0). */
export function constrainedForward(
  chain: ClosedChain,
  q: ArrayLike<number>,
  qd: ArrayLike<number>,
  tau: ArrayLike<number>,
  stabilization: Baumgarte = { alpha: 0, beta: 0 },
): { qdd: number[]; lambda: number[] } {
  const n = chain.n;
  const qa = Array.from(q);
  const h = rnea(chain.robot, qa, Array.from(qd), new Array<number>(n).fill(0), true);
  const at = loopsAt(chain, q);
  const gamma = loopDriftAt(chain, at, qd);
  const { alpha, beta } = stabilization;
  const a = at.J.map((row, i) => -gamma[i]! - 2 * alpha * dot(row, qd) - beta * beta * at.phi[i]!);
  const s = constrainedSolve(massMatrixN(chain.robot, qa), h, tau, at.J, a);
  if ('singular' in s)
    throw new LoopClosureError(
      s.singular === 'M'
        ? 'M is not positive definite (a massless link?): no M⁻¹'
        : 'the loops are singular here (J_c M⁻¹ J_cᵀ is not positive definite): the mechanism is at a singular pose',
    );
  return s;
}

export interface ReducedDynamics {
  /** the tree's state */
  readonly q: number[];
  readonly qd: number[];
  /** W = ∂q/∂q_a */
  readonly W: number[][];
  /** in the actuated joints: M_a, h_a = C_a q̇_a + G_a, G_a */
  readonly M: number[][];
  readonly h: number[];
  readonly G: number[];
}

/** The equations in the actuated joints at (q_a, q̇_a), from the tree's q `guess`. */
export function reducedDynamics(
  chain: ClosedChain,
  qa: ArrayLike<number>,
  qda: ArrayLike<number>,
  guess?: ArrayLike<number>,
): ReducedDynamics {
  const na = chain.active.length;
  const s = closedChainState(chain, qa, qda, new Array<number>(na).fill(0), guess);
  const n = chain.n;
  const zero = new Array<number>(n).fill(0);
  const M = massMatrixN(chain.robot, s.q);
  const Mw = M.map((row) => dot(row, s.qdd!)); // M w (w = q̈ at q̈_a = 0)
  const hTree = rnea(chain.robot, s.q, s.qd, zero, true);
  const GTree = rnea(chain.robot, s.q, zero, zero, true);
  // Wᵀ M W, Wᵀ h: the products of a coupling q̇ = G ẏ with G = W (algorithms/coupled-dynamics.ts)
  const c = velocityCoupling(s.W);
  const Ma = coupledMatrix(numberField, c, M.flat());
  return {
    q: s.q,
    qd: s.qd,
    W: s.W,
    M: Array.from({ length: na }, (_, a) => Ma.slice(a * na, (a + 1) * na)),
    h: coupledForces(
      numberField,
      c,
      hTree.map((x, i) => x + Mw[i]!),
    ),
    G: coupledForces(numberField, c, GTree),
  };
}

export interface ClosedChainInverse {
  /** the actuated joints' torques (friction of every joint included, as τ) */
  readonly tau: number[];
  /** each imposed row's force (closed-chain.ts rows) */
  readonly lambda: number[];
  /** the tree's motion */
  readonly q: number[];
  readonly qd: number[];
  readonly qdd: number[];
}

/** The torques that move the actuated joints at (q_a, q̇_a, q̈_a), and the loops' forces. */
export function closedChainInverse(
  chain: ClosedChain,
  qa: ArrayLike<number>,
  qda: ArrayLike<number>,
  qdda: ArrayLike<number>,
  guess?: ArrayLike<number>,
): ClosedChainInverse {
  const s = closedChainState(chain, qa, qda, qdda, guess);
  const f = frictionTorque(chain.robot, s.qd);
  const tree = rnea(chain.robot, s.q, s.qd, s.qdd!, true).map((t, i) => t + f[i]!);
  // J_pᵀ λ = τ_p; the factor is of J_p with its linear rows per unit of size (D J_p)
  const scaled = luSolveTransposed(
    s.factor,
    chain.passive.map((j) => tree[j]!),
  );
  return {
    tau: coupledForces(numberField, velocityCoupling(s.W), tree),
    lambda: scaled.map((x, i) => perSize(chain, i, x)),
    q: s.q,
    qd: s.qd,
    qdd: s.qdd!,
  };
}

/** W = ∂q/∂q_a as a coupling's G (q̇ = W q̇_a), for its projections Wᵀ τ and Wᵀ M W. */
export function velocityCoupling(W: readonly (readonly number[])[]): Coupling {
  return { n: W.length, m: W[0]?.length ?? 0, G: W, offset: new Array<number>(W.length).fill(0) };
}
