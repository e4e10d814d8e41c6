/**
 * Numeric recursive Newton-Euler inverse dynamics (Luh, Walker & Paul 1980; Craig ch. 6),
 * written separately from the symbolic core as its independent check.
 *
 *   rnea(robot, q, qd, qdd, gravityOn) → τ ∈ ℝⁿ
 *
 * Outward pass in link frames (base acceleration −g stands in for gravity), inward pass
 * for forces and moments; standard DH joints act about z_{i−1} through O_{i−1}, modified
 * DH joints about z_i through O_i, urdf joints about their axis k through O_i. Actuator inertia adds Ia_i q̈_i.
 * M by columns: M e_k = τ(q, 0, e_k) without gravity (Walker & Orin method 1).
 */
import type { Mat3n, NumericRobot, Vec3n } from './numeric-robot';
import { numberField } from '../spatial/field';
import { vec3Ops } from '../spatial/vec3';

// the products of spatial/vec3.ts on doubles (the same writing as the generated code's)
const V = vec3Ops(numberField);
const crossN = (a: Vec3n, b: Vec3n) => V.cross(a, b) as Vec3n;
const addN = (a: Vec3n, b: Vec3n) => V.add(a, b) as Vec3n;
const scaleN = (a: Vec3n, s: number) => V.scale(a, s) as Vec3n;
const dotN = V.dot;
const mulN = (R: Mat3n, v: Vec3n) => V.apply(R, v) as Vec3n;
const mulTN = (R: Mat3n, v: Vec3n) => V.applyT(R, v) as Vec3n;

/** Rotation and translation of link i's DH transform at joint value q. */
export function linkTransformN(robot: NumericRobot, i: number, q: number): { R: Mat3n; p: Vec3n } {
  const l = robot.links[i]!;
  if (l.origin) {
    // urdf: revolute (F·Rot(k, q), xyz); prismatic (F, xyz + F k q)
    const { F, xyz, axis } = l.origin;
    if (l.type === 'P') return { R: F, p: addN(xyz, scaleN(mulN(F, axis), q)) };
    const [c, s] = [Math.cos(q), Math.sin(q)];
    const [x, y, z] = axis;
    const rot: Mat3n = [
      [c + (1 - c) * x * x, (1 - c) * x * y - s * z, (1 - c) * x * z + s * y],
      [(1 - c) * y * x + s * z, c + (1 - c) * y * y, (1 - c) * y * z - s * x],
      [(1 - c) * z * x - s * y, (1 - c) * z * y + s * x, c + (1 - c) * z * z],
    ];
    const col = (j: number): Vec3n => mulN(F, [rot[0][j]!, rot[1][j]!, rot[2][j]!]);
    const [c0, c1, c2] = [col(0), col(1), col(2)];
    return {
      R: [
        [c0[0], c1[0], c2[0]],
        [c0[1], c1[1], c2[1]],
        [c0[2], c1[2], c2[2]],
      ],
      p: xyz,
    };
  }
  const th = l.type === 'R' ? l.theta + q : l.theta;
  const d = l.type === 'P' ? l.d + q : l.d;
  const [ct, st, ca, sa] = [Math.cos(th), Math.sin(th), Math.cos(l.alpha), Math.sin(l.alpha)];
  if (robot.convention === 'standard') {
    return {
      R: [
        [ct, -st * ca, st * sa],
        [st, ct * ca, -ct * sa],
        [0, sa, ca],
      ],
      p: [l.a * ct, l.a * st, d],
    };
  }
  return {
    R: [
      [ct, -st, 0],
      [st * ca, ct * ca, -sa],
      [st * sa, ct * sa, ca],
    ],
    p: [l.a, -sa * d, ca * d],
  };
}

const EZN: Vec3n = [0, 0, 1];

export function rnea(
  robot: NumericRobot,
  q: readonly number[],
  qd: readonly number[],
  qdd: readonly number[],
  gravityOn = true,
): number[] {
  const n = robot.links.length;
  const standard = robot.convention === 'standard';
  const Rs: Mat3n[] = [];
  const ps: Vec3n[] = [];
  const F: Vec3n[] = [];
  const N: Vec3n[] = [];
  let w: Vec3n = [0, 0, 0];
  let dw: Vec3n = [0, 0, 0];
  let a: Vec3n = gravityOn ? scaleN(robot.gravity, -1) : [0, 0, 0];
  for (let i = 0; i < n; i++) {
    const l = robot.links[i]!;
    const { R, p } = linkTransformN(robot, i, q[i]!);
    Rs.push(R);
    ps.push(p);
    const rev = l.type === 'R';
    let wi: Vec3n;
    let dwi: Vec3n;
    let ai: Vec3n;
    if (standard) {
      // in frame i−1, then rotated into frame i
      const wp = rev ? addN(w, scaleN(EZN, qd[i]!)) : w;
      const dwp = rev ? addN(addN(dw, scaleN(EZN, qdd[i]!)), crossN(w, scaleN(EZN, qd[i]!))) : dw;
      let ap = addN(a, addN(crossN(dwp, p), crossN(wp, crossN(wp, p))));
      if (!rev)
        ap = addN(ap, addN(scaleN(EZN, qdd[i]!), crossN(scaleN(w, 2), scaleN(EZN, qd[i]!))));
      wi = mulTN(R, wp);
      dwi = mulTN(R, dwp);
      ai = mulTN(R, ap);
    } else {
      const k = l.origin?.axis ?? EZN; // the joint axis in frame i
      const ap = addN(a, addN(crossN(dw, p), crossN(w, crossN(w, p))));
      const wr = mulTN(R, w);
      const dwr = mulTN(R, dw);
      if (rev) {
        wi = addN(wr, scaleN(k, qd[i]!));
        dwi = addN(addN(dwr, scaleN(k, qdd[i]!)), crossN(wr, scaleN(k, qd[i]!)));
        ai = mulTN(R, ap);
      } else {
        wi = wr;
        dwi = dwr;
        ai = addN(mulTN(R, ap), addN(scaleN(k, qdd[i]!), crossN(scaleN(wr, 2), scaleN(k, qd[i]!))));
      }
    }
    const r = l.com;
    const ac = addN(ai, addN(crossN(dwi, r), crossN(wi, crossN(wi, r))));
    F.push(scaleN(ac, l.mass));
    const I = l.inertiaCom;
    N.push(addN(mulN(I, dwi), crossN(wi, mulN(I, wi))));
    w = wi;
    dw = dwi;
    a = ai;
  }
  const tau = new Array<number>(n).fill(0);
  let f: Vec3n = [0, 0, 0];
  let nm: Vec3n = [0, 0, 0];
  for (let i = n - 1; i >= 0; i--) {
    const l = robot.links[i]!;
    let fc: Vec3n = [0, 0, 0];
    let nc: Vec3n = [0, 0, 0];
    if (i + 1 < n) {
      // forces of link i+1 on link i, rotated into frame i; acting at O_{i+1}
      fc = mulN(Rs[i + 1]!, f);
      nc = addN(mulN(Rs[i + 1]!, nm), crossN(ps[i + 1]!, fc));
    }
    const fi = addN(F[i]!, fc);
    const ni = addN(addN(N[i]!, crossN(l.com, F[i]!)), nc);
    // moment about O_i in frame i
    let axis: Vec3n;
    let moment: Vec3n = ni;
    if (standard) {
      axis = mulTN(Rs[i]!, EZN);
      // about O_{i−1}: n + (O_i − O_{i−1}) × f, with O_i − O_{i−1} = Rᵀ p in frame i
      moment = addN(ni, crossN(mulTN(Rs[i]!, ps[i]!), fi));
    } else axis = l.origin?.axis ?? EZN;
    tau[i] = (l.type === 'R' ? dotN(moment, axis) : dotN(fi, axis)) + l.Ia * qdd[i]!;
    f = fi;
    nm = ni;
  }
  return tau;
}

export interface DynamicsAtState {
  tau: number[];
  M: number[][];
  G: number[];
  Cqd: number[];
}

/** τ (friction included), M (by columns), G and C q̇ by Newton-Euler. */
export function newtonEulerDynamics(
  robot: NumericRobot,
  q: readonly number[],
  qd: readonly number[],
  qdd: readonly number[],
): DynamicsAtState {
  const n = robot.links.length;
  const zero = new Array<number>(n).fill(0);
  const G = rnea(robot, q, zero, zero, true);
  const Cqd = rnea(robot, q, qd, zero, false);
  const M: number[][] = Array.from({ length: n }, () => new Array<number>(n).fill(0));
  for (let k = 0; k < n; k++) {
    const e = zero.slice();
    e[k] = 1;
    const col = rnea(robot, q, zero, e, false);
    for (let i = 0; i < n; i++) M[i]![k] = col[i]!;
  }
  const F = frictionTorque(robot, qd);
  const tau = rnea(robot, q, qd, qdd, true).map((t, i) => t + F[i]!);
  return { tau, M, G, Cqd };
}

/** τ_f,i = Fv_i q̇_i + Fc_i sgn(q̇_i), the joints' friction (part of τ, not of C q̇). */
export function frictionTorque(robot: NumericRobot, qd: ArrayLike<number>): number[] {
  return robot.links.map((l, i) => l.viscous * qd[i]! + l.coulomb * Math.sign(qd[i]!));
}
