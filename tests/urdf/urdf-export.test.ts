/**
 * URDF export: for every example, export, import and derive again: the same equations (τ,
 * M, G, C q̇ of the derived closed forms agree to 1e-12 at random states). The exported
 * file is a URDF our reader (and ROS tools) take: links with inertials, joints with
 * origins, z axes and limits; the actuator inertia in dynagen's namespaced extension.
 */
import { fixedBaseExamples } from '../helpers/paths';
import { mkdtempSync, readFileSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import { run } from '../../src/cli/main';
import { derive } from '../../src/dynamics/derive';
import { evaluateDerivation } from '../../src/numeric/evaluate-derivation';
import { numericRobot } from '../../src/numeric/numeric-robot';
import { parseRobotOrThrow } from '../../src/robot/parse';
import { exportUrdf } from '../../src/urdf/urdf-export';
import { importUrdf } from '../../src/urdf/urdf-import';
import { readUrdf } from '../../src/urdf/urdf-model';
import { relativeError } from '../helpers/compare';
import { rng } from '../helpers/random';

const EXAMPLES = join(__dirname, '..', '..', 'examples');

describe('URDF export round trip', () => {
  for (const file of fixedBaseExamples().filter((f) => f.endsWith('.json'))) {
    it(`${file}: export, import, derive: the same equations to 1e-12`, () => {
      const robot = parseRobotOrThrow(JSON.parse(readFileSync(join(EXAMPLES, file), 'utf8')));
      const urdf = exportUrdf(robot);
      const parsed = readUrdf(urdf);
      const n = robot.links.length;
      expect(parsed.joints).toHaveLength(n);
      expect([...parsed.links.values()].filter((l) => l.inertial)).toHaveLength(n);
      // a tree comes back whole (its joints depth first: the example's order)
      const tree = robot.links.some((l) => l.parent !== undefined);
      const back = parseRobotOrThrow(
        importUrdf(urdf, {
          ...(tree ? {} : { tip: `link${n}` }),
          gravity: numericRobot(robot).gravity,
        }).doc,
      );
      const d1 = derive(robot);
      const d2 = derive(back);
      const r = rng(n * 31);
      for (let k = 0; k < 3; k++) {
        const v = () => Array.from({ length: n }, () => 2 * r() - 1);
        const s = { q: v(), qd: v(), qdd: v() };
        const a = evaluateDerivation(d1, s);
        const b = evaluateDerivation(d2, s);
        for (const x of ['tau', 'M', 'G', 'Cqd'] as const)
          expect(relativeError(b[x], a[x], 1e-9), `${x} at state ${k}`).toBeLessThan(1e-12);
      }
    });
  }

  it('dynagen export prints the URDF; a symbol without a number names its field', () => {
    let out = '';
    expect(
      run(['export', join(EXAMPLES, 'puma560.json'), '--format', 'urdf'], {
        out: (s) => (out += s),
        err: () => {},
      }),
    ).toBe(0);
    expect(out).toMatch(/^<\?xml version="1\.0"\?>/);
    expect(out).toContain('<dynagen:rotor_inertia value="0.784029968642"/>');
    let err = '';
    const bad = JSON.stringify({ links: [{ type: 'R', mass: 'm1', a: 1 }] });
    const path = join(mkdtempSync(join(tmpdir(), 'dynagen-export-')), 'unvalued.json');
    writeFileSync(path, bad);
    expect(run(['export', path], { out: () => {}, err: (s) => (err += s) })).toBe(2);
    expect(err).toMatch(/values\.m1: no number for symbol "m1"/);
  });
});
