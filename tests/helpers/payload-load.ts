/** A known payload, and a robot holding it on its last link (payload tests, CLI and page). */
import { numericRobot } from '../../src/numeric/numeric-robot';
import type { RobotModel } from '../../src/robot/types';

/** The load: 2 kg at (0.01, 0.02, 0.05) in the last link's frame, a full tensor about it. */
export const LOAD = {
  mass: 2,
  com: [0.01, 0.02, 0.05] as const,
  inertia: [
    [0.01, 0.001, -0.0005],
    [0.001, 0.012, 0.0008],
    [-0.0005, 0.0008, 0.008],
  ],
};

/** The robot holding the load: its last link's body and the load's, in the link's frame. */
export function loaded(model: RobotModel) {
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
