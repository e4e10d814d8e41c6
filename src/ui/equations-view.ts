/**
 * The derived equations, typeset with KaTeX entry by entry: τ_i in the paper's form, D
 * (an overview of which entries vanish, then each entry), C, the Christoffel symbols
 * (= the paper's H_ijk, on request), G and the transforms T_0i. Entries are typeset when
 * they scroll into view, so a 7-joint arm's thousands of terms cost nothing until read.
 */
import type { DerivationReport } from '../dynamics/report';
import type { FloatingReport } from '../dynamics/floating-report';
import { BASE_ROWS, BASE_ROWS_LATEX, rowNote, rowSub } from '../dynamics/floating-print';
import type { Printed } from '../dynamics/present';
import { latexDocument } from '../dynamics/latex-document';
import {
  christoffelNote,
  coriolisNote,
  droppedNote,
  textReport,
  torqueNote,
} from '../dynamics/text-report';
import { copyButton, download, el } from './dom';
import { renderMath } from './katex-adapter';
import { checkField, type Checker } from './check-field';

const sub = (...ix: number[]) => ix.map((i) => i + 1).join('');

/**
 * LaTeX longer than this is not typeset by itself (KaTeX needs about 2 s for a fully
 * symbolic PUMA's τ1 of 260,000 characters): the entry shows its plain text and a button.
 */
export const MAX_AUTO_TYPESET = 12_000;

/** LaTeX typeset at once when equations are shown; later entries wait to be scrolled to. */
const EAGER_LATEX = 10_000;

export class EquationsView {
  private observer: IntersectionObserver | undefined;
  private report: DerivationReport | undefined;
  /** characters of LaTeX still to typeset at once in this `show` (EAGER_LATEX) */
  private eager = 0;
  /** checks a student's answer for an entry (absent in absolute angles: the checker works in q) */
  private check: Checker | undefined;

  constructor(private readonly root: HTMLElement) {}

  clear(message: string): void {
    this.observer?.disconnect();
    this.report = undefined;
    this.root.replaceChildren(el('p', { class: 'muted', text: message }));
  }

  show(r: DerivationReport, check?: Checker): void {
    this.observer?.disconnect();
    this.report = r;
    this.check = r.coordinates || r.floating ? undefined : check;
    this.eager = EAGER_LATEX;
    this.observer =
      typeof IntersectionObserver === 'undefined'
        ? undefined
        : new IntersectionObserver(
            (entries) => {
              for (const e of entries) {
                if (e.isIntersecting) {
                  this.typeset(e.target as HTMLElement);
                  this.observer?.unobserve(e.target);
                }
              }
            },
            { rootMargin: '400px' },
          );

    const toolbar = el(
      'div',
      { class: 'toolbar', role: 'group', 'aria-label': 'Whole derivation' },
      copyButton('Copy LaTeX', 'Copy the whole derivation as a LaTeX document', () =>
        latexDocument(r),
      ),
      copyButton('Copy text', 'Copy the whole derivation as plain text', () => textReport(r)),
      this.button('Download .tex', () =>
        download(`${fileBase(r)}.tex`, latexDocument(r), 'application/x-tex'),
      ),
      this.button('Download JSON', () =>
        download(`${fileBase(r)}.json`, JSON.stringify(r, null, 1), 'application/json'),
      ),
    );

    if (r.floating) {
      // printed filtered (a quadruped's 16,000 terms, significance auto): said above it all
      const note = significanceBanner(
        r.significance?.eps,
        'the terms of each entry of M, and of each coefficient of C ν, G and τ,',
        '',
        'The simulation and the code use',
      );
      this.root.replaceChildren(...note, toolbar, ...this.floatingSections(r, r.floating));
      return;
    }
    const n = r.n;
    const sections: HTMLElement[] = [toolbar];
    // in the absolute angles φ of chains of parallel axes (report.coordinates): D, C, c
    // and G are φ's, the equations τ^φ, and τ their sums along the chains
    const abs = r.coordinates;
    const phi = abs ? '^{\\varphi}' : '';
    const inPhi = abs ? ' in the absolute angles φ' : '';
    if (abs)
      sections.push(
        this.section(
          'Absolute angles φ',
          'along each chain of parallel axes; its equations are shortest in these angles',
          true,
          abs.angles.map((a, i) => this.entry(`\\varphi_{${i + 1}}`, `phi${i + 1}`, a)),
        ),
      );
    sections.push(
      this.section(
        'Equations of motion',
        abs
          ? 'tau = Aᵀ tauphi + F(qd), tauphi = D(φ) φ̈ + C(φ, φ̇) φ̇ + G(φ)'
          : 'tau = D(q) qdd + C(q, qd) qd + G(q), grouped as in the 1988 paper',
        true,
        [
          ...(abs
            ? r.tau.map((e, i) => this.entry(`\\tau_{${i + 1}}`, `tau${i + 1}`, e, true))
            : []),
          ...r.equations.map((e, i) =>
            abs
              ? this.entry(`\\tau^{\\varphi}_{${i + 1}}`, `tauphi${i + 1}`, e, true)
              : this.entry(
                  `\\tau_{${i + 1}}`,
                  `tau${i + 1}`,
                  e,
                  true,
                  torqueNote(r.significance?.tau[i]),
                ),
          ),
        ],
      ),
    );
    const overview = el('div', { class: 'overview' });
    this.lazy(
      overview,
      `D${phi} = \\begin{bmatrix}${r.D.map((row, i) => row.map((x, k) => (x.text === '0' ? '0' : `D_{${sub(i, k)}}`)).join(' & ')).join(' \\\\ ')}\\end{bmatrix}`,
      true,
    );
    const dEntries: HTMLElement[] = [overview];
    for (let i = 0; i < n; i++)
      for (let k = i; k < n; k++)
        dEntries.push(
          this.entry(
            `D${phi}_{${sub(i, k)}}`,
            `D${sub(i, k)}`,
            r.D[i]![k]!,
            false,
            droppedNote(r.significance?.D[i]![k]),
          ),
        );
    sections.push(
      this.section(
        `Inertia matrix D${inPhi} (symmetric; actuator inertias ${abs ? 'included' : 'on the diagonal'})`,
        '',
        true,
        dEntries,
      ),
    );
    const cEntries: HTMLElement[] = [];
    for (let i = 0; i < n; i++)
      for (let j = 0; j < n; j++)
        cEntries.push(
          this.entry(
            `C${phi}_{${sub(i, j)}}`,
            `C${sub(i, j)}`,
            r.C[i]![j]!,
            false,
            coriolisNote(r.significance?.C[i]![j]),
          ),
        );
    sections.push(
      this.section(
        `Coriolis and centrifugal matrix C${inPhi} (Ḋ − 2C skew-symmetric)`,
        '',
        true,
        cEntries,
      ),
    );
    sections.push(
      this.section(
        `Gravity vector G${inPhi}`,
        abs ? 'G = ∂V/∂φ' : 'G = ∂V/∂q, the torque that holds the arm still',
        true,
        r.G.map((g, i) =>
          this.entry(
            `G${phi}_{${i + 1}}`,
            `G${i + 1}`,
            g,
            false,
            droppedNote(r.significance?.G[i]),
          ),
        ),
      ),
    );
    const h: HTMLElement[] = [];
    for (let i = 0; i < n; i++) {
      for (let j = 0; j < n; j++) {
        for (let k = j; k < n; k++) {
          const c = r.christoffel[i]![j]![k]!;
          if (c.text !== '0')
            h.push(
              this.entry(
                `c${phi}_{${sub(i, j, k)}} = H${phi}_{${sub(i, j, k)}}`,
                `c${sub(i, j, k)}`,
                c,
                false,
                christoffelNote(r.significance, i, j, k),
              ),
            );
        }
      }
    }
    sections.push(
      this.section(
        'Christoffel symbols c_ijk = H_ijk (nonzero, j ≤ k; c_ijk = c_ikj)',
        '',
        false,
        h,
      ),
    );
    sections.push(this.transforms(r));
    const banner = significanceBanner(
      r.significance?.eps,
      'the terms of D, the Christoffel symbols and G',
      ', the Christoffel symbols (and C) are those of the printed D, filtered again, and τ is written by the names of its entries',
      'The simulation, the code and identification use',
    );
    // mimic joints (issue 33): what the equations are in, said above them
    const coupled = r.coupling
      ? [el('p', { class: 'coupling-note', id: 'coupling-note', text: `${r.coupling}.` })]
      : [];
    this.root.replaceChildren(...banner, ...coupled, ...sections);
  }

  /** T_0i, each as a matrix when short, else entry by entry. */
  private transforms(r: DerivationReport): HTMLElement {
    const t: HTMLElement[] = [];
    r.T0.forEach((T, i) => {
      const small = T.flat().reduce((s, x) => s + x.latex.length, 0) < 1500;
      if (small) {
        const latex = `T_{0${i + 1}} = \\begin{bmatrix}${T.map((row) => row.map((x) => x.latex).join(' & ')).join(' \\\\ ')}\\end{bmatrix}`;
        const text = T.map((row) => `[${row.map((x) => x.text).join(', ')}]`).join('\n');
        t.push(
          this.entry(`T_{0${i + 1}}`, `T0${i + 1}`, {
            latex: latex.replace(/^T_\{0\d+\} = /, ''),
            text,
          }),
        );
      } else {
        T.slice(0, 3).forEach((row, a) =>
          row.forEach((x, b) =>
            t.push(
              this.entry(`(T_{0${i + 1}})_{${a + 1}${b + 1}}`, `T0${i + 1}[${a + 1},${b + 1}]`, x),
            ),
          ),
        );
      }
    });
    return this.section('Transforms T_0i', 'T_0i = A_1 A_2 ⋯ A_i', false, t);
  }

  /**
   * A floating robot's closed form (issue 32): the 6 + n equations, M in blocks (the whole
   * robot about the base origin, the coupling, the joints' D), C ν, G and the transforms.
   */
  private floatingSections(r: DerivationReport, f: FloatingReport): HTMLElement[] {
    const n = r.n;
    const sig = f.significance;
    const axes = ['x', 'y', 'z'];
    const rowLatex = (a: number) => rowSub(f, a, true);
    const rowText = (a: number) => rowSub(f, a, false);
    const sections: HTMLElement[] = [];
    sections.push(
      this.section(
        'Equations of motion (floating base)',
        `τ = M(q) ν̇ + C(q, ν) ν + G(q, g): ν = [v; ω; q̇], the base origin's velocity and the base's angular velocity in base axes, then the joints (Pinocchio's free-flyer); τ = [f; n; τ_q], the wrench on the base about its origin and the joint forces${f.gravity ? '; g = (g_x, g_y, g_z) is gravity in base axes' : '; zero gravity'}`,
        true,
        f.equations.map((e, a) =>
          this.entry(f.rows[a]!.latex, f.rows[a]!.text, e, true, rowNote(sig?.tau[a])),
        ),
      ),
    );
    const overview = el('div', { class: 'overview' });
    this.lazy(
      overview,
      'M = \\begin{bmatrix} M_{bb} & M_{bj} \\\\ M_{bj}^{\\mathsf T} & D \\end{bmatrix},\\quad M_{bb} = \\begin{bmatrix} m E & -[h]_\\times \\\\ [h]_\\times & I_O \\end{bmatrix}',
      true,
    );
    const base: HTMLElement[] = [overview, this.entry('m', 'm', f.mass)];
    f.firstMoment.forEach((h, k) =>
      base.push(
        this.entry(`h_${axes[k]}`, `h_${axes[k]}`, h, false, droppedNote(sig?.firstMoment[k])),
      ),
    );
    for (let a = 0; a < 3; a++)
      for (let c = a; c < 3; c++)
        base.push(
          this.entry(
            `I_{O,${axes[a]}${axes[c]}}`,
            `I_O${axes[a]}${axes[c]}`,
            f.inertia[a]![c]!,
            false,
            droppedNote(sig?.inertia[a]![c]),
          ),
        );
    sections.push(
      this.section(
        'Base block M_bb: the whole robot about the base origin',
        'mass m, first moment h = m c, composite inertia tensor I_O, in base axes',
        true,
        base,
      ),
    );
    const coupling: HTMLElement[] = [];
    f.coupling.forEach((row, b) =>
      row.forEach((x, j) => {
        if (x.text !== '0')
          coupling.push(
            this.entry(
              `M_{${BASE_ROWS_LATEX[b]},${j + 1}}`,
              `M_${BASE_ROWS[b]},${j + 1}`,
              x,
              false,
              droppedNote(sig?.coupling[b]![j]),
            ),
          );
      }),
    );
    sections.push(
      this.section(
        'Coupling M_bj',
        "the base's rows of joint j's column: the momentum of joint j's subtree moving with joint j, at the base origin (entries not shown are 0)",
        false,
        coupling,
      ),
    );
    const d: HTMLElement[] = [];
    for (let i = 0; i < n; i++)
      for (let k = i; k < n; k++)
        d.push(
          this.entry(
            `D_{${sub(i, k)}}`,
            `D${sub(i, k)}`,
            r.D[i]![k]!,
            false,
            droppedNote(r.significance?.D[i]![k]),
          ),
        );
    sections.push(this.section("Joints' block D (the robot bolted at its base)", '', false, d));
    sections.push(
      this.section(
        'C(q, ν) ν',
        "the base's rows carry Ṁ_b ν + V ×* P (P = M_b ν, the momentum about the base origin); the joints' Ṁ_j ν − ½ νᵀ ∂M/∂q_j ν",
        false,
        f.Cv.map((x, a) =>
          this.entry(`(C\\nu)_{${rowLatex(a)}}`, `Cv_${rowText(a)}`, x, false, rowNote(sig?.Cv[a])),
        ),
      ),
      this.section(
        'Gravity vector G(q, g)',
        'G = [−m g; −h × g; G_q]: what holds the robot against gravity',
        false,
        f.G.map((x, a) =>
          this.entry(`G_{${rowLatex(a)}}`, `G_${rowText(a)}`, x, false, rowNote(sig?.G[a])),
        ),
      ),
    );
    sections.push(this.transforms(r));
    return sections;
  }

  private button(label: string, onClick: () => void): HTMLButtonElement {
    const b = el('button', { type: 'button', class: 'small', text: label });
    b.addEventListener('click', onClick);
    return b;
  }

  private section(title: string, note: string, open: boolean, entries: HTMLElement[]): HTMLElement {
    const d = el('details', { class: 'eq-section' });
    d.open = open;
    const summary = el(
      'summary',
      {},
      el('span', { class: 'h', text: title }),
      el('span', { class: 'count', text: ` (${entries.length})` }),
    );
    d.append(summary);
    if (note) d.append(el('p', { class: 'muted', text: note }));
    d.append(...entries);
    if (!open) {
      // typeset what is inside when the section is opened
      d.addEventListener(
        'toggle',
        () =>
          d.open &&
          d
            .querySelectorAll<HTMLElement>('.math[data-latex]')
            .forEach((m) => this.observer?.observe(m)),
        { once: true },
      );
    }
    return d;
  }

  /**
   * Typesets `latex` into `target` now, when it scrolls into view, or (very long) on request.
   * Until then the entry shows its plain-text form `text`, never the LaTeX source.
   */
  private lazy(target: HTMLElement, latex: string, now = false, text = ''): void {
    target.classList.add('math');
    if (latex.length > MAX_AUTO_TYPESET) {
      target.classList.add('preview');
      target.textContent = text.length > 400 ? `${text.slice(0, 400)}…` : text;
      const b = el('button', {
        type: 'button',
        class: 'small',
        text: `Typeset (${Math.round(latex.length / 1000)}k characters of LaTeX)`,
      });
      b.addEventListener('click', () => {
        b.remove();
        target.classList.remove('preview');
        target.dataset.latex = latex;
        this.typeset(target);
      });
      target.after(b);
      return;
    }
    target.dataset.latex = latex;
    target.textContent = text.length > 300 ? `${text.slice(0, 300)}…` : text;
    // the first entries at once, up to EAGER_LATEX characters in all; the rest as they come
    // into view (a planar 20R's forty equations made 330,000 elements to lay out)
    if (!this.observer || (now && (this.eager -= latex.length) >= 0)) this.typeset(target);
    else queueMicrotask(() => target.closest('details')?.open && this.observer?.observe(target));
  }

  private typeset(target: HTMLElement): void {
    const latex = target.dataset.latex;
    if (latex === undefined) return;
    delete target.dataset.latex;
    renderMath(target, latex, true);
    target.classList.add('typeset');
  }

  private entry(
    lhsLatex: string,
    name: string,
    p: Printed,
    now = false,
    /** what significance filtering dropped from it (text-report.ts droppedNote) */
    note = '',
  ): HTMLElement {
    const math = el('div', { class: 'math', 'aria-label': `${name} = ${p.text}` });
    const dropped = note.replace(/^\s*#\s*/, '');
    const card = el(
      'div',
      { class: 'entry', 'data-entry': name },
      math,
      ...(dropped ? [el('div', { class: 'dropped', text: dropped })] : []),
      el(
        'div',
        { class: 'tools' },
        copyButton('LaTeX', `Copy ${name} as LaTeX`, () => `${lhsLatex} = ${p.latex}`),
        copyButton('Text', `Copy ${name} as plain text`, () => `${name} = ${p.text}`),
      ),
      ...(this.check ? [checkField(name, this.check)] : []),
    );
    this.lazy(math, `${lhsLatex} = ${p.latex}`, now, `${name} = ${p.text}`);
    return card;
  }
}

/**
 * The banner above a derivation printed with significance filtering (significance.ts): what
 * was left out and what still uses the full model; none when printed whole.
 */
function significanceBanner(
  eps: number | undefined,
  what: string,
  also: string,
  uses: string,
): HTMLElement[] {
  if (eps === undefined) return [];
  return [
    el('p', {
      class: 'significance-note',
      id: 'significance-note',
      text: `Printed with significance ${eps}: ${what} below ${eps} of their entry's largest magnitude over the joint ranges are left out${also}; each entry gives the bound on what it differs by from the full model. ${uses} the full model (Significance: off prints it).`,
    }),
  ];
}

function fileBase(r: DerivationReport): string {
  return (
    (r.name || 'robot')
      .replace(/[^A-Za-z0-9]+/g, '-')
      .replace(/^-|-$/g, '')
      .toLowerCase()
      .slice(0, 60) || 'robot'
  );
}
