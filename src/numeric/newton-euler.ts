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
import { compositeMassMatrix } from '../algorithms/composite-rigid-body';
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
  const n = robot.links.length;
  const zero = new Array<number>(n).fill(0);
  const G = rnea(robot, q, zero, zero, true);
  const Cqd = rnea(robot, q, qd, zero, false);
  const M = massMatrixN(robot, q);
  const F = frictionTorque(robot, qd);
  const tau = rnea(robot, q, qd, qdd, true).map((t, i) => t + F[i]!);
  return { tau, M, G, Cqd };
}

/** τ_f,i = Fv_i q̇_i + Fc_i sgn(q̇_i), the joints' friction (part of τ, not of C q̇). */
export function frictionTorque(robot: NumericRobot, qd: ArrayLike<number>): number[] {
  return robot.links.map((l, i) => l.viscous * qd[i]! + l.coulomb * Math.sign(qd[i]!));
}
