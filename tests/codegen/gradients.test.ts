/**
 * Reverse accumulation over a DAG (src/codegen/derivative.ts, gradients) against forward
 * differentiation (derivatives) and central differences, on random expressions that use every
 * operation, division and square roots included (τ's DAG has neither, so the derivative suites
 * of the generated code do not reach those rules).
 */
import { describe, expect, it } from 'vitest';
import { Dag, rebuild, type Node } from '../../src/codegen/dag';
import { derivatives, gradients } from '../../src/codegen/derivative';

/** The roots' values with the inputs q[i] = x[i]: built again over constants, which fold. */
function evaluate(roots: readonly Node[], x: readonly number[]): number[] {
  const into = new Dag();
  return rebuild(into, roots, (n) => into.constant(x[n.index]!)).map((r) => {
    if (r.op !== 'const') throw new Error(`${r.op} did not fold`);
    return r.value;
  });
}

/** Random expressions over q[0..m): sums, products, quotients, sines, roots and signs. */
function randomRoots(dag: Dag, m: number, seed: number): { roots: Node[]; inputs: Node[] } {
  let s = seed;
  const r = () => (s = (s * 1103515245 + 12345) % 2 ** 31) / 2 ** 31;
  const inputs = Array.from({ length: m }, (_, i) => dag.input('q', i));
  const pool: Node[] = [...inputs, dag.constant(0.7), dag.constant(-1.3)];
  const pick = () => pool[Math.floor(r() * pool.length)]!;
  for (let k = 0; k < 60; k++) {
    const a = pick();
    const b = pick();
    const safe = dag.add(dag.constant(2), dag.mul(b, b)); // never 0
    const made = [
      dag.add(a, b),
      dag.sub(a, b),
      dag.mul(a, b),
      dag.div(a, safe),
      dag.neg(a),
      dag.sin(a),
      dag.cos(a),
      dag.mul(a, dag.sqrt(safe)),
      dag.mul(dag.sign(a), b),
    ][Math.floor(r() * 9)]!;
    pool.push(made);
  }
  return { roots: pool.slice(-5), inputs };
}

describe('gradients (reverse accumulation)', () => {
  it('equal forward differentiation and central differences on random expressions', () => {
    for (let seed = 1; seed <= 30; seed++) {
      const dag = new Dag();
      const m = 4;
      const { roots, inputs } = randomRoots(dag, m, seed);
      const rows = gradients(dag, roots, inputs);
      const columns = derivatives(dag, roots, inputs);
      const x = Array.from({ length: m }, (_, i) => 0.3 + 0.41 * i - 0.05 * seed);
      const reverse = rows.map((row) => evaluate(row, x));
      const forward = columns.map((col) => evaluate(col, x));
      const h = 1e-6;
      for (let j = 0; j < m; j++) {
        const up = evaluate(
          roots,
          x.map((v, i) => (i === j ? v + h : v)),
        );
        const down = evaluate(
          roots,
          x.map((v, i) => (i === j ? v - h : v)),
        );
        roots.forEach((_, i) => {
          const g = reverse[i]![j]!;
          expect(g, `seed ${seed}: d root ${i} / d q${j}`).toBeCloseTo(forward[j]![i]!, 12);
          // (a sign's jump between x − h and x + h would differ; none falls so close here)
          expect(g).toBeCloseTo((up[i]! - down[i]!) / (2 * h), 5);
        });
      }
    }
  });

  it('give 0 along an input a root does not depend on, and along a node that is not an input', () => {
    const dag = new Dag();
    const [a, b] = [dag.input('q', 0), dag.input('q', 1)];
    const p = dag.input('p', 0);
    const f = dag.mul(dag.sin(a), p);
    const [row] = gradients(dag, [f], [a, b, p]);
    expect(row![1]).toBe(dag.zero);
    // built in the same DAG, shared with what the same expression elsewhere is
    expect(row![0]).toBe(dag.mul(dag.cos(a), p));
    expect(row![2]).toBe(dag.sin(a));
    // along a node that is not an input: 0 (gradients are along inputs)
    expect(gradients(dag, [f], [dag.sin(a)])[0]![0]).toBe(dag.zero);
  });
});
