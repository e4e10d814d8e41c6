/**
 * The `{"states": [{"q": [...], "qd": [...], "qdd": [...], "wrenches": [...]}]}` input of
 * `dynagen eval` (wrenches: numeric/wrenches.ts).
 */
import type { JointState } from '../numeric/state-values';
import { readWrenches, type ExternalWrench } from '../numeric/wrenches';
import { CliError } from './errors';

export interface EvalState extends JointState {
  readonly qd: number[];
  readonly qdd: number[];
  /** wrenches acting at frames (absent: none) */
  readonly wrenches?: ExternalWrench[];
}

/**
 * The states of a robot of n joints, or, with `floating` (issue 32), of a floating robot: q of
 * 7 + n (x y z qx qy qz qw, then the joints), q̇ and q̈ of 6 + n (the base's v and ω in its
 * axes, then the joints).
 */
export function parseStates(
  input: unknown,
  n: number,
  file: string,
  floating = false,
  /** what the n values are, where they are not the joints (coupled joints' coordinates) */
  coordinates?: string,
): EvalState[] {
  const fail = (path: string, msg: string): never => {
    throw new CliError(`${file}: ${path}: ${msg}`);
  };
  if (typeof input !== 'object' || input === null || Array.isArray(input))
    fail('', 'must be an object with "states"');
  const rec = input as Record<string, unknown>;
  for (const k of Object.keys(rec)) if (k !== 'states') fail(k, 'unknown field');
  const states = rec.states;
  if (!Array.isArray(states)) return fail('states', 'must be an array of states');
  return states.map((s, i): EvalState => {
    const p = `states[${i}]`;
    if (typeof s !== 'object' || s === null || Array.isArray(s)) fail(p, 'must be an object');
    const o = s as Record<string, unknown>;
    for (const k of Object.keys(o))
      if (!['q', 'qd', 'qdd', 'wrenches'].includes(k)) fail(`${p}.${k}`, 'unknown field');
    const vec = (k: string, required: boolean): number[] => {
      const v = o[k];
      const size = floating ? n + (k === 'q' ? 7 : 6) : n;
      const what = !floating
        ? (coordinates ?? `the robot has ${n} joints`)
        : k === 'q'
          ? `a floating robot's q has 7 + ${n} (x y z qx qy qz qw, then the joints)`
          : `a floating robot's ${k} has 6 + ${n} (the base's v and ω in its axes, then the joints)`;
      if (v === undefined && !required) return new Array<number>(size).fill(0);
      if (!Array.isArray(v)) return fail(`${p}.${k}`, `must be an array of ${size} numbers`);
      if (v.length !== size) fail(`${p}.${k}`, `has ${v.length} entries, ${what}`);
      v.forEach((x, j) => {
        if (typeof x !== 'number' || !Number.isFinite(x))
          fail(`${p}.${k}[${j}]`, 'must be a finite number');
      });
      return v as number[];
    };
    const state = { q: vec('q', true), qd: vec('qd', false), qdd: vec('qdd', false) };
    return o.wrenches === undefined
      ? state
      : { ...state, wrenches: readWrenches(o.wrenches, `${p}.wrenches`, fail) };
  });
}
