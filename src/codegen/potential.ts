/**
 * The potential energy V(q) = −Σ_i m_i g·p_ci over the DAG, with p_ci = R_0i r_i + p_0i
 * (Paul's forward kinematics through the same joints as the recursion, model/), for the
 * simulation's energy when it runs on the Newton-Euler recursion.
 */
import { jointOf } from '../model/robot-scalars';
import type { Dag, Node } from './dag';
import type { RobotNodes, Vec3 } from './robot-nodes';

export function potentialEnergy(dag: Dag, robot: RobotNodes, q: readonly Node[]): Node {
  // the columns of R_0i applied as R_0i v = R_0,parent (R_i v): kept as a function of v
  const toBase: ((v: Vec3) => Vec3)[] = [];
  const origins: Vec3[] = [];
  let V = dag.zero;
  robot.links.forEach((l, i) => {
    const joint = jointOf(dag, robot.convention, l).at(q, i);
    const parent = robot.parents[i]!;
    const prev = parent < 0 ? (v: Vec3) => v : toBase[parent]!;
    const below: Vec3 = parent < 0 ? [dag.zero, dag.zero, dag.zero] : origins[parent]!;
    const o = prev(joint.translation());
    const origin: Vec3 = [
      dag.add(below[0], o[0]),
      dag.add(below[1], o[1]),
      dag.add(below[2], o[2]),
    ];
    origins.push(origin);
    const R = joint.R;
    const mine = (v: Vec3) => prev(R.apply(v));
    toBase.push(mine);
    const c = mine(l.com);
    const g = robot.gravity;
    const gp = [0, 1, 2].reduce(
      (s, k) => dag.add(s, dag.mul(g[k]!, dag.add(origin[k]!, c[k]!))),
      dag.zero,
    );
    V = dag.sub(V, dag.mul(l.mass, gp));
  });
  return V;
}
