/**
 * The compact form: the Newton-Euler recursion of τ (rne.ts) as a short list of named
 * quantities, for people. ω_i (w2x), ω̇_i (dw2x), v̇_i (dv2x: the acceleration of O_i with
 * gravity), F_i, N_i (the inertial force and moment of link i), f_i, n_i (the force and
 * moment on link i from link i−1) and the shared temporaries t_k, ending in τ_i. Where
 * the expanded equations are too large to read, this stays a few hundred lines.
 */
import { symbolLatex } from '../cas/names';
import type { RobotModel } from '../robot/types';
import { couplingOf } from '../model/coupling';
import { coupledCoordinatesText } from '../model/coupled-coordinates';
import type { Node } from './dag';
import { generatedFunctions, type GeneratedFunctions } from './functions';
import { straightLine, type Syntax } from './straight-line';

export interface CompactLine {
  readonly text: string;
  readonly latex: string;
}

const QUANTITY_LATEX: Record<string, string> = {
  w: '\\omega',
  dw: '\\dot{\\omega}',
  dv: '\\dot{v}',
  F: 'F',
  N: 'N',
  f: 'f',
  n: 'n',
};

function number(x: number): string {
  return String(x);
}

export function compactForm(model: RobotModel): CompactLine[] {
  return compactLines(generatedFunctions(model, ['tau'], { readable: true }));
}

/** The compact form of functions already built (τ among them). */
export function compactLines(g: GeneratedFunctions): CompactLine[] {
  const { dag } = g;
  const params = g.robot.params;
  const trigName = (node: Node): string | undefined =>
    (node.op === 'sin' || node.op === 'cos') && node.a.op === 'input' && node.a.array === 'q'
      ? `${node.op === 'sin' ? 'S' : 'C'}${node.a.index + 1}`
      : undefined;
  const keep = (node: Node) => dag.labels.has(node.id);
  const textName = (k: number, node: Node) => dag.labels.get(node.id) ?? trigName(node) ?? `t${k}`;
  const latexName = (k: number, node: Node) => {
    const label = dag.labels.get(node.id);
    if (label) {
      const m = /^([a-zA-Z]+?)(\d+)([xyz])$/.exec(label)!;
      return `${QUANTITY_LATEX[m[1]!] ?? m[1]}_{${m[2]},${m[3]}}`;
    }
    const t = trigName(node);
    return t ? `${t[0]}_{${t.slice(1)}}` : `t_{${k}}`;
  };
  const text: Syntax = {
    input: (a, i) => (a === 'p' ? params[i]! : `${a}${i + 1}`),
    constant: number,
    call: (fn, a) => `${fn}(${a})`,
    temp: textName,
    keep,
  };
  const latex: Syntax = {
    input: (a, i) =>
      a === 'p'
        ? symbolLatex(params[i]!)
        : a === 'q'
          ? `q_{${i + 1}}`
          : a === 'qd'
            ? `\\dot{q}_{${i + 1}}`
            : `\\ddot{q}_{${i + 1}}`,
    constant: number,
    call: (fn, a) =>
      fn === 'sqrt'
        ? `\\sqrt{${a}}`
        : fn === 'sign'
          ? `\\operatorname{sgn}(${a})`
          : `\\${fn}(${a})`,
    temp: latexName,
    keep,
    mul: (a, b) => `${a}\\,${b}`,
    div: (a, b) => `\\frac{${a}}{${b}}`,
  };
  const t = straightLine(g.outputs.tau, text);
  const l = straightLine(g.outputs.tau, latex);
  const fix = (s: string) => s.replace(/\(/g, '\\left(').replace(/\)/g, '\\right)');
  const lines: CompactLine[] = t.temps.map(([name, e], k) => ({
    text: `${name} = ${e}`,
    latex: `${l.temps[k]![0]} = ${fix(l.temps[k]![1])}`,
  }));
  t.results.forEach((e, i) =>
    lines.push({ text: `tau${i + 1} = ${e}`, latex: `\\tau_{${i + 1}} = ${fix(l.results[i]!)}` }),
  );
  return lines;
}

/** The compact form as a text listing with a header. */
export function compactText(model: RobotModel, lines: readonly CompactLine[]): string {
  return [
    `# ${model.name || 'robot'}: the Newton-Euler recursion of tau (dynagen compact form)`,
    '# w, dw: angular velocity and acceleration of link i; dv: acceleration of its origin',
    '# (gravity included); F, N: its inertial force and moment about its centre of mass;',
    '# f, n: force and moment on link i from link i-1; x, y, z: components in frame i;',
    '# S1, C1: sin(q1), cos(q1); t: shared subexpressions.',
    ...(model.base === 'floating'
      ? [
          '# Floating base: link 1 is the base (a free-flyer), q1..q7 its x y z qx qy qz qw, qd1..qd6',
          "# and qdd1..qdd6 its v and w in its axes, tau1..tau6 the wrench it needs; the robot's",
          '# joint k is link k + 1, at q(7+k), qd(6+k) and tau(6+k).',
        ]
      : []),
    ...coupledHeader(model),
    ...lines.map((x) => x.text),
    '',
  ].join('\n');
}

/** The compact form as a standalone LaTeX document (TeX breaks long lines). */
export function compactLatexDocument(model: RobotModel, lines: readonly CompactLine[]): string {
  const name = (model.name || 'Robot').replace(/[\\{}$&#^_%~]/g, '');
  return [
    '\\documentclass{article}',
    '\\usepackage{amsmath}',
    '\\usepackage[a4paper,margin=2cm]{geometry}',
    '\\setlength{\\parindent}{0pt}',
    '\\raggedright',
    '\\begin{document}',
    `\\section*{${name}: the Newton-Euler recursion of $\\tau$}`,
    '$\\omega_i, \\dot\\omega_i$: angular velocity and acceleration of link $i$; $\\dot v_i$: acceleration of its origin (gravity included); $F_i, N_i$: its inertial force and moment; $f_i, n_i$: force and moment on link $i$ from link $i-1$; components in frame $i$; $S_i = \\sin q_i$, $C_i = \\cos q_i$.',
    ...coupledHeader(model).map((x) =>
      x
        .replace(/^# /, '')
        .replace(/[\\{}$&#^_%~]/g, '')
        .replace(/ · /g, ' ')
        .replace(/…/g, '...'),
    ),
    '\\medskip',
    ...lines.map((x) => `\\par\\noindent\\hangindent=3em\\hangafter=1$${x.latex}$`),
    '\\end{document}',
    '',
  ].join('\n');
}

/**
 * Coupled joints (issue 33): the recursion's inputs q1 … qm are the independent coordinates
 * y, and the tree's joints follow from them (the first lines below).
 */
function coupledHeader(model: RobotModel): string[] {
  const c = couplingOf(model);
  if (!c) return [];
  return [
    `# Coupled: q1..q${c.m}, qd, qdd and tau are the independent coordinates y (${coupledCoordinatesText(model, c)}); the links' joints are at q = G y + q0.`,
  ];
}
