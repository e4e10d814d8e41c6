/**
 * Display expressions: the pretty, non-canonical forms made at the end for people
 * (factored coefficients, terms grouped by q̈_k, q̇_j q̇_k and gravity), and their printers
 * to plain text and LaTeX. Canonical Polys are for computing; DExprs only for showing.
 */
import { Rational, type Coef } from './rational';
import { DEFAULT_STYLE, varLatex, varText, type NameStyle, type Printers } from './names';
import { Poly } from './poly';
import { compareVarsForDisplay, inDisplayOrder } from './order';

export type DExpr =
  | { readonly t: 'num'; readonly r: Coef }
  | { readonly t: 'var'; readonly index: number; readonly exp: number }
  /** c · Π factors, the factors positive (vars, sums, powers of sums). */
  | { readonly t: 'mul'; readonly c: Coef; readonly factors: readonly DExpr[] }
  | { readonly t: 'add'; readonly terms: readonly DExpr[] }
  | { readonly t: 'pow'; readonly base: DExpr; readonly exp: number };

export function num(r: Coef): DExpr {
  return { t: 'num', r };
}

export function mul(c: Coef, factors: DExpr[]): DExpr {
  const flat: DExpr[] = [];
  for (const f of factors) {
    if (f.t === 'mul') {
      c = c.mul(f.c);
      flat.push(...f.factors);
    } else if (f.t === 'num') c = c.mul(f.r);
    else flat.push(f);
  }
  if (c.isZero()) return num(Rational.ZERO);
  if (flat.length === 0) return num(c);
  if (flat.length === 1 && c.isOne()) return flat[0]!;
  return { t: 'mul', c, factors: flat };
}

export function add(terms: DExpr[]): DExpr {
  const flat: DExpr[] = [];
  for (const t of terms) {
    if (t.t === 'add') flat.push(...t.terms);
    else if (!(t.t === 'num' && t.r.isZero())) flat.push(t);
  }
  if (flat.length === 0) return num(Rational.ZERO);
  if (flat.length === 1) return flat[0]!;
  return { t: 'add', terms: flat };
}

/** The expanded display form of a Poly: its terms in display order. */
/**
 * −(a + b) as −a − b: a minus sign that factoring pulled out of a whole sum, and nothing
 * else, spread back over its terms (a Jacobian's −l1·S1 − l2·S12, as textbooks write it).
 */
export function spreadSign(e: DExpr): DExpr {
  if (e.t !== 'mul' || e.factors.length !== 1 || e.factors[0]!.t !== 'add') return e;
  if (!e.c.neg().isOne()) return e;
  return add(e.factors[0]!.terms.map((t) => mul(e.c, [t])));
}

export function expanded(p: Poly): DExpr {
  return add(inDisplayOrder(p.terms).map((x) => monomialExpr(x.c, x.m)));
}

type VarNode = Extract<DExpr, { t: 'var' }>;

/** One node per factor code (index << 4 | exponent): nodes are never changed. */
const varNodes: (VarNode | undefined)[] = [];

/**
 * c · m with m's variables in display order: what mul(c, [its variables]) makes, built
 * directly (one per printed term: no sort's or mul's temporary arrays).
 */
export function monomialExpr(c: Coef, m: string): DExpr {
  if (c.isZero()) return num(Rational.ZERO);
  if (m.length === 0) return num(c);
  const factors: VarNode[] = [];
  for (let k = 0; k < m.length; k++) {
    const x = m.charCodeAt(k);
    const node = (varNodes[x] ??= { t: 'var', index: x >> 4, exp: x & 15 });
    // insertion sort by display order: a monomial has a few factors
    let j = factors.length;
    factors.push(node);
    for (; j > 0 && compareVarsForDisplay(factors[j - 1]!.index, node.index) > 0; j--)
      factors[j] = factors[j - 1]!;
    factors[j] = node;
  }
  if (factors.length === 1 && c.isOne()) return factors[0]!;
  return { t: 'mul', c, factors };
}

function sign(d: DExpr): number {
  if (d.t === 'num') return d.r.sign();
  if (d.t === 'mul') return d.c.sign();
  return 1;
}

function negate(d: DExpr): DExpr {
  if (d.t === 'num') return num(d.r.neg());
  if (d.t === 'mul') return { ...d, c: d.c.neg() };
  return mul(Rational.MINUS_ONE, [d]);
}

/**
 * a + b - c: each term printed by `go` without its sign, the sign as the operator. A
 * negative product after the first prints as " - " and what its negation prints, kept by
 * the product's own node (`unsigned`): not its printed form sliced after the "-", which
 * would copy the whole string (a nested numeric entry is products within products, and
 * each level's slice copied everything inside it again).
 */
function signedSum(
  terms: readonly DExpr[],
  go: (e: DExpr) => string,
  unsigned: WeakMap<DExpr, string>,
): string {
  return terms
    .map((t, i) => {
      if (sign(t) >= 0) return i === 0 ? go(t) : ` + ${go(t)}`;
      if (t.t === 'mul') {
        if (i === 0) return go(t);
        let body = unsigned.get(t);
        if (body === undefined) unsigned.set(t, (body = go(negate(t))));
        return ` - ${body}`;
      }
      const body = go(negate(t));
      return i === 0 ? `-${body}` : ` - ${body}`;
    })
    .join('');
}

/**
 * Printed sums and products by node, per style: factored coefficients are shared DExpr
 * nodes (factor.ts finds each once), and recur in D, the Christoffel symbols, C and the
 * equations, so each is printed once. Variables are printed once per index and exponent.
 * A number, or a product of variables (one term: most nodes), is printed afresh: it costs
 * less than keeping it, and is printed once anyway unless inside a node already kept.
 * Weak maps: they go with the nodes and the style.
 */
interface StyleMemo {
  readonly nodes: WeakMap<DExpr, string>;
  /** a negative product's print without its sign (signedSum) */
  readonly unsigned: WeakMap<DExpr, string>;
  readonly vars: Map<number, string>;
}
type PrintMemo = WeakMap<NameStyle, StyleMemo>;
const textMemo: PrintMemo = new WeakMap();
const latexMemo: PrintMemo = new WeakMap();

function styleMemo(memo: PrintMemo, style: NameStyle): StyleMemo {
  let m = memo.get(style);
  if (!m) memo.set(style, (m = { nodes: new WeakMap(), unsigned: new WeakMap(), vars: new Map() }));
  return m;
}

function memoized(memo: PrintMemo, style: NameStyle, print: (e: DExpr) => string) {
  const { nodes, vars } = styleMemo(memo, style);
  return (e: DExpr): string => {
    let s: string | undefined;
    if (e.t === 'var') {
      const key = (e.index << 4) | e.exp;
      s = vars.get(key);
      if (s === undefined) vars.set(key, (s = print(e)));
    } else if (e.t === 'num' || (e.t === 'mul' && e.factors.every(isVar))) {
      s = print(e);
    } else {
      s = nodes.get(e);
      if (s === undefined) nodes.set(e, (s = print(e)));
    }
    return s;
  };
}

function isVar(e: DExpr): boolean {
  return e.t === 'var';
}

/** Plain text, parseable by nerdamer and by most CAS: `2*m2*a2*C2 - Ixx3*S2^2`. */
export function toText(d: DExpr, style: NameStyle = DEFAULT_STYLE): string {
  const printers = makePrinters(style);
  const go = memoized(textMemo, style, (e: DExpr): string => {
    switch (e.t) {
      case 'num':
        return numberText(e.r, style);
      case 'var': {
        const name = varText(e.index, style, printers);
        return e.exp === 1 ? name : `${name}^${e.exp}`;
      }
      case 'pow':
        return `(${go(e.base)})^${e.exp}`;
      case 'add':
        return signedSum(e.terms, go, styleMemo(textMemo, style).unsigned);
      case 'mul': {
        const parts = e.factors.map((f) => (f.t === 'add' ? `(${go(f)})` : go(f)));
        const a = e.c.abs();
        const k = numberText(a, style); // a measured 1.0000000000000002 prints as 1 too
        if (k !== '1') parts.unshift(k);
        return (e.c.sign() < 0 ? '-' : '') + parts.join('*');
      }
    }
  });
  return go(d);
}

function numberText(r: Coef, style: NameStyle): string {
  return style.fullPrecision && !(r instanceof Rational) ? r.toString() : r.toDisplayString();
}

/** LaTeX for KaTeX: `2 m_{2} a_{2} C_{2} - I_{xx3} S_{2}^{2}`. */
export function toLatex(d: DExpr, style: NameStyle = DEFAULT_STYLE): string {
  const printers = makePrinters(style);
  const go = memoized(latexMemo, style, (e: DExpr): string => {
    switch (e.t) {
      case 'num':
        return rationalLatex(e.r);
      case 'var': {
        const name = varLatex(e.index, style, printers);
        return e.exp === 1 ? name : `${name}^{${e.exp}}`;
      }
      case 'pow':
        return `${parenthesized(go(e.base), hasFraction(e.base, go))}^{${e.exp}}`;
      case 'add':
        return signedSum(e.terms, go, styleMemo(latexMemo, style).unsigned);
      case 'mul': {
        const parts = e.factors.map((f) =>
          f.t === 'add' ? parenthesized(go(f), hasFraction(f, go)) : go(f),
        );
        const a = e.c.abs();
        const k = rationalLatex(a);
        if (k !== '1') parts.unshift(k);
        return (e.c.sign() < 0 ? '-' : '') + parts.join(' ');
      }
    }
  });
  return go(d);
}

/**
 * Parentheses as \bigl( … \bigr), never \left( … \right): a \left…\right pair is one
 * unbreakable box (in KaTeX's inline mode as in TeX), so a long factored coefficient could
 * never be broken across lines; fixed-size delimiters leave every + and − inside breakable.
 * A size larger around fractions, which are tall in display style.
 */
function parenthesized(inner: string, fraction: boolean): string {
  return fraction ? `\\Bigl(${inner}\\Bigr)` : `\\bigl(${inner}\\bigr)`;
}

const fractionMemo = new WeakMap<DExpr, boolean>();

/**
 * Whether e's LaTeX (`go` prints it) holds a \frac: a fraction of small integers, or a
 * name printed with one (1/x, an offset angle q_1 + 1/3). Read from the nodes, not by
 * searching the printed string, which would copy it (V8 flattens a concatenated string
 * to search it) at every level of a nested entry. Styles differ in names, not fractions.
 */
function hasFraction(e: DExpr, go: (e: DExpr) => string): boolean {
  switch (e.t) {
    case 'num':
      return fractionNumber(e.r);
    case 'var':
      return go(e).includes('\\frac');
    case 'pow':
      return hasFraction(e.base, go);
    default: {
      let f = fractionMemo.get(e);
      if (f === undefined) {
        f =
          e.t === 'add'
            ? e.terms.some((t) => hasFraction(t, go))
            : fractionNumber(e.c) || e.factors.some((t) => hasFraction(t, go));
        fractionMemo.set(e, f);
      }
      return f;
    }
  }
}

/** Whether rationalLatex(r) is a \frac: an exact fraction it does not write as a decimal. */
function fractionNumber(r: Coef): boolean {
  if (!(r instanceof Rational) || r.isInteger()) return false;
  return !(r.d > 8n && r.toDecimalString() !== undefined);
}

function rationalLatex(r: Coef): string {
  if (!(r instanceof Rational)) {
    // a measured number: 1.5e-7 as 1.5 \cdot 10^{-7}
    const [m, e] = r.toDisplayString().split('e');
    return e === undefined ? m! : `${m} \\cdot 10^{${e}}`;
  }
  if (r.isInteger()) return r.toString();
  if (r.d > 8n) {
    const dec = r.toDecimalString();
    if (dec !== undefined) return dec;
  }
  const s = r.sign() < 0 ? '-' : '';
  const a = r.abs();
  return `${s}\\frac{${a.n}}{${a.d}}`;
}

function makePrinters(style: NameStyle): Printers {
  return {
    text: (p) => toText(expanded(p), style),
    latex: (p) => toLatex(expanded(p), style),
  };
}
