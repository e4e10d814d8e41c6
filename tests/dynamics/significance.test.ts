/**
 * Significance filtering for display (dynamics/significance.ts): every entry's stated
 * bound holds against the full model at random states within the joint ranges; τ printed
 * from the filtered entries is within its stated bound; the command line prints less and
 * says so; the full model is untouched.
 */
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import { derive, type Derivation } from '../../src/dynamics/derive';
import { buildReport } from '../../src/dynamics/report';
import {
  jointRanges,
  significantForm,
  termBoundOf,
  type FilteredEntry,
} from '../../src/dynamics/significance';
import type { Poly } from '../../src/cas/poly';
import { fillDerivedValues } from '../../src/cas/variables';
import { parameterValues } from '../../src/numeric/state-values';
import { stateValues } from '../../src/numeric/state-values';
import { parseRobotOrThrow } from '../../src/robot/parse';
import { importUrdf } from '../../src/urdf/urdf-import';
import { cli } from '../helpers/cli';
import { EXAMPLES_DIR, URDF_DIR } from '../helpers/paths';
import { rng } from '../helpers/random';

const robots: [string, ReturnType<typeof parseRobotOrThrow>][] = [
  ...['puma560.json', 'ur5.json', 'scara.json', 'stanford-1988.json'].map(
    (f) =>
      [f, parseRobotOrThrow(JSON.parse(readFileSync(join(EXAMPLES_DIR, f), 'utf8')))] as [
        string,
        ReturnType<typeof parseRobotOrThrow>,
      ],
  ),
  ...['so101-like.urdf', 'xarm7-like.urdf'].map(
    (f) =>
      [f, parseRobotOrThrow(importUrdf(readFileSync(join(URDF_DIR, f), 'utf8')).doc)] as [
        string,
        ReturnType<typeof parseRobotOrThrow>,
      ],
  ),
];

/** The parameters' numbers with the derived ones (constant sines) filled in. */
function parameterValuesFilled(d: Derivation): Float64Array {
  const v = parameterValues(d.robot.model);
  fillDerivedValues(v);
  return v;
}

function checkBounds(d: Derivation, eps: number, seed: number) {
  const s = significantForm(d, eps);
  const ranges = jointRanges(d);
  const r = rng(seed);
  let dropped = 0;
  for (let t = 0; t < 12; t++) {
    const q = ranges.map(([lo, hi]) => lo + (hi - lo) * r());
    const qd = ranges.map(() => 2 * r() - 1);
    const qdd = ranges.map(() => 2 * r() - 1);
    const v = stateValues(d, { q, qd, qdd });
    const within = (full: number, shown: number, bound: number) =>
      expect(Math.abs(full - shown)).toBeLessThanOrEqual(
        bound * (1 + 1e-9) + 1e-12 * Math.abs(full),
      );
    for (let i = 0; i < d.n; i++) {
      let tauFull = d.G[i]!.evaluate(v);
      let tauShown = s.G[i]!.poly.evaluate(v);
      within(tauFull, tauShown, s.G[i]!.bound);
      let accel = 0;
      let rate = 0;
      for (let k = 0; k < d.n; k++) {
        const D = s.D[i]![k]!;
        within(d.D[i]![k]!.evaluate(v), D.poly.evaluate(v), D.bound);
        tauFull += d.D[i]![k]!.evaluate(v) * qdd[k]!;
        tauShown += D.poly.evaluate(v) * qdd[k]!;
        accel = Math.max(accel, D.bound);
        dropped += D.dropped;
        for (let j = 0; j < d.n; j++) {
          const c = s.christoffel[i]![j]![k]!;
          within(d.christoffel[i]![j]![k]!.evaluate(v), c.poly.evaluate(v), c.bound);
          tauFull += d.christoffel[i]![j]![k]!.evaluate(v) * qd[j]! * qd[k]!;
          tauShown += c.poly.evaluate(v) * qd[j]! * qd[k]!;
          rate = Math.max(rate, c.bound);
        }
      }
      const l1 = (x: number[]) => x.reduce((a, y) => a + Math.abs(y), 0);
      within(tauFull, tauShown, s.G[i]!.bound + accel * l1(qdd) + rate * l1(qd) ** 2);
    }
  }
  return dropped;
}

describe('significance filtering', () => {
  for (const [name, robot] of robots)
    it(`${name}: each entry's stated bound holds at random states within the ranges (1e-3, 1e-2)`, () => {
      const d = derive(robot, { coordinates: 'joint' });
      checkBounds(d, 1e-3, 1);
      checkBounds(d, 1e-2, 2);
    });

  it('drops terms where there are small ones (the xArm7-like arm) and keeps the full model', () => {
    const robot = robots.find(([n]) => n === 'xarm7-like.urdf')![1];
    const d = derive(robot);
    const before = d.D.flat().map((p) => p.size);
    expect(checkBounds(d, 1e-3, 3)).toBeGreaterThan(100);
    expect(d.D.flat().map((p) => p.size)).toEqual(before);
    const full = buildReport(d);
    const shown = buildReport(d, undefined, { significance: 1e-3 });
    expect(shown.significance?.eps).toBe(1e-3);
    expect(JSON.stringify(shown.D).length).toBeLessThan(JSON.stringify(full.D).length);
  });

  it('rounds a kept coefficient by at most half the threshold of its term, or to 4 digits', () => {
    const robot = robots.find(([n]) => n === 'xarm7-like.urdf')![1];
    const d = derive(robot);
    const s = significantForm(d, 1e-3);
    const bound = termBoundOf(d, s.ranges, parameterValuesFilled(d));
    let coarse = 0;
    let terms = 0;
    const check = (full: Poly, e: FilteredEntry) => {
      e.poly.terms.forEach((c, m) => {
        const was = full.terms.get(m);
        expect(was).toBeDefined();
        const v = was!.toNumber();
        const dc = Math.abs(c.toNumber() - v);
        const moved = dc * (bound(m, was!) / Math.abs(v));
        const fourDigits = 0.5 * 10 ** (Math.floor(Math.log10(Math.abs(v))) - 3);
        expect(moved <= (e.threshold / 2) * (1 + 1e-9) || dc <= fourDigits * (1 + 1e-9)).toBe(true);
        // coarser than 4 digits where the threshold allows it
        if (dc > fourDigits * (1 + 1e-9)) coarse++;
        terms++;
      });
    };
    for (let i = 0; i < d.n; i++) {
      check(d.G[i]!, s.G[i]!);
      for (let k = 0; k < d.n; k++) check(d.D[i]![k]!, s.D[i]![k]!);
    }
    expect(terms).toBeGreaterThan(100);
    expect(coarse).toBeGreaterThan(terms / 10);
  });

  it('a symbolic robot without numbers keeps every term (nothing to bound)', () => {
    const doc = JSON.parse(readFileSync(join(EXAMPLES_DIR, 'puma560-symbolic.json'), 'utf8'));
    const s = significantForm(derive(parseRobotOrThrow({ ...doc, values: {} })), 1e-3);
    expect(s.D.flat().every((e) => e.dropped === 0)).toBe(true);
    expect(s.christoffel.flat(2).every((e) => e.dropped === 0)).toBe(true);
  });

  it('the command line: --significance prints less, with the bound beside each entry; a bad value names the option', () => {
    const path = join(EXAMPLES_DIR, 'puma560.json');
    const full = cli('derive', path);
    const shown = cli('derive', path, '--significance', '1e-2');
    expect(shown.status).toBe(0);
    expect(shown.out.length).toBeLessThan(full.out.length);
    expect(shown.out).toContain('# significance 0.01:');
    expect(shown.out).toMatch(/terms? dropped, \|error\| <= /);
    expect(shown.out).toMatch(/# \|error\| <= .*\*\|qdd\|_1 \+ .*\*\|qd\|_1\^2/);
    const json = JSON.parse(cli('derive', path, '--significance', '1e-2', '--format', 'json').out);
    expect(json.significance.eps).toBe(0.01);
    const bad = cli('derive', path, '--significance', '2');
    expect(bad.status).toBe(2);
    expect(bad.err).toContain('--significance must be a number between 0 and 1');
  });
});
