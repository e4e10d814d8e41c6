/**
 * Forward-mode differentiation of DAG expressions with respect to one input node, in the
 * same Dag (so derivatives share subexpressions with what they differentiate):
 * d(a + b) = da + db, d(ab) = da·b + a·db, d(a/b) = (da − (a/b)·db)/b,
 * d sin a = cos a·da, d cos a = −sin a·da, d √a = da/(2√a), d sgn a = 0.
 */
import { topological, type Dag, type Node } from './dag';

export function derivative(dag: Dag, roots: readonly Node[], wrt: Node): Node[] {
  return derivatives(dag, roots, [wrt])[0]!;
}

/**
 * The derivatives of `roots` with respect to each of `wrt` (one column each): the roots'
 * topological order found once, and a node whose operands' derivatives are zero skipped
 * (its derivative is zero), so that n columns of a large robot's functions cost n passes over
 * an array, not n traversals of the DAG.
 */
export function derivatives(dag: Dag, roots: readonly Node[], wrt: readonly Node[]): Node[][] {
  const order = topological(roots);
  const at = new Map<number, number>();
  order.forEach((n, k) => at.set(n.id, k));
  const zero = dag.zero;
  const a = order.map((n) => ('a' in n ? at.get(n.a.id)! : -1));
  const b = order.map((n) => ('b' in n ? at.get(n.b.id)! : -1));
  return wrt.map((w) => {
    const d = new Array<Node>(order.length);
    for (let k = 0; k < order.length; k++) {
      const n = order[k]!;
      const da = a[k]! >= 0 ? d[a[k]!]! : zero;
      const db = b[k]! >= 0 ? d[b[k]!]! : zero;
      if (n.op === 'input') {
        d[k] = n === w ? dag.one : zero;
        continue;
      }
      if (da === zero && db === zero) {
        d[k] = zero;
        continue;
      }
      let x: Node;
      switch (n.op) {
        case 'const':
          x = zero;
          break;
        case 'add':
          x = dag.add(da, db);
          break;
        case 'mul':
          x = dag.add(dag.mul(da, n.b), dag.mul(n.a, db));
          break;
        case 'div':
          x = dag.div(dag.sub(da, dag.mul(n, db)), n.b);
          break;
        case 'neg':
          x = dag.neg(da);
          break;
        case 'sin':
          x = dag.mul(dag.cos(n.a), da);
          break;
        case 'cos':
          x = dag.neg(dag.mul(dag.sin(n.a), da));
          break;
        case 'sqrt':
          x = dag.div(da, dag.mul(dag.constant(2), n));
          break;
        case 'sign':
          x = zero; // almost everywhere (friction's sgn q̇ in τ, never in C q̇)
          break;
      }
      d[k] = x;
    }
    return roots.map((r) => d[at.get(r.id)!]!);
  });
}
