/**
 * Entries that repeat one another (dynamics/entry-references.ts): the search finds exact
 * repetitions up to sign and nothing else; the identity it finds in practice,
 * c_jik = −c_ijk for k ≤ min(i, j), holds for random serial robots; the filtered print
 * names the earlier symbol instead of printing it twice, and the name stands for the
 * same polynomial.
 */
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import { Poly } from '../../src/cas/poly';
import { Rational } from '../../src/cas/rational';
import { paramVar } from '../../src/cas/variables';
import { derive } from '../../src/dynamics/derive';
import { repeatedEntries } from '../../src/dynamics/entry-references';
import { buildReport } from '../../src/dynamics/report';
import { significantForm } from '../../src/dynamics/significance';
import { textReport } from '../../src/dynamics/text-report';
import { stateValues } from '../../src/numeric/state-values';
import { parseRobotOrThrow } from '../../src/robot/parse';
import { importUrdf } from '../../src/urdf/urdf-import';
import { URDF_DIR } from '../helpers/paths';
import { rng } from '../helpers/random';
import { randomRobot } from '../helpers/random-robot';

describe('repeated entries', () => {
  it('finds an entry equal to an earlier one or to its negative, and nothing else', () => {
    const x = Poly.variable(paramVar('x_ref_test'));
    const y = Poly.variable(paramVar('y_ref_test'));
    const p = x.mul(y).add(Poly.constant(Rational.of(3n, 2n)));
    const q = x.sub(y);
    const almost = p.add(Poly.constant(Rational.of(1n, 1000n)));
    const found = repeatedEntries([p, q, p.neg(), almost, Poly.ZERO, Poly.ZERO, q]);
    expect(found).toEqual([
      undefined,
      undefined,
      { of: 0, negated: true },
      undefined,
      undefined,
      undefined,
      { of: 1, negated: false },
    ]);
  });

  for (const [seed, convention] of [
    [1, 'standard'],
    [2, 'modified'],
    [3, 'urdf'],
    [4, 'standard'],
  ] as const)
    it(`c_jik = -c_ijk for k <= min(i, j) in a random serial robot (seed ${seed}, ${convention})`, () => {
      const d = derive(parseRobotOrThrow(randomRobot(rng(seed), { n: 4, convention })));
      const r = rng(100 + seed);
      const v = stateValues(d, {
        q: [0, 1, 2, 3].map(() => 6 * r() - 3),
        qd: [0, 0, 0, 0],
        qdd: [0, 0, 0, 0],
      });
      const c = d.christoffel;
      let pairs = 0;
      for (let i = 0; i < d.n; i++)
        for (let j = 0; j < d.n; j++)
          for (let k = 0; k <= Math.min(i, j); k++) {
            const a = c[i]![j]![k]!.evaluate(v);
            const b = c[j]![i]![k]!.evaluate(v);
            expect(Math.abs(a + b)).toBeLessThanOrEqual(1e-9 * (1 + Math.abs(a)));
            pairs++;
          }
      expect(pairs).toBeGreaterThan(0);
    });

  it('the filtered xArm7-like print names c_ijj (j < i) as -c_jji, and the name is that polynomial', () => {
    const robot = parseRobotOrThrow(
      importUrdf(readFileSync(join(URDF_DIR, 'xarm7-like.urdf'), 'utf8')).doc,
    );
    const d = derive(robot);
    const report = buildReport(d, undefined, { significance: 1e-3 });
    const s = significantForm(d, 1e-3);
    const same = report.significance!.christoffelSame;
    let references = 0;
    for (let i = 0; i < d.n; i++)
      for (let j = 0; j < d.n; j++)
        for (let k = j; k < d.n; k++) {
          const ref = same[i]![j]![k];
          if (!ref) continue;
          references++;
          const named = s.christoffel[ref.i]![ref.j]![ref.k]!.poly;
          const here = s.christoffel[i]![j]![k]!.poly;
          expect(here.equals(ref.negated ? named.neg() : named)).toBe(true);
          // the entry named is printed in full, not as a name again
          expect(same[ref.i]![ref.j]![ref.k]).toBeNull();
          expect(report.christoffel[i]![j]![k]!.text).toBe(
            `${ref.negated ? '-' : ''}c${ref.i + 1}${ref.j + 1}${ref.k + 1}`,
          );
        }
    // every c_ijj with j < i that is not zero is one
    for (let i = 0; i < d.n; i++)
      for (let j = 0; j < i; j++)
        if (!s.christoffel[i]![j]![j]!.poly.isZero())
          expect(same[i]![j]![j]).toMatchObject({ i: j, j: j, k: i, negated: true });
    expect(references).toBeGreaterThanOrEqual((d.n * (d.n - 1)) / 2);
    const text = textReport(report);
    expect(text).toMatch(/^c211 = -c112$/m);
    expect(text).toContain('one equal to +-an earlier one is written by its name');
    // without the filter every symbol is printed in full
    expect(buildReport(d).christoffel[1]![0]![0]!.text).not.toBe('-c112');
  });
});
