/**
 * Coupled joints (issue 33 part 1): mimic joints and a coupling matrix, q = G y + q0.
 *
 * - Against Pinocchio 4 built with mimic=True (its RNEA and CRBA support mimic joints): the
 *   Panda with its fingers (tests/fixtures/urdf/panda.urdf, finger 2 mimics finger 1) and a
 *   linkage gripper written for these tests (gripper-mimic.urdf: multipliers 1, −1, 0.02 for a
 *   prismatic pad, 0.5 with an offset), by the three routes: the numeric Newton-Euler, the
 *   closed form in the independent joints, the generated recursion.
 * - Random coupled trees (mimics of mimics, a coupling matrix) against the explicit
 *   projection Gᵀ τ(G y + q0, G ẏ, G ÿ), Gᵀ M G written in tests/helpers/coupled-robots.ts.
 * - The command line (eval's three methods, simulate in y) and the messages for bad input.
 * Generated code in every language is run against the same projection in
 * tests/codegen/codegen.test.ts.
 */
import { mkdirSync, mkdtempSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { pathToFileURL } from 'node:url';
import { afterAll, describe, expect, it } from 'vitest';
import { generateCode } from '../../src/codegen/generate';
import { recursionSpec } from '../../src/codegen/simulation-spec';
import { derive } from '../../src/dynamics/derive';
import { couplingOf } from '../../src/model/coupling';
import { instantiate } from '../../src/numeric/compiled-dynamics';
import { coupledDynamicsAtState } from '../../src/numeric/coupled';
import { evaluateDerivation } from '../../src/numeric/evaluate-derivation';
import { newtonEulerDynamics } from '../../src/numeric/newton-euler';
import { numericRobot } from '../../src/numeric/numeric-robot';
import { framesAtState } from '../../src/numeric/frames';
import { externalTorques, readWrenches, resolveWrenches } from '../../src/numeric/wrenches';
import { parseRobot, parseRobotOrThrow } from '../../src/robot/parse';
import type { RobotModel } from '../../src/robot/types';
import { importUrdf } from '../../src/urdf/urdf-import';
import { UrdfError } from '../../src/urdf/urdf-model';
import { cli } from '../helpers/cli';
import { relativeError } from '../helpers/compare';
import {
  lift,
  pushDown,
  pushDownMatrix,
  randomMatrixRobot,
  randomMimicRobot,
  type CoupledCase,
} from '../helpers/coupled-robots';
import { URDF_DIR } from '../helpers/paths';
import { runPinocchioScript } from '../helpers/pinocchio';
import { rng, seededStates } from '../helpers/random';
import { randomRobot } from '../helpers/random-robot';

const dir = mkdtempSync(join(tmpdir(), 'dynagen-coupling-'));
afterAll(() => rmSync(dir, { recursive: true, force: true }));
const read = (f: string) => readFileSync(join(URDF_DIR, f), 'utf8');

/** τ, M, G, C q̇ by each route at state s. */
function routes(robot: RobotModel, s: { q: number[]; qd: number[]; qdd: number[] }) {
  const c = couplingOf(robot)!;
  const nr = numericRobot(robot);
  const ne = coupledDynamicsAtState(nr, c, s.q, s.qd, s.qdd);
  const rec = instantiate(recursionSpec(robot));
  const m = rec.n;
  const D = new Float64Array(m * m);
  const Cqd = new Float64Array(m);
  const G = new Float64Array(m);
  rec.evaluate(s.q, s.qd, D, Cqd, G);
  const M = Array.from({ length: m }, (_, i) => Array.from(D.subarray(i * m, i * m + m)));
  const recursion = {
    M,
    G: Array.from(G),
    Cqd: Array.from(Cqd),
    tau: M.map((row, i) => row.reduce((a, x, k) => a + x * s.qdd[k]!, Cqd[i]! + G[i]!)),
  };
  return { ne, recursion };
}

/** Without the URDF's damping (Pinocchio's RNEA has no joint friction). */
function frictionless(doc: Record<string, unknown>): RobotModel {
  const links = (doc.links as Record<string, unknown>[]).map(({ friction: _, ...l }) => l);
  return parseRobotOrThrow({ ...doc, links });
}

describe('mimic joints against Pinocchio (buildModelFromUrdf(path, mimic=True))', () => {
  for (const [file, independent] of [
    ['panda.urdf', 8],
    ['gripper-mimic.urdf', 2],
  ] as const) {
    it(`${file}: the ${independent} independent joints' tau, M, G and C qd by every route to 1e-9`, () => {
      const text = read(file);
      const { doc, notes } = importUrdf(text, { snap: false });
      expect(notes.some((n) => n.startsWith('coupled: '))).toBe(true);
      const robot = frictionless(doc);
      const c = couplingOf(robot)!;
      expect(c.m).toBe(independent);
      const names = c.independent!.map((i) => robot.links[i]!.name!);
      const states = seededStates(c.m, 4, 41 + independent);
      const py = runPinocchioScript('urdf_mimic.py', join(dir, file), text, { states, names });
      expect(py.stderr).toBe('');
      const pin = JSON.parse(py.stdout) as {
        names: string[];
        results: { rnea: number[]; crba: number[][]; nle: number[]; g: number[] }[];
      };
      const d = derive(robot);
      expect(d.n).toBe(independent);
      states.forEach((s, k) => {
        const p = pin.results[k]!;
        const ref = { tau: p.rnea, M: p.crba, G: p.g, Cqd: p.nle.map((x, i) => x - p.g[i]!) };
        const { ne, recursion } = routes(robot, s);
        const closed = evaluateDerivation(d, s);
        for (const [route, r] of [
          ['newton-euler', ne],
          ['recursion', recursion],
          ['closed form', closed],
        ] as const)
          for (const x of ['tau', 'M', 'G', 'Cqd'] as const) {
            // (a C q̇ of a state at rest-like scale: compared at the torques' scale)
            const floor = 1e-6 * Math.max(...ref.tau.map(Math.abs));
            expect(relativeError(r[x], ref[x], floor), `${route} ${x} at state ${k}`).toBeLessThan(
              1e-9,
            );
          }
      });
    });
  }

  for (const [file, independent] of [
    ['panda.urdf', 8],
    ['gripper-mimic.urdf', 2],
  ] as const)
    it(`${file} on a floating base (JointModelFreeFlyer(), mimic=True): tau, M, G, C qd of 6 + ${independent} by the recursion and Newton-Euler to 1e-9`, () => {
      const text = read(file);
      const robot = frictionless(importUrdf(text, { snap: false, floating: true }).doc);
      const c = couplingOf(robot)!;
      expect(c.m).toBe(independent);
      const names = c.independent!.map((i) => robot.links[i]!.name!);
      const states = seededStates(c.m, 3, 61).map((s, k) => {
        const w = [0.1 * k, -0.2, 0.3, 0.9];
        const norm = Math.hypot(...w);
        return {
          q: [0.1, -0.2, 0.3 * k, ...w.map((x) => x / norm), ...s.q],
          qd: [0.2, -0.1, 0.05, 0.3, -0.4, 0.2, ...s.qd],
          qdd: [-0.3, 0.1, 0.2, -0.1, 0.5, 0.3, ...s.qdd],
        };
      });
      const py = runPinocchioScript('urdf_mimic.py', join(dir, `floating-${file}`), text, {
        states,
        names,
        floating: true,
      });
      expect(py.stderr).toBe('');
      const pin = JSON.parse(py.stdout).results as {
        rnea: number[];
        crba: number[][];
        nle: number[];
        g: number[];
      }[];
      states.forEach((s, k) => {
        const p = pin[k]!;
        const ref = { tau: p.rnea, M: p.crba, G: p.g, Cqd: p.nle.map((x, i) => x - p.g[i]!) };
        const { ne, recursion } = routes(robot, s);
        expect(ne.tau).toHaveLength(6 + independent);
        for (const [route, r] of [
          ['newton-euler', ne],
          ['recursion', recursion],
        ] as const)
          for (const x of ['tau', 'M', 'G', 'Cqd'] as const) {
            const floor = 1e-6 * Math.max(...ref.tau.map(Math.abs));
            expect(relativeError(r[x], ref[x], floor), `${route} ${x} at state ${k}`).toBeLessThan(
              1e-9,
            );
          }
      });
    });

  it('the floating Panda with its fingers: the generated dtau in the tangent space, against central differences of tau', async () => {
    const robot = frictionless(importUrdf(read('panda.urdf'), { floating: true }).doc);
    const gen = generateCode(robot, {
      lang: 'js',
      name: 'pf',
      version: 'test',
      functions: ['tau', 'dtau'],
    });
    const d = join(dir, 'js-floating-panda');
    mkdirSync(d, { recursive: true });
    for (const f of gen.files) writeFileSync(join(d, f.name), f.content);
    const m = await import(pathToFileURL(join(d, 'pf.js')).href);
    const nv = m.N as number;
    expect(nv).toBe(6 + 8);
    const w = [0.2, -0.1, 0.3, 0.9].map((x, _, a) => x / Math.hypot(...a));
    const s = seededStates(8, 1, 12)[0]!;
    const q = [0.1, -0.2, 0.3, ...w, ...s.q];
    const qd = [0.2, -0.1, 0.05, 0.3, -0.4, 0.2, ...s.qd];
    const qdd = [-0.3, 0.1, 0.2, -0.1, 0.5, 0.3, ...s.qdd];
    // q ⊕ h e_k: the base by the right exponential (p + h R e_k; quat ⊗ exp(h e_k / 2)), a
    // joint by h
    const plus = (k: number, h: number): number[] => {
      const out = [...q];
      const [x, y, z, qw] = [q[3]!, q[4]!, q[5]!, q[6]!];
      const R = [
        [1 - 2 * (y * y + z * z), 2 * (x * y - z * qw), 2 * (x * z + y * qw)],
        [2 * (x * y + z * qw), 1 - 2 * (x * x + z * z), 2 * (y * z - x * qw)],
        [2 * (x * z - y * qw), 2 * (y * z + x * qw), 1 - 2 * (x * x + y * y)],
      ];
      if (k < 3) for (let r = 0; r < 3; r++) out[r] = q[r]! + h * R[r]![k]!;
      else if (k < 6) {
        const e = [0, 0, 0];
        e[k - 3] = Math.sin(h / 2);
        const c = Math.cos(h / 2);
        // (x, y, z, w) ⊗ (e, c)
        out[3] = qw * e[0]! + x * c + y * e[2]! - z * e[1]!;
        out[4] = qw * e[1]! - x * e[2]! + y * c + z * e[0]!;
        out[5] = qw * e[2]! + x * e[1]! - y * e[0]! + z * c;
        out[6] = qw * c - x * e[0]! - y * e[1]! - z * e[2]!;
      } else out[k + 1] = q[k + 1]! + h;
      return out;
    };
    const h = 1e-6;
    const { dtau_dq, dtau_dqd } = m.tau_derivatives(q, qd, qdd, []);
    const tau = (qq: number[], vv: number[]) => Array.from(m.tau(qq, vv, qdd, []) as number[]);
    const scale = Math.max(...tau(q, qd).map(Math.abs));
    for (let k = 0; k < nv; k++) {
      const a = tau(plus(k, h), qd);
      const b = tau(plus(k, -h), qd);
      const col = a.map((x, i) => (x - b[i]!) / (2 * h));
      const got = Array.from({ length: nv }, (_, i) => dtau_dq[i * nv + k] as number);
      expect(relativeError(got, col, scale), `dtau_dq column ${k}`).toBeLessThan(1e-6);
      const vp = [...qd];
      const vm = [...qd];
      vp[k] = vp[k]! + h;
      vm[k] = vm[k]! - h;
      const [c, e] = [tau(q, vp), tau(q, vm)];
      const colv = c.map((x, i) => (x - e[i]!) / (2 * h));
      const gotv = Array.from({ length: nv }, (_, i) => dtau_dqd[i * nv + k] as number);
      expect(relativeError(gotv, colv, scale), `dtau_dqd column ${k}`).toBeLessThan(1e-6);
    }
  });

  it("the gripper's printed equations: exact mimics replaced, the others kept with their relation", () => {
    const robot = parseRobotOrThrow(importUrdf(read('gripper-mimic.urdf')).doc);
    const out = cli('derive', writeRobot('gripper.json', robot));
    expect(out.status, out.err).toBe(0);
    expect(out.out).toMatch(/^# gripper_mimic .*: 2 joints \(RR\)/m);
    expect(out.out).toContain(
      '# coupled (mimic): the equations are in the 2 independent joints 1, 2; q3 = -q2 ("left_inner_finger_joint"), replaced; q4 = 0.02*q2 ("left_pad_joint"), its own q4 stay, with that value',
    );
    expect(out.out).toMatch(/q7 = 0\.5\*q2 \+ 0\.1 \("thumb_joint"\), its own S7, C7 stay/);
    // the replaced joints' variables are gone from the equations; the kept ones remain
    const equations = out.out.split('## Transform')[0]!;
    expect(equations).not.toMatch(/\b[SC][356]\b|S23|C56/);
    expect(equations).toMatch(/\bS7\b|\bC7\b/);
    expect(equations).toMatch(/^tau2 = /m);
    expect(equations).not.toMatch(/^tau3 = /m);
  });
});

/** A robot document file for the command line. */
function writeRobot(name: string, robot: RobotModel | Record<string, unknown>): string {
  const p = join(dir, name);
  const doc =
    'links' in robot && Array.isArray(robot.links) && 'symbols' in robot
      ? robotDocument(robot as RobotModel)
      : robot;
  writeFileSync(p, JSON.stringify(doc));
  return p;
}

/** A parsed robot back as a document (its parameters by their source text). */
function robotDocument(r: RobotModel): Record<string, unknown> {
  const text = (p: { source: string }) => p.source;
  return {
    name: r.name,
    convention: r.convention,
    inertiaFrame: r.inertiaFrame,
    gravity: r.gravity.map(text),
    values: r.values,
    ...(r.coupling ? { coupling: r.coupling } : {}),
    links: r.links.map((l, i) => ({
      ...(l.name ? { name: l.name } : {}),
      type: l.type,
      ...(l.parent !== undefined ? { parent: l.parent + 1 } : {}),
      ...(l.origin
        ? {
            xyz: l.origin.xyz.map(text),
            rpy: l.origin.rpy.map(text),
            axis: l.origin.axis.map(text),
          }
        : { theta: text(l.theta), d: text(l.d), a: text(l.a), alpha: text(l.alpha) }),
      mass: text(l.mass),
      com: l.com.map(text),
      inertia: Object.fromEntries(Object.entries(l.inertia).map(([k, v]) => [k, text(v)])),
      Ia: text(l.Ia),
      friction: { viscous: text(l.friction.viscous), coulomb: text(l.friction.coulomb) },
      ...(l.limits ? { limits: l.limits } : {}),
      ...(l.mimic ? { mimic: { ...l.mimic, joint: l.mimic.joint + 1 } } : {}),
      ...(i < 0 ? {} : {}),
    })),
  };
}

describe('random coupled trees against the explicit projection', () => {
  const cases: [string, CoupledCase][] = [
    ...(
      [
        [4, 'urdf', true, [1]],
        [5, 'standard', false, [0, 3]],
        [6, 'modified', true, [2, 4, 5]],
        [3, 'urdf', false, [2]],
      ] as const
    ).map(
      ([n, convention, tree, mimics], k) =>
        [
          `mimic ${n} ${convention}${tree ? ' tree' : ''}`,
          randomMimicRobot(
            rng(510 + k),
            { n, convention, tree, friction: true, symbolic: k === 1 ? 0.5 : 0 },
            mimics,
          ),
        ] as [string, CoupledCase],
    ),
    [
      'coupling matrix (a differential wrist)',
      randomMatrixRobot(
        rng(530),
        { n: 3, convention: 'urdf', friction: false },
        [
          [1, 0],
          [0.5, 0.5],
          [0.5, -0.5],
        ],
        [0, 0, 0.1],
      ),
    ],
  ];
  // a mimic of a mimic (q3 = -q2 + 0.1, q2 = 0.5 q1): G's rows made transitive
  const doc = randomRobot(rng(540), { n: 4, convention: 'urdf', tree: true }) as {
    links: Record<string, unknown>[];
  };
  doc.links[1] = { ...doc.links[1], mimic: { joint: 1, multiplier: 0.5 } };
  doc.links[2] = { ...doc.links[2], mimic: { joint: 2, multiplier: -1, offset: 0.1 } };
  cases.push([
    'a mimic of a mimic',
    {
      robot: parseRobotOrThrow(doc),
      tree: parseRobotOrThrow({
        ...doc,
        links: doc.links.map(({ mimic: _, ...l }) => l),
      }),
      G: [
        [1, 0],
        [0.5, 0],
        [-0.5, 0],
        [0, 1],
      ],
      q0: [0, 0, 0.1, 0],
    },
  ]);

  for (const [id, c] of cases)
    it(`${id}: numeric, generated recursion${c.robot.coupling ? '' : ' and closed form'} to 1e-9`, () => {
      const m = c.G[0]!.length;
      const nr = numericRobot(c.tree);
      const d = c.robot.coupling ? undefined : derive(c.robot);
      for (const s of seededStates(m, 3, 77)) {
        const t = newtonEulerDynamics(
          nr,
          lift(c, s.q, true),
          lift(c, s.qd, false),
          lift(c, s.qdd, false),
        );
        const ref = {
          tau: pushDown(c, t.tau),
          M: pushDownMatrix(c, t.M),
          G: pushDown(c, t.G),
          Cqd: pushDown(c, t.Cqd),
        };
        const { ne, recursion } = routes(c.robot, s);
        const got: [string, Record<'tau' | 'M' | 'G' | 'Cqd', number[] | number[][]>][] = [
          ['newton-euler', ne],
          ['recursion', { ...recursion, tau: recursion.tau.map((x, i) => x + friction(c, s)[i]!) }],
        ];
        if (d) got.push(['closed form', evaluateDerivation(d, s)]);
        const floor = 1e-6 * Math.max(...ref.tau.map(Math.abs));
        for (const [route, r] of got)
          for (const x of ['tau', 'M', 'G', 'Cqd'] as const)
            expect(relativeError(r[x], ref[x], floor), `${route} ${x}`).toBeLessThan(1e-9);
      }
    });

  /** Gᵀ τ_f(G ẏ), the friction the recursion's M, C q̇, G leave out. */
  function friction(c: CoupledCase, s: { qd: number[] }): number[] {
    const qd = lift(c, s.qd, false);
    const nr = numericRobot(c.tree);
    return pushDown(
      c,
      nr.links.map((l, i) => l.viscous * qd[i]! + l.coulomb * Math.sign(qd[i]!)),
    );
  }
});

describe('coupled joints on the command line', () => {
  const c = randomMimicRobot(rng(560), { n: 4, convention: 'urdf', tree: true }, [2]);
  const file = writeRobot('coupled.json', robotDocument(c.robot));
  const states = join(dir, 'coupled-states.json');
  writeFileSync(states, JSON.stringify({ states: seededStates(3, 2, 5) }));

  it('eval: the three methods agree, in the independent joints', () => {
    const by = (method: string) => {
      const r = cli('eval', file, states, '--method', method);
      expect(r.status, r.err).toBe(0);
      return JSON.parse(r.out).results as { tau: number[]; M: number[][] }[];
    };
    const [sym, rec, ne] = ['symbolic', 'recursion', 'newton-euler'].map(by);
    expect(sym![0]!.tau).toHaveLength(3);
    for (const other of [rec!, ne!])
      other.forEach((r, k) => {
        expect(relativeError(r.tau, sym![k]!.tau)).toBeLessThan(1e-9);
        expect(relativeError(r.M, sym![k]!.M)).toBeLessThan(1e-9);
      });
    const wrong = join(dir, 'wrong-states.json');
    writeFileSync(wrong, JSON.stringify({ states: seededStates(4, 1, 5) }));
    const bad = cli('eval', file, wrong);
    expect(bad.status).toBe(2);
    expect(bad.err).toMatch(
      /states\[0\]\.q: .*the robot has 3 independent joints \(1, 2, 4\), one value each; joint 3 = /,
    );
  });

  it('eval --frames and wrenches: J_y = J G, tau_ext = G^T J^T w, from the tree at q(y)', () => {
    const w = { frame: 'link4', force: [1.5, -2, 0.5], moment: [0.1, 0.3, -0.2] };
    const s = seededStates(3, 1, 21)[0]!;
    const withWrench = join(dir, 'coupled-wrench.json');
    writeFileSync(withWrench, JSON.stringify({ states: [{ ...s, wrenches: [w] }] }));
    const r = cli('eval', file, withWrench, '--frames', 'link4');
    expect(r.status, r.err).toBe(0);
    const got = JSON.parse(r.out).results[0] as {
      tauExt: number[];
      frames: Record<string, { J: { world: number[][] } }>;
      Jcom: number[][];
    };
    // by hand, on the tree every joint its own
    const tree = numericRobot(c.tree);
    const q = lift(c, s.q, true);
    const qd = lift(c, s.qd, false);
    const f = framesAtState(c.tree, tree, ['link4'], q, qd);
    const times = (J: number[][]) => J.map((row) => pushDown(c, row));
    expect(relativeError(got.frames.link4!.J.world, times(f.frames.link4!.J.world))).toBeLessThan(
      1e-12,
    );
    expect(relativeError(got.Jcom, times(f.Jcom))).toBeLessThan(1e-12);
    const ext = externalTorques(
      tree,
      resolveWrenches(
        c.tree,
        readWrenches([w], 'w', (path, m) => {
          throw new Error(`${path}: ${m}`);
        }),
      ),
      q,
    );
    expect(relativeError(got.tauExt, pushDown(c, ext))).toBeLessThan(1e-12);
  });

  it('simulate: in the independent joints, the energy kept without friction or torque', () => {
    const r = cli(
      'simulate',
      file,
      '--t',
      '1',
      '--dt',
      '0.001',
      '--every',
      '100',
      '--q0',
      '0.3,-0.2,0.1',
    );
    expect(r.status, r.err).toBe(0);
    const out = JSON.parse(r.out) as { q: number[][]; energy: number[] };
    expect(out.q[0]).toHaveLength(3);
    const e = out.energy;
    const scale = Math.max(...e.map(Math.abs), 1e-9);
    expect(Math.max(...e.map((x) => Math.abs(x - e[0]!))) / scale).toBeLessThan(1e-6);
  });

  it('export --format urdf writes the <mimic> tags: imported back, the same mechanism', () => {
    const out = cli('export', file, '--format', 'urdf');
    expect(out.status, out.err).toBe(0);
    expect(out.out).toMatch(/<mimic joint="joint\d" multiplier="[-\d.e]+" offset="[-\d.e]+"\/>/);
    // (gravity in the file's comment only: given again, as the random robot tilts it)
    const gravity = numericRobot(c.robot).gravity;
    const back = parseRobotOrThrow(importUrdf(out.out, { snap: false, gravity }).doc);
    const [a, b] = [couplingOf(c.robot)!, couplingOf(back)!];
    expect(b.m).toBe(a.m);
    // the tree comes back in the importer's depth-first order: its y matched by joint name
    const at = b.independent!.map((i) =>
      a.independent!.indexOf(Number(back.links[i]!.name!.replace('joint', '')) - 1),
    );
    const pick = (x: readonly number[]) => at.map((k) => x[k]!);
    for (const s of seededStates(a.m, 2, 9)) {
      const x = coupledDynamicsAtState(numericRobot(c.robot), a, s.q, s.qd, s.qdd);
      const y = coupledDynamicsAtState(numericRobot(back), b, pick(s.q), pick(s.qd), pick(s.qdd));
      expect(relativeError(y.tau, pick(x.tau))).toBeLessThan(1e-9);
      expect(
        relativeError(
          y.M,
          at.map((i) => pick(x.M[i]!)),
        ),
      ).toBeLessThan(1e-9);
    }
  });

  it('the routes written for independent joints refuse, naming the mimic', () => {
    for (const args of [
      ['derive', file, '--format', 'steps'],
      ['derive', file, '--coordinates', 'absolute'],
      ['codegen', file, '--lang', 'c', '--params', 'grouped'],
      ['codegen', file, '--lang', 'c', '--functions', 'tau,fk'],
      ['derive', file, '--frames', 'link4'],
    ]) {
      const r = cli(...args);
      expect(r.status, args.join(' ')).toBe(2);
      expect(r.err).toMatch(/links\[2\]\.mimic: couples the joints: .* not yet for coupled ones/);
    }
  });
});

describe('bad coupling input', () => {
  const link = (extra: Record<string, unknown> = {}) => ({
    type: 'R',
    a: 0.3,
    mass: 1,
    inertia: { xx: 0.01, yy: 0.01, zz: 0.01 },
    ...extra,
  });
  const robot = (links: unknown[], more: Record<string, unknown> = {}) =>
    parseRobot({ links, ...more });
  const message = (r: ReturnType<typeof parseRobot>) =>
    r.ok ? '' : r.errors.map((e) => `${e.path}: ${e.message}`).join('\n');

  it('each problem names its field', () => {
    const cases: [ReturnType<typeof parseRobot>, RegExp][] = [
      [
        robot([link(), link({ mimic: { joint: 7 } })]),
        /links\[1\]\.mimic\.joint: names no joint of this robot: 7/,
      ],
      [
        robot([link(), link({ mimic: { joint: 'elbow' } })]),
        /links\[1\]\.mimic\.joint: names no joint .*"elbow"/,
      ],
      [
        robot([link(), link({ mimic: { joint: 2 } })]),
        /links\[1\]\.mimic\.joint: is this joint itself/,
      ],
      [
        robot([link(), link({ mimic: { joint: 3 } }), link({ mimic: { joint: 2 } })]),
        /links\[1\]\.mimic\.joint: makes a loop of mimic joints/,
      ],
      [
        robot([link(), link({ mimic: { joint: 1, multiplier: 0 } })]),
        /links\[1\]\.mimic\.multiplier: is 0/,
      ],
      [
        robot([link(), link({ mimic: { joint: 1, gain: 2 } })]),
        /links\[1\]\.mimic\.gain: unknown field/,
      ],
      [
        robot([link(), link({ mimic: { joint: 1 } })], { coupling: { matrix: [[1], [1]] } }),
        /coupling: and links' "mimic" both couple the joints/,
      ],
      [
        robot([link(), link(), link()], {
          coupling: {
            matrix: [
              [1, 2],
              [2, 4],
              [0.5, 1],
            ],
          },
        }),
        /coupling\.matrix: is singular: column 2 depends on the columns before it/,
      ],
      [
        robot([link(), link()], { coupling: { matrix: [[1], [1], [1]] } }),
        /coupling\.matrix: has 3 rows; it needs one per joint \(2\)/,
      ],
      [
        robot([link(), link()], { coupling: { matrix: [[1], [1]], offset: [0] } }),
        /coupling\.offset: must be 2 finite numbers/,
      ],
    ];
    for (const [r, re] of cases) {
      expect(r.ok).toBe(false);
      expect(message(r)).toMatch(re);
    }
  });

  it('simulate refuses friction on a joint that moves with several coordinates, naming it', () => {
    const doc = {
      links: [link(), link({ friction: { viscous: 0.1 } })],
      coupling: {
        matrix: [
          [1, 0],
          [0.5, 0.5],
        ],
      },
    };
    const p = join(dir, 'differential-friction.json');
    writeFileSync(p, JSON.stringify(doc));
    const r = cli('simulate', p, '--t', '0.01');
    expect(r.status).toBe(2);
    expect(r.err).toMatch(
      /links\[1\]\.friction: joint 2 moves with 2 coupled coordinates, and the simulation's friction is per coordinate/,
    );
    // eval has it exactly
    const s = join(dir, 'differential-states.json');
    writeFileSync(s, JSON.stringify({ states: seededStates(2, 1, 3) }));
    expect(cli('eval', p, s).status).toBe(0);
  });

  it('a URDF mimic of a joint that is not imported names both', () => {
    const urdf = `<robot name="r"><link name="a"/><link name="b"><inertial><mass value="1"/><inertia ixx="1" iyy="1" izz="1" ixy="0" ixz="0" iyz="0"/></inertial></link><link name="c"><inertial><mass value="1"/><inertia ixx="1" iyy="1" izz="1" ixy="0" ixz="0" iyz="0"/></inertial></link>
<joint name="j1" type="fixed"><parent link="a"/><child link="b"/></joint>
<joint name="j2" type="revolute"><parent link="b"/><child link="c"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j1"/></joint></robot>`;
    expect(() => importUrdf(urdf, { convention: 'urdf' })).toThrow(UrdfError);
    expect(() => importUrdf(urdf, { convention: 'urdf' })).toThrow(
      /joint "j2": <mimic joint="j1"> names no movable joint that is imported/,
    );
    expect(() => importUrdf(urdf.replace('<mimic joint="j1"/>', '<mimic/>'))).toThrow(
      /<mimic joint> is missing/,
    );
  });
});
