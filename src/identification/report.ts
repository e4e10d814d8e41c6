/**
 * The identification model printed: the standard parameters (with the robot's own values
 * where it has numbers), the base parameters as expressions of them in text and LaTeX with
 * their values, the nonzero entries of the base regressor Y_b, and the check of the count by
 * the numerical rank. What `dynagen identify` prints and the page's Identify panel shows.
 */
import { physicalIssues } from '../numeric/physical-consistency';
import { symbolLatex, type NameStyle } from '../cas/names';
import { tick, type RunControl } from '../dynamics/progress';
import { nameStyleFor, printPoly, type Printed } from '../dynamics/present';
import type { DeriveOptions } from '../dynamics/derive';
import { DOCUMENT_PREAMBLE, documentEntry, escapeTextMode } from '../dynamics/latex-document';
import type { RobotModel } from '../robot/types';
import { baseParameters, baseValues, type BaseParameters } from './base-params';
import { numericalRank } from './evaluate';
import { identificationModel, standardValues, type IdentificationOptions } from './standard-params';

export interface IdentificationReport {
  readonly name: string;
  readonly n: number;
  readonly friction: boolean;
  readonly standard: readonly { name: string; latex: string; value: number | null }[];
  readonly base: readonly {
    name: string;
    latex: string;
    expression: Printed;
    value: number | null;
  }[];
  /** n × B: Y_b's entries (text "0" where zero) */
  readonly Yb: readonly (readonly Printed[])[];
  /** the rank of Y_b stacked over random states: base.length, less one for each note */
  readonly rank: number;
  readonly notes: readonly string[];
  /** the robot is in the urdf convention: the parameters are in its joint frames */
  readonly jointFrames?: true;
}

export interface IdentifyOptions extends IdentificationOptions, DeriveOptions, RunControl {}

export function identify(
  model: RobotModel,
  options: IdentifyOptions = {},
): {
  b: BaseParameters;
  report: IdentificationReport;
} {
  const idm = identificationModel(model, options);
  const b = baseParameters(idm, options);
  const report = identificationReport(b, options);
  // inertials no body can have: the derivation runs, but values computed from them mislead
  const physical = physicalIssues(model).map(
    (x) =>
      `${x.message}; the standard values and the base values computed from them may be meaningless`,
  );
  return {
    b,
    report: physical.length === 0 ? report : { ...report, notes: [...report.notes, ...physical] },
  };
}

/** `XX2R` → `\mathrm{XX}_{2\mathrm{R}}`, `MY3` → `\mathrm{MY}_{3}` */
export function paramLatex(name: string): string {
  const m = /^([A-Z][A-Za-z]*?)(\d+)(R?)$/.exec(name);
  if (!m) return symbolLatex(name);
  return `\\mathrm{${m[1]}}_{${m[2]}${m[3] ? '\\mathrm{R}' : ''}}`;
}

export function identificationReport(
  b: BaseParameters,
  control?: RunControl,
): IdentificationReport {
  const style: NameStyle = b.derivation ? nameStyleFor(b.derivation) : { trig: 'short' };
  const std = standardValues(b.idm);
  const beta = std ? baseValues(b, std) : undefined;
  const n = b.idm.coupling?.m ?? b.idm.robot.model.links.length;
  const Yb = b.Yb.map((row, i) => {
    tick(control, 'simplification', i, n);
    return row.map((y) => (y.isZero() ? { text: '0', latex: '0' } : printPoly(y, style)));
  });
  return {
    name: b.idm.model.name,
    n,
    friction: b.idm.friction,
    standard: b.idm.params.map((p, k) => ({
      name: p.name,
      latex: paramLatex(p.name),
      value: std ? std[k]! : null,
    })),
    base: b.base.map((x, k) => {
      const e = printPoly(x.expression, style);
      return {
        name: x.name,
        latex: paramLatex(x.name),
        expression: { text: e.text, latex: standardLatex(e.latex, b) },
        value: beta ? beta[k]! : null,
      };
    }),
    Yb,
    rank: numericalRank(b),
    notes: b.notes,
    ...(b.idm.model.convention === 'urdf' ? { jointFrames: true as const } : {}),
  };
}

/** The standard parameters' names in LaTeX as paramLatex writes them (XX2 → \mathrm{XX}_{2}). */
function standardLatex(latex: string, b: BaseParameters): string {
  let out = latex;
  for (const p of b.idm.params) out = out.split(symbolLatex(p.name)).join(paramLatex(p.name));
  return out;
}

export function identificationText(r: IdentificationReport): string {
  const lines = [
    `# ${r.name || 'robot'}: ${r.standard.length} standard parameters, ${r.base.length} base parameters (numerical rank of Y_b: ${r.rank})`,
    r.jointFrames
      ? '# standard parameters per link j, in its joint frame (the urdf convention):'
      : "# standard parameters per link j, in Khalil's frames (modified DH; for a standard-DH robot, the frame of joint j):",
    '#   XXj XYj XZj YYj YZj ZZj tensor about O_j, MXj MYj MZj = m_j r_j, Mj mass, Iaj actuator' +
      (r.friction ? ', Fvj viscous, Fcj Coulomb friction' : ''),
    '',
    '## Base parameters (tau = Yb(q, qd, qdd) beta)',
    ...r.base.map(
      (b) => `${b.name} = ${b.expression.text}${b.value === null ? '' : `   [= ${fmt(b.value)}]`}`,
    ),
  ];
  if (r.notes.length > 0) lines.push('', ...r.notes.map((x) => `# note: ${x}`));
  lines.push('', '## Base regressor Yb (nonzero entries)');
  if (r.Yb.length === 0)
    lines.push(
      '# (the numeric route: Y_b is the numeric Newton-Euler regressor, columns of the base parameters; its closed form is not printed)',
    );
  r.Yb.forEach((row, i) =>
    row.forEach((y, k) => {
      if (y.text !== '0') lines.push(`Yb[${i + 1},${r.base[k]!.name}] = ${y.text}`);
    }),
  );
  lines.push('', '## Standard parameters from the robot file');
  for (const s of r.standard)
    lines.push(`${s.name} = ${s.value === null ? '(no number)' : fmt(s.value)}`);
  return lines.join('\n') + '\n';
}

export function identificationLatex(r: IdentificationReport): string {
  const where = 'dynagen identify --format json';
  const out = [
    ...DOCUMENT_PREAMBLE,
    `\\section*{${escapeTextMode(r.name || 'Robot')}: base parameters}`,
    `${r.standard.length} standard parameters, ${r.base.length} base parameters; $\\tau = Y_b(q, \\dot q, \\ddot q)\\,\\beta$.`,
    '\\subsection*{Base parameters $\\beta$}',
    ...r.base.map((b) => documentEntry(b.latex, b.name, b.expression, where)),
    '\\subsection*{Base regressor $Y_b$ (nonzero entries)}',
  ];
  r.Yb.forEach((row, i) =>
    row.forEach((y, k) => {
      const b = r.base[k]!;
      if (y.text !== '0')
        out.push(documentEntry(`Y_{${i + 1},${b.latex}}`, `Yb[${i + 1},${b.name}]`, y, where));
    }),
  );
  out.push('\\end{document}', '');
  return out.join('\n');
}

function fmt(x: number): string {
  return Number(x.toPrecision(12)).toString();
}
