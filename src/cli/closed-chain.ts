/**
 * The command line's closed chains (issue 33 part 2): eval and simulate of a robot with
 * `loops`, in its actuated joints q_a (numeric/closed-chain.ts). The commands not written for
 * loops refuse such a robot (robot/loop-support.ts) rather than answer for its open tree.
 */
import {
  closedChainOf,
  LoopClosureError,
  loopError,
  type ClosedChain,
} from '../numeric/closed-chain';
import { closedChainInverse, reducedDynamics } from '../numeric/closed-chain-dynamics';
import type { RobotModel } from '../robot/types';
import { CliError } from './errors';
import type { Io } from './main';
import type { EvalState } from './states';

/** The robot's closed chain, its notes said once on standard error. */
export function closedChainForCli(robot: RobotModel, io: Io): ClosedChain | undefined {
  const chain = closedChainOf(robot);
  for (const note of chain?.notes ?? []) io.err(`dynagen: note: ${note}\n`);
  return chain;
}

/** One sentence: what the states' values are. */
export function closedChainCoordinates(chain: ClosedChain): string {
  const names = chain.active.map((j) => {
    const name = chain.model.links[j]!.name;
    return name ? `${j + 1} ("${name}")` : `${j + 1}`;
  });
  return `the closed chain has ${chain.active.length} actuated ${chain.active.length === 1 ? 'joint' : 'joints'} (${names.join(', ')}), one value each; the loops give the ${chain.passive.length} passive ones`;
}

/**
 * eval of a closed chain, each state (q_a, q̇_a, q̈_a) from the last state's pose (a state far
 * from it is reached along a path, so that the mechanism keeps its branch): τ_a, M_a, G_a and
 * C_a q̇_a in the actuated joints, and the tree's assembled q, q̇, q̈, the loops' forces λ
 * (per imposed row) and the closure error.
 */
export function evalClosedChain(chain: ClosedChain, states: readonly EvalState[]) {
  let guess: readonly number[] = chain.reference;
  return states.map((s, k) => {
    try {
      const inv = closedChainInverse(chain, s.q, s.qd!, s.qdd!, guess);
      guess = inv.q;
      const r = reducedDynamics(chain, s.q, s.qd!, guess);
      const err = loopError(chain, inv.q);
      return {
        tau: inv.tau,
        M: r.M,
        G: r.G,
        Cqd: r.h.map((h, i) => h - r.G[i]!),
        closedChain: {
          q: inv.q,
          qd: inv.qd,
          qdd: inv.qdd,
          lambda: inv.lambda,
          rows: chain.rows.map((x) => ({ loop: chain.model.loops![x.loop]!.name, row: x.row })),
          loopError: err,
        },
      };
    } catch (e) {
      if (e instanceof LoopClosureError) throw new CliError(`states[${k}]: ${e.message}`);
      throw e;
    }
  });
}
