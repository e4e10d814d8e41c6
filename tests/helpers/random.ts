/** A small seeded PRNG (mulberry32), so random tests are reproducible. */
import { mulberry32 } from '../../src/numeric/seeded-random';

export { mulberry32 as rng };

export function uniform(r: () => number, lo: number, hi: number): number {
  return lo + (hi - lo) * r();
}

/** A number with few decimals, as a user would type it. */
export function decimal(r: () => number, lo: number, hi: number, digits = 3): number {
  return Number(uniform(r, lo, hi).toFixed(digits));
}

/** `count` seeded joint states: q in ±3 (rad or m), q̇ and q̈ in ±1. */
export function seededStates(
  n: number,
  count: number,
  seed: number,
): { q: number[]; qd: number[]; qdd: number[] }[] {
  const r = mulberry32(seed);
  const u = () => 2 * r() - 1;
  return Array.from({ length: count }, () => ({
    q: Array.from({ length: n }, () => 3 * u()),
    qd: Array.from({ length: n }, u),
    qdd: Array.from({ length: n }, u),
  }));
}
