/**
 * The functions that generated code provides, as DAG roots (one Dag for all, so that they
 * are built once; each is emitted and counted on its own):
 *
 *   tau(q, qd, qdd, p) = M q̈ + C q̇ + G     the Newton-Euler recursion (rne.ts)
 *   M(q, p)                                 column k = rne(q, 0, e_k) without gravity
 *   G(q, p)                                 rne(q, 0, 0) with gravity
 *   Cqd(q, qd, p)                           rne(q, q̇, 0) without gravity
 *   C(q, qd, p)                             ½ ∂(C q̇)/∂q̇: (C q̇)_i = Σ_jk c_ijk q̇_j q̇_k with c
 *                                           the Christoffel symbols, symmetric in j, k, so
 *                                           ∂(C q̇)_i/∂q̇_j = 2 Σ_k c_ijk q̇_k = 2 C_ij
 *   fd(q, qd, tau, p) = q̈                  M q̈ = τ − C q̇ − G solved by LDLᵀ (M is
 *                                           symmetric positive definite), unrolled
 *
 * Matrices are row-major, n×n.
 */
import type { RobotModel } from '../robot/types';
import { Dag, type Node } from './dag';
import { derivative } from './derivative';
import { rne } from './rne';
import { robotNodes, type RobotNodes } from './robot-nodes';

export const FUNCTION_NAMES = ['tau', 'M', 'G', 'Cqd', 'C', 'fd'] as const;
export type FunctionName = (typeof FUNCTION_NAMES)[number];

/** Which input arrays each function takes, in order (p always last). */
export const FUNCTION_INPUTS: Record<FunctionName, readonly ('q' | 'qd' | 'qdd' | 'tau')[]> = {
  tau: ['q', 'qd', 'qdd'],
  M: ['q'],
  G: ['q'],
  Cqd: ['q', 'qd'],
  C: ['q', 'qd'],
  fd: ['q', 'qd', 'tau'],
};

export const FUNCTION_OUTPUT: Record<FunctionName, string> = {
  tau: 'tau',
  M: 'M',
  G: 'G',
  Cqd: 'Cqd',
  C: 'C',
  fd: 'qdd',
};

export interface GeneratedFunctions {
  readonly dag: Dag;
  readonly robot: RobotNodes;
  readonly n: number;
  readonly outputs: Record<FunctionName, readonly Node[]>;
}

export function generatedFunctions(
  model: RobotModel,
  which: readonly FunctionName[] = FUNCTION_NAMES,
): GeneratedFunctions {
  const dag = new Dag();
  const robot = robotNodes(dag, model);
  const n = robot.links.length;
  const vec = (a: 'q' | 'qd' | 'qdd' | 'tau') =>
    Array.from({ length: n }, (_, i) => dag.input(a, i));
  const zeros = new Array<Node>(n).fill(dag.zero);
  const q = vec('q');
  const qd = vec('qd');
  const outputs = {} as Record<FunctionName, readonly Node[]>;
  const massMatrix = () => {
    const M: Node[] = new Array<Node>(n * n);
    for (let k = 0; k < n; k++) {
      const e = zeros.map((z, i) => (i === k ? dag.one : z));
      const col = rne(dag, robot, { q, qd: zeros, qdd: e, gravity: false });
      // symmetric: the lower triangle from the columns, mirrored
      for (let i = k; i < n; i++) M[i * n + k] = M[k * n + i] = col[i]!;
    }
    return M;
  };
  const need = new Set(which);
  if (need.has('tau')) outputs.tau = rne(dag, robot, { q, qd, qdd: vec('qdd'), gravity: true });
  if (need.has('M') || need.has('fd')) outputs.M = massMatrix();
  if (need.has('G')) outputs.G = rne(dag, robot, { q, qd: zeros, qdd: zeros, gravity: true });
  if (need.has('Cqd') || need.has('C'))
    outputs.Cqd = rne(dag, robot, { q, qd, qdd: zeros, gravity: false });
  if (need.has('C')) {
    const half = dag.constant(0.5);
    const C: Node[] = new Array<Node>(n * n);
    for (let j = 0; j < n; j++) {
      const dj = derivative(dag, outputs.Cqd, qd[j]!);
      for (let i = 0; i < n; i++) C[i * n + j] = dag.mul(half, dj[i]!);
    }
    outputs.C = C;
  }
  if (need.has('fd')) {
    const bias = rne(dag, robot, { q, qd, qdd: zeros, gravity: true });
    const tau = vec('tau');
    outputs.fd = ldltSolve(
      dag,
      outputs.M,
      bias.map((b, i) => dag.sub(tau[i]!, b)),
    );
  }
  for (const k of Object.keys(outputs) as FunctionName[]) if (!need.has(k)) delete outputs[k];
  return { dag, robot, n, outputs };
}

/**
 * x with A x = b for a symmetric positive-definite A (row-major), by A = L D Lᵀ
 * (Golub & Van Loan §4.1): D_j = A_jj − Σ_{k<j} L_jk² D_k,
 * L_ij = (A_ij − Σ_{k<j} L_ik L_jk D_k) / D_j, then L y = b, Lᵀ x = D⁻¹ y.
 */
export function ldltSolve(dag: Dag, A: readonly Node[], b: readonly Node[]): Node[] {
  const n = b.length;
  const L: Node[][] = Array.from({ length: n }, () => new Array<Node>(n).fill(dag.zero));
  const LD: Node[][] = Array.from({ length: n }, () => new Array<Node>(n).fill(dag.zero));
  const invD: Node[] = [];
  for (let j = 0; j < n; j++) {
    let dj = A[j * n + j]!;
    for (let k = 0; k < j; k++) dj = dag.sub(dj, dag.mul(LD[j]![k]!, L[j]![k]!));
    invD[j] = dag.div(dag.one, dj);
    for (let i = j + 1; i < n; i++) {
      let s = A[i * n + j]!;
      for (let k = 0; k < j; k++) s = dag.sub(s, dag.mul(L[i]![k]!, LD[j]![k]!));
      LD[i]![j] = s; // L_ij D_j
      L[i]![j] = dag.mul(s, invD[j]!);
    }
  }
  const y: Node[] = [];
  for (let i = 0; i < n; i++) {
    let s = b[i]!;
    for (let k = 0; k < i; k++) s = dag.sub(s, dag.mul(L[i]![k]!, y[k]!));
    y[i] = s;
  }
  const x: Node[] = new Array<Node>(n);
  for (let i = n - 1; i >= 0; i--) {
    let s = dag.mul(y[i]!, invD[i]!);
    for (let k = i + 1; k < n; k++) s = dag.sub(s, dag.mul(L[k]![i]!, x[k]!));
    x[i] = s;
  }
  return x;
}
