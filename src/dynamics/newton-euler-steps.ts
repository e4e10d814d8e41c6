/**
 * The Newton-Euler route step by step (issue 24): the recursion's quantities per link as
 * canonical polynomials, each vector in its own link's frame, in the order a textbook
 * works them (Luh, Walker & Paul 1980; Craig, Introduction to Robotics, ch. 6):
 *
 * outward, from the base at rest with v̇_0 = −g (so that gravity needs no term of its own):
 *   ω_i, ω̇_i     angular velocity and acceleration of link i
 *   v̇_i          linear acceleration of frame i's origin
 *   v̇_ci         of the centre of mass:  v̇_ci = v̇_i + ω̇_i × c_i + ω_i × (ω_i × c_i)
 *   F_i = m_i v̇_ci,   N_i = I_ci ω̇_i + ω_i × I_ci ω_i
 * inward, from the last link (a tree: the sum over the children):
 *   f_i = F_i + Σ_c ⁱR_c f_c
 *   n_i = N_i + c_i × F_i + Σ_c (ⁱR_c n_c + ⁱp_c × ⁱR_c f_c)   (about frame i's origin)
 *   τ_i = the joint axis · n (revolute) or · f (prismatic), + Ia_i q̈_i + friction.
 *
 * The joint of the standard DH convention turns about z of its parent's frame, at the
 * parent's origin (ω_i = ω_p + z q̇_i there, Paul's); the modified convention's and URDF's
 * act at frame i itself, about its axis (Craig's). τ_i equals the Lagrange-Euler τ_i exactly
 * (tested): two routes, one canonical polynomial.
 */
import { Poly } from '../cas/poly';
import type { Derivation } from './derive';
import { cross, matTVec, matVec, vadd, vscale, ZERO3, type Vec3 } from './vec';

/** The recursion's vectors per link, in the order they are worked out. */
export const NE_KEYS = ['w', 'dw', 'dv', 'dvc', 'F', 'N', 'f', 'n'] as const;
export type NewtonEulerVector = (typeof NE_KEYS)[number];

/** One link's vectors (each in the link's frame) and its joint's τ. */
export type NewtonEulerLinkSteps<V = Vec3, S = Poly> = {
  readonly [K in NewtonEulerVector]: V;
} & { readonly tau: S };

const dot3 = (a: Vec3, b: Vec3): Poly => a[0].mul(b[0]).add(a[1].mul(b[1])).add(a[2].mul(b[2]));
const Z: Vec3 = [Poly.ZERO, Poly.ZERO, Poly.ONE];

export function newtonEulerSteps(d: Derivation): NewtonEulerLinkSteps[] {
  const robot = d.robot;
  const n = robot.n;
  const standard = robot.model.convention === 'standard';
  const parents = robot.parents;
  const out: {
    w: Vec3;
    dw: Vec3;
    dv: Vec3;
    dvc: Vec3;
    F: Vec3;
    N: Vec3;
  }[] = [];
  const base = { w: ZERO3, dw: ZERO3, dv: vscale(robot.gravity, Poly.ONE.neg()) };
  for (let i = 0; i < n; i++) {
    const link = robot.links[i]!;
    const j = d.joints[i]!;
    const p = parents[i]! < 0 ? base : out[parents[i]!]!;
    const { R, p: P } = link.A;
    const revolute = j.type === 'R';
    let w: Vec3;
    let dw: Vec3;
    let dv: Vec3;
    if (standard) {
      // in the parent's frame, about its z through its origin; then into frame i
      const wp = revolute ? vadd(p.w, vscale(Z, j.qd)) : p.w;
      const dwp = revolute ? vadd(vadd(p.dw, vscale(Z, j.qdd)), cross(p.w, vscale(Z, j.qd))) : p.dw;
      let a = vadd(vadd(p.dv, cross(dwp, P)), cross(wp, cross(wp, P)));
      if (!revolute) a = vadd(vadd(a, vscale(Z, j.qdd)), vscale(cross(wp, Z), j.qd.add(j.qd)));
      w = matTVec(R, wp);
      dw = matTVec(R, dwp);
      dv = matTVec(R, a);
    } else {
      // the joint at frame i, about its axis (in frame i)
      const axis = link.axis;
      const wIn = matTVec(R, p.w);
      w = revolute ? vadd(wIn, vscale(axis, j.qd)) : wIn;
      dw = matTVec(R, p.dw);
      if (revolute) dw = vadd(vadd(dw, cross(wIn, vscale(axis, j.qd))), vscale(axis, j.qdd));
      dv = matTVec(R, vadd(vadd(p.dv, cross(p.dw, P)), cross(p.w, cross(p.w, P))));
      if (!revolute)
        dv = vadd(vadd(dv, vscale(cross(w, axis), j.qd.add(j.qd))), vscale(axis, j.qdd));
    }
    const c = link.com;
    const dvc = vadd(vadd(dv, cross(dw, c)), cross(w, cross(w, c)));
    const F = vscale(dvc, link.mass);
    const I = link.inertiaCom;
    const N = vadd(matVec(I, dw), cross(w, matVec(I, w)));
    out.push({ w, dw, dv, dvc, F, N });
  }
  // inward
  const f: Vec3[] = out.map((o) => o.F);
  const m: Vec3[] = out.map((o, i) => vadd(o.N, cross(robot.links[i]!.com, o.F)));
  for (let i = n - 1; i >= 0; i--) {
    const par = parents[i]!;
    if (par < 0) continue;
    const { R, p: P } = robot.links[i]!.A;
    const fi = matVec(R, f[i]!);
    f[par] = vadd(f[par]!, fi);
    m[par] = vadd(vadd(m[par]!, matVec(R, m[i]!)), cross(P, fi));
  }
  return out.map((o, i) => {
    const link = robot.links[i]!;
    const j = d.joints[i]!;
    let tau: Poly;
    if (standard) {
      // about the parent's z, through the parent's origin
      const { R, p: P } = link.A;
      const fp = matVec(R, f[i]!);
      tau = j.type === 'R' ? dot3(Z, vadd(matVec(R, m[i]!), cross(P, fp))) : dot3(Z, fp);
    } else tau = j.type === 'R' ? dot3(link.axis, m[i]!) : dot3(link.axis, f[i]!);
    tau = tau.add(link.Ia.mul(j.qdd)).add(d.friction[i]!);
    return { ...o, f: f[i]!, n: m[i]!, tau };
  });
}
