/**
 * Identification: the regressor and the base parameters, exactly and against independent
 * routes; the fit from synthetic logs.
 *
 * - Y π = τ structurally (polynomial identity) for every example and random robots (R/P
 *   mixes, both DH conventions, both inertia frames, with and without friction);
 * - Y_b β = τ structurally, β the base parameters as expressions of π;
 * - the closed-form Y agrees with the numeric Newton-Euler regressor (an independent
 *   route) at random states, and Y_b β with the numeric Newton-Euler τ of the robot's own
 *   numbers, to 1e-9;
 * - the number of base parameters equals the rank of the numeric regressor Y (all standard
 *   parameters) stacked over random states;
 * - PUMA 560 and Stanford arm: the count and the grouped parameters of Khalil's rules;
 * - the fit recovers β from noise-free logs to 1e-6, and within the reported deviations
 *   from noisy ones.
 */
import { fixedBaseExamples } from '../helpers/paths';
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import { Poly } from '../../src/cas/poly';
import { paramVar } from '../../src/cas/variables';
import { baseParameters, baseTorques, baseValues } from '../../src/identification/base-params';
import { regressorEvaluator } from '../../src/identification/evaluate';
import { excitationLog } from '../../src/identification/excitation';
import { fitBaseParameters } from '../../src/identification/fit';
import {
  householderQR,
  matrix,
  normalizeColumns,
  rankOf,
} from '../../src/identification/linear-algebra';
import { LogError, formatLog, parseLog } from '../../src/identification/log-csv';
import { numericRegressor } from '../../src/identification/numeric-regressor';
import { identificationModel, standardValues } from '../../src/identification/standard-params';
import { hasGenericAngles } from '../../src/robot/generic-geometry';
import { newtonEulerDynamics } from '../../src/numeric/newton-euler';
import { numericRobot } from '../../src/numeric/numeric-robot';
import { stateValues } from '../../src/numeric/state-values';
import { parseRobotOrThrow } from '../../src/robot/parse';
import type { RobotModel } from '../../src/robot/types';
import { relativeError } from '../helpers/compare';
import { rng, seededStates } from '../helpers/random';
import { randomRobot } from '../helpers/random-robot';

const EX = join(__dirname, '..', '..', 'examples');
const load = (f: string) => parseRobotOrThrow(JSON.parse(readFileSync(join(EX, f), 'utf8')));

const CASES: { id: string; robot: RobotModel; friction: boolean }[] = [
  // every example: DH frames, the urdf convention's joint frames, the two-branch tree
  ...fixedBaseExamples()
    .filter((f) => f.endsWith('.json'))
    .map((f) => ({ id: f, robot: load(f), friction: f === 'scara.json' })),
  // trees (issue 21), in each convention
  ...(['standard', 'modified', 'urdf'] as const).map((convention, k) => ({
    id: `random tree ${k}: ${4 + k} joints, ${convention}`,
    robot: parseRobotOrThrow(
      randomRobot(rng(4300 + k), { n: 4 + k, convention, friction: k === 1, tree: true }),
    ),
    friction: k === 1,
  })),
  ...Array.from({ length: 8 }, (_, k) => {
    const n = 2 + (k % 4);
    return {
      id: `random ${k}: ${n} joints`,
      robot: parseRobotOrThrow(
        randomRobot(rng(4100 + k), {
          n,
          convention: k % 2 === 0 ? 'standard' : 'modified',
          inertiaFrame: k % 4 < 2 ? 'com' : 'origin',
          symbolic: k % 3 === 0 ? 0 : 0.5,
          friction: k % 2 === 1,
        }),
      ),
      friction: k % 2 === 1,
    };
  }),
];

/** twists or offsets that are not quarter turns: their sines are variables of the ring */
const symbolicAngles = hasGenericAngles;

describe('identification of a urdf-convention robot', () => {
  it('finds as many base parameters as the same arm in modified DH', () => {
    const urdf = baseParameters(identificationModel(load('ur5-urdf-joints.json')));
    const dh = baseParameters(identificationModel(load('ur5.json')));
    expect(urdf.base.length).toBe(dh.base.length);
  });
});

describe.each(CASES)('identification: $id', ({ robot, friction }) => {
  const idm = identificationModel(robot, { friction });
  const b = baseParameters(idm);
  const n = robot.links.length;

  it('Y π = τ and Y_b β = τ, structurally (the closed-form route)', () => {
    if (!b.derivation) {
      // a numeric geometry: the numeric route, no closed form (checked numerically below)
      expect(idm.robot.model.symbols).toEqual([]);
      return;
    }
    const tau = b.derivation.tau;
    b.Y.forEach((row, i) => {
      const back = Poly.sum(row.map((y, k) => y.mul(Poly.variable(idm.params[k]!.variable))));
      expect(back.equals(tau[i]!)).toBe(true);
    });
    // a dependency through sin/cos of a symbolic twist is regrouped numerically, at the
    // robot's numbers, with a note (README): then Y_b β = τ holds at those numbers (the
    // next test), not as polynomials
    if (!b.notes.some((x) => x.includes('found numerically')))
      baseTorques(b).forEach((t, i) => expect(t.equals(tau[i]!)).toBe(true));
    if (!symbolicAngles(robot)) expect(b.notes).toEqual([]);
  });

  it('the closed-form Y agrees with the numeric Newton-Euler regressor; Y_b β with Newton-Euler τ', () => {
    const reg = numericRegressor(idm);
    const std = standardValues(idm)!;
    const beta = baseValues(b, std);
    const ev = regressorEvaluator(b);
    const nr = numericRobot(robot);
    const Yn = new Float64Array(n * reg.P);
    const Yb = new Float64Array(n * ev.B);
    for (const s of seededStates(n, 3, 11)) {
      reg.evaluate(s.q, s.qd, s.qdd, Yn);
      if (b.derivation) {
        const v = stateValues(b.derivation, s);
        const closed = b.Y.flat().map((p) => p.evaluate(v));
        expect(relativeError(Array.from(Yn), closed, 1e-6)).toBeLessThan(1e-9);
      }
      ev.evaluate(s, Yb);
      const tau = Array.from({ length: n }, (_, i) =>
        beta.reduce((acc, x, k) => acc + Yb[i * ev.B + k]! * x, 0),
      );
      const ne = newtonEulerDynamics(nr, s.q, s.qd, s.qdd).tau;
      expect(relativeError(tau, ne, 1e-6 * Math.max(1, ...ne.map(Math.abs)))).toBeLessThan(1e-9);
    }
  });

  it('as many base parameters as the rank of the numeric Y over random states', () => {
    const reg = numericRegressor(idm);
    const P = reg.P;
    const states = seededStates(n, Math.ceil((3 * P) / n) + 10, 23);
    const W = matrix(states.length * n, P);
    const row = new Float64Array(n * P);
    states.forEach((s, k) => {
      reg.evaluate(s.q, s.qd, s.qdd, row);
      W.data.set(row, k * n * P);
    });
    // columns to unit norm; a column of round-off only (a parameter that acts on nothing,
    // ~1e-16 from Newton-Euler's cancellations) is zero, not noise scaled up to 1
    normalizeColumns(W, 1e-10);
    const rank = rankOf(householderQR(W, true), P);
    // what the exact rules cannot reduce is reduced numerically: always a basis
    expect(b.base.length).toBe(rank);
  });
});

describe('the base parameters of known arms', () => {
  it("PUMA 560: 36 inertial base parameters, Khalil's set, Ia2 with ZZ2 and Ia1 with ZZ1", () => {
    const b = baseParameters(identificationModel(load('puma560-symbolic.json')));
    const names = b.base.map((x) => x.name);
    expect(names).toEqual(
      'ZZ1R XX2R XY2 XZ2R YZ2 ZZ2R MX2R MY2 XX3R XY3R XZ3 YZ3 ZZ3R MX3R MY3R Ia3 XX4R XY4 XZ4 YZ4 ZZ4R MX4 MY4R Ia4 XX5R XY5 XZ5 YZ5 ZZ5R MX5 MY5R Ia5 XX6R XY6 XZ6 YZ6 ZZ6 MX6 MY6 Ia6'.split(
        ' ',
      ),
    );
    expect(names.filter((x) => !x.startsWith('Ia'))).toHaveLength(36);
    // Khalil's rule behind joint 3: the masses beyond act at a2 along x2
    const mx2 = b.base.find((x) => x.name === 'MX2R')!.expression;
    const v = (s: string) => Poly.variable(paramVar(s));
    const expected = ['M3', 'M4', 'M5', 'M6']
      .map((m) => v(m).mul(v('a2')))
      .reduce((a, x) => a.add(x), v('MX2'));
    expect(mx2.equals(expected)).toBe(true);
  });

  it('Stanford arm (6 joints): its base parameters, the prismatic joint 3 keeping M3R and MZ3R', () => {
    const b = baseParameters(identificationModel(load('stanford6-symbolic.json')));
    const names = b.base.map((x) => x.name);
    expect(names).toContain('M3R');
    expect(names).toContain('MZ3R');
    expect(names.filter((x) => !x.startsWith('Ia'))).toHaveLength(33);
  });
});

describe('the fit', () => {
  for (const [file, samples] of [
    ['puma560.json', 1500],
    ['panda.json', 1500],
  ] as const) {
    it(`${file}: β from a noise-free log to 1e-6; from a noisy one within the reported deviations`, () => {
      const robot = load(file);
      const idm = identificationModel(robot, { friction: true });
      const b = baseParameters(idm);
      const truth = baseValues(b, standardValues(idm)!);
      const scale = Math.max(...truth.map(Math.abs));
      const nr = numericRobot(robot);
      const clean = fitBaseParameters(
        b,
        excitationLog(nr, { samples, dt: 0.01, noise: 0, seed: 3 }),
      );
      clean.params.forEach((p, k) =>
        expect(Math.abs(p.value - truth[k]!), p.name).toBeLessThan(
          1e-6 * Math.max(Math.abs(truth[k]!), 1e-3 * scale),
        ),
      );
      const noisy = fitBaseParameters(
        b,
        excitationLog(nr, { samples, dt: 0.01, noise: 0.05, seed: 4 }),
      );
      noisy.params.forEach((p, k) =>
        expect(Math.abs(p.value - truth[k]!), p.name).toBeLessThan(4.5 * p.sd),
      );
      expect(noisy.rms.every((r) => Math.abs(r - 0.05) < 0.01)).toBe(true);
      expect(noisy.condition).toBeGreaterThan(1);
    });
  }

  it('the CSV log: what formatLog writes parseLog reads; bad rows name line and column', () => {
    const rows = [{ t: 0, q: [1, 2], qd: [3, 4], qdd: [5, 6], tau: [7, 8] }];
    expect(parseLog(formatLog(2, rows), 2)).toEqual([
      { q: [1, 2], qd: [3, 4], qdd: [5, 6], tau: [7, 8] },
    ]);
    expect(() => parseLog('q1,qd1,qdd1\n1,2,3\n', 1)).toThrow(/no column "tau1"/);
    expect(() => parseLog('q1,qd1,qdd1,tau1\n1,2,x,3\n', 1)).toThrow(
      /line 2, column "qdd1": not a number/,
    );
    expect(() => parseLog('', 1)).toThrow(LogError);
  });
});
