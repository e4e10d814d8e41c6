/**
 * An independent Newton-Euler written directly on a URDF tree (every link a body in its
 * own frame, joint axes anywhere, Rodrigues rotations; joints off `chain` held at 0): the
 * oracle for the URDF importer, independent of the DH conversion.
 */
import { readUrdf, type UrdfPose } from '../../src/urdf/urdf-model';

export type V = [number, number, number];
type M = [V, V, V];
const cross = (a: V, b: V): V => [
  a[1] * b[2] - a[2] * b[1],
  a[2] * b[0] - a[0] * b[2],
  a[0] * b[1] - a[1] * b[0],
];
const add = (a: V, b: V): V => [a[0] + b[0], a[1] + b[1], a[2] + b[2]];
const sc = (a: V, s: number): V => [a[0] * s, a[1] * s, a[2] * s];
const dot = (a: V, b: V) => a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
const mv = (R: M, v: V): V => [dot(R[0], v), dot(R[1], v), dot(R[2], v)];
const mtv = (R: M, v: V): V =>
  [0, 1, 2].map((c) => R[0][c] * v[0] + R[1][c] * v[1] + R[2][c] * v[2]) as V;
const mm = (A: M, B: M): M =>
  A.map((r) => [0, 1, 2].map((c) => r[0] * B[0][c] + r[1] * B[1][c] + r[2] * B[2][c])) as M;
function rpy([r, p, y]: V): M {
  const Rx: M = [
    [1, 0, 0],
    [0, Math.cos(r), -Math.sin(r)],
    [0, Math.sin(r), Math.cos(r)],
  ];
  const Ry: M = [
    [Math.cos(p), 0, Math.sin(p)],
    [0, 1, 0],
    [-Math.sin(p), 0, Math.cos(p)],
  ];
  const Rz: M = [
    [Math.cos(y), -Math.sin(y), 0],
    [Math.sin(y), Math.cos(y), 0],
    [0, 0, 1],
  ];
  return mm(Rz, mm(Ry, Rx));
}
/** Rodrigues: rotation by q about the unit axis u. */
function axisAngle(u: V, q: number): M {
  const c = Math.cos(q);
  const s = Math.sin(q);
  const t = 1 - c;
  return [
    [c + u[0] * u[0] * t, u[0] * u[1] * t - u[2] * s, u[0] * u[2] * t + u[1] * s],
    [u[1] * u[0] * t + u[2] * s, c + u[1] * u[1] * t, u[1] * u[2] * t - u[0] * s],
    [u[2] * u[0] * t - u[1] * s, u[2] * u[1] * t + u[0] * s, c + u[2] * u[2] * t],
  ];
}

/**
 * τ by Newton-Euler on the URDF tree itself (every link a body in its own frame; joints
 * not in `chain` held at 0), gravity g in the root frame: M by unit accelerations.
 */
export function urdfDynamics(
  text: string,
  chain: readonly string[],
  q: number[],
  qd: number[],
  qdd: number[],
  g: V,
) {
  const robot = readUrdf(text);
  const index = new Map(chain.map((n, i) => [n, i]));
  const children = new Map<string, typeof robot.joints>();
  for (const j of robot.joints) children.set(j.parent, [...(children.get(j.parent) ?? []), j]);
  const root = [...robot.links.keys()].find((l) => !robot.joints.some((j) => j.child === l))!;
  const rnea = (q: number[], qd: number[], qdd: number[], grav: V): number[] => {
    const tau = new Array<number>(chain.length).fill(0);
    // returns force and moment (about the link origin, link frame) the parent exerts on the subtree
    const visit = (link: string, w: V, dw: V, a: V): { f: V; n: V } => {
      let f: V = [0, 0, 0];
      let n: V = [0, 0, 0];
      const inertial = robot.links.get(link)!.inertial;
      if (inertial && inertial.mass > 0) {
        const Rc = rpy([...inertial.origin.rpy] as V);
        const c = inertial.origin.xyz as V;
        const [xx, yy, zz, xy, xz, yz] = inertial.inertia;
        const Ic = mm(
          mm(Rc, [
            [xx, xy, xz],
            [xy, yy, yz],
            [xz, yz, zz],
          ]),
          [0, 1, 2].map((r) => [Rc[0][r], Rc[1][r], Rc[2][r]]) as M,
        );
        const ac = add(a, add(cross(dw, c), cross(w, cross(w, c))));
        const F = sc(ac, inertial.mass);
        const N = add(mv(Ic, dw), cross(w, mv(Ic, w)));
        f = add(f, F);
        n = add(n, add(N, cross(c, F)));
      }
      for (const j of children.get(link) ?? []) {
        const k = index.get(j.name);
        const qj = k === undefined ? 0 : q[k]!;
        const qdj = k === undefined ? 0 : qd[k]!;
        const qddj = k === undefined ? 0 : qdd[k]!;
        const o = (j.origin as UrdfPose).xyz as V;
        const u = j.axis as V;
        const rev = j.type === 'revolute' || j.type === 'continuous';
        const Rj = mm(
          rpy(j.origin.rpy as V),
          rev
            ? axisAngle(u, qj)
            : [
                [1, 0, 0],
                [0, 1, 0],
                [0, 0, 1],
              ],
        );
        const pj = j.type === 'prismatic' ? add(o, mv(rpy(j.origin.rpy as V), sc(u, qj))) : o;
        // child frame quantities
        const aj = add(a, add(cross(dw, pj), cross(w, cross(w, pj))));
        let wc = mtv(Rj, w);
        let dwc = mtv(Rj, dw);
        let ac = mtv(Rj, aj);
        if (rev) {
          dwc = add(add(dwc, sc(u, qddj)), cross(wc, sc(u, qdj)));
          wc = add(wc, sc(u, qdj));
        } else if (j.type === 'prismatic') {
          ac = add(add(ac, sc(u, qddj)), cross(sc(wc, 2), sc(u, qdj)));
        }
        const child = visit(j.child, wc, dwc, ac);
        if (k !== undefined) tau[k] = rev ? dot(child.n, u) : dot(child.f, u);
        const fr = mv(Rj, child.f);
        f = add(f, fr);
        n = add(n, add(mv(Rj, child.n), cross(pj, fr)));
      }
      return { f, n };
    };
    visit(root, [0, 0, 0], [0, 0, 0], sc(grav, -1));
    return tau;
  };
  const n = chain.length;
  const zero = new Array<number>(n).fill(0);
  const M = Array.from({ length: n }, (_, k) =>
    rnea(
      q,
      zero,
      zero.map((_, i) => (i === k ? 1 : 0)),
      [0, 0, 0],
    ),
  );
  return {
    tau: rnea(q, qd, qdd, g),
    M: M[0]!.map((_, i) => M.map((col) => col[i]!)),
    G: rnea(q, zero, zero, g),
  };
}
