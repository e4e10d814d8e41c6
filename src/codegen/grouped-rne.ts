/**
 * Newton-Euler with grouped inertial parameters (Khalil & Kleinfinger 1987; Khalil &
 * Dombre 2002, §9.5 and §12.4): the "customized" recursion of rne.ts, in modified DH, with
 * each link's inertials about its own origin (m, first moments MS = m r, tensor J about
 * O_j) and the parameters that do not act on their own joint moved to the link before.
 *
 * Moving them is Khalil's grouping (algorithms/grouping.ts, written once over any field:
 * here on DAG nodes, for identification on polynomials).
 *
 * With every parameter a symbol this is not always cheaper than rne.ts: the grouped
 * parameters cost operations of their own on each call. functions.ts builds both and keeps
 * whichever counts fewer operations.
 */
import type { Dag, Node } from './dag';
import type { RneInputs, Rotation } from './rne';
import { jointTrig, modifiedJointStep, rotationXZ, vectorOps } from './rne';
import type { LinkNodes, Mat3, RobotNodes, Vec3 } from './robot-nodes';
import { groupInertias, rotationX, rotationZ, type GroupingLink } from '../algorithms/grouping';
import { bodyAtOrigin, congruence, type BodyAtOrigin } from '../spatial/inertia';

/** A rigid body's inertials about a frame's origin, in that frame. */
export type Body = BodyAtOrigin<Node>;

/** One link in modified DH (frame j−1 → j: Rx(α) Tx(a) Rz(θ) Tz(d)) with its body. */
export interface GroupedLink {
  readonly link: LinkNodes;
  readonly alpha: Node;
  readonly a: Node;
  /** the link's own inertials about O_j (before grouping) */
  readonly own: Body;
  /** after grouping: what acts in the recursion */
  readonly body: Body;
}

export function groupedRne(
  dag: Dag,
  robot: RobotNodes,
  inputs: RneInputs,
  links: readonly GroupedLink[] = groupedLinks(dag, robot),
): Node[] {
  const V = vectorOps(dag);
  const n = links.length;
  const zero: Vec3 = [dag.zero, dag.zero, dag.zero];
  const rot: Rotation[] = [];
  const offset: Vec3[] = [];
  const F: Vec3[] = [];
  const N: Vec3[] = [];
  let w = zero;
  let dw = zero;
  let acc: Vec3 = inputs.gravity ? V.neg(robot.gravity) : zero;
  let U: Mat3 | undefined;
  for (let j = 0; j < n; j++) {
    const { link, alpha, a, body } = links[j]!;
    const { sinT, cosT, d } = jointTrig(dag, link, inputs.q[j]!);
    const sa = dag.sin(alpha);
    const ca = dag.cos(alpha);
    const R = rotationXZ(dag, sinT, cosT, sa, ca);
    rot.push(R);
    const p: Vec3 = [a, dag.neg(dag.mul(sa, d)), dag.mul(ca, d)];
    offset.push(p);
    const ap = U ? V.add(acc, V.apply(U, p)) : acc;
    ({ w, dw, acc } = modifiedJointStep(
      dag,
      link.type,
      R,
      w,
      dw,
      ap,
      inputs.qd[j]!,
      inputs.qdd[j]!,
    ));
    U = V.rigidMatrix(dw, w);
    // F = M v̇ + U MS;  N = J ω̇ + ω × (J ω) + MS × v̇ (about O_j)
    F.push(V.add(V.scale(acc, body.M), V.apply(U, body.MS)));
    const Jw = V.apply(body.J, w);
    N.push(V.add(V.add(V.apply(body.J, dw), V.cross(w, Jw)), V.cross(body.MS, acc)));
  }
  const tau: Node[] = new Array<Node>(n);
  let f = zero;
  let m = zero;
  for (let j = n - 1; j >= 0; j--) {
    let fj = F[j]!;
    let nj = N[j]!;
    if (j + 1 < n) {
      const R = rot[j + 1]!;
      const fr = R.apply(f);
      fj = V.add(fj, fr);
      nj = V.add(V.add(nj, R.apply(m)), V.cross(offset[j + 1]!, fr));
    }
    f = fj;
    m = nj;
    const l = links[j]!.link;
    const t = l.type === 'R' ? nj[2] : fj[2];
    tau[j] = dag.add(t, dag.mul(l.Ia, inputs.qdd[j]!));
  }
  return tau;
}

/** The robot in modified DH with grouped bodies about each link's origin. */
export function groupedLinks(dag: Dag, robot: RobotNodes): GroupedLink[] {
  const V = vectorOps(dag);
  const standard = robot.convention === 'standard';
  const links = robot.links.map((l, j) => {
    // standard DH frame j = modified frame j · Tx(a_j) Rx(α_j); the modified link j takes
    // a_{j−1}, α_{j−1} of the standard table
    let com = l.com;
    let I = l.inertiaCom;
    if (standard) {
      const Rx = rotX(dag, l.alpha);
      com = V.add([l.a, dag.zero, dag.zero], V.apply(Rx, com));
      I = congruence(dag, Rx, I);
    }
    const prev = j > 0 ? robot.links[j - 1]! : undefined;
    const alpha = standard ? (prev ? prev.alpha : dag.zero) : l.alpha;
    const a = standard ? (prev ? prev.a : dag.zero) : l.a;
    // about the origin: MS = M r, J = I_c + M (|r|² E − r rᵀ)
    const own: Body = bodyAtOrigin(dag, l.mass, com, I);
    return { link: l, alpha, a, own, body: own };
  });
  const grouped = groupInertias(
    dag,
    links.map((g): GroupingLink<Node> => ({
      type: g.link.type,
      rotX: () => rotX(dag, g.alpha),
      rotZ: () => rotZ(dag, g.link.theta),
      origin: () => {
        const d = g.link.d;
        const sa = dag.sin(g.alpha);
        const ca = dag.cos(g.alpha);
        return [g.a, dag.neg(dag.mul(sa, d)), dag.mul(ca, d)];
      },
    })),
    links.map((g) => g.own),
    links[0]?.link.Ia ?? dag.zero,
  );
  const bodies = grouped.bodies;
  // joint 1's actuator inertia is then part of ZZ_1, no term of its own
  if (grouped.actuatorInZZ1) links[0] = { ...links[0]!, link: { ...links[0]!.link, Ia: dag.zero } };
  return links.map((g, j) => ({ ...g, body: bodies[j]! }));
}

function rotX(dag: Dag, alpha: Node): Mat3 {
  return rotationX(dag, dag.sin(alpha), dag.cos(alpha));
}

function rotZ(dag: Dag, theta: Node): Mat3 {
  return rotationZ(dag, dag.sin(theta), dag.cos(theta));
}
