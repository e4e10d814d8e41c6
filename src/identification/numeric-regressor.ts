/**
 * The standard parameters' regressor Y(q, q̇, q̈) by numeric Newton-Euler
 * (algorithms/regressor.ts on doubles): an independent route to the closed form of
 * regressor.ts, and the fast one for fitting long logs. Ia_j, Fv_j, Fc_j add q̈_j, q̇_j,
 * sgn q̇_j to τ_j.
 */
import { newtonEulerLinks } from '../algorithms/newton-euler';
import { LINK_PARAMETERS, regressor } from '../algorithms/regressor';
import { numberField } from '../spatial/field';
import { numericRobot, type NumericRobot } from '../numeric/numeric-robot';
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
  const robot: NumericRobot = numericRobot(idm.robot.model);
  const n = robot.links.length;
  const P = idm.params.length;
  const perLink = P / n;
  const friction = idm.friction;
  const g = robot.gravity;
  const links = newtonEulerLinks(numberField, robot);
  return {
    n,
    P,
    evaluate(q, qd, qdd, out) {
      out.fill(0);
      const input = { q, qd, qdd, gravity: g };
      regressor(numberField, links, input, (i, j, k, y) => {
        out[i * P + j * perLink + k] = y;
      });
      for (let j = 0; j < n; j++) {
        out[j * P + j * perLink + LINK_PARAMETERS] = qdd[j]!;
        if (friction) {
          out[j * P + j * perLink + LINK_PARAMETERS + 1] = qd[j]!;
          out[j * P + j * perLink + LINK_PARAMETERS + 2] = Math.sign(qd[j]!);
        }
      }
    },
  };
}
