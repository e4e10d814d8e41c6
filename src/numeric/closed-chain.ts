/**
 * A closed chain in numbers (issue 33 part 2): the tree, the loops that close it
 * (algorithms/loop-constraints.ts) and the split of its joints into actuated ones q_a and
 * passive ones q_p ("actuated": false). The loops' rows Φ(q) = 0 fix the passive joints as
 * functions of the actuated ones:
 *
 *   geometry   Φ(q_a, q_p) = 0, solved for q_p by Newton's method, q_p ← q_p − J_p⁻¹ Φ
 *              (J_p: the passive joints' columns of J_c), from the last solution;
 *   velocity   J_a q̇_a + J_p q̇_p = 0:  q̇ = W q̇_a,  W = [I; −J_p⁻¹ J_a]  (W = ∂q/∂q_a);
 *   acceleration  q̈ = W q̈_a + w,  w = [0; −J_p⁻¹ γ],  γ = J̇_c q̇.
 *
 * Which rows are imposed is decided once, at the assembled q = 0: a loop's row that the
 * others imply (a planar four-bar's out-of-plane rows, a parallelogram's) is dropped and
 * said; the rest must be as many as the passive joints, and J_p invertible, else the loops
 * over-constrain the mechanism (they would hold the actuated joints: the rows are named) or
 * leave passive joints free (named). The robot's q = 0 must be an assembled pose: frames
 * that do not meet there are refused, saying by how much (within 10⁻⁴ of the robot's size,
 * rounding such as π/2 written 1.5708, Newton closes the loop exactly). Khalil & Dombre
 * (2002) ch. 7 (active, passive and cut joints); Featherstone (2008) ch. 8.
 */
import {
  motionsWithoutAcceleration,
  treeKinematics,
  type TreeKinematics,
} from '../algorithms/frame-kinematics';
import {
  LOOP_ROWS,
  loopDrift,
  loopJacobian,
  loopResidual,
  type LoopOnTree,
} from '../algorithms/loop-constraints';
import type { NewtonEulerLink } from '../algorithms/newton-euler';
import { RobotConfigError, type RobotModel } from '../robot/types';
import { numberField } from '../spatial/field';
import { resolveFrame } from './frames';
import { independentRows, luFactor, luSolve, type LU } from './lu';
import { linksOf } from './newton-euler';
import { numericRobot, type NumericRobot } from './numeric-robot';
import { closedFormPose, fourBar, type ClosedForm } from './closed-chain-geometry';

/** A loop the actuated joints' values cannot close (out of reach, or a singular pose). */
export class LoopClosureError extends Error {
  override readonly name = 'LoopClosureError';
}

/** A constraint row: loop `loop`'s row `row` (LOOP_ROWS). */
export interface LoopRow {
  readonly loop: number;
  readonly row: number;
}

export interface ClosedChain {
  readonly model: RobotModel;
  readonly robot: NumericRobot;
  readonly links: readonly NewtonEulerLink<number>[];
  /** the tree's joints */
  readonly n: number;
  readonly active: readonly number[];
  readonly passive: readonly number[];
  readonly loops: readonly LoopOnTree<number>[];
  /** the rows imposed (independent at the assembled q = 0), as many as the passive joints */
  readonly rows: readonly LoopRow[];
  /** the robot's size (m): the farthest joint or frame from the base at q = 0, at least 1 mm */
  readonly scale: number;
  /** the assembled pose at q_a = 0 (q = 0 closed by Newton) */
  readonly reference: readonly number[];
  /** what the user should know: the rows dropped as implied by the others */
  readonly notes: readonly string[];
  /** the passive joints in closed form, where the loops allow it (closed-chain-geometry.ts) */
  readonly closedForm?: ClosedForm;
}

/** How far from closed a loop may be at q = 0, relative to the robot's size (and in rad). */
export const ASSEMBLY_TOLERANCE = 1e-4;
/**
 * Newton stops when every row is within this of 0 (× the size for the linear rows), or when a
 * step no longer makes it smaller (round-off's floor); it fails above CLOSURE_FAILURE.
 */
export const CLOSURE_TOLERANCE = 1e-15;
export const CLOSURE_FAILURE = 1e-11;

/**
 * An imposed row's value per unit of the robot's size where the row is linear (a gap, m),
 * as it is where it is angular: what J_p's factor, Newton's closure error and λ from that
 * factor are measured in.
 */
export const perSize = (chain: Pick<ClosedChain, 'rows' | 'scale'>, i: number, x: number) =>
  chain.rows[i]!.row < 3 ? x / chain.scale : x;

/** A loop's closure in its residual's rows from `at`: gap (m) and, for 6D, turn (rad). */
export function closure(
  type: LoopOnTree<number>['type'],
  e: ArrayLike<number>,
  at = 0,
): { position: number; angle: number } {
  return {
    position: Math.hypot(e[at]!, e[at + 1]!, e[at + 2]!),
    angle:
      type === '6D' ? Math.asin(Math.min(1, Math.hypot(e[at + 3]!, e[at + 4]!, e[at + 5]!))) : 0,
  };
}

const rowName = (chain: Pick<ClosedChain, 'model' | 'loops'>, r: LoopRow) =>
  `loop "${chain.model.loops![r.loop]!.name}" row ${LOOP_ROWS[chain.loops[r.loop]!.type][r.row]}`;

/** The robot's closed chain, or undefined when it has no loops. Throws RobotConfigError. */
export function closedChainOf(model: RobotModel, given?: NumericRobot): ClosedChain | undefined {
  if (!model.loops || model.loops.length === 0) return undefined;
  const refuse = (message: string, path = 'loops'): never => {
    throw new RobotConfigError([{ path, message }]);
  };
  if (model.base === 'floating')
    refuse('closed loops on a floating base are not written yet (a fixed base is)');
  if (model.coupling || model.links.some((l) => l.mimic))
    refuse('closed loops together with coupled joints ("mimic", "coupling") are not written yet');
  const robot = given ?? numericRobot(model);
  const links = linksOf(robot);
  const n = links.length;
  const loops = model.loops.map((l): LoopOnTree<number> => ({
    a: resolveFrame(model, l.frames[0]),
    b: resolveFrame(model, l.frames[1]),
    type: l.type,
  }));
  const active = model.links.flatMap((l, i) => (l.actuated === false ? [] : [i]));
  const passive = model.links.flatMap((l, i) => (l.actuated === false ? [i] : []));
  const zero = new Array<number>(n).fill(0);
  const kin0 = treeKinematics(numberField, links, zero);
  const scale = Math.max(
    1e-3,
    ...kin0.poses.map((p) => Math.hypot(...p.p)),
    ...loops.flatMap((l) => [l.a, l.b].map((f) => Math.hypot(...f.placement.p))),
  );
  // the loops must meet at q = 0
  loops.forEach((loop, k) => {
    const { position: gap, angle: turn } = closure(
      loop.type,
      loopResidual(numberField, kin0, loop),
    );
    if (gap > ASSEMBLY_TOLERANCE * scale || turn > ASSEMBLY_TOLERANCE) {
      const [f1, f2] = model.loops![k]!.frames;
      refuse(
        `loop "${model.loops![k]!.name}": frames "${f1}" and "${f2}" do not meet at q = 0: ${formatLength(gap)} apart${turn > ASSEMBLY_TOLERANCE ? ` and turned ${((turn * 180) / Math.PI).toPrecision(3)}° from each other` : ''}. Give the robot's links so that q = 0 is an assembled pose`,
        `loops[${k}].frames`,
      );
    }
  });
  // the rows imposed: those independent at q = 0 (the linear rows per unit of size)
  const all = loops.flatMap((loop, k) =>
    loopJacobian(numberField, kin0, loop).map((row, r) => ({
      at: { loop: k, row: r },
      J: row.map((x) => (r < 3 ? x / scale : x)),
    })),
  );
  const keep = independentRows(all.map((x) => x.J));
  const kept = all.filter((_, i) => keep[i]);
  const rows = kept.map((x) => x.at);
  const dropped = all.filter((_, i) => !keep[i]).map((x) => x.at);
  const notes: string[] = [];
  if (dropped.length > 0)
    notes.push(
      `${dropped.map((r) => rowName({ model, loops }, r)).join(', ')}: implied by the other rows (a planar or spherical loop), not imposed twice`,
    );
  // as many rows as passive joints, and J_p invertible: q_a are the mechanism's coordinates
  const Jp = kept.map((x) => passive.map((j) => x.J[j]!));
  const rowsHeld = independentRows(Jp);
  const colsHeld = independentRows(passive.map((_, c) => Jp.map((row) => row[c]!)));
  const over = rows.filter((_, i) => !rowsHeld[i]);
  const free = passive.filter((_, c) => !colsHeld[c]);
  const problems: string[] = [];
  if (over.length > 0)
    problems.push(
      `the loops over-constrain the mechanism: ${over.map((r) => rowName({ model, loops }, r)).join(', ')} would hold the actuated joints (the passive joints cannot follow them there): mark ${over.length === 1 ? 'one more joint' : `${over.length} more joints`} "actuated": false, or make a loop "3D"`,
    );
  if (free.length > 0)
    problems.push(
      `the loops do not hold passive ${free.length === 1 ? 'joint' : 'joints'} ${free.map((j) => jointName(model, j)).join(', ')}: ${free.length === 1 ? 'it moves' : 'they move'} freely (mark ${free.length === 1 ? 'it' : 'them'} actuated, or close ${free.length === 1 ? 'it' : 'them'} in a loop)`,
    );
  if (problems.length > 0) refuse(problems.join('; '));
  const chain: ClosedChain = {
    model,
    robot,
    links,
    n,
    active,
    passive,
    loops,
    rows,
    scale,
    reference: zero,
    notes,
  };
  let reference: number[];
  try {
    reference = assemble(chain, new Array<number>(active.length).fill(0), zero);
  } catch (e) {
    if (e instanceof LoopClosureError) refuse(`at q = 0: ${e.message}`);
    throw e;
  }
  const assembled = { ...chain, reference };
  const closedForm = linearForm(assembled) ?? fourBar(assembled);
  if (!closedForm) return assembled;
  return {
    ...assembled,
    closedForm,
    notes: [...notes, closedFormNote(assembled, closedForm)],
  };
}

/**
 * q = q₀ + W q_a exactly (a parallelogram), where W at q = 0 and the assembled poses at a
 * few q_a (by Newton, from q = 0) agree with that map to 1e-10; else undefined.
 */
function linearForm(chain: ClosedChain): ClosedForm | undefined {
  const na = chain.active.length;
  let W: number[][];
  try {
    W = velocityMap(chain, loopsAt(chain, chain.reference)).W;
  } catch {
    return undefined;
  }
  const q0 = chain.reference.map(
    (x, j) => x - W[j]!.reduce((s, w, i) => s + w * chain.reference[chain.active[i]!]!, 0),
  );
  for (const k of [1, 2, 3]) {
    const qa = Array.from({ length: na }, (_, i) => 0.2 * Math.sin(1.3 * k + 0.7 * i + 0.4));
    try {
      const q = assemble(chain, qa);
      const Wq = velocityMap(chain, loopsAt(chain, q)).W;
      for (let j = 0; j < chain.n; j++) {
        const affine = W[j]!.reduce((s, w, i) => s + w * qa[i]!, q0[j]!);
        if (Math.abs(q[j]! - affine) > 1e-10) return undefined;
        if (Wq[j]!.some((w, i) => Math.abs(w - W[j]![i]!) > 1e-10)) return undefined;
      }
    } catch {
      return undefined;
    }
  }
  // (round-off: the entries of a parallelogram's W are ±1 and 0)
  const clean = (x: number) => (Math.abs(x - Math.round(x)) < 1e-12 ? Math.round(x) : x);
  return { kind: 'linear', q0: q0.map(clean), W: W.map((row) => row.map(clean)) };
}

function closedFormNote(chain: ClosedChain, form: ClosedForm): string {
  const name = (j: number) => chain.model.links[j]!.name ?? `q${j + 1}`;
  if (form.kind === 'four-bar')
    return `loop "${chain.model.loops![0]!.name}" is a planar four-bar: its passive joints by the cosine rule`;
  const term = (w: number, j: number, first: boolean) => {
    const sign = w < 0 ? (first ? '-' : ' - ') : first ? '' : ' + ';
    const a = Math.abs(w);
    return `${sign}${a === 1 ? '' : `${Number(a.toPrecision(12))}*`}${name(j)}`;
  };
  const relations = chain.passive.map((j) => {
    const parts = form.W[j]!.flatMap((w, i) => (w === 0 ? [] : [[w, chain.active[i]!] as const]));
    const text = parts.map(([w, a], k) => term(w, a, k === 0)).join('') || '0';
    const o = form.q0[j]!;
    return `${name(j)} = ${text}${o ? ` ${o < 0 ? '-' : '+'} ${Number(Math.abs(o).toPrecision(12))}` : ''}`;
  });
  return `the loops make the passive joints linear in the actuated ones (a parallelogram): ${relations.join(', ')}; solved in closed form`;
}

function jointName(model: RobotModel, j: number): string {
  const name = model.links[j]!.name;
  return name ? `"${name}" (joint ${j + 1})` : `joint ${j + 1}`;
}

function formatLength(m: number): string {
  return m >= 1e-4 ? `${Number((m * 1000).toPrecision(3))} mm` : `${m.toExponential(2)} m`;
}

/** The loops at q: the tree's kinematics, every row's residual, and the imposed rows' Φ, J_c. */
export interface LoopsAt {
  readonly kin: TreeKinematics<number>;
  /** every row of every loop (dropped ones too), as LOOP_ROWS */
  readonly residual: readonly (readonly number[])[];
  /** the imposed rows (J empty when not asked for) */
  readonly phi: number[];
  readonly J: number[][];
}

export function loopsAt(chain: ClosedChain, q: ArrayLike<number>, jacobian = true): LoopsAt {
  const kin = treeKinematics(numberField, chain.links, q);
  const residual = chain.loops.map((l) => loopResidual(numberField, kin, l));
  const jac = new Map<number, number[][]>();
  const J = jacobian
    ? chain.rows.map((r) => {
        let rows = jac.get(r.loop);
        if (!rows) jac.set(r.loop, (rows = loopJacobian(numberField, kin, chain.loops[r.loop]!)));
        return rows[r.row]!;
      })
    : [];
  return { kin, residual, phi: chain.rows.map((r) => residual[r.loop]![r.row]!), J };
}

/** γ = J̇_c q̇ on the imposed rows. */
export function loopDriftAt(chain: ClosedChain, at: LoopsAt, qd: ArrayLike<number>): number[] {
  const motions = motionsWithoutAcceleration(numberField, at.kin, qd);
  const drift = new Map<number, number[]>();
  return chain.rows.map((r) => {
    let d = drift.get(r.loop);
    if (!d) drift.set(r.loop, (d = loopDrift(numberField, at.kin, motions, chain.loops[r.loop]!)));
    return d[r.row]!;
  });
}

/** J_p's factor at q (null where the mechanism is singular: a passive joint cannot follow). */
export function passiveFactor(chain: ClosedChain, J: readonly (readonly number[])[]): LU | null {
  const m = chain.passive.length;
  const Jp = new Float64Array(m * m);
  J.forEach((row, i) =>
    chain.passive.forEach((j, c) => (Jp[i * m + c] = perSize(chain, i, row[j]!))),
  );
  return luFactor(Jp, m, 1e-10);
}

/** Solves J_p x = b on the imposed rows (b in the rows' units). */
export function solvePassive(chain: ClosedChain, f: LU, b: readonly number[]): number[] {
  return luSolve(
    f,
    b.map((x, i) => perSize(chain, i, x)),
  );
}

/** The largest closure error of the loops at q: gap (m) and turn (rad), every row. */
export function loopError(
  chain: ClosedChain,
  q: ArrayLike<number>,
): { position: number; angle: number } {
  const at = loopsAt(chain, q, false);
  let position = 0;
  let angle = 0;
  at.residual.forEach((e, k) => {
    const c = closure(chain.loops[k]!.type, e);
    position = Math.max(position, c.position);
    angle = Math.max(angle, c.angle);
  });
  return { position, angle };
}

/**
 * What Newton's assembly evaluates: the imposed rows' Φ, with or without J_c (imposed rows ×
 * n), and every row's closure error. In numbers here (loopsAt); the generated kernel's
 * (closed-chain-kernel.ts) is the same on straight-line code.
 */
export interface LoopEvaluator {
  at(
    q: ArrayLike<number>,
    jacobian: boolean,
  ): { phi: readonly number[]; J: readonly (readonly number[])[] };
  error(q: ArrayLike<number>): { position: number; angle: number };
}

export const numericLoops = (chain: ClosedChain): LoopEvaluator => ({
  at: (q, jacobian) => loopsAt(chain, q, jacobian),
  error: (q) => loopError(chain, q),
});

/**
 * The tree's q with the actuated joints at q_a and the passive ones solved by Newton's method
 * from `guess` (a tree q: the last solution). Throws LoopClosureError when the loops cannot
 * close (the actuated joints put them out of reach, or the pose is singular).
 */
export function assemble(
  chain: ClosedChain,
  qa: ArrayLike<number>,
  guess: ArrayLike<number> = chain.reference,
  loops: LoopEvaluator = numericLoops(chain),
): number[] {
  // far from the guess: along the straight line in q_a, in steps of at most CONTINUATION_STEP
  // (rad, or of the robot's size for a prismatic joint), so that the pose follows the guess's
  // branch of the mechanism (a four-bar's crossed or open assembly) and its turns instead of
  // jumping, and a pose the mechanism cannot reach from there is an error
  const far = Math.max(
    0,
    ...chain.active.map(
      (j, i) =>
        Math.abs(qa[i]! - guess[j]!) / (chain.model.links[j]!.type === 'P' ? chain.scale : 1),
    ),
  );
  const steps = Math.min(1000, Math.ceil(far / CONTINUATION_STEP));
  let q = Array.from(guess);
  for (let k = 1; k <= steps || k === 1; k++) {
    const at =
      k >= steps ? qa : chain.active.map((j, i) => guess[j]! + ((qa[i]! - guess[j]!) * k) / steps);
    q = closeStep(chain, at, q, loops);
  }
  return q;
}

/**
 * One step of the assembly: in closed form where the loops allow it (checked by the residual;
 * a pose it cannot give, Newton's), else Newton's method from `guess`.
 */
function closeStep(
  chain: ClosedChain,
  qa: ArrayLike<number>,
  guess: ArrayLike<number>,
  loops: LoopEvaluator,
): number[] {
  if (chain.closedForm) {
    const q = closedFormPose(chain, chain.closedForm, qa, guess);
    if (q) {
      const e = loops.error(q);
      if (e.position <= CLOSURE_FAILURE * chain.scale && e.angle <= CLOSURE_FAILURE) return q;
    }
  }
  return closeLoops(chain, qa, guess, loops);
}

/** The largest step in the actuated joints that Newton takes at once (rad; × size for m). */
export const CONTINUATION_STEP = 0.1;

function closeLoops(
  chain: ClosedChain,
  qa: ArrayLike<number>,
  guess: ArrayLike<number>,
  loops: LoopEvaluator,
): number[] {
  const q = Array.from(guess);
  chain.active.forEach((j, i) => (q[j] = qa[i]!));
  const size = (phi: readonly number[]) =>
    Math.max(0, ...phi.map((x, i) => Math.abs(perSize(chain, i, x))));
  let phi = loops.at(q, false).phi;
  let err = size(phi);
  // Newton's method with J_p kept while it serves (the chord method: near the last pose it
  // converges in a few residuals), made afresh when a step gains less than a factor 4
  let f: LU | null = null;
  let fresh = false;
  for (let it = 0; it < 60 && err > CLOSURE_TOLERANCE; it++) {
    if (!f) {
      f = passiveFactor(chain, loops.at(q, true).J);
      fresh = true;
      if (!f)
        throw new LoopClosureError(
          `the passive joints cannot close the loops here (a singular pose; closure error ${err.toExponential(2)})`,
        );
    }
    const step = solvePassive(chain, f, phi);
    // the step, halved while it makes the closure error larger (far from the solution)
    let t = 1;
    let gained = 0;
    for (let k = 0; k < 12 && gained === 0; k++, t /= 2) {
      const trial = [...q];
      chain.passive.forEach((j, c) => (trial[j] = q[j]! - t * step[c]!));
      const next = loops.at(trial, false).phi;
      const e = size(next);
      if (e < err) {
        chain.passive.forEach((j) => (q[j] = trial[j]!));
        phi = next;
        gained = err / e;
        err = e;
      }
    }
    // no gain with a fresh J_p: round-off's floor (or no solution); a poor one: refresh J_p
    if (gained === 0 && fresh) break;
    if (gained < 4) f = null;
    fresh = false;
  }
  if (!(err <= CLOSURE_FAILURE))
    throw new LoopClosureError(
      `the loops cannot close at these actuated joints' values (closure error ${err.toExponential(2)} of the robot's size after Newton's method): out of the mechanism's reach`,
    );
  // the rows dropped as implied must hold too
  const e = loops.error(q);
  if (e.position > 1e-9 * chain.scale || e.angle > 1e-9)
    throw new LoopClosureError(
      `a row dropped as implied by the others at q = 0 does not hold here (gap ${formatLength(e.position)}, turn ${e.angle.toExponential(2)} rad): the loops' rows are independent here, so the mechanism is over-constrained`,
    );
  return q;
}

/** J_p's factor at q; where it is singular, a LoopClosureError saying so. */
export function followingFactor(chain: ClosedChain, J: readonly (readonly number[])[]): LU {
  const factor = passiveFactor(chain, J);
  if (!factor)
    throw new LoopClosureError(
      'the mechanism is at a singular pose: the passive joints cannot follow the actuated ones',
    );
  return factor;
}

/** W = ∂q/∂q_a (n × n_a, rows by joint) at q, and J_p's factor. Throws LoopClosureError. */
export function velocityMap(
  chain: ClosedChain,
  at: { readonly J: readonly (readonly number[])[] },
): { W: number[][]; factor: LU } {
  const factor = followingFactor(chain, at.J);
  const W = Array.from({ length: chain.n }, () => new Array<number>(chain.active.length).fill(0));
  chain.active.forEach((j, i) => {
    W[j]![i] = 1;
    const x = solvePassive(
      chain,
      factor,
      at.J.map((row) => -row[j]!),
    );
    chain.passive.forEach((p, c) => (W[p]![i] = x[c]!));
  });
  return { W, factor };
}

/** The tree's state (q, q̇, and q̈ when q̈_a is given) of the closed chain at (q_a, q̇_a, q̈_a). */
export function closedChainState(
  chain: ClosedChain,
  qa: ArrayLike<number>,
  qda: ArrayLike<number>,
  qdda?: ArrayLike<number>,
  guess?: ArrayLike<number>,
): { q: number[]; qd: number[]; qdd?: number[]; W: number[][]; factor: LU } {
  const q = assemble(chain, qa, guess);
  const at = loopsAt(chain, q);
  const { W, factor } = velocityMap(chain, at);
  const qd = W.map((row) => row.reduce((s, w, i) => s + w * qda[i]!, 0));
  if (!qdda) return { q, qd, W, factor };
  // q̈ = W q̈_a + w, w's passive part −J_p⁻¹ γ
  const w = solvePassive(chain, factor, loopDriftAt(chain, at, qd));
  const qdd = W.map((row) => row.reduce((s, x, i) => s + x * qdda[i]!, 0));
  chain.passive.forEach((p, c) => (qdd[p] = qdd[p]! - w[c]!));
  return { q, qd, qdd, W, factor };
}
