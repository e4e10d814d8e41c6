/**
 * The parsed robot: the description of `docs/robot-format.md`, validated, with every
 * parameter parsed into an ExprNode. Plain, immutable data (it crosses the worker
 * boundary as JSON).
 */
import type { ExprNode } from './expr';

export type JointType = 'R' | 'P';
export type Convention = 'standard' | 'modified';
export type InertiaFrame = 'com' | 'origin';

/** One parameter: the text the user wrote and its parsed tree. */
export interface Param {
  readonly source: string;
  readonly expr: ExprNode;
}

export interface InertiaParams {
  readonly xx: Param;
  readonly yy: Param;
  readonly zz: Param;
  readonly xy: Param;
  readonly xz: Param;
  readonly yz: Param;
}

export const INERTIA_KEYS = ['xx', 'yy', 'zz', 'xy', 'xz', 'yz'] as const;

export interface FrictionParams {
  /** Fv: N·m·s/rad (revolute) or N·s/m (prismatic) */
  readonly viscous: Param;
  /** Fc: N·m or N */
  readonly coulomb: Param;
}

export const FRICTION_KEYS = ['viscous', 'coulomb'] as const;

export interface LinkModel {
  readonly type: JointType;
  /** DH row. For `modified`, alpha and a are α_{i−1} and a_{i−1} (Craig). */
  readonly theta: Param;
  readonly d: Param;
  readonly a: Param;
  readonly alpha: Param;
  readonly mass: Param;
  /** Centre of mass in frame i. */
  readonly com: readonly [Param, Param, Param];
  readonly inertia: InertiaParams;
  /** Actuator inertia reflected to the joint. */
  readonly Ia: Param;
  /**
   * Joint friction, τ_f = viscous·q̇ + coulomb·sgn(q̇), part of the joint's torque
   * (both 0 when the file gives none).
   */
  readonly friction: FrictionParams;
  /** Optional joint limits [lower, upper] (rad or m), for sliders and the view. */
  readonly limits?: readonly [number, number];
}

export interface RobotModel {
  readonly name: string;
  readonly convention: Convention;
  readonly inertiaFrame: InertiaFrame;
  /** Gravity acceleration in the base frame. */
  readonly gravity: readonly [Param, Param, Param];
  readonly links: readonly LinkModel[];
  readonly values: Readonly<Record<string, number>>;
  /** Every free parameter symbol the robot uses, sorted. */
  readonly symbols: readonly string[];
}

/** A problem with the input, located by a JSON path such as `links[2].alpha`. */
export interface ConfigError {
  readonly path: string;
  readonly message: string;
}

export class RobotConfigError extends Error {
  override readonly name = 'RobotConfigError';
  constructor(readonly errors: readonly ConfigError[]) {
    super(errors.map((e) => (e.path ? `${e.path}: ${e.message}` : e.message)).join('\n'));
  }
}
