/**
 * The one place nerdamer is imported. It re-reads printed plain-text equations and
 * evaluates them at given values, as an independent check that the text users copy
 * denotes the same function as the canonical polynomial.
 */
import nerdamer from 'nerdamer';

/** Names nerdamer treats as constants; they are renamed before parsing. */
const NERDAMER_CONSTANTS = new Set(['E', 'e', 'PI', 'pi', 'i', 'I', 'Infinity']);

/** Evaluates `text` with `values` for its symbols; `pi` keeps its meaning. */
export function evaluateText(text: string, values: Readonly<Record<string, number>>): number {
  const rename = (name: string) =>
    NERDAMER_CONSTANTS.has(name) && name !== 'pi' ? `zz_${name}` : name;
  const renamed = text.replace(/\b[A-Za-z][A-Za-z0-9_]*\b(?!\s*\()/g, rename);
  const subs: Record<string, string> = {};
  for (const [k, v] of Object.entries(values)) subs[rename(k)] = v.toPrecision(17);
  const out = nerdamer(renamed, subs).evaluate().text('decimals');
  return Number(out);
}
