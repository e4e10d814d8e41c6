/**
 * Inertials no body can have (numeric/physical-consistency.ts) are named, on import, in
 * the command line and for identification; the derivation still runs.
 */
import fc from 'fast-check';
import { describe, expect, it } from 'vitest';
import { cli } from '../helpers/cli';
import { identify } from '../../src/identification/report';
import type { Mat3n } from '../../src/numeric/numeric-robot';
import { physicalIssues, symmetricEigenvalues } from '../../src/numeric/physical-consistency';
import { parseRobotOrThrow } from '../../src/robot/parse';
import { importUrdf } from '../../src/urdf/urdf-import';
import { UrdfError } from '../../src/urdf/urdf-model';
import { mkdtempSync, readdirSync, readFileSync, writeFileSync } from 'node:fs';
import { EXAMPLES_DIR } from '../helpers/paths';
import { tmpdir } from 'node:os';
import { join } from 'node:path';

const link = (mass: number, inertia: Record<string, number>) => ({
  type: 'R',
  theta: 0,
  d: 0,
  a: 0.3,
  alpha: 0,
  mass,
  com: [0.1, 0, 0],
  inertia,
});
const robot = (links: unknown[]) => ({
  name: 't',
  convention: 'standard',
  gravity: [0, -9.81, 0],
  links,
});

describe('physical consistency of the inertials', () => {
  it('eigenvalues of symmetric 3×3 matrices: the trace, the determinant and each A − λE singular', () => {
    fc.assert(
      fc.property(
        fc.array(fc.double({ min: -5, max: 5, noNaN: true }), { minLength: 6, maxLength: 6 }),
        (v) => {
          const [a, b, c, d, e, f] = v as number[];
          const A: Mat3n = [
            [a!, d!, e!],
            [d!, b!, f!],
            [e!, f!, c!],
          ];
          const l = symmetricEigenvalues(A);
          expect(l[0]).toBeLessThanOrEqual(l[1] + 1e-9);
          expect(l[1]).toBeLessThanOrEqual(l[2] + 1e-9);
          expect(l[0] + l[1] + l[2]).toBeCloseTo(a! + b! + c!, 8);
          const det = (M: readonly (readonly number[])[]) =>
            M[0]![0]! * (M[1]![1]! * M[2]![2]! - M[1]![2]! * M[2]![1]!) -
            M[0]![1]! * (M[1]![0]! * M[2]![2]! - M[1]![2]! * M[2]![0]!) +
            M[0]![2]! * (M[1]![0]! * M[2]![1]! - M[1]![1]! * M[2]![0]!);
          expect(l[0] * l[1] * l[2]).toBeCloseTo(det(A), 6);
        },
      ),
    );
  });

  it('names the link: mass <= 0, a negative principal moment, the triangle inequality', () => {
    const r = parseRobotOrThrow(
      robot([
        link(1, { xx: 0.1, yy: 0.1, zz: 0.05 }),
        link(1, { xx: 0.1, yy: 0.1, zz: 5 }),
        link(-2, { xx: 0.1, yy: 0.1, zz: 0.1 }),
        link(1, { xx: 0.1, yy: -0.1, zz: 0.1 }),
        link(0, { xx: 0, yy: 0, zz: 0 }),
        link(2, { xx: 0, yy: 0, zz: 0 }),
        link(1, { xx: 0.1, yy: 0.1, zz: 0.2 }),
      ]),
    );
    const issues = physicalIssues(r);
    expect(issues.map((x) => x.path)).toEqual([
      'links[1].inertia',
      'links[2].mass',
      'links[3].inertia',
    ]);
    expect(issues[0]!.message).toMatch(
      /^link 2: the principal moments 0\.1, 0\.1, 5 fail the triangle inequality/,
    );
    expect(issues[1]!.message).toBe('link 3: mass -2 is not positive');
    expect(issues[2]!.message).toMatch(/^link 4: the inertia tensor is not positive definite/);
  });

  it('a tensor given about the origin is checked about the centre of mass', () => {
    // about the origin, a point mass 1 at x = 0.1 has yy = zz = 0.01: physical
    const r = parseRobotOrThrow({
      ...robot([link(1, { xx: 0, yy: 0.01, zz: 0.01 })]),
      inertiaFrame: 'origin',
    });
    expect(physicalIssues(r)).toEqual([]);
  });

  it('a symbolic robot without values is not checked', () => {
    const r = parseRobotOrThrow(robot([{ ...link(1, {}), mass: 'm1', inertia: { zz: 'I1' } }]));
    expect(physicalIssues(r)).toEqual([]);
  });

  it('the URDF import (numbering and naming the URDF link), derive and identify (naming the joint) say so; the derivation still runs', () => {
    const urdf = `<robot name="bad"><link name="base"/><link name="l1"><inertial><mass value="1"/>
      <inertia ixx="0.1" iyy="0.1" izz="5" ixy="0" ixz="0" iyz="0"/></inertial></link>
      <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/><axis xyz="0 0 1"/>
      <origin xyz="0 0 0.1"/><limit lower="-1" upper="1"/></joint></robot>`;
    const { doc, notes } = importUrdf(urdf);
    expect(notes.join('\n')).toContain(
      'link 1 ("l1"): the principal moments 0.1, 0.1, 5 fail the triangle inequality',
    );
    const dir = mkdtempSync(join(tmpdir(), 'dynagen-phys-'));
    const file = join(dir, 'bad.json');
    writeFileSync(file, JSON.stringify(doc));
    const { status, out, err } = cli('derive', file);
    expect(status).toBe(0);
    expect(out).toContain('tau1');
    expect(err).toContain('dynagen: note: link 1 (joint "j1"): the principal moments');
    const { report } = identify(parseRobotOrThrow(doc));
    expect(report.notes.join('\n')).toContain('may be meaningless');
  });

  it('a loop of joints is named', () => {
    const urdf = `<robot name="loop"><link name="a"/><link name="b"/>
      <joint name="j1" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/></joint>
      <joint name="j2" type="revolute"><parent link="b"/><child link="a"/><axis xyz="0 0 1"/></joint></robot>`;
    expect(() => importUrdf(urdf)).toThrow(UrdfError);
    expect(() => importUrdf(urdf)).toThrow(
      /every link has a parent: the joints form a loop \(a → b → a\)/,
    );
  });
});

describe('the shipped examples', () => {
  const examples = readdirSync(EXAMPLES_DIR).filter((f) => f.endsWith('.json'));
  const model = (f: string) =>
    parseRobotOrThrow(JSON.parse(readFileSync(join(EXAMPLES_DIR, f), 'utf8')));

  it('the idealized ones have tensors a body can have; a published set says it is one', () => {
    for (const f of examples) {
      const m = model(f);
      const issues = physicalIssues(m);
      if (m.published === undefined) expect(issues, f).toEqual([]);
      else for (const x of issues) expect(x.message).toMatch(/, as published \(.+\)$/);
    }
    // the sets printed that way: PUMA 560 (link 3), Panda (link 1), Stanford (links 3, 4)
    expect(physicalIssues(model('puma560-symbolic.json')).map((x) => x.link)).toEqual([2]);
    expect(physicalIssues(model('panda7-symbolic.json')).map((x) => x.link)).toEqual([0]);
  });

  it('a citation that is not a short string is refused, naming the field', () => {
    const doc = { ...JSON.parse(readFileSync(join(EXAMPLES_DIR, 'puma560.json'), 'utf8')) };
    expect(() => parseRobotOrThrow({ ...doc, published: 42 })).toThrow(
      /published: must be a citation/,
    );
  });
});
