/** Forward kinematics: T_0i = A_1 A_2 ⋯ A_i (the 1988 paper's (2.2)). */
import type { RunControl } from './progress';
import { tick } from './progress';
import type { RobotPolys } from './robot-polys';
import { compose, IDENTITY, type Transform } from './vec';

export function baseTransforms(robot: RobotPolys, control?: RunControl): Transform[] {
  const T: Transform[] = [];
  let prev = IDENTITY;
  robot.links.forEach((link, i) => {
    tick(control, 'transforms', i, robot.n);
    prev = i === 0 ? link.A : compose(prev, link.A);
    T.push(prev);
  });
  return T;
}
