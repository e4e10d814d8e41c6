/**
 * The base parameters fitted to a measured log by weighted least squares, as Gautier's
 * method does (Gautier & Khalil 1990; Gautier 1997): stack W β = y over the samples, solve
 * by ordinary least squares, weight each joint's equations by 1/σ_j (σ_j the standard
 * deviation of that joint's residual), solve again. W comes from the numeric Newton-Euler
 * regressor (numeric-regressor.ts) and is solved through its normal equations by Cholesky
 * (fine for the condition numbers of exciting trajectories, 10–10⁴: the error grows as
 * cond²·ε). Reported: β, the standard deviations σ_β = sqrt(diag(σ² (WᵀW)⁻¹)) of the
 * weighted problem (σ² = |ρ|²/(rows − B)) and their relative values 100 σ_β/|β| %, the
 * condition number of the weighted W, and the residual RMS of each joint.
 */
import type { BaseParameters } from './base-params';
import { cholesky, choleskySolveVec, symmetricCondition } from './linear-algebra';
import { numericRegressor } from './numeric-regressor';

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
  /** predicted τ per sample (for plots) */
  readonly predicted: readonly (readonly number[])[];
}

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
  // W (N·n × B) from the numeric regressor's columns of the base parameters
  const W = new Float64Array(N * n * B);
  const y = new Float64Array(N * n);
  const Y = new Float64Array(n * P);
  samples.forEach((s, k) => {
    reg.evaluate(s.q, s.qd, s.qdd, Y);
    for (let i = 0; i < n; i++) {
      const r = (k * n + i) * B;
      for (let c = 0; c < B; c++) W[r + c] = Y[i * P + columns[c]!]!;
      y[k * n + i] = s.tau[i]!;
    }
  });
  // per joint: A_i = Σ_k w_kiᵀ w_ki, c_i = Σ_k w_kiᵀ τ_ki (normal equations; the weighted
  // problem is then Σ_i A_i / σ_i², its condition the square of W's)
  const A = Array.from({ length: n }, () => new Float64Array(B * B));
  const c = Array.from({ length: n }, () => new Float64Array(B));
  for (let r = 0; r < N * n; r++) {
    const i = r % n;
    const Ai = A[i]!;
    const ci = c[i]!;
    const o = r * B;
    for (let a = 0; a < B; a++) {
      const x = W[o + a]!;
      if (x === 0) continue;
      ci[a] = ci[a]! + x * y[r]!;
      for (let bb = a; bb < B; bb++) Ai[a * B + bb] = Ai[a * B + bb]! + x * W[o + bb]!;
    }
  }
  const solve = (weights: readonly number[]) => {
    const G = new Float64Array(B * B);
    const rhs = new Float64Array(B);
    for (let i = 0; i < n; i++) {
      const w2 = weights[i]! ** 2;
      for (let a = 0; a < B; a++) {
        rhs[a] = rhs[a]! + w2 * c[i]![a]!;
        for (let bb = a; bb < B; bb++) G[a * B + bb] = G[a * B + bb]! + w2 * A[i]![a * B + bb]!;
      }
    }
    for (let a = 0; a < B; a++) for (let bb = 0; bb < a; bb++) G[a * B + bb] = G[bb * B + a]!;
    const L = cholesky(G, B);
    if (!L)
      throw new FitError(
        'the log does not excite every base parameter (the stacked regressor is rank deficient): use a richer trajectory',
      );
    // one step of iterative refinement (Golub & Van Loan §3.5.3): β += G⁻¹ Wᵀ Ω² (y − W β),
    // which takes the normal equations' error from cond²·ε to about cond·ε
    const beta = choleskySolveVec(L, B, rhs);
    const g = new Float64Array(B);
    for (let r = 0; r < N * n; r++) {
      const o = r * B;
      let s = y[r]!;
      for (let a = 0; a < B; a++) s -= W[o + a]! * beta[a]!;
      const w2s = weights[r % n]! ** 2 * s;
      for (let a = 0; a < B; a++) g[a] = g[a]! + W[o + a]! * w2s;
    }
    const delta = choleskySolveVec(L, B, g);
    for (let a = 0; a < B; a++) beta[a] = beta[a]! + delta[a]!;
    return { G, L, beta };
  };
  const residuals = (beta: Float64Array) => {
    const res = new Float64Array(N * n);
    for (let r = 0; r < N * n; r++) {
      let s = 0;
      const o = r * B;
      for (let a = 0; a < B; a++) s += W[o + a]! * beta[a]!;
      res[r] = y[r]! - s;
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
  const scale = Math.max(...Array.from(y, Math.abs), 1e-300);
  const weights = sigma.map((s) => 1 / Math.max(s, 1e-12 * scale));
  const { G, L, beta } = solve(weights);
  const res = residuals(beta);
  let rho = 0;
  for (let r = 0; r < N * n; r++) rho += (res[r]! * weights[r % n]!) ** 2;
  const s2 = N * n > B ? rho / (N * n - B) : 0;
  const params = b.base.map((p, k) => {
    const e = new Float64Array(B);
    e[k] = 1;
    const sd = Math.sqrt(Math.max(0, s2 * choleskySolveVec(L, B, e)[k]!));
    const value = beta[k]!;
    return {
      name: p.name,
      value,
      sd,
      relativeSd: value === 0 ? Infinity : (100 * sd) / Math.abs(value),
    };
  });
  const predicted = samples.map((_, k) =>
    Array.from({ length: n }, (__, i) => y[k * n + i]! - res[k * n + i]!),
  );
  return {
    samples: N,
    params,
    condition: Math.sqrt(symmetricCondition(G, B)),
    rms: perJoint(res),
    predicted,
  };
}
