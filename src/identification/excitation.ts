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
import type { Coupling } from '../model/coupling';
import { coupledForces, treeCoordinates } from '../algorithms/coupled-dynamics';
import { numberField } from '../spatial/field';

export interface ExcitationOptions {
  readonly samples: number;
  /** sampling period, s */
  readonly dt: number;
  readonly noise: number;
  readonly seed: number;
  /** the trajectory; default fixedTrajectory(n, seed) */
  readonly trajectory?: FourierTrajectory;
  /**
   * Coupled joints (issue 33): the trajectory and τ in the independent coordinates y,
   * τ_y = Gᵀ τ(G y + q0, G ẏ, G ÿ)
   */
  readonly coupling?: Coupling;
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
  const c = o.coupling;
  const n = c?.m ?? robot.links.length;
  const trajectory = o.trajectory ?? fixedTrajectory(n, o.seed);
  // the noise's draws come after the trajectory's, as they always have
  const r = mulberry32(o.seed);
  if (!o.trajectory) for (let k = 0; k < n * (2 * HARMONICS + 1); k++) r();
  const gauss = () => Math.sqrt(-2 * Math.log(1 - r())) * Math.cos(2 * Math.PI * r());
  const rows: LogRow[] = [];
  const rnea = inverseDynamicsKernel(robot);
  const tauRnea = new Float64Array(robot.links.length);
  const F = numberField;
  for (let k = 0; k < o.samples; k++) {
    const t = k * o.dt;
    const { q, qd, qdd } = trajectoryAt(trajectory, t);
    // τ = RNEA + friction, as newtonEulerDynamics gives it (without M, G and C q̇); a
    // coupled robot's at q(y), projected
    const tree = c
      ? {
          q: treeCoordinates(F, c, q, true),
          qd: treeCoordinates(F, c, qd, false),
          qdd: treeCoordinates(F, c, qdd, false),
        }
      : { q, qd, qdd };
    const friction = frictionTorque(robot, tree.qd);
    rnea(tree.q, tree.qd, tree.qdd, tauRnea);
    const full = Array.from(tauRnea, (x, i) => x + friction[i]!);
    const tau = (c ? coupledForces(F, c, full) : full).map((x) => x + o.noise * gauss());
    rows.push({ t, q, qd, qdd, tau });
  }
  return rows;
}
