/**
 * A standalone LaTeX document of a derivation, as downloaded from the page and printed by
 * `dynagen derive --format latex`. It needs only the LaTeX kernel, amsmath and geometry
 * (Debian's texlive-latex-base) and compiles with pdflatex within its margins:
 *
 * - each entry is a paragraph of display-style inline math, so that TeX breaks it into
 *   lines itself after its top-level + and − (TeX never breaks a display formula). The
 *   printer writes parentheses as \bigl( … \bigr) (cas/display.ts), so every + and −
 *   inside them is at the top level too; continuation lines hang under the right side;
 * - an entry whose LaTeX is longer than MAX_DOCUMENT_ENTRY characters (a fully symbolic
 *   7-joint arm's τ_1 has 800,000) is not typeset; the document says so and points to the
 *   JSON and text output, which hold every entry in full.
 */
import type { Printed } from './present';
import { conventionText, type DerivationReport } from './report';
import { floatingLatex } from './floating-print';

/** The longest entry typeset in the document, in characters of LaTeX (a few pages). */
export const MAX_DOCUMENT_ENTRY = 30_000;

/** Text for LaTeX's text mode, its special characters escaped. */
export function escapeTextMode(s: string): string {
  return s.replace(/[\\{}$&#^_%~]/g, (c) => `\\${c === '\\' ? 'textbackslash{}' : c}`);
}

/**
 * One entry `lhs = rhs` as its own paragraph, or a note when it is too long to typeset
 * (`where`: the command that prints it in full).
 */
export function documentEntry(
  lhs: string,
  name: string,
  p: Printed,
  where = 'dynagen derive --format json',
): string {
  if (p.latex.length > MAX_DOCUMENT_ENTRY) {
    return (
      `\\entry{${lhs} = \\text{\\small(${(p.latex.length / 1000).toFixed(0)}k characters of \\LaTeX: too long to typeset here)}}\n` +
      `\\emph{${escapeTextMode(name)} is in full in the JSON output (\\texttt{${escapeTextMode(where)}}, or Download JSON) and in the text output.}\\par`
    );
  }
  return `\\entry{${lhs} = ${p.latex}}`;
}

/** The documents' preamble: amsmath, A4, an `\\entry` macro TeX breaks after + and −. */
export const DOCUMENT_PREAMBLE: readonly string[] = [
  '\\documentclass{article}',
  '\\usepackage{amsmath}',
  '\\usepackage[a4paper,margin=2cm]{geometry}',
  '% one entry: a paragraph of display-style math that TeX breaks after + and -',
  '\\newcommand{\\entry}[1]{\\par\\smallskip\\noindent\\hangindent=3em\\hangafter=1$\\displaystyle #1$\\par}',
  '\\setlength{\\parindent}{0pt}',
  '\\raggedright',
  '\\binoppenalty=200',
  '\\relpenalty=200',
  '\\emergencystretch=3em',
  '\\begin{document}',
];

/**
 * The friction's entries (when some joint has friction) and every T_0i entry by entry, under
 * `heading`: the end of both documents (this one and a floating robot's, floating-print.ts).
 */
export function frictionAndTransforms(
  r: DerivationReport,
  out: string[],
  eq: (lhs: string, name: string, p: Printed) => void,
  heading: string,
): void {
  if (r.friction) {
    out.push(
      '\\subsection*{Friction $F(\\dot q) = F_v \\dot q + F_c \\operatorname{sgn}(\\dot q)$}',
    );
    r.friction.forEach((f, i) => eq(`F_{${i + 1}}`, `F${i + 1}`, f));
  }
  out.push(heading);
  r.T0.forEach((T, i) => {
    for (let row = 0; row < 3; row++)
      for (let c = 0; c < 4; c++)
        eq(
          `\\left(T_{0${i + 1}}\\right)_{${row + 1}${c + 1}}`,
          `T0${i + 1}[${row + 1},${c + 1}]`,
          T[row]![c]!,
        );
  });
}

export function latexDocument(r: DerivationReport): string {
  if (r.floating) return floatingLatex(r);
  const out: string[] = [];
  const eq = (lhs: string, name: string, p: Printed) => out.push(documentEntry(lhs, name, p));
  const abs = r.coordinates;
  out.push(
    ...DOCUMENT_PREAMBLE,
    `\\section*{${escapeTextMode(r.name || 'Robot')}: equations of motion}`,
    `${r.n} joints (${r.jointTypes}), ${conventionText(r.convention)}, inertia about the ${r.inertiaFrame === 'com' ? 'centre of mass' : 'frame origin'}, derived by the ${r.method} route.${r.coupling ? ` ${escapeTextMode(r.coupling.replace(/\*/g, ' ').replace(/…/g, '...'))}.` : ''}`,
    abs
      ? `In the absolute angles $\\varphi$ of the chains of parallel axes: $\\tau = A^{\\mathsf T} \\tau^{\\varphi}${r.friction ? ' + F(\\dot q)' : ''}$, $\\tau^{\\varphi} = D(\\varphi)\\ddot \\varphi + C(\\varphi,\\dot \\varphi)\\dot \\varphi + G(\\varphi)$; $S_{123} = \\sin(q_1 + q_2 + q_3)$.`
      : `$\\tau = D(q)\\ddot q + C(q,\\dot q)\\dot q + G(q)${r.friction ? ' + F(\\dot q)' : ''}$; $S_i = \\sin q_i$, $C_i = \\cos q_i$.`,
  );
  const sig = r.significance;
  if (sig)
    out.push(
      `Printed with significance ${sig.eps}: the terms of $D$, $c_{ijk}$ and $G$ below ${sig.eps} of their entry's largest magnitude over the joint ranges are dropped, the $c_{ijk}$ are those of the printed $D$ (filtered again), and $\\tau$ is written by the names of its entries. Each entry's bound on what was dropped, over the joint ranges, is in the text and JSON formats (\\texttt{dynagen derive --significance}).`,
    );
  if (abs) {
    out.push('\\subsection*{Absolute angles}');
    abs.angles.forEach((a, i) => eq(`\\varphi_{${i + 1}}`, `phi${i + 1}`, a));
  }
  out.push('\\subsection*{Joint torques and forces}');
  if (abs) r.tau.forEach((e, i) => eq(`\\tau_{${i + 1}}`, `tau${i + 1}`, e));
  r.equations.forEach((e, i) =>
    eq(
      abs ? `\\tau^{\\varphi}_{${i + 1}}` : `\\tau_{${i + 1}}`,
      `${abs ? 'tauphi' : 'tau'}${i + 1}`,
      e,
    ),
  );
  const phi = abs ? '^{\\varphi}' : '';
  out.push(`\\subsection*{Inertia matrix $D${phi}$}`);
  for (let i = 0; i < r.n; i++)
    for (let k = i; k < r.n; k++)
      eq(`D${phi}_{${i + 1}${k + 1}}`, `D${i + 1}${k + 1}`, r.D[i]![k]!);
  out.push(`\\subsection*{Christoffel symbols $c${phi}_{ijk}$ (nonzero, $j \\le k$)}`);
  for (let i = 0; i < r.n; i++) {
    for (let j = 0; j < r.n; j++) {
      for (let k = j; k < r.n; k++) {
        const c = r.christoffel[i]![j]![k]!;
        const ix = `${i + 1}${j + 1}${k + 1}`;
        if (c.text !== '0') eq(`c${phi}_{${ix}}`, `c${ix}`, c);
      }
    }
  }
  out.push(`\\subsection*{Gravity vector $G${phi}$}`);
  r.G.forEach((g, i) => eq(`G${phi}_{${i + 1}}`, `G${i + 1}`, g));
  frictionAndTransforms(r, out, eq, '\\subsection*{Transforms $T_{0i}$}');
  framesLatex(r, out, eq);
  out.push('\\end{document}', '');
  return out.join('\n');
}

/**
 * The frames' sections (derive --frames): each frame's pose and its Jacobian, entry by entry;
 * `baseColumns` says what a floating base's six columns are (the Jacobian holds the joints').
 */
export function framesLatex(
  r: DerivationReport,
  out: string[],
  eq: (lhs: string, name: string, p: Printed) => void,
  baseColumns = '',
): void {
  for (const f of r.frames ?? []) {
    const name = escapeTextMode(f.name);
    out.push(
      `\\subsection*{Frame ${name} (on ${f.link === 0 ? 'the base' : `link ${f.link}`})}`,
      `Its pose $T_{0F}$ and its Jacobian $J$ (base axes, about the frame's origin; rows $v_x, v_y, v_z, \\omega_x, \\omega_y, \\omega_z$; the entries not shown are 0${baseColumns}).`,
    );
    for (let row = 0; row < 3; row++)
      for (let c = 0; c < 4; c++)
        eq(`\\left(T_{0F}\\right)_{${row + 1}${c + 1}}`, `T0F[${row + 1},${c + 1}]`, f.T[row]![c]!);
    f.J.forEach((cells, row) =>
      cells.forEach((x, c) => {
        if (x.text !== '0') eq(`J_{${row + 1},${c + 1}}`, `J[${row + 1},${c + 1}]`, x);
      }),
    );
  }
}
