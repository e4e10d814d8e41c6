/**
 * The Steps panel (issue 24): the derivation as a student does it by hand, in the 1988
 * paper's order (dynamics/steps-report.ts, computed in a worker of its own): the inputs and
 * J_i, the transforms A_i and ⁰T_i, the derivatives U_ij and U_ijk, each sum D_ik, H_ikm, G_i
 * term by term before it is collected, and F_i. Each step is a collapsed section typeset
 * when opened; every entry has a "Check an answer" field; robots of more than 4 joints are
 * offered one link at a time; last, the tool's Jacobian column by column from z and p (issue
 * 31). "Download the worked solution" gives the LaTeX document.
 */
import type { Printed } from '../dynamics/present';
import { NE_KEYS } from '../dynamics/newton-euler-steps';
import { NE_LATEX, stepsLatex } from '../dynamics/steps-format';
import type { PrintedMatrix, PrintedSum, StepsReport } from '../dynamics/steps-report';
import { browserWorkerFactory, DerivationClient, DerivationError } from '../worker/client';
import { checkerFor, checkField, type Checker } from './check-field';
import { download, el } from './dom';
import { renderMath } from './katex-adapter';

/** The entries `dynagen check` takes (not m_i, nor the Newton-Euler vectors). */
const CHECKABLE = /^(?:(D|H|G|U|A|T|J|tau)[\d,]+|J\[\d+,\d+\])$/;

/** Robots with more joints than this are shown one link at a time. */
export const ALL_LINKS_UP_TO = 4;

export class StepsPanel {
  private readonly client = new DerivationClient(browserWorkerFactory());
  private readonly details: HTMLDetailsElement;
  private readonly status: HTMLElement;
  private readonly body: HTMLElement;
  private readonly linkSel: HTMLSelectElement;
  private readonly linkLabel: HTMLElement;
  private readonly downloadBtn: HTMLButtonElement;
  private robot: unknown;
  private robotName = '';
  private n = 0;
  private report: StepsReport | undefined;
  private shownFor: unknown;

  constructor(host: HTMLElement) {
    this.status = el('span', { class: 'muted', role: 'status' });
    this.body = el('div', { class: 'steps-body' });
    this.linkSel = el('select', { id: 'steps-link', 'aria-label': 'Link' });
    this.linkSel.addEventListener('change', () => void this.run());
    this.linkLabel = el('label', { for: 'steps-link' }, 'link ', this.linkSel);
    this.linkLabel.hidden = true;
    this.downloadBtn = el('button', {
      type: 'button',
      class: 'small',
      id: 'steps-download',
      text: 'Download the worked solution (.tex)',
      title:
        'the problem, every step with the paper’s equation numbers, and the result, for pdflatex',
    });
    this.downloadBtn.disabled = true;
    this.downloadBtn.addEventListener('click', () => {
      if (!this.report) return;
      const base = (this.robotName || 'robot').replace(/[^\w.-]+/g, '_');
      download(`${base}-worked-solution.tex`, stepsLatex(this.report), 'application/x-tex');
    });
    this.details = el(
      'details',
      { class: 'eq-section steps-panel', id: 'steps-panel' },
      el(
        'summary',
        {},
        el('span', {
          class: 'h',
          text: 'Steps: the derivation by hand, in the order of the 1988 paper',
        }),
      ),
      el('div', { class: 'code-controls' }, this.linkLabel, this.downloadBtn, this.status),
      this.body,
    );
    this.details.addEventListener('toggle', () => {
      if (this.details.open && this.shownFor !== this.robot) void this.run();
    });
    host.replaceChildren(this.details);
  }

  setRobot(robot: unknown, name: string): void {
    this.robot = robot;
    this.robotName = name;
    this.report = undefined;
    this.shownFor = undefined;
    this.downloadBtn.disabled = true;
    delete this.details.dataset.ready;
    const n = Array.isArray((robot as { links?: unknown[] })?.links)
      ? (robot as { links: unknown[] }).links.length
      : 0;
    if (n !== this.n) {
      this.n = n;
      this.linkSel.replaceChildren(
        ...Array.from({ length: n }, (_, i) =>
          el('option', { value: String(i), text: String(i + 1) }),
        ),
      );
      this.linkSel.value = String(n - 1);
    }
    this.linkLabel.hidden = n <= ALL_LINKS_UP_TO;
    if (this.details.open) void this.run();
    else this.body.replaceChildren();
  }

  clear(message: string): void {
    this.robot = undefined;
    this.report = undefined;
    this.status.textContent = message;
    this.body.replaceChildren();
    this.downloadBtn.disabled = true;
  }

  private async run(): Promise<void> {
    const robot = this.robot;
    if (robot === undefined) return;
    this.shownFor = robot;
    const link = this.n > ALL_LINKS_UP_TO ? Number(this.linkSel.value) : undefined;
    this.status.textContent = 'Working through the steps…';
    const t0 = performance.now();
    try {
      const r = await this.client.steps(robot, link);
      if (robot !== this.robot) return;
      this.report = r.report;
      this.show(r.report, checkerFor(robot));
      this.downloadBtn.disabled = false;
      this.status.textContent = `${link === undefined ? 'every link' : `link ${link + 1}`}; worked out in ${r.ms.toFixed(0)} ms`;
      this.details.dataset.ready = String(Math.round(performance.now() - t0));
    } catch (e) {
      if (e instanceof DerivationError && e.data.code === 'cancelled') return;
      this.status.textContent = `Cannot show the steps: ${(e as Error).message}`;
      this.body.replaceChildren();
    }
  }

  private show(r: StepsReport, check: Checker): void {
    const ix = (...i: number[]) => i.map((x) => x + 1).join(r.n >= 10 ? ',' : '');
    const sections: HTMLElement[] = [];
    const section = (title: string, note: string, open: boolean, items: HTMLElement[]) => {
      const d = el('details', { class: 'eq-section steps-section' });
      d.open = open;
      d.append(
        el('summary', {}, el('span', { class: 'h', text: title })),
        ...(note ? [el('p', { class: 'muted', text: note })] : []),
        ...items,
      );
      // typeset what is inside when the section is first opened
      const typeset = () =>
        d.querySelectorAll<HTMLElement>('.math[data-latex]').forEach((m) => {
          renderMath(m, m.dataset.latex!, true);
          delete m.dataset.latex;
          m.classList.add('typeset');
        });
      if (open) queueMicrotask(typeset);
      else d.addEventListener('toggle', () => d.open && typeset());
      sections.push(d);
    };
    const math = (latex: string, text: string) =>
      el('div', { class: 'math', 'data-latex': latex, 'aria-label': text, text });
    // every entry but the masses can be checked (the checker's names: D12, U21, tau1, …)
    const card = (name: string, ...parts: HTMLElement[]) =>
      el(
        'div',
        { class: 'entry steps-entry', 'data-entry': name },
        ...parts,
        ...(CHECKABLE.test(name) ? [checkField(name, check)] : []),
      );
    const entry = (name: string, lhs: string, p: Printed) =>
      card(name, math(`${lhs} = ${p.latex}`, `${name} = ${p.text}`));
    const matrix = (name: string, lhs: string, m: PrintedMatrix) =>
      card(
        name,
        math(
          `${lhs} = \\begin{bmatrix}${m.map((row) => row.map((e) => e.latex).join(' & ')).join(' \\\\ ')}\\end{bmatrix}`,
          `${name} = [${m.map((row) => `[${row.map((e) => e.text).join(', ')}]`).join(', ')}]`,
        ),
      );
    const sum = (
      name: string,
      lhs: string,
      s: PrintedSum,
      term: (p: number) => string,
      ia: string,
    ) =>
      card(
        name,
        math(
          `${lhs} = ${[...s.terms.map((t) => term(t.p)), ...(s.actuator ? [ia] : [])].join(' + ')}`,
          name,
        ),
        ...s.terms.map((t) =>
          math(`\\quad ${term(t.p)} = ${t.entry.latex}`, `term p = ${t.p + 1}: ${t.entry.text}`),
        ),
        ...(s.actuator ? [math(`\\quad ${ia} = ${s.actuator.latex}`, s.actuator.text)] : []),
        math(`${lhs} = ${s.total.latex}`, `${name} = ${s.total.text}`),
      );
    const links = r.links;
    const inputs: HTMLElement[] = [];
    const table = el('table', { class: 'code-counts steps-inputs' });
    table.append(
      el(
        'tr',
        {},
        ...['link', 'joint', ...r.inputs.columns].map((h) => el('th', { scope: 'col', text: h })),
      ),
      ...r.inputs.geometry.map((g, i) =>
        el(
          'tr',
          {},
          el('th', { scope: 'row', text: String(i + 1) }),
          el('td', { text: g.type }),
          ...g.cells.map((c) => el('td', { text: c.text })),
        ),
      ),
    );
    inputs.push(table);
    r.inputs.mass.forEach((m, i) => {
      inputs.push(entry(`m${ix(i)}`, `m_{${ix(i)}}`, m));
      inputs.push(matrix(`J${ix(i)}`, `J_{${ix(i)}}`, r.J[i]!));
    });
    section(
      '1. The inputs and the pseudo-inertia matrices J_i (2.9)',
      `Masses, and J_i from each link's centre of mass r_i (2.10) and inertia tensor; gravity G_r = [${r.inputs.Gr.map((g) => g.text).join(', ')}] (2.11).`,
      true,
      inputs,
    );
    section('2. The transforms A_i (2.1) and T_0i (2.2)', '', false, [
      ...r.A.map((A, i) => matrix(`A${ix(i)}`, `{}^{${i}}A_{${ix(i)}}`, A)),
      ...r.T.map((T, i) => matrix(`T${ix(i)}`, `{}^{0}T_{${ix(i)}}`, T)),
    ]);
    section(
      '3. The derivatives U_ij = ∂T_0i/∂q_j and U_ijk = ∂U_ij/∂q_k',
      'U_ij = 0 for j > i (not shown); U_ijk = U_ikj.',
      false,
      links.flatMap((i) => [
        ...r.U[i]!.flatMap((u, j) => (u ? [matrix(`U${ix(i, j)}`, `U_{${ix(i, j)}}`, u)] : [])),
        ...r.U2[i]!.flatMap((uj, j) =>
          uj.flatMap((u, k) => (u ? [matrix(`U${ix(i, j, k)}`, `U_{${ix(i, j, k)}}`, u)] : [])),
        ),
      ]),
    );
    const Tr = (a: string, b: string, p: string) =>
      `\\operatorname{Tr}(U_{${a}} J_{${p}} U_{${b}}^{\\mathsf T})`;
    section(
      '4. The inertia matrix D_ik = Σ_p Tr(U_pk J_p U_piᵀ) + I_ai δ_ik (2.6)',
      'Each term of the sum over p ≥ max(i, k), then the collected entry (the Equations panel’s).',
      false,
      links.flatMap((i) =>
        r.D[i]!.map((s, k) =>
          sum(
            `D${ix(i, k)}`,
            `D_{${ix(i, k)}}`,
            s,
            (p) => Tr(ix(p, k), ix(p, i), ix(p)),
            `I_{a${ix(i)}}`,
          ),
        ),
      ),
    );
    section(
      '5. The velocity coefficients H_ikm = Σ_p Tr(U_pkm J_p U_piᵀ) (2.7)',
      'H_ikm = H_imk: shown for k ≤ m; they are the Christoffel symbols c_ikm.',
      false,
      links.flatMap((i) =>
        r.H[i]!.flatMap((row, k) =>
          row.flatMap((s, m) =>
            m < k
              ? []
              : [
                  sum(
                    `H${ix(i, k, m)}`,
                    `H_{${ix(i, k, m)}}`,
                    s,
                    (p) => Tr(ix(p, k, m), ix(p, i), ix(p)),
                    '',
                  ),
                ],
          ),
        ),
      ),
    );
    section(
      '6. The gravity terms G_i = −Σ_p m_p G_rᵀ U_pi r_p (2.8)',
      '',
      false,
      links.map((i) =>
        sum(
          `G${ix(i)}`,
          `G_{${ix(i)}}`,
          r.G[i]!,
          (p) => `-m_{${ix(p)}} G_r^{\\mathsf T} U_{${ix(p, i)}} r_{${ix(p)}}`,
          '',
        ),
      ),
    );
    section(
      '7. The equations of motion F_i (2.5)',
      'F_i = Σ_k D_ik q̈_k + Σ_k Σ_m H_ikm q̇_k q̇_m + G_i',
      true,
      links.map((i) => entry(`tau${ix(i)}`, `F_{${ix(i)}}`, r.F[i]!)),
    );
    section(
      '8. The same torques by the Newton-Euler recursion',
      'Outward from the base at rest with v̇₀ = −g: ω_i, ω̇_i, v̇_i, v̇_ci, F_i = m_i v̇_ci, N_i = I_ci ω̇_i + ω_i × I_ci ω_i; inward f_i, n_i (about frame i’s origin); τ_i. Each vector in its own link’s frame.',
      false,
      links.flatMap((i) => {
        const e = r.NE[i]!;
        return [
          ...NE_KEYS.map((k) =>
            card(
              `${k}${ix(i)}`,
              math(
                `${NE_LATEX[k](ix(i))} = \\begin{bmatrix}${e[k].map((x) => x.latex).join(' \\\\ ')}\\end{bmatrix}`,
                `${k}${ix(i)} = [${e[k].map((x) => x.text).join(', ')}]`,
              ),
            ),
          ),
          entry(`tau${ix(i)}`, `\\tau_{${ix(i)}}`, e.tau),
        ];
      }),
    );
    const f = r.frame;
    const column = (v: readonly Printed[]) =>
      `\\begin{bmatrix}${v.map((x) => x.latex).join(' \\\\ ')}\\end{bmatrix}`;
    const listed = (v: readonly Printed[]) => `[${v.map((x) => x.text).join(', ')}]`;
    section(
      `9. The Jacobian of frame ${f.name}, column by column`,
      `Fixed to ${f.link < 0 ? 'the base' : `link ${f.link + 1}`}, its origin at p_F. Column j from joint j's axis z and a point p of it (base frame): [z × (p_F − p); z] for a revolute joint, [z; 0] for a prismatic one; rows vx vy vz ωx ωy ωz; the joints that do not move the frame give 0.`,
      false,
      [
        card('pF', math(`p_F = ${column(f.pF)}`, `pF = ${listed(f.pF)}`)),
        ...f.columns.map((c) =>
          card(
            `column${c.joint + 1}`,
            math(
              `z_{${c.frame}} = ${column(c.z)}${c.type === 'R' ? `, \\quad p_{${c.frame}} = ${column(c.p)}` : ''}, \\quad J_{*${ix(c.joint)}} = ${column(c.column)}`,
              `joint ${c.joint + 1}: z${c.frame} = ${listed(c.z)}, p${c.frame} = ${listed(c.p)}, column ${c.joint + 1} = ${listed(c.column)}`,
            ),
          ),
        ),
        ...f.J.flatMap((row, a) =>
          row.flatMap((x, j) =>
            x.text === '0' ? [] : [entry(`J[${a + 1},${j + 1}]`, `J_{${a + 1},${j + 1}}`, x)],
          ),
        ),
      ],
    );
    this.body.replaceChildren(...sections);
  }
}
