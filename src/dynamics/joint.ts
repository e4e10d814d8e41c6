/**
 * The symbols of joint i (1-based): for a revolute joint s_i = sin q_i and c_i = cos q_i,
 * for a prismatic joint q_i itself; its velocity q̇_i and acceleration q̈_i; and the
 * rules of ∂/∂q_i (∂s_i = c_i, ∂c_i = −s_i; ∂q_i = 1).
 */
import { Poly } from '../cas/poly';
import { offsetAngleText } from '../cas/names';
import {
  absoluteAnglePair,
  accelerationVar,
  jointVar,
  trigPair,
  velocitySignVar,
  velocityVar,
} from '../cas/variables';
import type { JointType } from '../robot/types';
import type { Trig } from '../robot/to-poly';

export interface JointSymbols {
  readonly joint: number;
  readonly type: JointType;
  /** cos q_i, sin q_i (revolute) */
  readonly trig?: Trig;
  /** q_i (prismatic) */
  readonly q?: Poly;
  readonly qd: Poly;
  readonly qdd: Poly;
  /** sgn(q̇_i) (Coulomb friction) */
  readonly sgn: Poly;
  /** Variable index ↦ its derivative with respect to q_i. */
  readonly dRules: ReadonlyMap<number, Poly>;
  /** Variable index ↦ its derivative with respect to q̇_i (q̇_i ↦ 1). */
  readonly dVelocityRules: ReadonlyMap<number, Poly>;
  /** Indices of the variables that carry q_i (s_i, c_i or q_i). */
  readonly positionVars: readonly number[];
  /** Value-vector slots: sine and cosine (revolute) or q (prismatic), q̇, q̈, sgn q̇ (−1 if absent). */
  readonly slots: {
    readonly sin: number;
    readonly cos: number;
    readonly q: number;
    readonly qd: number;
    readonly qdd: number;
    readonly sgn: number;
    /** an absolute angle φ = Σ q_j + θ0_j over these joints (0-based), for sin and cos */
    readonly sum?: readonly number[];
  };
  /**
   * A revolute joint whose DH θ has a constant part θ0 that is not a multiple of π/2 uses
   * s_i = sin(q_i + θ0), c_i = cos(q_i + θ0) as its variables (a change of variable that
   * keeps the closed form short); `offset` is θ0.
   */
  readonly offset?: Poly;
}

/**
 * The symbols of joint `joint`; `offset` (revolute only) is the constant part of θ that is
 * not a multiple of π/2, with `offsetText` its canonical text.
 */
export function jointSymbols(
  joint: number,
  type: JointType,
  offset?: { poly: Poly; text: string },
  /** revolute joints a … joint of a chain of parallel axes: the variables are sin φ, cos φ */
  absolute?: readonly number[],
): JointSymbols {
  const qdVar = velocityVar(joint);
  const qddVar = accelerationVar(joint);
  const qd = Poly.variable(qdVar);
  const qdd = Poly.variable(qddVar);
  const sgnVar = velocitySignVar(joint);
  const sgn = Poly.variable(sgnVar);
  const dVelocityRules = new Map([[qdVar.index, Poly.ONE]]);
  if (type === 'R') {
    const { sin, cos } = absolute
      ? absoluteAnglePair(absolute)
      : offset
        ? trigPair(offsetAngleText(`q${joint}`, offset.text), { joint, arg: offset.poly })
        : trigPair(`q${joint}`, { joint });
    const s = Poly.variable(sin);
    const c = Poly.variable(cos);
    return {
      joint,
      type,
      trig: { cos: c, sin: s },
      qd,
      qdd,
      sgn,
      dRules: new Map([
        [sin.index, c],
        [cos.index, s.neg()],
      ]),
      dVelocityRules,
      positionVars: [sin.index, cos.index],
      slots: {
        sin: sin.index,
        cos: cos.index,
        q: -1,
        qd: qdVar.index,
        qdd: qddVar.index,
        sgn: sgnVar.index,
        ...(absolute ? { sum: absolute.map((j) => j - 1) } : {}),
      },
      ...(offset ? { offset: offset.poly } : {}),
    };
  }
  const qv = jointVar(joint);
  return {
    joint,
    type,
    q: Poly.variable(qv),
    qd,
    qdd,
    sgn,
    dRules: new Map([[qv.index, Poly.ONE]]),
    dVelocityRules,
    positionVars: [qv.index],
    slots: {
      sin: -1,
      cos: -1,
      q: qv.index,
      qd: qdVar.index,
      qdd: qddVar.index,
      sgn: sgnVar.index,
    },
  };
}

/** d/dt p = Σ_i (∂p/∂q_i q̇_i + ∂p/∂q̇_i q̈_i). */
export function timeDerivative(p: Poly, joints: readonly JointSymbols[]): Poly {
  const parts: Poly[] = [];
  for (const j of joints) {
    parts.push(p.derivative(j.dRules).mul(j.qd));
    parts.push(p.derivative(j.dVelocityRules).mul(j.qdd));
  }
  return Poly.sum(parts);
}
