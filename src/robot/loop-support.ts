/**
 * What closed loops (issue 33 part 2: `loops`, passive joints) and contacts (part 3:
 * `contacts`) reach so far: eval, simulate and codegen (numeric/closed-chain.ts,
 * numeric/contact-dynamics.ts, codegen/loop-functions.ts, codegen/contact-functions.ts), and
 * for loops the page's simulation. Every other route (the closed form, identification, the
 * frame functions, URDF export, the page's panels for contacts) is written for an open tree
 * without contacts and refuses such a robot with this message rather than answer for the
 * tree with its loops cut or its feet in the air.
 */
import { RobotConfigError, type RobotModel } from './types';

export function refuseConstraints(
  model: Pick<RobotModel, 'loops' | 'contacts'>,
  what: string,
): void {
  if (model.loops && model.loops.length > 0) {
    const k = model.loops.length;
    throw new RobotConfigError([
      {
        path: 'loops',
        message: `closes ${k === 1 ? 'a loop' : `${k} loops`}: ${what} is written for open chains and not yet for closed ones (eval, simulate and codegen are); without "loops" (and "actuated": false) the robot is its open tree`,
      },
    ]);
  }
  if (model.contacts && model.contacts.length > 0) {
    const k = model.contacts.length;
    throw new RobotConfigError([
      {
        path: 'contacts',
        message: `holds ${k === 1 ? 'a contact' : `${k} contacts`}: ${what} is written for robots without contacts and not yet with them (eval, simulate and codegen are); without "contacts" the robot moves free`,
      },
    ]);
  }
}
