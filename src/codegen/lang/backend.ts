/**
 * What every language's backend (c.ts, python.ts, matlab.ts, js.ts) shares: the files it
 * writes, the options, the one interface, and the header comment each file starts with
 * (robot, dynagen version, conventions, the parameter order, operation counts).
 */
import type { Node, OpCount } from '../dag';
import {
  CODE_NAMES,
  FUNCTION_INPUTS,
  FUNCTION_OUTPUTS,
  type FunctionName,
  type GeneratedFunctions,
} from '../functions';
import { straightLine, type Syntax } from '../straight-line';

/** One language: the files of the generated functions. */
export interface LanguageBackend {
  files(g: GeneratedFunctions, o: CodeOptions): GeneratedFile[];
}

export interface GeneratedFile {
  readonly name: string;
  readonly content: string;
}

export interface CodeOptions {
  /** identifier prefix (C, MATLAB) or module name */
  readonly name: string;
  readonly robotName: string;
  readonly version: string;
  readonly functions: readonly FunctionName[];
  /** C only: a header and a source file instead of one self-contained .c */
  readonly split?: boolean;
  /** C and C++: when and how a large function is written in parts (parts.ts) */
  readonly parts?: { readonly from: number; readonly size: number; readonly stack?: number };
  /** the operation counts of `functions` (functionCounts), for each file's header */
  readonly counts: Readonly<Record<string, OpCount>>;
}

/** A double literal that reads back as the same double in all four languages. */
export function literal(x: number): string {
  const s = String(x);
  return /[.eE]/.test(s) || !/^-?\d+$/.test(s) ? s : `${s}.0`;
}

export const SIGNATURE_DOC: Record<FunctionName, string> = {
  tau: 'inverse dynamics: tau = M(q) qdd + C(q, qd) qd + G(q) + F(qd)',
  M: 'inertia matrix M(q), n x n, actuator inertias on the diagonal',
  G: 'gravity vector G(q) (the torque that holds the arm still)',
  Cqd: 'Coriolis and centrifugal vector C(q, qd) qd',
  C: 'Coriolis matrix C(q, qd), n x n, from the Christoffel symbols (Mdot - 2C skew-symmetric)',
  fd: 'forward dynamics: qdd = M(q)^-1 (tau - C(q, qd) qd - G(q) - F(qd)), by an LDL^T solve',
  dtau: 'derivatives of inverse dynamics: dtau_dq = dtau/dq and dtau_dqd = dtau/dqd, n x n each (dtau/dqdd is M; the Coulomb term Fc sgn(qd) counts as constant: its derivative away from qd = 0)',
  dfd: 'derivatives of forward dynamics at qdd = fd(q, qd, tau): dqdd_dq, dqdd_dqd and Minv = M(q)^-1 = dqdd/dtau, n x n each (dqdd/dx = -Minv dtau/dx)',
};

/** One output array of a generated function: a vector, or a matrix (M, C: n × n; J: 6 × n). */
export interface UnitOutput {
  readonly name: string;
  readonly roots: readonly Node[];
  /** a matrix, rows × cols, row-major (a vector: rows entries, cols 1) */
  readonly matrix: boolean;
  readonly rows: number;
  readonly cols: number;
}

/** One generated function: its name, arguments (input arrays), outputs and expressions. */
export interface Unit {
  readonly name: string;
  readonly args: readonly string[];
  /** the length of each argument that is not n long (p: np, ps: nps, w: 6 per frame) */
  readonly sizes: Readonly<Record<string, number>>;
  /** one or more (dtau: ∂τ/∂q and ∂τ/∂q̇) */
  readonly outs: readonly UnitOutput[];
  /** every output's expressions, one output after the other */
  readonly roots: readonly Node[];
  readonly doc: string;
  /**
   * Pivots to check after the outputs (frame-functions.ts: Λ's LDLᵀ): below SINGULAR_PIVOT
   * of the largest, or not finite, the function refuses, saying `message` (%g: the smallest).
   */
  readonly check?: { readonly roots: readonly Node[]; readonly message: string };
}

/** An argument's length: n (q, qd, qdd, tau), np (p), nps (ps), or its own (w). */
export function argSize(g: GeneratedFunctions, u: Unit, a: string): number {
  if (a === 'p') return g.params.length;
  if (a === 'ps') return g.robot.params.length;
  return u.sizes[a] ?? g.n;
}

/** Result k of a unit's roots: its output and its index there. */
export function outputOf(u: Unit, k: number): { out: UnitOutput; index: number } {
  let index = k;
  for (const out of u.outs) {
    if (index < out.roots.length) return { out, index };
    index -= out.roots.length;
  }
  throw new RangeError(`result ${k} of ${u.name} has no output`);
}

export const GROUPED_DOC =
  'the grouped parameters p (the other functions take these) from the robot parameters ps';

export function units(g: GeneratedFunctions, functions: readonly FunctionName[]): Unit[] {
  const list: Unit[] = functions.map((f) => {
    const roots = g.outputs[f];
    let at = 0;
    const outs = FUNCTION_OUTPUTS[f].map((o): UnitOutput => {
      const size = o.matrix ? g.n * g.n : g.n;
      const part = {
        name: o.name,
        matrix: o.matrix,
        rows: g.n,
        cols: o.matrix ? g.n : 1,
        roots: roots.slice(at, at + size),
      };
      at += size;
      return part;
    });
    if (at !== roots.length) throw new RangeError(`${f}: ${roots.length} results, ${at} expected`);
    return {
      name: CODE_NAMES[f],
      args: [...FUNCTION_INPUTS[f], 'p'],
      sizes: (g.nq !== undefined && FUNCTION_INPUTS[f].includes('q') ? { q: g.nq } : {}) as Record<
        string,
        number
      >,
      outs,
      roots,
      doc: SIGNATURE_DOC[f],
    };
  });
  for (const x of g.extra ?? [])
    list.push({
      name: x.name,
      args: x.args,
      sizes: x.sizes,
      outs: x.outs,
      roots: x.outs.flatMap((o) => o.roots),
      doc: x.doc,
      ...(x.check ? { check: x.check } : {}),
    });
  if (g.grouping)
    list.push({
      name: 'grouped',
      args: ['ps'],
      sizes: {},
      outs: [{ name: 'p', roots: g.grouping.p, matrix: false, rows: g.grouping.p.length, cols: 1 }],
      roots: g.grouping.p,
      doc: GROUPED_DOC,
    });
  return list;
}

/** The unit's expressions and its check's, as one straight line, split back apart. */
export function unitLines(
  u: Unit,
  syntax: Syntax,
): { temps: readonly (readonly [string, string])[]; results: string[]; checks: string[] } {
  const { temps, results } = straightLine([...u.roots, ...(u.check?.roots ?? [])], syntax);
  return {
    temps,
    results: results.slice(0, u.roots.length),
    checks: results.slice(u.roots.length),
  };
}

/** `text` in lines of at most `width` characters, broken at spaces. */
export function wrapWords(text: string, width = 86): string[] {
  const lines: string[] = [];
  let line = '';
  for (const word of text.split(' ')) {
    if (line && line.length + 1 + word.length > width) {
      lines.push(line);
      line = `  ${word}`;
    } else line = line ? `${line} ${word}` : word;
  }
  lines.push(line);
  return lines;
}

export function header(g: GeneratedFunctions, o: CodeOptions, comment: string): string {
  const names = [
    ...o.functions,
    ...(g.extra ?? []).map((x) => x.name),
    ...(g.grouping ? ['grouped'] : []),
  ];
  const counts = names.map((f) => {
    const c = o.counts[f]!;
    const label = f in CODE_NAMES ? CODE_NAMES[f as FunctionName] : f;
    return `  ${label.padEnd(4)} ${c.mul} multiplications, ${c.add} additions, ${c.trig} sin/cos${c.sqrt ? `, ${c.sqrt} sqrt` : ''}`;
  });
  const list = (v: string, names: readonly string[]) =>
    names.map((s, i) => `${v}[${i}] = ${s}`).join(', ');
  const params = g.params;
  const grouped = g.grouping
    ? [
        ...wrapWords(
          g.grouping.kind === 'base'
            ? "p holds the base parameters of dynagen identify (the fewest combinations of the standard parameters that tau depends on; Khalil's modified DH frames; suffix R: grouped). grouped(ps) computes them from the robot's own parameters, or give fitted values:"
            : "p holds grouped inertial parameters (Khalil & Kleinfinger 1987): each link's mass M, first moments MX MY MZ and inertia tensor XX XY XZ YY YZ ZZ about the origin of its modified DH frame, with those that do not act on their own joint moved to the link before (suffix R). grouped(ps) computes p from the robot's own parameters:",
        ),
        ...wrapWords(list('ps', g.robot.params)),
      ]
    : [];
  const lines = [
    ...wrapWords(
      `${o.robotName || 'robot'}: equations of motion generated by dynagen ${o.version}`,
    ),
    ...(g.nq !== undefined
      ? wrapWords(
          `Floating base (Pinocchio's free-flyer): q = [x y z qx qy qz qw, the ${g.n - 6} joints] (${g.nq} values: the base origin in the world, its orientation as a unit quaternion); qd, qdd, tau and the matrices' sides are 6 + ${g.n - 6} = ${g.n} (the base's velocity v and angular velocity w in its own axes, then the joints); tau's first six are the wrench [f; m] the base needs (0 when it floats), base axes.`,
        )
      : []),
    ...(g.coupled
      ? wrapWords(
          `Coupled joints: q, qd, qdd and tau are the ${g.n} independent coordinates y (${g.coupled}); every function is the tree's at q = G y + q0, projected (tau_y = G^T tau, M_y = G^T M G).`,
        )
      : []),
    `${g.n} ${g.nq !== undefined ? 'velocity coordinates' : g.coupled ? 'coordinates' : 'joints'}. Conventions: tau = M(q) qdd + C(q, qd) qd + G(q) + F(qd); M includes the`,
    'actuator inertias; G is the torque that holds the arm still; F = Fv qd + Fc sgn(qd) is the',
    "joints' friction (sgn 0 = 0); SI units; joint i is index i-1",
    '(MATLAB: i). Matrices are row-major (C, JavaScript) or n x n (Python lists of rows, MATLAB).',
    ...(params.length > 0
      ? wrapWords(`Parameters p, in this order: ${list('p', params)}`)
      : ['The robot is numeric: its numbers are in the code and p is not read (may be empty).']),
    ...grouped,
    'Operation counts (every * and / a multiplication, every binary + and - an addition):',
    ...counts,
  ];
  return lines.map((l) => (comment + ' ' + l).trimEnd()).join('\n');
}

export const zeroBased = (call: (fn: string, a: string) => string): Syntax => ({
  input: (a, i) => `${a}[${i}]`,
  constant: literal,
  call: (fn, a) => call(fn, a),
  temp: (k) => `t${k}`,
});
