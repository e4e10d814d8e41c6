/**
 * Joint limits as stops (issue 33 part 4): after each step, a joint past its `limits` is put
 * back on the limit, and if it is still moving outward an impulse stops it there, as a hard
 * stop does: an inelastic impact through the mass matrix,
 *
 *   q̇⁺ = q̇ + M⁻¹ Jᵀ λ,   J q̇⁺ = 0 on the joints at their stops,
 *   λ = −(J M⁻¹ Jᵀ)⁻¹ J q̇,  each λ_k pushing inward (≥ 0 at a lower stop, ≤ 0 at an upper),
 *
 * J the rows of the unit vectors of those joints (Featherstone 2008 §11.2, an impulse at a
 * contact; the active set shrinks while some λ_k would pull). The impulse takes out the
 * kinetic energy ½ λᵀ J M⁻¹ Jᵀ λ ≥ 0 and never adds any: a joint on its stop under a steady
 * load rests there, and the energy does not grow. Putting q back on the limit moves it by the
 * step's overshoot (≤ |q̇| h); a limit is never passed at the end of a step.
 *
 * A floating base: the stop is inside the robot, so it must not move its centre of mass or
 * change its momentum about it. The impulse does neither (it acts on a joint's row only, and
 * the base's rows of M q̇ are the momentum [L; K_O] about the base origin in base axes).
 * Moving the joint back does, at the same q̇, as it moves the centre of mass c = h/m within
 * the base (h and m from M's base block): so the base is moved by R (c − c') to keep c where
 * it was, and its velocity corrected by q̇ += M⁻¹ S_bᵀ μ, μ = [L; K_G + c' × L] − M_b(q') q̇
 * with K_G = K_O − c × L, so that L and the momentum about the centre of mass are as they were.
 */
import { choleskySolve } from './compiled-dynamics';
import type { ForwardModel } from './forward-model';
import { quaternionMatrix } from '../model/free-flyer';
import { numberField } from '../spatial/field';
import { vec3Ops, type Vec3 } from '../spatial/vec3';

const { cross } = vec3Ops(numberField);

/** `limits[k]`: joint k's [lower, upper], or undefined (a continuous joint, or none given). */
export type JointLimits = readonly (readonly [number, number] | undefined)[];

export class JointStops {
  private readonly D: Float64Array;
  private readonly L: Float64Array;
  private readonly scratch: Float64Array[];

  constructor(
    private readonly model: ForwardModel,
    private readonly limits: JointLimits,
    /** velocity coordinates before the joints' (a floating base's six) */
    private readonly base: number,
    /** q's index of joint k less its velocity index (1 with a floating base's quaternion) */
    private readonly shift: number,
  ) {
    const n = model.n;
    this.D = new Float64Array(n * n);
    this.L = new Float64Array(n * n);
    this.scratch = [new Float64Array(n), new Float64Array(n), new Float64Array(n)];
  }

  /** Puts q back within the limits and stops the joints moving outward at them (in place). */
  apply(q: Float64Array, qd: Float64Array): void {
    const { base, shift } = this;
    // a floating base's momentum and centre of mass before q is moved (when a joint is past a stop)
    const past = this.limits.some(
      (lim, k) => lim && (q[base + shift + k]! < lim[0] || q[base + shift + k]! > lim[1]),
    );
    const before = base > 0 && past ? this.centroidal(q, qd) : undefined;
    // the joints at a stop and moving outward: velocity index and the side (+1 lower, −1 upper)
    let active: { i: number; side: 1 | -1 }[] = [];
    this.limits.forEach((lim, k) => {
      if (!lim) return;
      const iq = base + shift + k;
      const i = base + k;
      if (q[iq]! <= lim[0]) {
        q[iq] = lim[0];
        if (qd[i]! < 0) active.push({ i, side: 1 });
      } else if (q[iq]! >= lim[1]) {
        q[iq] = lim[1];
        if (qd[i]! > 0) active.push({ i, side: -1 });
      }
    });
    if (active.length === 0 && !before) return;
    const n = this.model.n;
    const [Cqd, G, e] = this.scratch as [Float64Array, Float64Array, Float64Array];
    this.model.evaluate(q, qd, this.D, Cqd, G);
    if (before) {
      // the centre of mass back where it was, and q̇ += M⁻¹ S_bᵀ μ: L and K_G as they were
      const c = this.com();
      const R = quaternionMatrix(numberField, q[3]!, q[4]!, q[5]!, q[6]!);
      const dc = [0, 1, 2].map((k) => before.c[k]! - c[k]!);
      for (let r = 0; r < 3; r++)
        q[r] = q[r]! + R[r]![0] * dc[0]! + R[r]![1] * dc[1]! + R[r]![2] * dc[2]!;
      const L = before.L;
      const target = [...L, ...[0, 1, 2].map((k) => before.KG[k]! + cross(c, L)[k]!)];
      const now = this.rows(qd);
      e.fill(0);
      for (let r = 0; r < base; r++) e[r] = target[r]! - now[r]!;
      const dv = new Float64Array(n);
      choleskySolve(this.D, n, this.L, e, dv);
      for (let j = 0; j < n; j++) qd[j] = qd[j]! + dv[j]!;
      active = active.filter((a) => a.side * qd[a.i]! < 0);
      if (active.length === 0) return;
    }
    // the columns of M⁻¹ at the active joints
    const columns = new Map<number, Float64Array>();
    const column = (i: number) => {
      let x = columns.get(i);
      if (!x) {
        e.fill(0);
        e[i] = 1;
        x = new Float64Array(n);
        choleskySolve(this.D, n, this.L, e, x);
        columns.set(i, x);
      }
      return x;
    };
    for (;;) {
      const m = active.length;
      if (m === 0) return;
      // (J M⁻¹ Jᵀ) λ = −J q̇, a small symmetric positive definite system
      const S = new Float64Array(m * m);
      const rhs = new Float64Array(m);
      active.forEach((a, r) => {
        const x = column(a.i);
        active.forEach((b, c) => (S[r * m + c] = x[b.i]!));
        rhs[r] = -qd[a.i]!;
      });
      const lambda = new Float64Array(m);
      choleskySolve(S, m, new Float64Array(m * m), rhs, lambda);
      // an impulse that would pull a joint onto its stop: that joint leaves it freely
      const pulling = active.filter((a, r) => a.side * lambda[r]! < 0);
      if (pulling.length > 0) {
        active = active.filter((a) => !pulling.includes(a));
        continue;
      }
      active.forEach((a, r) => {
        const x = column(a.i);
        for (let j = 0; j < n; j++) qd[j] = qd[j]! + lambda[r]! * x[j]!;
      });
      // exactly still at the stops (the solve's round-off would leave 1e-17 outward)
      for (const a of active) qd[a.i] = 0;
      return;
    }
  }

  /**
   * A floating base's linear momentum L, its momentum about the centre of mass K_G and the
   * centre of mass c, base axes (M evaluated here).
   */
  private centroidal(q: Float64Array, qd: Float64Array) {
    const [Cqd, G] = this.scratch as [Float64Array, Float64Array];
    this.model.evaluate(q, qd, this.D, Cqd, G);
    const p = this.rows(qd);
    const c = this.com();
    const L: Vec3<number> = [p[0]!, p[1]!, p[2]!];
    const cL = cross(c, L);
    return { L, KG: [0, 1, 2].map((k) => p[3 + k]! - cL[k]!), c };
  }

  /** c = h/m from the base block M_bb = [m E, −[h]×; [h]×, I_O] of the D last evaluated. */
  private com(): Vec3<number> {
    const n = this.model.n;
    const D = (r: number, s: number) => this.D[r * n + s]!;
    const m = D(0, 0);
    return [D(5, 1) / m, D(3, 2) / m, D(4, 0) / m];
  }

  /** The base's rows of D q̇ with the D last evaluated. */
  private rows(qd: Float64Array): Float64Array {
    const n = this.model.n;
    const out = new Float64Array(this.base);
    for (let r = 0; r < this.base; r++) {
      let s = 0;
      for (let j = 0; j < n; j++) s += this.D[r * n + j]! * qd[j]!;
      out[r] = s;
    }
    return out;
  }
}
