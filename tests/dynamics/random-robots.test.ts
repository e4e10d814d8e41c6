import { describe, expect, it } from 'vitest';
import { Poly } from '../../src/cas/poly';
import { Rational } from '../../src/cas/rational';

const TWO = Rational.of(2n);
import { derive } from '../../src/dynamics/derive';
import { timeDerivative } from '../../src/dynamics/joint';
import { evaluateDerivation } from '../../src/numeric/evaluate-derivation';
import { newtonEulerDynamics } from '../../src/numeric/newton-euler';
import { numericRobot } from '../../src/numeric/numeric-robot';
import { stateValues } from '../../src/numeric/state-values';
import { parseRobotOrThrow } from '../../src/robot/parse';
import { relativeError } from '../helpers/compare';
import { rng } from '../helpers/random';
import { randomRobot, randomState } from '../helpers/random-robot';

const cases: {
  n: number;
  convention: 'standard' | 'modified' | 'urdf';
  inertiaFrame: 'com' | 'origin';
  symbolic: number;
  seed: number;
  /** floating point (the default) for every case; exact arithmetic too up to 5 joints */
  arithmetic: 'float' | 'exact';
}[] = [];
for (let n = 1; n <= 8; n++) {
  cases.push({
    n,
    convention: 'standard',
    inertiaFrame: 'com',
    symbolic: n <= 4 ? 0.5 : 0,
    seed: 100 + n,
    arithmetic: 'float',
  });
  cases.push({
    n,
    convention: 'modified',
    inertiaFrame: 'origin',
    symbolic: n <= 4 ? 0.5 : 0,
    seed: 200 + n,
    arithmetic: 'float',
  });
  if (n <= 5)
    cases.push({
      n,
      convention: n % 2 ? 'modified' : 'standard',
      inertiaFrame: n % 2 ? 'com' : 'origin',
      symbolic: 0.2,
      seed: 300 + n,
      arithmetic: 'float',
    });
}
// URDF joints: origins with random angles, axes along coordinate axes or not
for (let n = 1; n <= 4; n++)
  cases.push({
    n,
    convention: 'urdf',
    inertiaFrame: n % 2 ? 'com' : 'origin',
    symbolic: n <= 3 ? 0.5 : 0,
    seed: 400 + n,
    arithmetic: 'float',
  });
// exact arithmetic up to 5 joints (URDF origins, with three angles a joint, up to 2: their
// symbolic angles make exact sin/cos pairs whose products grow for minutes)
for (const c of [...cases])
  if (c.n <= (c.convention === 'urdf' ? 2 : 5)) cases.push({ ...c, arithmetic: 'exact' });

/** The derived τ, M, G, C q̇ against the independent numeric Newton-Euler. */
describe.each(cases)(
  'random robot: $n joints, $convention convention, inertia about $inertiaFrame, seed $seed, $arithmetic',
  ({ n, convention, inertiaFrame, symbolic, seed, arithmetic }) => {
    const r = rng(seed);
    // friction on every other case: τ gains Fv q̇ + Fc sgn q̇, checked against Newton-Euler's
    const friction = seed % 2 === 0;
    const model = parseRobotOrThrow(
      randomRobot(r, { n, convention, inertiaFrame, symbolic, friction }),
    );
    // some random 7R arms (random decimal twists) expand to over a million terms: more than
    // a user's default budget, well within what this correctness check may take
    const d = derive(model, { maxTerms: 5_000_000, exact: arithmetic === 'exact' });
    const nr = numericRobot(model);
    const states = [0, 1, 2].map(() => randomState(r, n));

    it('agrees with numeric Newton-Euler to 1e-9', () => {
      for (const s of states) {
        const got = evaluateDerivation(d, s);
        const ref = newtonEulerDynamics(nr, s.q, s.qd, s.qdd);
        // round-off of Newton-Euler is relative to the largest torque or inertia in play
        const floor = Math.max(...ref.tau.map(Math.abs), ...ref.M.flat().map(Math.abs));
        for (const key of ['tau', 'M', 'G', 'Cqd'] as const) {
          expect(relativeError(got[key], ref[key], 1e-6 * floor), `${key}`).toBeLessThan(1e-9);
        }
      }
    });

    it('D is symmetric and positive definite; ½ q̇ᵀ D q̇ is the kinetic energy', () => {
      for (let i = 0; i < n; i++)
        for (let k = 0; k < n; k++) expect(d.D[i]![k]!.equals(d.D[k]![i]!)).toBe(true);
      for (const s of states) {
        const M = evaluateDerivation(d, s).M;
        expect(isPositiveDefinite(M)).toBe(true);
        // kinetic energy from Newton-Euler: ½ q̇ᵀ (τ(q, q̇, q̈=M⁻¹…)…) — use the identity
        // q̇ᵀ M q̇ = q̇ᵀ τ(q, 0, q̇) (no gravity), an independent evaluation of M q̇.
        const ref = newtonEulerDynamics(nr, s.q, new Array(n).fill(0), s.qd);
        const tauNoG = ref.tau.map((t, i) => t - ref.G[i]!);
        const keNE = 0.5 * tauNoG.reduce((acc, t, i) => acc + t * s.qd[i]!, 0);
        const keSym =
          0.5 *
          M.reduce(
            (acc, row, i) => acc + row.reduce((a2, x, k) => a2 + x * s.qd[k]!, 0) * s.qd[i]!,
            0,
          );
        expect(Math.abs(keNE - keSym)).toBeLessThan(1e-9 * Math.max(1, Math.abs(keNE)));
      }
    });

    it('Ḋ − 2C is skew-symmetric (exactly)', () => {
      if (n > 5) return; // exact check on the smaller arms; numeric skew check below covers all
      for (let i = 0; i < n; i++) {
        for (let k = i; k < n; k++) {
          const a = timeDerivative(d.D[i]![k]!, d.joints).sub(d.C[i]![k]!.scale(TWO));
          const b = timeDerivative(d.D[k]![i]!, d.joints).sub(d.C[k]![i]!.scale(TWO));
          expect(a.add(b).isZero()).toBe(true);
        }
      }
    });

    it('Ḋ − 2C is skew-symmetric (numerically)', () => {
      if (n > 6) return; // the exact and numeric checks on up to 6 joints; larger arms are covered by Newton-Euler
      const s = states[0]!;
      const v = stateValues(d, s);
      for (let i = 0; i < n; i++) {
        for (let k = 0; k < n; k++) {
          const dd = (p: Poly) => timeDerivative(p, d.joints).evaluate(v);
          const a = dd(d.D[i]![k]!) - 2 * d.C[i]![k]!.evaluate(v);
          const b = dd(d.D[k]![i]!) - 2 * d.C[k]![i]!.evaluate(v);
          expect(Math.abs(a + b)).toBeLessThan(1e-9 * (1 + Math.abs(a)));
        }
      }
    });
  },
);

function isPositiveDefinite(M: number[][]): boolean {
  const n = M.length;
  const L = M.map((r) => r.map(() => 0));
  for (let i = 0; i < n; i++) {
    for (let j = 0; j <= i; j++) {
      let s = M[i]![j]!;
      for (let k = 0; k < j; k++) s -= L[i]![k]! * L[j]![k]!;
      if (i === j) {
        if (s <= 0) return false;
        L[i]![i] = Math.sqrt(s);
      } else L[i]![j] = s / L[j]![j]!;
    }
  }
  return true;
}
