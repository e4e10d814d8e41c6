/**
 * A frame's generated pose and Jacobian (codegen/frame-spec.ts) instantiated, and what the
 * page computes with it: the velocity manipulability ellipsoid, one damped least-squares
 * step of inverse kinematics, and the joint forces of a wrench at the frame.
 *
 *   ellipsoid  the image of ‖q̇‖ ≤ 1 under the position Jacobian J_p: axes the eigenvectors of
 *              J_p J_pᵀ, semi-axes the square roots of its eigenvalues (Yoshikawa 1985)
 *   DLS        Δq = J_pᵀ (J_p J_pᵀ + λ² E)⁻¹ e for a position error e (Cholesky; Wampler 1986;
 *              Nakamura & Hanafusa 1986), then clamped to the joint limits
 *   wrench     τ_ext = Jᵀ w, w = [f; m] in base axes about the frame's origin
 */
import { choleskySolve } from './compiled-dynamics';
import { symmetricEigen3 } from './symmetric-eigenvalues';

/** Plain data for a worker or the page: the function's source is numbers and indices only. */
export interface FrameKernelSpec {
  /** velocity coordinates: J's columns */
  readonly n: number;
  /** a floating base's: the joints' first column of J (6) and first entry of q (7) */
  readonly joints?: { readonly v: number; readonly q: number };
  readonly frame: string;
  /** `function (q, R, pos, J)`: R 3 × 3 and J 6 × n row-major, base axes about the origin */
  readonly source: string;
}

export interface FrameKernel {
  readonly n: number;
  /** the joints' first column of J and first entry of q (0 and 0 on a fixed base) */
  readonly joints: { readonly v: number; readonly q: number };
  readonly frame: string;
  /** writes R, pos and J at q (their own arrays, read them before the next call) */
  at(q: ArrayLike<number>): {
    readonly R: Float64Array;
    readonly pos: Float64Array;
    readonly J: Float64Array;
  };
}

type Evaluator = (
  q: ArrayLike<number>,
  R: Float64Array,
  pos: Float64Array,
  J: Float64Array,
) => void;

export function instantiateFrameKernel(spec: FrameKernelSpec): FrameKernel {
  // the source is made by codegen/frame-spec.ts from numbers and indices only
  // eslint-disable-next-line no-new-func
  const f = new Function(spec.source)() as Evaluator;
  const R = new Float64Array(9);
  const pos = new Float64Array(3);
  const J = new Float64Array(6 * spec.n);
  return {
    n: spec.n,
    joints: spec.joints ?? { v: 0, q: 0 },
    frame: spec.frame,
    at(q) {
      f(q, R, pos, J);
      return { R, pos, J };
    },
  };
}

/**
 * J_p J_pᵀ (3 × 3, row-major) of a Jacobian's first three (position) rows, n columns, over
 * the columns from `from` on (a floating base's six apart: the joints').
 */
export function positionGram(J: ArrayLike<number>, n: number, from = 0): Float64Array {
  const A = new Float64Array(9);
  for (let a = 0; a < 3; a++)
    for (let b = a; b < 3; b++) {
      let s = 0;
      for (let k = from; k < n; k++) s += J[a * n + k]! * J[b * n + k]!;
      A[a * 3 + b] = A[b * 3 + a] = s;
    }
  return A;
}

/** The velocity manipulability ellipsoid: semi-axes (descending) and their unit directions. */
export function manipulabilityEllipsoid(
  J: ArrayLike<number>,
  n: number,
  from = 0,
): { radii: number[]; axes: [number, number, number][] } {
  const { values, vectors } = symmetricEigen3(positionGram(J, n, from));
  const order = [0, 1, 2].sort((a, b) => values[b]! - values[a]!);
  return {
    radii: order.map((k) => Math.sqrt(Math.max(0, values[k]!))),
    axes: order.map((k) => [vectors[k * 3]!, vectors[k * 3 + 1]!, vectors[k * 3 + 2]!]),
  };
}

/**
 * One damped least-squares step toward `target` (the frame's origin, base frame), within
 * [lower, upper] per joint; returns the distance left before the step.
 */
export function dlsStep(
  kernel: FrameKernel,
  q: Float64Array,
  target: readonly number[],
  lower: ArrayLike<number>,
  upper: ArrayLike<number>,
  damping: number,
): number {
  const n = kernel.n;
  const { v: from, q: at } = kernel.joints;
  const { pos, J } = kernel.at(q);
  const e = [target[0]! - pos[0]!, target[1]! - pos[1]!, target[2]! - pos[2]!];
  const distance = Math.hypot(e[0]!, e[1]!, e[2]!);
  // the joints move, not a floating base
  const A = positionGram(J, n, from);
  const d2 = damping * damping;
  A[0] += d2;
  A[4] += d2;
  A[8] += d2;
  const y = new Float64Array(3);
  choleskySolve(A, 3, new Float64Array(9), Float64Array.from(e), y);
  for (let k = from; k < n; k++) {
    const dq = J[k]! * y[0]! + J[n + k]! * y[1]! + J[2 * n + k]! * y[2]!;
    const [i, j] = [at + k - from, k - from];
    q[i] = Math.min(upper[j]!, Math.max(lower[j]!, q[i]! + dq));
  }
  return distance;
}

/** τ_ext = Jᵀ w at q (w = [f; m], base axes, about the frame's origin). */
export function wrenchTorque(
  kernel: FrameKernel,
  q: ArrayLike<number>,
  w: readonly number[],
  out: Float64Array,
): void {
  const n = kernel.n;
  const { J } = kernel.at(q);
  for (let k = 0; k < n; k++) {
    let s = 0;
    for (let r = 0; r < 6; r++) s += J[r * n + k]! * w[r]!;
    out[k] = s;
  }
}
