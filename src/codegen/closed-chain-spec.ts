/**
 * A closed chain's generated kernels as plain data for the simulation and the page (issue 33
 * part 2): loop-functions.ts's loop_residual, loop_jacobian and constrained_fd, and the tree's
 * G, with the robot's numbers substituted and its joints' friction left out (the simulation
 * applies friction itself), each one straight-line JavaScript function of numbers and
 * indices only (as frame-spec.ts's), instantiated by numeric/closed-chain-kernel.ts.
 */
import type { LoopRow } from '../numeric/closed-chain';
import type { ClosedChainKernelSpec, ClosedChainSpec } from '../numeric/closed-chain-kernel';
import { closedChainOf } from '../numeric/closed-chain';
import type { ExprNode } from '../robot/expr';
import { substituteValues } from '../robot/substitute-values';
import type { RobotModel } from '../robot/types';
import { rebuild } from './dag';
import { generatedFunctions } from './functions';
import { JS_SYNTAX } from './languages';
import { loopUnits } from './loop-functions';
import { straightLine } from './straight-line';
import type { Node } from './dag';

const ZERO: { source: string; expr: ExprNode } = { source: '0', expr: { k: 'num', text: '0' } };

export function closedChainSpec(
  model: RobotModel,
  rows: readonly LoopRow[],
): ClosedChainKernelSpec {
  const numeric = substituteValues(model);
  const frictionless: RobotModel = {
    ...numeric,
    links: numeric.links.map((l) => ({ ...l, friction: { viscous: ZERO, coulomb: ZERO } })),
  };
  const built = generatedFunctions(frictionless, ['tau', 'M']);
  const { dag } = built;
  const [residual, jacobian, fd] = loopUnits(
    dag,
    built.robot,
    frictionless,
    rows,
    ['loop_residual', 'loop_jacobian', 'constrained_fd'],
    { tau: built.outputs.tau, M: built.outputs.M },
  );
  const G = rebuild(dag, built.outputs.tau, (x) =>
    x.array === 'qd' || x.array === 'qdd' ? dag.zero : x,
  );
  const fn = (args: string, outs: readonly (readonly [string, readonly Node[]])[]) => {
    const code = straightLine(
      outs.flatMap(([, r]) => r),
      JS_SYNTAX,
    );
    const lines: string[] = [];
    let k = 0;
    for (const [name, r] of outs)
      for (let i = 0; i < r.length; i++) lines.push(`${name}[${i}] = ${code.results[k++]};`);
    return `'use strict';\nreturn function (${args}) {\n${code.temps.map(([t, e]) => `const ${t} = ${e};`).join('\n')}\n${lines.join('\n')}\n};`;
  };
  const phi = residual!.outs[0]!.roots;
  return {
    n: model.links.length,
    rows: rows.length,
    residualRows: phi.length,
    loops: fn('q, phi, Jc', [
      ['phi', phi],
      ['Jc', jacobian!.outs[0]!.roots],
    ]),
    dynamics: fn('q, qd, tau, gains, qdd, lambda, pivots', [
      ['qdd', fd!.outs[0]!.roots],
      ['lambda', fd!.outs[1]!.roots],
      ['pivots', fd!.check!.roots],
    ]),
    gravity: fn('q, G', [['G', G]]),
  };
}

/** A closed chain's simulation for the page's worker (numeric/closed-chain-model.ts). */
export function closedChainSimulationSpec(model: RobotModel): ClosedChainSpec {
  const chain = closedChainOf(model)!;
  const kernel = closedChainSpec(model, chain.rows);
  return {
    kind: 'closed-chain',
    n: chain.active.length,
    source: kernel.loops + kernel.dynamics,
    model,
    kernel,
  };
}
