/**
 * The base parameters: the fewest linear combinations β of the standard parameters π with
 * Y_b(q, q̇, q̈) β = τ for every state (Gautier & Khalil 1990; Khalil & Dombre 2002, ch. 12).
 *
 * Found exactly and symbolically by Khalil's grouping rules (algorithms/grouping.ts, the
 * one writing of them, here on polynomials; the code generator's grouped recursion runs the
 * same on DAG nodes): behind a revolute joint j, M_j, MZ_j and YY_j·diag(1, 1, 0) move to
 * link j − 1 and XX_j becomes XX_j − YY_j; behind a prismatic joint the whole tensor moves;
 * behind joint 1 what moves leaves τ, and Ia_1 behind a revolute joint 1 joins ZZ_1.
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
import { placementPolys } from '../dynamics/robot-polys';
import { Poly } from '../cas/poly';
import { polyField } from '../cas/poly-field';
import type { BodyAtOrigin } from '../spatial/inertia';
import { groupInertias, type GroupingLink } from '../algorithms/grouping';
import { jointPlacement } from '../model/joint-placement';
import type { TrigField } from '../spatial/field';
import { fillDerivedValues, findVar, variableCount } from '../cas/variables';
import type { Derivation, DeriveOptions } from '../dynamics/derive';
import { toPoly, trigOf } from '../robot/to-poly';
import { parentsOf } from '../model/robot-scalars';
import { reduceDependent } from './dependencies';
import { reduceNumerically, stackedRegressor } from './numeric-dependencies';
import { TermBudgetExceeded } from '../cas/term-budget';
import { regressor } from './regressor';
import { RobotConfigError } from '../robot/types';
import {
  BODY_KEYS,
  type BodyKey,
  type IdentificationModel,
  type ParamKey,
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

type Body = BodyAtOrigin<Poly>;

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

/**
 * Polynomials with the sines and cosines of constant angles (robot/to-poly.ts's trigOf): what
 * a placement at q = 0 needs (no joint variable appears there).
 */
const POLY_TRIG: TrigField<Poly> = {
  ...polyField,
  sin: (p) => trigOf(p).sin,
  cos: (p) => trigOf(p).cos,
};

/** Whether the geometry (and gravity) are numbers: the numeric route can take it. */
function numericGeometry(idm: IdentificationModel): boolean {
  return idm.robot.model.symbols.every((s) => idm.model.values[s] !== undefined);
}

export function baseParameters(
  idm: IdentificationModel,
  options: BaseOptions = {},
): BaseParameters {
  const route = options.route ?? 'auto';
  // coupled joints (issue 33): the projected numeric regressor (the closed-form regressor is
  // the tree's, every joint its own)
  if (idm.coupling) {
    if (route === 'symbolic' || !numericGeometry(idm))
      throw new RobotConfigError([
        {
          path: idm.model.coupling ? 'coupling' : 'links',
          message:
            'coupled joints are identified on the numeric route: give every geometry symbol a number (the closed-form regressor is for independent joints so far)',
        },
      ]);
    return grouped(idm, undefined);
  }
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
  const parents = parentsOf(geometry);
  const grouping = groupInertias(
    polyField,
    geometry.links.map((l, j): GroupingLink<Poly> => {
      const o = l.origin;
      // the one placement at q = 0 (model/joint-placement.ts), in polynomials
      const exact = (x: { expr: Parameters<typeof toPoly>[0] }) => toPoly(x.expr);
      const placement = () => placementPolys(o!.xyz, o!.rpy, `links[${j}]`, 'exact');
      const axis = o?.axis.map(exact);
      const at = axis?.findIndex((x) => x.constantValue()?.abs().isOne() === true) ?? -1;
      return {
        type: l.type,
        axis: !axis
          ? 2
          : at >= 0 && axis.every((x, i) => i === at || x.isZero())
            ? (at as 0 | 1 | 2)
            : undefined,
        parent: parents[j]!,
        ...jointPlacement(POLY_TRIG, {
          theta: exact(l.theta),
          d: exact(l.d),
          a: exact(l.a),
          alpha: exact(l.alpha),
          ...(o
            ? {
                origin: {
                  get F() {
                    return placement().R;
                  },
                  get xyz() {
                    return placement().p;
                  },
                },
              }
            : {}),
        }),
      };
    }),
    bodies,
    extra.get('Ia0') ?? Poly.ZERO,
  );
  bodies.splice(0, n, ...grouping.bodies);
  // joint 1's actuator inertia is then part of ZZ_1, no parameter of its own
  if (grouping.actuatorInZZ1) extra.delete('Ia0');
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
