/**
 * Exciting trajectories as finite Fourier series (Swevers, Ganseman et al. 1997):
 *
 *   q_i(t)  = q0_i + Σ_{l=1..L} (a_il/(ω_f l)) sin(ω_f l t) − (b_il/(ω_f l)) cos(ω_f l t)
 *   q̇_i(t)  = Σ_l a_il cos(ω_f l t) + b_il sin(ω_f l t)
 *   q̈_i(t)  = Σ_l ω_f l (−a_il sin(ω_f l t) + b_il cos(ω_f l t))
 *
 * with ω_f = 2π / period: periodic, so a trajectory that starts at rest ends at rest. At rest
 * at t = 0 means q̇ = Σ_l a_il = 0 and q̈ = ω_f Σ_l l b_il = 0 (restAt0 makes it so by the first
 * harmonic's coefficients).
 */

export interface FourierTrajectory {
  /** s */
  readonly period: number;
  /** per joint */
  readonly q0: readonly number[];
  /** a[i][l − 1], b[i][l − 1]: joint i, harmonic l */
  readonly a: readonly (readonly number[])[];
  readonly b: readonly (readonly number[])[];
}

export interface JointState {
  q: number[];
  qd: number[];
  qdd: number[];
}

/** q, q̇, q̈ at time t. */
export function trajectoryAt(f: FourierTrajectory, t: number): JointState {
  const w0 = (2 * Math.PI) / f.period;
  const n = f.q0.length;
  const q: number[] = [];
  const qd: number[] = [];
  const qdd: number[] = [];
  for (let i = 0; i < n; i++) {
    let x = f.q0[i]!;
    let v = 0;
    let acc = 0;
    const [a, b] = [f.a[i]!, f.b[i]!];
    for (let l = 1; l <= a.length; l++) {
      const w = w0 * l;
      const [s, c] = [Math.sin(w * t), Math.cos(w * t)];
      const [ai, bi] = [a[l - 1]!, b[l - 1]!];
      x += (ai / w) * s - (bi / w) * c;
      v += ai * c + bi * s;
      acc += -ai * w * s + bi * w * c;
    }
    q.push(x);
    qd.push(v);
    qdd.push(acc);
  }
  return { q, qd, qdd };
}

/** The same series with a_i1 and b_i1 set so that q̇(0) = q̈(0) = 0 (Σ a_il = 0, Σ l b_il = 0). */
export function restAt0(f: FourierTrajectory): FourierTrajectory {
  const fix = (c: readonly number[], weight: (l: number) => number) => {
    let s = 0;
    for (let l = 2; l <= c.length; l++) s += weight(l) * c[l - 1]!;
    return [-s, ...c.slice(1)];
  };
  return {
    ...f,
    a: f.a.map((c) => fix(c, () => 1)),
    b: f.b.map((c) => fix(c, (l) => l)),
  };
}

/** The coefficients as JSON for a controller, with the formula they follow. */
export function trajectoryJson(f: FourierTrajectory): Record<string, unknown> {
  return {
    formula:
      'q_i(t) = q0_i + sum_l (a_il/(w l)) sin(w l t) - (b_il/(w l)) cos(w l t), w = 2 pi / period; qd, qdd its derivatives (Swevers et al. 1997)',
    period: f.period,
    harmonics: f.a[0]?.length ?? 0,
    joints: f.q0.map((q0, i) => ({ q0, a: f.a[i], b: f.b[i] })),
  };
}
