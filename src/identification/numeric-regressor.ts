/**
 * The standard parameters' regressor Y(q, q̇, q̈) in numbers, for fitting long logs and the
 * numeric base parameters: algorithms/regressor.ts (Newton-Euler) as one straight-line
 * function per robot (codegen/numeric-kernels.ts), an independent route to the closed form
 * of regressor.ts. Ia_j, Fv_j, Fc_j add q̈_j, q̇_j, sgn q̇_j to τ_j.
 */
import { regressorKernel } from '../codegen/numeric-kernels';
import { numericRobot } from '../numeric/numeric-robot';
import type { IdentificationModel } from './standard-params';
import type { Coupling } from '../model/coupling';
import { treeCoordinates } from '../algorithms/coupled-dynamics';
import { numberField } from '../spatial/field';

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
  if (idm.coupling) return coupledRegressor(k, idm.coupling);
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

/**
 * Coupled joints (issue 33): Y_y = Gᵀ Y(G y + q0, G ẏ, G ÿ), m × P, from the tree's kernel
 * (τ_y = Gᵀ τ = Gᵀ Y π: the same standard parameters, every link's).
 */
function coupledRegressor(
  k: { n: number; P: number; evaluate: NumericRegressor['evaluate'] },
  c: Coupling,
): NumericRegressor {
  const tree = new Float64Array(k.n * k.P);
  const F = numberField;
  return {
    n: c.m,
    P: k.P,
    evaluate(q, qd, qdd, out) {
      tree.fill(0);
      k.evaluate(
        treeCoordinates(F, c, q, true),
        treeCoordinates(F, c, qd, false),
        treeCoordinates(F, c, qdd, false),
        tree,
      );
      out.fill(0);
      c.G.forEach((row, i) =>
        row.forEach((g, j) => {
          if (g === 0) return;
          for (let p = 0; p < k.P; p++) out[j * k.P + p] += g * tree[i * k.P + p]!;
        }),
      );
    },
  };
}
