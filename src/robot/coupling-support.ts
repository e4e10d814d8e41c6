/**
 * What coupled joints (issue 33 part 1: links' `mimic`, a `coupling` block) reach so far: the
 * closed form in the independent coordinates, eval, simulate, all the generated code and
 * identification (the numeric route). The routes written for independent joints (the 1988
 * paper's steps and the answer checker, the grouped and base parameters in generated code, the
 * closed form's and the generated frame functions, wrenches in simulation, a floating base's
 * closed form)
 * refuse a coupled robot with this message rather than answer for its uncoupled tree.
 */
import { RobotConfigError, type RobotModel } from './types';

export function refuseCoupled(model: Pick<RobotModel, 'links' | 'coupling'>, what: string): void {
  const mimic = model.links.findIndex((l) => l.mimic);
  if (mimic < 0 && !model.coupling) return;
  throw new RobotConfigError([
    {
      path: mimic >= 0 ? `links[${mimic}].mimic` : 'coupling',
      message: `couples the joints: ${what} is written for independent joints and not yet for coupled ones (derive, eval, simulate, codegen and identify are); without ${mimic >= 0 ? '"mimic" (dynagen import --no-mimic, or the page\'s "mimic" box off)' : '"coupling"'} each joint is its own`,
    },
  ]);
}
