/**
 * The symbols of joint i (1-based): for a revolute joint s_i = sin q_i and c_i = cos q_i,
 * for a prismatic joint q_i itself; its velocity q̇_i and acceleration q̈_i; and the
 * rules of ∂/∂q_i (∂s_i = c_i, ∂c_i = −s_i; ∂q_i = 1).
 */
import { Poly } from '../cas/poly';
import { accelerationVar, jointVar, trigPair, velocityVar } from '../cas/variables';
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
  /** Variable index ↦ its derivative with respect to q_i. */
  readonly dRules: ReadonlyMap<number, Poly>;
  /** Variable index ↦ its derivative with respect to q̇_i (q̇_i ↦ 1). */
  readonly dVelocityRules: ReadonlyMap<number, Poly>;
  /** Indices of the variables that carry q_i (s_i, c_i or q_i). */
  readonly positionVars: readonly number[];
}

export function jointSymbols(joint: number, type: JointType): JointSymbols {
  const qdVar = velocityVar(joint);
  const qddVar = accelerationVar(joint);
  const qd = Poly.variable(qdVar);
  const qdd = Poly.variable(qddVar);
  const dVelocityRules = new Map([[qdVar.index, Poly.ONE]]);
  if (type === 'R') {
    const { sin, cos } = trigPair(`q${joint}`, { joint });
    const s = Poly.variable(sin);
    const c = Poly.variable(cos);
    return {
      joint,
      type,
      trig: { cos: c, sin: s },
      qd,
      qdd,
      dRules: new Map([
        [sin.index, c],
        [cos.index, s.neg()],
      ]),
      dVelocityRules,
      positionVars: [sin.index, cos.index],
    };
  }
  const qv = jointVar(joint);
  return {
    joint,
    type,
    q: Poly.variable(qv),
    qd,
    qdd,
    dRules: new Map([[qv.index, Poly.ONE]]),
    dVelocityRules,
    positionVars: [qv.index],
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
