/**
 * Symbolic recursive Newton-Euler over the expression DAG (dag.ts): the "customized"
 * Newton-Euler of Khalil & Kleinfinger (1987), where every product with a zero or a one
 * of the DH geometry vanishes as it is built and repeated subexpressions are shared.
 *
 *   τ = rne(q, q̇, q̈, gravity) = D(q) q̈ + C(q, q̇) q̇ + G(q)   (+ Ia_i q̈_i)
 *
 * Outward pass in link frames (Luh, Walker & Paul 1980; Fu, Gonzalez & Lee 1987 §3.3 for
 * standard DH, where joint i turns about z_{i−1} through O_{i−1}; Craig 2005 §6.5 for
 * modified DH, joint i about z_i through O_i), the base acceleration −g standing in for
 * gravity; inward pass for forces and moments. Rotations are applied as their two
 * elementary factors, R = Rz(θ) Rx(α) (standard) or Rx(α) Rz(θ) (modified): with a twist
 * of a quarter turn, Rx is a signed permutation and costs nothing.
 *
 * Cross products of the form ω × (ω × x) are written (ω·x) ω − (ω·ω) x, so that ω·ω is
 * computed once per link for all its uses.
 */
import { quarterTurns } from '../robot/to-poly';
import type { Dag, Node } from './dag';
import { vec3Ops } from '../spatial/vec3';
import type { LinkNodes, Mat3, OriginNodes, RobotNodes, Vec3 } from './robot-nodes';

export interface Rotation {
  /** R v */
  apply(v: Vec3): Vec3;
  /** Rᵀ v */
  applyT(v: Vec3): Vec3;
}

export interface RneInputs {
  readonly q: readonly Node[];
  readonly qd: readonly Node[];
  readonly qdd: readonly Node[];
  /** false: no gravity (the velocity and acceleration terms only) */
  readonly gravity: boolean;
}

export function rne(dag: Dag, robot: RobotNodes, inputs: RneInputs): Node[] {
  const V = vectorOps(dag);
  const n = robot.links.length;
  const standard = robot.convention === 'standard';
  const rot: Rotation[] = [];
  /** standard: O_{i−1} → O_i in frame i (Rᵀp); modified: O_{i−1} → O_i in frame i−1 */
  const offset: Vec3[] = [];
  const F: Vec3[] = [];
  const N: Vec3[] = [];
  const zero: Vec3 = [dag.zero, dag.zero, dag.zero];
  let w = zero;
  let dw = zero;
  let acc: Vec3 = inputs.gravity ? V.neg(robot.gravity) : zero;

  for (let i = 0; i < n; i++) {
    const l = robot.links[i]!;
    const rev = l.type === 'R';
    const qd = inputs.qd[i]!;
    const qdd = inputs.qdd[i]!;
    let wi: Vec3;
    let dwi: Vec3;
    let ai: Vec3;
    if (l.origin) {
      const { R, p } = urdfFrame(dag, l.origin, l.type, inputs.q[i]!);
      rot.push(R);
      offset.push(p);
      const ap = V.add(acc, V.rigid(dw, w, p)); // O_i's acceleration, frame i−1
      const step = modifiedJointStep(dag, l.type, R, w, dw, ap, qd, qdd, l.origin.axis);
      wi = step.w;
      dwi = step.dw;
      ai = step.acc;
    } else if (standard) {
      const { sinT, cosT, d } = jointTrig(dag, l, inputs.q[i]!);
      const sa = dag.sin(l.alpha);
      const ca = dag.cos(l.alpha);
      const R = rotationZX(dag, sinT, cosT, sa, ca);
      rot.push(R);
      const p: Vec3 = [l.a, dag.mul(d, sa), dag.mul(d, ca)];
      offset.push(p);
      if (rev) {
        const wp: Vec3 = [w[0], w[1], dag.add(w[2], qd)];
        // ω̇ + z q̈ + ω × z q̇
        const dwp: Vec3 = [
          dag.add(dw[0], dag.mul(w[1], qd)),
          dag.sub(dw[1], dag.mul(w[0], qd)),
          dag.add(dw[2], qdd),
        ];
        wi = R.applyT(wp);
        dwi = R.applyT(dwp);
        ai = V.add(R.applyT(acc), V.rigid(dwi, wi, p));
      } else {
        wi = R.applyT(w);
        dwi = R.applyT(dw);
        const u: Vec3 = [dag.zero, sa, ca]; // z_{i−1} in frame i
        ai = V.add(
          V.add(R.applyT([acc[0], acc[1], dag.add(acc[2], qdd)]), V.rigid(dwi, wi, p)),
          V.scale(V.cross(wi, u), dag.mul(dag.constant(2), qd)),
        );
      }
    } else {
      const { sinT, cosT, d } = jointTrig(dag, l, inputs.q[i]!);
      const sa = dag.sin(l.alpha);
      const ca = dag.cos(l.alpha);
      const R = rotationXZ(dag, sinT, cosT, sa, ca);
      rot.push(R);
      const p: Vec3 = [l.a, dag.neg(dag.mul(sa, d)), dag.mul(ca, d)];
      offset.push(p);
      const ap = V.add(acc, V.rigid(dw, w, p)); // O_i's acceleration, frame i−1
      const step = modifiedJointStep(dag, l.type, R, w, dw, ap, qd, qdd);
      wi = step.w;
      dwi = step.dw;
      ai = step.acc;
    }
    labelVec(dag, wi, `w${i + 1}`);
    labelVec(dag, dwi, `dw${i + 1}`);
    labelVec(dag, ai, `dv${i + 1}`);
    const ac = V.add(ai, V.rigid(dwi, wi, l.com));
    const Fi = labelVec(dag, V.scale(ac, l.mass), `F${i + 1}`);
    F.push(Fi);
    const I = l.inertiaCom;
    const Iw: Vec3 = [V.dot(I[0], wi), V.dot(I[1], wi), V.dot(I[2], wi)];
    const Idw: Vec3 = [V.dot(I[0], dwi), V.dot(I[1], dwi), V.dot(I[2], dwi)];
    N.push(labelVec(dag, V.add(Idw, V.cross(wi, Iw)), `N${i + 1}`));
    w = wi;
    dw = dwi;
    acc = ai;
  }

  const tau: Node[] = new Array<Node>(n);
  let f = zero; // force of link i+1 on link i, frame i+1
  let m = zero; // its moment: standard, about O_i; modified, about O_{i+1}; frame i+1
  for (let i = n - 1; i >= 0; i--) {
    const l = robot.links[i]!;
    let fi = F[i]!;
    let ni = V.add(N[i]!, V.cross(l.com, F[i]!));
    if (i + 1 < n) {
      const R = rot[i + 1]!;
      const fr = R.apply(f);
      fi = V.add(fi, fr);
      ni = V.add(ni, R.apply(m));
      if (!standard) ni = V.add(ni, V.cross(offset[i + 1]!, fr));
    }
    labelVec(dag, fi, `f${i + 1}`);
    labelVec(dag, ni, `n${i + 1}`);
    let t: Node;
    if (standard) {
      // about O_{i−1}, still in frame i; the joint axis z_{i−1} is (0, sin α, cos α) here
      const mi = V.add(ni, V.cross(offset[i]!, fi));
      const sa = dag.sin(l.alpha);
      const ca = dag.cos(l.alpha);
      const along = l.type === 'R' ? mi : fi;
      t = dag.add(dag.mul(sa, along[1]), dag.mul(ca, along[2]));
      m = mi;
    } else {
      const along = l.type === 'R' ? ni : fi;
      t = l.origin ? V.dot(along, l.origin.axis) : along[2];
      m = ni;
    }
    f = fi;
    tau[i] = dag.add(t, dag.mul(l.Ia, inputs.qdd[i]!));
  }
  return tau;
}

/** sin θ, cos θ and d of joint i at q: θ = θ0 + q (R) or d = d0 + q (P). */
export function jointTrig(dag: Dag, l: LinkNodes, q: Node): { sinT: Node; cosT: Node; d: Node } {
  if (l.type === 'P') return { sinT: dag.sin(l.theta), cosT: dag.cos(l.theta), d: dag.add(l.d, q) };
  const th0 = l.theta;
  if (th0.op === 'const') {
    // θ0 a multiple of π/2: sin(q + kπ/2), cos(q + kπ/2) from sin q, cos q by signs
    const k = quarterTurns(th0.value);
    if (k !== undefined) {
      const s = dag.sin(q);
      const c = dag.cos(q);
      const turns = [
        [s, c],
        [c, dag.neg(s)],
        [dag.neg(s), dag.neg(c)],
        [dag.neg(c), s],
      ][((k % 4) + 4) % 4]!;
      return { sinT: turns[0]!, cosT: turns[1]!, d: l.d };
    }
  }
  const th = dag.add(q, th0);
  return { sinT: dag.sin(th), cosT: dag.cos(th), d: l.d };
}

/**
 * A `urdf` joint's frame: R = F·Rot(k, q) (revolute) or F (prismatic), and O_{i−1} → O_i
 * in frame i−1, xyz (revolute) or xyz + F k q (prismatic). Rodrigues, applied to a vector:
 *   Rot(k, q) v = cos q·v + sin q·(k × v) + (1 − cos q)(k·v) k,  Rot(k, q)ᵀ: sin q → −sin q.
 */
export function urdfFrame(
  dag: Dag,
  origin: OriginNodes,
  type: 'R' | 'P',
  q: Node,
): { R: Rotation; p: Vec3 } {
  const V = vectorOps(dag);
  const { F, xyz, axis: k } = origin;
  const Fapply = (v: Vec3): Vec3 => V.apply(F, v);
  const FapplyT = (v: Vec3): Vec3 =>
    [0, 1, 2].map((c) => V.dot([F[0][c]!, F[1][c]!, F[2][c]!], v)) as unknown as Vec3;
  if (type === 'P')
    return { R: { apply: Fapply, applyT: FapplyT }, p: V.add(xyz, V.scale(Fapply(k), q)) };
  const s = dag.sin(q);
  const c = dag.cos(q);
  const versine = dag.sub(dag.one, c);
  const turn = (v: Vec3, sin: Node): Vec3 =>
    V.add(
      V.add(V.scale(v, c), V.scale(V.cross(k, v), sin)),
      V.scale(k, dag.mul(versine, V.dot(k, v))),
    );
  return {
    R: { apply: (v) => Fapply(turn(v, s)), applyT: (v) => turn(FapplyT(v), dag.neg(s)) },
    p: xyz,
  };
}

/**
 * One joint of the outward pass in modified DH (Craig 2005 §6.5): from link j−1's ω, ω̇ and
 * the acceleration `ap` of O_j (frame j−1) to link j's, joint j about or along z_j (or the
 * axis k of a urdf joint):
 *   R: ω = Rᵀω + q̇ k,  ω̇ = Rᵀω̇ + q̈ k + Rᵀω × q̇ k,  v̇ = Rᵀ ap
 *   P: ω = Rᵀω,  ω̇ = Rᵀω̇,  v̇ = Rᵀ ap + 2 Rᵀω × q̇ k + q̈ k
 */
export function modifiedJointStep(
  dag: Dag,
  type: 'R' | 'P',
  R: Rotation,
  w: Vec3,
  dw: Vec3,
  ap: Vec3,
  qd: Node,
  qdd: Node,
  axis?: Vec3,
): { w: Vec3; dw: Vec3; acc: Vec3 } {
  const wr = R.applyT(w);
  const dwr = R.applyT(dw);
  const a0 = R.applyT(ap);
  if (axis) {
    const V = vectorOps(dag);
    if (type === 'R')
      return {
        w: V.add(wr, V.scale(axis, qd)),
        dw: V.add(V.add(dwr, V.scale(axis, qdd)), V.scale(V.cross(wr, axis), qd)),
        acc: a0,
      };
    return {
      w: wr,
      dw: dwr,
      acc: V.add(
        V.add(a0, V.scale(V.cross(wr, axis), dag.mul(dag.constant(2), qd))),
        V.scale(axis, qdd),
      ),
    };
  }
  if (type === 'R')
    return {
      w: [wr[0], wr[1], dag.add(wr[2], qd)],
      dw: [
        dag.add(dwr[0], dag.mul(wr[1], qd)),
        dag.sub(dwr[1], dag.mul(wr[0], qd)),
        dag.add(dwr[2], qdd),
      ],
      acc: a0,
    };
  const two = dag.mul(dag.constant(2), qd);
  return {
    w: wr,
    dw: dwr,
    acc: [
      dag.add(a0[0], dag.mul(wr[1], two)),
      dag.sub(a0[1], dag.mul(wr[0], two)),
      dag.add(a0[2], qdd),
    ],
  };
}

function rotZ(dag: Dag, s: Node, c: Node, v: Vec3, transpose: boolean): Vec3 {
  return transpose
    ? [
        dag.add(dag.mul(c, v[0]), dag.mul(s, v[1])),
        dag.sub(dag.mul(c, v[1]), dag.mul(s, v[0])),
        v[2],
      ]
    : [
        dag.sub(dag.mul(c, v[0]), dag.mul(s, v[1])),
        dag.add(dag.mul(s, v[0]), dag.mul(c, v[1])),
        v[2],
      ];
}

function rotX(dag: Dag, s: Node, c: Node, v: Vec3, transpose: boolean): Vec3 {
  return transpose
    ? [
        v[0],
        dag.add(dag.mul(c, v[1]), dag.mul(s, v[2])),
        dag.sub(dag.mul(c, v[2]), dag.mul(s, v[1])),
      ]
    : [
        v[0],
        dag.sub(dag.mul(c, v[1]), dag.mul(s, v[2])),
        dag.add(dag.mul(s, v[1]), dag.mul(c, v[2])),
      ];
}

/** R = Rz(θ) Rx(α) (standard DH). */
export function rotationZX(dag: Dag, st: Node, ct: Node, sa: Node, ca: Node): Rotation {
  return {
    apply: (v) => rotZ(dag, st, ct, rotX(dag, sa, ca, v, false), false),
    applyT: (v) => rotX(dag, sa, ca, rotZ(dag, st, ct, v, true), true),
  };
}

/** R = Rx(α) Rz(θ) (modified DH). */
export function rotationXZ(dag: Dag, st: Node, ct: Node, sa: Node, ca: Node): Rotation {
  return {
    apply: (v) => rotX(dag, sa, ca, rotZ(dag, st, ct, v, false), false),
    applyT: (v) => rotZ(dag, st, ct, rotX(dag, sa, ca, v, true), true),
  };
}

function labelVec(dag: Dag, v: Vec3, name: string): Vec3 {
  v.forEach((x, k) => dag.label(x, `${name}${'xyz'[k]}`));
  return v;
}

/** Vector and 3×3 matrix operations on DAG nodes. */
export function vectorOps(dag: Dag) {
  // the products of spatial/vec3.ts on DAG nodes, and the rigid-body acceleration below
  const { add, sub, scale, dot, cross, apply, neg } = vec3Ops(dag);
  /**
   * U = [ω̇]× + [ω]×², so that U x = ω̇ × x + ω × (ω × x), the acceleration of a point x
   * fixed in a body turning with ω (Khalil & Dombre §9.5): U's products ω_a ω_b are made
   * once per link and U serves the centre of mass and the next origin alike.
   */
  const rigidMatrix = (dw: Vec3, w: Vec3): Mat3 => {
    const sq = [dag.mul(w[0], w[0]), dag.mul(w[1], w[1]), dag.mul(w[2], w[2])];
    const xy = dag.mul(w[0], w[1]);
    const xz = dag.mul(w[0], w[2]);
    const yz = dag.mul(w[1], w[2]);
    return [
      [dag.neg(dag.add(sq[1]!, sq[2]!)), dag.sub(xy, dw[2]), dag.add(xz, dw[1])],
      [dag.add(xy, dw[2]), dag.neg(dag.add(sq[0]!, sq[2]!)), dag.sub(yz, dw[0])],
      [dag.sub(xz, dw[1]), dag.add(yz, dw[0]), dag.neg(dag.add(sq[0]!, sq[1]!))],
    ];
  };
  /** ω̇ × x + ω × (ω × x) = U x */
  const rigid = (dw: Vec3, w: Vec3, x: Vec3): Vec3 => apply(rigidMatrix(dw, w), x);
  return { add, sub, scale, dot, cross, apply, rigidMatrix, rigid, neg };
}
