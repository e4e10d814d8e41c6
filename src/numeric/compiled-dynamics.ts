/**
 * The derived D(q), C(q, q̇) q̇ and G(q) as compiled numeric functions, and forward
 * dynamics q̈ = D⁻¹ (τ − C q̇ − G) by a Cholesky solve (D is symmetric positive definite).
 *
 * What is compiled is D, its derivatives ∂D/∂q_k and G (all functions of q alone), G on
 * its own, and D with V for the energy. C q̇ is then the Christoffel contraction of the compiled ∂D/∂q_k
 * (coriolis-contraction.ts), which is the derivation's C q̇ exactly (the tests compare them
 * to 1e-12). For a 7-joint arm that is twice as fast as compiling C q̇ itself: its
 * non-zero ∂D_ij/∂q_k have 15,863 terms in q, its C q̇ 27,243 terms each also multiplied
 * by two joint velocities (`npm run bench`: ~52,000 against ~27,000 evaluations/s).
 *
 * A DynamicsSpec (dynamics-spec.ts makes it) is the plain-JSON form (generated sources,
 * parameter values, joint slots) that a worker sends on; `instantiate` turns it into
 * working functions.
 */
import type { RobotModel } from '../robot/types';
import { instantiateContacts } from './contact-model';
import type { ClosedChainSpec } from './closed-chain-kernel';
import { instantiateClosedChain } from './closed-chain-model';
import { choleskySubstitute } from './cholesky';
import { evaluatorsFromSource, type CompiledFn } from './compile';
import {
  contractionFromSource,
  type Contraction,
  type DerivativeEntry,
} from './coriolis-contraction';
import type { ForwardModel } from './forward-model';
import { instantiateRecursion, type RecursionSpec } from './recursion-dynamics';
import { setJointValues } from './state-values';

export class SingularInertiaError extends Error {
  override readonly name = 'SingularInertiaError';
}

/**
 * What the simulation compiles, plain data that crosses the worker boundary as JSON: the
 * closed form (below), or the Newton-Euler recursion (recursion-dynamics.ts) for robots
 * whose closed form is too large or slow to build, or a closed chain's kernels
 * (closed-chain-kernel.ts).
 */
export type DynamicsSpec = ClosedFormSpec | RecursionSpec | ClosedChainSpec | ContactSpec;

/** A free robot's equations held by its contacts (contact-model.ts): `base` its own spec. */
export interface ContactSpec {
  readonly kind: 'contacts';
  readonly n: number;
  readonly source: string;
  readonly base: ClosedFormSpec | RecursionSpec;
  readonly model: RobotModel;
}

/** The expanded closed form's compiled sources. */
export interface ClosedFormSpec {
  readonly kind?: 'closed-form';
  readonly n: number;
  /** Factory of the evaluators (compile.ts; the groups of dynamics-spec.ts): numbers and indices only. */
  readonly source: string;
  /** The value vector with every parameter and derived constant filled in. */
  readonly values: readonly number[];
  readonly slots: readonly {
    sin: number;
    cos: number;
    q: number;
    qd: number;
    qdd: number;
    sgn: number;
  }[];
  readonly offsets: readonly number[];
  /** [k, i, j] (i ≤ j) of each ∂D_ij/∂q_k that is not identically zero, in output order. */
  readonly dDEntries: readonly DerivativeEntry[];
  /** Factory of the C q̇ contraction (coriolis-contraction.ts): numbers and indices only. */
  readonly contraction: string;
}

/** A spec without its generated sources. */
export type DynamicsLayout = Omit<ClosedFormSpec, 'source' | 'contraction' | 'kind'>;

/** The compiled equations: a ForwardModel (forward, gravity, evaluate, energy), generated or not. */
export interface CompiledDynamics extends ForwardModel {
  readonly n: number;
  readonly generated: boolean;
  /**
   * A floating robot's momentum about its centre of mass, h_G = [l; k_G] (world axes,
   * algorithms/centroidal.ts), into out (6): the page plots it.
   */
  momentum?(q: ArrayLike<number>, qd: ArrayLike<number>, out: Float64Array): void;
  /** a run starts at q0 (contacts are held where they are then: contact-model.ts) */
  begin?(q0: ArrayLike<number>): void;
  /** the contacts' forces λ at (q, q̇, τ), per contact row, world axes (contact-model.ts) */
  contactForces?(q: ArrayLike<number>, qd: ArrayLike<number>, tau: ArrayLike<number>): number[];
}

/** Builds the functions from a spec (generated code; the interpreter needs the Polys). */
export function instantiate(spec: DynamicsSpec): CompiledDynamics {
  if (spec.kind === 'recursion') return instantiateRecursion(spec);
  if (spec.kind === 'closed-chain') return instantiateClosedChain(spec);
  if (spec.kind === 'contacts') return instantiateContacts(spec, instantiate(spec.base));
  // The source is made by generateSource from numbers and indices only.
  return buildDynamics(
    spec,
    evaluatorsFromSource(spec.source),
    contractionFromSource(spec.contraction),
    true,
  );
}

/** Outputs in the upper triangle of an n×n matrix. */
export const triangle = (n: number) => (n * (n + 1)) / 2;

export function buildDynamics(
  spec: DynamicsLayout,
  fns: readonly CompiledFn[],
  contract: Contraction,
  generated: boolean,
): CompiledDynamics {
  const [motion, gravityOnly, energies] = fns as [CompiledFn, CompiledFn, CompiledFn];
  const n = spec.n;
  const tri = triangle(n);
  const values = Float64Array.from(spec.values);
  const offsets = Float64Array.from(spec.offsets);
  const joints = spec.slots.map((slots) => ({ slots }));
  const entries = spec.dDEntries;
  const out = new Float64Array(tri + entries.length + n);
  const Dm = new Float64Array(n * n);
  const Cv = new Float64Array(n);
  const Gv = new Float64Array(n);
  const L = new Float64Array(n * n);
  const y = new Float64Array(n);
  const state = { q: [] as ArrayLike<number>, qd: [] as ArrayLike<number> };
  const setState = (q: ArrayLike<number>, qd: ArrayLike<number>) => {
    state.q = q;
    state.qd = qd;
    setJointValues(values, joints, state, offsets);
  };
  const unpack = (M: Float64Array) => {
    for (let i = 0, t = 0; i < n; i++) {
      for (let j = i; j < n; j++, t++) {
        M[i * n + j] = out[t]!;
        M[j * n + i] = out[t]!;
      }
    }
  };

  const evaluate: CompiledDynamics['evaluate'] = (q, qd, D, Cqd, G) => {
    setState(q, qd);
    motion(values, out);
    unpack(D);
    contract(out, qd, Cqd);
    const g = tri + entries.length;
    for (let i = 0; i < n; i++) G[i] = out[g + i]!;
  };

  const forward: CompiledDynamics['forward'] = (q, qd, tau, qdd) => {
    evaluate(q, qd, Dm, Cv, Gv);
    for (let i = 0; i < n; i++) y[i] = tau[i]! - Cv[i]! - Gv[i]!;
    choleskySolve(Dm, n, L, y, qdd);
  };

  const gravity: CompiledDynamics['gravity'] = (q, G) => {
    setState(q, zeros);
    gravityOnly(values, G);
  };
  const zeros = new Float64Array(n);

  const energy: CompiledDynamics['energy'] = (q, qd) => {
    setState(q, qd);
    energies(values, out); // D's upper triangle, then V
    unpack(Dm);
    let kinetic = 0;
    for (let i = 0; i < n; i++) {
      let s = 0;
      for (let k = 0; k < n; k++) s += Dm[i * n + k]! * qd[k]!;
      kinetic += 0.5 * qd[i]! * s;
    }
    return { kinetic, potential: out[tri]! };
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
  choleskySubstitute(L, n, b, x);
}
