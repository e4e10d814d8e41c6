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
import type { RobotModel } from '../../src/robot/types';
import { importUrdf } from '../../src/urdf/urdf-import';
import { newtonEulerDynamics } from '../../src/numeric/newton-euler';
import { relativeError } from '../helpers/compare';
import { rng } from '../helpers/random';
import { randomRobot, randomState } from '../helpers/random-robot';
import { URDF_DIR } from '../helpers/paths';

const EX = join(__dirname, '..', '..', 'examples');
const ur5 = parseRobotOrThrow(
  importUrdf(readFileSync(join(URDF_DIR, 'ur5_robot.urdf'), 'utf8')).doc,
);
const puma = parseRobotOrThrow(JSON.parse(readFileSync(join(EX, 'puma560.json'), 'utf8')));
const planar = parseRobotOrThrow(JSON.parse(readFileSync(join(EX, 'planar-2r.json'), 'utf8')));

/** The load: 2 kg at (0.01, 0.02, 0.05) in the last link's frame, a full tensor about it. */
const LOAD = {
  mass: 2,
  com: [0.01, 0.02, 0.05] as const,
  inertia: [
    [0.01, 0.001, -0.0005],
    [0.001, 0.012, 0.0008],
    [-0.0005, 0.0008, 0.008],
  ],
};

/** The robot holding the load: its last link's body and the load's, in the link's frame. */
function loaded(model: RobotModel) {
  const nr = numericRobot(model);
  const last = nr.links[nr.links.length - 1]!;
  const m = last.mass + LOAD.mass;
  const c = last.com.map((x, k) => (last.mass * x + LOAD.mass * LOAD.com[k]!) / m);
  // both tensors moved to the common centre of mass (parallel axes), then added
  const moved = (mass: number, from: readonly number[], I: readonly (readonly number[])[]) => {
    const d = from.map((x, k) => x - c[k]!);
    const d2 = d[0]! ** 2 + d[1]! ** 2 + d[2]! ** 2;
    return I.map((row, a) => row.map((x, b) => x + mass * ((a === b ? d2 : 0) - d[a]! * d[b]!)));
  };
  const A = moved(last.mass, last.com, last.inertiaCom);
  const Bt = moved(LOAD.mass, LOAD.com, LOAD.inertia);
  const I = A.map((row, a) => row.map((x, b) => x + Bt[a]![b]!));
  return {
    ...nr,
    links: nr.links.map((l, j) =>
      j === nr.links.length - 1 ? { ...l, mass: m, com: c, inertiaCom: I } : l,
    ),
  } as ReturnType<typeof numericRobot>;
}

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
