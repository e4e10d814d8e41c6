/**
 * A synthetic measured log for trying identification: an exciting trajectory, the
 * finite Fourier series of Swevers, Ganseman et al. (1997) (fourier-trajectory.ts) — by
 * default `fixedTrajectory`, L = 5 harmonics, ω_f = 2π·0.1 rad/s, random a, b from the seed
 * so that |q̇_i| stays within about 1 rad/s; or a designed one (excitation-design.ts) — with
 * q̇ and q̈ its exact derivatives, and τ from the numeric Newton-Euler of the robot's own
 * numbers (friction included; as one straight-line function, codegen/numeric-kernels.ts),
 * plus Gaussian noise of standard deviation `noise` (N·m or N) on each τ_i.
 */
import { inverseDynamicsKernel } from '../codegen/numeric-kernels';
import { frictionTorque } from '../numeric/newton-euler';
import type { NumericRobot } from '../numeric/numeric-robot';
import { mulberry32 } from '../numeric/seeded-random';
import { trajectoryAt, type FourierTrajectory } from './fourier-trajectory';

export interface ExcitationOptions {
  readonly samples: number;
  /** sampling period, s */
  readonly dt: number;
  readonly noise: number;
  readonly seed: number;
  /** the trajectory; default fixedTrajectory(n, seed) */
  readonly trajectory?: FourierTrajectory;
}

export interface LogRow {
  t: number;
  q: number[];
  qd: number[];
  qdd: number[];
  tau: number[];
}

const HARMONICS = 5;
const PERIOD = 10;

/** The fixed 5-harmonic series of a seed (what `dynagen excite` runs without --optimize). */
export function fixedTrajectory(n: number, seed: number): FourierTrajectory {
  const r = mulberry32(seed);
  const u = () => 2 * r() - 1;
  const amp = 1 / HARMONICS; // Σ |a| ≤ 1: |q̇| ≤ about 1
  const a = Array.from({ length: n }, () => Array.from({ length: HARMONICS }, () => amp * u()));
  const b = Array.from({ length: n }, () => Array.from({ length: HARMONICS }, () => amp * u()));
  const q0 = Array.from({ length: n }, () => 0.5 * u());
  return { period: PERIOD, q0, a, b };
}

export function excitationLog(robot: NumericRobot, o: ExcitationOptions): LogRow[] {
  const n = robot.links.length;
  const trajectory = o.trajectory ?? fixedTrajectory(n, o.seed);
  // the noise's draws come after the trajectory's, as they always have
  const r = mulberry32(o.seed);
  if (!o.trajectory) for (let k = 0; k < n * (2 * HARMONICS + 1); k++) r();
  const gauss = () => Math.sqrt(-2 * Math.log(1 - r())) * Math.cos(2 * Math.PI * r());
  const rows: LogRow[] = [];
  const rnea = inverseDynamicsKernel(robot);
  const tauRnea = new Float64Array(n);
  for (let k = 0; k < o.samples; k++) {
    const t = k * o.dt;
    const { q, qd, qdd } = trajectoryAt(trajectory, t);
    // τ = RNEA + friction, as newtonEulerDynamics gives it (without M, G and C q̇)
    const friction = frictionTorque(robot, qd);
    rnea(q, qd, qdd, tauRnea);
    const tau = Array.from(tauRnea, (x, i) => x + friction[i]! + o.noise * gauss());
    rows.push({ t, q, qd, qdd, tau });
  }
  return rows;
}
