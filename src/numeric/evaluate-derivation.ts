/** The derived closed-form equations evaluated exactly as written, at a state. */
import { chainPrefixSums, chainSums } from '../dynamics/absolute-angles';
import type { Derivation } from '../dynamics/derive';
import type { FloatingDerivation } from '../dynamics/floating-derive';
import type { Poly } from '../cas/poly';
import { quaternionMatrix } from '../model/free-flyer';
import { numberField } from '../spatial/field';
import type { Vec3 } from '../spatial/vec3';
import type { DynamicsAtState } from './newton-euler';
import { stateValues, type JointState } from './state-values';

export function evaluateDerivation(d: Derivation, state: JointState): DynamicsAtState {
  const values = stateValues(d, state);
  if (d.absolute) return inAbsoluteAngles(d, state, values);
  return {
    tau: d.tau.map((p) => p.evaluate(values)),
    M: d.D.map((row) => row.map((p) => p.evaluate(values))),
    G: d.G.map((p) => p.evaluate(values)),
    Cqd: d.Cqd.map((p) => p.evaluate(values)),
  };
}

/**
 * A derivation in absolute angles (dynamics/absolute-angles.ts) evaluated in φ and mapped
 * numerically, without building its q form (a planar 20R's has millions of terms):
 *   φ̇ = A q̇, φ̈ = A q̈,  M = Aᵀ M_φ A,  G = Aᵀ G_φ,  C q̇ = Aᵀ (Σ_lm c_φ,klm φ̇_l φ̇_m),
 *   τ = M q̈ + C q̇ + G + Fv q̇ + Fc sgn(q̇),
 * with A and Aᵀ as sums along the chains (absolute-angles.ts).
 */
function inAbsoluteAngles(d: Derivation, state: JointState, values: Float64Array): DynamicsAtState {
  const f = d.absolute!;
  const n = d.n;
  const zeros = new Array<number>(n).fill(0);
  const qdd = state.qdd ?? zeros;
  const A = (x: ArrayLike<number>) => chainPrefixSums(x, f.continues);
  const At = (y: readonly number[]) => chainSums(y, f.continues, (a, b) => a + b);
  const Mphi = f.D.map((row) => row.map((p) => p.evaluate(values)));
  const rate = A(state.qd ?? zeros);
  const Gphi = f.G.map((p) => p.evaluate(values));
  const cphi = f.christoffel.map((ck) =>
    ck.reduce(
      (s, row, l) => row.reduce((t, p, m) => t + p.evaluate(values) * rate[l]! * rate[m]!, s),
      0,
    ),
  );
  // M = Aᵀ (M_φ A), with (M_φ A)_kj = (Aᵀ row_k)_j and M_ij = (Aᵀ column_j)_i
  const MA = Mphi.map((row) => At(row));
  const columns = Array.from({ length: n }, (_, j) => At(MA.map((row) => row[j]!)));
  const M = Array.from({ length: n }, (_, i) => columns.map((col) => col[i]!));
  const G = At(Gphi);
  const Cqd = At(cphi);
  const tau = M.map(
    (row, i) =>
      row.reduce((s, x, j) => s + x * qdd[j]!, 0) +
      Cqd[i]! +
      G[i]! +
      d.friction[i]!.evaluate(values),
  );
  return { tau, M, G, Cqd };
}

/**
 * A floating robot's closed form (dynamics/floating-derive.ts) evaluated as written, at a
 * state in Pinocchio's free-flyer coordinates (q of 7 + n, its quaternion unit; q̇ and q̈ of
 * 6 + n): the base's v, ω, v̇, ω̇ from q̇ and q̈, gravity in base axes g = Rᵀ g_world.
 */
export function evaluateFloating(
  f: FloatingDerivation,
  gravity: Vec3<number>,
  state: JointState,
): DynamicsAtState {
  const { q } = state;
  const nv = 6 + f.n;
  const qd = state.qd ?? new Array<number>(nv).fill(0);
  const qdd = state.qdd ?? new Array<number>(nv).fill(0);
  const joints = (x: ArrayLike<number>, from: number) => Array.from(x).slice(from);
  const values = stateValues(f.joints, {
    q: joints(q, 7),
    qd: joints(qd, 6),
    qdd: joints(qdd, 6),
  });
  const set = (p: Poly, x: number) => {
    for (const v of p.variables()) values[v] = x;
  };
  for (let k = 0; k < 6; k++) {
    set(f.nu[k]!, qd[k]!);
    set(f.nuDot[k]!, qdd[k]!);
  }
  const R = quaternionMatrix(numberField, q[3]!, q[4]!, q[5]!, q[6]!);
  f.gravity.forEach((g, k) =>
    set(g, R[0]![k]! * gravity[0] + R[1]![k]! * gravity[1] + R[2]![k]! * gravity[2]),
  );
  const ev = (p: Poly) => p.evaluate(values);
  return {
    tau: f.tau.map(ev),
    M: f.M.map((row) => row.map(ev)),
    G: f.G.map(ev),
    Cqd: f.Cv.map(ev),
  };
}
