/**
 * Frames (issue 31 parts 1-2): every URDF link is a named frame (merged fixed links at their
 * poses), and at a state a frame's pose, its Jacobian in LOCAL, WORLD and LOCAL_WORLD_ALIGNED,
 * its drift (classical acceleration at q̈ = 0), the centre of mass and its Jacobian agree with
 * Pinocchio (framesForwardKinematics, getFrameJacobian, getFrameClassicalAcceleration,
 * centerOfMass, jacobianCenterOfMass; Λ against the inverse of J M⁻¹ Jᵀ from its crba M and
 * J, to 1e-8) to 1e-9 on the fixture URDFs, random URDF trees and a
 * 101-joint robot; on random robots of both DH conventions with prismatic joints, against
 * central differences of the pose (J) and of J along q̇ (the drift). Λ against the inverse
 * of J M⁻¹ Jᵀ, and null for a foot that cannot move in six directions. Bad frames name the
 * frame and the field.
 */
import { mkdtempSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { afterAll, describe, expect, it } from 'vitest';
import { massMatrixN } from '../../src/numeric/newton-euler';
import { potentialN } from '../../src/numeric/forward-model';
import { framesAtState, operationalInertia } from '../../src/numeric/frames';
import { numericRobot } from '../../src/numeric/numeric-robot';
import { parseRobot, parseRobotOrThrow } from '../../src/robot/parse';
import type { RobotModel } from '../../src/robot/types';
import { importUrdf } from '../../src/urdf/urdf-import';
import { cli } from '../helpers/cli';
import { hasPinocchio, runPinocchioScript } from '../helpers/pinocchio';
import { relativeError } from '../helpers/compare';
import { URDF_DIR } from '../helpers/paths';
import { FRAME_URDF_CASES as URDF_CASES } from '../helpers/frame-urdfs';
import { rng } from '../helpers/random';
import { randomRobot, randomState } from '../helpers/random-robot';

const dir = mkdtempSync(join(tmpdir(), 'dynagen-frames-'));
afterAll(() => rmSync(dir, { recursive: true, force: true }));
const read = (f: string) => readFileSync(join(URDF_DIR, f), 'utf8');

describe('frames', () => {
  it('import keeps every URDF link as a named frame, merged links at their poses', () => {
    const doc = importUrdf(read('panda.urdf'), { tip: 'panda_hand' }).doc as {
      frames: { name: string; link: number; xyz: number[] }[];
    };
    const names = doc.frames.map((f) => f.name);
    for (const l of ['panda_link0', 'panda_link7', 'panda_link8', 'panda_hand', 'panda_hand_tcp'])
      expect(names).toContain(l);
    const tcp = doc.frames.find((f) => f.name === 'panda_hand_tcp')!;
    expect(tcp.link).toBe(7);
    expect(tcp.xyz[2]).toBeCloseTo(0.107 + 0.1034, 12);
    expect(doc.frames.find((f) => f.name === 'panda_link0')!.link).toBe(0);
  });

  describe.skipIf(!hasPinocchio && !process.env.CI)('against Pinocchio', () => {
    it.each(URDF_CASES)(
      '$id: pose, J (three references), drift, com and Jcom to 1e-9',
      ({ id, text, options, frames }) => {
        // the file's numbers as written, as Pinocchio reads them
        const model = parseRobotOrThrow(importUrdf(text, { ...options, snap: false }).doc);
        const nr = numericRobot(model);
        const n = model.links.length;
        const names =
          frames.length > 0
            ? frames
            : model.frames!.filter((_, k) => k % 3 === 0).map((f) => f.name);
        const r = rng(77);
        const states = Array.from({ length: 3 }, () => randomState(r, n));
        const file = join(dir, `${id.replace(/\W+/g, '_')}`);
        const py = runPinocchioScript(
          'urdf_frames.py',
          file,
          text,
          { states, names: model.links.map((l) => l.name) },
          [...names],
        );
        expect(py.stderr).toBe('');
        const pin = JSON.parse(py.stdout).results as {
          frames: Record<
            string,
            {
              pose: number[][];
              J: Record<string, number[][]>;
              drift: number[];
              Lambda: number[][] | null;
              LambdaPosition: number[][] | null;
            }
          >;
          com: number[];
          Jcom: number[][];
        }[];
        states.forEach((s, k) => {
          const ours = framesAtState(model, nr, names, s.q, s.qd);
          for (const f of names) {
            const a = ours.frames[f]!;
            const b = pin[k]!.frames[f]!;
            expect(relativeError(a.pose, b.pose), `${f} pose`).toBeLessThan(1e-9);
            for (const ref of ['local', 'world', 'local_world_aligned'] as const)
              expect(relativeError(a.J[ref], b.J[ref]!), `${f} J ${ref}`).toBeLessThan(1e-9);
            // (a drift that is exactly 0 here, a link on one prismatic joint, is round-off of
            // 1e-8 m/s² in Pinocchio's: compared at the scale of the states' accelerations, 1)
            expect(relativeError(a.drift, b.drift, 1), `${f} drift`).toBeLessThan(1e-9);
            // Λ from Pinocchio's M and J (numpy's inverse): null together, else equal
            for (const key of ['Lambda', 'LambdaPosition'] as const) {
              expect(a[key] === null, `${f} ${key} null`).toBe(b[key] === null);
              if (a[key] && b[key])
                expect(relativeError(a[key], b[key]), `${f} ${key}`).toBeLessThan(1e-8);
            }
          }
          expect(relativeError(ours.com, pin[k]!.com)).toBeLessThan(1e-9);
          expect(relativeError(ours.Jcom, pin[k]!.Jcom)).toBeLessThan(1e-9);
        });
      },
    );
  });

  it.each([
    ['standard', 5],
    ['modified', 6],
    ['urdf', 4],
  ] as const)(
    'random %s-convention robots with prismatic joints: J and drift against central differences',
    (convention, n) => {
      for (let seed = 0; seed < 3; seed++) {
        const model = parseRobotOrThrow({
          ...randomRobot(rng(400 + seed * 7 + n), { n, convention }),
          frames: [{ name: 'tool', link: n, xyz: [0.1, -0.05, 0.2], rpy: [0.3, -0.2, 1.1] }],
        });
        const nr = numericRobot(model);
        const s = randomState(rng(900 + seed), n);
        const at = (q: number[]) => framesAtState(model, nr, ['tool'], q, s.qd).frames.tool!;
        const here = at(s.q);
        const h = 1e-6;
        for (let j = 0; j < n; j++) {
          const up = s.q.map((x, i) => (i === j ? x + h : x));
          const dn = s.q.map((x, i) => (i === j ? x - h : x));
          const [P, Q] = [at(up).pose, at(dn).pose];
          const dp = [0, 1, 2].map((r) => (P[r]![3]! - Q[r]![3]!) / (2 * h));
          // ω× = Ṙ Rᵀ
          const R = here.pose;
          const dR = [0, 1, 2].map((r) => [0, 1, 2].map((c) => (P[r]![c]! - Q[r]![c]!) / (2 * h)));
          const W = [0, 1, 2].map((r) =>
            [0, 1, 2].map((c) => dR[r]!.reduce((a, x, k) => a + x * R[c]![k]!, 0)),
          );
          const w = [W[2]![1]!, W[0]![2]!, W[1]![0]!];
          const col = here.J.local_world_aligned.map((row) => row[j]!);
          expect(relativeError(col, [...dp, ...w], 1)).toBeLessThan(1e-7);
        }
        // drift = J̇ q̇: J along q̇
        const Jp = at(s.q.map((x, i) => x + h * s.qd[i]!)).J.local_world_aligned;
        const Jm = at(s.q.map((x, i) => x - h * s.qd[i]!)).J.local_world_aligned;
        const drift = Jp.map((row, r) =>
          row.reduce((a, x, k) => a + ((x - Jm[r]![k]!) / (2 * h)) * s.qd[k]!, 0),
        );
        expect(relativeError(here.drift, drift, 1)).toBeLessThan(1e-6);
      }
    },
  );

  it('Λ is the inverse of J M⁻¹ Jᵀ; a 3-joint leg’s foot has no 6 × 6 Λ (null, with a note)', () => {
    const model = parseRobotOrThrow(importUrdf(read('panda.urdf'), { tip: 'panda_hand' }).doc);
    const nr = numericRobot(model);
    const s = randomState(rng(5), 7);
    const f = framesAtState(model, nr, ['panda_hand_tcp'], s.q, s.qd);
    const J = f.frames.panda_hand_tcp!.J.local;
    const M = massMatrixN(nr, s.q);
    const L = f.frames.panda_hand_tcp!.Lambda!;
    // Λ (J M⁻¹ Jᵀ) = E: with A = J M⁻¹ Jᵀ from Λ's own definition, through M J-columns solves
    const Minv = invert(M);
    const A = J.map((a) =>
      J.map((b) =>
        a.reduce((s2, x, i) => s2 + x * b.reduce((t, y, k) => t + Minv[i]![k]! * y, 0), 0),
      ),
    );
    const E = L.map((row) => A[0]!.map((_, c) => row.reduce((s2, x, k) => s2 + x * A[k]![c]!, 0)));
    expect(
      relativeError(
        E,
        [0, 1, 2, 3, 4, 5].map((r) => [0, 1, 2, 3, 4, 5].map((c) => (r === c ? 1 : 0))),
      ),
    ).toBeLessThan(1e-8);
    // a 3R leg: its foot cannot move in six directions
    const leg = parseRobotOrThrow({
      ...randomRobot(rng(9), { n: 3, convention: 'modified' }),
      frames: [{ name: 'foot', link: 3, xyz: [0.2, 0, 0], rpy: [0, 0, 0] }],
    });
    const foot = framesAtState(leg, numericRobot(leg), ['foot'], [0.3, 0.5, -0.4], [0, 0, 0]);
    expect(foot.frames.foot!.Lambda).toBeNull();
    expect(foot.notes[0]).toMatch(
      /^frame "foot": 6 × 6 J M⁻¹ Jᵀ is singular \(smallest singular value .*\).*Lambda is null/,
    );
    expect(foot.frames.foot!.LambdaPosition).not.toBeNull();
    expect(operationalInertia([[2]], [[0, 0].slice(0, 1)])).toEqual({ smallest: 0 });
  });

  it('manipulability: a planar 2R arm’s σ1 σ2 = l1 l2 |sin q2|; a 7-joint arm has three', () => {
    const model = parseRobotOrThrow({
      convention: 'standard',
      links: [
        { type: 'R', a: 0.7, mass: 1, com: [-0.35, 0, 0] },
        { type: 'R', a: 0.4, mass: 1, com: [-0.2, 0, 0] },
      ],
      frames: [{ name: 'tip', link: 2 }],
    });
    for (const q2 of [0.3, -1.2, 2.5]) {
      const m = framesAtState(model, numericRobot(model), ['tip'], [0.4, q2], [0, 0]).frames.tip!
        .manipulability;
      expect(m.singularValues).toHaveLength(2);
      expect(m.yoshikawa).toBeCloseTo(0.7 * 0.4 * Math.abs(Math.sin(q2)), 12);
    }
    const panda = parseRobotOrThrow(importUrdf(read('panda.urdf'), { tip: 'panda_hand' }).doc);
    const s = randomState(rng(8), 7);
    const m = framesAtState(panda, numericRobot(panda), ['panda_hand_tcp'], s.q, s.qd).frames
      .panda_hand_tcp!.manipulability;
    expect(m.singularValues).toHaveLength(3);
    expect(m.singularValues[0]).toBeGreaterThanOrEqual(m.singularValues[1]!);
  });

  it('eval --frames prints each state’s frames, com and Jcom; names the frame it cannot find', () => {
    const text = read('panda.urdf');
    const doc = join(dir, 'panda.json');
    // each finger its own joint: --frames is for independent joints so far
    writeFileSync(doc, JSON.stringify(importUrdf(text, { mimic: false }).doc));
    const states = join(dir, 'panda-states.json');
    writeFileSync(states, JSON.stringify({ states: [randomState(rng(3), 9)] }));
    const out = cli(
      'eval',
      doc,
      states,
      '--method',
      'recursion',
      '--frames',
      'panda_hand_tcp,link2',
    );
    // link 2 moves with two joints: no Λ, and the note says why, once per frame and size
    expect(out.err.trim().split('\n')).toEqual([
      expect.stringMatching(/^dynagen: note: frame "link2": 6 × 6 J M⁻¹ Jᵀ is singular/),
      expect.stringMatching(/^dynagen: note: frame "link2": 3 × 3 J M⁻¹ Jᵀ is singular/),
    ]);
    const r = JSON.parse(out.out).results[0];
    expect(r.frames.link2.Lambda).toBeNull();
    expect(r.frames.panda_hand_tcp.Lambda).toHaveLength(6);
    expect(Object.keys(r.frames)).toEqual(['panda_hand_tcp', 'link2']);
    expect(r.frames.panda_hand_tcp.pose).toHaveLength(4);
    expect(r.frames.panda_hand_tcp.J.world).toHaveLength(6);
    expect(r.frames.panda_hand_tcp.J.world[0]).toHaveLength(9);
    expect(r.com).toHaveLength(3);
    expect(r.Jcom).toHaveLength(3);
    const bad = cli('eval', doc, states, '--frames', 'gripper');
    expect(bad.status).toBe(2);
    expect(bad.err).toMatch(/frames: there is no frame "gripper"/);
  });

  it('a DH table’s tool: shorthand for the frame "tool" on the last link', () => {
    const base = randomRobot(rng(2), { n: 3, convention: 'standard' });
    const model = parseRobotOrThrow({ ...base, tool: { xyz: [0, 0, 0.1] } });
    expect(model.frames).toHaveLength(1);
    expect(model.frames![0]!.name).toBe('tool');
    expect(model.frames![0]!.link).toBe(2);
    const at = framesAtState(
      model,
      numericRobot(model),
      ['tool', 'link3'],
      [0.1, 0.2, 0.3],
      [0, 0, 0],
    );
    const [T, L] = [at.frames.tool!.pose, at.frames.link3!.pose];
    // 0.1 along link 3's z
    expect([0, 1, 2].map((r) => T[r]![3]! - L[r]![3]!)).toEqual(
      [0, 1, 2].map((r) => expect.closeTo(0.1 * L[r]![2]!, 12)),
    );
    for (const [tool, frames, re] of [
      [{ xyz: [0, 0] }, undefined, /^tool\.xyz: must be an array of 3 expressions/],
      [{ offset: 1 }, undefined, /^tool\.offset: unknown field/],
      [[0, 0, 1], undefined, /^tool: must be an object/],
      [{}, [{ name: 'tool', link: 1 }], /^tool: a frame named "tool" is in frames too/],
    ] as const) {
      const r = parseRobot({ ...base, tool, ...(frames ? { frames } : {}) });
      expect(r.ok).toBe(false);
      if (!r.ok) expect(`${r.errors[0]!.path}: ${r.errors[0]!.message}`).toMatch(re);
    }
  });

  it('bad frames in the file: one message naming the frame and the field', () => {
    const base = randomRobot(rng(1), { n: 2, convention: 'standard' });
    const cases: [unknown, RegExp][] = [
      [[{ name: 'tool', link: 3 }], /^frames\[0\]\.link: frame "tool": there is no link 3/],
      [
        [{ name: 'tool', link: 'hand' }],
        /^frames\[0\]\.link: frame "tool": there is no link "hand"/,
      ],
      [
        [
          { name: 'a', link: 1 },
          { name: 'a', link: 2 },
        ],
        /^frames\[1\]\.name: frame "a": the name is used by another frame/,
      ],
      [
        [{ name: 'tool', link: 1, xyz: [1, 2] }],
        /^frames\[0\]\.xyz: must be an array of 3 expressions/,
      ],
      [[{ name: '', link: 1 }], /^frames\[0\]\.name: must be a name/],
      [[{ name: 'x', link: 1, offset: 2 }], /^frames\[0\]\.offset: unknown field/],
    ];
    for (const [frames, re] of cases) {
      const r = parseRobot({ ...base, frames });
      expect(r.ok).toBe(false);
      if (!r.ok) expect(`${r.errors[0]!.path}: ${r.errors[0]!.message}`).toMatch(re);
    }
    // a frame on a link named by its URDF link's frame (at the link's own frame)
    const tree = importUrdf(read('panda.urdf')).doc as { frames: object[] };
    const withTool = parseRobotOrThrow({
      ...tree,
      frames: [...tree.frames, { name: 'tool', link: 'panda_link4', xyz: [0, 0, 0.1] }],
    });
    expect(withTool.frames!.find((f) => f.name === 'tool')!.link).toBe(3);
    // a symbolic tool length without a value: named where numbers are needed
    const model: RobotModel = parseRobotOrThrow({
      ...base,
      frames: [{ name: 'tool', link: 2, xyz: [0, 0, 'Lt'] }],
    });
    expect(() => framesAtState(model, numericRobot(model), ['tool'], [0, 0], [0, 0])).toThrow(
      /frame "tool": .*Lt/,
    );
  });
});

function invert(M: number[][]): number[][] {
  const n = M.length;
  const A = M.map((r, i) => [...r, ...r.map((_, j) => (i === j ? 1 : 0))]);
  for (let c = 0; c < n; c++) {
    let p = c;
    for (let r = c + 1; r < n; r++) if (Math.abs(A[r]![c]!) > Math.abs(A[p]![c]!)) p = r;
    [A[c], A[p]] = [A[p]!, A[c]!];
    const d = A[c]![c]!;
    A[c] = A[c]!.map((x) => x / d);
    for (let r = 0; r < n; r++)
      if (r !== c) {
        const f = A[r]![c]!;
        A[r] = A[r]!.map((x, k) => x - f * A[c]![k]!);
      }
  }
  return A.map((r) => r.slice(n));
}

describe('one forward kinematics', () => {
  it('the potential of a tree: two 1 m, 1 kg pendulums on the base, gravity in their plane', () => {
    const pendulum = {
      type: 'R',
      parent: 0,
      xyz: [0, 0, 0],
      rpy: [0, 0, 0],
      axis: [0, 0, 1],
      mass: 1,
      com: [0.5, 0, 0],
    };
    const model = parseRobotOrThrow({
      convention: 'urdf',
      gravity: [0, -9.81, 0],
      links: [pendulum, pendulum],
    });
    // V = −Σ m g·c = 9.81 · 0.5 (sin 0.7 + sin(−0.3)): the second hangs from the base, not
    // from the first (which gave 11.39 J)
    const expected = 9.81 * 0.5 * (Math.sin(0.7) + Math.sin(-0.3));
    expect(potentialN(numericRobot(model), [0.7, -0.3])).toBeCloseTo(expected, 12);
    expect(expected).toBeCloseTo(1.71, 2);
  });
});
