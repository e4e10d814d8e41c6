/**
 * The potential energy V(q) = −Σ_i m_i g·p_ci over the DAG, with p_ci = R_0i r_i + p_0i
 * (Paul's forward kinematics; the same DH transforms as rne.ts), for the simulation's
 * energy when it runs on the Newton-Euler recursion.
 */
import type { Dag, Node } from './dag';
import type { Rotation } from './rne';
import { jointTrig, rotationXZ, rotationZX, urdfFrame } from './rne';
import type { LinkNodes, RobotNodes, Vec3 } from './robot-nodes';

/** Link i's rotation and O_{i−1} → O_i in frame i−1. */
function frameStep(
  dag: Dag,
  l: LinkNodes,
  q: Node,
  standard: boolean,
): { R: Rotation; step: Vec3 } {
  if (l.origin) {
    const { R, p } = urdfFrame(dag, l.origin, l.type, q);
    return { R, step: p };
  }
  const { sinT, cosT, d } = jointTrig(dag, l, q);
  const sa = dag.sin(l.alpha);
  const ca = dag.cos(l.alpha);
  return standard
    ? { R: rotationZX(dag, sinT, cosT, sa, ca), step: [dag.mul(l.a, cosT), dag.mul(l.a, sinT), d] }
    : {
        R: rotationXZ(dag, sinT, cosT, sa, ca),
        step: [l.a, dag.neg(dag.mul(sa, d)), dag.mul(ca, d)],
      };
}

export function potentialEnergy(dag: Dag, robot: RobotNodes, q: readonly Node[]): Node {
  const standard = robot.convention === 'standard';
  // the columns of R_0i applied as R_0i v = R_0,i−1 (R_i v): kept as a function of v
  let toBase = (v: Vec3): Vec3 => v;
  let origin: Vec3 = [dag.zero, dag.zero, dag.zero];
  let V = dag.zero;
  robot.links.forEach((l, i) => {
    const { R, step } = frameStep(dag, l, q[i]!, standard);
    const prev = toBase;
    const o = prev(step);
    origin = [dag.add(origin[0], o[0]), dag.add(origin[1], o[1]), dag.add(origin[2], o[2])];
    toBase = (v: Vec3) => prev(R.apply(v));
    const c = toBase(l.com);
    const g = robot.gravity;
    const gp = [0, 1, 2].reduce(
      (s, k) => dag.add(s, dag.mul(g[k]!, dag.add(origin[k]!, c[k]!))),
      dag.zero,
    );
    V = dag.sub(V, dag.mul(l.mass, gp));
  });
  return V;
}
