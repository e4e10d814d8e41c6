/** max|x − ref| / max(max|ref|, max|x|), the measure of shared/vectors/README.md. */
export function relativeError(x: number[] | number[][], ref: number[] | number[][]): number {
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
  return scale === 0 ? diff : diff / scale;
}
