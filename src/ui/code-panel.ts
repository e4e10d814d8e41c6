/**
 * The Code panel: the current robot's equations as C, Python, MATLAB/Octave, JavaScript,
 * C++ or CasADi, with their derivatives on request (or the Newton-Euler recursion in compact
 * form, typeset), generated in a worker of its
 * own (codegen/generate.ts); the operation count of each function beside the SymPy figures
 * for the arms they were measured on; copy, and download (a .zip for several files).
 */
import { strToU8, zipSync } from 'fflate';
import type { FunctionName, ParamMode } from '../codegen/functions';
import type { FrameFunctionName } from '../codegen/frame-functions';
import type { CodeLanguage } from '../codegen/generate';
import {
  browserWorkerFactory,
  DerivationClient,
  DerivationError,
  type CodeResult,
} from '../worker/client';
import { copyButton, download, el } from './dom';
import { highlightInto } from './highlight-adapter';
import { renderMath } from './katex-adapter';

const LANGS: readonly (readonly [CodeLanguage, string, string])[] = [
  ['c', 'C (C99)', 'c'],
  ['python', 'Python', 'python'],
  ['matlab', 'MATLAB / Octave', 'matlab'],
  ['js', 'JavaScript (+ .d.ts)', 'javascript'],
  ['cpp', 'C++17 (templates on the scalar type; Eigen overloads)', 'cpp'],
  ['casadi', 'CasADi (Python module of CasADi expressions)', 'python'],
  ['compact', 'Newton-Euler recursion (compact form)', 'plaintext'],
];

const FUNCTIONS: readonly (readonly [FunctionName | FrameFunctionName, string])[] = [
  ['tau', 'tau: inverse dynamics'],
  ['M', 'M: inertia matrix'],
  ['G', 'G: gravity'],
  ['Cqd', 'Cqd: C(q, qd) qd'],
  ['C', 'C: Coriolis matrix'],
  ['fd', 'fd: forward dynamics'],
  ['dtau', 'dtau: ∂τ/∂q, ∂τ/∂q̇'],
  ['dfd', 'dfd: ∂q̈/∂q, ∂q̈/∂q̇, M⁻¹'],
  ['fk', 'fk: pose of each frame'],
  ['jacobian', 'jacobian: 6 × n, base axes'],
  ['drift', 'drift: J̇ q̇'],
  ['lambda', 'lambda: Λ (6 × 6, 3 × 3)'],
  ['com', 'com: centre of mass, its Jacobian'],
  ['tau_ext', 'tau_ext: τ with wrenches'],
  ['fd_ext', 'fd_ext: q̈ with wrenches'],
  ['dtau_ext', 'dtau_ext: its ∂/∂q, ∂/∂q̇'],
  ['dfd_ext', 'dfd_ext: its ∂/∂q, ∂/∂q̇, M⁻¹'],
];

/** Checked when the panel opens: the dynamics; their derivatives when asked for. */
const CHECKED: ReadonlySet<string> = new Set(['tau', 'M', 'G', 'Cqd', 'C', 'fd']);

/**
 * SymPy 1.14's recursive Newton-Euler with sympy.cse, τ with every parameter a symbol,
 * counted by the same rule (the code-generation issue's measurements), by robot name.
 */
const SYMPY_TAU: Readonly<Record<string, readonly [number, number, string]>> = {
  'PUMA 560, fully symbolic (full inertia tensors)': [432, 344, 'PUMA 560'],
  'Stanford arm, six joints (spherical arm with wrist), fully symbolic': [
    404,
    321,
    'Stanford arm, 6 joints',
  ],
  '7-joint arm (Franka Panda kinematics, modified DH), fully symbolic': [
    524,
    421,
    '7-joint Panda-like arm (standard DH)',
  ],
};

export class CodePanel {
  private readonly client = new DerivationClient(browserWorkerFactory());
  private robot: unknown;
  private robotName = '';
  private readonly lang: HTMLSelectElement;
  private readonly params: HTMLSelectElement;
  private readonly boxes = new Map<FunctionName | FrameFunctionName, HTMLInputElement>();
  /** the frame functions' frames, comma-separated (empty: the tool) */
  private readonly frames: HTMLInputElement;
  private readonly output: HTMLElement;
  private readonly status: HTMLElement;
  private readonly details: HTMLDetailsElement;
  private generated = false;

  constructor(host: HTMLElement) {
    this.lang = el('select', { id: 'code-lang', 'aria-label': 'Language' });
    for (const [v, label] of LANGS) this.lang.append(el('option', { value: v, text: label }));
    const fns = el('fieldset', { class: 'code-functions' }, el('legend', { text: 'Functions' }));
    for (const [f, label] of FUNCTIONS) {
      const box = el('input', { type: 'checkbox', id: `code-fn-${f}` });
      box.checked = CHECKED.has(f);
      this.boxes.set(f, box);
      fns.append(el('label', { for: box.id }, box, ` ${label}`));
    }
    this.params = el('select', { id: 'code-params', 'aria-label': 'Parameters p' });
    this.params.append(
      el('option', { value: 'standard', text: "the robot's parameters" }),
      el('option', {
        value: 'grouped',
        text: 'grouped inertial parameters (fewest operations; grouped(ps) computes them)',
      }),
      el('option', {
        value: 'base',
        text: 'base parameters (as identified; grouped(ps) computes them)',
      }),
    );
    this.params.addEventListener('change', () => void this.generate());
    this.frames = el('input', {
      type: 'text',
      id: 'code-frames',
      'aria-label': 'Frames',
      placeholder: 'the tool',
      title:
        'the frames of fk, jacobian, drift and lambda, and where tau_ext and fd_ext take wrenches: names of the robot’s frames or links, comma-separated',
    });
    this.frames.addEventListener('change', () => void this.generate());
    const generate = el('button', { type: 'button', id: 'code-generate', text: 'Generate' });
    generate.addEventListener('click', () => void this.generate());
    this.lang.addEventListener('change', () => void this.generate());
    for (const b of this.boxes.values()) b.addEventListener('change', () => void this.generate());
    this.status = el('span', { class: 'muted', role: 'status' });
    this.output = el('div', { class: 'code-output' });
    this.details = el(
      'details',
      { class: 'eq-section code-panel', id: 'code-panel' },
      el(
        'summary',
        {},
        el('span', {
          class: 'h',
          text: 'Code: the equations as C, Python, MATLAB, JavaScript, C++, CasADi',
        }),
      ),
      el(
        'div',
        { class: 'code-controls' },
        el('label', { for: 'code-lang', text: 'Language ' }),
        this.lang,
        el('label', { for: 'code-params', text: ' p holds ' }),
        this.params,
        generate,
        this.status,
      ),
      fns,
      el(
        'div',
        { class: 'code-controls' },
        el('label', { for: 'code-frames', text: 'Frames ' }),
        this.frames,
      ),
      this.output,
    );
    this.details.addEventListener('toggle', () => {
      if (this.details.open && !this.generated) void this.generate();
    });
    host.replaceChildren(this.details);
  }

  /** The robot changed: regenerate if the panel is in use. */
  setRobot(robot: unknown, name: string): void {
    this.robot = robot;
    this.robotName = name;
    this.generated = false;
    delete this.details.dataset.generated;
    this.status.textContent = '';
    if (this.details.open) void this.generate();
    else this.output.replaceChildren();
  }

  /** No robot to generate for (invalid cells): say so instead of showing stale code. */
  clear(message: string): void {
    this.robot = undefined;
    this.generated = false;
    delete this.details.dataset.generated;
    this.status.textContent = message;
    this.output.replaceChildren();
  }

  private async generate(): Promise<void> {
    if (this.robot === undefined) return;
    const lang = this.lang.value as CodeLanguage;
    const functions = [...this.boxes].filter(([, b]) => b.checked).map(([f]) => f);
    if (functions.length === 0 && lang !== 'compact') {
      this.status.textContent = 'Choose at least one function.';
      return;
    }
    const params = this.params.value as ParamMode;
    this.status.textContent = 'Generating…';
    this.generated = true;
    let r: CodeResult;
    try {
      const frames = this.frames.value
        .split(',')
        .map((x) => x.trim())
        .filter((x) => x);
      r = await this.client.codegen(this.robot, lang, functions, 'robot', params, frames);
    } catch (e) {
      if (e instanceof DerivationError && e.data.code === 'cancelled') return;
      this.status.textContent = `Cannot generate: ${(e as Error).message}`;
      this.output.replaceChildren();
      return;
    }
    this.status.textContent = `generated in ${r.ms.toFixed(0)} ms`;
    this.show(r, lang);
    this.details.dataset.generated = lang;
    this.details.dataset.params = params;
  }

  private show(r: CodeResult, lang: CodeLanguage): void {
    const hl = LANGS.find((l) => l[0] === lang)![2];
    const counts = el('table', { class: 'code-counts' });
    const sympy = SYMPY_TAU[this.robotName];
    counts.append(
      el(
        'tr',
        {},
        ...['function', 'mul', 'add', 'sin/cos', ...(sympy ? ['SymPy mul / add'] : [])].map((h) =>
          el('th', { scope: 'col', text: h }),
        ),
      ),
    );
    for (const [f, c] of Object.entries(r.counts)) {
      counts.append(
        el(
          'tr',
          { 'data-fn': f },
          el('th', { scope: 'row', text: f }),
          el('td', { text: String(c.mul) }),
          el('td', { text: String(c.add) }),
          el('td', { text: String(c.trig) }),
          ...(sympy ? [el('td', { text: f === 'tau' ? `${sympy[0]} / ${sympy[1]}` : '' })] : []),
        ),
      );
    }
    const grouped =
      'grouped' in r.counts
        ? ' p holds the grouped inertial parameters; the row "grouped" is what computing them from the robot\'s parameters costs, once per parameter set.'
        : '';
    const note = el('p', {
      class: 'muted',
      text: `Operation counts: mul, every * and /; add, every binary + and −; a sign is free.${sympy ? ` SymPy: its recursive Newton-Euler with cse for the ${sympy[2]}, every parameter a symbol, measured by the same rule.` : ''}${grouped}`,
    });
    const toolbar = el('div', { class: 'toolbar' });
    const all = r.files;
    const downloadAll = el('button', {
      type: 'button',
      class: 'small',
      id: 'code-download',
      text: all.length > 1 ? `Download .zip (${all.length} files)` : `Download ${all[0]!.name}`,
    });
    downloadAll.addEventListener('click', () => {
      if (all.length === 1) download(all[0]!.name, all[0]!.content, 'text/plain');
      else {
        const zip = zipSync(Object.fromEntries(all.map((f) => [f.name, strToU8(f.content)])));
        download(`robot-${lang}.zip`, zip, 'application/zip');
      }
    });
    toolbar.append(downloadAll);
    const blocks: HTMLElement[] = [];
    if (lang === 'compact' && r.lines) {
      const list = el('div', { class: 'compact-lines' });
      for (const line of r.lines) {
        const m = el('div', { class: 'math', 'aria-label': line.text });
        renderMath(m, line.latex);
        list.append(m);
      }
      blocks.push(list);
    }
    for (const f of all) {
      if (lang === 'compact' && !f.name.endsWith('.txt')) continue;
      const code = el('code', { class: `language-${hl}` });
      highlightInto(code, f.content, hl);
      blocks.push(
        el(
          'div',
          { class: 'code-file', 'data-file': f.name },
          el(
            'div',
            { class: 'code-file-head' },
            el('span', { class: 'code-file-name', text: f.name }),
            copyButton('Copy', `Copy ${f.name}`, () => f.content),
          ),
          el('pre', {}, code),
        ),
      );
    }
    this.output.replaceChildren(counts, note, toolbar, ...blocks);
  }
}
