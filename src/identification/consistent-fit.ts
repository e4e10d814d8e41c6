/**
 * Physically consistent identification (issue 23 part 3). Least squares on the base
 * parameters β may give a link a negative mass or an inertia that fails the triangle
 * inequality. Here the standard parameters π themselves are fitted, each link's under the
 * constraint that its pseudo-inertia matrix (the 1988 paper's J_i, eq. 2.9; Wensing, Kim &
 * Slotine 2017)
 *
 *   J = [ Σ  h ]      Σ = ½ tr(I) E − I  (I about the link frame's origin), h = m c,
 *       [ hᵀ m ]
 *
 * is positive definite, by the log-Cholesky parametrization (Rucker & Wensing 2022):
 * J = U Uᵀ with U = e^α [[e^d₁, s₁₂, s₁₃, t₁], [0, e^d₂, s₂₃, t₂], [0, 0, e^d₃, t₃], [0, 0, 0, 1]],
 * θ = (α, d₁, d₂, d₃, s₁₂, s₂₃, s₁₃, t₁, t₂, t₃) free. Ia, Fv, Fc are physical too: each ≥ 0
 * (a rotor has inertia, friction dissipates; a negative one makes Pinocchio refuse the URDF), held
 * by projection: a step ends on the bound, and a parameter on its bound that the gradient pushes
 * out is held there for the step (projected Newton, Bertsekas 1982).
 *
 * The data term is the weighted fit's own (fit.ts): |W_ω E π − y_ω|² = Σ_j w_j² |R_j E π − z_j|²
 * + const, with β = E π (the base parameters' expressions, linear in π). The standard
 * parameters are not identifiable alone, so a small pull toward the robot file's own values
 * π₀ is added: γ Σ_k ((π_k − π₀_k)/s_k)², s_k each parameter's scale, γ 10⁻¹⁰ of the data's
 * mean curvature (enough to fix what the data cannot see, too little to move what it can),
 * toward π₀ moved inside the cone when the file's link lies on its edge (a massless link).
 * Minimized by Levenberg-Marquardt (Marquardt 1963; Nocedal & Wright §10.3): the Gauss-Newton
 * matrix Dᵀ(ÃᵀÃ)D with D = ∂π/∂θ block diagonal (forward differences of each link's own
 * map), so an iteration costs the same whatever the log's length. The same objective without
 * the constraint (π free: one linear solve) is the least-squares fit it is compared with.
 */
import { choleskySubstitute } from '../numeric/cholesky';
import type { BaseParameters } from './base-params';
import { baseValues } from './base-params';
import type { FitResult } from './fit';
import { LINK_PARAMETERS } from '../algorithms/regressor';
import type { StandardParameters } from '../spatial/inertia';
import { aboutCom } from './identified-robot';
import { symmetricEigenvalues } from './linear-algebra';
import { standardValues } from './standard-params';

export interface LinkPhysics {
  readonly mass: number;
  /** centre of mass in the link's (identification) frame */
  readonly com: readonly [number, number, number];
  /** principal moments about the centre of mass, ascending */
  readonly principal: readonly [number, number, number];
  /** the pseudo-inertia matrix's eigenvalues, ascending: all > 0 iff consistent */
  readonly pseudoInertia: readonly number[];
  readonly consistent: boolean;
}

export interface StandardFit {
  /** π, in idm.params order */
  readonly standard: readonly number[];
  /** β = E π */
  readonly base: readonly number[];
  /** RMS of τ − Y_b β per joint */
  readonly rms: readonly number[];
  readonly links: readonly LinkPhysics[];
}

export interface ConsistentFit {
  /** π free (the same objective, unconstrained) */
  readonly leastSquares: StandardFit;
  /** every link's J positive definite */
  readonly consistent: StandardFit;
  readonly iterations: number;
}

export class ConsistencyError extends Error {
  override readonly name = 'ConsistencyError';
}

export function consistentFit(b: BaseParameters, fit: FitResult): ConsistentFit {
  const idm = b.idm;
  const pi0 = standardValues(idm);
  if (!pi0)
    throw new ConsistencyError(
      'a consistent fit pulls toward the robot file’s own values: give every parameter a number',
    );
  const P = pi0.length;
  const n = idm.robot.links.length;
  const per = P / n;
  const B = b.base.length;
  // E (B × P): β = E π, column k from the unit vector e_k (the expressions are linear in π)
  const E = new Float64Array(B * P);
  for (let k = 0; k < P; k++) {
    const e = new Array<number>(P).fill(0);
    e[k] = 1;
    baseValues(b, e).forEach((x, r) => (E[r * P + k] = x));
  }
  const { joints, weights } = fit.system;
  // the data rows: w_j R_j E (B rows per joint) and their right-hand sides w_j z_j
  const rows = n * B;
  const A = new Float64Array(rows * P);
  const rhs = new Float64Array(rows);
  joints.forEach(({ R, z }, j) => {
    const w = weights[j]!;
    for (let r = 0; r < B; r++) {
      rhs[j * B + r] = w * z[r]!;
      for (let k = 0; k < P; k++) {
        let s = 0;
        for (let c = r; c < B; c++) s += R[r * B + c]! * E[c * P + k]!;
        A[(j * B + r) * P + k] = w * s;
      }
    }
  });
  // each parameter's scale, and the pull's weight
  const linkScale = Array.from({ length: n }, (_, j) =>
    Math.max(...pi0.slice(j * per, j * per + LINK_PARAMETERS).map(Math.abs), 1e-9),
  );
  const scale = pi0.map((x, k) => Math.max(Math.abs(x), 1e-2 * linkScale[Math.floor(k / per)]!));
  let curvature = 0;
  for (let k = 0; k < P; k++) {
    let c = 0;
    for (let r = 0; r < rows; r++) c += (A[r * P + k]! * scale[k]!) ** 2;
    curvature += c / P;
  }
  const pull = Math.sqrt(1e-10 * curvature) || 1e-12;
  const m = rows + P;
  // the pull's target: π₀ with each link's J moved inside the cone if it lies on its edge
  // (a massless link, a flat body) or beyond it; J = U Uᵀ + ε_j E keeps a margin ε_j
  // (10⁻⁸ of the link's J) from the edge, so that "positive definite" holds in doubles too
  const margin = Array.from({ length: n }, (_, j) => {
    const J0 = pseudoInertia(pi0.slice(j * per, j * per + LINK_PARAMETERS));
    return 1e-8 * Math.max(J0[0]! + J0[5]! + J0[10]! + J0[15]!, 1e-12);
  });
  const links0 = Array.from({ length: n }, (_, j) =>
    logCholesky(
      pseudoInertia(pi0.slice(j * per, j * per + LINK_PARAMETERS)).map((v, k) =>
        k % 5 === 0 ? v - margin[j]! : v,
      ),
    ),
  );
  // Ia, Fv, Fc ≥ 0: from the file's values, those below 0 on the bound
  const extras0 = pi0.flatMap((_, k) => (k % per < LINK_PARAMETERS ? [] : [Math.max(pi0[k]!, 0)]));
  const x0 = [...links0.flat(), ...extras0];
  const lower = Float64Array.from(x0, (_, k) => (k < 10 * n ? -Infinity : 0));
  const bodyOf = (j: number, t: ArrayLike<number>, at = 0) =>
    fromPseudoInertia(
      fromLogCholesky(Array.from({ length: 10 }, (_, k) => t[at + k]!)).map((v, k) =>
        k % 5 === 0 ? v + margin[j]! : v,
      ),
    );
  const toPi = (x: ArrayLike<number>): Float64Array => {
    const pi = new Float64Array(P);
    let extra = 10 * n;
    for (let j = 0; j < n; j++) {
      const body = bodyOf(j, x, 10 * j);
      for (let k = 0; k < LINK_PARAMETERS; k++) pi[j * per + k] = body[k]!;
      for (let k = LINK_PARAMETERS; k < per; k++) pi[j * per + k] = x[extra++]!;
    }
    return pi;
  };
  const target = toPi(x0);
  // the residual r = Ã π − b̃: the data rows, then the pull's
  const At = new Float64Array(m * P);
  At.set(A);
  const bt = new Float64Array(m);
  bt.set(rhs);
  for (let k = 0; k < P; k++) {
    At[(rows + k) * P + k] = pull / scale[k]!;
    bt[rows + k] = (pull * target[k]!) / scale[k]!;
  }
  const residual = (pi: ArrayLike<number>, out: Float64Array) => {
    for (let r = 0; r < m; r++) {
      let s = -bt[r]!;
      for (let k = 0; k < P; k++) s += At[r * P + k]! * pi[k]!;
      out[r] = s;
    }
  };
  // ÃᵀÃ once: the Gauss-Newton matrix is Dᵀ(ÃᵀÃ)D with D = ∂π/∂x, block diagonal
  const G = new Float64Array(P * P);
  for (let r = 0; r < m; r++)
    for (let a = 0; a < P; a++) {
      const x = At[r * P + a]!;
      if (x === 0) continue;
      for (let c = a; c < P; c++) G[a * P + c] = G[a * P + c]! + x * At[r * P + c]!;
    }
  for (let a = 0; a < P; a++) for (let c = 0; c < a; c++) G[a * P + c] = G[c * P + a]!;

  // least squares, π free: (ÃᵀÃ) π = Ãᵀ b̃
  const Atb = new Float64Array(P);
  for (let r = 0; r < m; r++)
    for (let k = 0; k < P; k++) Atb[k] = Atb[k]! + At[r * P + k]! * bt[r]!;
  const piLs = choleskySolve(G, P, Atb, 0);
  // consistent: Levenberg-Marquardt on x = (θ per link, Ia, Fv, Fc)
  const p = x0.length;
  const columnsOf = (k: number) => {
    // π's entries that x_k moves: link j's ten, or one Ia/Fv/Fc
    if (k < 10 * n) return { link: Math.floor(k / 10) };
    const e = k - 10 * n;
    const j = Math.floor(e / (per - LINK_PARAMETERS));
    return { at: j * per + LINK_PARAMETERS + (e % (per - LINK_PARAMETERS)) };
  };
  const normal = (x: Float64Array, r: Float64Array) => {
    // D (P × p), column k: ∂π/∂x_k by forward differences of the link's own map
    const D = new Float64Array(P * p);
    for (let k = 0; k < p; k++) {
      const c = columnsOf(k);
      if (c.at !== undefined) {
        D[c.at * p + k] = 1;
        continue;
      }
      const j = c.link!;
      const t = Array.from({ length: 10 }, (_, i) => x[10 * j + i]!);
      const body = bodyOf(j, t);
      const h = 1e-7 * Math.max(1, Math.abs(t[k - 10 * j]!));
      t[k - 10 * j]! += h;
      const moved = bodyOf(j, t);
      for (let i = 0; i < LINK_PARAMETERS; i++)
        D[(j * per + i) * p + k] = (moved[i]! - body[i]!) / h;
    }
    // H = Dᵀ G D, g = Dᵀ Ãᵀ r
    const GD = new Float64Array(P * p);
    for (let a = 0; a < P; a++)
      for (let b = 0; b < P; b++) {
        const gab = G[a * P + b]!;
        if (gab === 0) continue;
        for (let k = 0; k < p; k++) {
          const d = D[b * p + k]!;
          if (d !== 0) GD[a * p + k] = GD[a * p + k]! + gab * d;
        }
      }
    const H = new Float64Array(p * p);
    for (let a = 0; a < P; a++)
      for (let k = 0; k < p; k++) {
        const d = D[a * p + k]!;
        if (d === 0) continue;
        for (let l = 0; l < p; l++) H[k * p + l] = H[k * p + l]! + d * GD[a * p + l]!;
      }
    const Atr = new Float64Array(P);
    for (let i = 0; i < m; i++) {
      const ri = r[i]!;
      if (ri === 0) continue;
      for (let a = 0; a < P; a++) Atr[a] = Atr[a]! + At[i * P + a]! * ri;
    }
    const g = new Float64Array(p);
    for (let a = 0; a < P; a++) for (let k = 0; k < p; k++) g[k] = g[k]! + D[a * p + k]! * Atr[a]!;
    return { H, g };
  };
  const { x, iterations } = levenbergMarquardt(
    x0,
    lower,
    m,
    (xx, out) => residual(toPi(xx), out),
    normal,
  );
  const piC = toPi(x);
  const report = (pi: ArrayLike<number>): StandardFit => {
    const beta = Array.from({ length: B }, (_, r) => {
      let s = 0;
      for (let k = 0; k < P; k++) s += E[r * P + k]! * pi[k]!;
      return s;
    });
    return {
      standard: Array.from(pi),
      base: beta,
      rms: joints.map(({ R, z, residual: rest }) => {
        let s = rest;
        for (let r = 0; r < B; r++) {
          let v = -z[r]!;
          for (let c = r; c < B; c++) v += R[r * B + c]! * beta[c]!;
          s += v * v;
        }
        return Math.sqrt(s / fit.samples);
      }),
      links: Array.from({ length: n }, (_, j) =>
        physics(Array.from(pi).slice(j * per, j * per + LINK_PARAMETERS)),
      ),
    };
  };
  return { leastSquares: report(piLs), consistent: report(piC), iterations };
}

/** π_body = (XX XY XZ YY YZ ZZ MX MY MZ M) → J (4 × 4, row-major). */
export function pseudoInertia(p: readonly number[]): number[] {
  const [xx, xy, xz, yy, yz, zz, mx, my, mz, m] = p as StandardParameters<number>;
  const half = (xx + yy + zz) / 2;
  return [half - xx, -xy, -xz, mx, -xy, half - yy, -yz, my, -xz, -yz, half - zz, mz, mx, my, mz, m];
}

/** J → π_body: I = tr(Σ) E − Σ, h, m. */
function fromPseudoInertia(J: readonly number[]): number[] {
  const tr = J[0]! + J[5]! + J[10]!;
  return [
    tr - J[0]!,
    -J[1]!,
    -J[2]!,
    tr - J[5]!,
    -J[6]!,
    tr - J[10]!,
    J[3]!,
    J[7]!,
    J[11]!,
    J[15]!,
  ];
}

/** θ → J = U Uᵀ (Rucker & Wensing 2022, eq. 10). */
function fromLogCholesky(t: readonly number[]): number[] {
  // θ = (α, d₁, d₂, d₃, s₁₂, s₂₃, s₁₃, t₁, t₂, t₃): ten numbers, not standard parameters
  const [alpha, d1, d2, d3, s12, s23, s13, t1, t2, t3] = t as readonly number[] as [
    number,
    number,
    number,
    number,
    number,
    number,
    number,
    number,
    number,
    number,
  ];
  const e = Math.exp(alpha);
  const U = [
    [e * Math.exp(d1), e * s12, e * s13, e * t1],
    [0, e * Math.exp(d2), e * s23, e * t2],
    [0, 0, e * Math.exp(d3), e * t3],
    [0, 0, 0, e],
  ];
  const J: number[] = [];
  for (let r = 0; r < 4; r++)
    for (let c = 0; c < 4; c++) {
      let s = 0;
      for (let k = 0; k < 4; k++) s += U[r]![k]! * U[c]![k]!;
      J.push(s);
    }
  return J;
}

/**
 * J → θ: the upper-triangular U with U Uᵀ = J (Cholesky from the last row up), J shifted
 * up by the least multiple of its scale that makes it positive definite when it is not
 * (a robot file with an impossible link starts from the nearest possible one).
 */
function logCholesky(J0: readonly number[]): number[] {
  const size = Math.max(...J0.map(Math.abs), 1e-12);
  // the least shift from 10⁻⁶ of the scale up that makes J positive definite with a margin
  for (let shift = 1e-6 * size; ; shift *= 10) {
    const J = J0.map((x, k) => (k % 5 === 0 ? x + shift : x));
    const U = upperCholesky(J);
    if (!U) continue;
    const e = U[15]!;
    const a = Math.log(e);
    return [
      a,
      Math.log(U[0]! / e),
      Math.log(U[5]! / e),
      Math.log(U[10]! / e),
      U[1]! / e,
      U[6]! / e,
      U[2]! / e,
      U[3]! / e,
      U[7]! / e,
      U[11]! / e,
    ];
  }
}

/** U upper triangular with positive diagonal, U Uᵀ = J (4 × 4), or undefined. */
function upperCholesky(J: readonly number[]): number[] | undefined {
  const U = new Array<number>(16).fill(0);
  for (let c = 3; c >= 0; c--) {
    let d = J[c * 4 + c]!;
    for (let k = c + 1; k < 4; k++) d -= U[c * 4 + k]! ** 2;
    if (!(d > 0)) return undefined;
    U[c * 4 + c] = Math.sqrt(d);
    for (let r = c - 1; r >= 0; r--) {
      let s = J[r * 4 + c]!;
      for (let k = c + 1; k < 4; k++) s -= U[r * 4 + k]! * U[c * 4 + k]!;
      U[r * 4 + c] = s / U[c * 4 + c]!;
    }
  }
  return U;
}

/** Mass, centre of mass, principal moments and J's eigenvalues of one link. */
export function physics(p: readonly number[]): LinkPhysics {
  const { mass, com, inertiaCom } = aboutCom(p);
  const principal = symmetricEigenvalues(inertiaCom.flat(), 3) as [number, number, number];
  const J = symmetricEigenvalues(pseudoInertia(p), 4);
  return { mass, com, principal, pseudoInertia: J, consistent: J[0]! > 0 };
}

/**
 * x with (H + μ (diag H + 10⁻⁶ mean diag H)) x = b, by Cholesky (H symmetric positive
 * semidefinite; the mean keeps a parameter the data hardly sees from an unbounded step).
 */
function choleskySolve(H: Float64Array, p: number, b: ArrayLike<number>, mu: number): Float64Array {
  const L = new Float64Array(p * p);
  let top = 0;
  let mean = 0;
  for (let j = 0; j < p; j++) {
    top = Math.max(top, H[j * p + j]!);
    mean += H[j * p + j]! / p;
  }
  const floor = 1e-300 + 1e-15 * top;
  for (let j = 0; j < p; j++) {
    let d = H[j * p + j]! + mu * (H[j * p + j]! + 1e-6 * mean) + floor;
    for (let k = 0; k < j; k++) d -= L[j * p + k]! ** 2;
    const ljj = Math.sqrt(Math.max(d, floor));
    L[j * p + j] = ljj;
    for (let i = j + 1; i < p; i++) {
      let s = H[i * p + j]!;
      for (let k = 0; k < j; k++) s -= L[i * p + k]! * L[j * p + k]!;
      L[i * p + j] = s / ljj;
    }
  }
  const y = new Float64Array(p);
  choleskySubstitute(L, p, Float64Array.from(b), y);
  return y;
}

/**
 * Levenberg-Marquardt from x0 on |r(x)|² with x ≥ lower, given the Gauss-Newton matrix
 * H = JᵀJ and gradient g = Jᵀr at x (`normal`): the step solves (H + μ diag H) δ = −g over
 * the free variables (those on their bound with g > 0 are held: their rows and columns of H
 * become the identity's, g's entry 0) and is projected onto x ≥ lower; μ shrinks after a step
 * that lowers |r|² and grows after one that does not; stops when three steps running gain
 * less than 10⁻¹⁴ of |r|², or after 500.
 */
function levenbergMarquardt(
  x0: readonly number[],
  lower: Float64Array,
  m: number,
  residual: (x: Float64Array, out: Float64Array) => void,
  normal: (x: Float64Array, r: Float64Array) => { H: Float64Array; g: Float64Array },
): { x: Float64Array; iterations: number } {
  let x = Float64Array.from(x0);
  let r = new Float64Array(m);
  let trial = new Float64Array(m);
  const norm = (v: Float64Array) => v.reduce((s, e) => s + e * e, 0);
  residual(x, r);
  let cost = norm(r);
  let mu = 1e-3;
  let it = 0;
  let stalled = 0;
  for (; it < 500; it++) {
    const { H, g } = normal(x, r);
    const p = x.length;
    for (let k = 0; k < p; k++)
      if (x[k]! <= lower[k]! && g[k]! > 0) {
        for (let c = 0; c < p; c++) H[k * p + c] = H[c * p + k] = 0;
        H[k * p + k] = 1;
        g[k] = 0;
      }
    let improved = false;
    for (let attempt = 0; attempt < 12 && !improved; attempt++) {
      const d = choleskySolve(
        H,
        x.length,
        g.map((v) => -v),
        mu,
      );
      const xt = x.map((v, k) => Math.max(v + d[k]!, lower[k]!));
      residual(xt, trial);
      const c = norm(trial);
      if (c < cost) {
        const gain = (cost - c) / Math.max(cost, 1e-300);
        x = xt;
        [r, trial] = [trial, r];
        cost = c;
        mu = Math.max(mu / 3, 1e-12);
        improved = true;
        stalled = gain < 1e-14 ? stalled + 1 : 0;
        if (stalled >= 3) return { x, iterations: it + 1 };
      } else mu *= 4;
    }
    if (!improved) break;
  }
  return { x, iterations: it };
}
