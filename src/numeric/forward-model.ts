/**
 * What the simulation needs of a robot's dynamics: q̈ from (q, q̇, τ), G(q) and the
 * energy. Two implementations: the compiled closed-form equations (compiled-dynamics.ts)
 * and, as the independent reference, numeric Newton-Euler (M by columns, then a solve).
 */
import { choleskySolve } from './compiled-dynamics';
import { configurationChart, type ConfigurationChart } from './configuration';
import { linksOf, massMatrixN, rnea } from './newton-euler';
import { treeKinematics } from '../algorithms/frame-kinematics';
import { numberField } from '../spatial/field';
import type { NumericRobot } from './numeric-robot';

export interface ForwardModel {
  /** velocity coordinates (q̇, q̈, τ) */
  readonly n: number;
  /**
   * The configuration's chart where q is not q̇'s integral (a floating base's quaternion:
   * numeric/configuration.ts); absent, q has n entries and moves by q̇.
   */
  readonly chart?: ConfigurationChart;
  /** the leading coordinates no actuator drives (a floating base's six): τ = 0 there */
  readonly unactuated?: number;
  forward(
    q: ArrayLike<number>,
    qd: ArrayLike<number>,
    tau: ArrayLike<number>,
    qdd: Float64Array,
  ): void;
  gravity(q: ArrayLike<number>, G: Float64Array): void;
  /** D (row-major n×n), C q̇ and G at (q, q̇): for the step that treats friction implicitly. */
  evaluate(
    q: ArrayLike<number>,
    qd: ArrayLike<number>,
    D: Float64Array,
    Cqd: Float64Array,
    G: Float64Array,
  ): void;
  energy(q: ArrayLike<number>, qd: ArrayLike<number>): { kinetic: number; potential: number };
}

/**
 * Forward dynamics by Newton-Euler: C q̇ + G by the recursion, M by composite rigid bodies
 * (Walker & Orin method 3), then a Cholesky solve.
 */
export function newtonEulerModel(robot: NumericRobot): ForwardModel {
  const chart = robot.floating ? configurationChart(robot) : undefined;
  const n = chart?.nv ?? robot.links.length;
  const zero = new Array<number>(n).fill(0);
  const M = new Float64Array(n * n);
  const L = new Float64Array(n * n);
  const b = new Float64Array(n);
  const massMatrix = (qa: number[]) => {
    const rows = massMatrixN(robot, qa);
    for (let i = 0; i < n; i++) for (let k = 0; k < n; k++) M[i * n + k] = rows[i]![k]!;
  };
  return {
    n,
    ...(chart ? { chart, unactuated: 6 } : {}),
    forward(q, qd, tau, qdd) {
      const qa = Array.from(q);
      const h = rnea(robot, qa, Array.from(qd), zero, true); // C q̇ + G
      massMatrix(qa);
      for (let i = 0; i < n; i++) b[i] = tau[i]! - h[i]!;
      choleskySolve(M, n, L, b, qdd);
    },
    gravity(q, G) {
      const g = rnea(robot, Array.from(q), zero, zero, true);
      for (let i = 0; i < n; i++) G[i] = g[i]!;
    },
    evaluate(q, qd, D, Cqd, G) {
      const qa = Array.from(q);
      const g = rnea(robot, qa, zero, zero, true);
      const h = rnea(robot, qa, Array.from(qd), zero, true);
      massMatrix(qa);
      D.set(M);
      for (let i = 0; i < n; i++) {
        G[i] = g[i]!;
        Cqd[i] = h[i]! - g[i]!;
      }
    },
    energy(q, qd) {
      const qa = Array.from(q);
      massMatrix(qa);
      let kinetic = 0;
      for (let i = 0; i < n; i++)
        for (let k = 0; k < n; k++) kinetic += 0.5 * qd[i]! * M[i * n + k]! * qd[k]!;
      return { kinetic, potential: potentialN(robot, qa) };
    },
  };
}

/**
 * V = −Σ m_i g·⁰c_i, the centres of mass placed by the one forward kinematics of the tree
 * (algorithms/frame-kinematics.ts), so that a link's parent is its own, not the link before.
 */
export function potentialN(robot: NumericRobot, q: readonly number[]): number {
  const links = linksOf(robot);
  const kin = treeKinematics(numberField, links, q);
  let V = 0;
  links.forEach(({ body: b }, i) => {
    const [mass, com] =
      b.kind === 'com' ? [b.mass, b.com] : [b.body.M, b.body.MS.map((x) => x / b.body.M)];
    const { R, p } = kin.poses[i]!;
    const c = [0, 1, 2].map(
      (r) => R[r]![0]! * com[0]! + R[r]![1]! * com[1]! + R[r]![2]! * com[2]! + p[r]!,
    );
    V -= mass * (robot.gravity[0] * c[0]! + robot.gravity[1] * c[1]! + robot.gravity[2] * c[2]!);
  });
  return V;
}
