/**
 * Numeric recursive Newton-Euler inverse dynamics: algorithms/newton-euler.ts on doubles,
 * the numeric check of the closed form (which stays the independent route: canonical
 * polynomials, Lagrange-Euler or energy).
 *
 *   rnea(robot, q, qd, qdd, gravityOn) → τ ∈ ℝⁿ   (Ia q̈ included, friction apart)
 *
 * M by composite rigid bodies (algorithms/composite-rigid-body.ts, Walker & Orin method 3).
 */
import type { NumericRobot } from './numeric-robot';
import { centroidal, type Centroidal } from '../algorithms/centroidal';
import { compositeMassMatrix } from '../algorithms/composite-rigid-body';
import { choleskyOrPivot, choleskySubstitute } from './cholesky';
import { coordinatesOf } from '../model/coordinates';
import { treeOffset } from '../model/robot-scalars';
import { newtonEuler, newtonEulerLinks, type NewtonEulerLink } from '../algorithms/newton-euler';
import { numberField } from '../spatial/field';

const links = new WeakMap<NumericRobot, NewtonEulerLink<number>[]>();

/** The robot's links for the recursion, made once per robot. */
export function linksOf(robot: NumericRobot): NewtonEulerLink<number>[] {
  let l = links.get(robot);
  if (!l) links.set(robot, (l = newtonEulerLinks(numberField, robot)));
  return l;
}

export function rnea(
  robot: NumericRobot,
  q: readonly number[],
  qd: readonly number[],
  qdd: readonly number[],
  gravityOn = true,
): number[] {
  return newtonEuler(numberField, linksOf(robot), {
    q,
    qd,
    qdd,
    ...(gravityOn ? { gravity: robot.gravity } : {}),
  });
}

/** M(q) (Ia on its diagonal) by composite rigid bodies. */
export function massMatrixN(robot: NumericRobot, q: ArrayLike<number>): number[][] {
  return compositeMassMatrix(numberField, linksOf(robot), q);
}

export interface DynamicsAtState {
  tau: number[];
  M: number[][];
  G: number[];
  Cqd: number[];
}

/** τ (friction included), M (by composite rigid bodies), G and C q̇ by Newton-Euler. */
export function newtonEulerDynamics(
  robot: NumericRobot,
  q: readonly number[],
  qd: readonly number[],
  qdd: readonly number[],
): DynamicsAtState {
  const n = coordinatesOf(linksOf(robot)).nv;
  const zero = new Array<number>(n).fill(0);
  const G = rnea(robot, q, zero, zero, true);
  const Cqd = rnea(robot, q, qd, zero, false);
  const M = massMatrixN(robot, q);
  const F = frictionTorque(robot, qd);
  const tau = rnea(robot, q, qd, qdd, true).map((t, i) => t + F[i]!);
  return { tau, M, G, Cqd };
}

/**
 * τ_f,i = Fv_i q̇_i + Fc_i sgn(q̇_i), the joints' friction (part of τ, not of C q̇), at each
 * joint's velocity coordinate (a floating base's six have none).
 */
export function frictionTorque(robot: NumericRobot, qd: ArrayLike<number>): number[] {
  const at = coordinatesOf(linksOf(robot));
  const out = new Array<number>(at.nv).fill(0);
  const shift = treeOffset(robot);
  robot.links.forEach((l, i) => {
    const k = at.iv[i + shift]!;
    out[k] = l.viscous * qd[k]! + l.coulomb * Math.sign(qd[k]!);
  });
  return out;
}

/**
 * q̈ (or a floating robot's v̇: base and joints) for the generalized forces τ (nv; a floating
 * base's six its wrench, 0 when it floats free), friction apart: M v̇ = τ − (C v + G), by
 * Cholesky. Pinocchio's aba computes the same by articulated bodies.
 */
export function forwardDynamicsN(
  robot: NumericRobot,
  q: readonly number[],
  qd: readonly number[],
  tau: ArrayLike<number>,
): number[] {
  const nv = coordinatesOf(linksOf(robot)).nv;
  const h = rnea(robot, q, qd, new Array<number>(nv).fill(0), true);
  const M = massMatrixN(robot, q).flat();
  const b = new Float64Array(nv);
  for (let i = 0; i < nv; i++) b[i] = tau[i]! - h[i]!;
  // (numbers carry no names: the joint is numbered; callers with the model name it)
  const L = massMatrixFactor(
    robot.links.map(() => ({})),
    M,
  );
  if (typeof L === 'string') throw new RangeError(L);
  const x = new Float64Array(nv);
  choleskySubstitute(L, nv, b, x);
  return Array.from(x);
}

/**
 * A Cholesky pivot of M below this share of M's largest diagonal entry is round-off: M is
 * singular there (a robot's light wrist gives 1e-5; a massless finger, 1e-17).
 */
export const SINGULAR_INERTIA = 1e-12;

/**
 * Why M (row-major, at some q) has no inverse, naming the first coordinate whose Cholesky pivot
 * is round-off (a joint that moves no mass or inertia about its axis: massless links); or
 * undefined when M is positive definite.
 */
export function singularCoordinate(
  /** the robot's joints (a RobotModel's links name them) */
  joints: readonly { readonly name?: string }[],
  M: ArrayLike<number>,
): string | undefined {
  const r = massMatrixFactor(joints, M);
  return typeof r === 'string' ? r : undefined;
}

/** M's Cholesky factor, or why M has none (singularCoordinate's message). */
function massMatrixFactor(
  joints: readonly { readonly name?: string }[],
  M: ArrayLike<number>,
): Float64Array | string {
  const nv = Math.round(Math.sqrt(M.length));
  let largest = 0;
  for (let i = 0; i < nv; i++) largest = Math.max(largest, Math.abs(M[i * nv + i]!));
  const r = choleskyOrPivot(M, nv, SINGULAR_INERTIA * largest);
  if ('L' in r) return r.L;
  const { column: j, pivot } = r;
  const shift = nv - joints.length;
  const name = joints[j - shift]?.name;
  const which =
    j < shift
      ? `the floating base's ${['vx', 'vy', 'vz', 'ωx', 'ωy', 'ωz'][j]}`
      : `joint ${j - shift + 1}${name ? ` (${name})` : ''}`;
  return `M is singular (${which} moves no mass or inertia that the others do not: its pivot ${pivot.toExponential(2)} is round-off of the largest diagonal ${largest.toPrecision(3)}): there are no forward dynamics; give its links a mass and inertia, or lock the joint`;
}

/** The centroidal quantities at (q, v) (algorithms/centroidal.ts). */
export function centroidalN(
  robot: NumericRobot,
  q: readonly number[],
  qd: readonly number[],
): Centroidal<number> {
  return centroidal(numberField, linksOf(robot), q, qd);
}
