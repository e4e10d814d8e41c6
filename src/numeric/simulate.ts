/**
 * Forward-dynamics simulation with a fixed step: q̈ = D(q)⁻¹ (τ − C(q, q̇) q̇ − G(q)) from a
 * ForwardModel (the compiled closed-form equations in the page and the CLI).
 *
 * Integrators: classic RK4 on the state (q, q̇), and semi-implicit (symplectic) Euler,
 * q̇ₙ₊₁ = q̇ₙ + h q̈(qₙ, q̇ₙ), qₙ₊₁ = qₙ + h q̇ₙ₊₁ (Hairer, Lubich & Wanner, Geometric
 * Numerical Integration, I.1.2): first order, but its energy error stays bounded.
 *
 * Torque modes: `zero` (free motion), `gravity` (τ = G(q): the arm floats), `pd`
 * (τ = Kp (q* − q) − Kd q̇ + G(q)). Friction (the robot's own, plus any viscous friction the
 * user adds) subtracts Fv_i q̇_i + Fc_i tanh(q̇_i / v_s): Coulomb friction's sgn q̇ smoothed
 * over v_s (COULOMB_SPEED, 0.01 rad/s or m/s), so that a fixed-step integrator can cross
 * q̇ = 0 (the step Fc would chatter there); a joint held still by gravity alone creeps
 * at |q̇| ≲ v_s·|τ|/Fc instead of sticking.
 */
import type { ForwardModel } from './forward-model';

export type TorqueMode = 'zero' | 'gravity' | 'pd';
export type Integrator = 'rk4' | 'symplectic';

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
}

/** v_s of the smoothed Coulomb friction Fc tanh(q̇ / v_s) (rad/s or m/s). */
export const COULOMB_SPEED = 0.01;

export class SimulationError extends Error {
  override readonly name = 'SimulationError';
}

export class Simulator {
  readonly n: number;
  /** Steps taken; t = steps · dt (no accumulated round-off). */
  steps = 0;
  readonly q: Float64Array;
  readonly qd: Float64Array;
  private readonly tau: Float64Array;
  private readonly G: Float64Array;
  private readonly k: Float64Array[];
  private readonly tmpQ: Float64Array;
  private readonly tmpQd: Float64Array;
  private readonly newQ: Float64Array;
  private readonly newQd: Float64Array;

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
    this.n = n;
    if (q0.length !== n || qd0.length !== n)
      throw new SimulationError(`initial state needs ${n} values`);
    if (!(options.dt > 0) || !Number.isFinite(options.dt))
      throw new SimulationError('the time step must be positive');
    this.q = Float64Array.from(q0);
    this.qd = Float64Array.from(qd0);
    this.tau = new Float64Array(n);
    this.G = new Float64Array(n);
    this.k = Array.from({ length: 8 }, () => new Float64Array(n));
    this.tmpQ = new Float64Array(n);
    this.tmpQd = new Float64Array(n);
    this.newQ = new Float64Array(n);
    this.newQd = new Float64Array(n);
  }

  /** The torque applied at (q, q̇). */
  torque(q: ArrayLike<number>, qd: ArrayLike<number>, out: Float64Array): void {
    const o = this.options;
    const n = this.n;
    if (o.torque === 'zero') out.fill(0);
    else {
      this.model.gravity(q, this.G);
      for (let i = 0; i < n; i++) out[i] = this.G[i]!;
      if (o.torque === 'pd') {
        for (let i = 0; i < n; i++) {
          out[i] =
            out[i]! + (o.kp?.[i] ?? 0) * ((o.target?.[i] ?? 0) - q[i]!) - (o.kd?.[i] ?? 0) * qd[i]!;
        }
      }
    }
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
    const { q, qd, tmpQ, tmpQd, newQ, newQd } = this;
    if (this.options.integrator === 'symplectic') {
      const a = this.k[0]!;
      this.accel(q, qd, a);
      for (let i = 0; i < n; i++) {
        newQd[i] = qd[i]! + h * a[i]!;
        newQ[i] = q[i]! + h * newQd[i]!;
      }
    } else {
      const [a1, a2, a3, a4, v2, v3, v4] = this.k as [
        Float64Array,
        Float64Array,
        Float64Array,
        Float64Array,
        Float64Array,
        Float64Array,
        Float64Array,
      ];
      this.accel(q, qd, a1);
      for (let i = 0; i < n; i++) {
        tmpQ[i] = q[i]! + 0.5 * h * qd[i]!;
        v2[i] = qd[i]! + 0.5 * h * a1[i]!;
      }
      this.accel(tmpQ, v2, a2);
      for (let i = 0; i < n; i++) {
        tmpQ[i] = q[i]! + 0.5 * h * v2[i]!;
        v3[i] = qd[i]! + 0.5 * h * a2[i]!;
      }
      this.accel(tmpQ, v3, a3);
      for (let i = 0; i < n; i++) {
        tmpQ[i] = q[i]! + h * v3[i]!;
        v4[i] = qd[i]! + h * a3[i]!;
      }
      tmpQd.set(v4);
      this.accel(tmpQ, tmpQd, a4);
      for (let i = 0; i < n; i++) {
        newQ[i] = q[i]! + (h / 6) * (qd[i]! + 2 * v2[i]! + 2 * v3[i]! + v4[i]!);
        newQd[i] = qd[i]! + (h / 6) * (a1[i]! + 2 * a2[i]! + 2 * a3[i]! + a4[i]!);
      }
    }
    const max = this.options.maxSpeed ?? 1e3;
    for (let i = 0; i < n; i++) {
      if (!Number.isFinite(newQ[i]!) || !Number.isFinite(newQd[i]!) || Math.abs(newQd[i]!) > max) {
        throw new SimulationError(
          `the simulation blew up at t = ${this.t.toFixed(4)} s: joint ${i + 1} speed ${Number.isFinite(newQd[i]!) ? Math.abs(newQd[i]!).toExponential(2) : newQd[i]} (check the inertial numbers, or use a smaller time step)`,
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
