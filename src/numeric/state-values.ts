/**
 * The dense vector of variable values for evaluating Polys at a state (q, q̇, q̈):
 * robot parameters from `values`, s_i = sin q_i, c_i = cos q_i, prismatic q_i, q̇_i, q̈_i,
 * then the derived variables (constant sines/cosines, atoms, π).
 */
import { fillDerivedValues, findVar, variableCount } from '../cas/variables';
import type { Derivation } from '../dynamics/derive';
import type { JointSymbols } from '../dynamics/joint';
import { RobotConfigError, type RobotModel } from '../robot/types';
import { jointValues } from '../model/coupling';

export interface JointState {
  readonly q: ArrayLike<number>;
  readonly qd?: ArrayLike<number>;
  readonly qdd?: ArrayLike<number>;
}

/**
 * Throws a RangeError unless q (and q̇, q̈ where given) have one finite entry per joint:
 * the size check at the library's entry (Pinocchio's habit), so that a wrong state is a
 * message and not a NaN.
 */
export function checkState(n: number, state: JointState): void {
  for (const key of ['q', 'qd', 'qdd'] as const) {
    const x = state[key];
    if (x === undefined && key !== 'q') continue;
    if (x === undefined || typeof x.length !== 'number')
      throw new RangeError(`state.${key} must be an array of ${n} numbers`);
    if (x.length !== n)
      throw new RangeError(`state.${key} has ${x.length} entries; the robot has ${n} joints`);
    for (let i = 0; i < n; i++)
      if (!Number.isFinite(x[i])) throw new RangeError(`state.${key}[${i}] is not a finite number`);
  }
}

/** The parameter part of the value vector (joint parts left NaN); checks every symbol has a number. */
export function parameterValues(model: RobotModel): Float64Array {
  const missing = model.symbols.filter(
    (s) => !Object.prototype.hasOwnProperty.call(model.values, s),
  );
  if (missing.length > 0) {
    throw new RobotConfigError(
      missing.map((s) => ({ path: `values.${s}`, message: `no number for symbol "${s}"` })),
    );
  }
  const values = new Float64Array(variableCount()).fill(NaN);
  for (const [name, x] of Object.entries(model.values)) {
    const v = findVar(name);
    if (v && v.kind === 'param') values[v.index] = x;
  }
  return values;
}

/** Writes the joint part of the value vector in place (offsets: θ0 of each joint, or 0). */
export function setJointValues(
  values: Float64Array,
  joints: readonly Pick<JointSymbols, 'slots'>[],
  state: JointState,
  offsets: ArrayLike<number>,
): void {
  for (let k = 0; k < joints.length; k++) {
    const s = joints[k]!.slots;
    const q = state.q[k]!;
    if (s.sin >= 0) {
      let th = q + offsets[k]!;
      if (s.sum) {
        th = 0;
        for (const j of s.sum) th += state.q[j]! + offsets[j]!;
      }
      values[s.sin] = Math.sin(th);
      values[s.cos] = Math.cos(th);
    } else values[s.q] = q;
    values[s.qd] = state.qd ? state.qd[k]! : 0;
    values[s.qdd] = state.qdd ? state.qdd[k]! : 0;
    if (s.sgn >= 0) values[s.sgn] = state.qd ? Math.sign(state.qd[k]!) : 0;
  }
}

/** The constant offsets θ0 of the joints' angle variables, at the parameter values. */
export function jointOffsets(
  joints: readonly Pick<JointSymbols, 'offset'>[],
  values: Float64Array,
): Float64Array {
  return Float64Array.from(joints, (j) => (j.offset ? j.offset.evaluate(values) : 0));
}

export function stateValues(d: Derivation, state: JointState): Float64Array {
  const values = parameterValues(d.robot.model);
  fillDerivedValues(values);
  // mimic joints (issue 33): every joint of the tree at q = G y + q0 (a mimic's own variables
  // that stayed in the equations), then the independent joints' rates
  const c = d.coupled;
  if (c)
    setJointValues(
      values,
      c.treeJoints,
      { q: jointValues(c.coupling, state.q) },
      jointOffsets(c.treeJoints, values),
    );
  setJointValues(values, d.joints, state, jointOffsets(d.joints, values));
  return values;
}
