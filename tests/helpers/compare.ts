/**
 * max|x − ref| / max(max|ref|, max|x|, floor), the measure of tests/fixtures/vectors/README.md.
 * `floor` is the scale below which a quantity counts as zero (for C q̇ of a single joint,
 * identically 0, whose Newton-Euler value is round-off of the size of the torques).
 */
export function relativeError(
  x: number[] | number[][],
  ref: number[] | number[][],
  floor = 0,
): number {
  const a = (x as (number | number[])[]).flat() as number[];
  const b = (ref as (number | number[])[]).flat() as number[];
  if (a.length !== b.length) return Infinity;
  let diff = 0;
  let scale = 0;
  for (let i = 0; i < a.length; i++) {
    if (!Number.isFinite(a[i]!)) return Infinity;
    diff = Math.max(diff, Math.abs(a[i]! - b[i]!));
    scale = Math.max(scale, Math.abs(a[i]!), Math.abs(b[i]!));
  }
  scale = Math.max(scale, floor);
  return scale === 0 ? diff : diff / scale;
}
