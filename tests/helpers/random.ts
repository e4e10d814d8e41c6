/** A small seeded PRNG (mulberry32), so random tests are reproducible. */
export { mulberry32 as rng } from '../../src/numeric/seeded-random';

export function uniform(r: () => number, lo: number, hi: number): number {
  return lo + (hi - lo) * r();
}

/** A number with few decimals, as a user would type it. */
export function decimal(r: () => number, lo: number, hi: number, digits = 3): number {
  return Number(uniform(r, lo, hi).toFixed(digits));
}
