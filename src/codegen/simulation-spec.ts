/**
 * The simulation's equations as plain data for the simulation worker (issue 21 moved them
 * here from numeric/, which no longer imports the code generator): the robot's derived
 * closed form (numeric/dynamics-spec.ts), or the Newton-Euler recursion written by this
 * code generator as one straight-line JavaScript function (numeric/recursion-dynamics.ts
 * instantiates it).
 */
import { TermBudgetExceeded } from '../cas/term-budget';
import { derive } from '../dynamics/derive';
import type { DynamicsSpec } from '../numeric/compiled-dynamics';
import { dynamicsSpec } from '../numeric/dynamics-spec';
import type { RecursionSpec } from '../numeric/recursion-dynamics';
import { CLOSED_FORM_MAX_JOINTS, hasGenericAngles } from '../robot/generic-geometry';
import { substituteValues } from '../robot/substitute-values';
import type { RobotModel } from '../robot/types';
import { centroidal } from '../algorithms/centroidal';
import { newtonEulerLinks } from '../algorithms/newton-euler';
import { generatedFunctions } from './functions';
import { JS_SYNTAX } from './languages';
import { potentialEnergy } from './potential';
import { couplingOf } from '../model/coupling';
import { treeCoordinates } from '../algorithms/coupled-dynamics';
import { straightLine } from './straight-line';

/**
 * M, G and C q̇ (functions.ts) and V (potential.ts) of the robot with its numbers
 * substituted, as one straight-line JavaScript function `(q, qd, M, G, Cqd, V)`: for robots
 * whose closed form is too large or slow to build (generic twists and offsets, measured
 * numbers from URDFs).
 */
export function recursionSpec(model: RobotModel): RecursionSpec {
  const g = generatedFunctions(substituteValues(model), ['M', 'G', 'Cqd']);
  const n = g.n;
  const q = Array.from({ length: g.nq ?? n }, (_, i) => g.dag.input('q', i));
  const floating = model.base === 'floating';
  // coupled joints (issue 33): the tree's V and momentum at q(y), q̇(y) (a floating base's
  // 7 and 6 first)
  const coupling = couplingOf(model);
  const qd = Array.from({ length: n }, (_, i) => g.dag.input('qd', i));
  const [treeQ, treeQd] = coupling
    ? [
        treeCoordinates(g.dag, coupling, q, true, floating ? 7 : 0),
        treeCoordinates(g.dag, coupling, qd, false, floating ? 6 : 0),
      ]
    : [q, qd];
  const V = potentialEnergy(g.dag, g.robot, treeQ);
  // a floating robot's momentum about its centre of mass, for the page's plot
  const H = floating ? centroidal(g.dag, newtonEulerLinks(g.dag, g.robot), treeQ, treeQd).hg : [];
  const roots = [...g.outputs.M, ...g.outputs.G, ...g.outputs.Cqd, V, ...H];
  const code = straightLine(roots, JS_SYNTAX);
  const out = code.results.map((e, k) => {
    if (k < n * n) return `M[${k}] = ${e};`;
    if (k < n * n + n) return `G[${k - n * n}] = ${e};`;
    if (k < n * n + 2 * n) return `Cqd[${k - n * n - n}] = ${e};`;
    if (k === n * n + 2 * n) return `V[0] = ${e};`;
    return `if (H) H[${k - n * n - 2 * n - 1}] = ${e};`;
  });
  return {
    kind: 'recursion',
    n,
    ...(floating ? { floating: true } : {}),
    source: `'use strict';\nreturn function (q, qd, M, G, Cqd, V${floating ? ', H' : ''}) {\n${code.temps.map(([t, e]) => `const ${t} = ${e};`).join('\n')}\n${out.join('\n')}\n};`,
  };
}

/**
 * The compiled equations for simulation: the robot's derived closed form with its numbers
 * substituted before compiling (robot/substitute-values.ts) — or, for a robot whose twists
 * or joint offsets are not multiples of π/2 (there the expanded form is large and its exact
 * coefficients slow to build), of more than CLOSED_FORM_MAX_JOINTS joints, with a floating
 * base (its closed form is in base axes and leaves out the base's pose, which the recursion
 * integrates on its group), with coupled joints (the recursion at q(y) is exact and starts at
 * once; their closed form is derive's), or whose closed form exceeds the term budget, the
 * Newton-Euler recursion (recursion-dynamics.ts), which starts at once for any robot.
 * Throws RobotConfigError naming `values.X` when a symbol has no number.
 */
export function simulationSpec(
  model: RobotModel,
  options: { maxTerms?: number } = {},
): DynamicsSpec {
  if (
    model.base === 'floating' ||
    couplingOf(model) ||
    hasGenericAngles(model) ||
    model.links.length > CLOSED_FORM_MAX_JOINTS
  )
    return recursionSpec(model);
  try {
    return dynamicsSpec(derive(substituteValues(model), options));
  } catch (e) {
    if (e instanceof TermBudgetExceeded) return recursionSpec(model);
    throw e;
  }
}
