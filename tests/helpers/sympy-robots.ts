/**
 * The robots of the code-generation issue's SymPy measurements (SymPy 1.14: its plain
 * recursive Newton-Euler, sympy.cse, SymPy's C printer, counted by the same rule): τ with
 * every parameter a symbol, full inertia tensors, a symbolic gravity vector and actuator
 * inertias. The PUMA 560 and the 6-joint Stanford arm are the examples with gravity
 * [gx, gy, gz]; the 7-joint arm is the Panda-like example in standard DH.
 */
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';

// import.meta.url, not __dirname: the benchmark loads this as an ES module
const EXAMPLES = fileURLToPath(new URL('../../examples/', import.meta.url));

export interface SympyCase {
  readonly label: string;
  readonly doc: Record<string, unknown>;
  /** SymPy's multiplications and additions for τ */
  readonly sympy: readonly [mul: number, add: number];
}

function withGravityVector(doc: Record<string, unknown>): Record<string, unknown> {
  const values: Record<string, number> = {
    ...(doc.values as Record<string, number>),
    gx: 0,
    gy: 0,
    gz: -9.81,
  };
  delete values.g;
  return { ...doc, gravity: ['gx', 'gy', 'gz'], values };
}

const example = (f: string) =>
  JSON.parse(readFileSync(join(EXAMPLES, f), 'utf8')) as Record<string, unknown>;

/** The Panda-like arm's standard DH table, its inertial symbols kept. */
function panda7Standard(): Record<string, unknown> {
  const doc = example('panda7-symbolic.json');
  const rows: [string, string, string][] = [
    ['d1', '0', '-pi/2'],
    ['0', '0', 'pi/2'],
    ['d3', 'a3', 'pi/2'],
    ['0', 'a4', '-pi/2'],
    ['d5', '0', 'pi/2'],
    ['0', 'a6', 'pi/2'],
    ['d7', '0', '0'],
  ];
  const links = (doc.links as Record<string, unknown>[]).map((l, i) => ({
    ...l,
    theta: '0',
    d: rows[i]![0],
    a: rows[i]![1],
    alpha: rows[i]![2],
  }));
  const values: Record<string, number> = { ...(doc.values as Record<string, number>) };
  Object.assign(values, {
    d1: 0.333,
    d3: 0.316,
    a3: 0.0825,
    a4: -0.0825,
    d5: 0.384,
    a6: 0.088,
    d7: 0.107,
  });
  return withGravityVector({
    ...doc,
    name: '7-joint arm (Panda-like, standard DH), fully symbolic',
    convention: 'standard',
    links,
    values,
  });
}

export const SYMPY_CASES: readonly SympyCase[] = [
  {
    label: 'PUMA 560',
    doc: withGravityVector(example('puma560-symbolic.json')),
    sympy: [432, 344],
  },
  {
    label: 'Stanford arm, 6 joints',
    doc: withGravityVector(example('stanford6-symbolic.json')),
    sympy: [404, 321],
  },
  { label: '7 joints (Panda-like, standard DH)', doc: panda7Standard(), sympy: [524, 421] },
];
