/**
 * The registry of polynomial variables.
 *
 * Every variable of the ring has a small integer index, interned once per process by its
 * canonical name. A monomial stores each variable as one UTF-16 code unit
 * `(index << 4) | exponent`, so the index must stay below 4096 and an exponent below 16.
 *
 * Kinds:
 * - `sin`, `cos`: s_i = sin q_i and c_i = cos q_i of revolute joint i; also sin/cos of a
 *   constant angle (a symbolic twist `alpha2`, or 0.3 rad) with `arg` the angle. Each sine
 *   has a `partner` cosine, and the ring is reduced modulo sin² + cos² − 1 by rewriting
 *   sin² → 1 − cos², which makes every polynomial's form canonical.
 * - `q`, `qd`, `qdd`: a prismatic joint variable, a joint velocity, a joint acceleration.
 * - `sgn`: sgn(q̇_i), the sign of a joint velocity (Coulomb friction's factor).
 * - `phid`, `phidd`: φ̇_k, φ̈_k of an absolute angle (dynamics/absolute-angles.ts), for
 *   showing the equations in those angles; never part of a Poly that is evaluated.
 * - `param`: a robot parameter symbol (`m1`, `Ixx2`, `g`).
 * - `base`: a floating base's velocity (v, ω in base axes), its rate, or gravity in base axes
 *   (issue 32: dynamics/floating-derive.ts), with `role` and its LaTeX.
 * - `pi`: the number π, kept exact.
 * - `atom`: an opaque constant that is not polynomial (`sqrt(2)`, `1/(L1)`), with `arg`.
 */
export type VarKind =
  'sin' | 'cos' | 'q' | 'qd' | 'qdd' | 'sgn' | 'phid' | 'phidd' | 'param' | 'pi' | 'atom' | 'base';

/** What a `base` variable is: a velocity, an acceleration or gravity's component. */
export type BaseRole = 'velocity' | 'acceleration' | 'gravity';

/** Anything that can be evaluated at a vector of variable values. */
export interface Evaluable {
  evaluate(values: ArrayLike<number>): number;
}

export interface VarInfo {
  readonly index: number;
  /** Canonical, unique: `sin(q1)`, `cos(alpha2)`, `q3`, `qd1`, `m1`, `pi`, `sqrt(2)`. */
  readonly name: string;
  readonly kind: VarKind;
  /** 1-based joint number for joint-bound kinds (sin/cos of q_i, q, qd, qdd). */
  readonly joint?: number;
  /** Index of the cosine paired with a sine, or the sine paired with a cosine. */
  partner?: number;
  /** For constant trig values: the angle; for atoms: how to compute the value. */
  readonly arg?: Evaluable;
  /** For atoms: the function applied to arg. */
  readonly atomFn?: 'sqrt' | 'inv';
  /**
   * Display only: sin/cos of a sum of consecutive joint angles q_i + … + q_j (the C23 of
   * textbooks), made by compaction for showing; never part of a canonical Poly.
   */
  readonly angleSum?: readonly number[];
  /**
   * An absolute angle of a chain of parallel axes, φ_k = q_a + … + q_k (1-based joints
   * a … k), as the canonical variables sin φ_k, cos φ_k of joint k (dynamics/robot-polys.ts
   * parallelGroups): printed as the angle sums are.
   */
  readonly absolute?: readonly number[];
  /** `base` variables: what it is, and its LaTeX (`\dot{\omega}_{x}`) */
  readonly role?: BaseRole;
  readonly latex?: string;
  /** `base` variables: their plain text (`w_x`) */
  readonly text?: string;
}

export const MAX_VARIABLES = 4096;
export const MAX_EXPONENT = 15;

const byName = new Map<string, VarInfo>();
const byIndex: VarInfo[] = [];

/** Sine flag by index, for the multiplication hot loop. */
export const isSine: Uint8Array = new Uint8Array(MAX_VARIABLES);

export function variableCount(): number {
  return byIndex.length;
}

export function varInfo(index: number): VarInfo {
  const v = byIndex[index];
  if (!v) throw new RangeError(`no variable with index ${index}`);
  return v;
}

export function findVar(name: string): VarInfo | undefined {
  return byName.get(name);
}

function intern(info: Omit<VarInfo, 'index'>): VarInfo {
  const existing = byName.get(info.name);
  if (existing) {
    if (existing.kind !== info.kind) {
      throw new Error(`variable "${info.name}" already exists as a ${existing.kind}`);
    }
    return existing;
  }
  if (byIndex.length >= MAX_VARIABLES) {
    throw new RangeError(`too many distinct symbols (more than ${MAX_VARIABLES})`);
  }
  const v: VarInfo = { ...info, index: byIndex.length };
  byIndex.push(v);
  byName.set(v.name, v);
  return v;
}

export function paramVar(name: string): VarInfo {
  return intern({ name, kind: 'param' });
}

/**
 * A floating base's variable (kind `base`), printed `text` (`w_x`, ω_x about the base's x
 * axis); its registry name `base.w_x` is one no robot parameter can have, so a robot with a
 * symbol `w_x` and a floating robot can follow each other in one process (the page's worker).
 */
export function baseVar(text: string, role: BaseRole, latex: string): VarInfo {
  return intern({ name: `base.${text}`, kind: 'base', role, latex, text });
}

export function piVar(): VarInfo {
  return intern({ name: 'pi', kind: 'pi' });
}

/** The joint variable q_i of a prismatic joint (1-based). */
export function jointVar(joint: number): VarInfo {
  return intern({ name: `q${joint}`, kind: 'q', joint });
}

export function velocityVar(joint: number): VarInfo {
  return intern({ name: `qd${joint}`, kind: 'qd', joint });
}

export function accelerationVar(joint: number): VarInfo {
  return intern({ name: `qdd${joint}`, kind: 'qdd', joint });
}

/** φ̇_k of the absolute angle bound to joint k (display only). */
export function absoluteVelocityVar(joint: number): VarInfo {
  return intern({ name: `phid${joint}`, kind: 'phid', joint });
}

/** φ̈_k (display only). */
export function absoluteAccelerationVar(joint: number): VarInfo {
  return intern({ name: `phidd${joint}`, kind: 'phidd', joint });
}

/** sgn(q̇_i): +1, −1 or 0 with the joint velocity (Coulomb friction). */
export function velocitySignVar(joint: number): VarInfo {
  return intern({ name: `sign(qd${joint})`, kind: 'sgn', joint });
}

/**
 * The pair (sin x, cos x) for the joint angle q_i (`arg` undefined, `joint` set) or for a
 * constant angle whose canonical text is `argName` and value is `arg`.
 */
export function trigPair(
  argName: string,
  opts: { joint?: number; arg?: Evaluable },
): { sin: VarInfo; cos: VarInfo } {
  const sin = intern({ name: `sin(${argName})`, kind: 'sin', joint: opts.joint, arg: opts.arg });
  const cos = intern({ name: `cos(${argName})`, kind: 'cos', joint: opts.joint, arg: opts.arg });
  sin.partner = cos.index;
  cos.partner = sin.index;
  isSine[sin.index] = 1;
  return { sin, cos };
}

/**
 * The canonical pair sin φ, cos φ of the absolute angle φ = q_a + … + q_k of a chain of
 * parallel axes (joints a … k), bound to joint k. Named `sin(q2+q3)`, without the spaces
 * of the display-only angle sums, so the two kinds never meet.
 */
export function absoluteAnglePair(joints: readonly number[]): { sin: VarInfo; cos: VarInfo } {
  if (joints.length >= 2) chainAnglesMade = true;
  const name = absoluteAngleName(joints);
  const joint = joints[joints.length - 1]!;
  const sin = intern({ name: `sin(${name})`, kind: 'sin', joint, absolute: joints });
  const cos = intern({ name: `cos(${name})`, kind: 'cos', joint, absolute: joints });
  sin.partner = cos.index;
  cos.partner = sin.index;
  isSine[sin.index] = 1;
  return { sin, cos };
}

let chainAnglesMade = false;

/**
 * Whether this process has made the absolute angle of a chain of two joints or more: until
 * then no polynomial holds one (the display's compaction of their differences checks it).
 */
export function madeChainAngles(): boolean {
  return chainAnglesMade;
}

/** `q2+q3` for a chain's absolute angle; a single joint's is its own angle `q2`. */
function absoluteAngleName(joints: readonly number[]): string {
  return joints.map((j) => `q${j}`).join('+');
}

/**
 * The existing pair of the angle q_a + … + q_k (absoluteAnglePair), or of q_a itself for a
 * single joint (a chain's first joint keeps its own angle); undefined if never made.
 */
export function findAbsolutePair(
  joints: readonly number[],
): { sin: VarInfo; cos: VarInfo } | undefined {
  const name = absoluteAngleName(joints);
  const sin = byName.get(`sin(${name})`);
  const cos = byName.get(`cos(${name})`);
  return sin && cos ? { sin, cos } : undefined;
}

/** The display-only pair sin(q_i + … + q_j), cos(q_i + … + q_j) of consecutive joints. */
export function angleSumPair(joints: readonly number[]): { sin: VarInfo; cos: VarInfo } {
  const name = joints.map((j) => `q${j}`).join(' + ');
  const sin = intern({ name: `sin(${name})`, kind: 'sin', angleSum: joints });
  const cos = intern({ name: `cos(${name})`, kind: 'cos', angleSum: joints });
  sin.partner = cos.index;
  cos.partner = sin.index;
  return { sin, cos };
}

export function atomVar(name: string, atomFn: 'sqrt' | 'inv', arg: Evaluable): VarInfo {
  return intern({ name, kind: 'atom', atomFn, arg });
}

/**
 * Fills in the values of derived variables (constant sines and cosines, atoms, π) from the
 * values already set for parameters and joint angles. `values[i]` for a joint's sine and
 * cosine must already be set by the caller (see `stateValues`). Derived variables are
 * created after every variable of their argument, so one pass in index order suffices.
 */
export function fillDerivedValues(values: Float64Array): void {
  for (const v of byIndex) {
    if (v.kind === 'pi') values[v.index] = Math.PI;
    else if (v.arg && v.joint === undefined) {
      const x = v.arg.evaluate(values);
      if (v.kind === 'sin') values[v.index] = Math.sin(x);
      else if (v.kind === 'cos') values[v.index] = Math.cos(x);
      else if (v.atomFn === 'sqrt') values[v.index] = Math.sqrt(x);
      else if (v.atomFn === 'inv') values[v.index] = 1 / x;
    }
  }
}
