/**
 * What closed loops (issue 33 part 2: `loops`, passive joints) reach so far: eval and
 * simulate, in the actuated joints (numeric/closed-chain.ts). Every other route (the closed
 * form, codegen, identification, the frame functions, URDF export, the page) is written for
 * an open tree and refuses a robot with loops with this message rather than answer for the
 * tree with its loops cut.
 */
import { RobotConfigError, type RobotModel } from './types';

export function refuseLoops(model: Pick<RobotModel, 'loops'>, what: string): void {
  if (!model.loops || model.loops.length === 0) return;
  throw new RobotConfigError([
    {
      path: 'loops',
      message: `closes ${model.loops.length === 1 ? 'a loop' : `${model.loops.length} loops`}: ${what} is written for open chains and not yet for closed ones (eval and simulate are); without "loops" (and "actuated": false) the robot is its open tree`,
    },
  ]);
}
