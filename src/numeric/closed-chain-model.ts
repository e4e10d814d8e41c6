/**
 * A closed chain as the simulation's model (issue 33 part 2): its motion in the actuated
 * joints q_a by the reduced equations M_a q̈_a = τ_a − h_a (closed-chain-dynamics.ts), each
 * evaluation closing the loops by Newton's method from the last pose, so that the loops stay
 * closed to Newton's tolerance (round-off: 10⁻¹⁵ of the robot's size) along the whole motion, whatever
 * the integrator; a loop the motion cannot close stops the simulation (SimulationError).
 * The passive joints' friction acts through Wᵀ (their Coulomb friction smoothed as the
 * simulation's, tanh(q̇/COULOMB_SPEED)); the actuated joints' is the simulation's own.
 */
import { choleskySolve } from './compiled-dynamics';
import { assemble, LoopClosureError, type ClosedChain } from './closed-chain';
import { reducedDynamics, type ReducedDynamics } from './closed-chain-dynamics';
import type { ForwardModel } from './forward-model';
import { potentialN } from './forward-model';
import { massMatrixN } from './newton-euler';
import { COULOMB_SPEED, SimulationError } from './simulate';

export interface ClosedChainModel extends ForwardModel {
  /** the tree's q (every joint) at the actuated joints' q_a, from the last pose */
  treeConfiguration(qa: ArrayLike<number>): number[];
}

export function closedChainModel(chain: ClosedChain): ClosedChainModel {
  const na = chain.active.length;
  let last: readonly number[] = chain.reference;
  const L = new Float64Array(na * na);
  const D = new Float64Array(na * na);
  const b = new Float64Array(na);
  const reduced = (qa: ArrayLike<number>, qda: ArrayLike<number>): ReducedDynamics => {
    try {
      const r = reducedDynamics(chain, qa, qda, last);
      last = r.q;
      return r;
    } catch (e) {
      if (e instanceof LoopClosureError) throw new SimulationError(e.message);
      throw e;
    }
  };
  /** h_a with the passive joints' friction, Wᵀ τ_f,p */
  const bias = (r: ReducedDynamics): number[] =>
    r.h.map((h, i) =>
      chain.passive.reduce((s, j) => {
        const l = chain.robot.links[j]!;
        const f = l.viscous * r.qd[j]! + l.coulomb * Math.tanh(r.qd[j]! / COULOMB_SPEED);
        return s + r.W[j]![i]! * f;
      }, h),
    );
  return {
    n: na,
    forward(qa, qda, tau, qdd) {
      const r = reduced(qa, qda);
      const h = bias(r);
      for (let i = 0; i < na; i++) {
        b[i] = tau[i]! - h[i]!;
        for (let k = 0; k < na; k++) D[i * na + k] = r.M[i]![k]!;
      }
      choleskySolve(D, na, L, b, qdd);
    },
    gravity(qa, G) {
      const r = reduced(qa, new Array<number>(na).fill(0));
      for (let i = 0; i < na; i++) G[i] = r.G[i]!;
    },
    evaluate(qa, qda, Dout, Cqd, G) {
      const r = reduced(qa, qda);
      const h = bias(r);
      for (let i = 0; i < na; i++) {
        for (let k = 0; k < na; k++) Dout[i * na + k] = r.M[i]![k]!;
        G[i] = r.G[i]!;
        Cqd[i] = h[i]! - r.G[i]!;
      }
    },
    energy(qa, qda) {
      const r = reduced(qa, qda);
      const M = massMatrixN(chain.robot, r.q);
      let kinetic = 0;
      M.forEach((row, i) => row.forEach((m, k) => (kinetic += 0.5 * r.qd[i]! * m * r.qd[k]!)));
      return { kinetic, potential: potentialN(chain.robot, r.q) };
    },
    treeConfiguration(qa) {
      try {
        return (last = assemble(chain, qa, last));
      } catch (e) {
        if (e instanceof LoopClosureError) throw new SimulationError(e.message);
        throw e;
      }
    },
  };
}
