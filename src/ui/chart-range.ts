/**
 * The arithmetic of the page's charts, apart from the plotting library so that it is
 * tested in node: the value axis' range, the live window, one colour per joint, and the
 * units of q and τ by joint type.
 */
import type { JointType } from '../robot/types';

/** One colour per joint, the same in every chart (q, τ, the designed trajectory). */
export const JOINT_COLORS = [
  '#1f5fbf',
  '#c0392b',
  '#2e8b57',
  '#8e44ad',
  '#d68910',
  '#16a085',
  '#7f8c8d',
  '#b03a75',
] as const;

export const jointColor = (i: number): string => JOINT_COLORS[i % JOINT_COLORS.length]!;

/**
 * The value axis for data in [lo, hi]: 5% padding each side, and a span of at least
 * `minRelative` of the values' size (and 1e-9), so that the round-off of a conserved energy
 * (relative drift ~1e-13) draws as the flat line it is, not as magnified noise.
 */
export function valueRange(lo: number, hi: number, minRelative = 1e-6): [number, number] {
  if (!Number.isFinite(lo) || !Number.isFinite(hi)) return [-1, 1];
  const span = Math.max(1e-9, minRelative * Math.max(Math.abs(lo), Math.abs(hi)));
  if (hi - lo < span) {
    const mid = (hi + lo) / 2;
    return [mid - span / 2, mid + span / 2];
  }
  const pad = 0.05 * (hi - lo);
  return [lo - pad, hi + pad];
}

/**
 * Tick labels with as many decimals as the tick step needs, so that neighbouring ticks
 * differ (an energy of 164.36253 J on a 1e-6 span: 164.3625, 164.3626, not 164.363 twice).
 */
export function tickLabels(ticks: readonly number[]): string[] {
  if (ticks.length === 0) return [];
  let step = Infinity;
  for (let k = 1; k < ticks.length; k++) step = Math.min(step, Math.abs(ticks[k]! - ticks[k - 1]!));
  const big = Math.max(...ticks.map(Math.abs));
  if (big >= 1e6 || (big > 0 && big < 1e-4))
    return ticks.map((x) => (x === 0 ? '0' : x.toExponential(2)));
  let decimals = 0;
  if (Number.isFinite(step) && step > 0)
    while (decimals < 12) {
      const scaled = step * 10 ** decimals;
      if (Math.abs(scaled - Math.round(scaled)) < 1e-6 * scaled) break;
      decimals++;
    }
  return ticks.map((x) => {
    const s = x.toFixed(decimals);
    return /^-?0(\.0*)?$/.test(s) ? '0' : s;
  });
}

/** The first index of sorted times `t` at or after `from` (binary search; t.length if none). */
export function firstAtOrAfter(t: ArrayLike<number>, from: number): number {
  let lo = 0;
  let hi = t.length;
  while (lo < hi) {
    const mid = (lo + hi) >>> 1;
    if (t[mid]! < from) lo = mid + 1;
    else hi = mid;
  }
  return lo;
}

/** The unit of a joint's position: rad for R, m for P. */
export const positionUnit = (type: JointType): string => (type === 'P' ? 'm' : 'rad');

/** The unit of a joint's generalized force: N·m for R, N for P. */
export const forceUnit = (type: JointType): string => (type === 'P' ? 'N' : 'N·m');

/** One axis label for several joints: "q (rad)", or "q (rad, m)" when they differ. */
export function axisLabel(symbol: string, units: readonly string[]): string {
  const distinct = [...new Set(units)];
  return distinct.length === 0 ? symbol : `${symbol} (${distinct.join(', ')})`;
}
