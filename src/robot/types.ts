/**
 * The parsed robot: the description of `docs/robot-format.md`, validated, with every
 * parameter parsed into an ExprNode. Plain, immutable data (it crosses the worker
 * boundary as JSON).
 */
import type { ExprNode } from './expr';

export type JointType = 'R' | 'P';
/**
 * `standard` (Paul) and `modified` (Craig) DH rows, or `urdf`: each joint as URDF writes
 * it, a fixed transform (xyz, rpy) from the previous link's frame to the joint frame,
 * which is the link's own frame, and a joint axis in it.
 */
export type Convention = 'standard' | 'modified' | 'urdf';
export const CONVENTIONS: readonly Convention[] = ['standard', 'modified', 'urdf'];

/** The DH conventions, where theta, d, a, alpha describe a link. */
export type DhConvention = 'standard' | 'modified';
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

/**
 * A joint of the `urdf` convention: the link frame is the joint frame
 *   T_{i−1,i}(q) = Trans(xyz) · Rz(yaw) Ry(pitch) Rx(roll) · Rot(axis, q)   (revolute)
 *   T_{i−1,i}(q) = Trans(xyz) · Rz(yaw) Ry(pitch) Rx(roll) · Trans(axis·q)  (prismatic)
 * with rpy = [roll, pitch, yaw] as URDF's <origin rpy>, and axis a unit vector.
 */
export interface JointOrigin {
  readonly xyz: readonly [Param, Param, Param];
  readonly rpy: readonly [Param, Param, Param];
  readonly axis: readonly [Param, Param, Param];
}

export interface LinkModel {
  /** The joint's name, where the document gives one (a URDF's joint names, kept by import). */
  readonly name?: string;
  readonly type: JointType;
  /**
   * The link's parent as an index into `links` (−1: the fixed base), always before the
   * link; absent, the link before (a chain). The file writes it 1-based (`"parent": 2`,
   * 0 for the base).
   */
  readonly parent?: number;
  /** The joint of the `urdf` convention (absent for DH, whose theta … alpha are all 0 then). */
  readonly origin?: JointOrigin;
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
  /**
   * The joint follows another (URDF's <mimic>; issue 33): q = multiplier · q_joint + offset,
   * `joint` an index into `links` (model/coupling.ts).
   */
  readonly mimic?: MimicModel;
  /**
   * false: a passive joint (issue 33 part 2), which no actuator drives and a loop holds
   * (`loops`); absent or true: actuated.
   */
  readonly actuated?: boolean;
}

export interface MimicModel {
  readonly joint: number;
  readonly multiplier: number;
  readonly offset: number;
}

/** A linear coupling of all the joints, q = matrix · y + offset (model/coupling.ts). */
export interface CouplingModel {
  /** one row per joint, one column per independent coordinate */
  readonly matrix: readonly (readonly number[])[];
  readonly offset: readonly number[];
}

/** The largest file a robot may carry as its source (as URDF import reads at most). */
export const MAX_SOURCE_BYTES = 5 * 1024 * 1024;

/**
 * The file a robot was imported from, kept so that the identified robot can be written back
 * into it (urdf/urdf-writeback.ts): the text as read, and the import's options, which give
 * each link's place in the file again.
 */
export interface RobotSource {
  readonly format: 'urdf';
  readonly text: string;
  readonly import: {
    readonly base?: string;
    readonly tip?: string;
    readonly convention?: 'modified' | 'urdf';
    readonly snap?: boolean;
    readonly floating?: boolean;
    readonly mimic?: boolean;
  };
}

/**
 * A named frame fixed to a link (issue 31): a tool, a sensor, a foot, a URDF link merged into
 * its parent. Its pose in the link's frame is Trans(xyz) · Rz(yaw) Ry(pitch) Rx(roll), rpy =
 * [roll, pitch, yaw] as URDF's <origin> (symbols allowed: a symbolic tool length).
 */
export interface FrameModel {
  readonly name: string;
  /** the link it is fixed to: an index into `links`, −1 for the base */
  readonly link: number;
  readonly xyz: readonly [Param, Param, Param];
  readonly rpy: readonly [Param, Param, Param];
}

/** A rigid body's parameters: mass, centre of mass and inertia (as the robot's inertiaFrame). */
export interface BodyParams {
  readonly mass: Param;
  readonly com: readonly [Param, Param, Param];
  readonly inertia: InertiaParams;
}

/**
 * The base (issue 32): `fixed` (default, frame 0 bolted to the world) or `floating`: frame 0
 * is a free body, its pose the first 7 coordinates (model/free-flyer.ts), with its own body.
 */
export type BaseKind = 'fixed' | 'floating';

export interface RobotModel {
  readonly name: string;
  /** absent: fixed */
  readonly base?: BaseKind;
  /** the floating base's body, in frame 0 (present exactly when base is floating) */
  readonly baseBody?: BodyParams & { readonly name?: string };
  readonly convention: Convention;
  readonly inertiaFrame: InertiaFrame;
  /** Gravity acceleration in the base frame. */
  readonly gravity: readonly [Param, Param, Param];
  readonly links: readonly LinkModel[];
  readonly values: Readonly<Record<string, number>>;
  /** Every free parameter symbol the robot uses, sorted. */
  readonly symbols: readonly string[];
  /** The named frames fixed to links (every link is a frame too: frames.ts). */
  readonly frames?: readonly FrameModel[];
  /** The file it was imported from, where the document keeps it. */
  readonly source?: RobotSource;
  /**
   * Where its parameters were published, when they are kept exactly as published (a
   * citation): the notes on an inertial no body can have say so (numeric/physical-consistency.ts).
   */
  readonly published?: string;
  /** Coupled joints by a matrix (issue 33; links' `mimic` is the other way to couple them). */
  readonly coupling?: CouplingModel;
  /** Closed loops (issue 33 part 2); the passive joints are the links' `actuated: false`. */
  readonly loops?: readonly LoopModel[];
  /** Contacts with the ground (issue 33 part 3): frames held where they are. */
  readonly contacts?: readonly ContactModel[];
}

/**
 * A closed loop (issue 33 part 2): two frames that must coincide, a weld ("6D": position and
 * orientation) or a ball joint ("3D": position only). It closes the tree at a cut joint, as
 * SYMORO does (algorithms/loop-constraints.ts, numeric/closed-chain.ts).
 */
export interface LoopModel {
  readonly name: string;
  /** the two frames' names (robot/frame-names.ts: a frame, `link<i>`, a link's name) */
  readonly frames: readonly [string, string];
  readonly type: LoopType;
}

export type LoopType = '3D' | '6D';

/**
 * A contact with the ground (issue 33 part 3): a frame held where it is, a point ("3D": its
 * origin does not move) or a flat foot ("6D": nor does it turn). Declared, not detected: no
 * collision detection, no friction cone, the contact never lets go.
 */
export interface ContactModel {
  readonly name: string;
  readonly frame: string;
  readonly type: LoopType;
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
