/**
 * The generated code's Newton-Euler: algorithms/newton-euler.ts on DAG nodes (dag.ts), the
 * "customized" Newton-Euler of Khalil & Kleinfinger (1987), where every product with a zero
 * or a one of the geometry vanishes as it is built and repeated subexpressions are shared.
 *
 *   τ = rne(q, q̇, q̈, gravity) = D(q) q̈ + C(q, q̇) q̇ + G(q)   (+ Ia_i q̈_i)
 *
 * The recursion names its quantities (ω_i as w1x …) for the compact form.
 */
import { compositeMassMatrix } from '../algorithms/composite-rigid-body';
import { newtonEuler, newtonEulerLinks } from '../algorithms/newton-euler';
import type { Dag, Node } from './dag';
import type { RobotNodes } from './robot-nodes';

export interface RneInputs {
  readonly q: readonly Node[];
  readonly qd: readonly Node[];
  readonly qdd: readonly Node[];
  /** false: no gravity (the velocity and acceleration terms only) */
  readonly gravity: boolean;
}

export function rne(dag: Dag, robot: RobotNodes, inputs: RneInputs): Node[] {
  return newtonEuler(dag, newtonEulerLinks(dag, robot), {
    q: inputs.q,
    qd: inputs.qd,
    qdd: inputs.qdd,
    ...(inputs.gravity ? { gravity: robot.gravity } : {}),
    label: (x, name) => dag.label(x, name),
  });
}

/** M by composite rigid bodies (algorithms/composite-rigid-body.ts) on the robot's bodies. */
export function compositeMass(dag: Dag, robot: RobotNodes, q: readonly Node[]): Node[][] {
  return compositeMassMatrix(dag, newtonEulerLinks(dag, robot), q);
}
