/**
 * The simulation's equations from the Newton-Euler recursion (codegen/rne.ts) instead of
 * the expanded closed form: for robots whose closed form is too large or slow to build
 * (generic twists and offsets, measured numbers from URDFs). The robot's numbers are
 * substituted, M, G and C q̇ (codegen/functions.ts) and V (codegen/potential.ts) become one
 * straight-line JavaScript function (numbers and indices only, like compile.ts), and
 * forward dynamics solves M q̈ = τ − C q̇ − G by Cholesky.
 */
import { generatedFunctions } from '../codegen/functions';
import { JS_SYNTAX } from '../codegen/languages';
import { potentialEnergy } from '../codegen/potential';
import { straightLine } from '../codegen/straight-line';
import { substituteValues } from '../robot/substitute-values';
import type { RobotModel } from '../robot/types';
import { choleskySolve, type CompiledDynamics } from './compiled-dynamics';

/** Plain data for the simulation worker. */
export interface RecursionSpec {
  readonly kind: 'recursion';
  readonly n: number;
  /** `function (q, qd, M, G, Cqd, V)` filling M (row-major), G, C q̇ and V[0] */
  readonly source: string;
}

export function recursionSpec(model: RobotModel): RecursionSpec {
  const g = generatedFunctions(substituteValues(model), ['M', 'G', 'Cqd']);
  const n = g.n;
  const q = Array.from({ length: n }, (_, i) => g.dag.input('q', i));
  const V = potentialEnergy(g.dag, g.robot, q);
  const roots = [...g.outputs.M, ...g.outputs.G, ...g.outputs.Cqd, V];
  const code = straightLine(roots, JS_SYNTAX);
  const out = code.results.map((e, k) => {
    if (k < n * n) return `M[${k}] = ${e};`;
    if (k < n * n + n) return `G[${k - n * n}] = ${e};`;
    if (k < n * n + 2 * n) return `Cqd[${k - n * n - n}] = ${e};`;
    return `V[0] = ${e};`;
  });
  return {
    kind: 'recursion',
    n,
    source: `'use strict';\nreturn function (q, qd, M, G, Cqd, V) {\n${code.temps.map(([t, e]) => `const ${t} = ${e};`).join('\n')}\n${out.join('\n')}\n};`,
  };
}

type Evaluator = (
  q: ArrayLike<number>,
  qd: ArrayLike<number>,
  M: Float64Array,
  G: Float64Array,
  Cqd: Float64Array,
  V: Float64Array,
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
  return {
    n,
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
