/**
 * A closed chain as the simulation's model (issue 33 part 2): its motion in the actuated
 * joints q_a. Each evaluation closes the loops by Newton's method from the last pose
 * (closed-chain.ts), so that they stay closed to round-off (10⁻¹⁵ of the robot's size) along
 * the whole motion, whatever the integrator, and a motion the loops cannot follow stops the
 * simulation (SimulationError). Then, on that consistent state (q, q̇ = W q̇_a):
 *
 *   with the generated kernel (closed-chain-kernel.ts, what `simulate` and the page use): the
 *     constrained equations [M J_cᵀ; J_c 0] [q̈; −λ] = [τ − h; −γ] of every joint, of which
 *     q̈_a is the actuated joints' part, and G_a = Wᵀ G (= G_a + W_pᵀ G_p by one solve);
 *   without: the reduced equations M_a q̈_a = τ_a − h_a in numbers (closed-chain-dynamics.ts),
 *     the reference.
 *
 * The two agree to round-off on a closed chain (J_c W = 0; tests/numeric/closed-chain-
 * simulation.test.ts). M_a, C_a q̇_a and the energy (stops, the implicit friction step, the
 * trajectory's energy) are the numbers' in both. The passive joints' friction acts on them
 * (their torque −τ_f,p, Coulomb's smoothed as the simulation's, tanh(q̇/COULOMB_SPEED)); the
 * actuated joints' is the simulation's own.
 */
import { choleskySolve } from './compiled-dynamics';
import { coupledForces } from '../algorithms/coupled-dynamics';
import { numberField } from '../spatial/field';
import {
  assemble,
  closedChainOf,
  closedChainState,
  followingFactor,
  LoopClosureError,
  perSize,
  solvePassive,
  type ClosedChain,
} from './closed-chain';
import { reducedDynamics, velocityCoupling, type ReducedDynamics } from './closed-chain-dynamics';
import {
  instantiateClosedChainKernel,
  type ClosedChainKernel,
  type ClosedChainSpec,
} from './closed-chain-kernel';
import type { CompiledDynamics } from './compiled-dynamics';
import type { ForwardModel } from './forward-model';
import { potentialN } from './forward-model';
import { luSolveTransposed, type LU } from './lu';
import { massMatrixN } from './newton-euler';
import { COULOMB_SPEED, SimulationError } from './simulate';

export interface ClosedChainModel extends ForwardModel {
  /** the tree's q (every joint) at the actuated joints' q_a, from the last pose */
  treeConfiguration(qa: ArrayLike<number>): number[];
}

/** A LoopClosureError as the simulation's error (the simulation stops saying why). */
function simulating<T>(work: () => T): T {
  try {
    return work();
  } catch (e) {
    if (e instanceof LoopClosureError) throw new SimulationError(e.message);
    throw e;
  }
}

export function closedChainModel(chain: ClosedChain, kernel?: ClosedChainKernel): ClosedChainModel {
  const na = chain.active.length;
  const n = chain.n;
  let last: readonly number[] = chain.reference;
  const L = new Float64Array(na * na);
  const D = new Float64Array(na * na);
  const b = new Float64Array(na);
  const friction = (j: number, v: number) => {
    const l = chain.robot.links[j]!;
    return l.viscous * v + l.coulomb * Math.tanh(v / COULOMB_SPEED);
  };
  const reduced = (qa: ArrayLike<number>, qda: ArrayLike<number>): ReducedDynamics =>
    simulating(() => {
      const r = reducedDynamics(chain, qa, qda, last);
      last = r.q;
      return r;
    });
  /** h_a with the passive joints' friction, Wᵀ τ_f,p */
  const bias = (r: ReducedDynamics): number[] => {
    const f = r.qd.map((v, j) => (chain.active.includes(j) ? 0 : friction(j, v)));
    const Wf = coupledForces(numberField, velocityCoupling(r.W), f);
    return r.h.map((h, i) => h + Wf[i]!);
  };
  // the kernel's route: the closed pose, J_p's factor and J_c there
  // (kept for the same q_a: the simulation asks for G, then q̈, at each stage)
  let pose: { qa: number[]; q: number[]; J: readonly (readonly number[])[]; f: LU } | undefined;
  const closed = (qa: ArrayLike<number>) => {
    if (pose && pose.qa.every((x, i) => x === qa[i])) return pose;
    const q = assemble(chain, qa, last, kernel!.loops);
    last = q;
    const { J } = kernel!.loops.at(q, true);
    return (pose = { qa: Array.from(qa), q, J, f: followingFactor(chain, J) });
  };
  const qd = new Float64Array(n);
  const tau = new Float64Array(n);
  const qdd = new Float64Array(n);
  const lambda = new Float64Array(chain.rows.length);
  const G = new Float64Array(n);
  const gains = [0, 0] as const;
  return {
    n: na,
    forward(qa, qda, tauA, out) {
      if (!kernel) {
        const r = reduced(qa, qda);
        const h = bias(r);
        for (let i = 0; i < na; i++) {
          b[i] = tauA[i]! - h[i]!;
          for (let k = 0; k < na; k++) D[i * na + k] = r.M[i]![k]!;
        }
        choleskySolve(D, na, L, b, out);
        return;
      }
      simulating(() => {
        const { q, J, f } = closed(qa);
        // q̇_p = −J_p⁻¹ J_a q̇_a
        chain.active.forEach((j, i) => (qd[j] = qda[i]!));
        const vp = solvePassive(
          chain,
          f,
          J.map((row) => -chain.active.reduce((s, j, i) => s + row[j]! * qda[i]!, 0)),
        );
        chain.passive.forEach((j, c) => (qd[j] = vp[c]!));
        chain.active.forEach((j, i) => (tau[j] = tauA[i]!));
        chain.passive.forEach((j) => (tau[j] = -friction(j, qd[j]!)));
        kernel.dynamics(q, qd, tau, gains, qdd, lambda);
        chain.active.forEach((j, i) => (out[i] = qdd[j]!));
      });
    },
    gravity(qa, out) {
      if (!kernel) {
        const r = reduced(qa, new Array<number>(na).fill(0));
        for (let i = 0; i < na; i++) out[i] = r.G[i]!;
        return;
      }
      simulating(() => {
        const { q, J, f } = closed(qa);
        kernel.gravity(q, G);
        // Wᵀ G = G_a − J_aᵀ J_p⁻ᵀ G_p (the factor is of D J_p, D: 1/size on the linear rows)
        const y = luSolveTransposed(
          f,
          chain.passive.map((j) => G[j]!),
        ).map((x, i) => perSize(chain, i, x));
        chain.active.forEach((j, i) => {
          out[i] = J.reduce((s, row, k) => s - row[j]! * y[k]!, G[j]!);
        });
      });
    },
    evaluate(qa, qda, Dout, Cqd, Gout) {
      const r = reduced(qa, qda);
      const h = bias(r);
      for (let i = 0; i < na; i++) {
        for (let k = 0; k < na; k++) Dout[i * na + k] = r.M[i]![k]!;
        Gout[i] = r.G[i]!;
        Cqd[i] = h[i]! - r.G[i]!;
      }
    },
    energy(qa, qda) {
      // (the pose and its velocities: the reduced equations are not needed)
      const r = simulating(() => closedChainState(chain, qa, qda, undefined, last));
      last = r.q;
      const M = massMatrixN(chain.robot, r.q);
      let kinetic = 0;
      M.forEach((row, i) => row.forEach((m, k) => (kinetic += 0.5 * r.qd[i]! * m * r.qd[k]!)));
      return { kinetic, potential: potentialN(chain.robot, r.q) };
    },
    treeConfiguration(qa) {
      return simulating(() => (last = assemble(chain, qa, last, kernel?.loops)));
    },
  };
}

/** A closed chain's simulation spec instantiated (the page's worker; compiled-dynamics.ts). */
export function instantiateClosedChain(spec: ClosedChainSpec): CompiledDynamics {
  const chain = closedChainOf(spec.model)!;
  return {
    ...closedChainModel(chain, instantiateClosedChainKernel(chain, spec.kernel)),
    generated: true,
  };
}
