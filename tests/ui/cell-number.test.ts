/** A long number in a cell reads right at the cell's width (ui/cell-number.ts). */
import fc from 'fast-check';
import { describe, expect, it } from 'vitest';
import { CELL_CHARS, cellText } from '../../src/ui/cell-number';

describe('cellText', () => {
  it.each([
    ['-9.56202418983e-11', '-9.6e-11'],
    ['0.0000260317158726', '2.603e-5'],
    ['9.80999999997', '9.81'],
    ['0.0000837589994449', '8.376e-5'],
    ['1.73e-07', '1.73e-07'],
    ['0.0303992', '0.030399'],
    ['-1.32700943361', '-1.32701'],
    ['123456789012', '1.235e11'],
    ['pi/2', 'pi/2'],
    ['0.5*m2 + l1*cos(q1)', '0.5*m2 + l1*cos(q1)'],
    ['0.000000000000', '0'],
  ])('%s shows as %s', (text, shown) => expect(cellText(text)).toBe(shown));

  it('any number fits the cell and reads within its rounding', () => {
    fc.assert(
      fc.property(fc.double({ noNaN: true, noDefaultInfinity: true }), (x) => {
        const text = String(x);
        const shown = cellText(text);
        if (shown !== text) expect(shown.length).toBeLessThanOrEqual(CELL_CHARS);
        const y = Number(shown);
        // a single significant digit at worst: within half of it
        if (shown === text) return;
        if (x !== 0) expect(Math.abs(y - x) / Math.abs(x)).toBeLessThanOrEqual(0.5);
        else expect(y).toBe(0);
      }),
    );
  });
});
