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

/**
 * The gradients of each of `roots` with respect to `wrt` (one row per root), by reverse
 * accumulation (Griewank & Walther, Evaluating Derivatives, 2008, ch. 3): for root r, the
 * adjoint x̄ = ∂r/∂x of every node x in r's cone, from r̄ = 1 down the topological order,
 *
 *   c = a + b: ā += c̄, b̄ += c̄;   c = ab: ā += c̄ b, b̄ += c̄ a;   c = a/b: ā += c̄/b, b̄ −= c̄ c/b;
 *   c = −a: ā −= c̄;   c = sin a: ā += c̄ cos a;   c = cos a: ā −= c̄ sin a;   c = √a: ā += c̄/(2c)
 *
 * (sgn: 0 almost everywhere), and only into nodes that depend on `wrt`. One pass per root
 * gives its derivatives along every input at once: for τ of a tree (n roots, 2n inputs q
 * and q̇) a link's wrench reaches only its ancestors' τ, so the passes touch about half of
 * what forward differentiation's 2n directions do (issue 32 part 4).
 */
export function gradients(dag: Dag, roots: readonly Node[], wrt: readonly Node[]): Node[][] {
  const order = topological(roots);
  const at = new Map<number, number>();
  order.forEach((n, k) => at.set(n.id, k));
  const wrtIds = new Set(wrt.map((w) => w.id));
  const a = order.map((n) => ('a' in n ? at.get(n.a.id)! : -1));
  const b = order.map((n) => ('b' in n ? at.get(n.b.id)! : -1));
  // whether a node depends on `wrt` (its adjoint is needed)
  const dep = new Array<boolean>(order.length).fill(false);
  order.forEach((n, k) => {
    if (n.op === 'input') dep[k] = wrtIds.has(n.id);
    else if (n.op !== 'const' && n.op !== 'sign')
      dep[k] = (a[k]! >= 0 && dep[a[k]!]!) || (b[k]! >= 0 && dep[b[k]!]!);
  });
  const adjoint = new Array<Node | undefined>(order.length);
  return roots.map((root) => {
    adjoint.fill(undefined);
    const top = at.get(root.id)!;
    const push = (k: number, v: Node) => {
      if (!dep[k]) return;
      const o = adjoint[k];
      adjoint[k] = o ? dag.add(o, v) : v;
    };
    if (dep[top]) adjoint[top] = dag.one;
    for (let k = top; k >= 0; k--) {
      const g = adjoint[k];
      if (!g) continue;
      const n = order[k]!;
      switch (n.op) {
        case 'add':
          push(a[k]!, g);
          push(b[k]!, g);
          break;
        case 'neg':
          push(a[k]!, dag.neg(g));
          break;
        case 'mul':
          if (dep[a[k]!]) push(a[k]!, dag.mul(g, n.b));
          if (dep[b[k]!]) push(b[k]!, dag.mul(g, n.a));
          break;
        case 'div':
          if (dep[a[k]!]) push(a[k]!, dag.div(g, n.b));
          if (dep[b[k]!]) push(b[k]!, dag.neg(dag.div(dag.mul(g, n), n.b)));
          break;
        case 'sin':
          push(a[k]!, dag.mul(g, dag.cos(n.a)));
          break;
        case 'cos':
          push(a[k]!, dag.neg(dag.mul(g, dag.sin(n.a))));
          break;
        case 'sqrt':
          push(a[k]!, dag.div(g, dag.mul(dag.constant(2), n)));
          break;
        default:
          break;
      }
    }
    return wrt.map((w) => {
      const k = at.get(w.id);
      return (k === undefined ? undefined : adjoint[k]) ?? dag.zero;
    });
  });
}
