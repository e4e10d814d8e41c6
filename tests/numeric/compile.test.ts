import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import { derive, type Derivation } from '../../src/dynamics/derive';
import { instantiate, type CompiledDynamics } from '../../src/numeric/compiled-dynamics';
import { compileDynamics } from '../../src/numeric/dynamics-spec';
import { simulationSpec } from '../../src/codegen/simulation-spec';
import { evaluateDerivation } from '../../src/numeric/evaluate-derivation';
import { newtonEulerDynamics } from '../../src/numeric/newton-euler';
import { numericRobot } from '../../src/numeric/numeric-robot';
import { stateValues } from '../../src/numeric/state-values';
import { parseRobotOrThrow } from '../../src/robot/parse';
import { rng } from '../helpers/random';
import { randomRobot, randomState } from '../helpers/random-robot';

const EX = join(__dirname, '../../examples');

/** The compiled D, C q̇, G at a state against exact evaluation of the derivation, to 1e-12. */
function expectMatchesExact(
  c: CompiledDynamics,
  d: Derivation,
  s: { q: number[]; qd: number[]; qdd: number[] },
): void {
  const n = d.n;
  const [D, Cqd, G] = [new Float64Array(n * n), new Float64Array(n), new Float64Array(n)];
  c.evaluate(s.q, s.qd, D, Cqd, G);
  const ref = evaluateDerivation(d, s);
  const scale = Math.max(
    1,
    ...ref.M.flat().map(Math.abs),
    ...ref.G.map(Math.abs),
    ...ref.Cqd.map(Math.abs),
  );
  ref.G.forEach((g, i) => expect(Math.abs(G[i]! - g)).toBeLessThan(1e-12 * scale));
  ref.Cqd.forEach((x, i) => expect(Math.abs(Cqd[i]! - x)).toBeLessThan(1e-12 * scale));
  ref.M.flat().forEach((x, k) => expect(Math.abs(D[k]! - x)).toBeLessThan(1e-12 * scale));
  // G alone, and the energies ½ q̇ᵀ D q̇ and V
  const G2 = new Float64Array(n);
  c.gravity(s.q, G2);
  ref.G.forEach((g, i) => expect(Math.abs(G2[i]! - g)).toBeLessThan(1e-12 * scale));
  const e = c.energy(s.q, s.qd);
  const kinetic = ref.M.reduce(
    (sum, row, i) => sum + 0.5 * s.qd[i]! * row.reduce((r, x, k) => r + x * s.qd[k]!, 0),
    0,
  );
  const V = d.V.evaluate(stateValues(d, s));
  expect(Math.abs(e.kinetic - kinetic)).toBeLessThan(1e-12 * Math.max(1, Math.abs(kinetic)));
  expect(Math.abs(e.potential - V)).toBeLessThan(1e-12 * Math.max(1, Math.abs(V)));
}

describe('compiled dynamics for simulation (numbers substituted first)', () => {
  for (const f of ['puma560-symbolic.json', 'panda7-symbolic.json', 'stanford-1988.json']) {
    it(`${f}: agrees with exact evaluation of the symbolic equations to 1e-12`, () => {
      const model = parseRobotOrThrow(JSON.parse(readFileSync(join(EX, f), 'utf8')));
      const d = derive(model);
      const c = instantiate(simulationSpec(model));
      const r = rng(9);
      for (let t = 0; t < 3; t++) expectMatchesExact(c, d, randomState(r, d.n));
    });
  }
});

describe('compiled dynamics', () => {
  const models = [
    ...['puma560.json', 'stanford-1988.json', 'scara.json', 'panda7-symbolic.json'].map((f) =>
      parseRobotOrThrow(JSON.parse(readFileSync(join(EX, f), 'utf8'))),
    ),
    parseRobotOrThrow(
      randomRobot(rng(77), { n: 4, symbolic: 0.5, convention: 'modified', inertiaFrame: 'origin' }),
    ),
  ];
  for (const model of models) {
    for (const interpret of [false, true]) {
      it(`${model.name} (${interpret ? 'interpreter' : 'generated code'}) agrees with exact evaluation to 1e-12`, () => {
        const d = derive(model);
        const c = compileDynamics(d, { interpret });
        expect(c.generated).toBe(!interpret);
        const r = rng(3);
        const n = d.n;
        for (let t = 0; t < 3; t++) {
          const s = randomState(r, n);
          expectMatchesExact(c, d, s);
          // forward dynamics inverts Newton-Euler: τ(q, q̇, q̈) → q̈
          const nr = numericRobot(model);
          const tau = newtonEulerDynamics(nr, s.q, s.qd, s.qdd).tau;
          const qdd = new Float64Array(n);
          c.forward(s.q, s.qd, tau, qdd);
          for (let i = 0; i < n; i++)
            expect(Math.abs(qdd[i]! - s.qdd[i]!)).toBeLessThan(1e-8 * (1 + Math.abs(s.qdd[i]!)));
        }
      });
    }
  }
});
