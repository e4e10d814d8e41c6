/**
 * Forward-dynamics simulation with a fixed step: q̈ = D(q)⁻¹ (τ − C(q, q̇) q̇ − G(q)) from a
 * ForwardModel (the compiled closed-form equations in the page and the CLI).
 *
 * Integrators: classic RK4 on the state (q, q̇), and semi-implicit (symplectic) Euler,
 * q̇ₙ₊₁ = q̇ₙ + h q̈(qₙ, q̇ₙ), qₙ₊₁ = qₙ + h q̇ₙ₊₁ (Hairer, Lubich & Wanner, Geometric
 * Numerical Integration, I.1.2): first order, but its energy error stays bounded.
 *
 * With joint friction (a URDF's <dynamics damping friction>: 2–10 N·m·s/rad and a Coulomb
 * slope Fc/v_s of 100 N·m·s/rad on a wrist link of 10⁻⁴ kg·m² make h·B/D ≈ 10³ at
 * h = 1 ms) both explicit methods blow up, so `implicit` treats the friction implicitly:
 * semi-implicit Euler whose velocity update is backward Euler in the friction f(q̇),
 *     D(qₙ) (q̇ₙ₊₁ − q̇ₙ) + h f(q̇ₙ₊₁) = h (τ(qₙ, q̇ₙ) − C(qₙ, q̇ₙ) q̇ₙ − G(qₙ)),
 *     qₙ₊₁ = qₙ + h q̇ₙ₊₁,
 * solved by Newton's method with the Jacobian D + h diag(f'(q̇)) (f is diagonal and
 * increasing, so this is the minimum of a strictly convex function: a backtracking line
 * search on it makes Newton converge from any start). It is first order, L-stable in the
 * friction (the friction can only take energy out, at any step), and without friction it
 * is symplectic Euler. `auto` (the default) is `implicit` when the robot or the options
 * have friction and RK4 otherwise.
 *
 * Joint limits (`limits`) are stops: a joint past one is put back on it and stopped by an
 * inelastic impulse through M (joint-stops.ts).
 *
 * Torque modes: `zero` (free motion), `gravity` (τ = G(q): the arm floats), `pd`
 * (τ = Kp (q* − q) − Kd q̇ + G(q)); wrenches from outside add τ_ext = Σ J_Fᵀ w_F (`external`). Friction (the robot's own, plus any viscous friction the
 * user adds) subtracts Fv_i q̇_i + Fc_i tanh(q̇_i / v_s): Coulomb friction's sgn q̇ smoothed
 * over v_s (COULOMB_SPEED, 0.01 rad/s or m/s), so that a fixed-step integrator can cross
 * q̇ = 0 (the step Fc would chatter there); a joint held still by gravity alone creeps
 * at |q̇| ≲ v_s·|τ|/Fc instead of sticking.
 */
import { choleskySolve } from './compiled-dynamics';
import { identityChart, type ConfigurationChart } from './configuration';
import type { ForwardModel } from './forward-model';
import { JointStops, type JointLimits } from './joint-stops';

export type TorqueMode = 'zero' | 'gravity' | 'pd';
export type Integrator = 'rk4' | 'symplectic' | 'implicit';

/** `auto`'s choice: the implicit friction step when there is any friction, else RK4. */
export function chooseIntegrator(
  asked: Integrator | 'auto',
  friction: readonly number[] = [],
  coulomb: readonly number[] = [],
): Integrator {
  if (asked !== 'auto') return asked;
  return [...friction, ...coulomb].some((x) => x !== 0) ? 'implicit' : 'rk4';
}

export interface SimulationOptions {
  readonly dt: number;
  readonly torque: TorqueMode;
  readonly integrator: Integrator;
  /** Viscous friction per joint (N·m·s/rad or N·s/m); default 0. */
  readonly friction?: readonly number[];
  /** Coulomb friction per joint (N·m or N), smoothed over COULOMB_SPEED; default 0. */
  readonly coulomb?: readonly number[];
  /** PD gains and target for `pd`. */
  readonly kp?: readonly number[];
  readonly kd?: readonly number[];
  readonly target?: readonly number[];
  /** Speeds above this (rad/s or m/s) stop the simulation as a blow-up; default 1e3. */
  readonly maxSpeed?: number;
  /**
   * Forces from outside: writes τ_ext = Σ J_Fᵀ w_F at q into `out` (numeric/wrenches.ts, or
   * the generated tau_ext), added to the applied torque.
   */
  readonly external?: (q: ArrayLike<number>, out: Float64Array) => void;
  /**
   * Each joint's [lower, upper] stops (joint-stops.ts): a joint is put back on its limit and
   * stopped there by an inelastic impulse; undefined entries (and no array) move freely.
   */
  readonly limits?: JointLimits;
}

/** v_s of the smoothed Coulomb friction Fc tanh(q̇ / v_s) (rad/s or m/s). */
export const COULOMB_SPEED = 0.01;

export class SimulationError extends Error {
  override readonly name = 'SimulationError';
}

export class Simulator {
  /** velocity coordinates */
  readonly n: number;
  /** position coordinates (n, or more on a chart: a floating base's quaternion) */
  readonly nq: number;
  /** Steps taken; t = steps · dt (no accumulated round-off). */
  steps = 0;
  readonly q: Float64Array;
  readonly qd: Float64Array;
  private readonly tau: Float64Array;
  private readonly G: Float64Array;
  private readonly ext: Float64Array;
  private readonly k: Float64Array[];
  private readonly tmpQ: Float64Array;
  /** the configuration's chart: the model's, or the identity (q moves by q̇) */
  private readonly chart: ConfigurationChart;
  private readonly newQ: Float64Array;
  private readonly newQd: Float64Array;
  private implicit?: ImplicitFriction;
  /** the joints' stops, made for the options' limits (the page may change the options) */
  private stops?: { limits: JointLimits; stops: JointStops };

  get t(): number {
    return this.steps * this.options.dt;
  }

  constructor(
    private readonly model: ForwardModel,
    q0: ArrayLike<number>,
    qd0: ArrayLike<number>,
    public options: SimulationOptions,
  ) {
    const n = model.n;
    this.chart = model.chart ?? identityChart(n);
    const nq = this.chart.nq;
    this.n = n;
    this.nq = nq;
    if (q0.length !== nq || qd0.length !== n)
      throw new SimulationError(
        nq === n
          ? `initial state needs ${n} values`
          : `initial state needs q of ${nq} values and q̇ of ${n}`,
      );
    if (!(options.dt > 0) || !Number.isFinite(options.dt))
      throw new SimulationError('the time step must be positive');
    this.q = Float64Array.from(q0);
    this.qd = Float64Array.from(qd0);
    this.tau = new Float64Array(n);
    this.G = new Float64Array(n);
    this.ext = new Float64Array(n);
    this.k = Array.from({ length: 12 }, () => new Float64Array(n));
    this.tmpQ = new Float64Array(nq);
    this.newQ = new Float64Array(nq);
    this.newQd = new Float64Array(n);
  }

  /** The torque applied at (q, q̇), friction included unless `withFriction` is false. */
  torque(
    q: ArrayLike<number>,
    qd: ArrayLike<number>,
    out: Float64Array,
    withFriction = true,
  ): void {
    const o = this.options;
    const n = this.n;
    if (o.torque === 'zero') out.fill(0);
    else {
      this.model.gravity(q, this.G);
      for (let i = 0; i < n; i++) out[i] = this.G[i]!;
      // a joint's q is at its velocity index less the unactuated base's (7 − 6 = 1 on a chart)
      const shift = this.nq - n;
      if (o.torque === 'pd') {
        for (let i = 0; i < n; i++) {
          out[i] =
            out[i]! +
            (o.kp?.[i] ?? 0) * ((o.target?.[i] ?? 0) - q[i + shift]!) -
            (o.kd?.[i] ?? 0) * qd[i]!;
        }
      }
      // nothing drives a floating base: its wrench stays 0 (the robot falls)
      for (let i = 0; i < (this.model.unactuated ?? 0); i++) out[i] = 0;
    }
    if (o.external) {
      o.external(q, this.ext);
      for (let i = 0; i < n; i++) out[i] = out[i]! + this.ext[i]!;
    }
    if (!withFriction) return;
    if (o.friction) for (let i = 0; i < n; i++) out[i] = out[i]! - (o.friction[i] ?? 0) * qd[i]!;
    if (o.coulomb)
      for (let i = 0; i < n; i++)
        out[i] = out[i]! - (o.coulomb[i] ?? 0) * Math.tanh(qd[i]! / COULOMB_SPEED);
  }

  private accel(q: ArrayLike<number>, qd: ArrayLike<number>, qdd: Float64Array): void {
    this.torque(q, qd, this.tau);
    this.model.forward(q, qd, this.tau, qdd);
  }

  /** One step of `options.dt`. Throws SimulationError (and keeps the last good state) on trouble. */
  step(): void {
    const n = this.n;
    const h = this.options.dt;
    const { q, qd, newQ, newQd } = this;
    if (this.options.integrator === 'implicit') {
      this.implicit ??= new ImplicitFriction(n);
      this.torque(q, qd, this.tau, false);
      this.implicit.velocity(this.model, q, qd, this.tau, h, this.options, newQd);
      this.chartStep(q, newQd, h, newQ);
    } else if (this.options.integrator === 'symplectic') {
      const a = this.k[0]!;
      this.accel(q, qd, a);
      for (let i = 0; i < n; i++) newQd[i] = qd[i]! + h * a[i]!;
      this.chartStep(q, newQd, h, newQ);
    } else this.rk4(h);
    const limits = this.options.limits;
    if (limits && limits.some((l) => l !== undefined)) {
      if (this.stops?.limits !== limits) {
        const base = this.model.unactuated ?? 0;
        const stops = new JointStops(this.model, limits, base, this.nq - n);
        this.stops = { limits, stops };
      }
      this.stops.stops.apply(newQ, newQd);
    }
    const max = this.options.maxSpeed ?? 1e3;
    for (let i = 0; i < this.nq; i++)
      if (!Number.isFinite(newQ[i]!))
        throw new SimulationError(
          `the simulation blew up at t = ${this.t.toFixed(4)} s: q[${i}] is ${newQ[i]} (check the inertial numbers, or use a smaller time step)`,
        );
    for (let i = 0; i < n; i++) {
      if (!Number.isFinite(newQd[i]!) || Math.abs(newQd[i]!) > max) {
        throw new SimulationError(
          `the simulation blew up at t = ${this.t.toFixed(4)} s: ${this.coordinateName(i)} speed ${Number.isFinite(newQd[i]!) ? Math.abs(newQd[i]!).toExponential(2) : newQd[i]} (check the inertial numbers, or use a smaller time step)`,
        );
      }
    }
    q.set(newQ);
    qd.set(newQd);
    this.steps++;
  }

  energy(): number {
    const e = this.model.energy(this.q, this.qd);
    return e.kinetic + e.potential;
  }

  /** Velocity coordinate i as a user reads it: joint k, or one of a floating base's six. */
  private coordinateName(i: number): string {
    const base = this.model.unactuated ?? 0;
    return i < base
      ? `the base's ${['vx', 'vy', 'vz', 'ωx', 'ωy', 'ωz'][i] ?? `coordinate ${i + 1}`}`
      : `joint ${i - base + 1}`;
  }

  /** q ⊕ h v on the chart, a first-order step (the symplectic and implicit methods' q update). */
  private chartStep(q: Float64Array, v: Float64Array, h: number, out: Float64Array): void {
    const chart = this.chart;
    const [zero, y] = [this.k[8]!, this.k[9]!];
    zero.fill(0);
    chart.rate(q, zero, v, y);
    for (let i = 0; i < this.n; i++) y[i] = h * y[i]!;
    chart.point(q, y, out);
  }

  /**
   * Classic RK4 in the chart's local coordinates about q (RKMK, numeric/configuration.ts):
   * y = 0 at q, ẏ = rate(q ⊕ y, y, v), the result q ⊕ y(h), fourth order on the group. With
   * the identity chart (one-degree-of-freedom joints) it is RK4 on (q, q̇), number for number.
   */
  private rk4(h: number): void {
    const n = this.n;
    const chart = this.chart;
    const { q, qd, tmpQ, newQ, newQd } = this;
    const [a1, a2, a3, a4, v2, v3, v4, y, r1, r2, r3, r4] = this.k as Float64Array[] as [
      Float64Array,
      Float64Array,
      Float64Array,
      Float64Array,
      Float64Array,
      Float64Array,
      Float64Array,
      Float64Array,
      Float64Array,
      Float64Array,
      Float64Array,
      Float64Array,
    ];
    y.fill(0);
    this.accel(q, qd, a1);
    chart.rate(q, y, qd, r1);
    for (let i = 0; i < n; i++) {
      y[i] = 0.5 * h * r1[i]!;
      v2[i] = qd[i]! + 0.5 * h * a1[i]!;
    }
    chart.point(q, y, tmpQ);
    this.accel(tmpQ, v2, a2);
    chart.rate(tmpQ, y, v2, r2);
    for (let i = 0; i < n; i++) {
      y[i] = 0.5 * h * r2[i]!;
      v3[i] = qd[i]! + 0.5 * h * a2[i]!;
    }
    chart.point(q, y, tmpQ);
    this.accel(tmpQ, v3, a3);
    chart.rate(tmpQ, y, v3, r3);
    for (let i = 0; i < n; i++) {
      y[i] = h * r3[i]!;
      v4[i] = qd[i]! + h * a3[i]!;
    }
    chart.point(q, y, tmpQ);
    this.accel(tmpQ, v4, a4);
    chart.rate(tmpQ, y, v4, r4);
    for (let i = 0; i < n; i++) {
      y[i] = (h / 6) * (r1[i]! + 2 * r2[i]! + 2 * r3[i]! + r4[i]!);
      newQd[i] = qd[i]! + (h / 6) * (a1[i]! + 2 * a2[i]! + 2 * a3[i]! + a4[i]!);
    }
    chart.point(q, y, newQ);
  }
}

/** log cosh x without overflow: |x| + log(1 + e^(−2|x|)) − log 2. */
function logCosh(x: number): number {
  const a = Math.abs(x);
  return a + Math.log1p(Math.exp(-2 * a)) - Math.LN2;
}

/** The implicit friction step's velocity solve (see the header), with its work arrays. */
class ImplicitFriction {
  private readonly D: Float64Array;
  private readonly J: Float64Array;
  private readonly L: Float64Array;
  private readonly Cqd: Float64Array;
  private readonly G: Float64Array;
  private readonly r: Float64Array;
  private readonly g: Float64Array;
  private readonly delta: Float64Array;
  private readonly trial: Float64Array;
  private readonly Dv: Float64Array;

  constructor(private readonly n: number) {
    const square = () => new Float64Array(n * n);
    const vector = () => new Float64Array(n);
    this.D = square();
    this.J = square();
    this.L = square();
    this.Cqd = vector();
    this.G = vector();
    this.r = vector();
    this.g = vector();
    this.delta = vector();
    this.trial = vector();
    this.Dv = vector();
  }

  /**
   * q̇ₙ₊₁ solving D (v − q̇ₙ) + h f(v) = h r, r = τ − C q̇ₙ − G: the minimum of
   * Φ(v) = ½ (v − q̇ₙ)ᵀ D (v − q̇ₙ) + h Σ F_i(v_i) − h rᵀ v, F_i' = f_i.
   */
  velocity(
    model: ForwardModel,
    q: ArrayLike<number>,
    qd: ArrayLike<number>,
    tau: ArrayLike<number>,
    h: number,
    o: SimulationOptions,
    v: Float64Array,
  ): void {
    const { n, D, J, L, Cqd, G, r, g, delta, trial, Dv } = this;
    model.evaluate(q, qd, D, Cqd, G);
    for (let i = 0; i < n; i++) r[i] = tau[i]! - Cqd[i]! - G[i]!;
    const fv = (i: number) => o.friction?.[i] ?? 0;
    const fc = (i: number) => o.coulomb?.[i] ?? 0;
    const phi = (x: Float64Array): number => {
      let s = 0;
      for (let i = 0; i < n; i++) {
        let Dd = 0;
        for (let k = 0; k < n; k++) Dd += D[i * n + k]! * (x[k]! - qd[k]!);
        s += 0.5 * (x[i]! - qd[i]!) * Dd;
        s +=
          h * (0.5 * fv(i) * x[i]! ** 2 + fc(i) * COULOMB_SPEED * logCosh(x[i]! / COULOMB_SPEED));
        s -= h * r[i]! * x[i]!;
      }
      return s;
    };
    for (let i = 0; i < n; i++) v[i] = qd[i]!;
    for (let iter = 0; iter < 50; iter++) {
      // g = ∇Φ(v) = D (v − q̇ₙ) + h (f(v) − r), J = D + h diag(f'(v))
      let gMax = 0;
      let scale = 0;
      for (let i = 0; i < n; i++) {
        let s = 0;
        for (let k = 0; k < n; k++) {
          s += D[i * n + k]! * (v[k]! - qd[k]!);
          J[i * n + k] = D[i * n + k]!;
        }
        const th = Math.tanh(v[i]! / COULOMB_SPEED);
        Dv[i] = s;
        g[i] = s + h * (fv(i) * v[i]! + fc(i) * th - r[i]!);
        J[i * n + i] = J[i * n + i]! + h * (fv(i) + (fc(i) / COULOMB_SPEED) * (1 - th * th));
        gMax = Math.max(gMax, Math.abs(g[i]!));
        scale = Math.max(scale, Math.abs(Dv[i]!), h * Math.abs(r[i]!), h * Math.abs(fc(i)));
      }
      if (gMax <= 1e-13 * scale) return;
      choleskySolve(J, n, L, g, delta);
      // backtracking on Φ along −δ (Armijo; gᵀδ > 0 as J is positive definite)
      let slope = 0;
      for (let i = 0; i < n; i++) slope += g[i]! * delta[i]!;
      const phi0 = phi(v);
      let alpha = 1;
      for (let k = 0; k < 40; k++) {
        for (let i = 0; i < n; i++) trial[i] = v[i]! - alpha * delta[i]!;
        if (phi(trial) <= phi0 - 1e-4 * alpha * slope) break;
        alpha /= 2;
      }
      let step = 0;
      let size = 0;
      for (let i = 0; i < n; i++) {
        step = Math.max(step, Math.abs(trial[i]! - v[i]!));
        size = Math.max(size, Math.abs(trial[i]!));
        v[i] = trial[i]!;
      }
      if (step <= 1e-14 * (1 + size)) return;
    }
  }
}

export interface Trajectory {
  t: number[];
  q: number[][];
  qd: number[][];
  energy: number[];
}

/** Runs for `duration` seconds, recording every `every`-th step and always the last. */
export function simulate(
  model: ForwardModel,
  q0: ArrayLike<number>,
  qd0: ArrayLike<number>,
  options: SimulationOptions,
  duration: number,
  every = 1,
): Trajectory {
  const sim = new Simulator(model, q0, qd0, options);
  const steps = Math.round(duration / options.dt);
  const out: Trajectory = { t: [], q: [], qd: [], energy: [] };
  const record = () => {
    out.t.push(sim.t);
    out.q.push(Array.from(sim.q));
    out.qd.push(Array.from(sim.qd));
    out.energy.push(sim.energy());
  };
  record();
  for (let s = 1; s <= steps; s++) {
    sim.step();
    if (s % every === 0 || s === steps) record();
  }
  return out;
}
