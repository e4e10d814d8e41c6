/**
 * The standard parameters' regressor Y(q, q̇, q̈) by numeric Newton-Euler (Atkeson, An &
 * Hollerbach 1986; Khalil & Dombre 2002 §12.4.3): an independent route to the closed form
 * of regressor.ts, and the fast one for fitting long logs.
 *
 * Forward pass in Khalil's frames (modified DH): ω_j, ω̇_j and the origin's acceleration
 * v̇_j (gravity as the base's acceleration −g). The wrench of link j about O_j is linear in
 * its parameters π_j = (XX XY XZ YY YZ ZZ MX MY MZ M):
 *
 *   F_j = M v̇ + ω̇ × MS + ω × (ω × MS),   N_j = J ω̇ + ω × (J ω) + MS × v̇,
 *
 * so each parameter's column is the wrench with that parameter 1 and the others 0. Each
 * column is carried down the chain, f_i = R_{i+1} f, n_i = R_{i+1} n + p_{i+1} × f_i, and
 * Y_{i,·} is its component along joint i's axis (n_z for a revolute joint, f_z for a
 * prismatic one). Ia_j, Fv_j, Fc_j add q̈_j, q̇_j, sgn q̇_j to τ_j.
 */
import { linkTransformN } from '../numeric/newton-euler';
import { numericRobot, type Mat3n, type NumericRobot, type Vec3n } from '../numeric/numeric-robot';
import type { IdentificationModel } from './standard-params';

export interface NumericRegressor {
  readonly n: number;
  /** the standard parameters' count (idm.params) */
  readonly P: number;
  /** Y (n × P, row-major) at a state into `out` */
  evaluate(
    q: ArrayLike<number>,
    qd: ArrayLike<number>,
    qdd: ArrayLike<number>,
    out: Float64Array,
  ): void;
}

type V = Vec3n;
const cross = (a: V, b: V): V => [
  a[1] * b[2] - a[2] * b[1],
  a[2] * b[0] - a[0] * b[2],
  a[0] * b[1] - a[1] * b[0],
];
const add = (a: V, b: V): V => [a[0] + b[0], a[1] + b[1], a[2] + b[2]];
const mul = (R: Mat3n, v: V): V => [
  R[0][0] * v[0] + R[0][1] * v[1] + R[0][2] * v[2],
  R[1][0] * v[0] + R[1][1] * v[1] + R[1][2] * v[2],
  R[2][0] * v[0] + R[2][1] * v[1] + R[2][2] * v[2],
];
const mulT = (R: Mat3n, v: V): V => [
  R[0][0] * v[0] + R[1][0] * v[1] + R[2][0] * v[2],
  R[0][1] * v[0] + R[1][1] * v[1] + R[2][1] * v[2],
  R[0][2] * v[0] + R[1][2] * v[1] + R[2][2] * v[2],
];

/** The six unit tensors of XX XY XZ YY YZ ZZ, applied to x. */
const UNIT_J: readonly ((x: V) => V)[] = [
  (x) => [x[0], 0, 0],
  (x) => [x[1], x[0], 0],
  (x) => [x[2], 0, x[0]],
  (x) => [0, x[1], 0],
  (x) => [0, x[2], x[1]],
  (x) => [0, 0, x[2]],
];
const E: readonly V[] = [
  [1, 0, 0],
  [0, 1, 0],
  [0, 0, 1],
];

/** Throws RobotConfigError naming a geometry symbol without a number. */
export function numericRegressor(idm: IdentificationModel): NumericRegressor {
  const robot: NumericRobot = numericRobot(idm.robot.model);
  const n = robot.links.length;
  const P = idm.params.length;
  const perLink = P / n;
  const friction = idm.friction;
  const g = robot.gravity;
  return {
    n,
    P,
    evaluate(q, qd, qdd, out) {
      out.fill(0);
      const Rs: Mat3n[] = [];
      const ps: V[] = [];
      const cols: [V, V][][] = [];
      let w: V = [0, 0, 0];
      let dw: V = [0, 0, 0];
      let acc: V = [-g[0], -g[1], -g[2]];
      for (let j = 0; j < n; j++) {
        const l = robot.links[j]!;
        const { R, p } = linkTransformN(robot, j, q[j]!);
        Rs.push(R);
        ps.push(p);
        // modified DH: O_j = O_{j−1} + p in frame j−1; joint j about z_j
        const ap = add(acc, add(cross(dw, p), cross(w, cross(w, p))));
        const wr = mulT(R, w);
        const dwr = mulT(R, dw);
        if (l.type === 'R') {
          w = [wr[0], wr[1], wr[2] + qd[j]!];
          dw = add(add(dwr, [0, 0, qdd[j]!]), cross(wr, [0, 0, qd[j]!]));
          acc = mulT(R, ap);
        } else {
          w = wr;
          dw = dwr;
          acc = add(add(mulT(R, ap), cross(wr, [0, 0, 2 * qd[j]!])), [0, 0, qdd[j]!]);
        }
        const c: [V, V][] = [];
        for (const J of UNIT_J) c.push([[0, 0, 0], add(J(dw), cross(w, J(w)))]);
        for (const e of E) c.push([add(cross(dw, e), cross(w, cross(w, e))), cross(e, acc)]);
        c.push([acc, [0, 0, 0]]);
        cols.push(c);
      }
      for (let j = 0; j < n; j++) {
        for (let k = 0; k < 10; k++) {
          let [f, m] = cols[j]![k]!;
          for (let i = j; i >= 0; i--) {
            if (i < j) {
              const R = Rs[i + 1]!;
              f = mul(R, f);
              m = add(mul(R, m), cross(ps[i + 1]!, f));
            }
            out[i * P + j * perLink + k] = robot.links[i]!.type === 'R' ? m[2] : f[2];
          }
        }
        out[j * P + j * perLink + 10] = qdd[j]!;
        if (friction) {
          out[j * P + j * perLink + 11] = qd[j]!;
          out[j * P + j * perLink + 12] = Math.sign(qd[j]!);
        }
      }
    },
  };
}
