/**
 * Reading a URDF's numbers as their author wrote them (urdf/snap.ts): `1.5708` is
 * π/2, CAD noise is 0, each reading is a note; the snapped arm differs from the raw file by
 * no more than the rounding implies, and `snap: false` is the raw file to 1e-9.
 */
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import { derive } from '../../src/dynamics/derive';
import { newtonEulerDynamics } from '../../src/numeric/newton-euler';
import { numericRobot } from '../../src/numeric/numeric-robot';
import { parseRobotOrThrow } from '../../src/robot/parse';
import { quarterTurnOf } from '../../src/urdf/snap';
import { importUrdf } from '../../src/urdf/urdf-import';
import { cli } from '../helpers/cli';
import { relativeError } from '../helpers/compare';
import { URDF_DIR } from '../helpers/paths';
import { rng } from '../helpers/random';
import { urdfDynamics, type V } from '../helpers/urdf-tree';

const text = (f: string) => readFileSync(join(URDF_DIR, f), 'utf8');

describe('quarter turns as written to their digits', () => {
  it.each([
    ['1.5708', 1],
    ['-1.5708', -1],
    ['3.14159', 2],
    ['-3.14159', -2],
    ['-1.570796327', -1],
    ['1.57079632679', 1],
    ['1.57', 1],
    ['3.14', 2],
    ['4.71239', 3],
    ['-9.38083e-08', 0],
    ['1.571', 1],
    ['3.1416', 2],
    ['2.77556e-17', 0],
    ['-5.19179e-17', 0],
  ])('%s is %i quarter turns', (t, k) => {
    expect(quarterTurnOf(t, Number(t))).toBe(k);
  });
  it.each(['1.5707', '1.572', '1.6', '1.5', '0.649262481663582', '1.5e-5', '0.001', '3.1415'])(
    '%s is itself',
    (t) => {
      // π/2 to 4 decimals is 1.5708 (1.5707 is 9.6e-5 off, past half its last digit);
      // π to 4 is 3.1416, to 3 is 3.142; 1.6 has too few digits to mean π/2
      expect(quarterTurnOf(t, Number(t))).toBeUndefined();
    },
  );
  it('0 exactly is no reading', () => expect(quarterTurnOf('0', 0)).toBeUndefined());
});

describe('snapped URDF robots', () => {
  const cases = [
    {
      file: 'xarm7-like.urdf',
      chain: ['joint1', 'joint2', 'joint3', 'joint4', 'joint5', 'joint6', 'joint7'],
    },
    {
      file: 'so101-like.urdf',
      chain: ['shoulder_pan', 'shoulder_lift', 'elbow_flex', 'wrist_flex', 'wrist_roll'],
    },
  ];
  for (const { file, chain } of cases) {
    it(`${file}: snapped within 1e-4 of the raw file, --no-snap within 1e-9 (Newton-Euler on the URDF tree)`, () => {
      const raw = text(file);
      // the tree's Newton-Euler has no joint friction: compare the rigid body's τ
      const rigid = (doc: Record<string, unknown>) =>
        numericRobot(
          parseRobotOrThrow({
            ...doc,
            links: (doc.links as Record<string, unknown>[]).map(({ friction: _, ...l }) => l),
          }),
        );
      const snapped = rigid(importUrdf(raw).doc);
      const literal = rigid(importUrdf(raw, { snap: false }).doc);
      const g: V = [0, 0, -9.81];
      const n = chain.length;
      const r = rng(7);
      for (let k = 0; k < 4; k++) {
        const v = () => Array.from({ length: n }, () => 2 * r() - 1);
        const [q, qd, qdd] = [v(), v(), v()];
        const ref = urdfDynamics(raw, chain, q, qd, qdd, g);
        const a = newtonEulerDynamics(snapped, q, qd, qdd);
        const b = newtonEulerDynamics(literal, q, qd, qdd);
        for (const x of ['tau', 'M', 'G'] as const) {
          expect(relativeError(a[x], ref[x]), `snapped ${x}`).toBeLessThan(1e-4);
          expect(relativeError(b[x], ref[x]), `--no-snap ${x}`).toBeLessThan(1e-9);
        }
      }
    });
  }

  it('the xArm7-like arm: every twist a quarter turn once snapped; the notes list each reading', () => {
    const { doc, notes } = importUrdf(text('xarm7-like.urdf'));
    const links = doc.links as { alpha: unknown }[];
    for (const l of links) expect(['0', 'pi/2', '-pi/2', 'pi']).toContain(l.alpha);
    expect(notes.join('\n')).toContain('joint "joint2" <origin rpy>: -1.5708 → -pi/2');
    const raw = importUrdf(text('xarm7-like.urdf'), { snap: false }).doc.links as {
      alpha: unknown;
    }[];
    expect(raw.some((l) => typeof l.alpha === 'number')).toBe(true);
  });

  it('the SO-101-like arm: gravity exactly vertical, no CAD noise left in the DH table', () => {
    const { doc, notes } = importUrdf(text('so101-like.urdf'));
    expect(doc.gravity).toEqual([0, 0, 9.81]);
    const all = notes.join('\n');
    expect(all).toContain('-5.19179e-17 → 0');
    expect(all).toContain('2.35221e-33 → 0');
    expect(all).toContain('-3.14159 → -pi');
    expect(all).toContain('-9.38083e-08 → 0');
    for (const l of doc.links as Record<string, unknown>[])
      for (const key of ['d', 'a'])
        expect(l[key] === 0 || Math.abs(l[key] as number) > 1e-6, `${key} ${String(l[key])}`).toBe(
          true,
        );
    const rawDoc = importUrdf(text('so101-like.urdf'), { snap: false }).doc;
    expect(Math.abs((rawDoc.gravity as number[])[1]!)).toBeGreaterThan(1e-6);
  });

  it('the snapped closed form is much smaller than the raw one (SO-101-like)', () => {
    const count = (doc: Record<string, unknown>) =>
      derive(parseRobotOrThrow(doc)).tau.reduce((s, p) => s + p.size, 0);
    const raw = text('so101-like.urdf');
    expect(count(importUrdf(raw).doc)).toBeLessThan(
      0.8 * count(importUrdf(raw, { snap: false }).doc),
    );
  });

  it('the command line: --no-snap keeps the numbers, the default lists the readings', () => {
    const path = join(URDF_DIR, 'so101-like.urdf');
    const snapped = cli('import', path);
    expect(snapped.status).toBe(0);
    expect(snapped.err).toContain('numbers read as their author wrote them');
    expect(snapped.err).toContain('1.5708 → pi/2');
    const raw = cli('import', path, '--no-snap');
    expect(raw.status).toBe(0);
    expect(raw.err).not.toContain('read as their author wrote them');
    expect(JSON.parse(raw.out).gravity).not.toEqual([0, 0, 9.81]);
  });
});
