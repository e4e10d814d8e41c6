/**
 * The row-streaming QR (identification/streaming-qr.ts) against Householder QR of the whole
 * matrix (linear-algebra.ts): the same R up to the signs of its rows, the same least-squares
 * solution, the residual |b − A x|², weights, rows in any number of blocks, and a rank
 * deficiency seen on R's diagonal as the whole matrix's QR sees it.
 */
import { describe, expect, it } from 'vitest';
import { backSubstitute, householderQR, matrix } from '../../src/identification/linear-algebra';
import { StreamingQr } from '../../src/identification/streaming-qr';
import { relativeError } from '../helpers/compare';
import { rng } from '../helpers/random';

function tall(seed: number, rows: number, cols: number) {
  const r = rng(seed);
  const A = matrix(rows, cols);
  // columns of very different scales, as a regressor's are
  for (let i = 0; i < rows; i++)
    for (let j = 0; j < cols; j++) A.data[i * cols + j] = (2 * r() - 1) * 10 ** ((j % 5) - 2);
  const b = Float64Array.from({ length: rows }, () => 2 * r() - 1);
  return { A, b };
}

describe('streaming QR', () => {
  it.each([
    [1, 1, 1],
    [2, 5, 3],
    [3, 64, 7],
    [4, 65, 7],
    [5, 1000, 23],
    [6, 3001, 40],
  ])('seed %i: %i rows × %i columns as Householder QR of the whole', (seed, rows, cols) => {
    const { A, b } = tall(seed, rows, cols);
    const s = new StreamingQr(cols);
    for (let i = 0; i < rows; i++) s.add(A.data, i * cols, b[i]!);
    const got = s.result();
    const whole = householderQR({ rows, cols, data: A.data.slice() }, false, b.slice());
    // R up to row signs
    for (let k = 0; k < Math.min(rows, cols); k++) {
      const sign = Math.sign(got.R[k * cols + k]!) * Math.sign(whole.R[k * cols + k]!);
      const a = Array.from(got.R.subarray(k * cols, (k + 1) * cols));
      const w = Array.from(whole.R.subarray(k * cols, (k + 1) * cols), (x) => sign * x);
      expect(relativeError(a, w)).toBeLessThan(1e-12);
    }
    if (rows < cols) return;
    const x = backSubstitute(got.R, cols, got.z);
    const xw = backSubstitute(whole.R, cols, whole.qtb!);
    expect(relativeError(Array.from(x), Array.from(xw))).toBeLessThan(1e-10);
    let rss = 0;
    for (let i = 0; i < rows; i++) {
      let p = 0;
      for (let j = 0; j < cols; j++) p += A.data[i * cols + j]! * x[j]!;
      rss += (b[i]! - p) ** 2;
    }
    expect(Math.abs(got.residual - rss)).toBeLessThan(1e-10 * Math.max(1, rss));
  });

  it('weights scale a row and its right-hand side', () => {
    const { A, b } = tall(7, 300, 6);
    const w = (i: number) => 1 + (i % 3);
    const s = new StreamingQr(6);
    const scaled = new StreamingQr(6);
    const row = new Float64Array(6);
    for (let i = 0; i < 300; i++) {
      s.add(A.data, i * 6, b[i]!, w(i));
      for (let j = 0; j < 6; j++) row[j] = w(i) * A.data[i * 6 + j]!;
      scaled.add(row, 0, w(i) * b[i]!);
    }
    const [x, y] = [s.result(), scaled.result()];
    expect(Array.from(x.R)).toEqual(Array.from(y.R));
    expect(x.residual).toBe(y.residual);
  });

  it('a column that depends on the others leaves a zero on R’s diagonal', () => {
    const { A, b } = tall(8, 500, 5);
    // column 3 = column 0 − 2·column 1
    for (let i = 0; i < 500; i++) A.data[i * 5 + 3] = A.data[i * 5]! - 2 * A.data[i * 5 + 1]!;
    const s = new StreamingQr(5);
    for (let i = 0; i < 500; i++) s.add(A.data, i * 5, b[i]!);
    const { R } = s.result();
    const largest = Math.max(...[0, 1, 2, 3, 4].map((k) => Math.abs(R[k * 5 + k]!)));
    expect(Math.abs(R[3 * 5 + 3]!)).toBeLessThan(1e-13 * largest);
    expect(Math.abs(R[4 * 5 + 4]!)).toBeGreaterThan(1e-3 * largest);
  });
});
