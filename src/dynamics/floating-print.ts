/**
 * A floating robot's closed form as plain text and as a LaTeX document (issue 32): what
 * `dynagen derive` prints for `"base": "floating"` and the page copies. The equations first,
 * then M in blocks (the base's: the whole robot as one rigid body about the base origin; the
 * coupling; the joints' D), C ν, G, the joints' Christoffel symbols and the transforms.
 */
import {
  documentEntry,
  DOCUMENT_PREAMBLE,
  escapeTextMode,
  framesLatex,
  frictionAndTransforms,
} from './latex-document';
import type { Printed } from './present';
import { conventionText, type DerivationReport } from './report';
import type { FloatingReport, RowBound } from './floating-report';
import { droppedNote } from './text-report';

const g3 = (x: number) => Number(x.toPrecision(3)).toString();

/** `   # 4 terms dropped, |error| <= 0.2*|nud|_1 + 0.01*|nu|_1^2` after a filtered row. */
export function rowNote(b: RowBound | undefined): string {
  if (!b || b.accel + b.rate + b.gravity === 0) return '';
  const parts = [
    ...(b.accel > 0 ? [`${g3(b.accel)}*|nud|_1`] : []),
    ...(b.rate > 0 ? [`${g3(b.rate)}*|nu|_1^2`] : []),
    ...(b.gravity > 0 ? [`${g3(b.gravity)}*|g|_1`] : []),
  ];
  const what = b.dropped === 0 ? 'rounded' : `${b.dropped} term${b.dropped > 1 ? 's' : ''} dropped`;
  return `   # ${what}, |error| <= ${parts.join(' + ')}`;
}

const AXES = ['x', 'y', 'z'];

/** Row a's subscript: f_x … n_z for the base's six, the joint's number after them. */
export function rowSub(f: FloatingReport, a: number, latex: boolean): string {
  if (a >= 6) return `${a - 5}`;
  return latex ? f.rows[a]!.latex : f.rows[a]!.text;
}
/** The base's six rows of M_bj (its velocities): text and LaTeX. */
export const BASE_ROWS = ['v_x', 'v_y', 'v_z', 'w_x', 'w_y', 'w_z'];
export const BASE_ROWS_LATEX = ['v_x', 'v_y', 'v_z', '\\omega_x', '\\omega_y', '\\omega_z'];

/** What the symbols are: said once at the top of both formats. */
function conventions(f: FloatingReport, latex: boolean): string {
  const nu = latex
    ? "$\\nu = [v; \\omega; \\dot q]$ ($v$ the base origin's velocity and $\\omega$ the base's angular velocity, both in base axes; Pinocchio's free-flyer), $\\tau = [f; n; \\tau_q]$ (the wrench on the base about its origin, base axes; the joint forces)"
    : "nu = [v_x v_y v_z w_x w_y w_z qd1 ... qdn] (v the base origin's velocity and w the base's angular velocity, both in base axes: Pinocchio's free-flyer), tau = [f_x f_y f_z n_x n_y n_z tau1 ... taun] (the wrench on the base about its origin, base axes; the joint forces), dv_x ... the rates of nu";
  const g = f.gravity
    ? latex
      ? "; $g = (g_x, g_y, g_z)$ is gravity in base axes ($R^{\\mathsf T} g_{\\mathrm{world}}$, $R$ the base's orientation)"
      : "; g_x, g_y, g_z: gravity in base axes (R^T g_world, R the base's orientation)"
    : '; zero gravity';
  return nu + g;
}

export function floatingText(r: DerivationReport): string {
  const f = r.floating!;
  const n = r.n;
  const lines: string[] = [];
  lines.push(
    `# ${r.name || 'robot'}: ${n} joints (${r.jointTypes}) on a floating base, ${conventionText(r.convention)}, inertia about the ${r.inertiaFrame}`,
    `# tau = M(q) nud + C(q, nu) nu + G(q, g)${r.friction ? ' + F(qd)' : ''}; ${conventions(f, false)}; route: Lagrange with the base's quasi-velocities (Euler-Poincare); ${r.terms} terms`,
  );
  const sig = f.significance;
  if (sig)
    lines.push(
      `# significance ${r.significance!.eps}: in every entry of M and every coefficient (a function of q) of C nu, G and tau, the terms below ${r.significance!.eps} of its largest magnitude over the joint ranges are dropped; "|error| <=" bounds the difference from the full model over the ranges; eval, simulate and codegen use the full model`,
    );
  lines.push('', '## Equations of motion');
  f.equations.forEach((e, a) =>
    lines.push(`${f.rows[a]!.text} = ${e.text}${rowNote(sig?.tau[a])}`),
  );
  lines.push(
    '',
    '## Inertia matrix M in blocks: [M_bb, M_bj; M_jb, D]',
    '### M_bb = [m E, -[h]x; [h]x, I_O]: the whole robot as one rigid body about the base origin (base axes)',
    `m = ${f.mass.text}`,
  );
  f.firstMoment.forEach((h, k) =>
    lines.push(`h_${AXES[k]} = ${h.text}${droppedNote(sig?.firstMoment[k])}`),
  );
  for (let r0 = 0; r0 < 3; r0++)
    for (let c = r0; c < 3; c++)
      lines.push(
        `I_O${AXES[r0]}${AXES[c]} = ${f.inertia[r0]![c]!.text}${droppedNote(sig?.inertia[r0]![c])}`,
      );
  lines.push(
    '',
    "### M_bj: the base's rows (v_x ... w_z) of joint j's column: the momentum of joint j's subtree moving with joint j, at the base origin",
  );
  f.coupling.forEach((row, b) =>
    row.forEach((x, j) => {
      if (x.text !== '0')
        lines.push(`M_${BASE_ROWS[b]},${j + 1} = ${x.text}${droppedNote(sig?.coupling[b]![j])}`);
    }),
  );
  lines.push('', "### D: the joints' block (the robot bolted at its base; upper triangle)");
  for (let i = 0; i < n; i++)
    for (let k = i; k < n; k++)
      lines.push(`D${i + 1}${k + 1} = ${r.D[i]![k]!.text}${droppedNote(r.significance?.D[i]![k])}`);
  lines.push('', '## C(q, nu) nu');
  f.Cv.forEach((x, a) => lines.push(`Cv_${rowSub(f, a, false)} = ${x.text}${rowNote(sig?.Cv[a])}`));
  lines.push('', '## Gravity vector G(q, g)');
  f.G.forEach((x, a) => lines.push(`G_${rowSub(f, a, false)} = ${x.text}${rowNote(sig?.G[a])}`));
  lines.push(
    '',
    "## The joints' Christoffel symbols c_ijk (the qd_j qd_k terms of C nu's joint rows; nonzero, j <= k)",
  );
  for (let i = 0; i < n; i++)
    for (let j = 0; j < n; j++)
      for (let k = j; k < n; k++) {
        const c = r.christoffel[i]![j]![k]!.text;
        if (c !== '0') lines.push(`c${i + 1}${j + 1}${k + 1} = ${c}`);
      }
  if (r.friction) {
    lines.push('', '## Friction F(qd) = Fv qd + Fc sign(qd)');
    r.friction.forEach((x, i) => lines.push(`F${i + 1} = ${x.text}`));
  }
  lines.push('', `## Transform T0${n} (rows; frame 0 is the base's)`);
  for (const row of r.T0[n - 1]!) lines.push(`[ ${row.map((x) => x.text).join(', ')} ]`);
  for (const fr of r.frames ?? []) {
    lines.push(
      '',
      `## Frame ${fr.name} (on ${fr.link === 0 ? 'the base' : `link ${fr.link}`}): pose T0F in the base frame (rows)`,
    );
    for (const row of fr.T) lines.push(`[ ${row.map((x) => x.text).join(', ')} ]`);
    lines.push(
      '',
      `## Frame ${fr.name}: the joints' columns of its Jacobian (base axes, about the frame's origin; rows vx vy vz wx wy wz; the base's six columns are [E, -[p]x; 0, E], p the frame's origin in the base frame)`,
    );
    for (const row of fr.J) lines.push(`[ ${row.map((x) => x.text).join(', ')} ]`);
  }
  return lines.join('\n') + '\n';
}

export function floatingLatex(r: DerivationReport): string {
  const f = r.floating!;
  const n = r.n;
  const out: string[] = [];
  const eq = (lhs: string, name: string, p: Printed) => out.push(documentEntry(lhs, name, p));
  const axisL = (k: number) => AXES[k]!;
  out.push(
    ...DOCUMENT_PREAMBLE,
    `\\section*{${escapeTextMode(r.name || 'Robot')}: equations of motion on a floating base}`,
    `${n} joints (${r.jointTypes}) on a floating base, ${conventionText(r.convention)}, inertia about the ${r.inertiaFrame === 'com' ? 'centre of mass' : 'frame origin'}. $\\tau = M(q)\\dot\\nu + C(q,\\nu)\\nu + G(q, g)${r.friction ? ' + F(\\dot q)' : ''}$: Lagrange's equations with the base's velocity as a quasi-velocity (the Euler-Poincar\\'e equations of the base), ${conventions(f, true)}.`,
  );
  if (f.significance)
    out.push(
      `Printed with significance ${r.significance!.eps}: in every entry of $M$ and every coefficient (a function of $q$) of $C\\nu$, $G$ and $\\tau$, the terms below ${r.significance!.eps} of its largest magnitude over the joint ranges are dropped. Each entry's bound on what was dropped, over the joint ranges, is in the text and JSON formats (\\texttt{dynagen derive --significance}).`,
    );
  out.push('\\subsection*{Equations of motion}');
  f.equations.forEach((e, a) => eq(f.rows[a]!.latex, f.rows[a]!.text, e));
  out.push(
    '\\subsection*{Inertia matrix $M$ in blocks}',
    '$M = \\begin{bmatrix} M_{bb} & M_{bj} \\\\ M_{bj}^{\\mathsf T} & D \\end{bmatrix}$, $M_{bb} = \\begin{bmatrix} m E & -[h]_\\times \\\\ [h]_\\times & I_O \\end{bmatrix}$: the whole robot as one rigid body about the base origin (mass $m$, first moment $h = m c$, composite tensor $I_O$, base axes).',
  );
  eq('m', 'm', f.mass);
  f.firstMoment.forEach((h, k) => eq(`h_${axisL(k)}`, `h_${axisL(k)}`, h));
  for (let a = 0; a < 3; a++)
    for (let c = a; c < 3; c++)
      eq(`I_{O,${AXES[a]}${AXES[c]}}`, `I_O${AXES[a]}${AXES[c]}`, f.inertia[a]![c]!);
  out.push(
    "$M_{bj}$: the base's rows of joint $j$'s column, the momentum of joint $j$'s subtree moving with joint $j$, at the base origin (the entries not shown are 0).",
  );
  f.coupling.forEach((row, b) =>
    row.forEach((x, j) => {
      if (x.text !== '0') eq(`M_{${BASE_ROWS_LATEX[b]},${j + 1}}`, `M_${BASE_ROWS[b]},${j + 1}`, x);
    }),
  );
  out.push("$D$: the joints' block (the robot bolted at its base).");
  for (let i = 0; i < n; i++)
    for (let k = i; k < n; k++) eq(`D_{${i + 1}${k + 1}}`, `D${i + 1}${k + 1}`, r.D[i]![k]!);
  out.push('\\subsection*{$C(q, \\nu)\\,\\nu$}');
  f.Cv.forEach((x, a) => eq(`(C\\nu)_{${rowSub(f, a, true)}}`, `Cv_${rowSub(f, a, false)}`, x));
  out.push('\\subsection*{Gravity vector $G(q, g)$}');
  f.G.forEach((x, a) => eq(`G_{${rowSub(f, a, true)}}`, `G_${rowSub(f, a, false)}`, x));
  frictionAndTransforms(r, out, eq, "\\subsection*{Transforms $T_{0i}$ (frame 0 is the base's)}");
  framesLatex(
    r,
    out,
    eq,
    "; its columns are the joints', the base's six being $[E, -[p]_\\times; 0, E]$, $p$ the frame's origin in the base frame",
  );
  out.push('\\end{document}', '');
  return out.join('\n');
}
