/**
 * The sanitized expression tree of one robot parameter. It is produced only by the mathjs
 * adapter after a whitelist walk, so it can hold nothing but numbers, symbols, the five
 * operators and the three allowed functions; it is plain data and crosses JSON unchanged.
 */
export type ExprNode =
  | { readonly k: 'num'; readonly text: string }
  | { readonly k: 'sym'; readonly name: string }
  | { readonly k: 'neg'; readonly a: ExprNode }
  | {
      readonly k: 'add' | 'sub' | 'mul' | 'div' | 'pow';
      readonly a: ExprNode;
      readonly b: ExprNode;
    }
  | { readonly k: 'call'; readonly fn: AllowedFunction; readonly a: ExprNode };

export const ALLOWED_FUNCTIONS = ['sqrt', 'sin', 'cos'] as const;
export type AllowedFunction = (typeof ALLOWED_FUNCTIONS)[number];

/** Names with a fixed meaning: `pi` = π and `deg` = π/180. */
export const CONSTANT_NAMES = new Set(['pi', 'deg']);

/** q1…, qd1…, qdd1… and t belong to the joint variables. */
export const RESERVED_NAME = /^(q|qd|qdd)\d+$|^t$/;

/** A symbol is a letter followed by letters, digits or `_`. */
export const SYMBOL_NAME = /^[A-Za-z][A-Za-z0-9_]*$/;

/** The free parameter symbols of an expression (not `pi`, not `deg`). */
export function freeSymbols(e: ExprNode, out: Set<string> = new Set()): Set<string> {
  switch (e.k) {
    case 'num':
      break;
    case 'sym':
      if (!CONSTANT_NAMES.has(e.name)) out.add(e.name);
      break;
    case 'neg':
    case 'call':
      freeSymbols(e.a, out);
      break;
    default:
      freeSymbols(e.a, out);
      freeSymbols(e.b, out);
  }
  return out;
}
