/**
 * A standalone LaTeX document of a derivation (breqn's dmath* breaks long equations),
 * as downloaded from the page and printed by `dynagen derive --format latex`.
 */
import type { DerivationReport } from './report';

function escapeTextMode(s: string): string {
  return s.replace(/[\\{}$&#^_%~]/g, (c) => `\\${c === '\\' ? 'textbackslash{}' : c}`);
}

export function latexDocument(r: DerivationReport): string {
  const out: string[] = [];
  const eq = (lhs: string, rhs: string) =>
    out.push(`\\begin{dmath*}\n${lhs} = ${rhs}\n\\end{dmath*}`);
  out.push(
    '\\documentclass{article}',
    '\\usepackage{amsmath}',
    '\\usepackage{breqn}',
    '\\usepackage[margin=2cm]{geometry}',
    '\\begin{document}',
    `\\section*{${escapeTextMode(r.name || 'Robot')}: equations of motion}`,
    `${r.n} joints (${r.jointTypes}), ${r.convention} DH, inertia about the ${r.inertiaFrame === 'com' ? 'centre of mass' : 'frame origin'}, derived by the ${r.method} route.`,
    '$\\tau = D(q)\\ddot q + C(q,\\dot q)\\dot q + G(q)$; $S_i = \\sin q_i$, $C_i = \\cos q_i$.',
    '\\subsection*{Joint torques and forces}',
  );
  r.equations.forEach((e, i) => eq(`\\tau_{${i + 1}}`, e.latex));
  out.push('\\subsection*{Inertia matrix $D$}');
  for (let i = 0; i < r.n; i++)
    for (let k = i; k < r.n; k++) eq(`D_{${i + 1}${k + 1}}`, r.D[i]![k]!.latex);
  out.push('\\subsection*{Christoffel symbols $c_{ijk}$ (nonzero, $j \\le k$)}');
  for (let i = 0; i < r.n; i++) {
    for (let j = 0; j < r.n; j++) {
      for (let k = j; k < r.n; k++) {
        const c = r.christoffel[i]![j]![k]!;
        if (c.text !== '0') eq(`c_{${i + 1}${j + 1}${k + 1}}`, c.latex);
      }
    }
  }
  out.push('\\subsection*{Gravity vector $G$}');
  r.G.forEach((g, i) => eq(`G_{${i + 1}}`, g.latex));
  out.push('\\subsection*{Transforms $T_{0i}$}');
  r.T0.forEach((T, i) => {
    for (let row = 0; row < 3; row++) {
      for (let c = 0; c < 4; c++)
        eq(`\\left(T_{0${i + 1}}\\right)_{${row + 1}${c + 1}}`, T[row]![c]!.latex);
    }
  });
  out.push('\\end{document}', '');
  return out.join('\n');
}
