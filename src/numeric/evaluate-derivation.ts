/** The derived closed-form equations evaluated exactly as written, at a state. */
import type { Derivation } from '../dynamics/derive';
import type { DynamicsAtState } from './newton-euler';
import { stateValues, type JointState } from './state-values';

export function evaluateDerivation(d: Derivation, state: JointState): DynamicsAtState {
  const values = stateValues(d, state);
  return {
    tau: d.tau.map((p) => p.evaluate(values)),
    M: d.D.map((row) => row.map((p) => p.evaluate(values))),
    G: d.G.map((p) => p.evaluate(values)),
    Cqd: d.Cqd.map((p) => p.evaluate(values)),
  };
}
