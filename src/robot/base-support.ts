/**
 * What a floating base (issue 32) reaches so far: its closed form (dynamics/floating-derive.ts),
 * the recursion's numbers (eval, simulate, the centroidal quantities), all the generated code
 * (its derivatives in the tangent space) and URDF export (the base's body on base_link). The
 * routes written for a fixed base (the 1988 paper's steps and the answer checker on them,
 * identification, the grouped and base parameters) refuse a floating robot with this message
 * rather than answer for a bolted one.
 */
import { RobotConfigError, type RobotModel } from './types';

export function refuseFloating(model: Pick<RobotModel, 'base'>, what: string): void {
  if (model.base !== 'floating') return;
  throw new RobotConfigError([
    {
      path: 'base',
      message: `is "floating": ${what} is written for a fixed base and not yet for a floating one (derive, eval, simulate and codegen are); "base": "fixed" bolts the base down`,
    },
  ]);
}
