/**
 * Derivatives with respect to a configuration in its tangent space (issue 32), as Pinocchio's
 * computeRNEADerivatives and computeABADerivatives define them: ∂f/∂q is the derivative along
 * q ⊕ δ at δ = 0, δ ∈ ℝ^nv, with ⊕ each joint's integrate. A revolute or prismatic joint's q
 * moves by δ; a free-flyer's pose by the right (local) exponential, to first order
 *
 *   p ⊕ δ = p + R(quat) δv,   quat ⊕ δ = quat ⊗ (δω / 2, 1)
 *
 * (numeric/configuration.ts's integrate; exp's second-order terms do not reach a first
 * derivative at δ = 0). The perturbed configuration is built over DAG inputs `dq` (the
 * directions), the function differentiated along them, and the `dq` replaced by 0.
 */
import { quaternionMatrix } from '../model/free-flyer';
import type { Coordinates } from '../model/coordinates';
import type { JointModel } from '../model/joint-model';
import { rebuild, type Dag, type Node } from './dag';

export interface TangentConfiguration {
  /** q ⊕ δ (nq nodes) */
  readonly q: readonly Node[];
  /** the directions to differentiate along, one per velocity coordinate */
  readonly directions: readonly Node[];
  /** roots with δ = 0 */
  atZero(roots: readonly Node[]): Node[];
}

export function tangentConfiguration(
  dag: Dag,
  q: readonly Node[],
  links: readonly { readonly joint: JointModel<Node> }[],
  at: Coordinates,
): TangentConfiguration {
  const out = [...q];
  const directions: Node[] = new Array<Node>(at.nv);
  links.forEach((l, i) => {
    const iq = at.iq[i]!;
    const iv = at.iv[i]!;
    if (l.joint.type !== 'free') {
      directions[iv] = q[iq]!;
      return;
    }
    const d = [0, 1, 2, 3, 4, 5].map((k) => dag.input('dq', iv + k));
    d.forEach((x, k) => (directions[iv + k] = x));
    const [x, y, z, w] = [q[iq + 3]!, q[iq + 4]!, q[iq + 5]!, q[iq + 6]!];
    const R = quaternionMatrix(dag, x, y, z, w);
    for (let r = 0; r < 3; r++)
      out[iq + r] = dag.add(
        q[iq + r]!,
        dag.add(
          dag.add(dag.mul(R[r]![0]!, d[0]!), dag.mul(R[r]![1]!, d[1]!)),
          dag.mul(R[r]![2]!, d[2]!),
        ),
      );
    const half = dag.constant(0.5);
    const [a, b, c] = [dag.mul(half, d[3]!), dag.mul(half, d[4]!), dag.mul(half, d[5]!)];
    const sum = (...xs: Node[]) => xs.reduce((s, t) => dag.add(s, t));
    out[iq + 3] = sum(dag.mul(w, a), x, dag.mul(y, c), dag.neg(dag.mul(z, b)));
    out[iq + 4] = sum(dag.mul(w, b), dag.neg(dag.mul(x, c)), y, dag.mul(z, a));
    out[iq + 5] = sum(dag.mul(w, c), dag.mul(x, b), dag.neg(dag.mul(y, a)), z);
    out[iq + 6] = sum(w, dag.neg(dag.mul(x, a)), dag.neg(dag.mul(y, b)), dag.neg(dag.mul(z, c)));
  });
  return {
    q: out,
    directions,
    atZero: (roots) => rebuild(dag, roots, (n) => (n.array === 'dq' ? dag.zero : n)),
  };
}
