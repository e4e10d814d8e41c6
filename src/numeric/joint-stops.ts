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
 */
import { choleskySolve } from './compiled-dynamics';
import type { ForwardModel } from './forward-model';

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
    if (active.length === 0) return;
    const n = this.model.n;
    const [Cqd, G, e] = this.scratch as [Float64Array, Float64Array, Float64Array];
    this.model.evaluate(q, qd, this.D, Cqd, G);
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
}
