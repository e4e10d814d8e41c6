/** The one place highlight.js is imported: its core and the generated languages only. */
import hljs from 'highlight.js/lib/core';
import c from 'highlight.js/lib/languages/c';
import cpp from 'highlight.js/lib/languages/cpp';
import javascript from 'highlight.js/lib/languages/javascript';
import matlab from 'highlight.js/lib/languages/matlab';
import python from 'highlight.js/lib/languages/python';
import 'highlight.js/styles/github.css';

hljs.registerLanguage('c', c);
hljs.registerLanguage('cpp', cpp);
hljs.registerLanguage('javascript', javascript);
hljs.registerLanguage('matlab', matlab);
hljs.registerLanguage('python', python);

/** Code longer than this is shown unhighlighted (highlighting would hold the page). */
export const MAX_HIGHLIGHT = 300_000;

/** Fills `el` with `code` highlighted as `language` (the library escapes the text). */
export function highlightInto(el: HTMLElement, code: string, language: string): void {
  if (code.length > MAX_HIGHLIGHT || !hljs.getLanguage(language)) {
    el.textContent = code;
    return;
  }
  // highlight.js returns HTML built from escaped text; the code itself is ours, not the user's
  el.innerHTML = hljs.highlight(code, { language, ignoreIllegals: true }).value;
  el.classList.add('hljs');
}
