/**
 * The robot as scalars of one field (issue 21): the parsed robot (robot/types.ts) with
 * every parameter turned into a double (numeric/numeric-robot.ts: the numeric check, the
 * simulation, the view, identification) or a DAG node (codegen/robot-nodes.ts: the
 * generated code), by one builder. The inertia is kept about the centre of mass,
 *   I_c = I_o − m (|r|² E − r rᵀ)   (parallel axes)
 * when the file gives it about the link frame's origin.
 *
 * The links form a tree: `parents[i]` is link i's parent (−1: the fixed base), always a
 * link before i, so that the outward passes run in index order and the inward ones backward.
 */
import type { ExprNode } from '../robot/expr';
import type { BodyParams, Convention, LinkModel, RobotModel } from '../robot/types';
import type { TrigField } from '../spatial/field';
import type { Mat3, Vec3 } from '../spatial/vec3';
import { modifiedDhJoint, standardDhJoint } from './dh-joint';
import type { JointModel, JointType } from './joint-model';
import { rpyMatrix, urdfJoint, type UrdfOrigin } from './urdf-joint';

export interface LinkScalars<T> {
  readonly type: JointType;
  /** urdf convention only (then theta … alpha are 0) */
  readonly origin?: UrdfOrigin<T>;
  readonly theta: T;
  readonly d: T;
  readonly a: T;
  readonly alpha: T;
  readonly mass: T;
  /** centre of mass in frame i */
  readonly com: Vec3<T>;
  /** the inertia tensor about the centre of mass, axes of frame i */
  readonly inertiaCom: Mat3<T>;
  readonly Ia: T;
  /** friction: τ_f = viscous·q̇ + coulomb·sgn(q̇) */
  readonly viscous: T;
  readonly coulomb: T;
}

/** A body's scalars: mass, centre of mass and the inertia about it. */
export interface BodyScalars<T> {
  readonly mass: T;
  readonly com: Vec3<T>;
  readonly inertiaCom: Mat3<T>;
}

export interface RobotScalars<T> {
  readonly convention: Convention;
  /** a floating base's body (frame 0's), absent for a fixed base (issue 32) */
  readonly floating?: BodyScalars<T>;
  readonly links: readonly LinkScalars<T>[];
  /** gravity's acceleration in the base frame */
  readonly gravity: Vec3<T>;
  /** parents[i]: link i's parent, −1 for the base */
  readonly parents: readonly number[];
}

/**
 * The tree link of the robot's link 0 (algorithms/newton-euler.ts's newtonEulerLinks): 1 when a
 * floating base's free-flyer comes first, else 0.
 */
export function treeOffset(robot: Pick<RobotScalars<unknown>, 'floating'>): number {
  return robot.floating ? 1 : 0;
}

/** Each link's parent (−1: the base): the file's `parent`, else the link before. */
export function parentsOf(model: Pick<RobotModel, 'links'>): number[] {
  return model.links.map((l, i) => l.parent ?? i - 1);
}

/**
 * The robot in scalars of F: `scalar(path, expr)` turns a parameter into one (it may throw,
 * or record a problem and return a stand-in; `path` names the field, `links[2].mass`).
 */
export function robotScalars<T>(
  F: TrigField<T>,
  model: RobotModel,
  scalar: (path: string, e: ExprNode) => T,
): RobotScalars<T> {
  const links = model.links.map((l, i) =>
    linkScalars(F, model, l, (field, e) => scalar(`links[${i}].${field}`, e)),
  );
  const floating =
    model.baseBody &&
    bodyScalars(F, model, model.baseBody, (field, e) => scalar(`baseBody.${field}`, e));
  return {
    convention: model.convention,
    ...(floating ? { floating } : {}),
    links,
    gravity: model.gravity.map((g, k) => scalar(`gravity[${k}]`, g.expr)) as unknown as Vec3<T>,
    parents: parentsOf(model),
  };
}

function linkScalars<T>(
  F: TrigField<T>,
  model: RobotModel,
  l: LinkModel,
  node: (field: string, e: ExprNode) => T,
): LinkScalars<T> {
  const { mass, com, inertiaCom } = bodyScalars(F, model, l, node);
  const vec = (field: string, v: readonly { expr: ExprNode }[]) =>
    v.map((x, k) => node(`${field}[${k}]`, x.expr)) as unknown as Vec3<T>;
  const origin = l.origin && {
    xyz: vec('xyz', l.origin.xyz),
    F: rpyMatrix(F, vec('rpy', l.origin.rpy)),
    axis: vec('axis', l.origin.axis),
  };
  return {
    type: l.type,
    ...(origin ? { origin } : {}),
    theta: node('theta', l.theta.expr),
    d: node('d', l.d.expr),
    a: node('a', l.a.expr),
    alpha: node('alpha', l.alpha.expr),
    mass,
    com,
    inertiaCom,
    Ia: node('Ia', l.Ia.expr),
    viscous: node('friction.viscous', l.friction.viscous.expr),
    coulomb: node('friction.coulomb', l.friction.coulomb.expr),
  };
}

/** A body's mass, centre of mass and inertia about it (moved there from the origin if given so). */
function bodyScalars<T>(
  F: TrigField<T>,
  model: RobotModel,
  l: BodyParams,
  node: (field: string, e: ExprNode) => T,
): BodyScalars<T> {
  const mass = node('mass', l.mass.expr);
  const com = l.com.map((c, k) => node(`com[${k}]`, c.expr)) as unknown as Vec3<T>;
  const t = (k: keyof typeof l.inertia) => node(`inertia.${k}`, l.inertia[k].expr);
  const [xx, yy, zz, xy, xz, yz] = [t('xx'), t('yy'), t('zz'), t('xy'), t('xz'), t('yz')];
  let I: Mat3<T> = [
    [xx, xy, xz],
    [xy, yy, yz],
    [xz, yz, zz],
  ];
  if (model.inertiaFrame === 'origin') {
    // about the centre of mass: I_c = I_o − m (|r|² E − r rᵀ)
    const r2 = F.add(F.add(F.mul(com[0], com[0]), F.mul(com[1], com[1])), F.mul(com[2], com[2]));
    I = I.map((row, a) =>
      row.map((x, b) =>
        F.sub(x, F.mul(mass, F.sub(a === b ? r2 : F.zero, F.mul(com[a]!, com[b]!)))),
      ),
    ) as unknown as Mat3<T>;
  }
  return { mass, com, inertiaCom: I };
}

/** Link i's joint in the robot's convention. */
export function jointOf<T>(
  F: TrigField<T>,
  convention: Convention,
  l: LinkScalars<T>,
): JointModel<T> {
  if (l.origin) return urdfJoint(F, l.type, l.origin);
  return convention === 'standard' ? standardDhJoint(F, l) : modifiedDhJoint(F, l);
}

/** The same robot in another field's scalars, each parameter through `f` (doubles → DAG constants). */
export function mapScalars<A, B>(robot: RobotScalars<A>, f: (x: A) => B): RobotScalars<B> {
  const v = (x: Vec3<A>) => x.map(f) as unknown as Vec3<B>;
  const m = (x: Mat3<A>) => x.map(v) as unknown as Mat3<B>;
  const b = robot.floating;
  return {
    convention: robot.convention,
    ...(b ? { floating: { mass: f(b.mass), com: v(b.com), inertiaCom: m(b.inertiaCom) } } : {}),
    parents: robot.parents,
    gravity: v(robot.gravity),
    links: robot.links.map((l) => ({
      type: l.type,
      ...(l.origin
        ? { origin: { xyz: v(l.origin.xyz), F: m(l.origin.F), axis: v(l.origin.axis) } }
        : {}),
      theta: f(l.theta),
      d: f(l.d),
      a: f(l.a),
      alpha: f(l.alpha),
      mass: f(l.mass),
      com: v(l.com),
      inertiaCom: m(l.inertiaCom),
      Ia: f(l.Ia),
      viscous: f(l.viscous),
      coulomb: f(l.coulomb),
    })),
  };
}
