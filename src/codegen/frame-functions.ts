/**
 * Generated code for frames and forces from outside (issue 31 part 5): frame kinematics
 * (algorithms/frame-kinematics.ts) and the wrenches' joint forces (external-wrench.ts) on DAG
 * nodes, beside the dynamics of functions.ts. For each frame F asked for (`--frames`):
 *
 *   fk_F(q, p) → R (3 × 3, row-major), pos (3)                ⁰T_F
 *   jacobian_F(q, p) → J (6 × n)                               base axes, about F's origin
 *                                                              (LOCAL_WORLD_ALIGNED), [v; ω]
 *   drift_F(q, qd, p) → a (6)                                  J̇ q̇: F's classical
 *                                                              acceleration at q̈ = 0
 *   lambda_F(q, p) → Lambda (6 × 6)                            (J M⁻¹ Jᵀ)⁻¹, J in F's axes
 *   lambda_position_F(q, p) → LambdaPosition (3 × 3)           the same with the position rows
 *                                                              of the base-axes J
 * and once for the robot:
 *   com(q, p) → com (3), Jcom (3 × n)
 *   tau_ext(q, qd, qdd, w, p) → tau = M q̈ + C q̇ + G + F − Σ_F J_Fᵀ w_F
 *   fd_ext(q, qd, tau, w, p) → qdd: M q̈ = τ + Σ J_Fᵀ w_F − C q̇ − G − F
 *   tau_ext_derivatives, fd_ext_derivatives: dtau and dfd of these (∂(Jᵀw)/∂q included)
 * with w = [f_F1; m_F1; f_F2; …], 6 per frame, each in base axes about its frame's origin.
 *
 * Λ is solved by LDLᵀ (functions.ts's ldltFactor) twice: X = M⁻¹ Jᵀ, then A = J X and
 * Λ = A⁻¹. Where A is singular (a 3-joint leg's foot has no 6 × 6 Λ) a pivot of A's LDLᵀ is
 * ≈ 0: the units carry their pivots as a `check`, and each language's code refuses there
 * (Python, JavaScript, MATLAB: an error naming the frame and the smallest pivot; C, C++: the
 * return value −1 and NaN entries) instead of returning a matrix of garbage.
 */
import {
  centreOfMass,
  frameDrift,
  frameJacobian,
  framePose,
  motionsWithoutAcceleration,
  treeKinematics,
} from '../algorithms/frame-kinematics';
import { wrenchTorques } from '../algorithms/external-wrench';
import { centroidal } from '../algorithms/centroidal';
import { newtonEulerLinks } from '../algorithms/newton-euler';
import { coordinatesOf } from '../model/coordinates';
import { tangentConfiguration } from './tangent';
import { frameOnLink, type PlacedFrame } from '../model/frame-placement';
import { RobotConfigError, type RobotModel } from '../robot/types';
import type { Vec3 } from '../spatial/vec3';
import { rebuild, type Dag, type Node } from './dag';
import { configurationJacobians, fdDerivatives, ldltFactor } from './functions';
import { exprNode, type RobotNodes } from './robot-nodes';
import type { LoopFunctionName } from './loop-functions';
import type { ContactFunctionName } from './contact-functions';

export const FRAME_FUNCTION_NAMES = [
  'fk',
  'jacobian',
  'drift',
  'lambda',
  'com',
  'tau_ext',
  'fd_ext',
  'dtau_ext',
  'dfd_ext',
  'centroidal',
] as const;
export type FrameFunctionName = (typeof FRAME_FUNCTION_NAMES)[number];

/** The ones made once per frame (the others once per robot). */
const PER_FRAME: ReadonlySet<FrameFunctionName> = new Set(['fk', 'jacobian', 'drift', 'lambda']);

/** A pivot below this share of the largest is taken as zero: the matrix is singular. */
export const SINGULAR_PIVOT = 1e-10;

export interface ExtraOutput {
  readonly name: string;
  readonly roots: readonly Node[];
  readonly rows: number;
  readonly cols: number;
  /** a matrix (rows × cols, row-major), not a vector */
  readonly matrix: boolean;
}

/** One generated function of this module, in the shape the backends write (lang/backend.ts). */
export interface ExtraUnit {
  readonly fn: FrameFunctionName | LoopFunctionName | ContactFunctionName;
  /** its name in code: fk_tool, com, tau_ext, … */
  readonly name: string;
  readonly args: readonly string[];
  /** the sizes of the arguments that are not n long (w; p and ps as elsewhere) */
  readonly sizes: Readonly<Record<string, number>>;
  readonly outs: readonly ExtraOutput[];
  readonly doc: string;
  /**
   * The LDLᵀ pivots of the matrix the unit inverts, and what to say when one is ≈ 0 (below
   * SINGULAR_PIVOT of the largest, or not finite); `%g` stands for the smallest pivot.
   */
  readonly check?: { readonly roots: readonly Node[]; readonly message: string };
}

/** What the frame functions build on: the robot's τ (friction included) and M from functions.ts. */
export interface JointDynamics {
  readonly tau: readonly Node[];
  readonly M: readonly Node[];
}

/** A frame's name as an identifier: letters, digits and _ (unique among the frames). */
export function frameIdentifiers(frames: readonly string[]): string[] {
  const taken = new Set<string>();
  return frames.map((f) => {
    let id = f.replace(/[^A-Za-z0-9_]/g, '_');
    if (!/^[A-Za-z]/.test(id)) id = `f${id}`;
    id = id.slice(0, 40);
    while (taken.has(id)) id = `${id}_`;
    taken.add(id);
    return id;
  });
}

export function frameUnits(
  dag: Dag,
  robot: RobotNodes,
  model: RobotModel,
  frames: readonly string[],
  which: readonly FrameFunctionName[],
  dyn: JointDynamics | undefined,
): ExtraUnit[] {
  const links = newtonEulerLinks(dag, robot);
  // velocity coordinates (and q's, 7 + n with a floating base)
  const { nv: n, nq } = coordinatesOf(links);
  const vec = (a: 'q' | 'qd' | 'qdd' | 'tau') =>
    Array.from({ length: a === 'q' ? nq : n }, (_, i) => dag.input(a, i));
  const q = vec('q');
  const qd = vec('qd');
  const kin = treeKinematics(dag, links, q);
  const on = frames.map((name) => frameNodes(dag, robot, model, name));
  const ids = frameIdentifiers(frames);
  const out = (name: string, roots: readonly Node[], rows: number, cols = 1): ExtraOutput => ({
    name,
    roots,
    rows,
    cols,
    matrix: cols > 1,
  });
  const units: ExtraUnit[] = [];
  const unit = (
    fn: FrameFunctionName,
    name: string,
    args: readonly string[],
    outs: readonly ExtraOutput[],
    doc: string,
    check?: ExtraUnit['check'],
  ) =>
    units.push({
      fn,
      name,
      args: [...args, 'p'],
      sizes: {
        ...(args.includes('w') ? { w: 6 * frames.length } : {}),
        ...(nq !== n && args.includes('q') ? { q: nq } : {}),
      },
      outs,
      doc,
      ...(check ? { check } : {}),
    });
  const needDyn = () => {
    if (!dyn) throw new RangeError('lambda and the functions with wrenches need tau and M');
    return dyn;
  };
  const inverse = (J: readonly (readonly Node[])[], frame: string, what: string) => {
    const { M } = needDyn();
    const m = J.length;
    const factor = ldltFactor(dag, M, n);
    const X = J.map((row) => factor.solve(row)); // rows of (M⁻¹ Jᵀ)ᵀ
    const A: Node[] = [];
    for (let a = 0; a < m; a++)
      for (let b = 0; b < m; b++) {
        let s: Node = dag.zero;
        for (let k = 0; k < n; k++) s = dag.add(s, dag.mul(J[a]![k]!, X[b]![k]!));
        A.push(s);
      }
    const fa = ldltFactor(dag, A, m, 'keep');
    const cols = Array.from({ length: m }, (_, k) =>
      fa.solve(Array.from({ length: m }, (_, i) => (i === k ? dag.one : dag.zero))),
    );
    const L: Node[] = [];
    for (let r = 0; r < m; r++) for (let c = 0; c < m; c++) L.push(cols[c]![r]!);
    return {
      roots: L,
      check: {
        roots: fa.pivots,
        message: `frame "${frame}": ${what} J M^-1 J^T is singular (smallest LDL^T pivot %g): the frame cannot move in every direction there, so there is no ${what === '6 x 6' ? 'Lambda' : 'LambdaPosition'}`,
      },
    };
  };
  frames.forEach((frame, k) => {
    const f = on[k]!;
    const id = ids[k]!;
    if (which.includes('fk')) {
      const pose = framePose(dag, kin, f);
      unit(
        'fk',
        `fk_${id}`,
        ['q'],
        [out('R', pose.R.flat(), 3, 3), out('pos', pose.p, 3)],
        `pose of frame "${frame}" in the base frame: R (3 x 3, its axes as columns) and pos, its origin`,
      );
    }
    if (which.includes('jacobian'))
      unit(
        'jacobian',
        `jacobian_${id}`,
        ['q'],
        [out('J', frameJacobian(dag, kin, f, 'local_world_aligned').flat(), 6, n)],
        `Jacobian of frame "${frame}", 6 x n: rows vx vy vz wx wy wz of its origin, base axes (Pinocchio's LOCAL_WORLD_ALIGNED)`,
      );
    if (which.includes('drift'))
      unit(
        'drift',
        `drift_${id}`,
        ['q', 'qd'],
        [out('a', frameDrift(dag, kin, motionsWithoutAcceleration(dag, kin, qd), f), 6)],
        `drift Jdot qd of frame "${frame}": the classical acceleration of its origin and its angular acceleration at qdd = 0, base axes`,
      );
    if (which.includes('lambda')) {
      const six = inverse(frameJacobian(dag, kin, f, 'local'), frame, '6 x 6');
      unit(
        'lambda',
        `lambda_${id}`,
        ['q'],
        [out('Lambda', six.roots, 6, 6)],
        `operational-space inertia of frame "${frame}", Lambda = (J M^-1 J^T)^-1 with J in the frame's axes (6 x 6); singular where the frame cannot move in six directions`,
        six.check,
      );
      const three = inverse(
        frameJacobian(dag, kin, f, 'local_world_aligned').slice(0, 3),
        frame,
        '3 x 3',
      );
      unit(
        'lambda',
        `lambda_position_${id}`,
        ['q'],
        [out('LambdaPosition', three.roots, 3, 3)],
        `operational-space inertia of the origin of frame "${frame}" (3 x 3), from the position rows of its base-axes Jacobian`,
        three.check,
      );
    }
  });
  if (which.includes('com')) {
    const c = centreOfMass(
      dag,
      kin,
      links.map((l) => l.body),
    );
    unit(
      'com',
      'com',
      ['q'],
      [out('com', c.com, 3), out('Jcom', c.J.flat(), 3, n)],
      "the robot's centre of mass in the base frame and its Jacobian (3 x n)",
    );
  }
  if (which.includes('centroidal')) {
    const c = centroidal(dag, links, q, qd);
    unit(
      'centroidal',
      'centroidal',
      ['q', 'qd'],
      [
        out('mass', [c.mass], 1),
        out('com', c.com, 3),
        out('Ag', c.Ag.flat(), 6, n),
        out('hg', c.hg, 6),
        out('dAg_v', c.dAgV, 6),
      ],
      "centroidal momentum (Orin & Goswami; Pinocchio's ccrba, dccrba): the mass, the centre of mass c (base frame), Ag (6 x n) with hg = Ag qd = [linear; angular momentum about c], base axes, and dAg qd",
    );
  }
  const ext = ['tau_ext', 'fd_ext', 'dtau_ext', 'dfd_ext'] as const;
  if (!ext.some((f) => which.includes(f))) return units;
  // Σ J_Fᵀ w_F, each wrench in base axes about its frame's origin
  const w = (k: number, at: number): Vec3<Node> => [
    dag.input('w', 6 * k + at),
    dag.input('w', 6 * k + at + 1),
    dag.input('w', 6 * k + at + 2),
  ];
  const tauExt = wrenchTorques(
    dag,
    kin,
    on.map((frame, k) => ({
      frame,
      force: w(k, 0),
      moment: w(k, 3),
      reference: 'local_world_aligned' as const,
    })),
  );
  const { tau, M } = needDyn();
  const list = frames.map((f) => `"${f}"`).join(', ');
  const inverseDynamics = tau.map((t, i) => dag.sub(t, tauExt[i]!));
  if (which.includes('tau_ext'))
    unit(
      'tau_ext',
      'tau_ext',
      ['q', 'qd', 'qdd', 'w'],
      [out('tau', inverseDynamics, n)],
      `inverse dynamics with wrenches at frames ${list}: tau = M qdd + C qd + G + F - sum J^T w, w = [f; m] per frame (6 each, base axes, about the frame's origin)`,
    );
  const factor = ldltFactor(dag, M, n);
  const tauIn = vec('tau');
  const bias = rebuild(dag, tau, (x) => (x.array === 'qdd' ? dag.zero : x));
  const qdd = factor.solve(bias.map((b, i) => dag.sub(dag.add(tauIn[i]!, tauExt[i]!), b)));
  if (which.includes('fd_ext'))
    unit(
      'fd_ext',
      'fd_ext',
      ['q', 'qd', 'tau', 'w'],
      [out('qdd', qdd, n)],
      `forward dynamics with wrenches at frames ${list}: qdd = M^-1 (tau + sum J^T w - C qd - G - F), w as in tau_ext`,
    );
  // a floating base's derivatives along the configuration's tangent space (tangent.ts)
  const tangent = nq !== n ? tangentConfiguration(dag, q, links, coordinatesOf(links)) : undefined;
  if (which.includes('dtau_ext')) {
    const [dq, dqd] = configurationJacobians(dag, inverseDynamics, q, qd, tangent);
    unit(
      'dtau_ext',
      'tau_ext_derivatives',
      ['q', 'qd', 'qdd', 'w'],
      [out('dtau_dq', dq!, n, n), out('dtau_dqd', dqd!, n, n)],
      "derivatives of tau_ext: dtau_dq (the wrenches' d(J^T w)/dq included) and dtau_dqd, n x n each",
    );
  }
  if (which.includes('dfd_ext')) {
    const d = fdDerivatives(dag, inverseDynamics, M, qdd, tangent);
    unit(
      'dfd_ext',
      'fd_ext_derivatives',
      ['q', 'qd', 'tau', 'w'],
      [
        out('dqdd_dq', d.slice(0, n * n), n, n),
        out('dqdd_dqd', d.slice(n * n, 2 * n * n), n, n),
        out('Minv', d.slice(2 * n * n), n, n),
      ],
      'derivatives of fd_ext at qdd = fd_ext(q, qd, tau, w): dqdd_dq, dqdd_dqd and Minv, n x n each (dqdd/dx = -Minv dtau_ext/dx)',
    );
  }
  return units;
}

/**
 * The frame a name means on DAG nodes (model/frame-placement.ts), its placement's symbols
 * p's; a symbol p does not hold is an error naming `what` ("frame "tool"", "contact "FL"").
 */
export function frameNodes(
  dag: Dag,
  robot: RobotNodes,
  model: RobotModel,
  name: string,
  what = `frame "${name}"`,
): PlacedFrame<Node> {
  const index = new Map(robot.params.map((s, i) => [s, i]));
  return frameOnLink(dag, model, name, (path, e) => {
    try {
      return exprNode(dag, e, index);
    } catch (err) {
      if (err instanceof RangeError)
        throw new RobotConfigError([{ path, message: `${what}: ${err.message}` }]);
      throw err;
    }
  });
}

/**
 * The constrained equations on DAG nodes (the loops' and the contacts' constrained_fd /
 * contact_fd; numeric/constrained-solve.ts in numbers): M q̈ + bias = τ + Jᵀ λ with J q̈ = a,
 * by M's LDLᵀ (ldltFactor) and the Schur complement J M⁻¹ Jᵀ's, whose pivots are returned for
 * the unit's check (one ≈ 0 where the rows are singular).
 */
export function constrainedNodes(
  dag: Dag,
  M: readonly Node[],
  bias: readonly Node[],
  tau: readonly Node[],
  J: readonly (readonly Node[])[],
  a: readonly Node[],
): { qdd: Node[]; lambda: Node[]; pivots: readonly Node[] } {
  const n = tau.length;
  const r = J.length;
  const factor = ldltFactor(dag, M, n);
  const free = factor.solve(bias.map((b, i) => dag.sub(tau[i]!, b)));
  const Y = J.map((row) => factor.solve(row)); // (M⁻¹ Jᵀ)'s columns
  const dot = (x: readonly Node[], y: readonly Node[]) =>
    x.reduce((s, v, k) => dag.add(s, dag.mul(v, y[k]!)), dag.zero);
  const S: Node[] = [];
  for (let i = 0; i < r; i++) for (let k = 0; k < r; k++) S.push(dot(J[i]!, Y[k]!));
  const fs = ldltFactor(dag, S, r, 'keep');
  const lambda = fs.solve(J.map((row, i) => dag.sub(a[i]!, dot(row, free))));
  const qdd = free.map((x, i) => Y.reduce((s, y, k) => dag.add(s, dag.mul(y[i]!, lambda[k]!)), x));
  return { qdd, lambda, pivots: fs.pivots };
}

/** Whether any of `which` needs the robot's τ and M (JointDynamics). */
export function needsJointDynamics(which: readonly FrameFunctionName[]): boolean {
  return which.some((f) => f === 'lambda' || f.endsWith('_ext'));
}

export const isPerFrame = (f: FrameFunctionName): boolean => PER_FRAME.has(f);
