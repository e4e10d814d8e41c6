/**
 * The robot with every parameter a number (from its `values`), for the numeric
 * Newton-Euler check and the simulation's reference.
 */
import { perVelocityCoordinate } from './configuration';
import { evaluateExpr, MissingValueError } from '../robot/evaluate-expr';
import { RobotConfigError, type ConfigError, type RobotModel } from '../robot/types';
import { numberField } from '../spatial/field';
import type { Mat3, Vec3 } from '../spatial/vec3';
import { robotScalars, type LinkScalars, type RobotScalars } from '../model/robot-scalars';
import type { UrdfOrigin } from '../model/urdf-joint';
import { rpyMatrix as rpyOver } from '../model/urdf-joint';

export type Vec3n = Vec3<number>;
export type Mat3n = Mat3<number>;
/** A `urdf` joint in numbers: F = Rz(yaw) Ry(pitch) Rx(roll), the unit axis, xyz. */
export type NumericOrigin = UrdfOrigin<number>;
export type NumericLink = LinkScalars<number>;
export type NumericRobot = RobotScalars<number>;

export function numericRobot(model: RobotModel): NumericRobot {
  const errors: ConfigError[] = [];
  const robot = robotScalars(numberField, model, (path, e) => {
    try {
      const x = evaluateExpr(e, model.values);
      if (!Number.isFinite(x)) errors.push({ path, message: `evaluates to ${x}` });
      return x;
    } catch (err) {
      if (err instanceof MissingValueError) {
        errors.push({ path: `values.${err.symbol}`, message: `${err.message}, used in ${path}` });
        return NaN;
      }
      throw err;
    }
  });
  if (errors.length > 0) throw new RobotConfigError(dedupe(errors));
  return robot;
}

/** URDF's rpy: R = Rz(yaw) Ry(pitch) Rx(roll), multiplied out. */
export function rpyMatrix(rpy: Vec3n): Mat3n {
  return rpyOver(numberField, rpy);
}

/**
 * The simulation's friction options: the robot's viscous friction plus `extraViscous` (the
 * user's), and its Coulomb friction (numeric/simulate.ts smooths it).
 */
export function frictionOptions(
  robot: NumericRobot,
  extraViscous: readonly number[] = [],
): { friction: number[]; coulomb: number[] } {
  // a floating base's six coordinates first, without friction
  return {
    friction: perVelocityCoordinate(
      robot,
      robot.links.map((l, i) => l.viscous + (extraViscous[i] ?? 0)),
    ),
    coulomb: perVelocityCoordinate(
      robot,
      robot.links.map((l) => l.coulomb),
    ),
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
