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

/** A rigid body's inertials about a frame's origin, in that frame. */
export interface Body {
  readonly M: Node;
  readonly MS: Vec3;
  readonly J: Mat3;
}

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
  const V = ops(dag);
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
  const V = ops(dag);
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
      I = V.congruence(Rx, I);
    }
    const prev = j > 0 ? robot.links[j - 1]! : undefined;
    const alpha = standard ? (prev ? prev.alpha : dag.zero) : l.alpha;
    const a = standard ? (prev ? prev.a : dag.zero) : l.a;
    // about the origin: MS = M r, J = I_c + M (|r|² E − r rᵀ)
    const MS = V.scale(com, l.mass);
    const J = symmetric((r, c) =>
      r === c
        ? dag.add(
            I[r]![c]!,
            dag.add(
              dag.mul(MS[(r + 1) % 3]!, com[(r + 1) % 3]!),
              dag.mul(MS[(r + 2) % 3]!, com[(r + 2) % 3]!),
            ),
          )
        : dag.sub(I[r]![c]!, dag.mul(MS[r]!, com[c]!)),
    );
    const own: Body = { M: l.mass, MS, J };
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
      R = V.mul(rotX(dag, g.alpha), rotZ(dag, g.link.theta));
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
    bodies[j - 1] = V.addBody(bodies[j - 1]!, V.place(moved, R, p));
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

function symmetric(f: (r: number, c: number) => Node): Mat3 {
  const m = [0, 1, 2].map((r) => [0, 1, 2].map((c) => (c >= r ? f(r, c) : undefined)));
  for (let r = 0; r < 3; r++) for (let c = 0; c < r; c++) m[r]![c] = m[c]![r];
  return m as unknown as Mat3;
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

function ops(dag: Dag) {
  const base = vectorOps(dag);
  const { add, scale, dot, apply } = base;
  const col = (A: Mat3, c: number): Vec3 => [A[0][c]!, A[1][c]!, A[2][c]!];
  const mul = (A: Mat3, B: Mat3): Mat3 =>
    A.map((row) => [0, 1, 2].map((c) => dot(row, col(B, c)))) as unknown as Mat3;
  /** R A Rᵀ for a symmetric A */
  const congruence = (R: Mat3, A: Mat3): Mat3 => {
    const RA = mul(R, A);
    return symmetric((r, c) => dot(RA[r]!, R[c]!));
  };
  const addBody = (x: Body, y: Body): Body => ({
    M: dag.add(x.M, y.M),
    MS: add(x.MS, y.MS),
    J: symmetric((r, c) => dag.add(x.J[r]![c]!, y.J[r]![c]!)),
  });
  /** the body placed at p with orientation R, about the new origin (module comment) */
  const place = (b: Body, R: Mat3, p: Vec3): Body => {
    const s = apply(R, b.MS);
    const Mp = scale(p, b.M);
    const pp = dot(p, Mp);
    const ps = dag.mul(dag.constant(2), dot(p, s));
    const RJ = congruence(R, b.J);
    return {
      M: b.M,
      MS: add(s, Mp),
      J: symmetric((r, c) => {
        let x = dag.sub(
          RJ[r]![c]!,
          dag.add(dag.mul(p[r]!, Mp[c]!), dag.add(dag.mul(p[r]!, s[c]!), dag.mul(s[r]!, p[c]!))),
        );
        if (r === c) x = dag.add(x, dag.add(pp, ps));
        return x;
      }),
    };
  };
  return { ...base, mul, congruence, addBody, place };
}
