/**
 * A payload's 10 inertial parameters (issue 23 part 4) from two noise-free logs, with and
 * without a known load simulated on the last link: recovered to 1e-6, as mass, centre of mass
 * and tensor in the last link's frame, for a modified-DH import (the UR5) and a standard-DH
 * robot (the PUMA 560, whose identification frames differ from its own); a load the logs
 * cannot see is refused, naming the parameter; and identifiedRobot, which puts identified
 * parameters back into a robot's own frames, is the inverse of standardValues.
 */
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import { baseParameters } from '../../src/identification/base-params';
import { excitationLog } from '../../src/identification/excitation';
import { identifiedRobot } from '../../src/identification/identified-robot';
import { identifyPayload } from '../../src/identification/payload';
import { identificationModel, standardValues } from '../../src/identification/standard-params';
import { numericRobot } from '../../src/numeric/numeric-robot';
import { parseRobotOrThrow } from '../../src/robot/parse';
import { importUrdf } from '../../src/urdf/urdf-import';
import { newtonEulerDynamics } from '../../src/numeric/newton-euler';
import { relativeError } from '../helpers/compare';
import { rng } from '../helpers/random';
import { randomRobot, randomState } from '../helpers/random-robot';
import { URDF_DIR } from '../helpers/paths';
import { LOAD, loaded } from '../helpers/payload-load';

const EX = join(__dirname, '..', '..', 'examples');
const ur5 = parseRobotOrThrow(
  importUrdf(readFileSync(join(URDF_DIR, 'ur5_robot.urdf'), 'utf8')).doc,
);
const puma = parseRobotOrThrow(JSON.parse(readFileSync(join(EX, 'puma560.json'), 'utf8')));
const planar = parseRobotOrThrow(JSON.parse(readFileSync(join(EX, 'planar-2r.json'), 'utf8')));

describe('a payload held by the last link', () => {
  it.each([
    ['the UR5 (modified DH from its URDF)', ur5],
    ['the PUMA 560 (standard DH)', puma],
  ])('of %s: recovered from two noise-free logs to 1e-6', (_, model) => {
    const b = baseParameters(identificationModel(model));
    const without = excitationLog(numericRobot(model), {
      samples: 800,
      dt: 0.02,
      noise: 0,
      seed: 4,
    });
    const withLoad = excitationLog(loaded(model), { samples: 800, dt: 0.02, noise: 0, seed: 5 });
    const p = identifyPayload(b, without, withLoad);
    expect(Math.abs(p.mass - LOAD.mass)).toBeLessThan(1e-6 * LOAD.mass);
    expect(relativeError([...p.com], [...LOAD.com])).toBeLessThan(1e-6);
    expect(
      relativeError(
        p.inertia.map((r) => [...r]),
        LOAD.inertia,
      ),
    ).toBeLessThan(1e-6);
    expect(p.samples).toEqual([800, 800]);
  });

  it('a load a planar 2R arm cannot see whole is refused, naming the parameter', () => {
    const b = baseParameters(identificationModel(planar));
    const log = excitationLog(numericRobot(planar), { samples: 300, dt: 0.02, noise: 0, seed: 1 });
    expect(() => identifyPayload(b, log, log)).toThrow(/the payload's \w+ cannot be told/);
  });

  it.each(['standard', 'modified', 'urdf'] as const)(
    'identifiedRobot is the inverse of standardValues (%s joints): the same τ',
    (convention) => {
      const model = parseRobotOrThrow(randomRobot(rng(77), { n: 4, convention, friction: true }));
      const b = baseParameters(identificationModel(model));
      const nr = numericRobot(model);
      const back = identifiedRobot(b.idm, nr, standardValues(b.idm)!);
      const r = rng(5);
      for (let k = 0; k < 3; k++) {
        const s = randomState(r, 4);
        expect(
          relativeError(
            newtonEulerDynamics(back, s.q, s.qd, s.qdd).tau,
            newtonEulerDynamics(nr, s.q, s.qd, s.qdd).tau,
          ),
        ).toBeLessThan(1e-12);
      }
    },
  );
});
