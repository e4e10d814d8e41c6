/** The charts' arithmetic: the value axis, the live window's start, units by joint type. */
import { describe, expect, it } from 'vitest';
import {
  axisLabel,
  firstAtOrAfter,
  forceUnit,
  jointColor,
  positionUnit,
  tickLabels,
  valueRange,
} from '../../src/ui/chart-range';

describe('valueRange', () => {
  it('pads the data by 5% each side', () => {
    expect(valueRange(0, 10)).toEqual([-0.5, 10.5]);
  });

  it('keeps a conserved energy flat: round-off is not magnified', () => {
    const e = 12.345678901234;
    const [lo, hi] = valueRange(e, e * (1 + 1e-13));
    expect(hi - lo).toBeCloseTo(1e-6 * e, 12);
    expect(lo).toBeLessThan(e);
    expect(hi).toBeGreaterThan(e);
  });

  it('gives a finite span for a constant zero and for no data', () => {
    const [lo, hi] = valueRange(0, 0);
    expect(hi - lo).toBeGreaterThan(0);
    expect(valueRange(Infinity, -Infinity)).toEqual([-1, 1]);
  });
});

describe('firstAtOrAfter', () => {
  it('finds the window start in sorted times', () => {
    const t = [0, 0.1, 0.2, 0.3, 0.4];
    expect(firstAtOrAfter(t, -1)).toBe(0);
    expect(firstAtOrAfter(t, 0.2)).toBe(2);
    expect(firstAtOrAfter(t, 0.25)).toBe(3);
    expect(firstAtOrAfter(t, 9)).toBe(5);
    expect(firstAtOrAfter([], 0)).toBe(0);
  });
});

describe('units and colours', () => {
  it('names q and τ units by joint type', () => {
    expect(positionUnit('R')).toBe('rad');
    expect(positionUnit('P')).toBe('m');
    expect(forceUnit('R')).toBe('N·m');
    expect(forceUnit('P')).toBe('N');
    expect(axisLabel('q', ['rad', 'rad', 'm'])).toBe('q (rad, m)');
    expect(axisLabel('q', ['rad'])).toBe('q (rad)');
  });

  it('gives neighbouring joints different colours', () => {
    for (let i = 0; i < 7; i++) expect(jointColor(i)).not.toBe(jointColor(i + 1));
  });
});

describe('tickLabels', () => {
  it('gives neighbouring ticks different labels on a narrow span', () => {
    const labels = tickLabels([164.3625, 164.3626, 164.3627]);
    expect(labels).toEqual(['164.3625', '164.3626', '164.3627']);
  });

  it('writes round steps plainly, and no minus zero', () => {
    expect(tickLabels([-2, -1, 0, 1])).toEqual(['-2', '-1', '0', '1']);
    expect(tickLabels([-0.5, 0, 0.5])).toEqual(['-0.5', '0', '0.5']);
    expect(tickLabels([-1e-17, 0.25, 0.5])).toEqual(['0', '0.25', '0.50']);
  });

  it('uses exponents for very large or very small values', () => {
    expect(tickLabels([0, 2e-5, 4e-5])).toEqual(['0', '2.00e-5', '4.00e-5']);
  });
});
