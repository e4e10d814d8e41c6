/**
 * The potential energy V(q) = −Σ_i m_i g·p_ci over the DAG, with p_ci = R_0i r_i + p_0i
 * (Paul's forward kinematics through the same joints as the recursion, model/), for the
 * simulation's energy when it runs on the Newton-Euler recursion. A floating base's body
 * counts as the tree's first link (newtonEulerLinks).
 */
import { newtonEulerLinks } from '../algorithms/newton-euler';
import { coordinatesOf } from '../model/coordinates';
import type { Dag, Node } from './dag';
import type { RobotNodes, Vec3 } from './robot-nodes';

export function potentialEnergy(dag: Dag, robot: RobotNodes, q: readonly Node[]): Node {
  // the columns of R_0i applied as R_0i v = R_0,parent (R_i v): kept as a function of v
  const toBase: ((v: Vec3) => Vec3)[] = [];
  const origins: Vec3[] = [];
  let V = dag.zero;
  const links = newtonEulerLinks(dag, robot);
  const at = coordinatesOf(links);
  links.forEach((l, i) => {
    const joint = l.joint.at(q, at.iq[i]!);
    const parent = l.parent;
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
    if (l.body.kind !== 'com') throw new RangeError('potentialEnergy: bodies about their COM');
    const c = mine(l.body.com);
    const g = robot.gravity;
    const gp = [0, 1, 2].reduce(
      (s, k) => dag.add(s, dag.mul(g[k]!, dag.add(origin[k]!, c[k]!))),
      dag.zero,
    );
    V = dag.sub(V, dag.mul(l.body.mass, gp));
  });
  return V;
}
