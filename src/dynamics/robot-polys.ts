/**
 * The robot as Polys: each link's DH transform A_i (with its joint variable), its mass,
 * centre of mass, inertia tensors about the COM and about the frame origin, pseudo-inertia
 * matrix, actuator inertia; and gravity. Everything downstream works on this.
 */
import { refuseFloating } from '../robot/base-support';
import { Rational } from '../cas/rational';
import { Poly } from '../cas/poly';
import {
  addAngles,
  canonicalText,
  ConversionError,
  quarterTurn,
  splitAngle,
  toPoly,
  trigOf,
  type Arithmetic,
  type Trig,
} from '../robot/to-poly';
import {
  RobotConfigError,
  type BodyParams,
  type ConfigError,
  type Convention,
  type JointOrigin,
  type LinkModel,
  type Param,
  type RobotModel,
} from '../robot/types';
import { jointSymbols, type JointSymbols } from './joint';
import { parentsOf } from '../model/robot-scalars';
import { EZ, matMul, matVec, vadd, type Mat3, type Transform, type Vec3 } from './vec';

export interface LinkPolys {
  readonly joint: JointSymbols;
  /** ^{i−1}A_i */
  readonly A: Transform;
  /**
   * The joint's axis in frame i for the joint-at-the-frame conventions (modified DH: z;
   * urdf: its `axis`); standard DH's joint i acts about z_{i−1} instead.
   */
  readonly axis: Vec3;
  readonly mass: Poly;
  /** r_i: centre of mass in frame i */
  readonly com: Vec3;
  /**
   * m_i r_i, the first moments. Origin-frame formulas use these and never m and r apart,
   * so that a robot given by its standard parameters (identification) derives linearly.
   */
  readonly firstMoment: Vec3;
  /** Inertia tensor about the COM, axes of frame i. */
  readonly inertiaCom: Mat3;
  /** Inertia tensor about the origin of frame i. */
  readonly inertiaOrigin: Mat3;
  readonly Ia: Poly;
  /** τ_f = viscous·q̇ + coulomb·sgn(q̇) */
  readonly friction: { readonly viscous: Poly; readonly coulomb: Poly };
}

export interface RobotPolys {
  readonly model: RobotModel;
  readonly n: number;
  readonly links: readonly LinkPolys[];
  readonly gravity: Vec3;
  /** parallel[i]: the first joint of the chain of parallel axes joint i continues (parallelGroups) */
  readonly parallel: readonly (number | undefined)[];
  /** parents[i]: link i's parent (−1: the base), always before it (model/robot-scalars.ts) */
  readonly parents: readonly number[];
  /** how its numbers were made (robot/to-poly.ts), for anything made of the model later */
  readonly arithmetic: Arithmetic;
}

function convert(path: string, p: Param, errors: ConfigError[], arithmetic: Arithmetic): Poly {
  try {
    return toPoly(p.expr, arithmetic);
  } catch (e) {
    if (e instanceof ConversionError || e instanceof RangeError) {
      errors.push({ path, message: e.message });
      return Poly.ZERO;
    }
    throw e;
  }
}

function convertAngle(path: string, p: Param, errors: ConfigError[], arithmetic: Arithmetic): Trig {
  try {
    return trigOf(toPoly(p.expr, arithmetic), arithmetic);
  } catch (e) {
    if (e instanceof ConversionError || e instanceof RangeError) {
      errors.push({ path, message: e.message });
      return { cos: Poly.ONE, sin: Poly.ZERO };
    }
    throw e;
  }
}

/**
 * Standard DH (Paul; the 1988 paper's (2.1)): A_i = Rz(θ) Tz(d) Tx(a) Rx(α)
 *   R = [[cθ, −sθ cα, sθ sα], [sθ, cθ cα, −cθ sα], [0, sα, cα]],  p = [a cθ, a sθ, d].
 * Modified DH (Craig): A_i = Rx(α_{i−1}) Tx(a_{i−1}) Rz(θ_i) Tz(d_i)
 *   R = [[cθ, −sθ, 0], [sθ cα, cθ cα, −sα], [sθ sα, cθ sα, cα]],  p = [a, −sα d, cα d].
 */
export function dhTransform(
  convention: 'standard' | 'modified',
  th: Trig,
  d: Poly,
  a: Poly,
  al: Trig,
): Transform {
  const [ct, st, ca, sa] = [th.cos, th.sin, al.cos, al.sin];
  const planes = { theta: th, alpha: al, zFirst: convention === 'standard' };
  if (convention === 'standard') {
    return {
      R: [
        [ct, st.mul(ca).neg(), st.mul(sa)],
        [st, ct.mul(ca), ct.mul(sa).neg()],
        [Poly.ZERO, sa, ca],
      ],
      p: [a.mul(ct), a.mul(st), d],
      planes,
    };
  }
  return {
    R: [
      [ct, st.neg(), Poly.ZERO],
      [st.mul(ca), ct.mul(ca), sa.neg()],
      [st.mul(sa), ct.mul(sa), ca],
    ],
    p: [a, sa.mul(d).neg(), ca.mul(d)],
    planes,
  };
}

/**
 * `arithmetic` (robot/to-poly.ts): `exact` keeps every number a rational (identification,
 * whose dependencies are checked as exact identities); `float`, what `derive` uses by
 * default, makes measured decimals and the sines and cosines of constant angles doubles.
 */
export function robotPolys(model: RobotModel, arithmetic: Arithmetic = 'exact'): RobotPolys {
  // (a floating robot's closed form bolts it down for its joints' block: floating-derive.ts)
  refuseFloating(model, "the paper's steps and the answer checker");
  const errors: ConfigError[] = [];
  const groups = parallelGroups(model);
  let previous: JointSymbols | undefined;
  const links = model.links.map((l, i): LinkPolys => {
    const path = `links[${i}]`;
    const cv = (field: string, prm: Param) => convert(`${path}.${field}`, prm, errors, arithmetic);
    const ca = (field: string, prm: Param) =>
      convertAngle(`${path}.${field}`, prm, errors, arithmetic);
    const start = groups[i];
    const { joint, A, axis } = l.origin
      ? urdfJoint(i + 1, l.type, l.origin, cv, ca)
      : dhJoint(i + 1, model.convention, l, cv, ca, arithmetic, start, previous);
    previous = joint;
    return {
      joint,
      A,
      axis,
      ...body(model, l, path, errors, arithmetic),
      Ia: convert(`${path}.Ia`, l.Ia, errors, arithmetic),
      friction: {
        viscous: convert(`${path}.friction.viscous`, l.friction.viscous, errors, arithmetic),
        coulomb: convert(`${path}.friction.coulomb`, l.friction.coulomb, errors, arithmetic),
      },
    };
  });
  const gravity = model.gravity.map((g, k) =>
    convert(`gravity[${k}]`, g, errors, arithmetic),
  ) as unknown as Vec3;
  if (errors.length > 0) throw new RobotConfigError(errors);
  return {
    model,
    n: links.length,
    links: withChainRule(links, groups),
    gravity,
    parallel: groups,
    parents: parentsOf(model),
    arithmetic,
  };
}

/**
 * Chains of parallel revolute axes (Part 3 of the real-robots issue): for joint i, the
 * first joint a < i of the chain it continues, or undefined. Joint i continues the chain of
 * joint i − 1 when both are revolute, the twist between their axes is exactly 0 (standard
 * DH: α of row i − 1; modified: α of row i) and θ of joint i has no constant part; the
 * chain's first joint may have quarter turns in θ, no other offset.
 *
 * In such a chain each joint k > a takes the absolute angle φ_k = φ_{k−1} + q_k (φ_a the
 * first joint's own angle) as its variables sin φ_k, cos φ_k, and its DH rotation uses
 * q_k = φ_k − φ_{k−1}: cos q_k = c_k c_{k−1} + s_k s_{k−1}, sin q_k = s_k c_{k−1} − c_k s_{k−1}.
 * Expanded in relative angles, cos(q_2 + … + q_12) alone has 2¹⁰ terms; in absolute angles
 * each link's orientation is one pair. The φ_k are independent functions of q, so the
 * canonical form stays unique and equality structural; ∂/∂q_j acts on every φ_k with
 * a ≤ j ≤ k (withChainRule).
 */
export function parallelGroups(model: RobotModel): (number | undefined)[] {
  const out: (number | undefined)[] = [];
  if (model.convention === 'urdf') return model.links.map(() => undefined);
  // a parameter that does not convert is not in a chain (robotPolys reports it)
  const holds = (p: Param, test: (x: Poly) => boolean) => {
    try {
      return test(toPoly(p.expr));
    } catch {
      return false;
    }
  };
  const zero = (p: Param) => holds(p, (x) => x.isZero());
  const zeroTwist = (p: Param) =>
    holds(p, (x) => {
      const t = trigOf(x);
      return t.sin.isZero() && t.cos.constantValue()?.isOne() === true;
    });
  const noRest = (p: Param) => holds(p, (x) => splitAngle(x).rest.isZero());
  model.links.forEach((l, i) => {
    // a chain of parallel axes runs through consecutive links, each the parent of the next
    const prev = l.parent === undefined ? model.links[i - 1] : undefined;
    const twist = model.convention === 'standard' ? prev?.alpha : l.alpha;
    const continues =
      prev !== undefined &&
      prev.type === 'R' &&
      l.type === 'R' &&
      zeroTwist(twist!) &&
      zero(l.theta) &&
      (out[i - 1] !== undefined || noRest(prev.theta));
    out.push(continues ? (out[i - 1] ?? i - 1) : undefined);
  });
  return out;
}

/** Each joint's ∂/∂q_j also acts on the absolute angles φ_k (k > j) of its chain. */
function withChainRule(links: LinkPolys[], groups: readonly (number | undefined)[]): LinkPolys[] {
  return links.map((link, j) => {
    const start = groups[j] ?? j;
    const extra: [number, Poly][] = [];
    for (let k = j + 1; k < links.length && groups[k] === start; k++) {
      const t = links[k]!.joint.trig!;
      const [s] = t.sin.variables();
      const [c] = t.cos.variables();
      extra.push([s!, t.cos], [c!, t.sin.neg()]);
    }
    if (extra.length === 0) return link;
    return { ...link, joint: { ...link.joint, dRules: new Map([...link.joint.dRules, ...extra]) } };
  });
}

type Convert = (field: string, p: Param) => Poly;
type ConvertAngle = (field: string, p: Param) => Trig;

interface JointPolys {
  readonly joint: JointSymbols;
  readonly A: Transform;
  readonly axis: Vec3;
}

/** A DH row's joint and transform (dhTransform). */
function dhJoint(
  number: number,
  convention: Convention,
  l: LinkModel,
  cv: Convert,
  ca: ConvertAngle,
  arithmetic: Arithmetic,
  /** the first joint (0-based) of the chain of parallel axes this joint continues */
  start?: number,
  previous?: JointSymbols,
): JointPolys {
  let joint: JointSymbols;
  let th: Trig;
  if (start !== undefined && previous?.trig) {
    // q = φ − φ_prev (parallelGroups)
    const joints = Array.from({ length: number - start }, (_, k) => start + 1 + k);
    joint = jointSymbols(number, 'R', undefined, joints);
    const { cos: c, sin: s } = joint.trig!;
    const { cos: cp, sin: sp } = previous.trig;
    th = { cos: c.mul(cp).add(s.mul(sp)), sin: s.mul(cp).sub(c.mul(sp)) };
  } else if (l.type === 'R') {
    // θ = q_i + k·π/2 + θ0: the quarter turns exactly, θ0 folded into the joint's variables.
    const split = splitAngle(cv('theta', l.theta), arithmetic);
    joint = jointSymbols(
      number,
      'R',
      split.rest.isZero() ? undefined : { poly: split.rest, text: canonicalText(split.rest) },
    );
    th = addAngles(joint.trig!, quarterTurn(split.quarters));
  } else {
    joint = jointSymbols(number, 'P');
    th = ca('theta', l.theta);
  }
  const d0 = cv('d', l.d);
  const d = joint.q ? joint.q.add(d0) : d0;
  const dh = convention === 'standard' ? 'standard' : 'modified';
  const A = dhTransform(dh, th, d, cv('a', l.a), ca('alpha', l.alpha));
  return { joint, A, axis: EZ };
}

/**
 * A `urdf` joint (robot/types.ts JointOrigin): with F = Rz(yaw) Ry(pitch) Rx(roll) and k
 * the axis, revolute A = (F·Rot(k, q), xyz), prismatic A = (F, xyz + F k q), where
 * Rot(k, q) = cos q·E + sin q·[k]× + (1 − cos q)·k kᵀ (Rodrigues).
 */
function urdfJoint(
  number: number,
  type: 'R' | 'P',
  origin: JointOrigin,
  cv: Convert,
  ca: ConvertAngle,
): JointPolys {
  const xyz = origin.xyz.map((x, k) => cv(`xyz[${k}]`, x)) as unknown as Vec3;
  const [roll, pitch, yaw] = origin.rpy.map((x, k) => ca(`rpy[${k}]`, x)) as [Trig, Trig, Trig];
  const axis = origin.axis.map((x, k) => cv(`axis[${k}]`, x)) as unknown as Vec3;
  const F = rpyRotation(roll, pitch, yaw);
  const joint = jointSymbols(number, type);
  if (type === 'P') {
    const slide = matVec(F, axis).map((x) => x.mul(joint.q!)) as unknown as Vec3;
    return { joint, A: { R: F, p: vadd(xyz, slide) }, axis };
  }
  const { cos: c, sin: s } = joint.trig!;
  const versine = Poly.ONE.sub(c);
  const [kx, ky, kz] = axis;
  const skew: Mat3 = [
    [Poly.ZERO, kz.neg(), ky],
    [kz, Poly.ZERO, kx.neg()],
    [ky.neg(), kx, Poly.ZERO],
  ];
  const rot = [0, 1, 2].map((r) =>
    [0, 1, 2].map((col) =>
      (r === col ? c : Poly.ZERO)
        .add(s.mul(skew[r]![col]!))
        .add(versine.mul(axis[r]!).mul(axis[col]!)),
    ),
  ) as unknown as Mat3;
  return { joint, A: { R: matMul(F, rot), p: xyz }, axis };
}

/**
 * A fixed placement from xyz and roll-pitch-yaw (a frame's on its link, as a URDF origin):
 * R = Rz(yaw) Ry(pitch) Rx(roll). A RobotConfigError names a parameter it cannot convert.
 */
export function placementPolys(
  xyz: readonly Param[],
  rpy: readonly Param[],
  path: string,
  arithmetic: Arithmetic,
): Transform {
  const errors: ConfigError[] = [];
  const p = xyz.map((x, k) =>
    convert(`${path}.xyz[${k}]`, x, errors, arithmetic),
  ) as unknown as Vec3;
  const [roll, pitch, yaw] = rpy.map((x, k) =>
    convertAngle(`${path}.rpy[${k}]`, x, errors, arithmetic),
  ) as [Trig, Trig, Trig];
  if (errors.length > 0) throw new RobotConfigError(errors);
  return { R: rpyRotation(roll, pitch, yaw), p };
}

/** R = Rz(yaw) Ry(pitch) Rx(roll), URDF's fixed-axis roll-pitch-yaw. */
function rpyRotation(roll: Trig, pitch: Trig, yaw: Trig): Mat3 {
  return matMul(matMul(rotZ(yaw), rotY(pitch)), rotX(roll));
}

function rotX({ cos: c, sin: s }: Trig): Mat3 {
  const [O, I] = [Poly.ZERO, Poly.ONE];
  return [
    [I, O, O],
    [O, c, s.neg()],
    [O, s, c],
  ];
}
function rotY({ cos: c, sin: s }: Trig): Mat3 {
  const [O, I] = [Poly.ZERO, Poly.ONE];
  return [
    [c, O, s],
    [O, I, O],
    [s.neg(), O, c],
  ];
}
function rotZ({ cos: c, sin: s }: Trig): Mat3 {
  const [O, I] = [Poly.ZERO, Poly.ONE];
  return [
    [c, s.neg(), O],
    [s, c, O],
    [O, O, I],
  ];
}

/** m (|r|² E − r rᵀ) */
/** A body's mass, centre of mass, first moment and inertia (about its COM and its frame's origin). */
export type BodyPolys = Pick<
  LinkPolys,
  'mass' | 'com' | 'firstMoment' | 'inertiaCom' | 'inertiaOrigin'
>;

/** A link's or the floating base's body as polynomials (`path` names its fields). */
function body(
  model: RobotModel,
  l: BodyParams,
  path: string,
  errors: ConfigError[],
  arithmetic: Arithmetic,
): BodyPolys {
  const mass = convert(`${path}.mass`, l.mass, errors, arithmetic);
  const com = l.com.map((c, k) =>
    convert(`${path}.com[${k}]`, c, errors, arithmetic),
  ) as unknown as Vec3;
  const I = l.inertia;
  const t = (k: keyof typeof I) => convert(`${path}.inertia.${k}`, I[k], errors, arithmetic);
  const [xx, yy, zz, xy, xz, yz] = [t('xx'), t('yy'), t('zz'), t('xy'), t('xz'), t('yz')];
  const given: Mat3 = [
    [xx, xy, xz],
    [xy, yy, yz],
    [xz, yz, zz],
  ];
  // Parallel-axis theorem: I_o = I_c + m (|r|² E − r rᵀ).
  const shift = parallelAxis(mass, com);
  const sub = (a: Mat3, b: Mat3, sign: 1 | -1): Mat3 =>
    a.map((row, r) =>
      row.map((x, c) => (sign > 0 ? x.add(b[r]![c]!) : x.sub(b[r]![c]!))),
    ) as unknown as Mat3;
  return {
    mass,
    com,
    firstMoment: com.map((c) => mass.mul(c)) as unknown as Vec3,
    inertiaCom: model.inertiaFrame === 'com' ? given : sub(given, shift, -1),
    inertiaOrigin: model.inertiaFrame === 'origin' ? given : sub(given, shift, 1),
  };
}

/**
 * A floating base's body (issue 32) as polynomials, in frame 0: what the closed form of a
 * floating robot adds to its bolted joints' (floating-derive.ts). A RobotConfigError names
 * a field that does not convert.
 */
export function baseBodyPolys(model: RobotModel, arithmetic: Arithmetic): BodyPolys {
  const errors: ConfigError[] = [];
  const b = body(model, model.baseBody!, 'baseBody', errors, arithmetic);
  if (errors.length > 0) throw new RobotConfigError(errors);
  return b;
}

function parallelAxis(m: Poly, r: Vec3): Mat3 {
  const r2 = r[0].mul(r[0]).add(r[1].mul(r[1])).add(r[2].mul(r[2]));
  const e = (i: number, j: number) => (i === j ? r2 : Poly.ZERO).sub(r[i]!.mul(r[j]!)).mul(m);
  return [
    [e(0, 0), e(0, 1), e(0, 2)],
    [e(1, 0), e(1, 1), e(1, 2)],
    [e(2, 0), e(2, 1), e(2, 2)],
  ];
}

/**
 * The pseudo-inertia matrix of the 1988 paper's (2.9), about the origin of frame i:
 * J = ∫ [r;1][r;1]ᵀ dm = [[½ tr(I_o) E − I_o, m r], [m rᵀ, m]].
 * (I_o holds tensor entries: its xy is −∫xy dm, so J's xy is ∫xy dm = −I_o,xy.)
 */
export function pseudoInertia(link: LinkPolys): Poly[][] {
  const Io = link.inertiaOrigin;
  const half = Io[0][0].add(Io[1][1]).add(Io[2][2]).scale(Rational.HALF);
  const J: Poly[][] = [];
  for (let r = 0; r < 3; r++) {
    const row: Poly[] = [];
    for (let c = 0; c < 3; c++) row.push((r === c ? half : Poly.ZERO).sub(Io[r]![c]!));
    row.push(link.firstMoment[r]!);
    J.push(row);
  }
  J.push([...link.firstMoment, link.mass]);
  return J;
}
