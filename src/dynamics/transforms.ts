/**
 * Forward kinematics: T_0i = A_1 A_2 ⋯ A_i (the 1988 paper's (2.2)); on a tree, the
 * product along the path from the base, T_0i = T_0,parent(i) A_i.
 */
import type { RunControl } from './progress';
import { tick } from './progress';
import type { RobotPolys } from './robot-polys';
import { compose, type Transform } from './vec';

export function baseTransforms(robot: RobotPolys, control?: RunControl): Transform[] {
  const T: Transform[] = [];
  robot.links.forEach((link, i) => {
    tick(control, 'transforms', i, robot.n);
    const parent = robot.parents[i]!;
    T.push(parent < 0 ? link.A : compose(T[parent]!, link.A));
  });
  return T;
}
