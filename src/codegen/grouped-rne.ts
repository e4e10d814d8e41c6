/**
 * Newton-Euler with grouped inertial parameters (Khalil & Kleinfinger 1987; Khalil &
 * Dombre 2002, §9.5 and §12.4): the "customized" recursion of rne.ts, in modified DH, with
 * each link's inertials about its own origin (m, first moments MS = m r, tensor J about
 * O_j) and the parameters that do not act on their own joint moved to the link before.
 *
 * Moving them (the grouping rules, derived here from their physics rather than copied
 * from the tables): behind a revolute joint j, the mass M_j, the first moment MZ_j along
 * z_j and the inertia YY_j·diag(1, 1, 0) together make a body symmetric about z_j whose
 * kinetic and potential energies do not depend on q_j; fixed to link j − 1 instead, it
 * gives the same τ. Behind a prismatic joint j, the whole tensor J_j (link j turns with
 * link j − 1) moves. A body (M, s, J about O_j, frame j) placed in frame j − 1 at p with
 * orientation R has first moment R s + M p and, about O_{j−1},
 *
 *   J' = R J Rᵀ + M (|p|² E − p pᵀ) + 2 (p·s') E − p s'ᵀ − s' pᵀ,   s' = R s
 *
 * (the parallel-axis theorem for a body whose centre of mass is at neither point).
 * Behind joint 1 the moved parameters act on the fixed base, so they vanish from τ.
 *
 * With every parameter a symbol this is not always cheaper than rne.ts: the grouped
 * parameters cost operations of their own on each call. functions.ts builds both and keeps
 * whichever counts fewer operations.
 */
import type { Dag, Node } from './dag';
import type { RneInputs, Rotation } from './rne';
import { jointTrig, modifiedJointStep, rotationXZ, vectorOps } from './rne';
import type { LinkNodes, Mat3, RobotNodes, Vec3 } from './robot-nodes';
import {
  addBodies,
  bodyAtOrigin,
  congruence,
  moveBody,
  type BodyAtOrigin,
} from '../spatial/inertia';
import { symmetric, vec3Ops } from '../spatial/vec3';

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
  const n = robot.links.length;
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
  const bodies = links.map((g) => g.own);
  for (let j = n - 1; j >= 0; j--) {
    const g = links[j]!;
    const body = bodies[j]!;
    let moved: Body;
    let R: Mat3;
    if (g.link.type === 'R') {
      // M, MZ and YY·diag(1, 1, 0) move; XX becomes XX − YY
      const YY = body.J[1][1];
      moved = {
        M: body.M,
        MS: [dag.zero, dag.zero, body.MS[2]],
        J: symmetric((r, c) => (r === c && r < 2 ? YY : dag.zero)),
      };
      bodies[j] = {
        M: dag.zero,
        MS: [body.MS[0], body.MS[1], dag.zero],
        J: symmetric((r, c) =>
          r === 0 && c === 0
            ? dag.sub(body.J[0][0], YY)
            : r === 1 && c === 1
              ? dag.zero
              : body.J[r]![c]!,
        ),
      };
      R = rotX(dag, g.alpha); // the moved body is symmetric about z_j: θ_j does not matter
    } else {
      moved = { M: dag.zero, MS: [dag.zero, dag.zero, dag.zero], J: body.J };
      bodies[j] = { M: body.M, MS: body.MS, J: symmetric(() => dag.zero) };
      R = vec3Ops(dag).matMul(rotX(dag, g.alpha), rotZ(dag, g.link.theta));
    }
    if (j === 0) {
      // onto the fixed base: no effect on τ. Behind a first revolute joint ZZ_1 acts only
      // through ZZ_1 q̈_1 in τ_1 (ω_1 = q̇_1 z), as the actuator's Ia_1 does: one parameter
      if (g.link.type === 'R') {
        const b = bodies[0]!;
        const J = b.J;
        bodies[0] = {
          ...b,
          J: symmetric((r, c) => (r === 2 && c === 2 ? dag.add(J[2][2], g.link.Ia) : J[r]![c]!)),
        };
        links[0] = { ...g, link: { ...g.link, Ia: dag.zero } };
      }
      continue;
    }
    const d = g.link.d;
    const sa = dag.sin(g.alpha);
    const ca = dag.cos(g.alpha);
    const p: Vec3 = [g.a, dag.neg(dag.mul(sa, d)), dag.mul(ca, d)];
    bodies[j - 1] = addBodies(dag, bodies[j - 1]!, moveBody(dag, moved, R, p));
  }
  return links.map((g, j) => ({ ...g, body: bodies[j]! }));
}

/** The ten entries of a body, in Khalil's order and names: XX XY XZ YY YZ ZZ MX MY MZ M. */
export const BODY_ENTRIES = ['XX', 'XY', 'XZ', 'YY', 'YZ', 'ZZ', 'MX', 'MY', 'MZ', 'M'] as const;

export function bodyEntries(b: Body): Node[] {
  const J = b.J;
  return [J[0][0], J[0][1], J[0][2], J[1][1], J[1][2], J[2][2], b.MS[0], b.MS[1], b.MS[2], b.M];
}

export function bodyFromEntries(e: readonly Node[]): Body {
  const [xx, xy, xz, yy, yz, zz, mx, my, mz, m] = e as [
    Node,
    Node,
    Node,
    Node,
    Node,
    Node,
    Node,
    Node,
    Node,
    Node,
  ];
  return {
    M: m,
    MS: [mx, my, mz],
    J: [
      [xx, xy, xz],
      [xy, yy, yz],
      [xz, yz, zz],
    ],
  };
}

function rotX(dag: Dag, alpha: Node): Mat3 {
  const s = dag.sin(alpha);
  const c = dag.cos(alpha);
  return [
    [dag.one, dag.zero, dag.zero],
    [dag.zero, c, dag.neg(s)],
    [dag.zero, s, c],
  ];
}

function rotZ(dag: Dag, theta: Node): Mat3 {
  const s = dag.sin(theta);
  const c = dag.cos(theta);
  return [
    [c, dag.neg(s), dag.zero],
    [s, c, dag.zero],
    [dag.zero, dag.zero, dag.one],
  ];
}
