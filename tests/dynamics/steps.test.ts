/**
 * The derivation's steps (issue 24), for every example of at most 4 joints and random
 * robots of at most 4 joints (both DH conventions, URDF joints, trees, symbols):
 *
 * - every printed entry reads back (through the answer checker's parser) as exactly the
 *   polynomial it prints, so the printing loses nothing;
 * - every step, evaluated at random states, equals an independent numeric computation to
 *   1e-12: ⁰T_i and ⁱ⁻¹A_i from the numeric kinematics (view3d/kinematics.ts), U_ij and
 *   U_ijk by 6th-order central differences, J_i from the mass, centre of mass and tensor,
 *   each trace term of D and H and each gravity term from those numeric matrices, and the
 *   totals and F_i against the numeric Newton-Euler recursion;
 * - the totals are the Equations panel's entries, exactly;
 * - the Newton-Euler route's τ_i is the Lagrange-Euler τ_i exactly, and its ω_i and v̇_i are
 *   the kinematics' (ω× = Rᵀ Ṙ, v̇_i = Rᵀ(p̈_i − g)).
 */
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import type { Poly } from '../../src/cas/poly';
import { answerToPoly, MAX_ANSWER_LENGTH } from '../../src/dynamics/check-answer';
import { derive, type Derivation } from '../../src/dynamics/derive';
import { LagrangeEulerSteps, type Matrix4 } from '../../src/dynamics/steps';
import { buildStepsReport, type PrintedMatrix } from '../../src/dynamics/steps-report';
import { NE_KEYS, newtonEulerSteps } from '../../src/dynamics/newton-euler-steps';
import type { Printed } from '../../src/dynamics/present';
import { newtonEulerDynamics } from '../../src/numeric/newton-euler';
import { numericRobot, type NumericRobot } from '../../src/numeric/numeric-robot';
import { stateValues } from '../../src/numeric/state-values';
import { parseRobotOrThrow } from '../../src/robot/parse';
import type { RobotModel } from '../../src/robot/types';
import { armPose } from '../../src/view3d/kinematics';
import { EXAMPLES_DIR } from '../helpers/paths';
import { rng } from '../helpers/random';
import { randomRobot, randomState } from '../helpers/random-robot';

type M4 = number[][];

const example = (f: string) =>
  parseRobotOrThrow(JSON.parse(readFileSync(join(EXAMPLES_DIR, f), 'utf8')));

const CASES: [string, RobotModel][] = [
  ...['planar-2r', 'planar-3r', 'scara', 'stanford-1988', 'cylindrical'].map(
    (f): [string, RobotModel] => [f, example(`${f}.json`)],
  ),
  // URDF joints with decimal rpy kept exact print long (every constant angle a sin/cos pair):
  // two joints, and a three-joint tree
  ...(
    [
      ['standard', 2, false, 300],
      ['standard', 4, false, 301],
      ['modified', 3, false, 302],
      ['modified', 4, false, 303],
      ['urdf', 2, false, 304],
      ['urdf', 3, true, 305],
    ] as const
  ).map(([convention, n, tree, seed]): [string, RobotModel] => [
    `random ${convention} ${n} joints${tree ? ', a tree' : ''}`,
    parseRobotOrThrow(randomRobot(rng(seed), { n, convention, tree, symbolic: 0.3 })),
  ]),
];

/** T_0i numerically, from the numeric kinematics (not from any polynomial). */
function transforms(nr: NumericRobot, q: readonly number[]): M4[] {
  return armPose(nr, q)
    .frames.slice(1)
    .map((f) => [0, 1, 2, 3].map((r) => [0, 1, 2, 3].map((c) => f[r * 4 + c]!)));
}

/** ∂f/∂q_j by the 6th-order central difference (error ~h⁶ f⁽⁷⁾/140 + round-off ε/h). */
function derivative(f: (q: number[]) => M4, q: readonly number[], j: number, h = 1e-2): M4 {
  const at = (s: number) => f(q.map((x, k) => (k === j ? x + s * h : x)));
  const w = [
    [1, 45 / 60],
    [2, -9 / 60],
    [3, 1 / 60],
  ] as const;
  const out = f([...q]).map((row) => row.map(() => 0));
  for (const [s, c] of w) {
    const a = at(s);
    const b = at(-s);
    out.forEach((row, r) => row.forEach((_, k) => (row[k]! += (c * (a[r]![k]! - b[r]![k]!)) / h)));
  }
  return out;
}

const mul = (a: M4, b: M4): M4 =>
  a.map((row) => b[0]!.map((_, c) => row.reduce((s, x, k) => s + x * b[k]![c]!, 0)));
const transpose = (a: M4): M4 => a[0]!.map((_, c) => a.map((row) => row[c]!));
const trace = (a: M4) => a.reduce((s, row, k) => s + row[k]!, 0);
/** the inverse of a rigid transform [R p; 0 1]: [Rᵀ −Rᵀp; 0 1] */
function inverseRigid(T: M4): M4 {
  const Rt = [0, 1, 2].map((r) => [0, 1, 2].map((c) => T[c]![r]!));
  const p = [0, 1, 2].map((r) => -Rt[r]!.reduce((s, x, k) => s + x * T[k]![3]!, 0));
  return [...Rt.map((row, r) => [...row, p[r]!]), [0, 0, 0, 1]];
}

/** J_i from the link's mass, centre of mass and tensor about it: (2.9). */
function pseudoInertiaOf(nr: NumericRobot, i: number): M4 {
  const l = nr.links[i]!;
  const m = l.mass;
  const c = l.com;
  const c2 = c[0] * c[0] + c[1] * c[1] + c[2] * c[2];
  const Io = [0, 1, 2].map((a) =>
    [0, 1, 2].map((b) => l.inertiaCom[a]![b]! + m * ((a === b ? c2 : 0) - c[a]! * c[b]!)),
  );
  const half = (Io[0]![0]! + Io[1]![1]! + Io[2]![2]!) / 2;
  return [
    ...[0, 1, 2].map((a) => [
      ...[0, 1, 2].map((b) => (a === b ? half : 0) - Io[a]![b]!),
      m * c[a]!,
    ]),
    [m * c[0], m * c[1], m * c[2], m],
  ];
}

function relative(x: M4 | number[], ref: M4 | number[]): number {
  const a = x.flat();
  const b = ref.flat();
  let diff = 0;
  let scale = 0;
  a.forEach((v, k) => {
    diff = Math.max(diff, Math.abs(v - b[k]!));
    scale = Math.max(scale, Math.abs(v), Math.abs(b[k]!));
  });
  return scale === 0 ? diff : diff / scale;
}

/** Every printed entry read back by the checker's parser is the polynomial printed. */
function expectReadsBack(d: Derivation, printed: Printed, poly: Poly, what: string): void {
  // longer than a student's answer may be (the checker's limit): checked numerically only
  if (printed.text.length > MAX_ANSWER_LENGTH) return;
  const back = answerToPoly(d, printed.text);
  expect(back.equals(poly), `${what}: "${printed.text}"`).toBe(true);
}

function expectMatrixReadsBack(d: Derivation, p: PrintedMatrix, m: Matrix4, what: string): void {
  p.forEach((row, r) =>
    row.forEach((e, c) => expectReadsBack(d, e, m[r]![c]!, `${what}[${r + 1},${c + 1}]`)),
  );
}

describe('the derivation steps', () => {
  it.each(CASES)('%s: printed exactly, totals equal the Equations panel', (_, model) => {
    const d = derive(model, { exact: true, coordinates: 'joint' });
    const r = buildStepsReport(d, { maxTerms: 400_000 });
    const s = new LagrangeEulerSteps(d, 400_000);
    const ne = newtonEulerSteps(d);
    const n = d.n;
    for (let i = 0; i < n; i++) {
      expectMatrixReadsBack(d, r.A[i]!, s.A(i), `A${i + 1}`);
      expectMatrixReadsBack(d, r.T[i]!, s.T(i), `T${i + 1}`);
      expectMatrixReadsBack(d, r.J[i]!, s.pseudoInertia(i), `J${i + 1}`);
      for (let j = 0; j < n; j++) {
        const u = s.U(i, j);
        if (j > i) expect(r.U[i]![j]).toBeNull();
        else expectMatrixReadsBack(d, r.U[i]![j]!, u!, `U${i + 1}${j + 1}`);
        for (let k = 0; k < n; k++) {
          const u2 = s.U2(i, j, k);
          if (u2) expectMatrixReadsBack(d, r.U2[i]![j]![k]!, u2, `U${i + 1}${j + 1}${k + 1}`);
          else expect(r.U2[i]![j]![k]).toBeNull();
        }
        // D, H and G: each term and the total; the totals are the derivation's entries
        const D = s.D(i, j);
        expect(D.total.equals(d.D[i]![j]!)).toBe(true);
        expectReadsBack(d, r.D[i]![j]!.total, D.total, `D${i + 1}${j + 1}`);
        D.terms.forEach((t, k) =>
          expectReadsBack(d, r.D[i]![j]!.terms[k]!.entry, t.entry, 'D term'),
        );
        for (let m = 0; m < n; m++) {
          const H = s.H(i, j, m);
          expect(H.total.equals(d.christoffel[i]![j]![m]!)).toBe(true);
          expectReadsBack(d, r.H[i]![j]![m]!.total, H.total, `H${i + 1}${j + 1}${m + 1}`);
          H.terms.forEach((t, k) =>
            expectReadsBack(d, r.H[i]![j]![m]!.terms[k]!.entry, t.entry, 'H term'),
          );
        }
      }
      const G = s.G(i);
      expect(G.total.equals(d.G[i]!)).toBe(true);
      G.terms.forEach((t, k) => expectReadsBack(d, r.G[i]!.terms[k]!.entry, t.entry, 'G term'));
      expectReadsBack(d, r.F[i]!, d.tau[i]!, `F${i + 1}`);
      // the Newton-Euler route: its τ is the Lagrange-Euler τ, exactly; its vectors print exactly
      const e = ne[i]!;
      expect(e.tau.equals(d.tau[i]!), `Newton-Euler tau${i + 1}`).toBe(true);
      for (const k of NE_KEYS)
        e[k].forEach((x, a) => expectReadsBack(d, r.NE[i]![k][a]!, x, `${k}${i + 1}[${a + 1}]`));
      // one term per link p ≥ max(i, k) of each sum
      expect(r.D[i]![0]!.terms.map((t) => t.p)).toEqual(
        Array.from({ length: n - i }, (_, k) => i + k),
      );
    }
  });

  it.each(CASES)('%s: every step equals an independent numeric computation', (_, model) => {
    const d = derive(model, { exact: true, coordinates: 'joint' });
    const s = new LagrangeEulerSteps(d, 400_000);
    const nes = newtonEulerSteps(d);
    const nr = numericRobot(model);
    const n = d.n;
    const random = rng(11);
    const tol = 1e-12;
    for (let trial = 0; trial < 2; trial++) {
      const st = randomState(random, n);
      const values = stateValues(d, st);
      const ev = (m: Matrix4): M4 => m.map((row) => row.map((p) => p.evaluate(values)));
      const T = transforms(nr, st.q);
      const U = (i: number, j: number) => derivative((q) => transforms(nr, q)[i]!, st.q, j);
      const J = Array.from({ length: n }, (_, i) => pseudoInertiaOf(nr, i));
      const Un: M4[][] = Array.from({ length: n }, (_, i) =>
        Array.from({ length: i + 1 }, (_, j) => U(i, j)),
      );
      for (let i = 0; i < n; i++) {
        expect(relative(ev(s.T(i)), T[i]!), `T${i + 1}`).toBeLessThan(tol);
        const parent = d.robot.parents[i]!;
        const A = parent < 0 ? T[i]! : mul(inverseRigid(T[parent]!), T[i]!);
        expect(relative(ev(s.A(i)), A), `A${i + 1}`).toBeLessThan(tol);
        expect(relative(ev(s.pseudoInertia(i)), J[i]!), `J${i + 1}`).toBeLessThan(tol);
        for (let j = 0; j <= i; j++) {
          // round-off of the differences: relative to the transform's size, not U's
          const scale = Math.max(1, ...T[i]!.flat().map(Math.abs));
          const e =
            relative(ev(s.U(i, j)!), Un[i]![j]!) * Math.max(1, ...Un[i]![j]!.flat().map(Math.abs));
          expect(e / scale, `U${i + 1}${j + 1}`).toBeLessThan(tol);
          for (let k = j; k <= i; k++) {
            // ∂U_ij/∂q_k: differences of U_ij (checked above) evaluated at shifted q
            const Uij = s.U(i, j)!;
            const dU = derivative(
              (q) => {
                const v = stateValues(d, { ...st, q });
                return Uij.map((row) => row.map((p) => p.evaluate(v)));
              },
              st.q,
              k,
            );
            const e2 = relative(ev(s.U2(i, j, k)!), dU) * Math.max(1, ...dU.flat().map(Math.abs));
            expect(e2 / scale, `U${i + 1}${j + 1}${k + 1}`).toBeLessThan(tol);
          }
        }
      }
      // the terms of the sums: numeric traces of the U (checked above) with the numeric J
      const Uv = (p: number, k: number): M4 => ev(s.U(p, k)!);
      const U2v = (p: number, k: number, m: number): M4 => {
        const u = s.U2(p, Math.min(k, m), Math.max(k, m));
        return u ? ev(u) : [0, 1, 2, 3].map(() => [0, 0, 0, 0]);
      };
      const ne = newtonEulerDynamics(nr, st.q, st.qd, st.qdd);
      const close = (x: number, ref: number, scale: number, what: string) =>
        expect(Math.abs(x - ref) / Math.max(1, scale), what).toBeLessThan(tol);
      const Ms = Math.max(...ne.M.flat().map(Math.abs));
      for (let i = 0; i < n; i++) {
        for (let k = 0; k < n; k++) {
          const D = s.D(i, k);
          for (const t of D.terms)
            close(
              t.entry.evaluate(values),
              trace(mul(mul(Uv(t.p, k), J[t.p]!), transpose(Uv(t.p, i)))),
              Ms,
              `D${i + 1}${k + 1} term p = ${t.p + 1}`,
            );
          close(D.total.evaluate(values), ne.M[i]![k]!, Ms, `D${i + 1}${k + 1}`);
          for (let m = 0; m < n; m++)
            for (const t of s.H(i, k, m).terms)
              close(
                t.entry.evaluate(values),
                trace(mul(mul(U2v(t.p, k, m), J[t.p]!), transpose(Uv(t.p, i)))),
                Ms,
                `H${i + 1}${k + 1}${m + 1} term p = ${t.p + 1}`,
              );
        }
        const G = s.G(i);
        const g = d.robot.gravity.map((x) => x.evaluate(values));
        const Gs = Math.max(...ne.G.map(Math.abs));
        for (const t of G.terms) {
          const l = nr.links[t.p]!;
          const r4 = [...l.com, 1];
          const Ur = Uv(t.p, i).map((row) => row.reduce((a, x, c) => a + x * r4[c]!, 0));
          const ref = -l.mass * (g[0]! * Ur[0]! + g[1]! * Ur[1]! + g[2]! * Ur[2]!);
          close(t.entry.evaluate(values), ref, Gs, `G${i + 1} term p = ${t.p + 1}`);
        }
        close(G.total.evaluate(values), ne.G[i]!, Gs, `G${i + 1}`);
        const ts = Math.max(...ne.tau.map(Math.abs));
        close(d.tau[i]!.evaluate(values), ne.tau[i]!, ts, `F${i + 1}`);
        // the Newton-Euler route's ω_i and v̇_i from the kinematics: ω× = Rᵀ Ṙ and
        // v̇_i = Rᵀ (p̈_i − g), with Ṙ, p̈ from the U_ij and U_ijk (checked above)
        const steps = nes[i]!;
        const R = T[i]!.slice(0, 3).map((row) => row.slice(0, 3));
        const dT = T[i]!.map((row) => row.map(() => 0));
        const ddT = T[i]!.map((row) => row.map(() => 0));
        for (let j = 0; j <= i; j++) {
          const Uj = Uv(i, j);
          dT.forEach((row, a) => row.forEach((_, b) => (row[b]! += Uj[a]![b]! * st.qd[j]!)));
          ddT.forEach((row, a) => row.forEach((_, b) => (row[b]! += Uj[a]![b]! * st.qdd[j]!)));
          for (let k = 0; k <= i; k++) {
            const U2 = U2v(i, j, k);
            ddT.forEach((row, a) =>
              row.forEach((_, b) => (row[b]! += U2[a]![b]! * st.qd[j]! * st.qd[k]!)),
            );
          }
        }
        const W = mul(
          transpose(R),
          dT.slice(0, 3).map((row) => row.slice(0, 3)),
        );
        const w = [W[2]![1]!, W[0]![2]!, W[1]![0]!];
        const ws = Math.max(1, ...w.map(Math.abs));
        steps.w.forEach((x, a) => close(x.evaluate(values), w[a]!, ws, `w${i + 1}`));
        const acc = [0, 1, 2].map((a) => ddT[a]![3]! - g[a]!);
        const dv = [0, 1, 2].map((a) => R.reduce((t, row, k) => t + row[a]! * acc[k]!, 0));
        const vs = Math.max(1, ...dv.map(Math.abs));
        steps.dv.forEach((x, a) => close(x.evaluate(values), dv[a]!, vs, `dv${i + 1}`));
      }
    }
  });
});
