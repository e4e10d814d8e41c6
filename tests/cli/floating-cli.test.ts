/**
 * The command line with a floating base (issue 32): import --floating, eval's sizes and its
 * centroidal block (against the numeric recursion, itself checked against Pinocchio), the
 * three methods agreeing, simulate's momentum, and the messages for bad states and for what
 * a floating robot cannot do yet.
 */
import { mkdtempSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { afterAll, describe, expect, it } from 'vitest';
import { centroidalN } from '../../src/numeric/newton-euler';
import { numericRobot } from '../../src/numeric/numeric-robot';
import { parseRobotOrThrow } from '../../src/robot/parse';
import { cli } from '../helpers/cli';
import { relativeError } from '../helpers/compare';
import { EXAMPLES_DIR, URDF_DIR } from '../helpers/paths';

const dir = mkdtempSync(join(tmpdir(), 'dynagen-floating-cli-'));
afterAll(() => rmSync(dir, { recursive: true, force: true }));
const file = (name: string, content: unknown) => {
  const p = join(dir, name);
  writeFileSync(p, typeof content === 'string' ? content : JSON.stringify(content));
  return p;
};

describe('dynagen with a floating base', () => {
  const imported = cli('import', join(URDF_DIR, 'solo12.urdf'), '--floating');
  const solo = file('solo.json', imported.out);
  const state = {
    q: [0.1, 0.2, 0.3, 0, 0, 0.3827, 0.9239, ...new Array(12).fill(0.2)],
    qd: [0.1, 0, 0, 0, 0.2, 0, ...new Array(12).fill(0.5)],
    qdd: [0, 0, 0, 0.1, 0, 0, ...new Array(12).fill(-0.3)],
  };

  it('import --floating writes the base and says so', () => {
    expect(imported.status).toBe(0);
    const doc = JSON.parse(imported.out);
    expect(doc.base).toBe('floating');
    expect(doc.baseBody.name).toBe('base_link');
    expect(doc.source.import.floating).toBe(true);
    expect(imported.err).toMatch(/floating base: the root link "base_link" is free/);
  });

  it('eval: tau, M, G, Cqd of 6 + n, the centroidal block, the same by every method', () => {
    const states = file('states.json', { states: [state] });
    const results = ['recursion', 'newton-euler', 'symbolic'].map((method) => {
      const r = cli('eval', solo, states, '--method', method);
      expect(r.status, r.err).toBe(0);
      return JSON.parse(r.out).results[0];
    });
    // the recursion by default (a humanoid's closed form is past its budget)
    const byDefault = cli('eval', solo, states);
    expect(byDefault.status, byDefault.err).toBe(0);
    expect(byDefault.err).toMatch(/a floating base .*--method symbolic evaluates the closed form/);
    const r = JSON.parse(byDefault.out).results[0];
    expect(r.tau).toHaveLength(18);
    expect(r.M).toHaveLength(18);
    expect(r.M[0]).toHaveLength(18);
    for (const other of results) {
      expect(relativeError(other.tau, r.tau)).toBeLessThan(1e-12);
      expect(relativeError(other.M, r.M)).toBeLessThan(1e-12);
      expect(relativeError(other.G, r.G)).toBeLessThan(1e-12);
      expect(relativeError(other.Cqd, r.Cqd)).toBeLessThan(1e-12);
    }
    const nr = numericRobot(parseRobotOrThrow(JSON.parse(imported.out)));
    const norm = Math.hypot(0, 0, 0.3827, 0.9239);
    const q = state.q.map((x, k) => (k >= 3 && k < 7 ? x / norm : x));
    const c = centroidalN(nr, q, state.qd);
    expect(r.centroidal.mass).toBeCloseTo(c.mass, 12);
    expect(relativeError(r.centroidal.hg, c.hg)).toBeLessThan(1e-12);
    expect(relativeError(r.centroidal.Ag, c.Ag)).toBeLessThan(1e-12);
    expect(relativeError(r.centroidal.dAg_v, c.dAgV)).toBeLessThan(1e-12);
    expect(relativeError(r.centroidal.com, [...c.com])).toBeLessThan(1e-12);
  });

  it('bad states name the field', () => {
    const short = cli(
      'eval',
      solo,
      file('s1.json', { states: [{ ...state, q: state.q.slice(7) }] }),
    );
    expect(short.status).toBe(2);
    expect(short.err).toMatch(/states\[0\]\.q: has 12 entries, a floating robot's q has 7 \+ 12/);
    const twisted = cli(
      'eval',
      solo,
      file('s2.json', { states: [{ ...state, q: [0, 0, 0, 1, 1, 0, 0, ...state.q.slice(7)] }] }),
    );
    expect(twisted.status).toBe(2);
    expect(twisted.err).toMatch(/states\[0\]\.q\[3\.\.6\]: the base's quaternion .* norm 1\.41421/);
    expect(cli('identify', solo).err).toMatch(/identification is written for a fixed base/);
  });

  it('derive prints the closed form in blocks; compact the recursion; export the base body', () => {
    const d = cli('derive', solo);
    expect(d.status, d.err).toBe(0);
    expect(d.out).toMatch(/12 joints \(R{12}\) on a floating base/);
    expect(d.out).toMatch(/^f_x = 2\.5\d*\*dv_x /m);
    expect(d.out).toMatch(/^tau12 = /m);
    expect(d.out).toMatch(/^m = 2\.5\d*$/m);
    expect(d.out).toMatch(/^### M_bj/m);
    expect(d.out).toMatch(/^G_f_z = -2\.5\d*\*g_z$/m);
    const sig = cli('derive', solo, '--significance', '1e-3');
    expect(sig.status, sig.err).toBe(0);
    expect(sig.out.length).toBeLessThan(d.out.length);
    expect(sig.out).toMatch(/terms? dropped, \|error\| <= [\d.e-]+\*\|nud\|_1/);
    const json = JSON.parse(cli('derive', solo, '--format', 'json').out);
    expect(json.floating.rows).toHaveLength(18);
    expect(json.floating.equations).toHaveLength(18);
    expect(json.floating.coupling).toHaveLength(6);
    expect(json.equations).toHaveLength(12);
    const compact = cli('derive', solo, '--format', 'compact');
    expect(compact.out).toMatch(/# Floating base: link 1 is the base/);
    expect(compact.out).toMatch(/^tau18 = /m);
    for (const refused of [
      ['--format', 'steps'],
      ['--method', 'lagrange-euler'],
      ['--coordinates', 'absolute'],
    ]) {
      const r = cli('derive', solo, ...refused);
      expect(r.status).toBe(2);
      expect(r.err).toMatch(/floating base/);
    }
    // --frames in every format: the pose and the joints' Jacobian columns
    const satellite = join(EXAMPLES_DIR, 'satellite-arm.json');
    const framed = cli('derive', satellite, '--frames', 'tool');
    expect(framed.status, framed.err).toBe(0);
    expect(framed.out).toMatch(/^## Frame tool \(on link 3\): pose T0F in the base frame/m);
    const latex = cli('derive', satellite, '--frames', 'tool', '--format', 'latex').out;
    expect(latex).toContain('\\subsection*{Frame tool (on link 3)}');
    expect(latex).toMatch(/\$\[E, -\[p\]_\\times; 0, E\]\$/);
    expect(latex).toMatch(/\\left\(T_\{0F\}\\right\)_\{14\}/);
    expect(latex.indexOf('Frame tool')).toBeLessThan(latex.indexOf('\\end{document}'));
    const sat = cli('export', join(EXAMPLES_DIR, 'satellite-arm.json'), '--format', 'urdf');
    expect(sat.status).toBe(0);
    expect(sat.out).toMatch(/<link name="base_link">\s*<inertial>[\s\S]*<mass value="200"\/>/);
    expect(sat.out).toMatch(/a floating base: the root link is free/);
  });

  it('simulate: the satellite keeps its momentum, the base turning as the arm moves', () => {
    const r = cli(
      'simulate',
      join(EXAMPLES_DIR, 'satellite-arm.json'),
      '--qd0',
      '0.5,-0.3,0.8',
      '--t',
      '1',
      '--every',
      '100',
    );
    expect(r.status, r.err).toBe(0);
    const t = JSON.parse(r.out) as { q: number[][]; hg: number[][]; energy: number[] };
    expect(t.q[0]).toEqual([0, 0, 0, 0, 0, 0, 1, 0, 0, 0]);
    for (const h of t.hg) expect(relativeError(h, t.hg[0]!)).toBeLessThan(1e-9);
    expect(Math.abs(t.energy.at(-1)! - t.energy[0]!) / t.energy[0]!).toBeLessThan(1e-9);
    // the base turned: its quaternion is no longer upright
    expect(Math.abs(t.q.at(-1)![6]!)).toBeLessThan(1 - 1e-6);
    const bad = cli('simulate', join(EXAMPLES_DIR, 'satellite-arm.json'), '--q0', '1,2');
    expect(bad.err).toMatch(/--q0 needs 3 comma-separated numbers .* or 10 \(x y z qx qy qz qw/);
  });
});
