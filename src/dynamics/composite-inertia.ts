/**
 * D (= M) by composite rigid bodies (Walker & Orin 1982; Featherstone's CRBA; Khalil &
 * Dombre ch. 9), in closed form. Each link's spatial inertia about its frame origin,
 * (m, h = m r, J = I_O), is carried down the chain: the bodies i…n make one rigid body
 * whose inertia, moved into the frame before by A = (R, p), is
 *   M' = M,   h' = c + M p  (c = R h),
 *   J' = R J Rᵀ − (p cᵀ + c pᵀ) + 2 (c·p) 1 − M (p pᵀ − |p|² 1)
 * (from J_O = −Σ m [y×]² with y = R x + p). A motion (ω, v) at O_k in frame k meets the
 * composite body of links k…n with momentum
 *   f = M v + ω × h,   n = J ω + h × v,
 * and D_jk = W_j · n + V_j · f, with (W_j, V_j) the motion of joint j ≤ k, all in frame k
 * at O_k (link-jacobians.ts: link k's columns). Joint k's own motion there is a constant
 * of its row (standard DH: R_kᵀ z, R_kᵀ (z × p_k), free of q_k), the composite body of
 * links k…n depends on the joints after k and the motions of the joints j < k on those
 * up to k: every product is of polynomials in disjoint joints, so nothing is built only
 * to cancel, as in Σ_i m_i Vc_i[j]·Vc_i[k] + W_i[j]ᵀ I_i W_i[k].
 */
import { dot, Poly } from '../cas/poly';
import { Rational } from '../cas/rational';
import type { LinkJacobians } from './link-jacobians';
import { tick, type RunControl } from './progress';
import type { RobotPolys } from './robot-polys';
import { cross, matMul, matVec, vadd, vscale, type Mat3, type Transform, type Vec3 } from './vec';

/** A rigid body's spatial inertia about a frame's origin, in that frame's axes. */
export interface SpatialInertia {
  readonly M: Poly;
  /** first moment m r */
  readonly h: Vec3;
  /** inertia tensor about the origin */
  readonly J: Mat3;
}

export function addInertia(a: SpatialInertia, b: SpatialInertia): SpatialInertia {
  const J = a.J.map((row, r) => row.map((x, s) => x.add(b.J[r]![s]!))) as unknown as Mat3;
  return { M: a.M.add(b.M), h: vadd(a.h, b.h), J };
}

/** The body given in frame i, expressed in frame i−1 (A = ^{i−1}A_i). */
export function moveInertia(body: SpatialInertia, A: Transform): SpatialInertia {
  const { R, p } = A;
  const { M, h, J } = body;
  const c = matVec(R, h);
  const Mp = vscale(p, M);
  const cp2 = [c[0], c[1], c[2], c[0], c[1], c[2], Mp[0], Mp[1], Mp[2]];
  const pp = [p[0], p[1], p[2], p[0], p[1], p[2], p[0], p[1], p[2]];
  const RJRt = A.planes && exactly(J, A.planes) ? conjugateByPlanes(J, A.planes) : undefined;
  const RJ = RJRt ? undefined : matMul(R, J);
  // J'_rs = (R J Rᵀ)_rs − p_r c_s − c_r p_s − M p_r p_s (+ 2 c·p + M |p|² on the diagonal)
  const entry = (r: number, s: number): Poly => {
    const a = [p[r]!.neg(), c[r]!.neg(), Mp[r]!.neg(), ...(r === s ? cp2 : [])];
    const b = [c[s]!, p[s]!, p[s]!, ...(r === s ? pp : [])];
    return RJRt ? RJRt[r]![s]!.add(dot(a, b)) : dot([...RJ![r]!, ...a], [...R[s]!, ...b]);
  };
  const J01 = entry(0, 1);
  const J02 = entry(0, 2);
  const J12 = entry(1, 2);
  const moved: Mat3 = [
    [entry(0, 0), J01, J02],
    [J01, entry(1, 1), J12],
    [J02, J12, entry(2, 2)],
  ];
  return { M, h: vadd(c, Mp), J: moved };
}

const TWO = Rational.of(2);
const MINUS_TWO = Rational.of(-2);

type Planes = NonNullable<Transform['planes']>;
type CosSin = Planes['theta'];

/**
 * Whether J and the angles have exact coefficients only. Then R J Rᵀ by plane rotations
 * is the same canonical polynomial as by the 3×3 products; with measured (floating-point)
 * numbers the sums would round in another order, so those keep the 3×3 products.
 */
function exactly(J: Mat3, planes: Planes): boolean {
  const polys = [...J[0], J[1][1], J[1][2], J[2][2], planes.theta.cos, planes.theta.sin];
  polys.push(planes.alpha.cos, planes.alpha.sin);
  return polys.every((q) => q.isExact());
}

/**
 * R S Rᵀ for symmetric S and R = Rz(θ) Rx(α) (or Rx(α) Rz(θ)): each plane rotation
 * [[c, −s], [s, c]] of the block [[a, b], [b, d]], with e the column to the third axis, gives
 *   a' = d + c²(a − d) − 2cs b,   d' = a + d − a',   b' = cs (a − d) + (2c² − 1) b,
 *   e' = (c e₁ − s e₂, s e₁ + c e₂)
 * (with s² = 1 − c², the ring's own rule): a few products of each entry by one- or
 * two-term polynomials, where R J Rᵀ as 3×3 products takes dozens (the symbolic PUMA's
 * composite bodies: 21,681 term products before, 12,158 now).
 */
export function conjugateByPlanes(S: Mat3, planes: Planes): Mat3 {
  const byZ = (m: Mat3) => rotateZ(m, planes.theta);
  const byX = (m: Mat3) => rotateX(m, planes.alpha);
  return planes.zFirst ? byZ(byX(S)) : byX(byZ(S));
}

/** One plane rotation of the block [[a, b], [b, d]] and the column e to the third axis. */
function rotatePlane(a: Poly, b: Poly, d: Poly, e1: Poly, e2: Poly, { cos: c, sin: s }: CosSin) {
  const cc = c.mul(c);
  const cs = c.mul(s);
  const diff = a.sub(d);
  const a2 = dot([Poly.ONE, cc, cs], [d, diff, b.scale(MINUS_TWO)]);
  return {
    a: a2,
    d: a.add(d).sub(a2),
    b: dot([cs, cc.scale(TWO).sub(Poly.ONE)], [diff, b]),
    e1: dot([c, s.neg()], [e1, e2]),
    e2: dot([s, c], [e1, e2]),
  };
}

function rotateZ(m: Mat3, angle: CosSin): Mat3 {
  if (angle.sin.isZero() && angle.cos.equals(Poly.ONE)) return m;
  const r = rotatePlane(m[0][0], m[0][1], m[1][1], m[0][2], m[1][2], angle);
  return [
    [r.a, r.b, r.e1],
    [r.b, r.d, r.e2],
    [r.e1, r.e2, m[2][2]],
  ];
}

function rotateX(m: Mat3, angle: CosSin): Mat3 {
  if (angle.sin.isZero() && angle.cos.equals(Poly.ONE)) return m;
  const r = rotatePlane(m[1][1], m[1][2], m[2][2], m[0][1], m[0][2], angle);
  return [
    [m[0][0], r.e1, r.e2],
    [r.e1, r.a, r.b],
    [r.e2, r.b, r.d],
  ];
}

/**
 * W·n + V·f for the momentum (n, f) of `body` moving with the twist (ω, v): the kinetic
 * energy's bilinear form ⟨(W, V), I (ω, v)⟩ (absolute-angles.ts pairs link by link).
 */
export function kineticPairing(W: Vec3, V: Vec3, body: SpatialInertia, omega: Vec3, v: Vec3): Poly {
  return pairing(W, V, momentum(body, omega, v));
}

/** (n, f) = (J ω + h × v, M v + ω × h): the momentum of `body` moving with (ω, v). */
export function momentum(body: SpatialInertia, omega: Vec3, v: Vec3): Poly[] {
  const f = vadd(vscale(v, body.M), cross(omega, body.h));
  const n = vadd(matVec(body.J, omega), cross(body.h, v));
  return [...n, ...f];
}

/** W·n + V·f */
function pairing(W: Vec3, V: Vec3, nf: readonly Poly[]): Poly {
  return dot([...W, ...V], nf);
}

/**
 * bodies[k]: links k…n−1 as one rigid body about O_k in frame k's axes, carried down the
 * chain by bodies[k] = link k + bodies[k+1] moved by A_{k+1} (on a tree: link k and its
 * descendants, link k + each child's composite body moved by the child's A). Its mass and first moment
 * are what gravity needs too (gravity.ts).
 */
export function compositeBodies(robot: RobotPolys, control?: RunControl): SpatialInertia[] {
  const n = robot.n;
  const links = robot.links;
  const bodies = new Array<SpatialInertia>(n);
  for (let k = n - 1; k >= 0; k--) {
    tick(control, 'inertia', n - 1 - k, n);
    const link = links[k]!;
    let body: SpatialInertia = { M: link.mass, h: link.firstMoment, J: link.inertiaOrigin };
    // on a tree, every child's composite body (a chain: link k + 1's alone)
    for (let c = k + 1; c < n; c++)
      if (robot.parents[c] === k) body = addInertia(body, moveInertia(bodies[c]!, links[c]!.A));
    bodies[k] = body;
  }
  return bodies;
}

export function massMatrixComposite(
  robot: RobotPolys,
  J: LinkJacobians,
  bodies: readonly SpatialInertia[],
): Poly[][] {
  const n = robot.n;
  const M: Poly[][] = Array.from({ length: n }, () => new Array<Poly>(n));
  for (let k = 0; k < n; k++) {
    const body = bodies[k]!;
    // joint k's own motion in frame k: (axis, 0) or (0, axis) for modified DH and urdf; for
    // standard DH (R_kᵀ z, R_kᵀ (z × p_k)) or (0, R_kᵀ z), constants of the DH row alone
    const omega = J.W[k]![k]!;
    const v = J.V[k]![k]!;
    // the composite body's momentum under joint k's motion, the same for every j ≤ k
    const nf = momentum(body, omega, v);
    for (let j = 0; j < k; j++) M[j]![k] = M[k]![j] = pairing(J.W[k]![j]!, J.V[k]![j]!, nf);
    M[k]![k] = pairing(omega, v, nf).add(robot.links[k]!.Ia);
  }
  return M;
}
