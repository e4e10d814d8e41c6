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
import { hasGenericAngles, hasObliqueAxes } from '../robot/generic-geometry';
import type { RobotModel } from '../robot/types';

export function sizeAdvice(model: RobotModel): SizeAdvice {
  const generic = hasGenericAngles(model) || hasObliqueAxes(model);
  if (generic)
    return {
      cause:
        'Generic twists and offsets (not multiples of 90 degrees, or symbols) make the expanded equations huge',
      remedy: 'give twists that are multiples of 90 degrees',
    };
  const kind = model.links.some((l, i) => (l.parent ?? i - 1) !== i - 1) ? 'tree' : 'chain';
  // what is symbolic, said only where something is (a URDF's robot has every number)
  if (model.symbols.length > 0)
    return {
      cause: `A ${kind} of ${model.links.length} joints with symbolic masses, lengths and inertias makes the expanded equations huge (their terms grow as the fifth power of the joints)`,
      remedy: 'give numbers for the masses, lengths and inertias',
    };
  return {
    cause: `A ${kind} of ${model.links.length} joints makes the expanded equations too large to print whole, every number given as it is`,
    remedy:
      'read the significant terms only (a significance threshold), or a part of the robot (import one chain with --tip)',
  };
}
