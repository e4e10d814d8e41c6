/**
 * The robot with every parameter a number (from its `values`), for the numeric
 * Newton-Euler check and the simulation's reference.
 */
import { evaluateExpr, MissingValueError } from '../robot/evaluate-expr';
import {
  RobotConfigError,
  type ConfigError,
  type Convention,
  type Param,
  type RobotModel,
} from '../robot/types';

export type Vec3n = [number, number, number];
export type Mat3n = [Vec3n, Vec3n, Vec3n];

/** A `urdf` joint in numbers: F = Rz(yaw) Ry(pitch) Rx(roll), the unit axis, xyz. */
export interface NumericOrigin {
  readonly xyz: Vec3n;
  readonly F: Mat3n;
  readonly axis: Vec3n;
}

export interface NumericLink {
  readonly type: 'R' | 'P';
  /** urdf convention only (then theta … alpha are 0) */
  readonly origin?: NumericOrigin;
  readonly theta: number;
  readonly d: number;
  readonly a: number;
  readonly alpha: number;
  readonly mass: number;
  readonly com: Vec3n;
  /** Inertia tensor about the COM, axes of frame i. */
  readonly inertiaCom: Mat3n;
  readonly Ia: number;
  /** friction: τ_f = viscous·q̇ + coulomb·sgn(q̇) */
  readonly viscous: number;
  readonly coulomb: number;
}

export interface NumericRobot {
  readonly convention: Convention;
  readonly links: readonly NumericLink[];
  readonly gravity: Vec3n;
}

export function numericRobot(model: RobotModel): NumericRobot {
  const errors: ConfigError[] = [];
  const num = (path: string, p: Param): number => {
    try {
      const x = evaluateExpr(p.expr, model.values);
      if (!Number.isFinite(x)) errors.push({ path, message: `evaluates to ${x}` });
      return x;
    } catch (e) {
      if (e instanceof MissingValueError) {
        errors.push({ path: `values.${e.symbol}`, message: `${e.message}, used in ${path}` });
        return NaN;
      }
      throw e;
    }
  };
  const links = model.links.map((l, i): NumericLink => {
    const p = `links[${i}]`;
    const mass = num(`${p}.mass`, l.mass);
    const com = l.com.map((c, k) => num(`${p}.com[${k}]`, c)) as Vec3n;
    const t = (k: keyof typeof l.inertia) => num(`${p}.inertia.${k}`, l.inertia[k]);
    const [xx, yy, zz, xy, xz, yz] = [t('xx'), t('yy'), t('zz'), t('xy'), t('xz'), t('yz')];
    let I: Mat3n = [
      [xx, xy, xz],
      [xy, yy, yz],
      [xz, yz, zz],
    ];
    if (model.inertiaFrame === 'origin') {
      const r2 = com[0] ** 2 + com[1] ** 2 + com[2] ** 2;
      I = I.map((row, r) =>
        row.map((x, c) => x - mass * ((r === c ? r2 : 0) - com[r]! * com[c]!)),
      ) as Mat3n;
    }
    const vec = (field: string, v: readonly Param[]) =>
      v.map((x, k) => num(`${p}.${field}[${k}]`, x)) as Vec3n;
    const origin = l.origin && {
      xyz: vec('xyz', l.origin.xyz),
      F: rpyMatrix(vec('rpy', l.origin.rpy)),
      axis: vec('axis', l.origin.axis),
    };
    return {
      type: l.type,
      ...(origin ? { origin } : {}),
      theta: num(`${p}.theta`, l.theta),
      d: num(`${p}.d`, l.d),
      a: num(`${p}.a`, l.a),
      alpha: num(`${p}.alpha`, l.alpha),
      mass,
      com,
      inertiaCom: I,
      Ia: num(`${p}.Ia`, l.Ia),
      viscous: num(`${p}.friction.viscous`, l.friction.viscous),
      coulomb: num(`${p}.friction.coulomb`, l.friction.coulomb),
    };
  });
  const gravity = model.gravity.map((g, k) => num(`gravity[${k}]`, g)) as Vec3n;
  if (errors.length > 0) throw new RobotConfigError(dedupe(errors));
  return { convention: model.convention, links, gravity };
}

/** URDF's rpy: R = Rz(yaw) Ry(pitch) Rx(roll), multiplied out. */
export function rpyMatrix([roll, pitch, yaw]: Vec3n): Mat3n {
  const [cr, sr, cp, sp, cy, sy] = [
    Math.cos(roll),
    Math.sin(roll),
    Math.cos(pitch),
    Math.sin(pitch),
    Math.cos(yaw),
    Math.sin(yaw),
  ];
  return [
    [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
    [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
    [-sp, cp * sr, cp * cr],
  ];
}

/**
 * The simulation's friction options: the robot's viscous friction plus `extraViscous` (the
 * user's), and its Coulomb friction (numeric/simulate.ts smooths it).
 */
export function frictionOptions(
  robot: NumericRobot,
  extraViscous: readonly number[] = [],
): { friction: number[]; coulomb: number[] } {
  return {
    friction: robot.links.map((l, i) => l.viscous + (extraViscous[i] ?? 0)),
    coulomb: robot.links.map((l) => l.coulomb),
  };
}

function dedupe(errors: ConfigError[]): ConfigError[] {
  const seen = new Set<string>();
  return errors.filter((e) => {
    const k = e.path;
    if (seen.has(k)) return false;
    seen.add(k);
    return true;
  });
}
