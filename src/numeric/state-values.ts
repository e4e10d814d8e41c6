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

/** Where each joint's values go in the value vector (−1: the variable does not exist). */
export interface JointSlots {
  readonly sin: Int32Array;
  readonly cos: Int32Array;
  readonly q: Int32Array;
  readonly qd: Int32Array;
  readonly qdd: Int32Array;
}

export function jointSlots(n: number): JointSlots {
  const slot = (name: (i: number) => string) =>
    Int32Array.from({ length: n }, (_, k) => findVar(name(k + 1))?.index ?? -1);
  return {
    sin: slot((i) => `sin(q${i})`),
    cos: slot((i) => `cos(q${i})`),
    q: slot((i) => `q${i}`),
    qd: slot((i) => `qd${i}`),
    qdd: slot((i) => `qdd${i}`),
  };
}

/** Writes the joint part of the value vector in place. */
export function setJointValues(values: Float64Array, n: number, state: JointState, slots: JointSlots = jointSlots(n)): void {
  for (let k = 0; k < n; k++) {
    const q = state.q[k]!;
    if (slots.sin[k]! >= 0) values[slots.sin[k]!] = Math.sin(q);
    if (slots.cos[k]! >= 0) values[slots.cos[k]!] = Math.cos(q);
    if (slots.q[k]! >= 0) values[slots.q[k]!] = q;
    if (slots.qd[k]! >= 0) values[slots.qd[k]!] = state.qd ? state.qd[k]! : 0;
    if (slots.qdd[k]! >= 0) values[slots.qdd[k]!] = state.qdd ? state.qdd[k]! : 0;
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
