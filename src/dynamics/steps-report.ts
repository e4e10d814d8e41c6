/**
 * The derivation's steps printed (issue 24): every quantity of steps.ts as {text, latex},
 * in the paper's order. This object is `dynagen derive --format steps-json`; its schema is
 * docs/steps-json.md. Indices are 0-based (joint i is index i − 1); printed names are
 * 1-based (D12, U21, H123), as in the paper.
 */
import { refuseCoupled } from '../robot/coupling-support';
import { expanded, toLatex, toText } from '../cas/display';
import type { Poly } from '../cas/poly';
import { defaultFrameName } from '../robot/frame-names';
import { frameClosedForm, jacobianColumnSteps } from './frame-polys';
import type { NameStyle } from '../cas/names';
import { toPoly } from '../robot/to-poly';
import type { Param, RobotModel } from '../robot/types';
import type { Derivation } from './derive';
import {
  cachedPrinter,
  nameStyleFor,
  printEquation,
  printPolySpread,
  type Printed,
} from './present';
import { tick, type RunControl } from './progress';
import { NE_KEYS, newtonEulerSteps, type NewtonEulerLinkSteps } from './newton-euler-steps';
import { LagrangeEulerSteps, type Matrix4, type SumStep } from './steps';

export type PrintedMatrix = readonly (readonly Printed[])[];

export interface PrintedSum {
  readonly terms: readonly { readonly p: number; readonly entry: Printed }[];
  /** Ia_i, added on D's diagonal */
  readonly actuator?: Printed;
  readonly total: Printed;
}

/** One row of the problem's table: the joint's geometry as the file writes it. */
export interface GeometryRow {
  readonly type: 'R' | 'P';
  /** the parent link (0-based, −1 the base) when the robot is a tree */
  readonly parent?: number;
  /** DH: theta, d, a, alpha; urdf: xyz, rpy, axis (three each) */
  readonly cells: readonly Printed[];
}

export interface StepsReport {
  readonly name: string;
  readonly n: number;
  readonly convention: string;
  readonly inertiaFrame: string;
  /** the links whose U, D, H and G rows are given (all, unless one link was asked for) */
  readonly links: readonly number[];
  /** step 1: the inputs */
  readonly inputs: {
    readonly columns: readonly string[];
    readonly geometry: readonly GeometryRow[];
    readonly mass: readonly Printed[];
    /** r_i = [x y z 1]ᵀ in frame i (2.10) */
    readonly r: readonly (readonly Printed[])[];
    /** the inertia tensor as the file gives it (about the centre of mass, or the frame origin: `inertiaFrame`), frame i's axes */
    readonly inertia: readonly PrintedMatrix[];
    /** G_r = [g 0]ᵀ (2.11) */
    readonly Gr: readonly Printed[];
    readonly Ia: readonly Printed[];
  };
  /** step 2: ⁱ⁻¹A_i (2.1) and ⁰T_i (2.2) */
  readonly A: readonly PrintedMatrix[];
  readonly T: readonly PrintedMatrix[];
  /** J_i (2.9) */
  readonly J: readonly PrintedMatrix[];
  /** step 3: U[i][j] = ∂⁰T_i/∂q_j, null for j > i (and for links not asked for) */
  readonly U: readonly (readonly (PrintedMatrix | null)[] | null)[];
  /** U2[i][j][k] = ∂U_ij/∂q_k for j ≤ k ≤ i, else null */
  readonly U2: readonly (readonly (readonly (PrintedMatrix | null)[])[] | null)[];
  /** step 4: the sums (2.6), (2.7), (2.8); rows of links not asked for are null */
  readonly D: readonly (readonly PrintedSum[] | null)[];
  readonly H: readonly (readonly (readonly PrintedSum[])[] | null)[];
  readonly G: readonly (PrintedSum | null)[];
  /** step 5: F_i assembled as (2.5) */
  readonly F: readonly (Printed | null)[];
  /**
   * The Newton-Euler route (newton-euler-steps.ts), per link, each vector [x, y, z] in the
   * link's own frame: ω_i, ω̇_i, v̇_i, v̇_ci, F_i, N_i, then f_i, n_i and τ_i (= F_i)
   */
  readonly NE: readonly (NewtonEulerPrinted | null)[];
  /**
   * The tool's Jacobian (issue 31; frame-polys.ts): the frame (the robot's `tool`, its last
   * link's frame, or the one asked for), its origin p_F in the base frame, and for each joint
   * that moves it the axis z, a point p of it and the column [z × (p_F − p); z] or [z; 0]; J
   * whole (6 × n, rows vx vy vz wx wy wz, base axes about the frame's origin).
   */
  readonly frame: FrameStepsPrinted;
}

export interface FrameStepsPrinted {
  readonly name: string;
  /** the link it is fixed to, 0-based (−1: the base) */
  readonly link: number;
  readonly pF: readonly Printed[];
  readonly columns: readonly {
    readonly joint: number;
    readonly type: 'R' | 'P';
    /** the frame whose axis z is (1-based, 0 the base): z_{j−1} in standard DH */
    readonly frame: number;
    readonly z: readonly Printed[];
    readonly p: readonly Printed[];
    readonly column: readonly Printed[];
  }[];
  readonly J: PrintedMatrix;
}

/** One link's Newton-Euler vectors [x, y, z] and τ, printed. */
export type NewtonEulerPrinted = NewtonEulerLinkSteps<readonly Printed[], Printed>;

export interface StepsOptions extends RunControl {
  /** only this link's rows (0-based): the page offers robots of more than 4 joints per link */
  readonly link?: number;
  readonly maxTerms: number;
  /** the frame whose Jacobian the steps build (default: robot/frame-names.ts defaultFrameName) */
  readonly frame?: string;
}

const literal = (s: string): Printed => ({ text: s, latex: s });

/** A parameter as the file writes it, printed through its canonical polynomial. */
function printParam(p: Param, style: NameStyle): Printed {
  try {
    const e = expanded(toPoly(p.expr, 'exact'));
    return { text: toText(e, style), latex: toLatex(e, style) };
  } catch {
    return { text: p.source, latex: `\\text{${p.source.replace(/[\\{}$&#^_%~]/g, '')}}` };
  }
}

function geometry(model: RobotModel, style: NameStyle) {
  const tree = model.links.some((l, i) => (l.parent ?? i - 1) !== i - 1);
  const urdf = model.convention === 'urdf';
  const columns = urdf
    ? ['x', 'y', 'z', 'roll', 'pitch', 'yaw', 'axis x', 'axis y', 'axis z']
    : ['theta', 'd', 'a', 'alpha'];
  const geometry = model.links.map((l, i): GeometryRow => {
    const params = urdf
      ? [...l.origin!.xyz, ...l.origin!.rpy, ...l.origin!.axis]
      : [l.theta, l.d, l.a, l.alpha];
    // the joint variable in its cell: θ_i = q_i + θ0 (R), d_i = q_i + d0 (P)
    const moving = urdf ? -1 : l.type === 'R' ? 0 : 1;
    return {
      type: l.type,
      ...(tree ? { parent: l.parent ?? i - 1 } : {}),
      cells: params.map((p, k) => {
        const c = printParam(p, style);
        if (k !== moving) return c;
        const q = { text: `q${i + 1}`, latex: `q_{${i + 1}}` };
        return c.text === '0'
          ? q
          : { text: `${q.text} + ${c.text}`, latex: `${q.latex} + ${c.latex}` };
      }),
    };
  });
  return { columns, geometry };
}

/**
 * The steps of `d` (derived in joint coordinates), printed. Every entry is factored as the
 * Equations panel's are; the work is bounded by the term budget (steps.ts).
 */
export function buildStepsReport(d: Derivation, options: StepsOptions): StepsReport {
  if (d.coupled) refuseCoupled(d.robot.model, "the 1988 paper's steps");
  if (d.absolute)
    throw new Error('the steps follow the paper in joint coordinates: derive with coordinates q');
  const style = nameStyleFor(d);
  const pr = cachedPrinter(style);
  const matrix = (m: Matrix4): PrintedMatrix => m.map((row) => row.map(pr));
  const sum = (s: SumStep): PrintedSum => ({
    terms: s.terms.map((t) => ({ p: t.p, entry: pr(t.entry) })),
    ...(s.actuator ? { actuator: pr(s.actuator) } : {}),
    total: pr(s.total),
  });
  const n = d.n;
  const model = d.robot.model;
  const steps = new LagrangeEulerSteps(d, options.maxTerms);
  const links =
    options.link === undefined ? Array.from({ length: n }, (_, i) => i) : [options.link];
  const asked = new Set(links);
  const rows = <T>(f: (i: number) => T): (T | null)[] =>
    Array.from({ length: n }, (_, i) => {
      if (!asked.has(i)) return null;
      tick(options, 'simplification', i, n);
      return f(i);
    });
  const idx = Array.from({ length: n }, (_, i) => i);
  const robot = d.robot;
  return {
    name: model.name,
    n,
    convention: model.convention,
    inertiaFrame: model.inertiaFrame,
    links,
    inputs: {
      ...geometry(model, style),
      mass: robot.links.map((l) => pr(l.mass)),
      r: robot.links.map((l) => [...l.com.map(pr), literal('1')]),
      inertia: robot.links.map((l) =>
        (model.inertiaFrame === 'origin' ? l.inertiaOrigin : l.inertiaCom).map((row) =>
          row.map(pr),
        ),
      ),
      Gr: [...robot.gravity.map(pr), literal('0')],
      Ia: robot.links.map((l) => pr(l.Ia)),
    },
    A: idx.map((i) => matrix(steps.A(i))),
    T: idx.map((i) => matrix(steps.T(i))),
    J: idx.map((i) => matrix(steps.pseudoInertia(i))),
    U: rows((i) =>
      idx.map((j) => {
        const u = steps.U(i, j);
        return u ? matrix(u) : null;
      }),
    ),
    U2: rows((i) =>
      idx.map((j) =>
        idx.map((k) => {
          const u = steps.U2(i, j, k);
          return u ? matrix(u) : null;
        }),
      ),
    ),
    D: rows((i) => idx.map((k) => sum(steps.D(i, k)))),
    H: rows((i) => idx.map((k) => idx.map((m) => sum(steps.H(i, k, m))))),
    G: rows((i) => sum(steps.G(i))),
    F: rows((i) => printEquation(d, i, style)),
    frame: frameSteps(d, options.frame ?? defaultFrameName(model), style),
    NE: (() => {
      const ne = newtonEulerSteps(d);
      return rows((i) => {
        const x = ne[i]!;
        const vectors = Object.fromEntries(NE_KEYS.map((k) => [k, x[k].map(pr)]));
        return { ...vectors, tau: printEquation(d, i, style) } as NewtonEulerPrinted;
      });
    })(),
  };
}

/** The frame's Jacobian column by column, printed (a minus before a whole sum spread over it). */
function frameSteps(d: Derivation, name: string, style: NameStyle): FrameStepsPrinted {
  const f = frameClosedForm(d, name);
  const { pF, columns } = jacobianColumnSteps(d, f);
  const pr = (p: Poly) => printPolySpread(p, style);
  return {
    name,
    link: f.link,
    pF: pF.map(pr),
    columns: columns.map((c) => ({
      joint: c.joint,
      type: c.type,
      frame: c.frame,
      z: c.z.map(pr),
      p: c.p.map(pr),
      column: c.column.map(pr),
    })),
    J: f.J.map((row) => row.map(pr)),
  };
}

/** An entry's name as `dynagen check` takes it, 1-based: D12, H123, G1, U21, U211, A1, T1, J1. */
export function stepName(kind: string, ...ix: number[]): string {
  return `${kind}${ix.map((i) => i + 1).join('')}`;
}
