/**
 * Direct numeric evaluation of a parameter's ExprNode (independent of the polynomial
 * core, so the numeric Newton-Euler check does not share code with the derivation).
 */
import type { ExprNode } from './expr';

export class MissingValueError extends Error {
  override readonly name = 'MissingValueError';
  constructor(readonly symbol: string) {
    super(`no number for symbol "${symbol}" (add it to values)`);
  }
}

export function evaluateExpr(e: ExprNode, values: Readonly<Record<string, number>>): number {
  switch (e.k) {
    case 'num':
      return Number(e.text);
    case 'sym': {
      if (e.name === 'pi') return Math.PI;
      if (e.name === 'deg') return Math.PI / 180;
      if (!Object.prototype.hasOwnProperty.call(values, e.name))
        throw new MissingValueError(e.name);
      return values[e.name]!;
    }
    case 'neg':
      return -evaluateExpr(e.a, values);
    case 'add':
      return evaluateExpr(e.a, values) + evaluateExpr(e.b, values);
    case 'sub':
      return evaluateExpr(e.a, values) - evaluateExpr(e.b, values);
    case 'mul':
      return evaluateExpr(e.a, values) * evaluateExpr(e.b, values);
    case 'div':
      return evaluateExpr(e.a, values) / evaluateExpr(e.b, values);
    case 'pow':
      return evaluateExpr(e.a, values) ** evaluateExpr(e.b, values);
    case 'call': {
      const x = evaluateExpr(e.a, values);
      return e.fn === 'sqrt' ? Math.sqrt(x) : e.fn === 'sin' ? Math.sin(x) : Math.cos(x);
    }
  }
}
