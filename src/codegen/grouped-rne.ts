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
import type { RneInputs } from './rne';
import type { LinkNodes, Mat3, RobotNodes, Vec3 } from './robot-nodes';
import { groupInertias, type GroupingLink } from '../algorithms/grouping';
import { jointPlacement, rotationX } from '../model/joint-placement';
import { compositeMassMatrix } from '../algorithms/composite-rigid-body';
import { newtonEuler, type NewtonEulerLink } from '../algorithms/newton-euler';
import { modifiedDhJoint } from '../model/dh-joint';
import { urdfJoint } from '../model/urdf-joint';
import { bodyAtOrigin, congruence, type BodyAtOrigin } from '../spatial/inertia';
import { vec3Ops } from '../spatial/vec3';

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

/** The grouped links for the recursion: modified DH (or urdf) joints, bodies about their origins. */
function recursionLinks(
  dag: Dag,
  robot: RobotNodes,
  links: readonly GroupedLink[],
): NewtonEulerLink<Node>[] {
  return links.map(({ link, alpha, a, body }, j) => ({
    joint: link.origin
      ? urdfJoint(dag, link.type, link.origin)
      : modifiedDhJoint(dag, { type: link.type, theta: link.theta, d: link.d, a, alpha }),
    parent: robot.parents[j]!,
    body: { kind: 'origin', body },
    Ia: link.Ia,
  }));
}

/** algorithms/newton-euler.ts with the grouped bodies about their origins, in modified DH. */
export function groupedRne(
  dag: Dag,
  robot: RobotNodes,
  inputs: RneInputs,
  links: readonly GroupedLink[] = groupedLinks(dag, robot),
): Node[] {
  return newtonEuler(dag, recursionLinks(dag, robot, links), {
    q: inputs.q,
    qd: inputs.qd,
    qdd: inputs.qdd,
    ...(inputs.gravity ? { gravity: robot.gravity } : {}),
  });
}

/** M by composite rigid bodies (algorithms/composite-rigid-body.ts) on the grouped bodies. */
export function groupedMassMatrix(
  dag: Dag,
  robot: RobotNodes,
  q: readonly Node[],
  links: readonly GroupedLink[],
): Node[][] {
  return compositeMassMatrix(dag, recursionLinks(dag, robot, links), q);
}

/** The robot in modified DH with grouped bodies about each link's origin. */
export function groupedLinks(dag: Dag, robot: RobotNodes): GroupedLink[] {
  const V = vec3Ops(dag);
  const standard = robot.convention === 'standard';
  const links = robot.links.map((l, j) => {
    // standard DH frame j = modified frame j · Tx(a_j) Rx(α_j); the modified link j takes
    // a_{j−1}, α_{j−1} of the standard table (its parent's, on a tree)
    let com = l.com;
    let I = l.inertiaCom;
    if (standard && !l.origin) {
      const Rx = rotX(dag, l.alpha);
      com = V.add([l.a, dag.zero, dag.zero], V.apply(Rx, com));
      I = congruence(dag, Rx, I);
    }
    const parent = robot.parents[j]!;
    const prev = parent >= 0 ? robot.links[parent]! : undefined;
    const alpha = standard ? (prev ? prev.alpha : dag.zero) : l.alpha;
    const a = standard ? (prev ? prev.a : dag.zero) : l.a;
    // about the origin: MS = M r, J = I_c + M (|r|² E − r rᵀ)
    const own: Body = bodyAtOrigin(dag, l.mass, com, I);
    return { link: l, alpha, a, own, body: own };
  });
  const grouped = groupInertias(
    dag,
    links.map((g, j): GroupingLink<Node> => ({
      type: g.link.type,
      axis: g.link.origin ? coordinateAxisOf(dag, g.link.origin.axis) : 2,
      parent: robot.parents[j]!,
      // the one placement at q = 0 (model/joint-placement.ts), read as modified DH
      ...jointPlacement(dag, { ...g.link, a: g.a, alpha: g.alpha }),
    })),
    links.map((g) => g.own),
    links[0]?.link.Ia ?? dag.zero,
  );
  const bodies = grouped.bodies;
  // joint 1's actuator inertia is then part of ZZ_1, no term of its own
  if (grouped.actuatorInZZ1) links[0] = { ...links[0]!, link: { ...links[0]!.link, Ia: dag.zero } };
  return links.map((g, j) => ({ ...g, body: bodies[j]! }));
}

/** The coordinate axis (0, 1, 2) a urdf joint's axis is, ± (known constants), or none. */
function coordinateAxisOf(dag: Dag, k: Vec3): 0 | 1 | 2 | undefined {
  const x = k.map((e) => dag.known(e));
  const at = x.findIndex((e) => e !== undefined && Math.abs(e) === 1);
  return at >= 0 && x.every((e, i) => i === at || e === 0) ? (at as 0 | 1 | 2) : undefined;
}

function rotX(dag: Dag, alpha: Node): Mat3 {
  return rotationX(dag, dag.sin(alpha), dag.cos(alpha));
}
