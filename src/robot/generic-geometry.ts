/**
 * Geometry that makes the expanded closed form grow without end: angles and axes whose
 * sines, cosines and components are neither 0 nor ±1. Read by the choice of the recursion
 * over the closed form (numeric/dynamics-spec.ts) and by the budget's advice
 * (dynamics/size-advice.ts).
 */
import { evaluateExpr } from './evaluate-expr';
import { freeSymbols, type ExprNode } from './expr';
import { quarterTurns } from './to-poly';
import type { RobotModel } from './types';

/** A constant expression's number (symbols: undefined). */
function constantOf(e: ExprNode): number | undefined {
  return freeSymbols(e).size === 0 ? evaluateExpr(e, {}) : undefined;
}

/**
 * The most joints for which the closed form is tried when nobody asked for it (eval, the
 * simulation): a 32-joint humanoid's is over the default term budget already, and the budget
 * trips only after seconds of work; the recursion agrees with the closed form to 1e-12
 * wherever both exist.
 */
export const CLOSED_FORM_MAX_JOINTS = 32;

/**
 * A twist α, offset θ or urdf rpy angle that is a symbol, or a number that is not a quarter turn
 * (quarterTurns): there the closed form's exact sines and cosines grow without end.
 */
export function hasGenericAngles(model: RobotModel): boolean {
  const quarterTurn = (e: ExprNode) => {
    const x = constantOf(e);
    return x !== undefined && quarterTurns(x) !== undefined;
  };
  return model.links.some(
    (l) =>
      !quarterTurn(l.alpha.expr) ||
      !quarterTurn(l.theta.expr) ||
      (l.origin?.rpy.some((x) => !quarterTurn(x.expr)) ?? false),
  );
}

/** A urdf joint axis with a component other than 0 or ±1 (an oblique axis), or a symbol. */
export function hasObliqueAxes(model: RobotModel): boolean {
  return model.links.some(
    (l) =>
      l.origin?.axis.some((p) => {
        const x = constantOf(p.expr);
        return x === undefined || (x !== 0 && Math.abs(x) !== 1);
      }) ?? false,
  );
}
