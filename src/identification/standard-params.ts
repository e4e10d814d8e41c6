/**
 * The identification model: the robot's geometry with its inertial parameters replaced by
 * unknowns, the standard parameters of Khalil & Kleinfinger (1986) and Gautier & Khalil
 * (1990), per link j:
 *
 *   XXj XYj XZj YYj YZj ZZj   the inertia tensor about the origin O_j of link frame j
 *   MXj MYj MZj               the first moments m_j·r_j (r_j the centre of mass)
 *   Mj                        the mass
 *   Iaj                       the actuator inertia
 *   Fvj Fcj                   viscous and Coulomb friction (with `friction`)
 *
 * Link frames are Khalil's, the modified DH frames: z_j along joint j's axis, O_j on it.
 * For a robot given in modified DH they are its own link frames, and for one in the urdf
 * convention its joint frames (Khalil's rules then apply to the joints along a coordinate
 * axis of their frame, algorithms/grouping.ts); for one in standard DH,
 * link j's parameters are taken in the frame of its own joint (standard frame j−1 turned by
 * θ_j and moved by d_j along z_{j−1}; standard frame j is that frame · Tx(a_j) Rx(α_j)),
 * so that one set of grouping rules serves both (base-params.ts). τ is linear in these
 * parameters: the derivation's origin-frame formulas use m, m·r and the tensor about O_j
 * only (robot-polys.ts), never m and r apart.
 */
import { refuseFloating } from '../robot/base-support';
import { couplingOf, type Coupling } from '../model/coupling';
import { Poly } from '../cas/poly';
import { paramVar, type VarInfo } from '../cas/variables';
import { derivePolys, type Derivation, type DeriveOptions } from '../dynamics/derive';
import { robotPolys, type LinkPolys, type RobotPolys } from '../dynamics/robot-polys';
import type { Mat3, Vec3 } from '../dynamics/vec';
import { numericRobot, type Mat3n, type Vec3n } from '../numeric/numeric-robot';
import { parseRobotOrThrow } from '../robot/parse';
import { RobotConfigError, type RobotModel } from '../robot/types';
import { STANDARD_PARAMETER_NAMES, type StandardParameterName } from '../spatial/inertia';
import { parentsOf } from '../model/robot-scalars';

/** A link's 10 standard parameters, in Khalil's order (spatial/inertia.ts). */
export const BODY_KEYS = STANDARD_PARAMETER_NAMES;
export type BodyKey = StandardParameterName;
export type ParamKey = BodyKey | 'Ia' | 'Fv' | 'Fc';

export interface StandardParam {
  /** `XX2`, `MY3`, `Ia1`, `Fv4` */
  readonly name: string;
  /** 0-based link */
  readonly link: number;
  readonly key: ParamKey;
  readonly variable: VarInfo;
}

export interface IdentificationModel {
  /** the robot as given */
  readonly model: RobotModel;
  /** its geometry in modified DH, inertials as the standard-parameter symbols */
  readonly robot: RobotPolys;
  readonly params: readonly StandardParam[];
  readonly friction: boolean;
  /**
   * Coupled joints (issue 33): the regressor is the tree's projected, Y_y = Gᵀ Y(q(y), G ẏ,
   * G ÿ), the states and logs in y, the standard parameters still every link's
   */
  readonly coupling?: Coupling;
}

export interface IdentificationOptions {
  /** viscous and Coulomb friction parameters for every joint (also when a link has a `friction` entry) */
  readonly friction?: boolean;
}

export function identificationModel(
  model: RobotModel,
  options: IdentificationOptions = {},
): IdentificationModel {
  refuseFloating(model, 'identification');
  const coupling = couplingOf(model);
  const friction =
    options.friction === true ||
    model.links.some(
      (l) => l.friction.viscous.source.trim() !== '0' || l.friction.coulomb.source.trim() !== '0',
    );
  const n = model.links.length;
  const keys: ParamKey[] = [...BODY_KEYS, 'Ia', ...(friction ? (['Fv', 'Fc'] as const) : [])];
  const names = Array.from({ length: n }, (_, j) => keys.map((k) => `${k}${j + 1}`)).flat();
  // the inertial symbols are replaced; those left (geometry, gravity) must not clash
  const geometry = parseRobotOrThrow(geometryDoc(model));
  const clash = names.filter((s) => geometry.symbols.includes(s));
  if (clash.length > 0)
    throw new RobotConfigError(
      clash.map((s) => ({
        path: `values.${s}`,
        message: `"${s}" names a standard inertial parameter in identification: rename the symbol`,
      })),
    );
  const base = robotPolys(geometry);
  const params: StandardParam[] = [];
  const links = base.links.map((l, j): LinkPolys => {
    const v = (key: ParamKey) => {
      const variable = paramVar(`${key}${j + 1}`);
      params.push({ name: variable.name, link: j, key, variable });
      return Poly.variable(variable);
    };
    const [xx, xy, xz, yy, yz, zz, mx, my, mz, m] = BODY_KEYS.map(v) as [
      Poly,
      Poly,
      Poly,
      Poly,
      Poly,
      Poly,
      Poly,
      Poly,
      Poly,
      Poly,
    ];
    const J: Mat3 = [
      [xx, xy, xz],
      [xy, yy, yz],
      [xz, yz, zz],
    ];
    const Ia = v('Ia');
    return {
      ...l,
      mass: m,
      com: [Poly.ZERO, Poly.ZERO, Poly.ZERO],
      firstMoment: [mx, my, mz] as Vec3,
      inertiaOrigin: J,
      inertiaCom: J,
      Ia,
      friction: friction
        ? { viscous: v('Fv'), coulomb: v('Fc') }
        : { viscous: Poly.ZERO, coulomb: Poly.ZERO },
    };
  });
  return { model, robot: { ...base, links }, params, friction, ...(coupling ? { coupling } : {}) };
}

/** The closed form over the standard parameters (τ linear in them). */
export function deriveIdentification(
  idm: IdentificationModel,
  options: DeriveOptions = {},
): Derivation {
  return derivePolys(idm.robot, options);
}

/**
 * The robot's geometry in modified DH (Craig/Khalil): for standard DH, row j takes a_{j−1},
 * α_{j−1} of the table (its parent's on a tree; 0 for a link on the base), θ_j and d_j its
 * own; inertials as placeholders.
 */
function geometryDoc(model: RobotModel): Record<string, unknown> {
  if (model.convention === 'urdf')
    // a urdf joint's frame is its link's frame: the geometry as it is
    return {
      name: model.name,
      convention: 'urdf',
      inertiaFrame: 'origin',
      gravity: model.gravity.map((g) => g.source),
      links: model.links.map((l) => ({
        type: l.type,
        ...(l.parent !== undefined ? { parent: l.parent + 1 } : {}),
        xyz: l.origin!.xyz.map((x) => x.source),
        rpy: l.origin!.rpy.map((x) => x.source),
        axis: l.origin!.axis.map((x) => x.source),
        mass: '0',
      })),
      values: model.values,
    };
  const parents = parentsOf(model);
  const standard = model.convention === 'standard';
  return {
    name: model.name,
    convention: 'modified',
    inertiaFrame: 'origin',
    gravity: model.gravity.map((g) => g.source),
    links: model.links.map((l, j) => {
      const parent = parents[j]!;
      const prev = parent >= 0 ? model.links[parent]! : undefined;
      return {
        type: l.type,
        ...(l.parent !== undefined ? { parent: l.parent + 1 } : {}),
        theta: l.theta.source,
        d: l.d.source,
        a: standard ? (prev ? prev.a.source : '0') : l.a.source,
        alpha: standard ? (prev ? prev.alpha.source : '0') : l.alpha.source,
        mass: '0',
      };
    }),
    values: model.values,
  };
}

/**
 * The standard parameters' values from the robot's own numbers (its inertials taken to
 * Khalil's frames about O_j), in `params` order; undefined where a symbol has no number.
 */
export function standardValues(idm: IdentificationModel): number[] | undefined {
  let nr;
  try {
    nr = numericRobot(idm.model);
  } catch (e) {
    if (e instanceof RobotConfigError) return undefined;
    throw e;
  }
  const standard = idm.model.convention === 'standard';
  const per = nr.links.map((l) => {
    let c: Vec3n = l.com;
    let I: Mat3n = l.inertiaCom;
    if (standard) {
      // standard frame j = joint frame · Tx(a_j) Rx(α_j)
      const s = Math.sin(l.alpha);
      const k = Math.cos(l.alpha);
      const R: Mat3n = [
        [1, 0, 0],
        [0, k, -s],
        [0, s, k],
      ];
      const Rc = R.map((row) => row[0] * c[0] + row[1] * c[1] + row[2] * c[2]) as unknown as Vec3n;
      c = [l.a + Rc[0], Rc[1], Rc[2]];
      const RI = R.map((row) =>
        [0, 1, 2].map((b) => row[0] * I[0][b]! + row[1] * I[1][b]! + row[2] * I[2][b]!),
      );
      I = RI.map((row) =>
        R.map((r) => row[0]! * r[0] + row[1]! * r[1] + row[2]! * r[2]),
      ) as unknown as Mat3n;
    }
    const m = l.mass;
    const c2 = c[0] ** 2 + c[1] ** 2 + c[2] ** 2;
    const J = (a: number, b: number) => I[a]![b]! + m * ((a === b ? c2 : 0) - c[a]! * c[b]!);
    const body: Record<ParamKey, number> = {
      XX: J(0, 0),
      XY: J(0, 1),
      XZ: J(0, 2),
      YY: J(1, 1),
      YZ: J(1, 2),
      ZZ: J(2, 2),
      MX: m * c[0],
      MY: m * c[1],
      MZ: m * c[2],
      M: m,
      Ia: l.Ia,
      Fv: l.viscous,
      Fc: l.coulomb,
    };
    return body;
  });
  const values = idm.params.map((p) => per[p.link]![p.key]);
  // the frame change leaves round-off where a value is 0 (−4.9e-20): zero it, relative to
  // the largest value, so that printed values say 0
  const scale = Math.max(...values.map(Math.abs));
  return values.map((x) => (Math.abs(x) < 1e-14 * scale ? 0 : x));
}
