/**
 * The standard parameters' regressor Y(q, q̇, q̈) in numbers, for fitting long logs and the
 * numeric base parameters: algorithms/regressor.ts (Newton-Euler) as one straight-line
 * function per robot (codegen/numeric-kernels.ts), an independent route to the closed form
 * of regressor.ts. Ia_j, Fv_j, Fc_j add q̈_j, q̇_j, sgn q̇_j to τ_j.
 */
import { regressorKernel } from '../codegen/numeric-kernels';
import { numericRobot } from '../numeric/numeric-robot';
import type { IdentificationModel } from './standard-params';

export interface NumericRegressor {
  readonly n: number;
  /** the standard parameters' count (idm.params) */
  readonly P: number;
  /** Y (n × P, row-major) at a state into `out` */
  evaluate(
    q: ArrayLike<number>,
    qd: ArrayLike<number>,
    qdd: ArrayLike<number>,
    out: Float64Array,
  ): void;
}

/** Throws RobotConfigError naming a geometry symbol without a number. */
export function numericRegressor(idm: IdentificationModel): NumericRegressor {
  const k = regressorKernel(numericRobot(idm.robot.model), idm.friction);
  if (k.P !== idm.params.length)
    throw new Error(`regressor columns ${k.P} ≠ ${idm.params.length} standard parameters`);
  let last: Float64Array | undefined;
  return {
    n: k.n,
    P: k.P,
    evaluate(q, qd, qdd, out) {
      // the kernel writes the structurally non-zero entries only
      if (out !== last) {
        out.fill(0);
        last = out;
      }
      k.evaluate(q, qd, qdd, out);
    },
  };
}
