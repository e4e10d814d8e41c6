/**
 * How a cell shows a long number so that it reads right at the cell's width (issue 20):
 * `9.80999999997` → `9.81`, `-9.56202418983e-11` → `-9.56e-11`, `0.0000260317158726` →
 * `2.603e-5`, never the first characters of the literal (`-9.562024`, `0.0000260`). The
 * cell keeps the full text: in its tooltip, and in the input while it is edited.
 */

/** The widest text a table cell shows whole (5.2rem of 0.85rem monospace, less padding: 8 characters). */
export const CELL_CHARS = 8;

const NUMBER = /^\s*[+-]?(\d+\.?\d*|\.\d+)([eE][+-]?\d+)?\s*$/;

/** Trailing zeros of a mantissa removed: `9.8100` → `9.81`, `2.500e-5` → `2.5e-5`. */
function trimMantissa(s: string): string {
  const [m, e] = s.split('e');
  const t = m!.includes('.') ? m!.replace(/0+$/, '').replace(/\.$/, '') : m!;
  return e === undefined ? t : `${t}e${e.replace(/^\+/, '')}`;
}

/**
 * The text to show for `text` in a cell of `width` characters: `text` itself when it fits
 * or is no plain number (an expression such as `pi/2` is shown as typed), else the number
 * rounded to as many significant digits as fit.
 */
export function cellText(text: string, width = CELL_CHARS): string {
  if (text.length <= width || !NUMBER.test(text)) return text;
  const x = Number(text);
  if (!Number.isFinite(x)) return text;
  if (x === 0) return '0';
  const ax = Math.abs(x);
  if (ax >= 1e-3 && ax < 1e6)
    for (let p = 12; p >= 1; p--) {
      const s = trimMantissa(x.toPrecision(p));
      if (s.length <= width && !s.includes('e')) return s;
    }
  for (let d = 8; d >= 0; d--) {
    const s = trimMantissa(x.toExponential(d));
    // (the largest doubles round up past the range: 2e308)
    if (s.length <= width && Number.isFinite(Number(s))) return s;
  }
  return text;
}
