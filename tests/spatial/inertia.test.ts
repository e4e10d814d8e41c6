/**
 * The spatial core (src/spatial): the parallel-axis move and the 10 standard parameters,
 * over doubles, checked against the theorem written out independently (the body's COM and
 * tensor carried to the new frame, then the parallel-axis shift from the COM).
 */
import { describe, expect, it } from 'vitest';
import { numberField } from '../../src/spatial/field';
import {
  addBodies,
  bodyAtOrigin,
  bodyOfParameters,
  inertiaAboutCom,
  moveBody,
  standardParameters,
} from '../../src/spatial/inertia';
import type { Mat3, Vec3 } from '../../src/spatial/vec3';
import { rng } from '../helpers/random';

type M = number[][];
const matMul = (A: M, B: M): M =>
  A.map((r) => [0, 1, 2].map((c) => r.reduce((s, x, k) => s + x * B[k]![c]!, 0)));
const T = (A: M): M => [0, 1, 2].map((r) => [0, 1, 2].map((c) => A[c]![r]!));

function rotation(r: () => number): Mat3<number> {
  // Rodrigues: a random axis and angle
  const k = [r() - 0.5, r() - 0.5, r() - 0.5];
  const n = Math.hypot(...k);
  const [x, y, z] = k.map((v) => v / n) as [number, number, number];
  const t = 6 * r();
  const [c, s] = [Math.cos(t), Math.sin(t)];
  return [
    [c + x * x * (1 - c), x * y * (1 - c) - z * s, x * z * (1 - c) + y * s],
    [y * x * (1 - c) + z * s, c + y * y * (1 - c), y * z * (1 - c) - x * s],
    [z * x * (1 - c) - y * s, z * y * (1 - c) + x * s, c + z * z * (1 - c)],
  ];
}

function randomBody(r: () => number): { m: number; c: Vec3<number>; Ic: Mat3<number> } {
  const R = rotation(r) as unknown as M;
  const D: M = [
    [0.1 + r(), 0, 0],
    [0, 0.1 + r(), 0],
    [0, 0, 0.1 + r()],
  ];
  return {
    m: 0.5 + 3 * r(),
    c: [r() - 0.5, r() - 0.5, r() - 0.5],
    Ic: matMul(matMul(R, D), T(R)) as unknown as Mat3<number>,
  };
}

/** About the origin, written out: I_C + m (|c|² 1 − c cᵀ). */
function steiner(m: number, c: readonly number[], Ic: Mat3<number>): M {
  const c2 = c[0]! ** 2 + c[1]! ** 2 + c[2]! ** 2;
  return [0, 1, 2].map((a) =>
    [0, 1, 2].map((b) => Ic[a]![b]! + m * ((a === b ? c2 : 0) - c[a]! * c[b]!)),
  );
}

const close = (a: readonly (readonly number[])[], b: readonly (readonly number[])[]) =>
  a.forEach((row, i) => row.forEach((x, j) => expect(Math.abs(x - b[i]![j]!)).toBeLessThan(1e-12)));

describe('the rigid body inertia over a field', () => {
  it('about the origin and back: the parallel-axis theorem both ways', () => {
    const r = rng(1);
    for (let t = 0; t < 20; t++) {
      const { m, c, Ic } = randomBody(r);
      const b = bodyAtOrigin(numberField, m, c, Ic);
      close(b.J, steiner(m, c, Ic));
      expect(b.MS.map((x, k) => x - m * c[k]!).every((x) => Math.abs(x) < 1e-15)).toBe(true);
      close(inertiaAboutCom(numberField, b.MS, c, b.J), Ic);
    }
  });

  it('a body moved by (R, p): its COM at R c + p, its tensor R I_C Rᵀ, about the new origin', () => {
    const r = rng(2);
    for (let t = 0; t < 20; t++) {
      const { m, c, Ic } = randomBody(r);
      const R = rotation(r);
      const p: Vec3<number> = [r() - 0.5, r() - 0.5, r() - 0.5];
      const moved = moveBody(numberField, bodyAtOrigin(numberField, m, c, Ic), R, p);
      const c2 = [0, 1, 2].map((k) => R[k]!.reduce((s, x, j) => s + x * c[j]!, 0) + p[k]!);
      const Ic2 = matMul(matMul(R as unknown as M, Ic as unknown as M), T(R as unknown as M));
      expect(moved.M).toBe(m);
      moved.MS.forEach((x, k) => expect(Math.abs(x - m * c2[k]!)).toBeLessThan(1e-12));
      close(moved.J, steiner(m, c2, Ic2 as unknown as Mat3<number>));
    }
  });

  it('bodies about one origin add, and the 10 standard parameters map both ways', () => {
    const r = rng(3);
    const a = randomBody(r);
    const b = randomBody(r);
    const A = bodyAtOrigin(numberField, a.m, a.c, a.Ic);
    const B = bodyAtOrigin(numberField, b.m, b.c, b.Ic);
    const sum = addBodies(numberField, A, B);
    expect(sum.M).toBeCloseTo(a.m + b.m, 14);
    close(
      sum.J,
      steiner(a.m, a.c, a.Ic).map((row, i) =>
        row.map((x, j) => x + steiner(b.m, b.c, b.Ic)[i]![j]!),
      ),
    );
    const p = standardParameters(A);
    expect(p).toEqual([
      A.J[0][0],
      A.J[0][1],
      A.J[0][2],
      A.J[1][1],
      A.J[1][2],
      A.J[2][2],
      ...A.MS,
      A.M,
    ]);
    expect(bodyOfParameters(p)).toEqual(A);
  });
});
