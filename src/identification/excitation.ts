/**
 * A synthetic measured log for trying identification: an exciting trajectory, the
 * finite Fourier series of Swevers, Ganseman et al. (1997),
 *
 *   q_i(t) = q0_i + Σ_{l=1..L} (a_il/(ω_f l)) sin(ω_f l t) − (b_il/(ω_f l)) cos(ω_f l t),
 *
 * with q̇ and q̈ its exact derivatives (L = 5 harmonics, ω_f = 2π·0.1 rad/s, random a, b
 * from the seed so that |q̇_i| stays within about 1 rad/s), and τ from the numeric
 * Newton-Euler of the robot's own numbers (friction included; as one straight-line function,
 * codegen/numeric-kernels.ts), plus Gaussian noise of
 * standard deviation `noise` (N·m or N) on each τ_i.
 */
import { inverseDynamicsKernel } from '../codegen/numeric-kernels';
import { frictionTorque } from '../numeric/newton-euler';
import type { NumericRobot } from '../numeric/numeric-robot';
import { mulberry32 } from '../numeric/seeded-random';

export interface ExcitationOptions {
  readonly samples: number;
  /** sampling period, s */
  readonly dt: number;
  readonly noise: number;
  readonly seed: number;
}

export interface LogRow {
  t: number;
  q: number[];
  qd: number[];
  qdd: number[];
  tau: number[];
}

const HARMONICS = 5;
const OMEGA = 2 * Math.PI * 0.1;

export function excitationLog(robot: NumericRobot, o: ExcitationOptions): LogRow[] {
  const n = robot.links.length;
  const r = mulberry32(o.seed);
  const u = () => 2 * r() - 1;
  const amp = 1 / HARMONICS; // Σ |a| ≤ 1: |q̇| ≤ about 1
  const a = Array.from({ length: n }, () => Array.from({ length: HARMONICS }, () => amp * u()));
  const b = Array.from({ length: n }, () => Array.from({ length: HARMONICS }, () => amp * u()));
  const q0 = Array.from({ length: n }, () => 0.5 * u());
  const gauss = () => Math.sqrt(-2 * Math.log(1 - r())) * Math.cos(2 * Math.PI * r());
  const rows: LogRow[] = [];
  const rnea = inverseDynamicsKernel(robot);
  const tauRnea = new Float64Array(n);
  for (let k = 0; k < o.samples; k++) {
    const t = k * o.dt;
    const q: number[] = [];
    const qd: number[] = [];
    const qdd: number[] = [];
    for (let i = 0; i < n; i++) {
      let x = q0[i]!;
      let v = 0;
      let acc = 0;
      for (let l = 1; l <= HARMONICS; l++) {
        const w = OMEGA * l;
        const [s, c] = [Math.sin(w * t), Math.cos(w * t)];
        const [ai, bi] = [a[i]![l - 1]!, b[i]![l - 1]!];
        x += (ai / w) * s - (bi / w) * c;
        v += ai * c + bi * s;
        acc += -ai * w * s + bi * w * c;
      }
      q.push(x);
      qd.push(v);
      qdd.push(acc);
    }
    // τ = RNEA + friction, as newtonEulerDynamics gives it (without M, G and C q̇)
    const friction = frictionTorque(robot, qd);
    rnea(q, qd, qdd, tauRnea);
    const tau = Array.from(tauRnea, (x, i) => x + friction[i]! + o.noise * gauss());
    rows.push({ t, q, qd, qdd, tau });
  }
  return rows;
}
