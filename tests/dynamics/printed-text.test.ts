/**
 * What users copy is right: the printed plain text of every entry (factored, grouped,
 * short forms) is re-read by nerdamer and evaluated at random points, and must agree
 * with the canonical polynomial; the factored display forms re-expand to the same
 * polynomial exactly.
 */
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import {
  clearFactorMemo,
  expandDisplay,
  factorForDisplay,
  factorUnscaled,
} from '../../src/cas/factor';
import { expanded, toText } from '../../src/cas/display';
import { Rational } from '../../src/cas/rational';
import { evaluateText } from '../../src/cas/nerdamer-adapter';
import { expandAngleSums } from '../../src/cas/angle-sums';
import { Poly } from '../../src/cas/poly';
import { paramVar, varInfo } from '../../src/cas/variables';
import { Real } from '../../src/cas/real';
import { derive, type Derivation } from '../../src/dynamics/derive';
import { buildReport } from '../../src/dynamics/report';
import { stateValues } from '../../src/numeric/state-values';
import { parseRobotOrThrow } from '../../src/robot/parse';
import { importUrdf } from '../../src/urdf/urdf-import';
import { URDF_DIR } from '../helpers/paths';
import { rng } from '../helpers/random';
import { randomRobot, randomState } from '../helpers/random-robot';

const EX = join(__dirname, '../../examples');

/** The text-level values of every symbol at a state: S2 = sin q2, qd1, m1, … */
function textValues(d: Derivation, values: Float64Array, q: number[]): Record<string, number> {
  const out: Record<string, number> = {};
  for (const [k, v] of Object.entries(d.robot.model.values)) out[k] = v;
  d.joints.forEach((j, k) => {
    const i = k + 1;
    if (j.slots.sum) {
      // a joint of a chain of parallel axes: its variables are the absolute angle's; S_i in
      // print is still sin q_i (no offset in a chain)
      out[`S${i}`] = Math.sin(q[k]!);
      out[`C${i}`] = Math.cos(q[k]!);
    } else if (j.trig) {
      out[`S${i}`] = values[j.slots.sin]!;
      out[`C${i}`] = values[j.slots.cos]!;
    }
    out[`q${i}`] = q[k]!; // sin(q3 + th3) is left to nerdamer
    // angle sums of consecutive joints: C23 = cos(q2 + q3), S234 = sin(q2 + q3 + q4)
    let sum = 0;
    for (let j = k; j < d.n; j++) {
      sum += q[j]!;
      if (j > k) {
        const name = Array.from({ length: j - k + 1 }, (_, t) => k + 1 + t).join('');
        out[`C${name}`] = Math.cos(sum);
        out[`S${name}`] = Math.sin(sum);
      }
    }
    out[`qd${i}`] = values[j.slots.qd]!;
    out[`qdd${i}`] = values[j.slots.qdd]!;
  });
  return out;
}

function check(d: Derivation, seed: number) {
  const r = rng(seed);
  const report = buildReport(d);
  for (let trial = 0; trial < 2; trial++) {
    const state = randomState(r, d.n);
    const values = stateValues(d, state);
    const tv = textValues(d, values, state.q);
    const pairs: [string, Poly, string][] = [];
    for (let i = 0; i < d.n; i++) {
      pairs.push([`tau${i + 1} (equation)`, d.tau[i]!, report.equations[i]!.text]);
      pairs.push([`tau${i + 1}`, d.tau[i]!, report.tau[i]!.text]);
      pairs.push([`G${i + 1}`, d.G[i]!, report.G[i]!.text]);
      for (let k = 0; k < d.n; k++) {
        pairs.push([`D${i + 1}${k + 1}`, d.D[i]![k]!, report.D[i]![k]!.text]);
        pairs.push([`C${i + 1}${k + 1}`, d.C[i]![k]!, report.C[i]![k]!.text]);
      }
    }
    for (const [what, p, text] of pairs) {
      const exact = p.evaluate(values);
      const reread = evaluateText(text, tv);
      expect(Math.abs(reread - exact), `${what}: ${text}`).toBeLessThan(
        1e-9 * Math.max(1, Math.abs(exact)),
      );
    }
  }
}

describe('printed text re-read by nerdamer', () => {
  for (const file of [
    'stanford-1988.json',
    'planar-2r.json',
    'planar-3r.json',
    'scara.json',
    'cylindrical.json',
    'puma560.json',
  ]) {
    it(`examples/${file}`, () =>
      check(derive(parseRobotOrThrow(JSON.parse(readFileSync(join(EX, file), 'utf8')))), 11));
  }
  it('a random 3-joint robot with symbolic and numeric twists', () => {
    const model = parseRobotOrThrow(
      randomRobot(rng(5), { n: 3, symbolic: 0.5, convention: 'modified' }),
    );
    const d = derive(model);
    // constant sines and cosines print as sin(al2), sin(0.3): nerdamer evaluates those itself
    check(d, 12);
  });
  it('a random 3-joint robot with friction (sign(qd1) as nerdamer and SymPy read it)', () => {
    const model = parseRobotOrThrow(randomRobot(rng(6), { n: 3, symbolic: 0.5, friction: true }));
    const d = derive(model);
    expect(d.friction.every((f) => !f.isZero())).toBe(true);
    expect(buildReport(d).friction).toHaveLength(3);
    check(d, 13);
  });
});

describe('factored display forms', () => {
  for (const file of ['puma560-symbolic.json', 'planar-3r.json', 'ur5.json', 'scara.json'])
    it(`re-expand to the canonical polynomial exactly (${file})`, () => {
      const d = derive(parseRobotOrThrow(JSON.parse(readFileSync(join(EX, file), 'utf8'))), {
        exact: true,
      });
      const polys = [...d.D.flat(), ...d.G, ...d.christoffel[1]!.flat()];
      for (const p of polys) {
        // chains of parallel axes print their absolute angles' differences as q_k again
        const back = expandAngleSums(expandDisplay(factorForDisplay(p)), p.variables());
        expect(back.equals(p)).toBe(true);
      }
    });

  it('a measured robot (floating point, URDF): nested by its sines and cosines, re-expands to its terms', () => {
    const doc = importUrdf(readFileSync(join(URDF_DIR, 'so101-like.urdf'), 'utf8')).doc;
    const d = derive(parseRobotOrThrow(doc));
    let nested = 0;
    for (const p of [...d.D.flat(), ...d.G, ...d.christoffel[1]!.flat()]) {
      const shown = factorForDisplay(p);
      // the cos² mirror writes some C^2 as 1 - S^2: reduced again, the same terms
      expect(Poly.fromTerms(expandDisplay(shown).terms).equals(p)).toBe(true);
      if (toText(shown).length < toText(expanded(p)).length) nested++;
    }
    expect(nested).toBeGreaterThan(10);
  });

  it('a binomial factor whose measured coefficient cancels to zero is not tried (no division by zero)', () => {
    // A x² + B x y + C with B/(2A) zero within its rounding (Real.of: |v| ≤ 1e-12 · its
    // scale): the raw xArm7's print met this once its entries were nested
    // y first: the zero term y·0 of the candidate factor x + 0·y is then its leading term
    const y = Poly.variable(paramVar('y_binomial_test'));
    const x = Poly.variable(paramVar('x_binomial_test'));
    const A = Real.of(1e-3, 1e5);
    const B = Real.of(1e-3, 1e8);
    const q = x
      .pow(2)
      .scale(A)
      .add(x.mul(y).scale(B))
      .add(Poly.constant(Rational.of(3n)));
    expect(() => factorForDisplay(q)).not.toThrow();
    expect(Poly.fromTerms(expandDisplay(factorForDisplay(q)).terms).equals(q)).toBe(true);
  });

  it('print k·p as k times the print of p (the rewrites commute with scaling)', () => {
    // factorForDisplay factors p / content(p) once for all its multiples; the search run
    // on each multiple itself must print the same
    for (const file of ['puma560-symbolic.json', 'planar-3r.json', 'stanford6-symbolic.json']) {
      const d = derive(parseRobotOrThrow(JSON.parse(readFileSync(join(EX, file), 'utf8'))), {
        exact: true,
      });
      const polys = [...d.D.flat(), ...d.G, ...d.christoffel.flat(2)].filter((p) => p.size > 1);
      for (const p of polys.slice(0, 40))
        for (const k of [Rational.int(-1n), Rational.int(2n), Rational.of(-3n, 4n)]) {
          const kp = p.scale(k);
          expect(toText(factorForDisplay(kp))).toBe(toText(factorUnscaled(kp)));
        }
    }
  });

  it('print each entry alike whether the memo is empty or holds forms from other depths', () => {
    for (const file of ['puma560-symbolic.json', 'stanford6-symbolic.json']) {
      const d = derive(parseRobotOrThrow(JSON.parse(readFileSync(join(EX, file), 'utf8'))));
      const polys = [...d.D.flat(), ...d.G, ...d.christoffel.flat(2)];
      clearFactorMemo();
      const shared = polys.map((p) => toText(factorForDisplay(p)));
      const alone = polys.map((p) => {
        clearFactorMemo();
        return toText(factorForDisplay(p));
      });
      expect(shared).toEqual(alone);
    }
  });

  it("factor the paper's coefficients as the paper does (FCTR)", () => {
    const d = derive(
      parseRobotOrThrow(JSON.parse(readFileSync(join(EX, 'stanford-1988.json'), 'utf8'))),
    );
    const report = buildReport(d);
    expect(report.D[0]![1]!.text).toBe('-D2*M3*C2*(Z3 + q3)');
    expect(report.D[2]![2]!.text).toBe('Ia3 + M3');
    expect(report.G[1]!.text).toBe('-G*M3*S2*(Z3 + q3)');
    expect(report.D[0]![1]!.latex).toBe('-D_{2} M_{3} C_{2} \\bigl(Z_{3} + q_{3}\\bigr)');
    expect(varInfo(d.joints[1]!.slots.sin).name).toBe('sin(q2)');
  });

  it('write sums of consecutive joint angles as C23, S23 (textbook short forms)', () => {
    const planar = buildReport(
      derive(parseRobotOrThrow(JSON.parse(readFileSync(join(EX, 'planar-3r.json'), 'utf8')))),
    );
    expect(planar.G[2]!.text).toMatch(/C123/);
    expect(planar.G[2]!.latex).toMatch(/C_\{123\}/);
    const puma = buildReport(
      derive(parseRobotOrThrow(JSON.parse(readFileSync(join(EX, 'puma560.json'), 'utf8')))),
    );
    expect(puma.G[1]!.text).toMatch(/S23/);
    expect(puma.G[1]!.text).not.toMatch(/S2\*C3|C2\*S3/);
  });
});
