/**
 * How a coupled robot's coordinates are named in messages, files and headers (issue 33): for
 * mimic joints the independent joints, and which joint follows which; for a `coupling`
 * matrix, y1 … ym.
 */
import type { Coupling } from './coupling';
import type { RobotModel } from '../robot/types';

/** Joint i (0-based) as a reader finds it: its number and, when it has one, its name. */
function jointName(model: Pick<RobotModel, 'links'>, i: number): string {
  const name = model.links[i]!.name;
  return name ? `joint ${i + 1} ("${name}")` : `joint ${i + 1}`;
}

/** One sentence: how many coordinates, and what they are. */
export function coupledCoordinatesText(model: Pick<RobotModel, 'links'>, c: Coupling): string {
  if (!c.independent)
    return `the robot's ${c.n} joints are coupled (its "coupling" matrix) to ${c.m} coordinates y1 … y${c.m}, q = G y + q0`;
  const followers = c.primary!.flatMap((p, i) =>
    p === i
      ? []
      : [
          `${jointName(model, i)} = ${formatNumber(c.G[i]![c.independent!.indexOf(p)]!)}*q${p + 1}${c.offset[i] ? ` ${c.offset[i]! < 0 ? '-' : '+'} ${formatNumber(Math.abs(c.offset[i]!))}` : ''}`,
        ],
  );
  return `the robot has ${c.m} independent joints (${c.independent.map((j) => j + 1).join(', ')}), one value each; ${followers.join(', ')} (mimic)`;
}

function formatNumber(x: number): string {
  return String(Number(x.toPrecision(12)));
}
