/**
 * The base parameters fitted to a measured log by weighted least squares, as Gautier's
 * method does (Gautier & Khalil 1990; Gautier 1997): stack W β = y over the samples, solve
 * by ordinary least squares, weight each joint's equations by 1/σ_j (σ_j the standard
 * deviation of that joint's residual), solve again. W comes from the numeric Newton-Euler
 * regressor (numeric-regressor.ts) and is solved by Householder QR of the weighted W (the
 * error grows as cond·ε, not as the normal equations' cond²·ε), each joint's rows folded
 * into a triangle as they come (streaming-qr.ts). Reported: β, the
 * standard deviations σ_β = sqrt(diag(σ² (WᵀW)⁻¹)) of the weighted problem (σ² =
 * |ρ|²/(rows − B)) and their relative values 100 σ_β/|β| %, the condition number of the
 * weighted W (with a note above 10⁵), and the residual RMS of each joint.
 */
import type { BaseParameters } from './base-params';
import { backSubstitute, symmetricCondition } from './linear-algebra';
import { numericRegressor } from './numeric-regressor';
import { StreamingQr, type TriangularSystem } from './streaming-qr';

export interface Sample {
  readonly q: readonly number[];
  readonly qd: readonly number[];
  readonly qdd: readonly number[];
  readonly tau: readonly number[];
}

export interface FittedParam {
  readonly name: string;
  readonly value: number;
  /** standard deviation */
  readonly sd: number;
  /** 100 sd / |value|, in % */
  readonly relativeSd: number;
}

export interface FitResult {
  readonly samples: number;
  readonly params: readonly FittedParam[];
  /** of the weighted stacked regressor */
  readonly condition: number;
  /** RMS of τ_measured − Y_b β per joint */
  readonly rms: readonly number[];
  /** what the numbers may mean: an ill-conditioned log (empty when there is nothing to say) */
  readonly notes: readonly string[];
  /** predicted τ per sample (for plots) */
  readonly predicted: readonly (readonly number[])[];
  /**
   * The log reduced to each joint's triangle (W_j = Q_j R_j, z_j = Q_jᵀ y_j, the rest's
   * squared norm) and the joints' weights: what consistent-fit.ts fits again.
   */
  readonly system: {
    readonly joints: readonly TriangularSystem[];
    readonly weights: readonly number[];
  };
}

/** |R_kk| at most this share of the largest: the log leaves base parameter k undetermined. */
const RANK_TOL = 1e-12;
/** Above this condition number of W_ω the fit says its estimates may be poor. */
const ILL_CONDITIONED = 1e5;

export class FitError extends Error {
  override readonly name = 'FitError';
}

export function fitBaseParameters(b: BaseParameters, samples: readonly Sample[]): FitResult {
  const reg = numericRegressor(b.idm);
  const { n, P } = reg;
  const B = b.base.length;
  const columns = b.base.map((x) => x.column);
  const N = samples.length;
  if (N * n < B)
    throw new FitError(
      `${N} samples give ${N * n} equations for ${B} base parameters: give at least ${Math.ceil(B / n)} samples`,
    );
  // W (N·n × B), the numeric regressor's columns of the base parameters, row by row and never
  // stored whole (a long log's W is ten times its samples): each joint's rows W_j folded into
  // R_j as they come (streaming-qr.ts): W_jᵀW_j = R_jᵀR_j and W_jᵀy_j = R_jᵀz_j, so the
  // weighted problem below needs the R_j and z_j alone
  const y = new Float64Array(N * n);
  const Y = new Float64Array(n * P);
  const row = new Float64Array(n * B);
  /** W's n rows of sample k into `row` */
  const rowsOf = (k: number) => {
    const s = samples[k]!;
    reg.evaluate(s.q, s.qd, s.qdd, Y);
    for (let i = 0; i < n; i++)
      for (let c = 0; c < B; c++) row[i * B + c] = Y[i * P + columns[c]!]!;
  };
  const joints = Array.from({ length: n }, () => new StreamingQr(B));
  samples.forEach((s, k) => {
    rowsOf(k);
    for (let i = 0; i < n; i++) {
      y[k * n + i] = s.tau[i]!;
      joints[i]!.add(row, i * B, s.tau[i]!);
    }
  });
  const perJointR = joints.map((j) => j.result());
  // W_ω β = y_ω with each joint's rows scaled by its weight, solved by the QR of W_ω itself
  // (not its normal equations, whose condition is the square of W_ω's: a base parameter
  // excited 10⁻⁶ as much as the others, as a nearly exact dependency of the geometry leaves
  // it, is still solved, with the large standard deviation it has): W_ω = Q [w_j R_j]_j
  const solve = (weights: readonly number[]) => {
    const stacked = new StreamingQr(B);
    perJointR.forEach(({ R, z }, j) => {
      for (let r = 0; r < B; r++) stacked.add(R, r * B, z[r]!, weights[j]!);
    });
    const { R, z } = stacked.result();
    let largest = 0;
    for (let k = 0; k < B; k++) largest = Math.max(largest, Math.abs(R[k * B + k]!));
    for (let k = 0; k < B; k++)
      if (!(Math.abs(R[k * B + k]!) > RANK_TOL * largest))
        throw new FitError(
          `the log does not excite base parameter ${b.base[k]!.name} apart from the ones before it (the stacked regressor is rank deficient): use a richer trajectory`,
        );
    return { R, beta: backSubstitute(R, B, z) };
  };
  /** y − W β, W's rows made again (the regressor is cheap next to keeping W) */
  const residuals = (beta: Float64Array) => {
    const res = new Float64Array(N * n);
    for (let k = 0; k < N; k++) {
      rowsOf(k);
      for (let i = 0; i < n; i++) {
        let s = 0;
        for (let a = 0; a < B; a++) s += row[i * B + a]! * beta[a]!;
        res[k * n + i] = y[k * n + i]! - s;
      }
    }
    return res;
  };
  const perJoint = (res: Float64Array) =>
    Array.from({ length: n }, (_, i) => {
      let s = 0;
      for (let k = 0; k < N; k++) s += res[k * n + i]! ** 2;
      return Math.sqrt(s / N);
    });
  // 1: ordinary least squares; 2: each joint weighted by 1/σ_j of its residual
  const first = solve(new Array<number>(n).fill(1));
  const sigma = perJoint(residuals(first.beta));
  // (a loop: spreading 10⁵ entries into Math.max overflows the stack)
  let scale = 1e-300;
  for (const x of y) scale = Math.max(scale, Math.abs(x));
  const weights = sigma.map((s) => 1 / Math.max(s, 1e-12 * scale));
  const { R, beta } = solve(weights);
  const res = residuals(beta);
  let rho = 0;
  for (let r = 0; r < N * n; r++) rho += (res[r]! * weights[r % n]!) ** 2;
  const s2 = N * n > B ? rho / (N * n - B) : 0;
  // (W_ωᵀ W_ω)⁻¹ = R⁻¹ R⁻ᵀ: its diagonal is the squared row norms of R⁻¹
  const Rinv = new Float64Array(B * B);
  for (let j = 0; j < B; j++) {
    const e = new Float64Array(B);
    e[j] = 1;
    const col = backSubstitute(R, B, e);
    for (let k = 0; k < B; k++) Rinv[k * B + j] = col[k]!;
  }
  const params = b.base.map((p, k) => {
    let d = 0;
    for (let j = k; j < B; j++) d += Rinv[k * B + j]! ** 2;
    const sd = Math.sqrt(Math.max(0, s2 * d));
    const value = beta[k]!;
    return {
      name: p.name,
      value,
      sd,
      relativeSd: value === 0 ? Infinity : (100 * sd) / Math.abs(value),
    };
  });
  // cond(W_ω) = sqrt(cond(RᵀR))
  const G = new Float64Array(B * B);
  for (let a = 0; a < B; a++)
    for (let c = a; c < B; c++) {
      let x = 0;
      for (let k = 0; k <= a; k++) x += R[k * B + a]! * R[k * B + c]!;
      G[a * B + c] = G[c * B + a] = x;
    }
  const condition = Math.sqrt(symmetricCondition(G, B));
  const predicted = samples.map((_, k) =>
    Array.from({ length: n }, (__, i) => y[k * n + i]! - res[k * n + i]!),
  );
  return {
    samples: N,
    params,
    condition,
    notes:
      condition > ILL_CONDITIONED
        ? [
            `the weighted regressor's condition number is ${condition.toPrecision(3)} (above ${ILL_CONDITIONED.toExponential(0)}): some base parameters are hardly excited, and their estimates carry the large standard deviations shown; a richer trajectory helps, or, when the robot's geometry makes a dependency nearly exact (a URDF's 1.5708 for pi/2 read with --no-snap), the snapped import`,
          ]
        : [],
    rms: perJoint(res),
    predicted,
    system: { joints: perJointR, weights },
  };
}
