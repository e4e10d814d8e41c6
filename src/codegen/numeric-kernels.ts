/**
 * Numeric kernels for the loops a user waits on (a fit over 10⁵ samples, an excitation log,
 * the numeric base parameters): the one Newton-Euler recursion and the one regressor
 * (algorithms/) on DAG nodes with the robot's numbers as constants, written out as one
 * straight-line JavaScript function and instantiated, as the simulation's recursion is
 * (simulation-spec.ts).
 *
 * Why not the algorithms on doubles directly (numeric/newton-euler.ts, which stays the
 * numeric check): V8 keeps one type feedback per function, shared by every scalar type that
 * runs through it. In a process that has also run them on DAG nodes or polynomials (every
 * identification does, to find the base parameters), the doubles are boxed and the generic
 * code runs 5–7 times slower. A function of its own per robot has feedback of its own, holds
 * only the products the geometry leaves (zeros and ones pruned, common terms shared, as in
 * the generated code) and runs 10–30 times faster than the generic code.
 */
import { newtonEuler, newtonEulerLinks } from '../algorithms/newton-euler';
import { LINK_PARAMETERS, regressor } from '../algorithms/regressor';
import { mapScalars, type RobotScalars } from '../model/robot-scalars';
import type { Vec3 } from '../spatial/vec3';
import { Dag, type Node } from './dag';
import { JS_SYNTAX } from './languages';
import { straightLine } from './straight-line';

/** fills `out` from q, q̇, q̈ */
export type StateKernel = (
  q: ArrayLike<number>,
  qd: ArrayLike<number>,
  qdd: ArrayLike<number>,
  out: Float64Array,
) => void;

/** The robot's numbers as DAG constants, and its joint variables as inputs. */
function symbolicState(robot: RobotScalars<number>) {
  const dag = new Dag();
  const nodes = mapScalars(robot, (x) => dag.constant(x));
  const n = robot.links.length;
  const input = (a: 'q' | 'qd' | 'qdd') => Array.from({ length: n }, (_, i) => dag.input(a, i));
  return { dag, nodes, n, q: input('q'), qd: input('qd'), qdd: input('qdd') };
}

/** `out[slot[k]] = roots[k]` as one function of (q, qd, qdd, out); zero roots are not written. */
function kernel(roots: readonly Node[], slots: readonly number[]): StateKernel {
  const kept = roots.flatMap((r, k) => (r.op === 'const' && r.value === 0 ? [] : [k]));
  const code = straightLine(
    kept.map((k) => roots[k]!),
    JS_SYNTAX,
  );
  const source = [
    "'use strict';",
    'return function (q, qd, qdd, out) {',
    ...code.temps.map(([t, e]) => `const ${t} = ${e};`),
    ...code.results.map((e, m) => `out[${slots[kept[m]!]!}] = ${e};`),
    '};',
  ].join('\n');
  // the source is made from numbers and indices only (JS_SYNTAX), never from user text
  // eslint-disable-next-line no-new-func
  return new Function(source)() as StateKernel;
}

/** τ = RNEA(q, q̇, q̈) with gravity, Ia q̈ included, friction apart: `out` gets τ. */
export function inverseDynamicsKernel(robot: RobotScalars<number>): StateKernel {
  const { dag, nodes, n, q, qd, qdd } = symbolicState(robot);
  const tau = newtonEuler(dag, newtonEulerLinks(dag, nodes), {
    q,
    qd,
    qdd,
    gravity: nodes.gravity as Vec3<Node>,
  });
  return kernel(
    tau,
    Array.from({ length: n }, (_, i) => i),
  );
}

/**
 * The standard parameters' regressor Y (n × P row-major, P = n × perLink): per link its 10
 * inertial parameters (algorithms/regressor.ts), then Ia (q̈_j), and with `friction` Fv (q̇_j)
 * and Fc (sgn q̇_j). The kernel writes only Y's structurally non-zero entries: clear `out`
 * once before the first call.
 */
export function regressorKernel(
  robot: RobotScalars<number>,
  friction: boolean,
): { n: number; P: number; evaluate: StateKernel } {
  const { dag, nodes, n, q, qd, qdd } = symbolicState(robot);
  const perLink = LINK_PARAMETERS + 1 + (friction ? 2 : 0);
  const P = n * perLink;
  const roots: Node[] = [];
  const slots: number[] = [];
  const put = (i: number, j: number, k: number, y: Node) => {
    roots.push(y);
    slots.push(i * P + j * perLink + k);
  };
  regressor(dag, newtonEulerLinks(dag, nodes), { q, qd, qdd, gravity: nodes.gravity }, put);
  for (let j = 0; j < n; j++) {
    put(j, j, LINK_PARAMETERS, qdd[j]!);
    if (friction) {
      put(j, j, LINK_PARAMETERS + 1, qd[j]!);
      put(j, j, LINK_PARAMETERS + 2, dag.sign(qd[j]!));
    }
  }
  return { n, P, evaluate: kernel(roots, slots) };
}
