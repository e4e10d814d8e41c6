/**
 * The steps report (steps-report.ts) as `dynagen derive --format steps` (plain text, in the
 * syntax of `--format json`'s text) and `steps-latex` (the worked solution: a standalone
 * document that pdflatex compiles within its margins, the paper's equation numbers on the
 * formulas). `steps-json` is the report itself (docs/steps-json.md).
 */
import { DOCUMENT_PREAMBLE, documentEntry, escapeTextMode } from './latex-document';
import { NE_KEYS, type NewtonEulerVector } from './newton-euler-steps';
import type { Printed } from './present';
import { conventionText } from './report';
import type { PrintedMatrix, PrintedSum, StepsReport } from './steps-report';

/** each Newton-Euler vector's symbol with link `i`'s subscript (1-based text) */
export const NE_LATEX: Record<NewtonEulerVector, (i: string) => string> = {
  w: (i) => `\\omega_{${i}}`,
  dw: (i) => `\\dot\\omega_{${i}}`,
  dv: (i) => `\\dot v_{${i}}`,
  dvc: (i) => `\\dot v_{c${i}}`,
  F: (i) => `F_{${i}}`,
  N: (i) => `N_{${i}}`,
  f: (i) => `f_{${i}}`,
  n: (i) => `n_{${i}}`,
};

/** 1-based indices run together (D12), with commas from 10 joints on (D10,11) */
const indexer =
  (n: number) =>
  (...i: number[]) =>
    i.map((x) => x + 1).join(n >= 10 ? ',' : '');

function matrixText(name: string, m: PrintedMatrix): string[] {
  const rows = m.map((r) => `[${r.map((e) => e.text).join(', ')}]`);
  return [`${name} = [${rows[0]},`, ...rows.slice(1).map((r, k) => `  ${r}${k === 2 ? ']' : ','}`)];
}

function sumText(
  name: string,
  s: PrintedSum,
  term: (p: number) => string,
  equation: string,
  ia = 'Ia',
): string[] {
  const symbolic = [...s.terms.map((t) => term(t.p)), ...(s.actuator ? [ia] : [])];
  const values = [
    ...s.terms.map((t) => `(${t.entry.text})`),
    ...(s.actuator ? [`(${s.actuator.text})`] : []),
  ];
  return [
    `${name} = ${joinTerms(symbolic)}   # (${equation})`,
    ...s.terms.map((t) => `  ${term(t.p)} = ${t.entry.text}`),
    ...(s.actuator ? [`  ${ia} = ${s.actuator.text}`] : []),
    ...(values.length > 1 ? [`${name} = ${values.join(' + ')}`] : []),
    `${name} = ${s.total.text}`,
  ];
}

/** a + b - c: a term written with its minus sign joins with " - " */
const joinTerms = (terms: readonly string[]): string =>
  terms.map((t, k) => (k === 0 ? t : t.startsWith('-') ? `- ${t.slice(1)}` : `+ ${t}`)).join(' ');

export function stepsText(r: StepsReport): string {
  const ix = indexer(r.n);
  const out: string[] = [];
  const all = r.links.length === r.n;
  out.push(
    `# ${r.name || 'robot'}: the Lagrange-Euler derivation step by step, in the order and notation of the 1988 paper (equations 2.1-2.11)`,
    `# ${r.n} joints, ${conventionText(r.convention)}; indices from 1; S1 = sin(q1), C12 = cos(q1 + q2)${all ? '' : `; link ${r.links[0]! + 1} only`}`,
    '',
    '## 1. The inputs',
    `# link type ${r.inputs.columns.join(' ')}${r.inputs.geometry[0]?.parent !== undefined ? ' parent' : ''}`,
  );
  r.inputs.geometry.forEach((g, i) =>
    out.push(
      `link${i + 1} ${g.type} ${g.cells.map((c) => c.text).join('  ')}${g.parent !== undefined ? `  ${g.parent + 1}` : ''}`,
    ),
  );
  r.inputs.mass.forEach((m, i) => {
    out.push(`m${ix(i)} = ${m.text}`);
    out.push(`r${ix(i)} = [${r.inputs.r[i]!.map((e) => e.text).join(', ')}]   # (2.10)`);
    out.push(
      `I${ix(i)} = [${r.inputs.inertia[i]!.map((row) => `[${row.map((e) => e.text).join(', ')}]`).join(', ')}]   # about the ${r.inertiaFrame === 'origin' ? 'frame origin' : 'centre of mass'}`,
    );
    out.push(`Ia${ix(i)} = ${r.inputs.Ia[i]!.text}`);
  });
  out.push(`Gr = [${r.inputs.Gr.map((e) => e.text).join(', ')}]   # (2.11)`);
  r.J.forEach((J, i) => out.push(...matrixText(`J${ix(i)}`, J)));
  out.push('', '## 2. The transforms (2.1) and (2.2)');
  r.A.forEach((A, i) => out.push(...matrixText(`A${ix(i)}`, A)));
  r.T.forEach((T, i) => out.push(...matrixText(`T0${ix(i)}`, T)));
  out.push('', '## 3. The derivatives U_ij = dT0i/dqj and U_ijk = dU_ij/dqk (U_ij = 0 for j > i)');
  for (const i of r.links) {
    r.U[i]!.forEach((u, j) => u && out.push(...matrixText(`U${ix(i, j)}`, u)));
    r.U2[i]!.forEach((uj, j) =>
      uj.forEach((u, k) => u && out.push(...matrixText(`U${ix(i, j, k)}`, u))),
    );
  }
  out.push('', '## 4. The sums (2.6), (2.7) and (2.8), term by term, then collected');
  for (const i of r.links) {
    r.D[i]!.forEach((s, k) =>
      out.push(
        ...sumText(
          `D${ix(i, k)}`,
          s,
          (p) => `Tr(U${ix(p, k)} J${ix(p)} U${ix(p, i)}^T)`,
          '2.6',
          `Ia${ix(i)}`,
        ),
      ),
    );
  }
  for (const i of r.links) {
    r.H[i]!.forEach((row, k) =>
      row.forEach((s, m) => {
        if (m < k) return; // H_ikm = H_imk
        out.push(
          ...sumText(
            `H${ix(i, k, m)}`,
            s,
            (p) => `Tr(U${ix(p, k, m)} J${ix(p)} U${ix(p, i)}^T)`,
            '2.7',
          ),
        );
      }),
    );
    out.push(`# H${ix(i)}km = H${ix(i)}mk`);
  }
  for (const i of r.links)
    out.push(
      ...sumText(`G${ix(i)}`, r.G[i]!, (p) => `-m${ix(p)}*Gr^T*U${ix(p, i)}*r${ix(p)}`, '2.8'),
    );
  out.push(
    '',
    '## 5. The equations of motion (2.5): F_i = sum_k D_ik qdd_k + sum_k sum_m H_ikm qd_k qd_m + G_i',
  );
  for (const i of r.links) out.push(`F${ix(i)} = ${r.F[i]!.text}`);
  out.push(
    '',
    '## The Newton-Euler route: outward w, dw, dv, dvc, F = m dvc, N = Ic dw + w x Ic w; inward f, n; tau (each vector in its link frame; v0dot = -g)',
  );
  for (const i of r.links) {
    const e = r.NE[i]!;
    for (const k of NE_KEYS) out.push(`${k}${ix(i)} = [${e[k].map((x) => x.text).join(', ')}]`);
    out.push(`tau${ix(i)} = ${e.tau.text}`);
  }
  const f = r.frame;
  const vec = (v: readonly Printed[]) => `[${v.map((x) => x.text).join(', ')}]`;
  out.push(
    '',
    `## The Jacobian of frame ${f.name} (on ${f.link < 0 ? 'the base' : `link ${f.link + 1}`}): column j = [z x (pF - p); z] (revolute), [z; 0] (prismatic), z the joint's axis and p a point of it, in the base frame; rows vx vy vz wx wy wz`,
    `pF = ${vec(f.pF)}`,
  );
  for (const c of f.columns)
    out.push(
      `joint ${c.joint + 1} (${c.type}): z${c.frame} = ${vec(c.z)}, p${c.frame} = ${vec(c.p)}, column ${c.joint + 1} = ${vec(c.column)}`,
    );
  out.push(`J = [${f.J.map(vec).join(',\n     ')}]`);
  return out.join('\n') + '\n';
}

/** A matrix in LaTeX when its entries are short, else undefined (then entry by entry). */
function bmatrix(m: PrintedMatrix): string | undefined {
  if (m.some((row) => row.some((e) => e.latex.length > 28))) return undefined;
  return `\\begin{bmatrix}${m.map((row) => row.map((e) => e.latex).join(' & ')).join(' \\\\ ')}\\end{bmatrix}`;
}

export function stepsLatex(r: StepsReport): string {
  const ix = indexer(r.n);
  const out: string[] = [];
  const li = (...i: number[]) => `{${ix(...i)}}`;
  const entry = (lhs: string, name: string, p: Printed) =>
    out.push(documentEntry(lhs, name, p, 'dynagen derive --format steps-json'));
  const matrix = (lhs: string, name: string, m: PrintedMatrix) => {
    const b = bmatrix(m);
    if (b) out.push(`\\entry{${lhs} = ${b}}`);
    else
      m.slice(0, 3).forEach((row, a) =>
        row.forEach((e, c) =>
          entry(`\\bigl(${lhs}\\bigr)_{${a + 1}${c + 1}}`, `${name}[${a + 1},${c + 1}]`, e),
        ),
      );
  };
  const formula = (tex: string, tag: string) =>
    out.push(`\\begin{equation*}${tex}\\tag{${tag}}\\end{equation*}`);
  const sum = (
    lhs: string,
    name: string,
    s: PrintedSum,
    term: (p: number) => string,
    tag: string,
    ia = 'I_a',
  ) => {
    const symbolic = [...s.terms.map((t) => term(t.p)), ...(s.actuator ? [ia] : [])];
    out.push(`\\entry{${lhs} = ${joinTerms(symbolic)} \\quad \\text{by (${tag})}}`);
    s.terms.forEach((t) => entry(`\\quad ${term(t.p)}`, `${name}, term p = ${t.p + 1}`, t.entry));
    if (s.actuator) entry(`\\quad ${ia}`, `${name}, actuator`, s.actuator);
    entry(lhs, name, s.total);
  };
  const all = r.links.length === r.n;
  out.push(
    ...DOCUMENT_PREAMBLE,
    `\\section*{${escapeTextMode(r.name || 'Robot')}: the Lagrange-Euler equations, worked step by step}`,
    `A worked solution in the order and notation of Lee and Lee's 1988 program (after Fu, Gonzalez and Lee): ${r.n} joints, ${conventionText(r.convention)}, $S_i = \\sin q_i$, $C_{ij} = \\cos(q_i + q_j)$.${all ? '' : ` Link ${r.links[0]! + 1}'s rows only.`}`,
    '\\subsection*{Problem}',
    'Find the joint torques $F_i$ of the arm below, with the link transforms, their derivatives, the inertia matrix, the velocity coefficients and the gravity terms along the way.',
  );
  const tree = r.inputs.geometry[0]?.parent !== undefined;
  const cols = r.inputs.columns.map((c) => escapeTextMode(c));
  out.push(
    '\\begin{center}\\small',
    `\\begin{tabular}{${'l'.repeat(cols.length + 2 + (tree ? 1 : 0))}}`,
    `link & joint & ${cols.join(' & ')}${tree ? ' & parent' : ''} \\\\ \\hline`,
    ...r.inputs.geometry.map(
      (g, i) =>
        `${i + 1} & ${g.type} & ${g.cells.map((c) => (c.latex.length > 24 ? `\\text{(see below)}` : `$${c.latex}$`)).join(' & ')}${g.parent !== undefined ? ` & ${g.parent + 1}` : ''} \\\\`,
    ),
    '\\end{tabular}',
    '\\end{center}',
  );
  r.inputs.geometry.forEach((g, i) =>
    g.cells.forEach((c, k) => {
      if (c.latex.length > 24) entry(`\\text{${cols[k]}}_{${i + 1}}`, `${cols[k]}${i + 1}`, c);
    }),
  );
  r.inputs.mass.forEach((m, i) => {
    entry(`m_${li(i)}`, `m${ix(i)}`, m);
    matrix(`r_${li(i)}^{\\mathsf T}`, `r${ix(i)}`, [r.inputs.r[i]!]);
    matrix(`I_${li(i)}`, `I${ix(i)}`, [...r.inputs.inertia[i]!]);
    if (r.inputs.Ia[i]!.text !== '0') entry(`I_{a${ix(i)}}`, `Ia${ix(i)}`, r.inputs.Ia[i]!);
  });
  out.push(
    `The centres of mass $r_i$ (2.10) are in frame $i$, the inertia tensors $I_i$ about ${r.inertiaFrame === 'origin' ? "frame $i$'s origin" : 'them'}, in frame $i$'s axes${r.convention !== 'urdf' ? '; in the table a revolute joint turns by $\\theta_i = q_i + \\theta_{0i}$, a prismatic one slides by $d_i = q_i + d_{0i}$' : ''}. Gravity:`,
  );
  matrix('G_r^{\\mathsf T}', 'Gr', [r.inputs.Gr]);
  out.push('\\subsection*{1. The pseudo-inertia matrices}');
  formula(
    'J_i = \\begin{bmatrix} \\frac{-I_{xx} + I_{yy} + I_{zz}}{2} & I_{xy} & I_{xz} & m x \\\\ I_{xy} & \\frac{I_{xx} - I_{yy} + I_{zz}}{2} & I_{yz} & m y \\\\ I_{xz} & I_{yz} & \\frac{I_{xx} + I_{yy} - I_{zz}}{2} & m z \\\\ m x & m y & m z & m \\end{bmatrix}_i',
    '2.9',
  );
  out.push("with the moments about frame $i$'s origin and $I_{xy} = \\int x y \\, dm$.");
  r.J.forEach((J, i) => matrix(`J_${li(i)}`, `J${ix(i)}`, J));
  out.push('\\subsection*{2. The transforms}');
  formula('{}^{i-1}A_i', '2.1');
  r.A.forEach((A, i) => matrix(`{}^{${i}}A_${li(i)}`, `A${ix(i)}`, A));
  formula('{}^{0}T_i = {}^{0}A_1 \\, {}^{1}A_2 \\cdots {}^{i-1}A_i', '2.2');
  r.T.forEach((T, i) => matrix(`{}^{0}T_${li(i)}`, `T0${ix(i)}`, T));
  out.push('\\subsection*{3. The derivatives of the transforms}');
  out.push(
    '$U_{ij} = \\partial\\, {}^{0}T_i / \\partial q_j$ and $U_{ijk} = \\partial U_{ij} / \\partial q_k$; $U_{ij} = 0$ for $j > i$ (not printed), and $U_{ijk} = U_{ikj}$.',
  );
  for (const i of r.links) {
    r.U[i]!.forEach((u, j) => u && matrix(`U_${li(i, j)}`, `U${ix(i, j)}`, u));
    r.U2[i]!.forEach((uj, j) =>
      uj.forEach((u, k) => u && matrix(`U_${li(i, j, k)}`, `U${ix(i, j, k)}`, u)),
    );
  }
  out.push('\\subsection*{4. The inertia matrix}');
  formula(
    'D_{ik} = \\sum_{p = \\max(i,k)}^{n} \\operatorname{Tr}\\bigl(U_{pk} J_p U_{pi}^{\\mathsf T}\\bigr) + I_{ai}\\,\\delta_{ik}',
    '2.6',
  );
  for (const i of r.links)
    r.D[i]!.forEach((s, k) =>
      sum(
        `D_${li(i, k)}`,
        `D${ix(i, k)}`,
        s,
        (p) => `\\operatorname{Tr}(U_${li(p, k)} J_${li(p)} U_${li(p, i)}^{\\mathsf T})`,
        '2.6',
        `I_{a${ix(i)}}`,
      ),
    );
  out.push('\\subsection*{5. The velocity coefficients}');
  formula(
    'H_{ikm} = \\sum_{p = \\max(i,k,m)}^{n} \\operatorname{Tr}\\bigl(U_{pkm} J_p U_{pi}^{\\mathsf T}\\bigr), \\quad H_{ikm} = H_{imk}',
    '2.7',
  );
  for (const i of r.links)
    r.H[i]!.forEach((row, k) =>
      row.forEach((s, m) => {
        if (m < k) return;
        if (s.total.text === '0' && s.terms.every((t) => t.entry.text === '0'))
          return out.push(`\\entry{H_${li(i, k, m)} = 0 \\quad \\text{(every term is zero)}}`);
        sum(
          `H_${li(i, k, m)}`,
          `H${ix(i, k, m)}`,
          s,
          (p) => `\\operatorname{Tr}(U_${li(p, k, m)} J_${li(p)} U_${li(p, i)}^{\\mathsf T})`,
          '2.7',
        );
      }),
    );
  out.push('\\subsection*{6. The gravity terms}');
  formula('G_i = -\\sum_{p = i}^{n} m_p \\, G_r^{\\mathsf T} U_{pi} \\, r_p', '2.8');
  for (const i of r.links)
    sum(
      `G_${li(i)}`,
      `G${ix(i)}`,
      r.G[i]!,
      (p) => `-m_${li(p)} G_r^{\\mathsf T} U_${li(p, i)} r_${li(p)}`,
      '2.8',
    );
  out.push('\\subsection*{7. The equations of motion}');
  formula(
    'F_i = \\sum_{k=1}^{n} D_{ik} \\ddot q_k + \\sum_{k=1}^{n} \\sum_{m=1}^{n} H_{ikm} \\dot q_k \\dot q_m + G_i',
    '2.5',
  );
  for (const i of r.links) entry(`F_${li(i)}`, `F${ix(i)}`, r.F[i]!);
  out.push('\\subsection*{8. The same torques by the Newton-Euler recursion}');
  out.push(
    'Outward from the base at rest with $\\dot v_0 = -g$, each vector in its own link frame; then inward. The torques equal $F_i$ above.',
  );
  formula(
    '\\dot v_{ci} = \\dot v_i + \\dot\\omega_i \\times c_i + \\omega_i \\times (\\omega_i \\times c_i), \\quad F_i = m_i \\dot v_{ci}, \\quad N_i = I_{ci} \\dot\\omega_i + \\omega_i \\times I_{ci} \\omega_i',
    'NE',
  );
  for (const i of r.links) {
    const e = r.NE[i]!;
    for (const k of NE_KEYS)
      e[k].forEach((x, a) =>
        entry(`\\bigl(${NE_LATEX[k](ix(i))}\\bigr)_{${'xyz'[a]}}`, `${k}${ix(i)}[${a + 1}]`, x),
      );
    entry(`\\tau_${li(i)}`, `tau${ix(i)}`, e.tau);
  }
  const f = r.frame;
  out.push(
    `\\subsection*{9. The Jacobian of frame ${escapeTextMode(f.name)}}`,
    `Fixed to ${f.link < 0 ? 'the base' : `link ${f.link + 1}`}, its origin at $p_F$ in the base frame. Column $j$ from joint $j$'s axis $z$ and a point $p$ of it (base frame); rows $v_x, v_y, v_z, \\omega_x, \\omega_y, \\omega_z$ (base axes, about the frame's origin); the columns of the joints that do not move it are 0.`,
  );
  formula(
    'J_{*j} = \\begin{bmatrix} z \\times (p_F - p) \\\\ z \\end{bmatrix} \\text{ (revolute)}, \\quad J_{*j} = \\begin{bmatrix} z \\\\ 0 \\end{bmatrix} \\text{ (prismatic)}',
    'J',
  );
  f.pF.forEach((x, a) => entry(`\\bigl(p_F\\bigr)_{${'xyz'[a]}}`, `pF[${a + 1}]`, x));
  for (const c of f.columns) {
    c.z.forEach((x, a) =>
      entry(`\\bigl(z_{${c.frame}}\\bigr)_{${'xyz'[a]}}`, `z${c.frame}[${a + 1}]`, x),
    );
    if (c.type === 'R')
      c.p.forEach((x, a) =>
        entry(`\\bigl(p_{${c.frame}}\\bigr)_{${'xyz'[a]}}`, `p${c.frame}[${a + 1}]`, x),
      );
    c.column.forEach((x, a) => {
      if (x.text !== '0') entry(`J_{${a + 1},${c.joint + 1}}`, `J[${a + 1},${c.joint + 1}]`, x);
    });
  }
  out.push('\\end{document}', '');
  return out.join('\n');
}

export const STEPS_FORMATS = ['steps', 'steps-latex', 'steps-json'] as const;
export type StepsFormat = (typeof STEPS_FORMATS)[number];

export const isStepsFormat = (f: string): f is StepsFormat =>
  (STEPS_FORMATS as readonly string[]).includes(f);

export function formatSteps(r: StepsReport, format: StepsFormat): string {
  if (format === 'steps-json') return JSON.stringify(r, null, 1) + '\n';
  return format === 'steps-latex' ? stepsLatex(r) : stepsText(r);
}
