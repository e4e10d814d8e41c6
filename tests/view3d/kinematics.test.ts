import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import { derive } from '../../src/dynamics/derive';
import { numericRobot } from '../../src/numeric/numeric-robot';
import { stateValues } from '../../src/numeric/state-values';
import { parseRobotOrThrow } from '../../src/robot/parse';
import { armPose } from '../../src/view3d/kinematics';
import { rng } from '../helpers/random';
import { randomRobot, randomState } from '../helpers/random-robot';

const EX = join(__dirname, '../../examples');

describe('the drawn arm', () => {
  const models = [
    parseRobotOrThrow(JSON.parse(readFileSync(join(EX, 'puma560.json'), 'utf8'))),
    parseRobotOrThrow(JSON.parse(readFileSync(join(EX, 'panda7-symbolic.json'), 'utf8'))),
    parseRobotOrThrow(randomRobot(rng(4), { n: 4, convention: 'modified', symbolic: 0.3 })),
  ];
  for (const model of models) {
    it(`${model.name}: its frames are the derived T_0i, its bodies join the frame origins`, () => {
      const d = derive(model);
      const robot = numericRobot(model);
      const s = randomState(rng(8), d.n);
      const pose = armPose(robot, s.q);
      const v = stateValues(d, s);
      d.T0.forEach((T, i) => {
        const F = pose.frames[i + 1]!;
        for (let r = 0; r < 3; r++) {
          for (let c = 0; c < 3; c++)
            expect(F[r * 4 + c]!).toBeCloseTo(T.R[r]![c]!.evaluate(v), 10);
          expect(F[r * 4 + 3]!).toBeCloseTo(T.p[r]!.evaluate(v), 10);
        }
        // a body starts where the previous frame is and ends at this frame's origin
        const [start, , end] = pose.bodies[i]!;
        const P = pose.frames[i]!;
        // (the parent's origin, up to the sign of a zero)
        start.forEach((x, r) => expect(x).toBeCloseTo(P[r * 4 + 3]!, 15));
        end.forEach((x, r) => expect(x).toBeCloseTo(F[r * 4 + 3]!, 12));
      });
    });
  }
});
