/**
 * The derivation pipeline: robot → RobotPolys → T_0i → D, Christoffel symbols, C, G, τ.
 *
 * Conventions (stated once): the equation of motion is
 *   τ = D(q) q̈ + C(q, q̇) q̇ + G(q),
 * D includes the actuator inertias on its diagonal, and G = ∂V/∂q with
 * V = −Σ m_i g·p_ci is on the same side as the torque: the torque that holds the arm
 * still. All indices in this module are 0-based; joint i is q_{i+1} in printed output.
 */
import { withoutNegligible } from '../cas/negligible';
import { dot, type Poly } from '../cas/poly';
import { DEFAULT_MAX_TERMS, TermBudgetExceeded, withTermBudget } from '../cas/term-budget';
import type { RobotModel } from '../robot/types';
import {
  christoffelSymbols,
  coriolisMatrix,
  coriolisVector,
  jointTorques,
  massMatrixDerivatives,
} from './christoffel';
import type { JointSymbols } from './joint';
import { compositeBodies, massMatrixComposite, type SpatialInertia } from './composite-inertia';
import { gravityFromMoments } from './gravity';
import {
  absoluteChains,
  absoluteForm,
  inJointCoordinates,
  type AbsoluteForm,
  type Chains,
} from './absolute-angles';
import { lagrangeEuler } from './lagrange-euler';
import { linkJacobians } from './link-jacobians';
import { tick, type RunControl } from './progress';
import { robotPolys, type RobotPolys } from './robot-polys';
import { sizeAdvice } from './size-advice';
import { deriveCoupled, type CoupledForm } from './coupled-derive';
import { baseTransforms } from './transforms';
import { matVec, type Transform } from './vec';

/**
 * `energy` (default): link Jacobians in link frames by the Newton-Euler velocity
 * recursion (link-jacobians.ts); D = M by composite rigid bodies, the kinetic energy
 * T = ½ q̇ᵀ D q̇ (composite-inertia.ts); G = ∂V/∂q from the subchains' first moments
 * (gravity.ts); the Christoffel symbols from D. Written in scalar form these are the
 * paper's equations, and both routes give structurally equal canonical polynomials
 * (tested).
 * `lagrange-euler`: the 1988 paper's formulas (2.6)-(2.9) with U_ij = ∂T_0i/∂q_j,
 * the paper's H_ikm as the velocity coefficients.
 */
export type Method = 'energy' | 'lagrange-euler';
export const METHODS: readonly Method[] = ['energy', 'lagrange-euler'];

/**
 * The coordinates the closed form is built (and printed) in. `joint`: q. `absolute`: along
 * each chain of parallel revolute axes the absolute angles φ_k = q_a + … + q_k
 * (absolute-angles.ts), where a planar arm's equations have O(n³) terms instead of O(n⁵);
 * D, the Christoffel symbols and G in q then follow from them exactly when asked for.
 * `auto` (default): `absolute` for the energy route when some chain has at least
 * ABSOLUTE_FROM joints, else `joint` (a PUMA's or a UR5's two or three parallel axes
 * print shortest in q, as textbooks show them).
 */
export type Coordinates = 'auto' | 'joint' | 'absolute';
export const COORDINATES: readonly Coordinates[] = ['auto', 'joint', 'absolute'];
export const ABSOLUTE_FROM = 4;

export interface Derivation {
  readonly method: Method;
  readonly robot: RobotPolys;
  readonly n: number;
  readonly joints: readonly JointSymbols[];
  /** T_0i for i = 1…n (index i−1). */
  readonly T0: readonly Transform[];
  /** D = M, symmetric, actuator inertias included. */
  readonly D: readonly (readonly Poly[])[];
  /** dD[k][i][j] = ∂D_ij/∂q_k, where the route computed them (`energy`; the paper's route does not). */
  readonly dD?: readonly (readonly (readonly Poly[])[])[];
  /**
   * bodies[k]: link k's subtree as one rigid body about O_k (composite-inertia.ts), where the
   * route built them (`energy` in q): a floating base's blocks are made of them too.
   */
  readonly bodies?: readonly SpatialInertia[];
  /** c[i][j][k]: Christoffel symbols of the first kind (= the paper's H_ijk), symmetric in j, k. */
  readonly christoffel: readonly (readonly (readonly Poly[])[])[];
  /** C(q, q̇) with Ḋ − 2C skew-symmetric. */
  readonly C: readonly (readonly Poly[])[];
  /** C(q, q̇) q̇ */
  readonly Cqd: readonly Poly[];
  readonly G: readonly Poly[];
  /** τ_f,i = Fv_i q̇_i + Fc_i sgn(q̇_i): the joints' friction (zero without a `friction` entry) */
  readonly friction: readonly Poly[];
  /** τ_i = F_i = Σ_k D_ik q̈_k + (C q̇)_i + G_i + τ_f,i */
  readonly tau: readonly Poly[];
  /** Potential energy V = −Σ m_i g·p_ci (p_ci = T_0i r_i), so that G = ∂V/∂q. */
  readonly V: Poly;
  /**
   * The closed form in absolute angles, when it was built in them (Coordinates): then
   * D, the Christoffel symbols and G above are made from it when first read, within the
   * same term budget, and the report prints this form.
   */
  readonly absolute?: AbsoluteForm;
  /**
   * Mimic joints (issue 33; coupled-derive.ts): the equations are in the independent joints
   * (`joints`), the transforms and any kept mimic variables in the tree's.
   */
  readonly coupled?: CoupledForm;
}

export interface DeriveOptions extends RunControl {
  method?: Method;
  /**
   * The most terms the expanded closed form may have (DEFAULT_MAX_TERMS); the work of
   * deriving it is bounded in proportion (cas/term-budget.ts). Past it, TermBudgetExceeded.
   */
  maxTerms?: number;
  /**
   * Keep every number exact (BigInt rationals, constant angles as sin/cos variable pairs),
   * as the closed form was before measured numbers became doubles. Default false: decimals
   * and the sines and cosines of constant angles are floating point (cas/real.ts).
   */
  exact?: boolean;
  /** `auto` unless given (Coordinates) */
  coordinates?: Coordinates;
}

/**
 * Derives the closed form within its term budget: a robot whose expanded equations would
 * be too large (generic twists) stops early with TermBudgetExceeded, saying where.
 */
export function derive(model: RobotModel, options: DeriveOptions = {}): Derivation {
  if (model.coupling || model.links.some((l) => l.mimic)) return deriveCoupled(model, options);
  return derivePolys(robotPolys(model, options.exact ? 'exact' : 'float'), options);
}

/**
 * `derive` for a robot already made Polys (the identification's, whose inertials are the
 * standard-parameter symbols).
 */
export function derivePolys(robot: RobotPolys, options: DeriveOptions = {}): Derivation {
  const maxTerms = options.maxTerms ?? DEFAULT_MAX_TERMS;
  return withinBudget(
    robot,
    maxTerms,
    'the finished equations',
    () => deriveUnbounded(robot, options, maxTerms),
    derivationSize,
  );
}

/**
 * `build` within the term budget, and its result no larger than it (`size`, measured at
 * `stage`); past either, TermBudgetExceeded with the robot's advice (size-advice.ts).
 */
export function withinBudget<T>(
  robot: RobotPolys,
  maxTerms: number,
  stage: string,
  build: () => T,
  size: (x: T) => number,
): T {
  try {
    const x = withTermBudget(maxTerms, build);
    const terms = size(x);
    if (terms > maxTerms) throw new TermBudgetExceeded(maxTerms, stage, terms);
    return x;
  } catch (e) {
    if (e instanceof TermBudgetExceeded) e.advice ??= sizeAdvice(robot.model);
    throw e;
  }
}

/** D, the Christoffel symbols and G: what every route builds, and the rest follows from. */
type Form = Pick<Derivation, 'D' | 'christoffel' | 'G'>;

function deriveUnbounded(robot: RobotPolys, options: DeriveOptions, maxTerms: number): Derivation {
  const method = options.method ?? 'energy';
  const joints = robot.links.map((l) => l.joint);
  const T0 = baseTransforms(robot, options);
  const V = once(() => potentialEnergy(robot, T0));
  const friction = robot.links.map((l, i) =>
    l.friction.viscous.mul(joints[i]!.qd).add(l.friction.coulomb.mul(joints[i]!.sgn)),
  );
  let form: () => Form;
  let dD: Poly[][][] | undefined;
  let bodies: SpatialInertia[] | undefined;
  let absolute: AbsoluteForm | undefined;
  // measured (floating-point) coefficients: negligible terms go (cas/negligible.ts), before
  // anything is built from D, c and G, so that τ = D q̈ + C q̇ + G still holds term by term
  const prune = (ps: Poly[]) => ps.map((p) => withoutNegligible(p));
  const chains = absoluteChains(robot);
  if (method === 'lagrange-euler') {
    const le = lagrangeEuler(robot, T0, options);
    const f = { D: le.D.map(prune), christoffel: le.H.map((h) => h.map(prune)), G: prune(le.G) };
    form = () => f;
  } else if (inAbsoluteAngles(chains, options.coordinates ?? 'auto')) {
    const J = linkJacobians(robot, options);
    const phi = absoluteForm(robot, chains, J, V(), withoutNegligible, options);
    absolute = phi;
    // q's forms are O(n⁵) for a planar arm: built within the budget only when read
    form = once(() =>
      withinBudget(
        robot,
        maxTerms,
        'the equations in joint coordinates',
        () => inJointCoordinates(phi),
        (f) => formSize(f, friction, robot.n),
      ),
    );
  } else {
    const J = linkJacobians(robot, options);
    bodies = compositeBodies(robot, options);
    const D = massMatrixComposite(robot, J, bodies).map(prune);
    dD = massMatrixDerivatives(D, joints, options);
    const f = {
      D,
      christoffel: christoffelSymbols(dD, options),
      G: prune(gravityFromMoments(robot, bodies, options)),
    };
    form = () => f;
  }
  // C, C q̇, τ and V are built when first asked for: they repeat D, c and G (the printed
  // report and `derive --format json` show them from those), and for a 7-joint arm they
  // were a third of the derivation's time
  const C = once(() => coriolisMatrix(form().christoffel, joints));
  const Cqd = once(() => coriolisVector(C(), joints));
  const tau = once(() =>
    jointTorques(form().D, Cqd(), form().G, joints).map((t, i) => t.add(friction[i]!)),
  );
  tick(options, 'equations', 1, 1);
  return {
    method,
    robot,
    n: robot.n,
    joints,
    T0,
    get D() {
      return form().D;
    },
    ...(dD ? { dD } : {}),
    ...(bodies ? { bodies } : {}),
    get christoffel() {
      return form().christoffel;
    },
    get C() {
      return C();
    },
    get Cqd() {
      return Cqd();
    },
    get G() {
      return form().G;
    },
    friction,
    get tau() {
      return tau();
    },
    get V() {
      return V();
    },
    ...(absolute ? { absolute } : {}),
  };
}

/** Coordinates `auto`: absolute angles when some chain of parallel axes has ABSOLUTE_FROM joints. */
function inAbsoluteAngles(chains: Chains, coordinates: Coordinates): boolean {
  if (coordinates === 'joint') return false;
  const longest = Math.max(...chains.chain.map((c) => c.length));
  return longest >= 2 && (coordinates === 'absolute' || longest >= ABSOLUTE_FROM);
}

function once<T>(make: () => T): () => T {
  let value: T | undefined;
  return () => (value ??= make());
}

/** V = −Σ_i m_i g·(R_0i r_i + p_0i) = −Σ_i g·(R_0i m_i r_i + m_i p_0i) */
export function potentialEnergy(robot: RobotPolys, T0: readonly Transform[]): Poly {
  const a: Poly[] = [];
  const b: Poly[] = [];
  robot.links.forEach((link, i) => {
    const Rmr = matVec(T0[i]!.R, link.firstMoment);
    for (let k = 0; k < 3; k++) {
      a.push(robot.gravity[k]!.neg(), robot.gravity[k]!.mul(link.mass).neg());
      b.push(Rmr[k]!, T0[i]!.p[k]!);
    }
  });
  return dot(a, b);
}

/**
 * Total number of terms in D, the Christoffel symbols (j ≤ k), G and τ: of the form that
 * is printed, the absolute angles' when the derivation was built in them (there τ_φ's;
 * τ_q is its sums along the chains).
 */
export function derivationSize(d: Derivation): number {
  return formSize(d.absolute ?? d, d.friction, d.n);
}

function formSize(f: Form, friction: readonly Poly[], n: number): number {
  let s = 0;
  for (let i = 0; i < n; i++) {
    for (let k = i; k < n; k++) s += f.D[i]![k]!.size;
    for (let j = 0; j < n; j++) for (let k = j; k < n; k++) s += f.christoffel[i]![j]![k]!.size;
    s += f.G[i]!.size + torqueSize(f, friction[i]!, n, i);
  }
  return s;
}

/**
 * |τ_i| without building τ_i: its parts Σ_k D_ik q̈_k, Σ_{j≤k} (2 − δ_jk) c_ijk q̇_j q̇_k,
 * G_i and Fv_i q̇_i + Fc_i sgn(q̇_i) share no monomial (they differ in q̈, in the degree in
 * q̇ and in sgn; D, c and G hold none of these), and a nonzero c_ijk stays nonzero doubled,
 * so nothing cancels: |τ_i| = Σ_k |D_ik| + Σ_{j≤k} |c_ijk| + |G_i| + |τ_f,i| (tested).
 */
function torqueSize(f: Form, friction: Poly, n: number, i: number): number {
  let s = f.G[i]!.size + friction.size;
  for (let k = 0; k < n; k++) s += f.D[i]![k]!.size;
  for (let j = 0; j < n; j++) for (let k = j; k < n; k++) s += f.christoffel[i]![j]![k]!.size;
  return s;
}
