/**
 * A DAG's roots as straight-line code: a statement for each node that is used more than
 * once (or is a sine or cosine), the rest inlined into the expressions that use them, in
 * an order where every temporary comes before its uses. The syntax is the language's
 * (languages.ts): how inputs, constants, calls and temporaries are written.
 */
import { topological, type Node } from './dag';

export interface Syntax {
  /** q[i], q(i+1), … */
  input(array: string, index: number): string;
  constant(x: number): string;
  call(fn: 'sin' | 'cos' | 'sqrt' | 'sign', arg: string): string;
  /** the name of the k-th temporary, which holds `node` */
  temp(k: number, node: Node): string;
  /** a node that gets a line of its own even if used once (the compact form's named quantities) */
  keep?(node: Node): boolean;
  /** a·b and a/b; default `a*b`, `a/b` */
  mul?(a: string, b: string): string;
  div?(a: string, b: string): string;
}

export interface StraightLine {
  /** [temporary, expression] in order */
  readonly temps: readonly (readonly [string, string])[];
  /** the expression of each root */
  readonly results: readonly string[];
}

const ADD = 1;
const MUL = 2;
const UNARY = 3;
const ATOM = 4;

export function straightLine(roots: readonly Node[], syntax: Syntax): StraightLine {
  // by creation: a node's operands are always older than it, and the Newton-Euler
  // recursion built them link by link, so the code reads in the recursion's order
  const order = topological(roots).sort((a, b) => a.id - b.id);
  const uses = new Map<number, number>();
  const use = (n: Node, k: number) => uses.set(n.id, (uses.get(n.id) ?? 0) + k);
  for (const r of roots) use(r, 2); // roots are read out by name
  // parents before children; a sign is printed where it is used, so its operand is used
  // as often as the sign is
  for (let k = order.length - 1; k >= 0; k--) {
    const n = order[k]!;
    if (n.op === 'neg') use(n.a, uses.get(n.id) ?? 0);
    else {
      if ('a' in n) use(n.a, 1);
      if ('b' in n) use(n.b, 1);
    }
  }
  const temps: [string, string][] = [];
  // [text, precedence] of a node where it is used
  const printed = new Map<number, [string, number]>();
  const wrap = (n: Node, min: number): string => {
    const [t, p] = printed.get(n.id)!;
    return p < min ? `(${t})` : t;
  };
  for (const n of order) {
    let text: string;
    let prec: number;
    switch (n.op) {
      case 'const':
        text = syntax.constant(n.value);
        prec = n.value < 0 ? UNARY : ATOM;
        break;
      case 'input':
        text = syntax.input(n.array, n.index);
        prec = ATOM;
        break;
      case 'add':
        if (n.b.op === 'neg') text = `${wrap(n.a, ADD)} - ${wrap(n.b.a, MUL)}`;
        else if (n.b.op === 'const' && n.b.value < 0)
          text = `${wrap(n.a, ADD)} - ${syntax.constant(-n.b.value)}`;
        else text = `${wrap(n.a, ADD)} + ${wrap(n.b, ADD)}`;
        prec = ADD;
        break;
      case 'mul':
        text = syntax.mul
          ? syntax.mul(wrap(n.a, MUL), wrap(n.b, UNARY))
          : `${wrap(n.a, MUL)}*${wrap(n.b, UNARY)}`;
        prec = MUL;
        break;
      case 'div':
        text = syntax.div
          ? syntax.div(wrap(n.a, 0), wrap(n.b, 0))
          : `${wrap(n.a, MUL)}/${wrap(n.b, ATOM)}`;
        prec = MUL;
        break;
      case 'neg':
        text = `-${wrap(n.a, ATOM)}`;
        prec = UNARY;
        break;
      case 'sin':
      case 'cos':
      case 'sqrt':
      case 'sign':
        text = syntax.call(n.op, wrap(n.a, 0));
        prec = ATOM;
        break;
    }
    const leaf = n.op === 'const' || n.op === 'input' || n.op === 'neg';
    const own = (uses.get(n.id) ?? 0) > 1 || n.op === 'sin' || n.op === 'cos' || syntax.keep?.(n);
    if (!leaf && own) {
      const name = syntax.temp(temps.length, n);
      temps.push([name, text]);
      printed.set(n.id, [name, ATOM]);
    } else printed.set(n.id, [text, prec]);
  }
  return { temps, results: roots.map((r) => wrap(r, 0)) };
}
