/**
 * The scalars the multibody algorithms compute with (issue 21): one interface, so that each
 * algorithm is written once and run on doubles (the numeric check, simulation,
 * identification), on expression-DAG nodes (code generation: codegen/dag.ts's `Dag` is a
 * `TrigField<Node>` as it stands) or on canonical polynomials (cas/poly-field.ts).
 *
 * A field in the algebraic sense where division exists: `div` may refuse what its scalars
 * cannot divide (a polynomial by a non-constant). The algorithms only combine the
 * operations below; any folding of zeros and ones, sharing of subexpressions or exact
 * cancellation is the instance's.
 */
export interface Field<T> {
  readonly zero: T;
  readonly one: T;
  /** a double as a scalar */
  constant(x: number): T;
  add(a: T, b: T): T;
  sub(a: T, b: T): T;
  mul(a: T, b: T): T;
  neg(a: T): T;
  div(a: T, b: T): T;
  /**
   * The double a scalar is known to be, if the instance knows it (a DAG's constants, every
   * double; a symbol is known to be no number): for the exact folding of quarter turns.
   */
  known?(a: T): number | undefined;
}

/** A field whose scalars have sines and cosines (doubles, DAG nodes; not polynomials). */
export interface TrigField<T> extends Field<T> {
  sin(a: T): T;
  cos(a: T): T;
}

/** IEEE doubles. */
export const numberField: TrigField<number> = {
  zero: 0,
  one: 1,
  constant: (x) => x,
  add: (a, b) => a + b,
  sub: (a, b) => a - b,
  mul: (a, b) => a * b,
  neg: (a) => -a,
  div: (a, b) => a / b,
  known: (a) => a,
  sin: Math.sin,
  cos: Math.cos,
};
