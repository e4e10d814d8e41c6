/**
 * Identification of a coupled robot (issue 33 part 1): the linkage gripper of
 * tests/fixtures/urdf/gripper-mimic.urdf (two independent joints, five mimics). Its base
 * parameters are as many as the rank of the projected regressor Y_y = Gᵀ Y(q(y), G ẏ, G ÿ),
 * stacked over random states and computed here by hand from the tree's regressor; a
 * noise-free log fits to the robot's own base values; and `identify --consistent
 * --write-urdf` writes the user's file back (its <mimic> tags kept), which Pinocchio built
 * with mimic=True loads and whose τ reproduces the log's.
 */
import { mkdtempSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { afterAll, describe, expect, it } from 'vitest';
import { baseParameters, baseValues } from '../../src/identification/base-params';
import { householderQR, matrix, rankOf } from '../../src/identification/linear-algebra';
import { numericRegressor } from '../../src/identification/numeric-regressor';
import { identificationModel, standardValues } from '../../src/identification/standard-params';
import { couplingOf, uncoupledModel } from '../../src/model/coupling';
import { parseRobotOrThrow } from '../../src/robot/parse';
import { importUrdf, withSource } from '../../src/urdf/urdf-import';
import { cli } from '../helpers/cli';
import { relativeError } from '../helpers/compare';
import { lift, pushDown } from '../helpers/coupled-robots';
import { URDF_DIR } from '../helpers/paths';
import { runPinocchioScript } from '../helpers/pinocchio';
import { seededStates } from '../helpers/random';

const dir = mkdtempSync(join(tmpdir(), 'dynagen-coupled-id-'));
afterAll(() => rmSync(dir, { recursive: true, force: true }));
const text = readFileSync(join(URDF_DIR, 'gripper-mimic.urdf'), 'utf8');
// the file's numbers as written (1.5708 as 1.5708), as Pinocchio reads them, and the file
// kept as the robot's source (as `dynagen import` does), to be written back
const doc = importUrdf(text, { snap: false });
const robot = parseRobotOrThrow(doc.doc);
const withItsFile = withSource(doc.doc, text, { snap: false });
// the rank is tolerance-free with the quarter turns exact (1.5708 leaves dependencies at 1e-6)
const snapped = parseRobotOrThrow(importUrdf(text).doc);
const c = couplingOf(robot)!;
const G = c.G.map((row) => [...row]);
const cc = { G, q0: [...c.offset] };

describe('identification of coupled joints', () => {
  it('as many base parameters as the rank of the projected regressor; their values the robot’s', () => {
    const robot = snapped;
    const idm = identificationModel(robot);
    const b = baseParameters(idm);
    // Y_y by hand: the tree's regressor at q(y), each of its columns pushed down by Gᵀ
    const tree = numericRegressor(identificationModel(uncoupledModel(robot)));
    const { n, P } = tree;
    const states = seededStates(c.m, 60, 3);
    const A = matrix(states.length * c.m, P);
    const Y = new Float64Array(n * P);
    states.forEach((s, k) => {
      Y.fill(0);
      tree.evaluate(lift(cc, s.q, true), lift(cc, s.qd, false), lift(cc, s.qdd, false), Y);
      for (let p = 0; p < P; p++) {
        const col = pushDown(
          cc,
          Array.from({ length: n }, (_, i) => Y[i * P + p]!),
        );
        col.forEach((x, i) => (A.data[(k * c.m + i) * P + p] = x));
      }
    });
    // columns to unit norm (the rank's tolerance is relative); a column of round-off only
    // (1e-34: a parallel linkage's finger never turns relative to the palm, so most of its
    // tensor acts on nothing) is zero
    const norms = Array.from({ length: P }, (_, p) => {
      let s = 0;
      for (let r = 0; r < A.rows; r++) s += A.data[r * P + p]! ** 2;
      return Math.sqrt(s);
    });
    const largest = Math.max(...norms);
    for (let p = 0; p < P; p++) {
      const f = norms[p]! > 1e-10 * largest ? 1 / norms[p]! : 0;
      for (let r = 0; r < A.rows; r++) A.data[r * P + p] = A.data[r * P + p]! * f;
    }
    expect(b.base.length).toBe(rankOf(householderQR(A, true), P));
    expect(b.base.length).toBeLessThan(
      baseParameters(identificationModel(uncoupledModel(robot))).base.length,
    );
    // Y_b β reproduces τ_y at the robot's own values
    const beta = baseValues(b, standardValues(idm)!);
    const reg = numericRegressor(idm);
    const Yy = new Float64Array(c.m * reg.P);
    const pi = standardValues(idm)!;
    for (const s of seededStates(c.m, 3, 8)) {
      reg.evaluate(s.q, s.qd, s.qdd, Yy);
      const full = Array.from({ length: c.m }, (_, i) =>
        pi.reduce((a, x, p) => a + Yy[i * reg.P + p]! * x, 0),
      );
      const base = Array.from({ length: c.m }, (_, i) =>
        b.base.reduce((a, x, k) => a + Yy[i * reg.P + x.column]! * beta[k]!, 0),
      );
      expect(relativeError(base, full)).toBeLessThan(1e-9);
    }
  });

  it('excite, identify --consistent --write-urdf: the user’s file back, which Pinocchio (mimic=True) loads and whose τ is the log’s', () => {
    const file = join(dir, 'gripper.json');
    writeFileSync(file, JSON.stringify(withItsFile));
    const log = cli('excite', file, '--samples', '2000', '--dt', '0.005');
    expect(log.status, log.err).toBe(0);
    const csv = join(dir, 'gripper.csv');
    writeFileSync(csv, log.out);
    expect(log.out.split('\n')[0]).toBe('t,q1,q2,qd1,qd2,qdd1,qdd2,tau1,tau2');
    const urdf = join(dir, 'gripper-identified.urdf');
    const id = cli('identify', file, '--data', csv, '--consistent', '--write-urdf', urdf);
    expect(id.status, id.err).toBe(0);
    expect(id.out).toMatch(/base parameters fitted to 2000 samples/);
    const written = readFileSync(urdf, 'utf8');
    // only the inertials changed: the <mimic> tags and every other line as they were
    const kept = (s: string) =>
      s
        .split('\n')
        .filter((l) => !/<(inertial|mass|inertia|origin xyz="[^"]*"\/><mass)|<\/inertial>/.test(l))
        .filter(
          (l) => !/^\s*<inertial>|<inertia |<mass |^\s*<origin xyz="[^"]*" ?\/?>\s*$/.test(l),
        );
    expect(written.match(/<mimic /g)).toHaveLength(5);
    expect(kept(written).filter((l) => l.includes('<joint ') || l.includes('<mimic '))).toEqual(
      kept(text).filter((l) => l.includes('<joint ') || l.includes('<mimic ')),
    );
    // the log's states and τ: Pinocchio's rnea on the written file
    const rows = log.out
      .trim()
      .split('\n')
      .slice(1)
      .filter((_, k) => k % 400 === 7)
      .map((l) => l.split(',').map(Number));
    const states = rows.map((r) => ({ q: r.slice(1, 3), qd: r.slice(3, 5), qdd: r.slice(5, 7) }));
    const names = c.independent!.map((i) => robot.links[i]!.name!);
    const py = runPinocchioScript('urdf_mimic.py', join(dir, 'pin-gripper'), written, {
      states,
      names,
    });
    expect(py.stderr).toBe('');
    const pin = JSON.parse(py.stdout).results as { rnea: number[] }[];
    rows.forEach((r, k) =>
      expect(relativeError(pin[k]!.rnea, r.slice(7, 9)), `sample ${k}`).toBeLessThan(1e-6),
    );
  });
});
