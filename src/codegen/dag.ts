/**
 * A hash-consed expression DAG for code generation: every distinct expression is built
 * once (so common subexpressions are shared by construction, the "CSE" of the generated
 * code), with constant folding and the pruning of zeros and ones as nodes are made
 * (Khalil & Kleinfinger's "customized" symbolic Newton-Euler relies on exactly that).
 *
 * Nodes are binary `add` and `mul` with operands in a canonical order (so a·b and b·a are
 * one node), `neg` (free: a sign), `div`, `sin`, `cos`, `sqrt`, constants and inputs
 * (q[i], qd[i], qdd[i], tau[i], p[i]). Constants are doubles; a product's constant is
 * kept positive, its sign becomes a `neg`, so x·c and −x·c share their product.
 *
 * Operation count (the rule): each `mul` and `div` node is one multiplication,
 * each `add` node one addition (a − b is add(a, neg b)); `neg` is free; sin and cos apart.
 */
import { quarterTurns } from '../robot/to-poly';

/** q, q̇, q̈, τ; p the parameters; ps the robot's own parameters where p are grouped ones */
/** w: the wrenches at frames (frame-functions.ts), 6 per frame */
/** dq: a tangent direction of the configuration (codegen/tangent.ts), 0 once differentiated */
export type InputArray =
  | 'q'
  | 'qd'
  | 'qdd'
  | 'tau'
  | 'p'
  | 'ps'
  | 'g'
  | 'w'
  | 'dq'
  /** Baumgarte's gains [α, β] (loop-functions.ts) */
  | 'gains';

export type Node =
  | { readonly id: number; readonly op: 'const'; readonly value: number }
  | {
      readonly id: number;
      readonly op: 'input';
      readonly array: InputArray;
      readonly index: number;
    }
  | { readonly id: number; readonly op: 'add' | 'mul' | 'div'; readonly a: Node; readonly b: Node }
  | { readonly id: number; readonly op: 'neg' | 'sin' | 'cos' | 'sqrt' | 'sign'; readonly a: Node };

/** The expressions of one generated unit, built in one Dag so that they share subexpressions. */
export class Dag {
  private readonly table = new Map<string, Node>();
  private next = 0;
  /** A label for a node the Newton-Euler recursion named (ω_i, v̇_i, …): for the compact form. */
  readonly labels = new Map<number, string>();
  readonly zero: Node;
  readonly one: Node;

  constructor() {
    this.zero = this.constant(0);
    this.one = this.constant(1);
  }

  get size(): number {
    return this.next;
  }

  private intern(key: string, make: (id: number) => Node): Node {
    let n = this.table.get(key);
    if (!n) {
      n = make(this.next++);
      this.table.set(key, n);
    }
    return n;
  }

  constant(value: number): Node {
    const v = Object.is(value, -0) ? 0 : value;
    if (!Number.isFinite(v)) throw new RangeError(`not a finite number: ${value}`);
    return this.intern(`c${v}`, (id) => ({ id, op: 'const', value: v }));
  }

  input(array: InputArray, index: number): Node {
    return this.intern(`i${array}${index}`, (id) => ({ id, op: 'input', array, index }));
  }

  neg(a: Node): Node {
    if (a.op === 'const') return this.constant(-a.value);
    if (a.op === 'neg') return a.a;
    return this.intern(`n${a.id}`, (id) => ({ id, op: 'neg', a }));
  }

  add(a: Node, b: Node): Node {
    if (a.op === 'const' && b.op === 'const') return this.constant(a.value + b.value);
    if (isZero(a)) return b;
    if (isZero(b)) return a;
    // −a + −b = −(a + b); a + (−a) = 0
    if (a.op === 'neg' && b.op === 'neg') return this.neg(this.add(a.a, b.a));
    if (a.op === 'neg' && a.a === b) return this.zero;
    if (b.op === 'neg' && b.a === a) return this.zero;
    const [x, y] = order(a, b);
    // keep a negated operand second (x − y), and a sum with one negated term as a − b
    const [p, q] = x.op === 'neg' && y.op !== 'neg' ? [y, x] : [x, y];
    return this.intern(`+${p.id},${q.id}`, (id) => ({ id, op: 'add', a: p, b: q }));
  }

  sub(a: Node, b: Node): Node {
    return this.add(a, this.neg(b));
  }

  mul(a: Node, b: Node): Node {
    if (a.op === 'const' && b.op === 'const') return this.constant(a.value * b.value);
    if (isZero(a) || isZero(b)) return this.zero;
    if (a.op === 'const' && a.value === 1) return b;
    if (b.op === 'const' && b.value === 1) return a;
    if (a.op === 'const' && a.value === -1) return this.neg(b);
    if (b.op === 'const' && b.value === -1) return this.neg(a);
    // signs out: (−a)·b = −(a·b); a negative constant becomes a positive one and a sign
    if (a.op === 'neg') return this.neg(this.mul(a.a, b));
    if (b.op === 'neg') return this.neg(this.mul(a, b.a));
    if (a.op === 'const' && a.value < 0) return this.neg(this.mul(this.constant(-a.value), b));
    if (b.op === 'const' && b.value < 0) return this.neg(this.mul(a, this.constant(-b.value)));
    // c1·(c2·x) = (c1 c2)·x
    if (a.op === 'const' && b.op === 'mul' && b.a.op === 'const')
      return this.mul(this.constant(a.value * b.a.value), b.b);
    if (b.op === 'const' && a.op === 'mul' && a.a.op === 'const')
      return this.mul(this.constant(b.value * a.a.value), a.b);
    const [x, y] = order(a, b);
    return this.intern(`*${x.id},${y.id}`, (id) => ({ id, op: 'mul', a: x, b: y }));
  }

  div(a: Node, b: Node): Node {
    if (b.op === 'const') {
      if (b.value === 0) throw new RangeError('division by zero');
      return this.mul(a, this.constant(1 / b.value));
    }
    if (isZero(a)) return this.zero;
    if (a.op === 'neg') return this.neg(this.div(a.a, b));
    if (b.op === 'neg') return this.neg(this.div(a, b.a));
    return this.intern(`/${a.id},${b.id}`, (id) => ({ id, op: 'div', a, b }));
  }

  /** sin, cos of a constant are folded, exactly at multiples of π/2 (quarterTurns). */
  sin(a: Node): Node {
    if (a.op === 'const') return this.constant(snappedSin(a.value));
    if (a.op === 'neg') return this.neg(this.sin(a.a));
    return this.intern(`s${a.id}`, (id) => ({ id, op: 'sin', a }));
  }

  cos(a: Node): Node {
    if (a.op === 'const') return this.constant(snappedSin(a.value + Math.PI / 2));
    if (a.op === 'neg') return this.cos(a.a);
    return this.intern(`k${a.id}`, (id) => ({ id, op: 'cos', a }));
  }

  /** sgn a: −1, 0 or 1 (Coulomb friction), counted apart like sin and cos */
  sign(a: Node): Node {
    if (a.op === 'const') return this.constant(Math.sign(a.value));
    if (a.op === 'neg') return this.neg(this.sign(a.a));
    return this.intern(`g${a.id}`, (id) => ({ id, op: 'sign', a }));
  }

  sqrt(a: Node): Node {
    if (a.op === 'const') {
      if (a.value < 0) throw new RangeError('square root of a negative number');
      return this.constant(Math.sqrt(a.value));
    }
    return this.intern(`r${a.id}`, (id) => ({ id, op: 'sqrt', a }));
  }

  /** a^k for an integer k ≥ 0 by repeated squaring (k − 1 multiplications at most). */
  powInt(a: Node, k: number): Node {
    if (k === 0) return this.one;
    if (k === 1) return a;
    const half = this.powInt(a, Math.floor(k / 2));
    const sq = this.mul(half, half);
    return k % 2 === 0 ? sq : this.mul(sq, a);
  }

  /** a constant's value (spatial/field.ts's `known`) */
  known(a: Node): number | undefined {
    return a.op === 'const' ? a.value : undefined;
  }

  /** Names `node` for the compact form (the first name given wins). */
  label(node: Node, name: string): Node {
    if (node.op !== 'const' && node.op !== 'input' && !this.labels.has(node.id))
      this.labels.set(node.id, name);
    return node;
  }
}

export function isZero(n: Node): boolean {
  return n.op === 'const' && n.value === 0;
}

/** Operands of a commutative node: constants first, then by age. */
function order(a: Node, b: Node): [Node, Node] {
  if (a.op === 'const' && b.op !== 'const') return [a, b];
  if (b.op === 'const' && a.op !== 'const') return [b, a];
  return a.id <= b.id ? [a, b] : [b, a];
}

/** sin x, exactly 0, ±1 at a quarter turn (quarterTurns). */
function snappedSin(x: number): number {
  const k = quarterTurns(x);
  return k === undefined ? Math.sin(x) : [0, 1, 0, -1][((k % 4) + 4) % 4]!;
}

/** The nodes reachable from `roots`, children before parents. */
export function topological(roots: readonly Node[]): Node[] {
  const seen = new Set<number>();
  const out: Node[] = [];
  const stack: [Node, boolean][] = roots.map((r) => [r, false]);
  while (stack.length > 0) {
    const [n, expanded] = stack.pop()!;
    if (expanded) {
      out.push(n);
      continue;
    }
    if (seen.has(n.id)) continue;
    seen.add(n.id);
    stack.push([n, true]);
    if ('b' in n) stack.push([n.b, false]);
    if ('a' in n) stack.push([n.a, false]);
  }
  return out;
}

export interface OpCount {
  mul: number;
  add: number;
  trig: number;
  sqrt: number;
}

/** The operations to evaluate `roots` once, each shared node once. */
export function countOps(roots: readonly Node[]): OpCount {
  const c: OpCount = { mul: 0, add: 0, trig: 0, sqrt: 0 };
  for (const n of topological(roots)) {
    if (n.op === 'mul' || n.op === 'div') c.mul++;
    else if (n.op === 'add') c.add++;
    else if (n.op === 'sin' || n.op === 'cos') c.trig++;
    else if (n.op === 'sqrt') c.sqrt++;
  }
  return c;
}

/**
 * `roots` built again in `into`, each input replaced by `input(node)`: the same
 * expressions over other inputs, folded and shared anew.
 */
export function rebuild(
  into: Dag,
  roots: readonly Node[],
  input: (n: Extract<Node, { op: 'input' }>) => Node,
): Node[] {
  const made = new Map<number, Node>();
  const get = (n: Node) => made.get(n.id)!;
  for (const n of topological(roots)) {
    let x: Node;
    switch (n.op) {
      case 'const':
        x = into.constant(n.value);
        break;
      case 'input':
        x = input(n);
        break;
      case 'add':
        x = into.add(get(n.a), get(n.b));
        break;
      case 'mul':
        x = into.mul(get(n.a), get(n.b));
        break;
      case 'div':
        x = into.div(get(n.a), get(n.b));
        break;
      case 'neg':
        x = into.neg(get(n.a));
        break;
      case 'sin':
        x = into.sin(get(n.a));
        break;
      case 'cos':
        x = into.cos(get(n.a));
        break;
      case 'sqrt':
        x = into.sqrt(get(n.a));
        break;
      case 'sign':
        x = into.sign(get(n.a));
        break;
    }
    made.set(n.id, x);
  }
  return roots.map(get);
}
