/**
 * Generated code for closed chains (issue 33 part 2, codegen/loop-functions.ts):
 * NAME_loop_residual, NAME_loop_jacobian, NAME_loop_drift, NAME_constrained_fd. The
 * JavaScript, imported and run, against the numbers (numeric/closed-chain.ts and
 * closed-chain-dynamics.ts: the residual, J_c, γ, the constrained q̈ and λ with Baumgarte's
 * terms off the closed pose) to 1e-9 on the examples and on a four-bar with a symbolic mass;
 * C, C++, Python, Octave and CasADi against the JavaScript to 1e-12.
 */
import { mkdirSync, mkdtempSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { pathToFileURL } from 'node:url';
import { afterAll, describe, expect, it } from 'vitest';
import { generateCode } from '../../src/codegen/generate';
import type { Language } from '../../src/codegen/languages';
import { LOOP_FUNCTION_NAMES } from '../../src/codegen/loop-functions';
import {
  closedChainOf,
  closedChainState,
  loopDriftAt,
  loopsAt,
  type ClosedChain,
} from '../../src/numeric/closed-chain';
import { constrainedForward } from '../../src/numeric/closed-chain-dynamics';
import { frictionTorque } from '../../src/numeric/newton-euler';
import { parseRobotOrThrow } from '../../src/robot/parse';
import type { RobotModel } from '../../src/robot/types';
import { relativeError } from '../helpers/compare';
import { EXAMPLES_DIR } from '../helpers/paths';
import { rng, uniform } from '../helpers/random';
import { itRunsInEveryLanguage, stdinOf, type Harness } from '../helpers/language-harness';

const dir = mkdtempSync(join(tmpdir(), 'dynagen-loop-code-'));
afterAll(() => rmSync(dir, { recursive: true, force: true }));

const example = (f: string) =>
  JSON.parse(readFileSync(join(EXAMPLES_DIR, 'loops', f), 'utf8')) as Record<string, unknown> & {
    links: Record<string, unknown>[];
  };

interface Case {
  readonly id: string;
  readonly robot: RobotModel;
  readonly chain: ClosedChain;
}

const caseOf = (id: string, doc: unknown): Case => {
  const robot = parseRobotOrThrow(doc);
  return { id, robot, chain: closedChainOf(robot)! };
};
const symbolicFourBar = (() => {
  const doc = example('four-bar.json');
  doc.links[1] = { ...doc.links[1], mass: 'm_c', friction: { viscous: 'fv', coulomb: 0.05 } };
  return { ...doc, values: { m_c: 0.8, fv: 0.02 } };
})();
const CASES: Case[] = [
  caseOf('delta', example('delta.json')),
  caseOf('palletizer', example('palletizer.json')),
  caseOf('fourbar', symbolicFourBar),
];

/** p: the robot's symbols' numbers */
const P = (c: Case) => c.robot.symbols.map((s) => c.robot.values[s]!);

function writeAll(sub: string, files: readonly { name: string; content: string }[]): string {
  const d = join(dir, sub);
  mkdirSync(d, { recursive: true });
  for (const f of files) writeFileSync(join(d, f.name), f.content);
  return d;
}
const generate = (c: Case, lang: Language) =>
  generateCode(c.robot, { lang, name: c.id, version: 'test', split: lang === 'c' });

type Fn = (...args: ArrayLike<number>[]) => Float64Array | Record<string, Float64Array>;
async function jsModule(c: Case): Promise<Record<string, Fn>> {
  const d = writeAll(`js-${c.id}`, generate(c, 'js').files);
  return (await import(pathToFileURL(join(d, `${c.id}.js`)).href)) as Record<string, Fn>;
}

interface State {
  q: number[];
  qd: number[];
  tau: number[];
  gains: number[];
}

/** Closed poses with velocities on the constraint, and one a little off it (Baumgarte's terms). */
function states(c: Case, seed: number): State[] {
  const r = rng(seed);
  const na = c.chain.active.length;
  const out: State[] = [];
  for (let k = 0; k < 3; k++) {
    const s = closedChainState(
      c.chain,
      Array.from({ length: na }, () => uniform(r, -0.5, 0.5)),
      // away from q̇ = 0 (Coulomb friction's sgn jumps there)
      Array.from({ length: na }, () => uniform(r, 0.3, 1.5) * (r() < 0.5 ? -1 : 1)),
    );
    const tau = new Array<number>(c.chain.n).fill(0);
    c.chain.active.forEach((j) => (tau[j] = uniform(r, -5, 5)));
    const off = k === 2 ? s.q.map((x) => x + uniform(r, -1e-3, 1e-3)) : s.q;
    out.push({
      q: off,
      qd: s.qd,
      tau,
      gains: k === 0 ? [0, 0] : [uniform(r, 5, 20), uniform(r, 5, 20)],
    });
  }
  return out;
}

const FN_ARGS: Record<(typeof LOOP_FUNCTION_NAMES)[number], readonly (keyof State)[]> = {
  loop_residual: ['q'],
  loop_jacobian: ['q'],
  loop_drift: ['q', 'qd'],
  constrained_fd: ['q', 'qd', 'tau', 'gains'],
};
const FN_OUTS = (c: Case): Record<string, [string, number][]> => {
  const n = c.chain.n;
  const r = c.chain.rows.length;
  const all = c.chain.loops.reduce((s, l) => s + (l.type === '3D' ? 3 : 6), 0);
  return {
    loop_residual: [['phi', all]],
    loop_jacobian: [['Jc', r * n]],
    loop_drift: [['gamma', r]],
    constrained_fd: [
      ['qdd', n],
      ['lambda', r],
    ],
  };
};

async function expectedOf(c: Case, list: State[]): Promise<number[]> {
  const m = await jsModule(c);
  return list.flatMap((s) =>
    LOOP_FUNCTION_NAMES.flatMap((fn) => {
      const res = m[fn]!(...FN_ARGS[fn].map((a) => s[a]), P(c));
      return res instanceof Float64Array
        ? Array.from(res)
        : FN_OUTS(c)[fn]!.flatMap(([o]) => Array.from(res[o]!));
    }),
  );
}

describe.each(CASES)('the closed chain functions of $id in JavaScript', (c) => {
  it('against the numbers: residual, J_c, γ, and the constrained q̈ and λ (Baumgarte on and off)', async () => {
    const m = await jsModule(c);
    for (const s of states(c, 41)) {
      const at = loopsAt(c.chain, s.q);
      const phi = m.loop_residual!(s.q, P(c)) as Float64Array;
      expect(relativeError(Array.from(phi), at.residual.flat() as number[], 1e-3)).toBeLessThan(
        1e-9,
      );
      const J = m.loop_jacobian!(s.q, P(c)) as Float64Array;
      expect(relativeError(Array.from(J), at.J.flat(), 1)).toBeLessThan(1e-12);
      const gamma = m.loop_drift!(s.q, s.qd, P(c)) as Float64Array;
      expect(relativeError(Array.from(gamma), loopDriftAt(c.chain, at, s.qd), 1)).toBeLessThan(
        1e-12,
      );
      const got = m.constrained_fd!(s.q, s.qd, s.tau, s.gains, P(c)) as Record<
        string,
        Float64Array
      >;
      // the generated τ is the joints' own, friction in the bias as fd's: the numbers' τ − τ_f
      const f = frictionTorque(c.chain.robot, s.qd);
      const ref = constrainedForward(
        c.chain,
        s.q,
        s.qd,
        s.tau.map((t, i) => t - f[i]!),
        { alpha: s.gains[0]!, beta: s.gains[1]! },
      );
      expect(relativeError(Array.from(got.qdd!), ref.qdd, 1)).toBeLessThan(1e-9);
      expect(relativeError(Array.from(got.lambda!), ref.lambda, 1)).toBeLessThan(1e-9);
    }
  });
});

/** The harness: each state's q, q̇, τ, gains; every function, its outputs. */
const harness = (c: Case): Harness => ({
  id: c.id,
  inputs: [
    ['q', c.chain.n],
    ['qd', c.chain.n],
    ['tau', c.chain.n],
    ['gains', 2],
  ],
  calls: LOOP_FUNCTION_NAMES.map((fn) => ({ fn, args: FN_ARGS[fn], outs: FN_OUTS(c)[fn]! })),
  p: P(c),
});

describe.each(CASES.filter((c) => c.id !== 'palletizer'))(
  'the closed chain functions of $id in every language',
  (c) => {
    const list = states(c, 43);
    const h = harness(c);
    itRunsInEveryLanguage(
      h,
      dir,
      (lang) => generate(c, lang).files,
      stdinOf(h, list as unknown as Record<string, number[]>[]),
      () => expectedOf(c, list),
    );
  },
);
