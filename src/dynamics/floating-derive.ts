/**
 * The closed form of a floating robot (issue 32): the base as a six-degree-of-freedom joint
 * in front of the tree's joints, with Pinocchio's free-flyer velocities
 *
 *   ν = [v; ω; q̇]   (v the base origin's velocity and ω the base's, both in base axes),
 *   τ = [f; n; τ_q] (the wrench on the base about its origin, base axes; the joint forces).
 *
 * In base axes nothing depends on where the base is: M is a function of the joints alone,
 * and gravity enters as its components g = Rᵀ g_world in base axes (three symbols; zero for
 * a robot in zero gravity). The equations are Lagrange's with the base's velocity a
 * quasi-velocity (Boltzmann-Hamel; the Euler-Poincaré equations of the base):
 *
 *   τ = M(q) ν̇ + C(q, ν) ν + G(q, g),
 *   (C ν)_base  = Ṁ_b ν + V ×* P,         P = M_b ν = [L; K],  V ×* P = [ω × L; ω × K + v × L],
 *   (C ν)_joint = Ṁ_j ν − ½ νᵀ (∂M/∂q_j) ν,                  Ṁ = Σ_k q̇_k ∂M/∂q_k,
 *
 * where M_b is M's six base rows, L and K the robot's linear momentum and angular momentum
 * about the base origin (Featherstone 2008 §2.12 for ×*; Marsden & Ratiu ch. 13). The joints'
 * rows are the 1988 paper's equations with ν for q̇: its Christoffel symbols over ν, the base's
 * "coordinates" having no partial derivatives. The blocks of M:
 *
 *   M_bb = [m E, −[h]×; [h]×, I_O]   the whole robot as one rigid body about the base origin
 *                                     (mass m, first moment h = m c, composite tensor I_O),
 *   M_bj = [R f; R n + p × R f]       the momentum (n, f) of the composite body of link j's
 *                                     subtree under joint j's unit motion, moved to frame 0
 *                                     by T_0j = (R, p),
 *   M_jj = D                          the bolted robot's (derive.ts),
 *
 * and G = [−m g; −h × g; G_q(g)], G_q the bolted robot's with gravity g (base axes).
 */
import { refuseCoupled } from '../robot/coupling-support';
import { withoutNegligible } from '../cas/negligible';
import { dot, Poly } from '../cas/poly';
import { Rational } from '../cas/rational';
import { DEFAULT_MAX_TERMS } from '../cas/term-budget';
import { baseVar, type BaseRole } from '../cas/variables';
import { RobotConfigError, type RobotModel } from '../robot/types';
import { massMatrixDerivatives } from './christoffel';
import {
  addInertia,
  compositeBodies,
  momentum,
  moveInertia,
  type SpatialInertia,
} from './composite-inertia';
import { derivePolys, withinBudget, type Derivation, type DeriveOptions } from './derive';
import { jointUnitMotion } from './link-jacobians';
import { tick } from './progress';
import { baseBodyPolys, robotPolys } from './robot-polys';
import { cross, matVec, vadd, ZERO3, type Vec3 } from './vec';

export interface FloatingDerivation {
  /**
   * The joints' block: the robot bolted at its base, gravity g in base axes (D = M_jj; its
   * Christoffel symbols are the q̇_j q̇_k terms of C ν; its G the joints' rows of G).
   */
  readonly joints: Derivation;
  /** the joints, n; M and the vectors have 6 + n rows */
  readonly n: number;
  /** the whole robot as one rigid body about the base origin, base axes: M_bb's entries */
  readonly whole: SpatialInertia;
  /** ν = [v_x v_y v_z ω_x ω_y ω_z q̇_1 … q̇_n] */
  readonly nu: readonly Poly[];
  /** ν̇ */
  readonly nuDot: readonly Poly[];
  /** gravity in base axes: the symbols g_x, g_y, g_z (zeros in zero gravity) */
  readonly gravity: Vec3;
  /** (6 + n)², symmetric */
  readonly M: readonly (readonly Poly[])[];
  /** C(q, ν) ν */
  readonly Cv: readonly Poly[];
  readonly G: readonly Poly[];
  /** the joints' friction (zero on the base's rows) */
  readonly friction: readonly Poly[];
  /** τ = M ν̇ + C ν + G + τ_f */
  readonly tau: readonly Poly[];
}

/** The base's velocities: [name, LaTeX symbol, axis] for v_x … ω_z. */
const VELOCITY: readonly (readonly [string, string, string])[] = ['x', 'y', 'z'].map(
  (k) => [`v_${k}`, 'v', k] as const,
);
const ANGULAR: readonly (readonly [string, string, string])[] = ['x', 'y', 'z'].map(
  (k) => [`w_${k}`, '\\omega', k] as const,
);
const BASE_VELOCITY = [...VELOCITY, ...ANGULAR];

const symbol = (name: string, role: BaseRole, latex: string) =>
  Poly.variable(baseVar(name, role, latex));

/** The names a floating robot's closed form gives its base's variables (not for parameters). */
export const BASE_SYMBOLS: readonly string[] = [
  ...BASE_VELOCITY.map(([t]) => t),
  ...BASE_VELOCITY.map(([t]) => `d${t}`),
  'g_x',
  'g_y',
  'g_z',
];

/** The robot with its base bolted down (its joints' closed form is the floating one's M_jj). */
function bolted(model: RobotModel): RobotModel {
  const rest: { -readonly [K in keyof RobotModel]?: RobotModel[K] } = { ...model };
  delete rest.base;
  delete rest.baseBody;
  return rest as RobotModel;
}

/**
 * The closed form of a floating robot within the term budget (TermBudgetExceeded past it,
 * with the robot's advice, as derive's).
 */
export function deriveFloating(model: RobotModel, options: DeriveOptions = {}): FloatingDerivation {
  refuseCoupled(model, "a floating base's closed form");
  const clash = model.symbols.filter((s) => BASE_SYMBOLS.includes(s));
  if (clash.length > 0)
    throw new RobotConfigError([
      {
        path: 'base',
        message: `is "floating": its closed form names the base's velocities and gravity ${BASE_SYMBOLS.join(', ')}; rename the parameter${clash.length > 1 ? 's' : ''} ${clash.join(', ')}`,
      },
    ]);
  const arithmetic = options.exact ? 'exact' : 'float';
  const fixed = robotPolys(bolted(model), arithmetic);
  const body = baseBodyPolys(model, arithmetic);
  // world gravity exactly zero: so is g in base axes at every orientation
  const gravity: Vec3 = fixed.gravity.every((g) => g.isZero())
    ? ZERO3
    : (['x', 'y', 'z'].map((k) => symbol(`g_${k}`, 'gravity', `g_{${k}}`)) as unknown as Vec3);
  const robot = { ...fixed, gravity };
  const maxTerms = options.maxTerms ?? DEFAULT_MAX_TERMS;
  // the joints' block in the joint angles (the quasi-velocities' form is written in q)
  const joints = derivePolys(robot, { ...options, method: 'energy', coordinates: 'joint' });
  return withinBudget(
    robot,
    maxTerms,
    "the floating base's rows",
    () =>
      floatingForm(joints, { M: body.mass, h: body.firstMoment, J: body.inertiaOrigin }, options),
    (f) => floatingSize(f),
  );
}

function floatingForm(
  d: Derivation,
  base: SpatialInertia,
  options: DeriveOptions,
): FloatingDerivation {
  const robot = d.robot;
  const n = d.n;
  const nv = 6 + n;
  const prune = (p: Poly) => withoutNegligible(p);
  // (the joints' derivation built them, in q by the energy route)
  const bodies = d.bodies ?? compositeBodies(robot, options);
  // the whole robot about O_0: the base's body and each root's subtree moved into frame 0
  let whole = base;
  robot.parents.forEach((p, r) => {
    if (p < 0) whole = addInertia(whole, moveInertia(bodies[r]!, robot.links[r]!.A));
  });
  const { M: m, h, J } = whole;
  const gravity = robot.gravity;
  const Z = Poly.ZERO;
  // M_bb = [m E, −[h]×; [h]×, I_O]: rows f (3), n (3); columns v (3), ω (3)
  const hx: Poly[][] = [
    [Z, h[2].neg(), h[1]],
    [h[2], Z, h[0].neg()],
    [h[1].neg(), h[0], Z],
  ];
  const M: Poly[][] = Array.from({ length: nv }, () => new Array<Poly>(nv).fill(Z));
  for (let r = 0; r < 3; r++)
    for (let s = 0; s < 3; s++) {
      M[r]![s] = r === s ? m : Z;
      M[r]![3 + s] = hx[r]![s]!.neg();
      M[3 + r]![s] = hx[r]![s]!;
      M[3 + r]![3 + s] = J[r]![s]!;
    }
  // M_bj: subtree j's momentum under joint j's unit motion, at O_0 in base axes
  for (let j = 0; j < n; j++) {
    const own = jointUnitMotion(robot, j);
    const nf = momentum(bodies[j]!, own.w, own.v);
    const { R, p } = d.T0[j]!;
    const f0 = matVec(R, [nf[3]!, nf[4]!, nf[5]!]);
    const n0 = vadd(matVec(R, [nf[0]!, nf[1]!, nf[2]!]), cross(p, f0));
    [...f0, ...n0].forEach((x, r) => (M[r]![6 + j] = M[6 + j]![r] = prune(x)));
  }
  for (let r = 0; r < 6; r++) for (let s = 0; s < 6; s++) M[r]![s] = prune(M[r]![s]!);
  for (let i = 0; i < n; i++) for (let k = 0; k < n; k++) M[6 + i]![6 + k] = d.D[i]![k]!;

  const nu = [
    ...BASE_VELOCITY.map(([t, l, k]) => symbol(t, 'velocity', `${l}_{${k}}`)),
    ...d.joints.map((j) => j.qd),
  ];
  const nuDot = [
    ...BASE_VELOCITY.map(([t, l, k]) => symbol(`d${t}`, 'acceleration', `\\dot{${l}}_{${k}}`)),
    ...d.joints.map((j) => j.qdd),
  ];
  // ∂M/∂q_k: the joints' block as the bolted derivation has it, the base's rows here
  const dD = d.dD ?? massMatrixDerivatives(d.D, d.joints, options);
  // w[k][a] = Σ_b ∂M_ab/∂q_k ν_b
  const w: Poly[][] = d.joints.map((joint, k) => {
    tick(options, 'christoffel', k, n);
    const row = (a: number): Poly[] =>
      a < 6
        ? M[a]!.map((x) => x.derivative(joint.dRules))
        : [...M[a]!.slice(0, 6).map((x) => x.derivative(joint.dRules)), ...dD[k]![a - 6]!];
    return Array.from({ length: nv }, (_, a) => prune(dot(row(a), nu)));
  });
  const qd = d.joints.map((j) => j.qd);
  const Mdot = (a: number) =>
    dot(
      w.map((wk) => wk[a]!),
      qd,
    );
  // the momentum P = M_b ν = [L; K] and V ×* P = [ω × L; ω × K + v × L]
  const P = M.slice(0, 6).map((row) => dot(row, nu));
  const L: Vec3 = [P[0]!, P[1]!, P[2]!];
  const K: Vec3 = [P[3]!, P[4]!, P[5]!];
  const v: Vec3 = [nu[0]!, nu[1]!, nu[2]!];
  const omega: Vec3 = [nu[3]!, nu[4]!, nu[5]!];
  const hamel = [...cross(omega, L), ...vadd(cross(omega, K), cross(v, L))];
  const half = Rational.HALF;
  const Cv = Array.from({ length: nv }, (_, a) =>
    prune(a < 6 ? Mdot(a).add(hamel[a]!) : Mdot(a).sub(dot(w[a - 6]!, nu).scale(half))),
  );
  // G = [−m g; −h × g; G_q(g)]
  const G = [...gravityVec(m, gravity), ...cross(h, gravity).map((x) => prune(x.neg())), ...d.G];
  const friction = [...new Array<Poly>(6).fill(Z), ...d.friction];
  const tau = M.map((row, a) => prune(dot(row, nuDot).add(Cv[a]!).add(G[a]!).add(friction[a]!)));
  return { joints: d, n, whole, nu, nuDot, gravity, M, Cv, G, friction, tau };
}

function gravityVec(m: Poly, g: Vec3): Poly[] {
  return g.map((x) => m.mul(x).neg());
}

/** Terms of M's upper triangle, C ν, G and τ. */
export function floatingSize(f: FloatingDerivation): number {
  let s = 0;
  f.M.forEach((row, a) => row.forEach((x, b) => (s += b >= a ? x.size : 0)));
  for (const xs of [f.Cv, f.G, f.tau]) for (const x of xs) s += x.size;
  return s;
}
