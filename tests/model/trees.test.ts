/**
 * Robots that branch (issue 21, part 2): the robot format's `parent`, the closed form of a
 * tree (D block-diagonal across branches that meet only at the base, exactly), random trees
 * of up to 12 joints against the numeric Newton-Euler over the tree, the generated recursion
 * against the same, and URDF trees imported whole against a Newton-Euler written on the URDF
 * itself and against Pinocchio.
 */
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import { recursionSpec } from '../../src/codegen/simulation-spec';
import { derive } from '../../src/dynamics/derive';
import { instantiate } from '../../src/numeric/compiled-dynamics';
import { evaluateDerivation } from '../../src/numeric/evaluate-derivation';
import { newtonEulerDynamics } from '../../src/numeric/newton-euler';
import { numericRobot } from '../../src/numeric/numeric-robot';
import { parseRobot, parseRobotOrThrow } from '../../src/robot/parse';
import { importUrdf } from '../../src/urdf/urdf-import';
import { armPose } from '../../src/view3d/kinematics';
import { relativeError } from '../helpers/compare';
import { URDF_DIR } from '../helpers/paths';
import { rng } from '../helpers/random';
import { randomRobot, randomState } from '../helpers/random-robot';
import { urdfPieces } from '../helpers/random-urdf';
import { urdfDynamics, type V } from '../helpers/urdf-tree';

const EXAMPLES = join(__dirname, '..', '..', 'examples');

/** M (row-major), G and C q̇ of the generated recursion at a state. */
function generatedAt(
  model: ReturnType<typeof instantiate>,
  n: number,
  s: { q: number[]; qd: number[] },
): { M: number[]; G: number[]; Cqd: number[] } {
  const [M, Cqd, G] = [new Float64Array(n * n), new Float64Array(n), new Float64Array(n)];
  model.evaluate(s.q, s.qd, M, Cqd, G);
  return { M: Array.from(M), G: Array.from(G), Cqd: Array.from(Cqd) };
}
const example = (f: string) => JSON.parse(readFileSync(join(EXAMPLES, f), 'utf8'));

describe('the robot format: parent', () => {
  const two = example('two-branch.json');
  it('is 1-based, 0 for the base; absent, the link before', () => {
    const robot = parseRobotOrThrow(two);
    expect(robot.links.map((l) => l.parent)).toEqual([
      undefined,
      undefined,
      -1,
      undefined,
      undefined,
      undefined,
    ]);
    // writing the default changes nothing
    const explicit = structuredClone(two);
    explicit.links[1].parent = 1;
    expect(parseRobotOrThrow(explicit).links).toEqual(robot.links);
  });
  it.each([
    [3, 'must be the number of a link before this one (1 … 2) or 0 for the base, not 3'],
    [-1, 'not -1'],
    [1.5, 'not 1.5'],
    ['1', 'not "1"'],
  ])('refuses parent %j on the third link, naming the field', (parent, message) => {
    const doc = structuredClone(two);
    doc.links[2].parent = parent;
    const r = parseRobot(doc);
    expect(r.ok).toBe(false);
    if (!r.ok) {
      expect(r.errors[0]!.path).toBe('links[2].parent');
      expect(r.errors[0]!.message).toContain(message);
    }
  });
});

describe('a two-branch robot: the planar 2R arm and the SCARA on one base', () => {
  const r2 = example('planar-2r.json');
  const scara = example('scara.json');
  const two = example('two-branch.json');
  /** the example's branches as robots of their own (the same symbols) */
  const armOf = (links: unknown[], name: string) =>
    parseRobotOrThrow({
      ...two,
      name,
      links: links.map((l) => ({ ...(l as object), parent: undefined })),
    });

  for (const order of ['2R first', 'SCARA first'] as const) {
    it(`D is block-diagonal with each arm's own D, exactly (${order})`, () => {
      const links2r = two.links.slice(0, 2);
      const linksScara = two.links.slice(2);
      const first = order === '2R first' ? links2r : linksScara;
      const second = order === '2R first' ? linksScara : links2r;
      const tree = parseRobotOrThrow({
        ...two,
        links: [...first, { ...second[0], parent: 0 }, ...second.slice(1)],
      });
      const d = derive(tree);
      const own = derive(armOf(first, 'first'));
      const k = first.length;
      const n = tree.links.length;
      for (let i = 0; i < n; i++)
        for (let j = 0; j < n; j++) {
          const e = d.D[i]![j]!;
          if (i < k && j < k) expect(e.equals(own.D[i]![j]!), `D${i + 1}${j + 1}`).toBe(true);
          else if (i < k || j < k) expect(e.isZero(), `D${i + 1}${j + 1}`).toBe(true);
        }
      // the first branch's torques are its own robot's, exactly
      for (let i = 0; i < k; i++) {
        expect(d.G[i]!.equals(own.G[i]!)).toBe(true);
        expect(d.Cqd[i]!.equals(own.Cqd[i]!)).toBe(true);
      }
    });
  }
  it('the branches are the examples (the same links, symbols renamed for the 2R)', () => {
    expect(
      two.links.slice(2).map((l: { parent?: number }) => ({ ...l, parent: undefined })),
    ).toEqual(scara.links.map((l: object) => ({ ...l, parent: undefined })));
    expect(two.links.slice(0, 2).map((l: { type: string }) => l.type)).toEqual(
      r2.links.map((l: { type: string }) => l.type),
    );
  });
  it('the 3-D pose draws each branch from the base', () => {
    const robot = numericRobot(parseRobotOrThrow(two));
    const pose = armPose(robot, [0.3, -0.2, 0.5, 0.1, 0.2, 0.4]);
    // the SCARA's first joint sits at the base origin on its z axis, not at the 2R's tip
    expect(pose.joints[2]!.point).toEqual([0, 0, 0]);
    expect(pose.bodies[2]![0]).toEqual([0, 0, 0]);
  });
});

describe('random trees against the numeric Newton-Euler over the tree', () => {
  const conventions = ['standard', 'modified', 'urdf'] as const;
  for (let n = 3; n <= 12; n++) {
    const convention = conventions[n % 3]!;
    it(`${n} joints (${convention} convention): D, C q̇, G and τ of the closed form and of the generated recursion, to 1e-9`, () => {
      const doc = randomRobot(rng(2100 + n), {
        n,
        convention,
        inertiaFrame: n % 2 ? 'com' : 'origin',
        friction: n % 4 === 0,
        tree: true,
      });
      const robot = parseRobotOrThrow(doc);
      expect(robot.links.some((l) => l.parent !== undefined)).toBe(true);
      const nr = numericRobot(robot);
      const d = derive(robot);
      const generated = instantiate(recursionSpec(robot));
      const r = rng(n);
      for (let k = 0; k < 3; k++) {
        const s = randomState(r, n);
        const ne = newtonEulerDynamics(nr, s.q, s.qd, s.qdd);
        const sym = evaluateDerivation(d, s);
        // C q̇ is 0 where every branch is one joint: its round-off counts against τ's size
        const floor = Math.max(...ne.tau.map(Math.abs));
        for (const x of ['tau', 'M', 'G', 'Cqd'] as const)
          expect(relativeError(sym[x], ne[x], floor), `${x} state ${k}`).toBeLessThan(1e-9);
        const gen = generatedAt(generated, n, s);
        expect(relativeError(gen.M, ne.M.flat())).toBeLessThan(1e-9);
        expect(relativeError(gen.G, ne.G)).toBeLessThan(1e-9);
        expect(relativeError(gen.Cqd, ne.Cqd, floor)).toBeLessThan(1e-9);
      }
      // D_ij is zero where neither joint is an ancestor of the other
      const ancestors = robot.links.map(() => new Set<number>());
      robot.links.forEach((l, i) => {
        const p = l.parent ?? i - 1;
        if (p >= 0) for (const a of [p, ...ancestors[p]!]) ancestors[i]!.add(a);
      });
      for (let i = 0; i < n; i++)
        for (let j = 0; j < i; j++)
          if (!ancestors[i]!.has(j)) expect(d.D[i]![j]!.isZero(), `D${i + 1}${j + 1}`).toBe(true);
    });
  }
});

/** A URDF tree of our own: branches from the base and from links, fixed links, oblique axes. */
function treeUrdf(seed: number, n: number): string {
  const r = rng(seed);
  const { vec, inertial } = urdfPieces(r);
  const parts = [`<robot name="tree${seed}">`, '<link name="base"/>'];
  const names = ['base'];
  for (let i = 1; i <= n; i++) {
    const parent = names[Math.floor(r() * names.length)]!;
    const type = ['revolute', 'continuous', 'prismatic'][Math.floor(r() * 3)]!;
    parts.push(`<link name="l${i}">${inertial()}</link>`);
    parts.push(
      `<joint name="j${i}" type="${type}"><parent link="${parent}"/><child link="l${i}"/><origin xyz="${vec(-0.3, 0.3)}" rpy="${vec(-1.5, 1.5)}"/><axis xyz="${i % 2 ? vec(-1, 1) : '0 0 1'}"/></joint>`,
    );
    names.push(`l${i}`);
    if (i % 4 === 0) {
      // a fixed sensor on this link
      parts.push(`<link name="s${i}">${inertial()}</link>`);
      parts.push(
        `<joint name="fix${i}" type="fixed"><parent link="l${i}"/><child link="s${i}"/><origin xyz="${vec(-0.1, 0.1)}" rpy="${vec(-1, 1)}"/></joint>`,
      );
    }
  }
  parts.push('</robot>');
  return parts.join('');
}

describe('URDF trees imported whole', () => {
  for (let k = 0; k < 4; k++) {
    const n = 5 + 2 * k;
    it(`a random tree of ${n} joints: the import agrees with Newton-Euler on the URDF itself to 1e-9`, () => {
      const text = treeUrdf(3100 + k, n);
      const { doc, notes, tips } = importUrdf(text);
      expect(tips!.length).toBeGreaterThan(1);
      expect(doc.convention).toBe('urdf');
      expect(notes[0]).toMatch(/^the whole tree: \d+ joints/);
      const links = doc.links as { name: string }[];
      const order = links.map((l) => l.name);
      const robot = parseRobotOrThrow(doc);
      const nr = numericRobot(robot);
      const d = derive(robot);
      const r = rng(k);
      const g: V = [0, 0, -9.81];
      for (let s = 0; s < 2; s++) {
        const st = randomState(r, order.length);
        const ref = urdfDynamics(text, order, st.q, st.qd, st.qdd, g);
        const ne = newtonEulerDynamics(nr, st.q, st.qd, st.qdd);
        const sym = evaluateDerivation(d, st);
        for (const x of ['tau', 'M', 'G'] as const) {
          expect(relativeError(ne[x], ref[x]), `${x}`).toBeLessThan(1e-9);
          expect(relativeError(sym[x], ref[x]), `${x}`).toBeLessThan(1e-9);
        }
      }
    });
  }

  for (const [name, file, joints] of [
    ['panda', 'panda.urdf', 9],
    ['dual-panda', 'dual-panda.urdf', 14],
  ] as const) {
    it(`${file} (${joints} joints): closed form, Newton-Euler and the generated recursion agree with Pinocchio to 1e-9`, () => {
      const fixture = (f: string) => JSON.parse(readFileSync(join(URDF_DIR, f), 'utf8'));
      // the fixtures are Pinocchio's without mimic=True: each finger a joint of its own
      const { doc, tips } = importUrdf(readFileSync(join(URDF_DIR, file), 'utf8'), {
        mimic: false,
      });
      expect(tips!.length).toBeGreaterThan(1);
      const links = doc.links as { name: string; friction?: { viscous: number } }[];
      expect(links.length).toBe(joints);
      const robot = parseRobotOrThrow(doc);
      const nr = numericRobot(robot);
      const d = derive(robot);
      const generated = instantiate(recursionSpec(robot));
      const states = fixture(`${name}-tree.states.json`).states;
      const expected = fixture(`${name}-tree.expected.json`).results;
      const damping = links.map((l) => l.friction?.viscous ?? 0);
      states.forEach((s: { q: number[]; qd: number[]; qdd: number[] }, k: number) => {
        // Pinocchio's rnea has no joint friction: its τ plus the URDF's damping is ours
        const ref = {
          ...expected[k],
          tau: expected[k].tau.map((t: number, i: number) => t + damping[i]! * s.qd[i]!),
        };
        const ne = newtonEulerDynamics(nr, s.q, s.qd, s.qdd);
        const sym = evaluateDerivation(d, s);
        for (const x of ['tau', 'M', 'G', 'Cqd'] as const) {
          expect(relativeError(ne[x], ref[x]), `${x} state ${k}`).toBeLessThan(1e-9);
          expect(relativeError(sym[x], ref[x]), `${x} state ${k}`).toBeLessThan(1e-9);
        }
        const gen = generatedAt(generated, joints, s);
        expect(relativeError(gen.M, ref.M.flat())).toBeLessThan(1e-9);
        expect(relativeError(gen.G, ref.G)).toBeLessThan(1e-9);
      });
    });
  }
});
