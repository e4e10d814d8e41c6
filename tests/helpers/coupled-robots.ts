/**
 * Coupled robots for the tests (issue 33): random robots with `mimic` joints or a `coupling`
 * matrix, and each one's G and q0 written out here, independently of src/model/coupling.ts,
 * with the explicit projection τ_y = Gᵀ τ(G y + q0, G ẏ, G ÿ), M_y = Gᵀ M G.
 */
import { parseRobotOrThrow } from '../../src/robot/parse';
import type { RobotModel } from '../../src/robot/types';
import { decimal } from './random';
import { randomRobot, type RandomRobotOptions } from './random-robot';

export interface CoupledCase {
  /** the coupled robot */
  readonly robot: RobotModel;
  /** the same tree with every joint its own */
  readonly tree: RobotModel;
  /** n × m */
  readonly G: number[][];
  readonly q0: number[];
}

/**
 * A random robot whose joints `mimics` (0-based) each follow a random independent joint
 * (multiplier in ±[0.3, 1.5], offset in ±0.5): one level, so that G has one entry per row.
 */
export function randomMimicRobot(
  r: () => number,
  opts: RandomRobotOptions,
  mimics: readonly number[],
): CoupledCase {
  const doc = randomRobot(r, opts) as { links: Record<string, unknown>[] };
  const n = doc.links.length;
  const independent = Array.from({ length: n }, (_, i) => i).filter((i) => !mimics.includes(i));
  const G = Array.from({ length: n }, () => new Array<number>(independent.length).fill(0));
  const q0 = new Array<number>(n).fill(0);
  independent.forEach((i, c) => (G[i]![c] = 1));
  const links = doc.links.map((l, i) => {
    if (!mimics.includes(i)) return l;
    const c = Math.floor(r() * independent.length);
    const k = (r() < 0.5 ? -1 : 1) * decimal(r, 0.3, 1.5, 2);
    const o = decimal(r, -0.5, 0.5, 2);
    G[i]![c] = k;
    q0[i] = o;
    return { ...l, mimic: { joint: independent[c]! + 1, multiplier: k, offset: o } };
  });
  return {
    robot: parseRobotOrThrow({ ...doc, links }),
    tree: parseRobotOrThrow(doc),
    G,
    q0,
  };
}

/** A random robot coupled by a `coupling` matrix G (n × m) and offset q0. */
export function randomMatrixRobot(
  r: () => number,
  opts: RandomRobotOptions,
  G: number[][],
  q0: number[],
): CoupledCase {
  const doc = randomRobot(r, opts);
  return {
    robot: parseRobotOrThrow({ ...doc, coupling: { matrix: G, offset: q0 } }),
    tree: parseRobotOrThrow(doc),
    G,
    q0,
  };
}

/** G y (+ q0). */
export function lift(c: Pick<CoupledCase, 'G' | 'q0'>, y: readonly number[], offset: boolean) {
  return c.G.map((row, i) => row.reduce((s, g, j) => s + g * y[j]!, offset ? c.q0[i]! : 0));
}

/** Gᵀ x. */
export function pushDown(c: Pick<CoupledCase, 'G'>, x: readonly number[]): number[] {
  const m = c.G[0]!.length;
  return Array.from({ length: m }, (_, j) => c.G.reduce((s, row, i) => s + row[j]! * x[i]!, 0));
}

/** Gᵀ A G of a tree matrix A (n × n, rows), as m × m rows. */
export function pushDownMatrix(c: Pick<CoupledCase, 'G'>, A: readonly (readonly number[])[]) {
  const m = c.G[0]!.length;
  const AG = A.map((row) =>
    Array.from({ length: m }, (_, j) => row.reduce((s, a, k) => s + a * c.G[k]![j]!, 0)),
  );
  return Array.from({ length: m }, (_, i) =>
    Array.from({ length: m }, (_, j) => c.G.reduce((s, row, k) => s + row[i]! * AG[k]![j]!, 0)),
  );
}
