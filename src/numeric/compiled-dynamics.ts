/**
 * The derived D(q), C(q, q̇) q̇ and G(q) as one compiled numeric function, and forward
 * dynamics q̈ = D⁻¹ (τ − C q̇ − G) by a Cholesky solve (D is symmetric positive definite).
 *
 * A DynamicsSpec is the plain-JSON form (generated source, parameter values, joint slots)
 * that a worker sends to the page; `instantiate` turns it into working functions.
 */
import type { Poly } from '../cas/poly';
import { fillDerivedValues } from '../cas/variables';
import { derive, type Derivation } from '../dynamics/derive';
import { substituteValues } from '../robot/substitute-values';
import type { RobotModel } from '../robot/types';
import type { ForwardModel } from './forward-model';
import { compilePolys, evaluatorFromSource, generateSource, type CompiledFn } from './compile';
import { jointOffsets, parameterValues, setJointValues } from './state-values';

export class SingularInertiaError extends Error {
  override readonly name = 'SingularInertiaError';
}

/** Plain data: crosses the worker boundary as JSON. */
export interface DynamicsSpec {
  readonly n: number;
  /** Body of `(v, o) => void`, numbers and indices only (compile.ts). */
  readonly source: string;
  /** The value vector with every parameter and derived constant filled in. */
  readonly values: readonly number[];
  readonly slots: readonly { sin: number; cos: number; q: number; qd: number; qdd: number }[];
  readonly offsets: readonly number[];
}

/** The compiled equations: a ForwardModel (forward, gravity, energy) plus `evaluate`. */
export interface CompiledDynamics extends ForwardModel {
  readonly n: number;
  readonly generated: boolean;
  /** Writes D (row-major n×n), C q̇ and G at (q, q̇) into the given arrays. */
  evaluate(
    q: ArrayLike<number>,
    qd: ArrayLike<number>,
    D: Float64Array,
    Cqd: Float64Array,
    G: Float64Array,
  ): void;
}

/** D (upper triangle, row by row), C q̇, G, then V. */
function outputs(d: Derivation): Poly[] {
  const polys: Poly[] = [];
  for (let i = 0; i < d.n; i++) for (let k = i; k < d.n; k++) polys.push(d.D[i]![k]!);
  polys.push(...d.Cqd, ...d.G, d.V);
  return polys;
}

/** Throws RobotConfigError naming `values.X` when a symbol has no number. */
export function dynamicsSpec(d: Derivation): DynamicsSpec {
  return { ...stateLayout(d), source: generateSource(outputs(d)) };
}

/** Everything of a spec but the source: the value vector, joint slots and offsets. */
function stateLayout(d: Derivation): Omit<DynamicsSpec, 'source'> {
  const values = parameterValues(d.robot.model);
  fillDerivedValues(values);
  return {
    n: d.n,
    values: Array.from(values, (x) => (Number.isNaN(x) ? 0 : x)),
    slots: d.joints.map((j) => ({ ...j.slots })),
    offsets: Array.from(jointOffsets(d.joints, values)),
  };
}

export function compileDynamics(
  d: Derivation,
  options: { interpret?: boolean } = {},
): CompiledDynamics {
  if (options.interpret) {
    return build(stateLayout(d), compilePolys(outputs(d), { interpret: true }).fn, false);
  }
  return instantiate(dynamicsSpec(d));
}

/** Builds the functions from a spec (generated code; the interpreter needs the Polys). */
export function instantiate(spec: DynamicsSpec): CompiledDynamics {
  // The source is made by generateSource from numbers and indices only.
  return build(spec, evaluatorFromSource(spec.source), true);
}

function build(
  spec: Omit<DynamicsSpec, 'source'>,
  fn: CompiledFn,
  generated: boolean,
): CompiledDynamics {
  const n = spec.n;
  const values = Float64Array.from(spec.values);
  const offsets = Float64Array.from(spec.offsets);
  const joints = spec.slots.map((slots) => ({ slots }));
  const out = new Float64Array((n * (n + 1)) / 2 + 2 * n + 1);
  const Dm = new Float64Array(n * n);
  const Cv = new Float64Array(n);
  const Gv = new Float64Array(n);
  const L = new Float64Array(n * n);
  const y = new Float64Array(n);
  const state = { q: [] as ArrayLike<number>, qd: [] as ArrayLike<number> };

  const evaluate: CompiledDynamics['evaluate'] = (q, qd, D, Cqd, G) => {
    state.q = q;
    state.qd = qd;
    setJointValues(values, joints, state, offsets);
    fn(values, out);
    let t = 0;
    for (let i = 0; i < n; i++) {
      for (let k = i; k < n; k++) {
        D[i * n + k] = out[t]!;
        D[k * n + i] = out[t]!;
        t++;
      }
    }
    for (let i = 0; i < n; i++) Cqd[i] = out[t + i]!;
    for (let i = 0; i < n; i++) G[i] = out[t + n + i]!;
  };

  const forward: CompiledDynamics['forward'] = (q, qd, tau, qdd) => {
    evaluate(q, qd, Dm, Cv, Gv);
    for (let i = 0; i < n; i++) y[i] = tau[i]! - Cv[i]! - Gv[i]!;
    choleskySolve(Dm, n, L, y, qdd);
  };

  const gravity: CompiledDynamics['gravity'] = (q, G) => {
    evaluate(q, zeros, Dm, Cv, G);
  };
  const zeros = new Float64Array(n);

  const energy: CompiledDynamics['energy'] = (q, qd) => {
    evaluate(q, qd, Dm, Cv, Gv);
    let kinetic = 0;
    for (let i = 0; i < n; i++) {
      let s = 0;
      for (let k = 0; k < n; k++) s += Dm[i * n + k]! * qd[k]!;
      kinetic += 0.5 * qd[i]! * s;
    }
    return { kinetic, potential: out[out.length - 1]! };
  };

  return { n, generated, evaluate, forward, gravity, energy };
}

/** Solves A x = b for symmetric positive definite A (row-major), by A = L Lᵀ. */
export function choleskySolve(
  A: Float64Array,
  n: number,
  L: Float64Array,
  b: Float64Array,
  x: Float64Array,
): void {
  for (let i = 0; i < n; i++) {
    for (let j = 0; j <= i; j++) {
      let s = A[i * n + j]!;
      for (let k = 0; k < j; k++) s -= L[i * n + k]! * L[j * n + k]!;
      if (i === j) {
        if (!(s > 0) || !Number.isFinite(s)) {
          throw new SingularInertiaError(
            `the inertia matrix D is not positive definite (pivot ${i + 1} is ${s})`,
          );
        }
        L[i * n + i] = Math.sqrt(s);
      } else L[i * n + j] = s / L[j * n + j]!;
    }
  }
  for (let i = 0; i < n; i++) {
    let s = b[i]!;
    for (let k = 0; k < i; k++) s -= L[i * n + k]! * x[k]!;
    x[i] = s / L[i * n + i]!;
  }
  for (let i = n - 1; i >= 0; i--) {
    let s = x[i]!;
    for (let k = i + 1; k < n; k++) s -= L[k * n + i]! * x[k]!;
    x[i] = s / L[i * n + i]!;
  }
}

/**
 * The compiled equations for simulation: the robot's equations with its numbers
 * substituted before compiling (robot/substitute-values.ts). Throws RobotConfigError naming
 * `values.X` when a symbol has no number.
 */
export function simulationSpec(model: RobotModel): DynamicsSpec {
  return dynamicsSpec(derive(substituteValues(model)));
}
