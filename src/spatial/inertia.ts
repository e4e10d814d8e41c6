/**
 * A rigid body's inertia over any field: the one parallel-axis move and the one map
 * between a body and its 10 standard parameters (issue 21).
 *
 * Parallel-axis theorem (Steiner; Featherstone 2008 §2.13): a body of mass m whose centre
 * of mass is at c has, about a point O with c measured from O,
 *
 *   I_O = I_C + m (|c|² 1 − c cᵀ),
 *
 * and moving a body given about O by a rigid motion (R, p) — its frame's axes rotated by
 * R, its origin carried to p — gives, about the new origin,
 *
 *   m' = m,  s' = R s + m p  (s = m c, the first moment),
 *   J' = R J Rᵀ + m (|p|² 1 − p pᵀ) + 2 (p·s_R) 1 − p s_Rᵀ − s_R pᵀ  (s_R = R s),
 *
 * with J the inertia about the origin (Khalil & Dombre 2002, eq. 9.13 and §9.3: what the
 * grouping of inertial parameters moves from one link to its parent).
 *
 * The 10 standard parameters (Khalil & Dombre's order, as the identification uses them):
 * XX, XY, XZ, YY, YZ, ZZ of J about the link frame's origin, MX, MY, MZ = m c, and M.
 */
import type { Field } from './field';
import { symmetric, vec3Ops, type Mat3, type Vec3 } from './vec3';

/** A body about its link frame's origin: J = I_O, s = m c. */
export interface BodyAtOrigin<T> {
  readonly M: T;
  /** the first moment m c */
  readonly MS: Vec3<T>;
  /** the inertia about the frame's origin */
  readonly J: Mat3<T>;
}

/**
 * The (r, k) entry of m (|c|² 1 − c cᵀ), given the first moment s = m c: on the diagonal
 * s_{r+1} c_{r+1} + s_{r+2} c_{r+2} (indices mod 3: m (|c|² − c_r²) without forming |c|²),
 * off it −s_r c_k.
 */
function steinerShift<T>(F: Field<T>, s: Vec3<T>, c: Vec3<T>, r: number, k: number): T {
  return r === k
    ? F.add(F.mul(s[(r + 1) % 3]!, c[(r + 1) % 3]!), F.mul(s[(r + 2) % 3]!, c[(r + 2) % 3]!))
    : F.neg(F.mul(s[r]!, c[k]!));
}

/** I_O = I_C + m (|c|² 1 − c cᵀ): the inertia about the origin from that about the COM. */
export function inertiaAboutOrigin<T>(F: Field<T>, s: Vec3<T>, c: Vec3<T>, Ic: Mat3<T>): Mat3<T> {
  return symmetric((r, k) => F.add(Ic[r]![k]!, steinerShift(F, s, c, r, k)));
}

/** I_C = I_O − m (|c|² 1 − c cᵀ): the inverse of inertiaAboutOrigin, term for term. */
export function inertiaAboutCom<T>(F: Field<T>, s: Vec3<T>, c: Vec3<T>, Io: Mat3<T>): Mat3<T> {
  return symmetric((r, k) => F.sub(Io[r]![k]!, steinerShift(F, s, c, r, k)));
}

/** A body of mass m with its COM at c and inertia Ic about the COM, about the origin. */
export function bodyAtOrigin<T>(F: Field<T>, m: T, c: Vec3<T>, Ic: Mat3<T>): BodyAtOrigin<T> {
  const MS = vec3Ops(F).scale(c, m);
  return { M: m, MS, J: inertiaAboutOrigin(F, MS, c, Ic) };
}

/** The body moved by (R, p), about the new origin (the header's J'). */
export function moveBody<T>(
  F: Field<T>,
  b: BodyAtOrigin<T>,
  R: Mat3<T>,
  p: Vec3<T>,
): BodyAtOrigin<T> {
  const V = vec3Ops(F);
  const s = V.apply(R, b.MS);
  const Mp = V.scale(p, b.M);
  const pp = V.dot(p, Mp);
  const ps = F.mul(F.constant(2), V.dot(p, s));
  const RJRt = congruence(F, R, b.J);
  return {
    M: b.M,
    MS: V.add(s, Mp),
    J: V.symmetric((r, c) => {
      // (R J Rᵀ)_rc − (p_r m p_c + (p_r s_c + s_r p_c)), and + (m|p|² + 2 p·s) on the diagonal
      const shift = F.add(F.mul(p[r]!, Mp[c]!), F.add(F.mul(p[r]!, s[c]!), F.mul(s[r]!, p[c]!)));
      const x = F.sub(RJRt[r]![c]!, shift);
      return r === c ? F.add(x, F.add(pp, ps)) : x;
    }),
  };
}

/** R A Rᵀ for a symmetric A (a tensor's axes turned by R). */
export function congruence<T>(F: Field<T>, R: Mat3<T>, A: Mat3<T>): Mat3<T> {
  const V = vec3Ops(F);
  const RA = V.matMul(R, A);
  return V.symmetric((r, c) => V.dot(RA[r]!, R[c]!));
}

/** Two bodies about one origin as one: masses, first moments and inertias add. */
export function addBodies<T>(F: Field<T>, a: BodyAtOrigin<T>, b: BodyAtOrigin<T>): BodyAtOrigin<T> {
  const V = vec3Ops(F);
  return {
    M: F.add(a.M, b.M),
    MS: V.add(a.MS, b.MS),
    J: V.symmetric((r, c) => F.add(a.J[r]![c]!, b.J[r]![c]!)),
  };
}

/** The 10 standard parameters' names, in Khalil's order: XX XY XZ YY YZ ZZ MX MY MZ M. */
export const STANDARD_PARAMETER_NAMES = [
  'XX',
  'XY',
  'XZ',
  'YY',
  'YZ',
  'ZZ',
  'MX',
  'MY',
  'MZ',
  'M',
] as const;
export type StandardParameterName = (typeof STANDARD_PARAMETER_NAMES)[number];

export type StandardParameters<T> = readonly [T, T, T, T, T, T, T, T, T, T];

/** [XX, XY, XZ, YY, YZ, ZZ, MX, MY, MZ, M] of a body about its origin. */
export function standardParameters<T>(b: BodyAtOrigin<T>): StandardParameters<T> {
  const { J, MS, M } = b;
  return [J[0][0], J[0][1], J[0][2], J[1][1], J[1][2], J[2][2], MS[0], MS[1], MS[2], M];
}

/** The body whose standard parameters these are (10 of them, in that order). */
export function bodyOfParameters<T>(p: readonly T[]): BodyAtOrigin<T> {
  if (p.length !== 10) throw new RangeError(`a body has 10 standard parameters, not ${p.length}`);
  const [XX, XY, XZ, YY, YZ, ZZ, MX, MY, MZ, M] = p as StandardParameters<T>;
  return {
    M,
    MS: [MX, MY, MZ],
    J: [
      [XX, XY, XZ],
      [XY, YY, YZ],
      [XZ, YZ, ZZ],
    ],
  };
}
