/**
 * The base parameters: the fewest linear combinations β of the standard parameters π with
 * Y_b(q, q̇, q̈) β = τ for every state (Gautier & Khalil 1990; Khalil & Dombre 2002, ch. 12).
 *
 * Found exactly and symbolically by Khalil's grouping rules, derived here from their physics
 * (the same rules as codegen/grouped-rne.ts, on Polys). From the last link to the first:
 * behind a revolute joint j, the mass M_j, the first moment MZ_j along its axis and the
 * inertia YY_j·diag(1, 1, 0) form a body symmetric about z_j whose energies do not depend
 * on q_j, so it acts on τ as if fixed to link j − 1: its parameters are added there (placed
 * with the parallel-axis theorem at O_j, orientation Rx(α_j)) and XX_j becomes XX_j − YY_j;
 * behind a prismatic joint, the whole tensor moves (R = Rx(α_j) Rz(θ_j)). Behind joint 1 what
 * moves acts on the fixed base: it leaves τ. Ia_1 behind a revolute joint 1 joins ZZ_1.
 *
 *   J' = R J Rᵀ + M (|p|² E − p pᵀ) + 2 (p·s') E − p s'ᵀ − s' pᵀ,  s' = R s,  MS' = s' + M p
 *
 * Each remaining entry of each link is a base parameter (suffix R when grouping changed it),
 * its regressor column the column of its own standard parameter; entries whose column is
 * identically zero (XX_1 of a first revolute joint, …) are not identifiable and leave. What
 * the rules leave dependent (parallel axes, …) is reduced by dependencies.ts, exactly; the
 * result is checked by the numerical rank of Y_b stacked over random states (evaluate.ts).
 *
 * A numeric geometry (every URDF import) takes the numeric route instead: the same grouping
 * rules on the parameters, with no closed form at all; a parameter acts on no torque when
 * its column of the numeric Newton-Euler regressor vanishes over random states; every
 * dependency the rules leave is found and applied by numeric-dependencies.ts (Gautier's QR),
 * which also finishes the symbolic route at the robot's numbers. Either way the count is the
 * numerical rank and Y_b has full column rank.
 */
import { Poly } from '../cas/poly';
import { Rational } from '../cas/rational';
import { fillDerivedValues, findVar, variableCount } from '../cas/variables';
import type { Derivation, DeriveOptions } from '../dynamics/derive';
import type { Mat3, Vec3 } from '../dynamics/vec';
import { toPoly, trigOf } from '../robot/to-poly';
import { reduceDependent } from './dependencies';
import { reduceNumerically, stackedRegressor } from './numeric-dependencies';
import { TermBudgetExceeded } from '../cas/term-budget';
import { regressor } from './regressor';
import {
  BODY_KEYS,
  type BodyKey,
  type IdentificationModel,
  type ParamKey,
  type StandardParam,
} from './standard-params';

export interface BaseParam {
  /** `ZZ2R`, `MX3`, `Ia2`, `Fv1` */
  readonly name: string;
  /** β as a linear combination of the standard parameters */
  readonly expression: Poly;
  /** the standard parameter whose regressor column is this one's */
  readonly column: number;
}

export interface BaseParameters {
  readonly idm: IdentificationModel;
  /**
   * The closed form the regressor came from; absent on the numeric route (a numeric
   * geometry, or a closed form past the term budget: Y and Y_b are then evaluated by the
   * numeric Newton-Euler regressor only, and are empty here).
   */
  readonly derivation?: Derivation;
  /** the standard parameters' regressor, n × P (empty on the numeric route) */
  readonly Y: readonly (readonly Poly[])[];
  readonly base: readonly BaseParam[];
  /** n × B: Y_b β = τ (empty on the numeric route: Y_b is Y's columns `base[k].column`) */
  readonly Yb: readonly (readonly Poly[])[];
  /** what the reduction could not do exactly */
  readonly notes: readonly string[];
}

type Body = { M: Poly; MS: Vec3; J: Mat3 };

export interface BaseOptions extends DeriveOptions {
  /**
   * `auto` (default): for a numeric geometry (every URDF import) the numeric route —
   * the grouping rules, then QR of the numeric Newton-Euler regressor, no closed form;
   * for a geometry with symbols the closed-form regressor and the exact search, then the
   * numeric reduction at the robot's numbers (and the numeric route if the closed form is
   * past the term budget);
   * `numeric`: the numeric Newton-Euler regressor only; `symbolic`: the closed form only.
   */
  readonly route?: 'auto' | 'numeric' | 'symbolic';
}

/** Whether the geometry (and gravity) are numbers: the numeric route can take it. */
function numericGeometry(idm: IdentificationModel): boolean {
  return idm.robot.model.symbols.every((s) => idm.model.values[s] !== undefined);
}

export function baseParameters(
  idm: IdentificationModel,
  options: BaseOptions = {},
): BaseParameters {
  const route = options.route ?? 'auto';
  if (route === 'numeric' || (route === 'auto' && idm.robot.model.symbols.length === 0))
    return grouped(idm, undefined);
  if (route === 'auto' && numericGeometry(idm))
    try {
      return grouped(idm, regressor(idm, options));
    } catch (e) {
      if (e instanceof TermBudgetExceeded) {
        const b = grouped(idm, undefined);
        return {
          ...b,
          notes: [
            `the closed-form regressor is past the term budget: the base parameters come from the numeric Newton-Euler regressor, and Y_b is not printed`,
            ...b.notes,
          ],
        };
      }
      throw e;
    }
  return grouped(idm, regressor(idm, options));
}

/**
 * Khalil's grouping rules, then the exact reduction of what they leave (with a closed-form
 * regressor) and the numeric one. Without `reg`, a parameter acts on no torque when its
 * column of the numeric regressor vanishes over random states.
 */
function grouped(
  idm: IdentificationModel,
  reg: { derivation: Derivation; Y: readonly (readonly Poly[])[] } | undefined,
): BaseParameters {
  const Y = reg?.Y ?? [];
  const n = idm.robot.n;
  const geometry = idm.robot.model;
  const index = new Map(idm.params.map((p, k) => [`${p.key}${p.link}`, k]));
  const variable = (key: ParamKey, j: number) => {
    const k = index.get(`${key}${j}`);
    return k === undefined ? Poly.ZERO : Poly.variable(idm.params[k]!.variable);
  };
  const bodies: Body[] = Array.from({ length: n }, (_, j) => {
    const [xx, xy, xz, yy, yz, zz, mx, my, mz, m] = BODY_KEYS.map((k) => variable(k, j)) as Poly[];
    return {
      M: m!,
      MS: [mx!, my!, mz!],
      J: [
        [xx!, xy!, xz!],
        [xy!, yy!, yz!],
        [xz!, yz!, zz!],
      ],
    };
  });
  const extra = new Map<string, Poly>(); // Ia, Fv, Fc per link
  for (const p of idm.params)
    if (p.key === 'Ia' || p.key === 'Fv' || p.key === 'Fc')
      extra.set(`${p.key}${p.link}`, Poly.variable(p.variable));
  for (let j = n - 1; j >= 0; j--) {
    const l = geometry.links[j]!;
    const body = bodies[j]!;
    const alpha = trigOf(toPoly(l.alpha.expr));
    const Rx: Mat3 = [
      [Poly.ONE, Poly.ZERO, Poly.ZERO],
      [Poly.ZERO, alpha.cos, alpha.sin.neg()],
      [Poly.ZERO, alpha.sin, alpha.cos],
    ];
    let moved: Body;
    let R: Mat3;
    if (l.type === 'R') {
      const YY = body.J[1][1];
      moved = {
        M: body.M,
        MS: [Poly.ZERO, Poly.ZERO, body.MS[2]],
        J: diag(YY, YY, Poly.ZERO),
      };
      bodies[j] = {
        M: Poly.ZERO,
        MS: [body.MS[0], body.MS[1], Poly.ZERO],
        J: sym((r, c) =>
          r === 0 && c === 0
            ? body.J[0][0].sub(YY)
            : r === 1 && c === 1
              ? Poly.ZERO
              : body.J[r]![c]!,
        ),
      };
      R = Rx;
    } else {
      moved = { M: Poly.ZERO, MS: [Poly.ZERO, Poly.ZERO, Poly.ZERO], J: body.J };
      bodies[j] = { M: body.M, MS: body.MS, J: diag(Poly.ZERO, Poly.ZERO, Poly.ZERO) };
      const th = trigOf(toPoly(l.theta.expr));
      R = matMul(Rx, [
        [th.cos, th.sin.neg(), Poly.ZERO],
        [th.sin, th.cos, Poly.ZERO],
        [Poly.ZERO, Poly.ZERO, Poly.ONE],
      ]);
    }
    if (j === 0) {
      if (l.type === 'R') {
        const Ia = extra.get('Ia0') ?? Poly.ZERO;
        const b = bodies[0]!;
        bodies[0] = {
          ...b,
          J: sym((r, c) => (r === 2 && c === 2 ? b.J[2][2].add(Ia) : b.J[r]![c]!)),
        };
        extra.delete('Ia0');
      }
      continue;
    }
    const a = toPoly(l.a.expr);
    const d = toPoly(l.d.expr);
    const p: Vec3 = [a, alpha.sin.mul(d).neg(), alpha.cos.mul(d)];
    bodies[j - 1] = addBody(bodies[j - 1]!, place(moved, R, p));
  }
  // the numeric route: which standard parameters act on some torque at random states (the
  // same stacked regressor then finds the dependencies)
  const all = reg
    ? undefined
    : stackedRegressor(
        idm,
        idm.params.map((_, k) => k),
      );
  const largest = all ? Math.max(0, ...all.norms) : 0;
  const acts = all ? Array.from(all.norms, (x) => x > 1e-10 * largest) : undefined;
  const base: BaseParam[] = [];
  for (let j = 0; j < n; j++) {
    const b = bodies[j]!;
    const entries: Record<BodyKey, Poly> = {
      XX: b.J[0][0],
      XY: b.J[0][1],
      XZ: b.J[0][2],
      YY: b.J[1][1],
      YZ: b.J[1][2],
      ZZ: b.J[2][2],
      MX: b.MS[0],
      MY: b.MS[1],
      MZ: b.MS[2],
      M: b.M,
    };
    const add = (key: ParamKey, e: Poly) => {
      if (e.isZero()) return;
      const column = index.get(`${key}${j}`)!;
      if (acts ? !acts[column] : Y.every((row) => row[column]!.isZero())) return; // acts on no torque
      const own = Poly.variable(idm.params[column]!.variable);
      base.push({ name: `${key}${j + 1}${e.equals(own) ? '' : 'R'}`, expression: e, column });
    };
    for (const key of BODY_KEYS) add(key, entries[key]);
    for (const key of ['Ia', 'Fv', 'Fc'] as const) {
      const e = extra.get(`${key}${j}`);
      if (e) add(key, e);
    }
  }
  const result: BaseParameters = {
    idm,
    ...(reg ? { derivation: reg.derivation } : {}),
    Y,
    base,
    Yb: Y.map((row) => base.map((b) => row[b.column]!)),
    notes: [],
  };
  // what the exact search leaves (ratios such as tan α, …): numerically, to full rank
  return reg ? reduceNumerically(reduceDependent(result)) : reduceNumerically(result, all);
}

/** Y_b β for the base parameters as expressions of π: τ again, exactly (a check). */
export function baseTorques(b: BaseParameters): Poly[] {
  return b.Yb.map((row) => Poly.sum(row.map((y, k) => y.mul(b.base[k]!.expression))));
}

/** The value of each base parameter from the standard parameters' values. */
export function baseValues(b: BaseParameters, standard: readonly number[]): number[] {
  // the expressions hold the geometry's symbols (a2, d3) and constant sines, besides π
  const values = new Float64Array(variableCount()).fill(NaN);
  for (const [name, x] of Object.entries(b.idm.model.values)) {
    const v = findVar(name);
    if (v && v.kind === 'param') values[v.index] = x;
  }
  fillDerivedValues(values);
  b.idm.params.forEach((p, k) => (values[p.variable.index] = standard[k]!));
  return b.base.map((x) => x.expression.evaluate(values));
}

export function standardParamOf(b: BaseParameters, x: BaseParam): StandardParam {
  return b.idm.params[x.column]!;
}

function sym(f: (r: number, c: number) => Poly): Mat3 {
  const m = [0, 1, 2].map((r) => [0, 1, 2].map((c) => (c >= r ? f(r, c) : Poly.ZERO)));
  for (let r = 0; r < 3; r++) for (let c = 0; c < r; c++) m[r]![c] = m[c]![r]!;
  return m as unknown as Mat3;
}

function diag(a: Poly, b: Poly, c: Poly): Mat3 {
  return sym((r, k) => (r !== k ? Poly.ZERO : [a, b, c][r]!));
}

const dot3 = (a: readonly Poly[], b: readonly Poly[]) =>
  a[0]!.mul(b[0]!).add(a[1]!.mul(b[1]!)).add(a[2]!.mul(b[2]!));

function matVec(A: Mat3, x: Vec3): Vec3 {
  return [dot3(A[0], x), dot3(A[1], x), dot3(A[2], x)];
}

function matMul(A: Mat3, B: Mat3): Mat3 {
  const col = (c: number) => [B[0][c]!, B[1][c]!, B[2][c]!];
  return A.map((row) => [0, 1, 2].map((c) => dot3(row, col(c)))) as unknown as Mat3;
}

function addBody(x: Body, y: Body): Body {
  return {
    M: x.M.add(y.M),
    MS: [x.MS[0].add(y.MS[0]), x.MS[1].add(y.MS[1]), x.MS[2].add(y.MS[2])],
    J: sym((r, c) => x.J[r]![c]!.add(y.J[r]![c]!)),
  };
}

/** The body placed at p with orientation R, about the new origin (module comment). */
function place(b: Body, R: Mat3, p: Vec3): Body {
  const s = matVec(R, b.MS);
  const Mp: Vec3 = [p[0].mul(b.M), p[1].mul(b.M), p[2].mul(b.M)];
  const pp = dot3(p, Mp);
  const ps = dot3(p, s).scale(Rational.of(2n));
  const RJ = matMul(R, b.J);
  const RJRt = sym((r, c) => dot3(RJ[r]!, R[c]!));
  return {
    M: b.M,
    MS: [s[0].add(Mp[0]), s[1].add(Mp[1]), s[2].add(Mp[2])],
    J: sym((r, c) => {
      let x = RJRt[r]![c]!.sub(p[r]!.mul(Mp[c]!)).sub(p[r]!.mul(s[c]!)).sub(s[r]!.mul(p[c]!));
      if (r === c) x = x.add(pp).add(ps);
      return x;
    }),
  };
}
