/**
 * A payload's inertial parameters (issue 23 part 4), from two logs of the same robot: one
 * without the load, one with it held rigidly by the last link. The load adds its 10 standard
 * parameters π_p (XX … ZZ about the last link's identification frame's origin, MX MY MZ, M)
 * to the last link's, so
 *
 *   without:  τ = W_b β              with:  τ = W_b β + Y_n π_p
 *
 * (Y_n: the regressor's columns of the last link's parameters). Both logs are stacked into one
 * least-squares problem in (β, π_p), solved by the row-streaming QR (streaming-qr.ts); a
 * payload parameter the logs cannot tell from the robot's own (its R_kk at most 10⁻⁹ of the
 * largest: the last joint alone cannot see every one) is an error naming it. Reported as
 * mass, centre of mass and inertia about it in the last link's own frame (identified-robot.ts).
 */
import { LINK_PARAMETERS } from '../algorithms/regressor';
import { numericRobot } from '../numeric/numeric-robot';
import type { Mat3, Vec3 } from '../spatial/vec3';
import { STANDARD_PARAMETER_NAMES } from '../spatial/inertia';
import type { BaseParameters } from './base-params';
import type { Sample } from './fit';
import { FitError } from './fit';
import { bodyInLinkFrame } from './identified-robot';
import { backSubstitute } from './linear-algebra';
import { numericRegressor } from './numeric-regressor';
import { StreamingQr } from './streaming-qr';

export interface Payload {
  /** π_p, in XX XY XZ YY YZ ZZ MX MY MZ M order (the last link's identification frame) */
  readonly standard: readonly number[];
  readonly mass: number;
  /** in the last link's own frame */
  readonly com: Vec3<number>;
  /** about the centre of mass, axes of the last link's frame */
  readonly inertia: Mat3<number>;
  /** samples of each log */
  readonly samples: readonly [number, number];
}

export function identifyPayload(
  b: BaseParameters,
  without: readonly Sample[],
  withLoad: readonly Sample[],
): Payload {
  const reg = numericRegressor(b.idm);
  const { n, P } = reg;
  const B = b.base.length;
  const per = P / n;
  const last = (n - 1) * per;
  const columns = b.base.map((x) => x.column);
  const cols = B + LINK_PARAMETERS;
  const qr = new StreamingQr(cols);
  const Y = new Float64Array(n * P);
  const row = new Float64Array(cols);
  const add = (samples: readonly Sample[], loaded: boolean) => {
    for (const s of samples) {
      reg.evaluate(s.q, s.qd, s.qdd, Y);
      for (let i = 0; i < n; i++) {
        for (let c = 0; c < B; c++) row[c] = Y[i * P + columns[c]!]!;
        for (let k = 0; k < LINK_PARAMETERS; k++) row[B + k] = loaded ? Y[i * P + last + k]! : 0;
        qr.add(row, 0, s.tau[i]!);
      }
    }
  };
  add(without, false);
  add(withLoad, true);
  const { R, z } = qr.result();
  let largest = 0;
  for (let k = 0; k < cols; k++) largest = Math.max(largest, Math.abs(R[k * cols + k]!));
  for (let k = 0; k < cols; k++)
    if (!(Math.abs(R[k * cols + k]!) > 1e-9 * largest))
      throw new FitError(
        k < B
          ? `the logs do not excite base parameter ${b.base[k]!.name}: use richer trajectories`
          : `the payload's ${STANDARD_PARAMETER_NAMES[k - B]} cannot be told from the robot's own parameters by these logs (the last joints do not move the load enough, or cannot: with fewer than six joints some are never seen)`,
      );
  const x = backSubstitute(R, cols, z);
  const standard = Array.from(x.subarray(B));
  const robot = numericRobot(b.idm.model);
  const body = bodyInLinkFrame(b.idm, robot.links[n - 1]!, standard);
  return {
    standard,
    mass: body.mass,
    com: body.com,
    inertia: body.inertiaCom,
    samples: [without.length, withLoad.length],
  };
}
