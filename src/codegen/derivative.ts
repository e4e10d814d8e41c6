/**
 * Forward-mode differentiation of DAG expressions with respect to one input node, in the
 * same Dag (so derivatives share subexpressions with what they differentiate):
 * d(a + b) = da + db, d(ab) = da·b + a·db, d(a/b) = (da − (a/b)·db)/b,
 * d sin a = cos a·da, d cos a = −sin a·da, d √a = da/(2√a), d sgn a = 0.
 */
import { topological, type Dag, type Node } from './dag';

export function derivative(dag: Dag, roots: readonly Node[], wrt: Node): Node[] {
  const d = new Map<number, Node>();
  for (const n of topological(roots)) {
    let x: Node;
    switch (n.op) {
      case 'const':
        x = dag.zero;
        break;
      case 'input':
        x = n === wrt ? dag.one : dag.zero;
        break;
      case 'add':
        x = dag.add(d.get(n.a.id)!, d.get(n.b.id)!);
        break;
      case 'mul':
        x = dag.add(dag.mul(d.get(n.a.id)!, n.b), dag.mul(n.a, d.get(n.b.id)!));
        break;
      case 'div':
        x = dag.div(dag.sub(d.get(n.a.id)!, dag.mul(n, d.get(n.b.id)!)), n.b);
        break;
      case 'neg':
        x = dag.neg(d.get(n.a.id)!);
        break;
      case 'sin':
        x = dag.mul(dag.cos(n.a), d.get(n.a.id)!);
        break;
      case 'cos':
        x = dag.neg(dag.mul(dag.sin(n.a), d.get(n.a.id)!));
        break;
      case 'sqrt':
        x = dag.div(d.get(n.a.id)!, dag.mul(dag.constant(2), n));
        break;
      case 'sign':
        x = dag.zero; // almost everywhere (friction's sgn q̇ in τ, never in C q̇)
        break;
    }
    d.set(n.id, x);
  }
  return roots.map((r) => d.get(r.id)!);
}
