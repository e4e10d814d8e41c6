/**
 * The dense vector of variable values for evaluating Polys at a state (q, q̇, q̈):
 * robot parameters from `values`, s_i = sin q_i, c_i = cos q_i, prismatic q_i, q̇_i, q̈_i,
 * then the derived variables (constant sines/cosines, atoms, π).
 */
import { fillDerivedValues, findVar, variableCount, varInfo } from '../cas/variables';
import { RobotConfigError, type RobotModel } from '../robot/types';

export interface JointState {
  readonly q: readonly number[];
  readonly qd?: readonly number[];
  readonly qdd?: readonly number[];
}

/** The parameter part of the value vector (joint parts left NaN); checks every symbol has a number. */
export function parameterValues(model: RobotModel): Float64Array {
  const missing = model.symbols.filter((s) => !Object.prototype.hasOwnProperty.call(model.values, s));
  if (missing.length > 0) {
    throw new RobotConfigError(missing.map((s) => ({ path: `values.${s}`, message: `no number for symbol "${s}"` })));
  }
  const values = new Float64Array(variableCount()).fill(NaN);
  for (const [name, x] of Object.entries(model.values)) {
    const v = findVar(name);
    if (v && v.kind === 'param') values[v.index] = x;
  }
  return values;
}

/** Writes the joint part of the value vector in place. */
export function setJointValues(values: Float64Array, n: number, state: JointState): void {
  for (let i = 1; i <= n; i++) {
    const q = state.q[i - 1]!;
    const s = findVar(`sin(q${i})`);
    const c = findVar(`cos(q${i})`);
    if (s) values[s.index] = Math.sin(q);
    if (c) values[c.index] = Math.cos(q);
    const qv = findVar(`q${i}`);
    if (qv) values[qv.index] = q;
    const qd = findVar(`qd${i}`);
    if (qd) values[qd.index] = state.qd ? state.qd[i - 1]! : 0;
    const qdd = findVar(`qdd${i}`);
    if (qdd) values[qdd.index] = state.qdd ? state.qdd[i - 1]! : 0;
  }
}

export function stateValues(model: RobotModel, state: JointState): Float64Array {
  const values = parameterValues(model);
  setJointValues(values, model.links.length, state);
  fillDerivedValues(values);
  return values;
}

/** Names of variables whose value is still NaN among those given (for messages). */
export function unsetVariables(values: Float64Array, indices: Iterable<number>): string[] {
  const out: string[] = [];
  for (const i of indices) if (Number.isNaN(values[i]!)) out.push(varInfo(i).name);
  return out;
}
