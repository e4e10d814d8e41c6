/**
 * Generated code for closed chains (issue 33 part 2): the loops of algorithms/loop-constraints.ts
 * and the constrained dynamics of numeric/closed-chain-dynamics.ts on DAG nodes, for the rows
 * the loops impose (numeric/closed-chain.ts decides them once, at q = 0):
 *
 *   loop_residual(q, p) → phi (every row of every loop: 3 or 6 each)   0 when closed
 *   loop_jacobian(q, p) → Jc (r × n)                                   J_A − J_B, base axes
 *   loop_drift(q, qd, p) → gamma (r)                                   J̇_c q̇
 *   constrained_fd(q, qd, tau, gains, p) → qdd (n), lambda (r)
 *       [M J_cᵀ; J_c 0] [q̈; −λ] = [τ − (C q̇ + G + τ_f); −γ − 2α J_c q̇ − β² Φ],
 *       gains = [α, β] (Baumgarte, 1/s; 0 0 for the exact equations), by M's LDLᵀ
 *       (functions.ts's ldltFactor) and the Schur complement J_c M⁻¹ J_cᵀ's
 *
 * with q, q̇, q̈, τ of every joint of the tree (the passive joints' τ is 0) and λ the wrench
 * on frame A's link at its origin, base axes, per imposed row. Where J_c M⁻¹ J_cᵀ is singular
 * (the mechanism at a singular pose) constrained_fd refuses as lambda_F does (its pivots are
 * the unit's check).
 */
import { motionsWithoutAcceleration, treeKinematics } from '../algorithms/frame-kinematics';
import {
  loopDrift,
  loopJacobian,
  loopResidual,
  type LoopOnTree,
} from '../algorithms/loop-constraints';
import { newtonEulerLinks } from '../algorithms/newton-euler';
import type { LoopRow } from '../numeric/closed-chain';
import type { RobotModel } from '../robot/types';
import { rebuild, type Dag, type Node } from './dag';
import {
  constrainedNodes,
  frameNodes,
  type ExtraOutput,
  type ExtraUnit,
  type JointDynamics,
} from './frame-functions';
import type { RobotNodes } from './robot-nodes';

export const LOOP_FUNCTION_NAMES = [
  'loop_residual',
  'loop_jacobian',
  'loop_drift',
  'constrained_fd',
] as const;
export type LoopFunctionName = (typeof LOOP_FUNCTION_NAMES)[number];

export function loopUnits(
  dag: Dag,
  robot: RobotNodes,
  model: RobotModel,
  /** the rows imposed (numeric/closed-chain.ts's ClosedChain.rows) */
  rows: readonly LoopRow[],
  which: readonly LoopFunctionName[],
  dyn: JointDynamics,
): ExtraUnit[] {
  const links = newtonEulerLinks(dag, robot);
  const n = links.length;
  const vec = (a: 'q' | 'qd' | 'tau') => Array.from({ length: n }, (_, i) => dag.input(a, i));
  const q = vec('q');
  const qd = vec('qd');
  const kin = treeKinematics(dag, links, q);
  const placed = (name: string) => frameNodes(dag, robot, model, name);
  const loops = (model.loops ?? []).map((l): LoopOnTree<Node> => ({
    a: placed(l.frames[0]),
    b: placed(l.frames[1]),
    type: l.type,
  }));
  const residual = loops.map((l) => loopResidual(dag, kin, l));
  const jacobians = loops.map((l) => loopJacobian(dag, kin, l));
  const J = rows.map((r) => jacobians[r.loop]![r.row]!);
  const r = rows.length;
  const units: ExtraUnit[] = [];
  const out = (name: string, roots: readonly Node[], rowsOf: number, cols = 1): ExtraOutput => ({
    name,
    roots,
    rows: rowsOf,
    cols,
    matrix: cols > 1,
  });
  const names = (model.loops ?? []).map((l) => `"${l.name}"`).join(', ');
  if (which.includes('loop_residual')) {
    const phi = residual.flat();
    units.push({
      fn: 'loop_residual',
      name: 'loop_residual',
      args: ['q', 'p'],
      sizes: {},
      outs: [out('phi', phi, phi.length)],
      doc: `closure error of the loops ${names}: per loop p_A - p_B (base axes) and, for a 6D loop, half the axial vector of R_A R_B^T - R_B R_A^T; 0 when closed`,
    });
  }
  if (which.includes('loop_jacobian'))
    units.push({
      fn: 'loop_jacobian',
      name: 'loop_jacobian',
      args: ['q', 'p'],
      sizes: {},
      outs: [out('Jc', J.flat(), r, n)],
      doc: `constraint Jacobian of the loops' imposed rows (${r} x n): J_A - J_B, base axes; Jc qd = 0 on the mechanism`,
    });
  const motions = () => motionsWithoutAcceleration(dag, kin, qd);
  const drift = () => {
    const m = motions();
    const d = loops.map((l) => loopDrift(dag, kin, m, l));
    return rows.map((x) => d[x.loop]![x.row]!);
  };
  if (which.includes('loop_drift'))
    units.push({
      fn: 'loop_drift',
      name: 'loop_drift',
      args: ['q', 'qd', 'p'],
      sizes: {},
      outs: [out('gamma', drift(), r)],
      doc: 'drift Jcdot qd of the imposed rows: the relative classical acceleration of the frames at qdd = 0, base axes',
    });
  if (which.includes('constrained_fd')) {
    const { tau, M } = dyn;
    // C q̇ + G + τ_f: τ at q̈ = 0
    const bias = rebuild(dag, tau, (x) => (x.array === 'qdd' ? dag.zero : x));
    const alpha = dag.input('gains', 0);
    const beta = dag.input('gains', 1);
    const gamma = drift();
    const two = dag.constant(2);
    const dot = (a: readonly Node[], b: readonly Node[]) =>
      a.reduce((s, x, k) => dag.add(s, dag.mul(x, b[k]!)), dag.zero);
    // the rows' acceleration: −γ − 2α J_c q̇ − β² Φ
    const a = J.map((row, i) => {
      const phi = residual[rows[i]!.loop]![rows[i]!.row]!;
      let s = dag.neg(gamma[i]!);
      s = dag.sub(s, dag.mul(dag.mul(two, alpha), dot(row, qd)));
      return dag.sub(s, dag.mul(dag.mul(beta, beta), phi));
    });
    const { qdd, lambda, pivots } = constrainedNodes(dag, M, bias, vec('tau'), J, a);
    units.push({
      fn: 'constrained_fd',
      name: 'constrained_fd',
      args: ['q', 'qd', 'tau', 'gains', 'p'],
      sizes: { gains: 2 },
      outs: [out('qdd', qdd, n), out('lambda', lambda, r)],
      doc: `forward dynamics of the tree held by its loops ${names}: [M Jc^T; Jc 0] [qdd; -lambda] = [tau - C qd - G - F; -gamma - 2 alpha Jc qd - beta^2 phi], gains = [alpha, beta] (Baumgarte, 1/s; 0 0 for the exact equations); lambda: the wrench on frame A's link per imposed row, base axes`,
      check: {
        roots: pivots,
        message: `the loops ${names} are singular here (smallest LDL^T pivot %g of Jc M^-1 Jc^T): the mechanism is at a singular pose`,
      },
    });
  }
  return units;
}
