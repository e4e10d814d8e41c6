/**
 * A robot's configuration space in numbers (issue 32): the sizes nq and nv, the check of a
 * state, and integration on the joints' Lie groups (Pinocchio's integrate). A revolute or
 * prismatic joint's q moves by v·h; a free-flyer's pose (x, y, z, qx, qy, qz, qw) moves by
 * the exponential map of its twist, never by adding to the quaternion:
 *
 *   R ← R exp([ω h]×),  p ← p + R V(ω h) v h,
 *   V(φ) = E + (1 − cos θ)/θ² [φ]× + (θ − sin θ)/θ³ [φ]×²,  θ = |φ|
 *
 * (SE(3)'s exponential, Murray, Li & Sastry 1994 §2.3; Pinocchio's exp6 with v and ω in the
 * body's axes), the quaternion multiplied by exp's and normalized against round-off.
 */
import { coordinatesOf, type Coordinates } from '../model/coordinates';
import { quaternionMatrix } from '../model/free-flyer';
import { numberField } from '../spatial/field';
import { RobotConfigError } from '../robot/types';
import { linksOf } from './newton-euler';
import type { NumericRobot } from './numeric-robot';

export interface ConfigurationSizes {
  /** position coordinates (7 + n floating, else n) */
  readonly nq: number;
  /** velocity coordinates (6 + n floating, else n) */
  readonly nv: number;
}

export function configurationSizes(robot: NumericRobot): ConfigurationSizes {
  const { nq, nv } = coordinatesOf(linksOf(robot));
  return { nq, nv };
}

/** How far |quaternion| may be from 1 before a state is refused (4-digit rounding passes). */
export const QUATERNION_TOLERANCE = 1e-3;

/**
 * Throws a RobotConfigError naming the field unless q has nq finite entries (a free-flyer's
 * quaternion of norm 1 within QUATERNION_TOLERANCE) and q̇, q̈ have nv, where given.
 */
export function checkConfiguration(
  robot: NumericRobot,
  state: { q: ArrayLike<number>; qd?: ArrayLike<number>; qdd?: ArrayLike<number> },
  path = 'state',
): void {
  const links = linksOf(robot);
  const at = coordinatesOf(links);
  const fail = (field: string, message: string): never => {
    throw new RobotConfigError([{ path: `${path}.${field}`, message }]);
  };
  for (const key of ['q', 'qd', 'qdd'] as const) {
    const x = state[key];
    if (x === undefined) {
      if (key === 'q') fail(key, 'required');
      continue;
    }
    const n = key === 'q' ? at.nq : at.nv;
    const what =
      robot.floating && key === 'q'
        ? `7 + ${n - 7} numbers (x y z qx qy qz qw, then the joints)`
        : robot.floating
          ? `6 + ${n - 6} numbers (v, ω of the base in its axes, then the joints)`
          : `${n} numbers`;
    if (x.length !== n) fail(key, `has ${x.length} entries; the robot needs ${what}`);
    for (let i = 0; i < n; i++)
      if (!Number.isFinite(x[i])) fail(`${key}[${i}]`, 'is not a finite number');
  }
  links.forEach((l, i) => {
    if (l.joint.type !== 'free') return;
    const k = at.iq[i]! + 3;
    const norm = Math.hypot(state.q[k]!, state.q[k + 1]!, state.q[k + 2]!, state.q[k + 3]!);
    if (Math.abs(norm - 1) > QUATERNION_TOLERANCE)
      fail(
        `q[${k}..${k + 3}]`,
        `the base's quaternion (qx qy qz qw) has norm ${norm.toPrecision(6)}, not 1: give a unit quaternion ([0, 0, 0, 1] is upright)`,
      );
  });
}

/** The unit quaternion of q (norm 1 within the tolerance) made exactly unit: for the joints' R. */
export function normalizedConfiguration(robot: NumericRobot, q: ArrayLike<number>): number[] {
  const out = Array.from(q);
  const links = linksOf(robot);
  const at = coordinatesOf(links);
  links.forEach((l, i) => {
    if (l.joint.type !== 'free') return;
    const k = at.iq[i]! + 3;
    const s = Math.hypot(out[k]!, out[k + 1]!, out[k + 2]!, out[k + 3]!);
    for (let j = 0; j < 4; j++) out[k + j] = out[k + j]! / s;
  });
  return out;
}

/** q ⊕ v·h on the joints' groups, into `out` (may be q). */
export function integrateConfiguration(
  robot: NumericRobot,
  q: ArrayLike<number>,
  v: ArrayLike<number>,
  h: number,
  out: number[] | Float64Array,
): void {
  const links = linksOf(robot);
  const at = coordinatesOf(links);
  links.forEach((l, i) => {
    const iq = at.iq[i]!;
    const iv = at.iv[i]!;
    if (l.joint.type === 'free') freeFlyerStep(q, iq, v, iv, h, out);
    else out[iq] = q[iq]! + h * v[iv]!;
  });
}

/** The free-flyer's pose at q[iq …] moved by exp((v, ω)·h), body axes (the header). */
function freeFlyerStep(
  q: ArrayLike<number>,
  iq: number,
  v: ArrayLike<number>,
  iv: number,
  h: number,
  out: number[] | Float64Array,
): void {
  const u = [v[iv]! * h, v[iv + 1]! * h, v[iv + 2]! * h];
  const phi = [v[iv + 3]! * h, v[iv + 4]! * h, v[iv + 5]! * h];
  const th2 = phi[0]! ** 2 + phi[1]! ** 2 + phi[2]! ** 2;
  const th = Math.sqrt(th2);
  // (1 − cos θ)/θ² and (θ − sin θ)/θ³, by their series near 0
  const a = th < 1e-4 ? 0.5 - th2 / 24 : (1 - Math.cos(th)) / th2;
  const b = th < 1e-4 ? 1 / 6 - th2 / 120 : (th - Math.sin(th)) / (th2 * th);
  const pu = cross(phi, u);
  const ppu = cross(phi, pu);
  const local = [0, 1, 2].map((k) => u[k]! + a * pu[k]! + b * ppu[k]!);
  // p += R(quaternion) · local, then the quaternion turned by exp([φ]×)
  const R = quaternionRows(q, iq);
  for (let k = 0; k < 3; k++)
    out[iq + k] =
      q[iq + k]! + R[k]![0]! * local[0]! + R[k]![1]! * local[1]! + R[k]![2]! * local[2]!;
  turnQuaternion(q, iq, phi, out);
}

/**
 * Local coordinates y (nv values) about a configuration q0, for integrating with a Runge-Kutta
 * method of full order on the joints' groups (Munthe-Kaas 1998's RKMK; Hairer, Lubich &
 * Wanner, Geometric Numerical Integration, IV.8): a revolute or prismatic joint's y is q − q0;
 * a free-flyer's is (Δp, θ), its origin moved by Δp in world axes and its axes by exp([θ]×):
 *
 *   p = p0 + Δp,   R = R0 exp([θ]×),
 *   Δṗ = R v,      θ̇ = J_r(θ)⁻¹ ω,
 *   J_r(θ)⁻¹ = E + ½[θ]× + (1/θ² − (1 + cos θ)/(2 θ sin θ)) [θ]×²
 *
 * (the inverse of SO(3)'s right Jacobian, for ω in body axes: Chirikjian 2012 §10.6; Barfoot
 * 2017 §7.1.5). The step's result is q0 ⊕ y, a unit quaternion by construction.
 */
export interface ConfigurationChart {
  readonly nq: number;
  readonly nv: number;
  /** q0 ⊕ y into out */
  point(q0: ArrayLike<number>, y: ArrayLike<number>, out: Float64Array): void;
  /** ẏ at y (q = q0 ⊕ y given) for the velocity v, into out (not y) */
  rate(q: ArrayLike<number>, y: ArrayLike<number>, v: ArrayLike<number>, out: Float64Array): void;
}

/** The chart of a robot's configuration space (the identity's where every joint is 1-dof). */
export function configurationChart(robot: NumericRobot): ConfigurationChart {
  return chartOf(coordinatesOf(linksOf(robot)), (i) => linksOf(robot)[i]!.joint.type === 'free');
}

/** The identity chart of n one-degree-of-freedom joints: q0 ⊕ y = q0 + y, ẏ = v. */
export function identityChart(n: number): ConfigurationChart {
  return {
    nq: n,
    nv: n,
    point(q0, y, out) {
      for (let i = 0; i < n; i++) out[i] = q0[i]! + y[i]!;
    },
    rate(_q, _y, v, out) {
      for (let i = 0; i < n; i++) out[i] = v[i]!;
    },
  };
}

/** The chart of a free-flyer root and nv − 6 one-degree-of-freedom joints (plain data's). */
export function floatingBaseChart(nv: number): ConfigurationChart {
  const n = nv - 6 + 1;
  const iq = Int32Array.from({ length: n }, (_, i) => (i === 0 ? 0 : 6 + i));
  const iv = Int32Array.from({ length: n }, (_, i) => (i === 0 ? 0 : 5 + i));
  return chartOf({ nq: nv + 1, nv, iq, iv }, (i) => i === 0);
}

function chartOf(
  at: Pick<Coordinates, 'nq' | 'nv' | 'iq' | 'iv'>,
  isFree: (link: number) => boolean,
): ConfigurationChart {
  const all = Array.from(at.iq, (_, i) => i);
  const free = all.filter(isFree);
  const scalar = all.filter((i) => !isFree(i));
  return {
    nq: at.nq,
    nv: at.nv,
    point(q0, y, out) {
      for (const i of scalar) out[at.iq[i]!] = q0[at.iq[i]!]! + y[at.iv[i]!]!;
      for (const i of free) freeFlyerPoint(q0, at.iq[i]!, y, at.iv[i]!, out);
    },
    rate(q, y, v, out) {
      for (const i of scalar) out[at.iv[i]!] = v[at.iv[i]!]!;
      for (const i of free) freeFlyerRate(q, at.iq[i]!, y, v, at.iv[i]!, out);
    },
  };
}

/** The quaternion (x, y, z, w) times exp([φ]×)'s, (sin(θ/2) φ/θ, cos(θ/2)), normalized. */
function turnQuaternion(
  q: ArrayLike<number>,
  iq: number,
  phi: readonly number[],
  out: Float64Array | number[],
): void {
  const th2 = phi[0]! ** 2 + phi[1]! ** 2 + phi[2]! ** 2;
  const th = Math.sqrt(th2);
  const s = th < 1e-4 ? 0.5 - th2 / 48 : Math.sin(th / 2) / th;
  const [ex, ey, ez, ew] = [phi[0]! * s, phi[1]! * s, phi[2]! * s, Math.cos(th / 2)];
  const [x, y, z, w] = [q[iq + 3]!, q[iq + 4]!, q[iq + 5]!, q[iq + 6]!];
  const nx = w * ex + x * ew + y * ez - z * ey;
  const ny = w * ey - x * ez + y * ew + z * ex;
  const nz = w * ez + x * ey - y * ex + z * ew;
  const nw = w * ew - x * ex - y * ey - z * ez;
  const n = Math.hypot(nx, ny, nz, nw);
  out[iq + 3] = nx / n;
  out[iq + 4] = ny / n;
  out[iq + 5] = nz / n;
  out[iq + 6] = nw / n;
}

function freeFlyerPoint(
  q0: ArrayLike<number>,
  iq: number,
  y: ArrayLike<number>,
  iv: number,
  out: Float64Array,
): void {
  for (let k = 0; k < 3; k++) out[iq + k] = q0[iq + k]! + y[iv + k]!;
  turnQuaternion(q0, iq, [y[iv + 3]!, y[iv + 4]!, y[iv + 5]!], out);
}

function freeFlyerRate(
  q: ArrayLike<number>,
  iq: number,
  y: ArrayLike<number>,
  v: ArrayLike<number>,
  iv: number,
  out: Float64Array,
): void {
  const R = quaternionRows(q, iq);
  const lin = [v[iv]!, v[iv + 1]!, v[iv + 2]!];
  // Δṗ = R v
  for (let k = 0; k < 3; k++)
    out[iv + k] = R[k]![0]! * lin[0]! + R[k]![1]! * lin[1]! + R[k]![2]! * lin[2]!;
  // θ̇ = J_r(θ)⁻¹ ω
  const t = [y[iv + 3]!, y[iv + 4]!, y[iv + 5]!];
  const om = [v[iv + 3]!, v[iv + 4]!, v[iv + 5]!];
  const th2 = t[0]! ** 2 + t[1]! ** 2 + t[2]! ** 2;
  const th = Math.sqrt(th2);
  // 1/θ² − (1 + cos θ)/(2θ sin θ) = 1/12 + θ²/720 + …
  const k = th < 1e-3 ? 1 / 12 + th2 / 720 : 1 / th2 - (1 + Math.cos(th)) / (2 * th * Math.sin(th));
  const tw = cross(t, om);
  const ttw = cross(t, tw);
  for (let j = 0; j < 3; j++) out[iv + 3 + j] = om[j]! + 0.5 * tw[j]! + k * ttw[j]!;
}

function cross(p: readonly number[], r: readonly number[]): number[] {
  return [
    p[1]! * r[2]! - p[2]! * r[1]!,
    p[2]! * r[0]! - p[0]! * r[2]!,
    p[0]! * r[1]! - p[1]! * r[0]!,
  ];
}

/** R of the unit quaternion at q[iq + 3 …] (model/free-flyer.ts's quaternionMatrix, in numbers). */
function quaternionRows(q: ArrayLike<number>, iq: number): number[][] {
  return quaternionMatrix(numberField, q[iq + 3]!, q[iq + 4]!, q[iq + 5]!, q[iq + 6]!).map((r) => [
    ...r,
  ]);
}

/**
 * One value per joint (the robot's links) as one per velocity coordinate: a floating base's
 * six first, `base` each (its joints come first in the tree: newtonEulerLinks).
 */
export function perVelocityCoordinate(
  robot: NumericRobot,
  perJoint: readonly number[],
  base = 0,
): number[] {
  const { nv } = configurationSizes(robot);
  return [...new Array<number>(nv - perJoint.length).fill(base), ...perJoint];
}
