/**
 * The robot with every parameter a number (from its `values`), for the numeric
 * Newton-Euler check and the simulation's reference.
 */
import { evaluateExpr, MissingValueError } from '../robot/evaluate-expr';
import { RobotConfigError, type ConfigError, type Param, type RobotModel } from '../robot/types';

export type Vec3n = [number, number, number];
export type Mat3n = [Vec3n, Vec3n, Vec3n];

export interface NumericLink {
  readonly type: 'R' | 'P';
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
  readonly convention: 'standard' | 'modified';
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
    return {
      type: l.type,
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
