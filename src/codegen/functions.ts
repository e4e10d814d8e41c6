/**
 * The functions that generated code provides, as DAG roots (one Dag for all, so that they
 * are built once; each is emitted and counted on its own):
 *
 *   tau(q, qd, qdd, p) = M q̈ + C q̇ + G + F  the Newton-Euler recursion (rne.ts), F the
 *                                           friction Fv q̇ + Fc sgn q̇
 *   M(q, p)                                 column k = rne(q, 0, e_k) without gravity
 *   G(q, p)                                 rne(q, 0, 0) with gravity
 *   Cqd(q, qd, p)                           rne(q, q̇, 0) without gravity
 *   C(q, qd, p)                             ½ ∂(C q̇)/∂q̇: (C q̇)_i = Σ_jk c_ijk q̇_j q̇_k with c
 *                                           the Christoffel symbols, symmetric in j, k, so
 *                                           ∂(C q̇)_i/∂q̇_j = 2 Σ_k c_ijk q̇_k = 2 C_ij
 *   fd(q, qd, tau, p) = q̈                  M q̈ = τ − C q̇ − G − F solved by LDLᵀ (M is
 *                                           symmetric positive definite), unrolled
 *   dtau(q, qd, qdd, p)                     ∂τ/∂q and ∂τ/∂q̇ (∂τ/∂q̈ = M) over τ's DAG
 *                                           (derivative.ts) by reverse accumulation, one
 *                                           pass per τ_i along every q and q̇, or forward
 *                                           differentiation, whichever counts fewer
 *                                           (configurationJacobians); d sgn = 0 (Coulomb
 *                                           friction: the derivative away from q̇ = 0)
 *   dfd(q, qd, tau, p)                      ∂q̈/∂q, ∂q̈/∂q̇ and M⁻¹ = ∂q̈/∂τ at q̈ = fd: from
 *                                           M(q) q̈ + h(q, q̇) = τ, ∂q̈/∂x = −M⁻¹ ∂τ/∂x with
 *                                           ∂τ/∂x the partial one at that q̈ (Carpentier &
 *                                           Mansard 2018, §III.B); M⁻¹ by the LDLᵀ solves of
 *                                           the unit vectors
 *
 * Matrices are row-major, n×n.
 */
import type { RobotModel } from '../robot/types';
import { countOps, Dag, isZero, rebuild, topological, type Node } from './dag';
import { derivatives, gradients } from './derivative';
import { groupedLinks, groupedMassMatrix, groupedRne, type GroupedLink } from './grouped-rne';
import { factorAt } from '../cas/monomial';
import type { Poly } from '../cas/poly';
import { varInfo } from '../cas/variables';
import type { VarInfo } from '../cas/variables';
import { compositeMass, rne, type RneInputs } from './rne';
import {
  bodyOfParameters,
  standardParameters,
  STANDARD_PARAMETER_NAMES,
  type StandardParameterName,
} from '../spatial/inertia';
import { robotNodes, type RobotNodes } from './robot-nodes';
import { newtonEulerLinks } from '../algorithms/newton-euler';
import { coordinatesOf, type Coordinates } from '../model/coordinates';
import { refuseFloating } from '../robot/base-support';
import { tangentConfiguration, type TangentConfiguration } from './tangent';
import { couplingOf, type Coupling } from '../model/coupling';
import { coupledForces, coupledMatrix, treeCoordinates } from '../algorithms/coupled-dynamics';
import { refuseCoupled } from '../robot/coupling-support';
import { coupledCoordinatesText } from '../model/coupled-coordinates';
import type { ExtraUnit } from './frame-functions';

export const FUNCTION_NAMES = ['tau', 'M', 'G', 'Cqd', 'C', 'fd', 'dtau', 'dfd'] as const;
export type FunctionName = (typeof FUNCTION_NAMES)[number];
/** What `codegen` writes when no functions are named: the dynamics, not their derivatives. */
export const DEFAULT_FUNCTIONS = [
  'tau',
  'M',
  'G',
  'Cqd',
  'C',
  'fd',
] as const satisfies readonly FunctionName[];

/**
 * What p holds. `standard`: the robot's own parameter symbols. `grouped`: the geometry,
 * gravity and actuator symbols, then the grouped inertial parameters (grouped-rne.ts),
 * which a generated `grouped(ps) → p` computes from the robot's own parameters ps.
 * `base`: the geometry, gravity symbols, then the base parameters β of `dynagen identify`
 * (identification/base-params.ts), the fewest there are; `grouped(ps)` computes them too,
 * or they come from a fit.
 */
export type ParamMode = 'standard' | 'grouped' | 'base';

/** Which input arrays each function takes, in order (p always last). */
export const FUNCTION_INPUTS: Record<FunctionName, readonly ('q' | 'qd' | 'qdd' | 'tau')[]> = {
  tau: ['q', 'qd', 'qdd'],
  M: ['q'],
  G: ['q'],
  Cqd: ['q', 'qd'],
  C: ['q', 'qd'],
  fd: ['q', 'qd', 'tau'],
  dtau: ['q', 'qd', 'qdd'],
  dfd: ['q', 'qd', 'tau'],
};

/** A function's output arrays, in order: a vector of n, or an n × n matrix (row-major). */
export interface FunctionOutput {
  readonly name: string;
  readonly matrix: boolean;
}

const vector = (name: string): FunctionOutput => ({ name, matrix: false });
const matrix = (name: string): FunctionOutput => ({ name, matrix: true });

/** `outputs[f]` is these arrays one after the other. */
export const FUNCTION_OUTPUTS: Record<FunctionName, readonly FunctionOutput[]> = {
  tau: [vector('tau')],
  M: [matrix('M')],
  G: [vector('G')],
  Cqd: [vector('Cqd')],
  C: [matrix('C')],
  fd: [vector('qdd')],
  dtau: [matrix('dtau_dq'), matrix('dtau_dqd')],
  dfd: [matrix('dqdd_dq'), matrix('dqdd_dqd'), matrix('Minv')],
};

/** The function's name in code (NAME_tau, NAME_tau_derivatives, …). */
export const CODE_NAMES: Record<FunctionName, string> = {
  tau: 'tau',
  M: 'M',
  G: 'G',
  Cqd: 'Cqd',
  C: 'C',
  fd: 'fd',
  dtau: 'tau_derivatives',
  dfd: 'fd_derivatives',
};

/** A grouped parameter: its name and its expression in the robot's own parameters. */
export interface GroupedParam {
  readonly name: string;
  /** index in the robot's parameters when p holds one of them unchanged */
  readonly standard?: number;
}

export interface GeneratedFunctions {
  readonly dag: Dag;
  /** the frame and wrench functions asked for (frame-functions.ts), after the others */
  readonly extra?: readonly ExtraUnit[];
  readonly robot: RobotNodes;
  /** velocity coordinates: q̇, q̈, τ and the matrices' sides */
  readonly n: number;
  /** position coordinates where they are not n (a floating base's 7 + joints) */
  readonly nq?: number;
  /** coupled joints (issue 33): what the n coordinates are (model/coupled-coordinates.ts) */
  readonly coupled?: string;
  readonly outputs: Record<FunctionName, readonly Node[]>;
  /** the names of p, in order */
  readonly params: readonly string[];
  /** grouped mode: p from the robot's own parameters (inputs `ps`, named robot.params) */
  readonly grouping?: {
    /** grouped: Khalil's rules (grouped-rne.ts); base: identification's base parameters */
    readonly kind: 'grouped' | 'base';
    readonly params: readonly GroupedParam[];
    readonly p: readonly Node[];
  };
}

/**
 * The base parameters the code is written over (ParamMode `base`), as identification/
 * finds them (base-params.ts's BaseParameters is one): the standard parameters (key, link,
 * variable), and each base parameter's name, expression in them and regressor column. The
 * caller passes them in, so that the code generator does not depend on identification.
 */
export interface BaseParameterSet {
  readonly idm: {
    readonly params: readonly {
      readonly key: string;
      readonly link: number;
      readonly variable: VarInfo;
    }[];
  };
  readonly base: readonly {
    readonly name: string;
    readonly expression: Poly;
    readonly column: number;
  }[];
}

export interface FunctionOptions {
  readonly params?: ParamMode;
  /** ParamMode `base`: the base parameters (identification/base-params.ts) */
  readonly base?: BaseParameterSet;
  /**
   * Only the plain recursion of rne.ts, whose intermediate quantities are named (the
   * compact form); otherwise each function takes whichever recursion counts fewer
   * operations.
   */
  readonly readable?: boolean;
}

/**
 * A recursion the functions are built from: τ at given inputs, M by composite bodies, and the
 * joints' friction τ_f at given rates, each over the coordinates the functions take.
 */
interface Dynamics {
  tau(inputs: RneInputs): Node[];
  massMatrix(q: readonly Node[]): Node[][];
  /** τ_f of coordinate i at the rates v (made when asked, in the order asked) */
  friction(v: readonly Node[]): (i: number) => Node;
}

/** τ_f = Fv q̇ + Fc sgn q̇ of each joint (0 for a floating base's six, which come first). */
function jointFriction(dag: Dag, robot: RobotNodes): Dynamics['friction'] {
  return (v) => (i) => {
    const l = robot.links[i - (v.length - robot.links.length)];
    if (!l) return dag.zero;
    return dag.add(dag.mul(l.viscous, v[i]!), dag.mul(l.coulomb, dag.sign(v[i]!)));
  };
}

/** The recursion on each link's centre of mass (rne.ts). */
function plainDynamics(dag: Dag, robot: RobotNodes): Dynamics {
  return {
    tau: (i) => rne(dag, robot, i),
    massMatrix: (q) => compositeMass(dag, robot, q),
    friction: jointFriction(dag, robot),
  };
}

/** The recursion on the grouped bodies (grouped-rne.ts). */
function groupedDynamics(dag: Dag, robot: RobotNodes, links: readonly GroupedLink[]): Dynamics {
  return {
    tau: (i) => groupedRne(dag, robot, i, links),
    massMatrix: (q) => groupedMassMatrix(dag, robot, q, links),
    friction: jointFriction(dag, robot),
  };
}

/**
 * A tree's recursion in a coupled mechanism's coordinates y (issue 33; algorithms/
 * coupled-dynamics.ts): the tree at q = G y + q0, q̇ = G ẏ, q̈ = G ÿ, and τ_y = Gᵀ τ,
 * M_y = Gᵀ M G, the friction Gᵀ τ_f(G ẏ). Derivatives with respect to y follow by the chain
 * rule through q(y), as the DAG differentiates.
 */
function coupledDynamics(dag: Dag, dyn: Dynamics, c: Coupling, floating = false): Dynamics {
  // a floating base's 7 and 6 coordinates first, passed through (algorithms/coupled-dynamics.ts)
  const [leadQ, leadV] = floating ? [7, 6] : [0, 0];
  const rate = (y: readonly Node[]) => treeCoordinates(dag, c, y, false, leadV);
  const m = leadV + c.m;
  return {
    tau: (i) =>
      coupledForces(
        dag,
        c,
        dyn.tau({
          q: treeCoordinates(dag, c, i.q, true, leadQ),
          qd: rate(i.qd),
          qdd: rate(i.qdd),
          gravity: i.gravity,
        }),
        leadV,
      ),
    massMatrix: (q) => {
      const tree = dyn.massMatrix(treeCoordinates(dag, c, q, true, leadQ)).flat();
      const flat = coupledMatrix(dag, c, tree, leadV);
      return Array.from({ length: m }, (_, i) => flat.slice(i * m, (i + 1) * m));
    },
    friction: (v) => {
      const tree = rate(v);
      const at = dyn.friction(tree);
      const f = coupledForces(
        dag,
        c,
        tree.map((_, i) => at(i)),
        leadV,
      );
      return (i) => f[i]!;
    },
  };
}

export function generatedFunctions(
  model: RobotModel,
  which: readonly FunctionName[] = DEFAULT_FUNCTIONS,
  options: FunctionOptions = {},
): GeneratedFunctions {
  if (model.base === 'floating' && (options.params === 'grouped' || options.params === 'base'))
    refuseFloating(model, `--params ${options.params}`);
  const coupling = couplingOf(model);
  if (coupling && (options.params === 'grouped' || options.params === 'base'))
    refuseCoupled(model, `--params ${options.params}`);
  if (options.params === 'grouped') return groupedFunctions(model, which);
  if (options.params === 'base') {
    if (!options.base)
      throw new RangeError(
        'code over the base parameters needs them: pass base: baseParameters(identificationModel(robot))',
      );
    return baseFunctions(model, which, options.base);
  }
  const dag = new Dag();
  const robot = robotNodes(dag, model);
  if (model.base === 'floating') return floatingFunctions(dag, robot, which, model, coupling);
  // coupled joints (issue 33): the functions of y, each recursion at q(y)
  const over = (dyn: Dynamics) => (coupling ? coupledDynamics(dag, dyn, coupling) : dyn);
  const n = coupling?.m ?? robot.links.length;
  if (options.readable)
    return {
      dag,
      robot,
      n,
      outputs: build(dag, robot, which, over(plainDynamics(dag, robot)), true, undefined, coupling),
      params: robot.params,
      ...(coupling ? { coupled: coupledCoordinatesText(model, coupling) } : {}),
    };
  // a large robot's C (n forward passes over C q̇) is built once, from the C q̇ kept, not for
  // both recursions
  const late = n > COLUMNS_MAX_JOINTS && which.includes('C');
  const asked: readonly FunctionName[] = late ? [...new Set([...which, 'Cqd' as const])] : which;
  const plain = build(
    dag,
    robot,
    asked,
    over(plainDynamics(dag, robot)),
    !late,
    undefined,
    coupling,
  );
  const links = groupedLinks(dag, robot);
  const grouped = build(
    dag,
    robot,
    asked,
    over(groupedDynamics(dag, robot, links)),
    !late,
    undefined,
    coupling,
  );
  const outputs = {} as Record<FunctionName, readonly Node[]>;
  for (const f of asked)
    if (!late || f !== 'C') outputs[f] = cost(grouped[f]) < cost(plain[f]) ? grouped[f] : plain[f];
  if (late) {
    outputs.C = coriolisMatrix(
      dag,
      outputs.Cqd,
      Array.from({ length: n }, (_, i) => dag.input('qd', i)),
    );
    if (!which.includes('Cqd')) delete (outputs as Partial<typeof outputs>).Cqd;
  }
  return {
    dag,
    robot,
    n,
    outputs,
    params: robot.params,
    ...(coupling ? { coupled: coupledCoordinatesText(model, coupling) } : {}),
  };
}

/**
 * A floating base's functions (issue 32): the plain recursion over the free-flyer's tree, in
 * Pinocchio's coordinates (q of 7 + n, the rest 6 + n), the derivatives in the tangent space
 * (tangent.ts). The grouped bodies' rules are a fixed base's so far: refused in
 * generatedFunctions (robot/base-support.ts).
 */
function floatingFunctions(
  dag: Dag,
  robot: RobotNodes,
  which: readonly FunctionName[],
  model: RobotModel,
  coupling?: Coupling,
): GeneratedFunctions {
  const links = newtonEulerLinks(dag, robot);
  if (!coupling) {
    const at = coordinatesOf(links);
    const outputs = build(dag, robot, which, plainDynamics(dag, robot), true, at);
    return { dag, robot, n: at.nv, nq: at.nq, outputs, params: robot.params };
  }
  // coupled joints on a floating base (issue 33): the base, then the independent joints
  if (!coupling.independent) refuseCoupled(model, 'a coupling matrix on a floating base');
  const at = coordinatesOf([links[0]!, ...coupling.independent!.map((i) => links[1 + i]!)]);
  const dyn = coupledDynamics(dag, plainDynamics(dag, robot), coupling, true);
  const outputs = build(dag, robot, which, dyn, true, at, coupling);
  return {
    dag,
    robot,
    n: at.nv,
    nq: at.nq,
    outputs,
    params: robot.params,
    coupled: coupledCoordinatesText(model, coupling),
  };
}

/** The functions over the geometry and the grouped parameters (ParamMode `grouped`). */
function groupedFunctions(model: RobotModel, which: readonly FunctionName[]): GeneratedFunctions {
  const work = new Dag();
  const robot = robotNodes(work, model);
  const expressions: Node[] = [];
  const names: string[] = [];
  const links: GroupedLink[] = groupedLinks(work, robot).map((l, j) => {
    const own = standardParameters(l.own);
    const entries = standardParameters(l.body).map((e, k) => {
      if (e.op === 'const') return e;
      names.push(`${STANDARD_PARAMETER_NAMES[k]}${j + 1}${e === own[k] ? '' : 'R'}`);
      expressions.push(e);
      return work.input('g', expressions.length - 1);
    });
    return { ...l, body: bodyOfParameters(entries) };
  });
  const built = build(work, robot, which, groupedDynamics(work, robot, links));
  return withParams(work, robot, which, built, names, expressions, 'grouped');
}

/**
 * The functions over the geometry and the base parameters β of identification/ (ParamMode
 * `base`, the caller's `bp`): τ = Y π = Y_b β, so the recursion runs on bodies whose only nonzero entries are
 * the base parameters' own standard parameters, set to β (Khalil's frames, as there).
 */
function baseFunctions(
  model: RobotModel,
  which: readonly FunctionName[],
  bp: BaseParameterSet,
): GeneratedFunctions {
  const idm = bp.idm;
  const work = new Dag();
  const robot = robotNodes(work, model);
  const grouped = groupedLinks(work, robot);
  const own = grouped.map((l) => standardParameters(l.own));
  const names = bp.base.map((b) => b.name);
  const expressions = bp.base.map((b) =>
    polyNode(
      work,
      b.expression,
      robot,
      (k) => {
        const sp = idm.params[k]!;
        const l = robot.links[sp.link]!;
        if (sp.key === 'Ia') return l.Ia;
        if (sp.key === 'Fv') return l.viscous;
        if (sp.key === 'Fc') return l.coulomb;
        return own[sp.link]![STANDARD_PARAMETER_NAMES.indexOf(sp.key as StandardParameterName)]!;
      },
      idm,
    ),
  );
  const entries = grouped.map(() => new Array<Node>(10).fill(work.zero));
  const extra = robot.links.map(() => ({ Ia: work.zero, viscous: work.zero, coulomb: work.zero }));
  bp.base.forEach((b, k) => {
    const sp = idm.params[b.column]!;
    const input = work.input('g', k);
    if (sp.key === 'Ia') extra[sp.link]!.Ia = input;
    else if (sp.key === 'Fv') extra[sp.link]!.viscous = input;
    else if (sp.key === 'Fc') extra[sp.link]!.coulomb = input;
    else
      entries[sp.link]![STANDARD_PARAMETER_NAMES.indexOf(sp.key as StandardParameterName)] = input;
  });
  const robotB: RobotNodes = {
    ...robot,
    links: robot.links.map((l, j) => ({ ...l, ...extra[j]! })),
  };
  const links: GroupedLink[] = grouped.map((l, j) => ({
    ...l,
    link: robotB.links[j]!,
    body: bodyOfParameters(entries[j]!),
  }));
  const built = build(work, robotB, which, groupedDynamics(work, robotB, links));
  return withParams(work, robot, which, built, names, expressions, 'base');
}

/**
 * A canonical Poly of identification/ as a DAG node: standard parameters from `standard`,
 * the geometry's symbols as inputs p, constant sines and cosines and π as they are.
 */
function polyNode(
  dag: Dag,
  p: Poly,
  robot: RobotNodes,
  standard: (k: number) => Node,
  idm: BaseParameterSet['idm'],
): Node {
  const stdIndex = new Map(idm.params.map((x, k) => [x.variable.index, k]));
  const symbol = new Map(robot.params.map((s, k) => [s, k]));
  const variable = (v: number): Node => {
    const k = stdIndex.get(v);
    if (k !== undefined) return standard(k);
    const info = varInfo(v);
    if (info.kind === 'param') return dag.input('p', symbol.get(info.name)!);
    if (info.kind === 'pi') return dag.constant(Math.PI);
    if ((info.kind === 'sin' || info.kind === 'cos') && info.arg) {
      const arg = polyNode(dag, info.arg as Poly, robot, standard, idm);
      return info.kind === 'sin' ? dag.sin(arg) : dag.cos(arg);
    }
    if (info.kind === 'atom' && info.arg) {
      const arg = polyNode(dag, info.arg as Poly, robot, standard, idm);
      return info.atomFn === 'sqrt' ? dag.sqrt(arg) : dag.div(dag.one, arg);
    }
    throw new RangeError(`cannot generate code for ${info.name}`);
  };
  let sum: Node = dag.zero;
  for (const [m, c] of p.terms) {
    let term: Node = dag.constant(c.toNumber());
    for (let f = 0; f < m.length; f++) {
      const { index, exponent } = factorAt(m, f);
      term = dag.mul(term, dag.powInt(variable(index), exponent));
    }
    sum = dag.add(sum, term);
  }
  return sum;
}

/**
 * p: the robot's symbols still used (geometry, gravity, Ia), then the new parameters
 * (inputs g of `work`, named `names`, computed from the robot's by `expressions`); the
 * functions rebuilt over that p, and the function that makes p from the robot's ps.
 */
function withParams(
  work: Dag,
  robot: RobotNodes,
  which: readonly FunctionName[],
  built: Record<FunctionName, readonly Node[]>,
  names: readonly string[],
  expressions: readonly Node[],
  kind: 'grouped' | 'base',
): GeneratedFunctions {
  const n = robot.links.length;
  const usedP = new Set<number>();
  const usedG = new Set<number>();
  for (const x of topological(which.flatMap((f) => built[f]))) {
    if (x.op === 'input' && x.array === 'p') usedP.add(x.index);
    if (x.op === 'input' && x.array === 'g') usedG.add(x.index);
  }
  const taken = new Set(robot.params);
  const unique = (name: string) => {
    let s = name;
    while (taken.has(s)) s = `${s}_`;
    taken.add(s);
    return s;
  };
  const params: GroupedParam[] = [
    ...[...usedP].sort((a, b) => a - b).map((k) => ({ name: robot.params[k]!, standard: k })),
    ...[...usedG].sort((a, b) => a - b).map((k) => ({ name: unique(names[k]!) })),
  ];
  const gIndex = [...usedG].sort((a, b) => a - b);
  const pIndex = new Map<string, number>();
  params.forEach((p, i) => {
    if (p.standard !== undefined) pIndex.set(`p${p.standard}`, i);
  });
  gIndex.forEach((k, i) => pIndex.set(`g${k}`, usedP.size + i));
  const dag = new Dag();
  const outputs = {} as Record<FunctionName, readonly Node[]>;
  for (const f of which)
    outputs[f] = rebuild(dag, built[f], (x) =>
      x.array === 'p' || x.array === 'g'
        ? dag.input('p', pIndex.get(`${x.array}${x.index}`)!)
        : dag.input(x.array, x.index),
    );
  const fromStandard = rebuild(
    dag,
    [
      ...params.filter((p) => p.standard !== undefined).map((p) => work.input('p', p.standard!)),
      ...gIndex.map((k) => expressions[k]!),
    ],
    (x) => dag.input('ps', x.index),
  );
  return {
    dag,
    robot,
    n,
    outputs,
    params: params.map((p) => p.name),
    grouping: { kind, params, p: fromStandard },
  };
}

/** What the functions' choices between two ways compare: multiplications and additions. */
function cost(roots: readonly Node[]): number {
  const c = countOps(roots);
  return c.mul + c.add;
}

/** The most joints for which M by its columns is built beside M by composite bodies. */
const COLUMNS_MAX_JOINTS = 32;

/**
 * The functions from one recursion `dyn` (τ = dyn.tau(q, q̇, q̈) with or without gravity; M by
 * its columns or by composite bodies, whichever costs fewer operations), the joints'
 * friction τ_f = Fv q̇ + Fc sgn(q̇) added to τ (and so taken off in fd).
 */
function build(
  dag: Dag,
  robot: RobotNodes,
  which: readonly FunctionName[],
  dyn: Dynamics,
  /** false: C is left to the caller (coriolisMatrix of the C q̇ it keeps) */
  coriolis = true,
  /** the coordinates, where they are not one per link (a floating base) */
  at?: Coordinates,
  /** coupled joints: the coordinates are y, `dyn` is coupledDynamics */
  coupled?: Coupling,
): Record<FunctionName, readonly Node[]> {
  const n = at?.nv ?? coupled?.m ?? robot.links.length;
  const withFriction = (tau: readonly Node[], v: readonly Node[]) => {
    const f = dyn.friction(v);
    return tau.map((t, i) => dag.add(t, f(i)));
  };
  const vec = (a: 'q' | 'qd' | 'qdd' | 'tau') =>
    Array.from({ length: a === 'q' ? (at?.nq ?? n) : n }, (_, i) => dag.input(a, i));
  const zeros = new Array<Node>(n).fill(dag.zero);
  const q = vec('q');
  const qd = vec('qd');
  const outputs = {} as Record<FunctionName, readonly Node[]>;
  const massMatrix = () => {
    const M: Node[] = new Array<Node>(n * n);
    for (let k = 0; k < n; k++) {
      const e = zeros.map((z, i) => (i === k ? dag.one : z));
      const col = dyn.tau({ q, qd: zeros, qdd: e, gravity: false });
      // symmetric: the lower triangle from the columns, mirrored
      for (let i = k; i < n; i++) M[i * n + k] = M[k * n + i] = col[i]!;
    }
    return M;
  };
  const need = new Set(which);
  const needM = need.has('M') || need.has('fd') || need.has('dfd');
  const needFd = need.has('fd') || need.has('dfd');
  if (need.has('tau'))
    outputs.tau = withFriction(dyn.tau({ q, qd, qdd: vec('qdd'), gravity: true }), qd);
  // M by its columns (n passes of the recursion) costs O(n²) nodes to build and loses to
  // composite bodies on large robots: built where it may win
  if (needM) outputs.M = n <= COLUMNS_MAX_JOINTS ? massMatrix() : dyn.massMatrix(q).flat();
  if (need.has('G')) outputs.G = dyn.tau({ q, qd: zeros, qdd: zeros, gravity: true });
  if (need.has('Cqd') || need.has('C'))
    outputs.Cqd = dyn.tau({ q, qd, qdd: zeros, gravity: false });
  if (need.has('C') && coriolis) outputs.C = coriolisMatrix(dag, outputs.Cqd!, qd);
  const forward = (M: readonly Node[]) => {
    const bias = withFriction(dyn.tau({ q, qd, qdd: zeros, gravity: true }), qd);
    const tau = vec('tau');
    return ldltSolve(
      dag,
      M,
      bias.map((b, i) => dag.sub(tau[i]!, b)),
    );
  };
  if (needFd) outputs.fd = forward(outputs.M!);
  if (needM) {
    // Walker & Orin's method 3 beside method 1 (the columns above): the cheaper M, and fd on it
    // built last, so that the functions above read as they did
    const byBodies = dyn.massMatrix(q).flat();
    if (cost(byBodies) < cost(outputs.M!)) {
      if (needFd) {
        const fd = forward(byBodies);
        if (cost(fd) < cost(outputs.fd!)) outputs.fd = fd;
      }
      outputs.M = byBodies;
    }
  }
  // built after the others, so that their code reads as it did; a floating base's along
  // the configuration's tangent space (tangent.ts)
  const tree = at && newtonEulerLinks(dag, robot);
  // (a coupled robot's coordinates are the base's and its independent joints')
  const own = tree && coupled ? [tree[0]!, ...coupled.independent!.map((i) => tree[1 + i]!)] : tree;
  const tangent = at && own && tangentConfiguration(dag, q, own, at);
  if (need.has('dtau')) {
    const tau = outputs.tau ?? withFriction(dyn.tau({ q, qd, qdd: vec('qdd'), gravity: true }), qd);
    outputs.dtau = configurationJacobians(dag, tau, q, qd, tangent).flat();
  }
  if (need.has('dfd')) {
    const a = vec('qdd');
    const tau = withFriction(dyn.tau({ q, qd, qdd: a, gravity: true }), qd);
    outputs.dfd = fdDerivatives(dag, tau, outputs.M!, outputs.fd!, tangent);
  }
  for (const k of Object.keys(outputs) as FunctionName[]) if (!need.has(k)) delete outputs[k];
  return outputs;
}

/** C with C q̇ = `Cqd`: C_ij = ½ ∂(C q̇)_i/∂q̇_j (C q̇ is quadratic in q̇). */
function coriolisMatrix(dag: Dag, Cqd: readonly Node[], qd: readonly Node[]): Node[] {
  const n = Cqd.length;
  const half = dag.constant(0.5);
  const C: Node[] = new Array<Node>(n * n);
  derivatives(dag, Cqd, qd).forEach((dj, j) => {
    for (let i = 0; i < n; i++) C[i * n + j] = dag.mul(half, dj[i]!);
  });
  return C;
}

/**
 * ∂f/∂x for each x in `wrt` (n × n row-major each: entry (i, j) = ∂f_i/∂x_j): by forward
 * differentiation along each x_j, or by reverse accumulation, one pass per f_i along every x
 * at once (derivative.ts's derivatives and gradients); structural zeros pruned as built
 * either way.
 */
export function jacobians(
  dag: Dag,
  f: readonly Node[],
  wrt: readonly (readonly Node[])[],
  mode: 'forward' | 'reverse' = 'forward',
): Node[][] {
  const n = f.length;
  if (mode === 'reverse') {
    const rows = gradients(dag, f, wrt.flat());
    let from = 0;
    return wrt.map((x) => {
      const J = new Array<Node>(n * x.length);
      for (let i = 0; i < n; i++)
        for (let j = 0; j < x.length; j++) J[i * x.length + j] = rows[i]![from + j]!;
      from += x.length;
      return J;
    });
  }
  return wrt.map((x) => {
    const J = new Array<Node>(n * x.length);
    derivatives(dag, f, x).forEach((column, j) => {
      for (let i = 0; i < n; i++) J[i * x.length + j] = column[i]!;
    });
    return J;
  });
}

/**
 * [∂f/∂q, ∂f/∂q̇] (jacobians) of roots built over the inputs q and qd; with a floating base's
 * `tangent`, ∂f/∂q along q ⊕ δ at δ = 0 (tangent.ts: q replaced by q ⊕ δ, then δ = 0). Both
 * ways are built and the one that counts fewer operations kept: reverse accumulation touches
 * about half of what forward differentiation does on a fixed tree (a link's wrench reaches
 * only its ancestors' τ: the Panda's ∂τ 5,114 operations against 6,111), but on a floating
 * base each of the base's six rows takes a pass over the whole robot, and forward wins on a
 * small one (Solo-12: 12,062 against 14,411).
 */
export function configurationJacobians(
  dag: Dag,
  f: readonly Node[],
  q: readonly Node[],
  qd: readonly Node[],
  tangent?: TangentConfiguration,
): Node[][] {
  const along = tangent ? rebuild(dag, f, (x) => (x.array === 'q' ? tangent.q[x.index]! : x)) : f;
  const wrt = [tangent ? tangent.directions : q, qd];
  const made = (mode: 'forward' | 'reverse') => {
    const J = jacobians(dag, along, wrt, mode);
    return tangent ? J.map((x) => tangent.atZero(x)) : J;
  };
  if (f.length >= wrt.flat().length) return made('forward');
  const reverse = made('reverse');
  const forward = made('forward');
  return cost(forward.flat()) < cost(reverse.flat()) ? forward : reverse;
}

/**
 * ∂q̈/∂q, ∂q̈/∂q̇ and M⁻¹ at q̈ = fd(q, q̇, τ): τ(q, q̇, q̈) = M q̈ + h differentiated with q̈
 * held (the partial derivatives, as dtau gives them), then q̈ replaced by fd's q̈, and
 * ∂q̈/∂x = −M⁻¹ ∂τ/∂x. M⁻¹'s columns are the LDLᵀ solves of the unit vectors (its
 * factorization shared with fd's by the DAG); M⁻¹ is symmetric, its lower triangle mirrored.
 * −M⁻¹ ∂τ/∂x is M⁻¹'s products or the same factor's solves, the cheaper.
 */
export function fdDerivatives(
  dag: Dag,
  /** τ(q, q̇, q̈) of the inputs q, qd, qdd, friction (and wrenches) included */
  tau: readonly Node[],
  M: readonly Node[],
  qdd: readonly Node[],
  /** a floating base's: ∂/∂q in the tangent space (configurationJacobians) */
  tangent?: TangentConfiguration,
): Node[] {
  const n = qdd.length;
  const vec = (a: 'q' | 'qd') => Array.from({ length: n }, (_, i) => dag.input(a, i));
  const atFd = (J: readonly Node[]) =>
    rebuild(dag, J, (x) => (x.array === 'qdd' ? qdd[x.index]! : x));
  const [dq, dqd] = configurationJacobians(dag, tau, vec('q'), vec('qd'), tangent).map(atFd);
  const factor = ldltFactor(dag, M, n);
  const Minv = new Array<Node>(n * n);
  for (let k = 0; k < n; k++) {
    const e = Array.from({ length: n }, (_, i) => (i === k ? dag.one : dag.zero));
    const col = factor.solve(e);
    for (let i = k; i < n; i++) Minv[i * n + k] = Minv[k * n + i] = col[i]!;
  }
  // −M⁻¹ J by the products with M⁻¹ (n³ each), or by the factor's solves of J's columns
  // (O(n·depth) each on a tree, whose L has no fill-in): whichever counts fewer operations
  const byProducts = (J: readonly Node[]) => {
    const out = new Array<Node>(n * n);
    for (let i = 0; i < n; i++)
      for (let j = 0; j < n; j++) {
        let s: Node = dag.zero;
        for (let k = 0; k < n; k++) s = dag.add(s, dag.mul(Minv[i * n + k]!, J[k * n + j]!));
        out[i * n + j] = dag.neg(s);
      }
    return out;
  };
  const bySolves = (J: readonly Node[]) => {
    const out = new Array<Node>(n * n);
    for (let j = 0; j < n; j++) {
      const col = factor.solve(Array.from({ length: n }, (_, i) => dag.neg(J[i * n + j]!)));
      for (let i = 0; i < n; i++) out[i * n + j] = col[i]!;
    }
    return out;
  };
  const products = [...byProducts(dq!), ...byProducts(dqd!), ...Minv];
  const solves = [...bySolves(dq!), ...bySolves(dqd!), ...Minv];
  return cost(solves) < cost(products) ? solves : products;
}

/**
 * x with A x = b for a symmetric positive-definite A (row-major), by A = L D Lᵀ
 * (Golub & Van Loan §4.1) of A with its rows and columns in reverse order: D_j = A_jj −
 * Σ_{k<j} L_jk² D_k, L_ij = (A_ij − Σ_{k<j} L_ik L_jk D_k) / D_j, then L y = b, Lᵀ x = D⁻¹ y.
 * In reverse order it is Featherstone's LTDL (Rigid Body Dynamics Algorithms §6.5): a tree's
 * joint-space inertia, numbered parents first, factors leaves first with no fill-in (A_ij ≠ 0
 * only for i, j on one branch), so with the DAG's structural zeros pruned the code is
 * O(n·depth²), not O(n³): a 101-joint tree of depth 12 factors in a few thousand operations.
 */
export function ldltSolve(dag: Dag, A: readonly Node[], b: readonly Node[]): Node[] {
  return ldltFactor(dag, A, b.length).solve(b);
}

/**
 * ldltSolve's factorization, once for several right-hand sides, and its pivots D_j (in the
 * reversed order): all positive for a positive-definite A, one ≈ 0 where A is singular.
 */
export function ldltFactor(
  dag: Dag,
  A: readonly Node[],
  n: number,
  /**
   * A pivot that is 0 for every q (a frame that can never move in some direction): `throw`
   * (the default), or `keep` it as 0 in `pivots` and divide by 1 instead, so that the code is
   * written and its check of the pivots always refuses (frame-functions.ts)
   */
  zeroPivot: 'throw' | 'keep' = 'throw',
): { solve(b: readonly Node[]): Node[]; readonly pivots: readonly Node[] } {
  // entry (i, j) of the reversed system
  const a = (i: number, j: number) => A[(n - 1 - i) * n + (n - 1 - j)]!;
  const L: Node[][] = Array.from({ length: n }, () => new Array<Node>(n).fill(dag.zero));
  const LD: Node[][] = Array.from({ length: n }, () => new Array<Node>(n).fill(dag.zero));
  const invD: Node[] = [];
  const pivots: Node[] = [];
  // the nonzero columns k < j of each row of L (a tree's row holds its branch only)
  const nonzero: number[][] = Array.from({ length: n }, () => []);
  for (let j = 0; j < n; j++) {
    let dj = a(j, j);
    for (const k of nonzero[j]!) dj = dag.sub(dj, dag.mul(LD[j]![k]!, L[j]![k]!));
    pivots.push(dj);
    invD[j] = zeroPivot === 'keep' && isZero(dj) ? dag.one : dag.div(dag.one, dj);
    for (let i = j + 1; i < n; i++) {
      let s = a(i, j);
      for (const k of nonzero[j]!) s = dag.sub(s, dag.mul(L[i]![k]!, LD[j]![k]!));
      if (isZero(s)) continue;
      LD[i]![j] = s; // L_ij D_j
      L[i]![j] = dag.mul(s, invD[j]!);
      nonzero[i]!.push(j);
    }
  }
  const solve = (b: readonly Node[]): Node[] => {
    const y: Node[] = [];
    for (let i = 0; i < n; i++) {
      let s = b[n - 1 - i]!;
      for (const k of nonzero[i]!) s = dag.sub(s, dag.mul(L[i]![k]!, y[k]!));
      y[i] = s;
    }
    const x: Node[] = new Array<Node>(n);
    for (let i = n - 1; i >= 0; i--) {
      let s = dag.mul(y[i]!, invD[i]!);
      for (let k = i + 1; k < n; k++)
        if (!isZero(L[k]![i]!)) s = dag.sub(s, dag.mul(L[k]![i]!, x[k]!));
      x[i] = s;
    }
    return x.reverse();
  };
  return { solve, pivots };
}
