/**
 * The command line's closed chains (issue 33 part 2): eval and simulate in the actuated joints,
 * with the tree's pose, the loops' forces and the closure error; every other command refuses a
 * robot with loops by name instead of answering for its open tree.
 */
import { mkdtempSync, readFileSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import { cli } from '../helpers/cli';
import { EXAMPLES_DIR, URDF_DIR } from '../helpers/paths';
import { importUrdf } from '../../src/urdf/urdf-import';
import { EXAMPLE, fourBarDoc } from '../helpers/four-bar';

const delta = join(EXAMPLES_DIR, 'loops', 'delta.json');
const fourBar = join(EXAMPLES_DIR, 'loops', 'four-bar.json');
const dir = mkdtempSync(join(tmpdir(), 'dynagen-loops-'));
const file = (name: string, content: unknown) => {
  const p = join(dir, name);
  writeFileSync(p, JSON.stringify(content));
  return p;
};

describe('dynagen with closed loops', () => {
  it('eval: τ, M, G, C q̇ in the actuated joints, the tree and the loops forces', () => {
    const states = file('states.json', {
      states: [{ q: [0.2, -0.1, 0.3], qd: [1, 0, -1], qdd: [0.5, 2, 0] }, { q: [0, 0, 0] }],
    });
    const r = cli('eval', delta, states);
    expect(r.status).toBe(0);
    const { results } = JSON.parse(r.out) as {
      results: {
        tau: number[];
        M: number[][];
        G: number[];
        Cqd: number[];
        closedChain: { q: number[]; lambda: number[]; loopError: { position: number } };
      }[];
    };
    expect(results).toHaveLength(2);
    expect(results[0]!.tau).toHaveLength(3);
    expect(results[0]!.M).toHaveLength(3);
    expect(results[0]!.closedChain.q).toHaveLength(12);
    expect(results[0]!.closedChain.lambda).toHaveLength(9);
    expect(results[0]!.closedChain.loopError.position).toBeLessThan(1e-12);
    // at rest, symmetric: the three hips hold the same load, τ = G
    const [a, b, c] = results[1]!.tau;
    expect(b).toBeCloseTo(a!, 12);
    expect(c).toBeCloseTo(a!, 12);
    results[1]!.G.forEach((g, i) => expect(g).toBeCloseTo(results[1]!.tau[i]!, 12));
  });

  it('eval: a state with the wrong number of values says what the values are', () => {
    const r = cli('eval', delta, file('bad.json', { states: [{ q: [0, 0] }] }));
    expect(r.status).toBe(2);
    expect(r.err).toMatch(/3 actuated joints \(4 \("hip1"\), 7 \("hip2"\), 10 \("hip3"\)\)/);
  });

  it('eval: a pose out of reach names the state', () => {
    // a crank longer than the rocker can follow round (not a Grashof crank-rocker)
    const robot = file('long-crank.json', fourBarDoc({ ...EXAMPLE, a: 0.3, c: 0.25 }));
    const r = cli('eval', robot, file('far.json', { states: [{ q: [0] }, { q: [Math.PI] }] }));
    expect(r.status).toBe(2);
    expect(r.err).toMatch(/states\[1\]: the loops cannot close/);
  });

  it('simulate: the actuated joints, every joint of the tree, and the closure error', () => {
    const r = cli('simulate', fourBar, '--t', '0.5', '--qd0', '4', '--every', '50');
    expect(r.status).toBe(0);
    expect(r.err).toMatch(/note: loop "coupler-rocker" row z: implied by the other rows/);
    const t = JSON.parse(r.out) as {
      q: number[][];
      tree: number[][];
      loopError: { position: number }[];
    };
    expect(t.q[0]).toHaveLength(1);
    expect(t.tree[0]).toHaveLength(3);
    expect(Math.max(...t.loopError.map((e) => e.position))).toBeLessThan(1e-12);
  });

  it("codegen writes the closed chain's functions, and only those", () => {
    const r = cli('codegen', delta, '--lang', 'c');
    expect(r.status).toBe(0);
    for (const f of ['loop_residual', 'loop_jacobian', 'loop_drift', 'constrained_fd'])
      expect(r.out).toContain(`robot_${f}(`);
    expect(r.out).not.toContain('robot_tau(');
    const plain = cli(
      'codegen',
      join(EXAMPLES_DIR, 'planar-2r.json'),
      '--lang',
      'c',
      '--functions',
      'constrained_fd',
    );
    expect(plain.status).toBe(2);
    expect(plain.err).toMatch(/loops: none are given: constrained_fd is a closed chain’s function/);
  });

  it('eval with contacts: the torques and the contact forces of least norm, m·g carried', () => {
    const doc = importUrdf(readFileSync(join(URDF_DIR, 'solo12.urdf'), 'utf8'), { floating: true })
      .doc as Record<string, unknown>;
    const feet = ['FL_FOOT', 'FR_FOOT', 'HL_FOOT', 'HR_FOOT'];
    const robot = file('solo-feet.json', { ...doc, contacts: feet.map((frame) => ({ frame })) });
    const q = [0, 0, 0.3, 0, 0, 0, 1, 0, 0.8, -1.6, 0, 0.8, -1.6, 0, -0.8, 1.6, 0, -0.8, 1.6];
    const r = cli('eval', robot, file('stand.json', { states: [{ q }] }));
    expect(r.status).toBe(0);
    const res = (JSON.parse(r.out) as { results: Record<string, unknown>[] }).results[0]! as {
      centroidal: { mass: number };
      contacts: { names: string[]; lambda: number[]; tau: number[]; Jc: number[][] };
    };
    expect(res.contacts.names).toEqual(feet);
    expect(res.contacts.Jc).toHaveLength(12);
    const lift = res.contacts.lambda.filter((_, i) => i % 3 === 2).reduce((a, b) => a + b, 0);
    expect(lift).toBeCloseTo(res.centroidal.mass * 9.81, 9);
  });

  it.each([
    ['derive', [fourBar]],
    ['codegen', [fourBar, '--lang', 'c', '--functions', 'tau,M']],
    ['export', [fourBar, '--format', 'urdf']],
    ['identify', [fourBar, 'log.csv']],
  ])('%s refuses a robot with loops, by name', (cmd, args) => {
    const r = cli(cmd, ...args);
    expect(r.status).toBe(2);
    expect(r.err).toMatch(
      /loops: closes a loop: .* is written for open chains and not yet for closed ones \(eval, simulate and codegen are\)/,
    );
  });
});
