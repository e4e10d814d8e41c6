/**
 * The closed form in the absolute angles of chains of parallel axes (absolute-angles.ts):
 * D, the Christoffel symbols, G and τ mapped back to q are structurally the polynomials the
 * joint-coordinate route gives (exact arithmetic), agree with Newton-Euler in floating
 * point, and the printed form in φ stays small where q's grows as n⁵.
 */
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import { TermBudgetExceeded } from '../../src/cas/term-budget';
import { expandAngleSums } from '../../src/cas/angle-sums';
import { expandDisplay, factorForDisplay } from '../../src/cas/factor';
import { derivationSize, derive } from '../../src/dynamics/derive';
import { buildReport } from '../../src/dynamics/report';
import { textReport } from '../../src/dynamics/text-report';
import { latexDocument } from '../../src/dynamics/latex-document';
import { evaluateDerivation } from '../../src/numeric/evaluate-derivation';
import { newtonEulerDynamics } from '../../src/numeric/newton-euler';
import { numericRobot } from '../../src/numeric/numeric-robot';
import { stateValues } from '../../src/numeric/state-values';
import { parseRobotOrThrow } from '../../src/robot/parse';
import type { RobotModel } from '../../src/robot/types';
import { relativeError } from '../helpers/compare';
import { expectSameClosedForm } from '../helpers/same-derivation';
import { EXAMPLES_DIR, fixedBaseExamples } from '../helpers/paths';
import { planarArm } from '../helpers/planar-arm';
import { rng } from '../helpers/random';
import { randomRobot, randomState } from '../helpers/random-robot';

/**
 * A random robot whose joints `from` … `to` (0-based) make a chain of parallel revolute
 * axes: revolute, no twist between them, no θ offset after the first.
 */
function chainedRobot(seed: number, n: number, from: number, to: number, convention: string) {
  const doc = randomRobot(rng(seed), {
    n,
    convention: convention as 'standard' | 'modified',
    inertiaFrame: seed % 2 ? 'com' : 'origin',
    symbolic: 0.5,
    friction: seed % 3 === 0,
  }) as { links: Record<string, unknown>[] };
  for (let i = from; i <= to; i++) {
    const l = doc.links[i]!;
    l.type = 'R';
    // the first may turn by quarter turns, no other offset
    l.theta = i === from && seed % 3 === 1 ? 'pi/2' : 0;
    // the twist between axes i − 1 and i: standard DH carries it on row i − 1
    if (i > from) doc.links[convention === 'standard' ? i - 1 : i]!.alpha = 0;
  }
  return parseRobotOrThrow(doc);
}

const exampleModels = fixedBaseExamples()
  .filter((f) => f.endsWith('.json'))
  .map(
    (f) => [f, parseRobotOrThrow(JSON.parse(readFileSync(join(EXAMPLES_DIR, f), 'utf8')))] as const,
  );

describe('absolute angles = joint coordinates, structurally (exact arithmetic)', () => {
  for (const [file, model] of exampleModels) {
    if (model.links.length > 7) continue;
    it(`examples/${file}`, () => {
      const a = derive(model, { exact: true, coordinates: 'absolute' });
      const b = derive(model, { exact: true, coordinates: 'joint' });
      expect(b.absolute).toBeUndefined();
      expectSameClosedForm(a, b);
    });
  }
  for (let seed = 1; seed <= 10; seed++) {
    const n = 3 + (seed % 4);
    const from = seed % 2;
    const to = Math.min(n - 1, from + 2 + (seed % 3));
    const convention = seed % 2 ? 'standard' : 'modified';
    it(`random ${n}-joint robot, ${convention} DH, chain of joints ${from + 1}-${to + 1} (seed ${seed})`, () => {
      const model = chainedRobot(seed, n, from, to, convention);
      const a = derive(model, { exact: true, coordinates: 'absolute' });
      expect(a.absolute?.chain[to]).toEqual(
        Array.from({ length: to - from + 1 }, (_, k) => from + k),
      );
      expectSameClosedForm(a, derive(model, { exact: true, coordinates: 'joint' }));
    });
  }
  it('two chains, broken by a twist, with friction and actuator inertias', () => {
    const doc = planarArm(7) as { links: Record<string, unknown>[] };
    doc.links[2]!.alpha = 'pi/2'; // standard DH: the twist between axes 3 and 4
    doc.links.forEach((l, i) => {
      l.Ia = `Ia${i + 1}`;
      l.friction = { viscous: `Fv${i + 1}` };
    });
    const values = (doc as unknown as { values: Record<string, number> }).values;
    for (let i = 1; i <= 7; i++) Object.assign(values, { [`Ia${i}`]: 0.01, [`Fv${i}`]: 0.1 });
    const model = parseRobotOrThrow(doc);
    const a = derive(model, { exact: true });
    expect(a.absolute?.chain).toEqual([
      [0],
      [0, 1],
      [0, 1, 2],
      [3],
      [3, 4],
      [3, 4, 5],
      [3, 4, 5, 6],
    ]);
    expectSameClosedForm(a, derive(model, { exact: true, coordinates: 'joint' }));
    expect(buildReport(a).tau[2]!.text).toBe('tauphi3 + Fv3*qd3');
  });
  it('planar arms of 3 to 7 links, as `auto` derives them', () => {
    for (let n = 3; n <= 7; n++) {
      const model = parseRobotOrThrow(planarArm(n));
      const a = derive(model, { exact: true });
      expect(a.absolute !== undefined, `${n} links`).toBe(n >= 4);
      expectSameClosedForm(
        derive(model, { exact: true, coordinates: 'absolute' }),
        derive(model, { exact: true, coordinates: 'joint' }),
      );
    }
  });
});

describe('in floating point, against Newton-Euler', () => {
  const check = (model: RobotModel, seed: number) => {
    const d = derive(model, { coordinates: 'absolute' });
    expect(d.absolute).toBeDefined();
    const nr = numericRobot(model);
    const r = rng(seed);
    for (let k = 0; k < 3; k++) {
      const s = randomState(r, d.n);
      const got = evaluateDerivation(d, s);
      const ref = newtonEulerDynamics(nr, s.q, s.qd, s.qdd);
      const floor = Math.max(...ref.tau.map(Math.abs), ...ref.M.flat().map(Math.abs));
      for (const key of ['tau', 'M', 'G', 'Cqd'] as const)
        expect(relativeError(got[key], ref[key], 1e-6 * floor), key).toBeLessThan(1e-9);
      // evaluateDerivation maps φ's numbers; the q form built from it gives the same
      const v = stateValues(d, s);
      const inQ = {
        tau: d.tau.map((p) => p.evaluate(v)),
        M: d.D.map((row) => row.map((p) => p.evaluate(v))),
        G: d.G.map((p) => p.evaluate(v)),
        Cqd: d.Cqd.map((p) => p.evaluate(v)),
      };
      for (const key of ['tau', 'M', 'G', 'Cqd'] as const)
        expect(relativeError(got[key], inQ[key], 1e-6 * floor), key).toBeLessThan(1e-12);
    }
  };
  for (let seed = 11; seed <= 16; seed++) {
    const n = 4 + (seed % 4);
    const convention = seed % 2 ? 'standard' : 'modified';
    it(`random ${n}-joint robot with a chain, ${convention} DH (seed ${seed})`, () =>
      check(chainedRobot(seed, n, 1, n - 1, convention), seed));
  }
  it('a planar 9R arm with its numbers', () => check(parseRobotOrThrow(planarArm(9)), 9));
  for (const [file, model] of exampleModels)
    if (model.links.length <= 7)
      it(`examples/${file}`, () => {
        if (derive(model, { coordinates: 'absolute' }).absolute) check(model, 3);
      });
});

describe('the coordinates chosen', () => {
  const pick = (file: string, coordinates?: 'auto' | 'joint' | 'absolute') =>
    derive(exampleModels.find(([f]) => f === file)![1], coordinates ? { coordinates } : {})
      .absolute;
  it('auto: joint coordinates for two or three parallel axes (PUMA, UR5, SCARA)', () => {
    for (const f of ['puma560-symbolic.json', 'ur5.json', 'scara.json', 'planar-3r.json'])
      expect(pick(f), f).toBeUndefined();
    expect(derive(parseRobotOrThrow(planarArm(4))).absolute?.chain[3]).toEqual([0, 1, 2, 3]);
  });
  it('absolute and joint on request; the paper route stays in q', () => {
    expect(pick('puma560-symbolic.json', 'absolute')?.chain).toEqual([
      [0],
      [1],
      [1, 2],
      [3],
      [4],
      [5],
    ]);
    expect(pick('panda7-symbolic.json', 'absolute')).toBeUndefined(); // no parallel axes
    const planar = parseRobotOrThrow(planarArm(5));
    expect(derive(planar, { coordinates: 'joint' }).absolute).toBeUndefined();
    expect(derive(planar, { method: 'lagrange-euler' }).absolute).toBeUndefined();
  });
});

describe('the printed form in absolute angles', () => {
  it('prints D, c and G of φ, τ^φ in φ̈ and φ̇, and τ as sums of τ^φ', () => {
    const d = derive(parseRobotOrThrow(planarArm(4)), { exact: true });
    const r = buildReport(d);
    expect(r.coordinates?.angles.map((a) => a.text)).toEqual([
      'q1',
      'q1 + q2',
      'q1 + q2 + q3',
      'q1 + q2 + q3 + q4',
    ]);
    expect(r.tau.map((t) => t.text)).toEqual([
      'tauphi1 + tauphi2 + tauphi3 + tauphi4',
      'tauphi2 + tauphi3 + tauphi4',
      'tauphi3 + tauphi4',
      'tauphi4',
    ]);
    // D_φ,34 = l3 m4 (l4 − r4) cos(φ4 − φ3), printed in the relative angle q4
    expect(r.D[2]![3]!.text).toBe('l3*m4*C4*(l4 - r4)');
    expect(r.equations[3]!.text).toMatch(/\*phidd4 \+/);
    expect(r.equations[3]!.latex).toContain('\\ddot{\\varphi}_{4}');
    expect(r.C[0]![1]!.text).toMatch(/\*phid2$/);
    // each printed entry is its φ polynomial (the angles' differences shown as q_k again)
    const f = d.absolute!;
    for (const p of [...f.D.flat(), ...f.G, ...f.christoffel.flat(2)])
      expect(expandAngleSums(expandDisplay(factorForDisplay(p)), p.variables()).equals(p)).toBe(
        true,
      );
    const text = textReport(r);
    expect(text).toContain('## Absolute angles');
    expect(text).toContain('\nphi3 = q1 + q2 + q3\n');
    expect(text).toContain('tauphi4 = ');
    expect(text).toContain('## Inertia matrix D in phi');
    const tex = latexDocument(r);
    expect(tex).toContain('\\varphi_{4} = q_{1} + q_{2} + q_{3} + q_{4}}');
    expect(tex).toContain('D^{\\varphi}_{34}');
  });
  it('friction stays on the joints: τ_i = … + Fv_i q̇_i + Fc_i sgn(q̇_i)', () => {
    const doc = planarArm(4) as { links: Record<string, unknown>[] };
    doc.links[1]!.friction = { viscous: 'Fv2', coulomb: 'Fc2' };
    const r = buildReport(derive(parseRobotOrThrow(doc), { exact: true }));
    expect(r.tau[1]!.text).toBe('tauphi2 + tauphi3 + tauphi4 + Fv2*qd2 + Fc2*sign(qd2)');
    expect(r.equations[1]!.text).not.toContain('Fv2');
  });
  it('a planar 20R arm evaluates from φ without its q form, as Newton-Euler does', () => {
    const model = parseRobotOrThrow(planarArm(20));
    const d = derive(model);
    const s = randomState(rng(20), 20);
    const got = evaluateDerivation(d, s);
    const ref = newtonEulerDynamics(numericRobot(model), s.q, s.qd, s.qdd);
    const floor = Math.max(...ref.tau.map(Math.abs), ...ref.M.flat().map(Math.abs));
    for (const key of ['tau', 'M', 'G', 'Cqd'] as const)
      expect(relativeError(got[key], ref[key], 1e-6 * floor), key).toBeLessThan(1e-9);
  });
  it('a planar 20R arm: tens of thousands of terms in φ, its q form past the budget', () => {
    const d = derive(parseRobotOrThrow(planarArm(20)));
    expect(derivationSize(d)).toBeLessThan(30_000);
    expect(buildReport(d).D[0]![19]!.text).toMatch(
      /^l1\*m20\*cos\(q2 \+ .* \+ q20\)\*\(l20 - r20\)$/,
    );
    let error: unknown;
    try {
      void d.D;
    } catch (e) {
      error = e;
    }
    expect(error).toBeInstanceOf(TermBudgetExceeded);
    expect((error as TermBudgetExceeded).terms).toBeGreaterThan(1_000_000);
    expect((error as TermBudgetExceeded).advice?.cause).toMatch(/^A chain of 20 joints/);
  });
});
