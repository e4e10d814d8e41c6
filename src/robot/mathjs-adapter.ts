/**
 * The one place mathjs is imported. It parses a user's expression text into a mathjs
 * tree (parsing never evaluates anything) and walks that tree against a whitelist into
 * our own ExprNode. Nothing of mathjs escapes this module.
 */
import { create, parseDependencies, type MathNode } from 'mathjs';
import {
  ALLOWED_FUNCTIONS,
  RESERVED_NAME,
  SYMBOL_NAME,
  type AllowedFunction,
  type ExprNode,
} from './expr';

const math = create({ parseDependencies });

/** The longest expression text accepted (a guard against hostile documents). */
export const MAX_EXPRESSION_LENGTH = 2000;
const MAX_DEPTH = 100;

export class ExpressionError extends Error {
  override readonly name = 'ExpressionError';
}

export interface ParseOptions {
  /** default MAX_EXPRESSION_LENGTH */
  readonly maxLength?: number;
  /** how deeply operations may nest (a sum of k terms nests k deep); default 100 */
  readonly maxDepth?: number;
  /** q1, qd1, qdd1 allowed (a student's answer, dynamics/check-answer.ts); a robot's parameters may not use them */
  readonly jointVariables?: boolean;
}

/** Parses `text` into an ExprNode or throws an ExpressionError with a message for the user. */
export function parseExpression(text: string, options: ParseOptions = {}): ExprNode {
  const maxLength = options.maxLength ?? MAX_EXPRESSION_LENGTH;
  if (text.trim() === '') throw new ExpressionError('empty expression');
  if (text.length > maxLength) {
    throw new ExpressionError(`expression is longer than ${maxLength} characters`);
  }
  return (
    simpleExpression(text) ??
    mathjsExpression(text, options.jointVariables ?? false, options.maxDepth ?? MAX_DEPTH)
  );
}

/** parseExpression through mathjs alone (exported for the test of the direct path). */
export function mathjsExpression(
  text: string,
  jointVariables = false,
  maxDepth = MAX_DEPTH,
): ExprNode {
  let node: MathNode;
  try {
    node = math.parse(text);
  } catch (e) {
    throw new ExpressionError(`cannot parse "${text}": ${(e as Error).message}`);
  }
  return convert(node, 0, { jointVariables, maxDepth });
}

/** A decimal literal as mathjs reads one (its value is then printed by String). */
const NUMBER_LITERAL = /^(\d+\.?\d*|\.\d+)([eE][+-]?\d+)?$/;
/** Names mathjs reads as constants or operators, not symbols: left to mathjs. */
const MATHJS_WORDS = new Set([
  'true',
  'false',
  'null',
  'undefined',
  'NaN',
  'Infinity',
  'to',
  'in',
  'mod',
  'and',
  'or',
  'xor',
  'not',
]);

function simpleAtom(text: string): ExprNode | undefined {
  if (NUMBER_LITERAL.test(text)) {
    const value = Number(text);
    return Number.isFinite(value) ? { k: 'num', text: String(value) } : undefined;
  }
  if (SYMBOL_NAME.test(text) && !RESERVED_NAME.test(text) && !MATHJS_WORDS.has(text))
    return { k: 'sym', name: text };
  return undefined;
}

/**
 * The shapes nearly every robot file is made of — `0.4318`, `a2`, `-pi/2`, `2*pi`,
 * `m3*g` — read directly, to the very tree mathjs would give (the unary minus binds to
 * the first atom, as in mathjs): creating mathjs's parser costs ~50 ms of a command's
 * start. Anything else (undefined here) goes to mathjs. Tested against mathjs.
 */
export function simpleExpression(raw: string): ExprNode | undefined {
  const text = raw.trim();
  const neg = text.startsWith('-');
  const body = neg ? text.slice(1).trimStart() : text;
  const op = body.search(/[*/]/);
  const first = simpleAtom((op < 0 ? body : body.slice(0, op)).trim());
  if (!first) return undefined;
  const a: ExprNode = neg ? { k: 'neg', a: first } : first;
  if (op < 0) return a;
  const b = simpleAtom(body.slice(op + 1).trim());
  return b ? { k: body[op] === '*' ? 'mul' : 'div', a, b } : undefined;
}

const BINARY: Record<string, 'add' | 'sub' | 'mul' | 'div' | 'pow'> = {
  add: 'add',
  subtract: 'sub',
  multiply: 'mul',
  divide: 'div',
  pow: 'pow',
};

function convert(
  node: MathNode,
  depth: number,
  o: { jointVariables: boolean; maxDepth: number },
): ExprNode {
  if (depth > o.maxDepth) throw new ExpressionError('expression is nested too deeply');
  const n = node as MathNode & Record<string, unknown>;
  switch (node.type) {
    case 'ConstantNode': {
      const value = n.value;
      if (typeof value !== 'number')
        throw new ExpressionError(`unexpected constant ${JSON.stringify(value)}`);
      if (!Number.isFinite(value)) throw new ExpressionError('number out of range');
      return { k: 'num', text: String(value) };
    }
    case 'SymbolNode': {
      const name = n.name as string;
      if (!SYMBOL_NAME.test(name)) throw new ExpressionError(`invalid symbol "${name}"`);
      if (!o.jointVariables && RESERVED_NAME.test(name)) {
        throw new ExpressionError(`"${name}" is reserved for the joint variables`);
      }
      return { k: 'sym', name };
    }
    case 'ParenthesisNode':
      return convert(n.content as MathNode, depth + 1, o);
    case 'OperatorNode': {
      const fn = n.fn as string;
      const args = n.args as MathNode[];
      if (fn === 'unaryMinus' && args.length === 1)
        return { k: 'neg', a: convert(args[0]!, depth + 1, o) };
      if (fn === 'unaryPlus' && args.length === 1) return convert(args[0]!, depth + 1, o);
      const k = BINARY[fn];
      if (k && args.length === 2) {
        return {
          k,
          a: convert(args[0]!, depth + 1, o),
          b: convert(args[1]!, depth + 1, o),
        };
      }
      throw new ExpressionError(`operator "${n.op as string}" is not allowed`);
    }
    case 'FunctionNode': {
      const fnNode = n.fn as MathNode & { name?: string };
      const name = fnNode.type === 'SymbolNode' ? (fnNode.name ?? '') : '';
      if (!(ALLOWED_FUNCTIONS as readonly string[]).includes(name)) {
        throw new ExpressionError(`unknown function "${name || '?'}"`);
      }
      const args = n.args as MathNode[];
      if (args.length !== 1) throw new ExpressionError(`${name} takes one argument`);
      return {
        k: 'call',
        fn: name as AllowedFunction,
        a: convert(args[0]!, depth + 1, o),
      };
    }
    default:
      throw new ExpressionError(`${describe(node.type)} is not allowed in an expression`);
  }
}

function describe(type: string): string {
  const names: Record<string, string> = {
    AssignmentNode: 'an assignment',
    FunctionAssignmentNode: 'a function definition',
    AccessorNode: 'a property access',
    IndexNode: 'an index',
    ArrayNode: 'a matrix',
    ObjectNode: 'an object',
    ConditionalNode: 'a conditional',
    RangeNode: 'a range',
    BlockNode: 'a block',
    RelationalNode: 'a comparison',
  };
  return names[type] ?? `"${type}"`;
}
