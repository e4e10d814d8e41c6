/**
 * The simulation's equations from the Newton-Euler recursion instead of the expanded closed
 * form, as numbers: the straight-line JavaScript function that codegen/simulation-spec.ts
 * writes (M, G, C q̇ and V; numbers and indices only, like compile.ts) instantiated, and
 * forward dynamics solving M q̈ = τ − C q̇ − G by Cholesky.
 */
import { floatingBaseChart } from './configuration';
import { choleskySolve, type CompiledDynamics } from './compiled-dynamics';

/** Plain data for the simulation worker. */
export interface RecursionSpec {
  readonly kind: 'recursion';
  /** velocity coordinates */
  readonly n: number;
  /** a floating base first (q of 7 + n − 6 values: numeric/configuration.ts's chart) */
  readonly floating?: boolean;
  /** `function (q, qd, M, G, Cqd, V)` filling M (row-major), G, C q̇ and V[0] */
  readonly source: string;
}

type Evaluator = (
  q: ArrayLike<number>,
  qd: ArrayLike<number>,
  M: Float64Array,
  G: Float64Array,
  Cqd: Float64Array,
  V: Float64Array,
  /** a floating robot's h_G (6), when asked */
  H?: Float64Array,
) => void;

export function instantiateRecursion(spec: RecursionSpec): CompiledDynamics {
  // the source is made above from numbers and indices only
  // eslint-disable-next-line no-new-func
  const f = new Function(spec.source)() as Evaluator;
  const n = spec.n;
  const M = new Float64Array(n * n);
  const G = new Float64Array(n);
  const C = new Float64Array(n);
  const V = new Float64Array(1);
  const L = new Float64Array(n * n);
  const y = new Float64Array(n);
  const zeros = new Float64Array(n);
  const chart = spec.floating ? floatingBaseChart(n) : undefined;
  return {
    n,
    ...(chart
      ? {
          chart,
          unactuated: 6,
          momentum(q: ArrayLike<number>, qd: ArrayLike<number>, out: Float64Array) {
            f(q, qd, M, G, C, V, out);
          },
        }
      : {}),
    generated: true,
    evaluate(q, qd, D, Cqd, Gout) {
      f(q, qd, D, Gout, Cqd, V);
    },
    forward(q, qd, tau, qdd) {
      f(q, qd, M, G, C, V);
      for (let i = 0; i < n; i++) y[i] = tau[i]! - C[i]! - G[i]!;
      choleskySolve(M, n, L, y, qdd);
    },
    gravity(q, Gout) {
      f(q, zeros, M, Gout, C, V);
    },
    energy(q, qd) {
      f(q, qd, M, G, C, V);
      let kinetic = 0;
      for (let i = 0; i < n; i++) {
        let s = 0;
        for (let k = 0; k < n; k++) s += M[i * n + k]! * qd[k]!;
        kinetic += 0.5 * qd[i]! * s;
      }
      return { kinetic, potential: V[0]! };
    },
  };
}
