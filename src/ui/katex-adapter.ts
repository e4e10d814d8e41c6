/** The one place KaTeX is imported: math into an element, never trusted HTML. */
import katex from 'katex';
import 'katex/dist/katex.min.css';

/**
 * `display` typesets in display style but in KaTeX's inline mode, which lets long
 * equations break after top-level + and = (display mode never breaks).
 */
export function renderMath(el: HTMLElement, latex: string, display = false): void {
  try {
    katex.render(display ? `\\displaystyle ${latex}` : latex, el, {
      displayMode: false,
      throwOnError: true,
      trust: false,
      strict: 'ignore',
      maxExpand: 1000,
      output: 'html',
    });
  } catch (e) {
    el.textContent = latex;
    el.title = `could not typeset: ${(e as Error).message}`;
  }
}
