/**
 * Reproducible random numbers for what must not change from run to run (random states of the
 * identification's rank checks, exciting trajectories) and for the tests.
 */

/** Mulberry32 (Tommy Ettinger): a small, fast 32-bit generator; values in [0, 1). */
export function mulberry32(seed: number): () => number {
  let a = seed >>> 0;
  return () => {
    a = (a + 0x6d2b79f5) >>> 0;
    let t = a;
    t = Math.imul(t ^ (t >>> 15), t | 1);
    t ^= t + Math.imul(t ^ (t >>> 7), t | 61);
    return ((t ^ (t >>> 14)) >>> 0) / 4294967296;
  };
}
