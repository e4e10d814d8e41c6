/**
 * Why a robot's expanded equations outgrow the term budget, and what to do instead: the
 * second half of the budget's message (CLI and page). Two causes make them large:
 *   - generic geometry: a twist, offset or URDF rotation that is not a multiple of 90°
 *     (or is a symbol) keeps every joint's sin and cos in every later entry, so D_11 of a
 *     6R arm has all 5⁵ = 3125 harmonics of q_2 … q_6;
 *   - long chains with symbolic inertials: with m_k and l_k symbols, each entry of a
 *     planar n-link arm has O(n³) monomials l_i l_j m_k, and the equations O(n⁵) terms.
 */
import type { SizeAdvice } from '../cas/term-budget';
import { evaluateExpr, MissingValueError } from '../robot/evaluate-expr';
import { quarterTurns } from '../robot/to-poly';
import type { Param, RobotModel } from '../robot/types';

/** The parameter's number, or undefined when it is given by a symbol. */
function constantOf(p: Param): number | undefined {
  try {
    return evaluateExpr(p.expr, {});
  } catch (e) {
    if (e instanceof MissingValueError) return undefined;
    throw e;
  }
}

/** A constant angle that is not a quarter turn, or an angle given by a symbol. */
function isGenericAngle(p: Param): boolean {
  const x = constantOf(p);
  return x === undefined || quarterTurns(x) === undefined;
}

/** An axis component other than 0 or ±1 (an oblique axis), or a symbol. */
function isGenericAxisComponent(p: Param): boolean {
  const x = constantOf(p);
  return x === undefined || (x !== 0 && Math.abs(x) !== 1);
}

export function sizeAdvice(model: RobotModel): SizeAdvice {
  const generic = model.links.some((l) =>
    l.origin
      ? l.origin.rpy.some(isGenericAngle) || l.origin.axis.some(isGenericAxisComponent)
      : isGenericAngle(l.alpha) || isGenericAngle(l.theta),
  );
  if (generic)
    return {
      cause:
        'Generic twists and offsets (not multiples of 90 degrees, or symbols) make the expanded equations huge',
      remedy: 'give twists that are multiples of 90 degrees',
    };
  return {
    cause: `A chain of ${model.links.length} joints with symbolic masses, lengths and inertias makes the expanded equations huge (their terms grow as the fifth power of the joints)`,
    remedy: 'give numbers for the masses, lengths and inertias',
  };
}
