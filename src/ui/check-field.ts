/**
 * "Check an answer" (issue 24 part 2) under an entry of the Equations and Steps panels: the
 * student types an expression, the derivation worker decides it exactly
 * (dynamics/check-answer.ts), and the field says equal, or not equal with what is missing
 * and the difference typeset. The field's input is made when it is first opened, so a
 * robot with hundreds of entries costs one <details> each until then.
 */
import type { CheckResult } from '../dynamics/check-answer';
import { browserWorkerFactory, DerivationClient, DerivationError } from '../worker/client';
import { el } from './dom';
import { renderMath } from './katex-adapter';

/** Checks `answer` for `entry` of the current robot. */
export type Checker = (entry: string, answer: string) => Promise<CheckResult>;

let client: DerivationClient | undefined;

/** A checker for `robot`, in a worker of its own (made on the first check). */
export function checkerFor(robot: unknown): Checker {
  return async (entry, answer) => {
    client ??= new DerivationClient(browserWorkerFactory());
    return (await client.check(robot, entry, answer)).result;
  };
}

/** The collapsed field under one entry; `entry` is its name as `dynagen check` takes it. */
export function checkField(entry: string, check: Checker, placeholder = ''): HTMLDetailsElement {
  const d = el('details', { class: 'check-field', 'data-check': entry });
  d.append(el('summary', { text: 'Check an answer' }));
  d.addEventListener(
    'toggle',
    () => {
      if (!d.open || d.querySelector('form')) return;
      const input = el('input', {
        type: 'text',
        class: 'check-answer',
        'aria-label': `your ${entry}`,
        placeholder: placeholder || `your ${entry}, e.g. m2*l1*l2*cos(q2) + …`,
        spellcheck: 'false',
        autocomplete: 'off',
      });
      const button = el('button', { type: 'submit', class: 'small', text: 'Check' });
      const out = el('div', { class: 'check-result', role: 'status' });
      const form = el('form', { class: 'check-form' }, input, ' ', button);
      form.addEventListener('submit', (e) => {
        e.preventDefault();
        void run(entry, input.value, check, out, d);
      });
      d.append(form, out);
      input.focus();
    },
    { once: false },
  );
  return d;
}

async function run(
  entry: string,
  answer: string,
  check: Checker,
  out: HTMLElement,
  host: HTMLElement,
): Promise<void> {
  if (answer.trim() === '') {
    out.textContent = 'Type your expression first.';
    return;
  }
  out.textContent = 'Checking…';
  delete host.dataset.equal;
  try {
    const r = await check(entry, answer);
    host.dataset.equal = String(r.equal);
    if (r.equal) {
      out.replaceChildren(
        el('p', { class: 'check-equal', text: `Equal: your ${r.entry} is dynagen's.` }),
      );
      return;
    }
    const diff = el('div', { class: 'math' });
    out.replaceChildren(
      el('p', { class: 'check-unequal', text: `Not equal: your ${r.entry} is not dynagen's.` }),
      el('ul', {}, ...r.findings.map((f) => el('li', { text: f }))),
      el('p', { class: 'muted', text: 'The difference, yours − dynagen’s:' }),
      diff,
    );
    renderMath(diff, r.difference!.latex, true);
  } catch (e) {
    if (e instanceof DerivationError && e.data.code === 'cancelled') return;
    host.dataset.equal = 'error';
    out.textContent = `Cannot check it: ${(e as Error).message}`;
  }
}
