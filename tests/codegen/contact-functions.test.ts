/**
 * Generated code for contacts (issue 33 part 3, codegen/contact-functions.ts):
 * NAME_contact_jacobian, NAME_contact_drift, NAME_contact_fd. The JavaScript, imported and run,
 * against the numbers (numeric/contact-dynamics.ts: J_c, γ, the constrained v̇ and λ) to 1e-9
 * on Solo-12 standing on four feet (a floating base) and an arm with a symbolic mass pushing
 * on a wall; C, C++, Python, Octave and CasADi against the JavaScript to 1e-12.
 */
import { mkdirSync, mkdtempSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { pathToFileURL } from 'node:url';
import { afterAll, describe, expect, it } from 'vitest';
import { CONTACT_FUNCTION_NAMES } from '../../src/codegen/contact-functions';
import { generateCode } from '../../src/codegen/generate';
import type { Language } from '../../src/codegen/languages';
import { normalizedConfiguration } from '../../src/numeric/configuration';
import {
  contactForward,
  contactRowsAt,
  contactsOf,
  type Contact,
} from '../../src/numeric/contact-dynamics';
import { frictionTorque } from '../../src/numeric/newton-euler';
import { numericRobot, type NumericRobot } from '../../src/numeric/numeric-robot';
import { parseRobotOrThrow } from '../../src/robot/parse';
import type { RobotModel } from '../../src/robot/types';
import { importUrdf } from '../../src/urdf/urdf-import';
import { relativeError } from '../helpers/compare';
import { EXAMPLES_DIR, URDF_DIR } from '../helpers/paths';
import { rng, uniform } from '../helpers/random';
import { itRunsInEveryLanguage, stdinOf, type Harness } from '../helpers/language-harness';

const dir = mkdtempSync(join(tmpdir(), 'dynagen-contact-code-'));
afterAll(() => rmSync(dir, { recursive: true, force: true }));

interface Case {
  readonly id: string;
  readonly robot: RobotModel;
  readonly nr: NumericRobot;
  readonly contacts: Contact[];
  readonly nq: number;
  readonly nv: number;
  readonly rows: number;
}
const caseOf = (id: string, doc: unknown): Case => {
  const robot = parseRobotOrThrow(doc);
  const nr = numericRobot(robot);
  const contacts = contactsOf(robot)!;
  const floating = robot.base === 'floating';
  const n = robot.links.length;
  return {
    id,
    robot,
    nr,
    contacts,
    nq: n + (floating ? 7 : 0),
    nv: n + (floating ? 6 : 0),
    rows: contacts.reduce((s, c) => s + (c.type === '3D' ? 3 : 6), 0),
  };
};
const soloDoc = importUrdf(readFileSync(join(URDF_DIR, 'solo12.urdf'), 'utf8'), { floating: true })
  .doc as Record<string, unknown>;
const pandaDoc = JSON.parse(readFileSync(join(EXAMPLES_DIR, 'panda.json'), 'utf8')) as Record<
  string,
  unknown
> & { links: Record<string, unknown>[] };
const CASES: Case[] = [
  caseOf('solo', {
    ...soloDoc,
    contacts: ['FL_FOOT', 'FR_FOOT', 'HL_FOOT', 'HR_FOOT'].map((frame) => ({ frame })),
  }),
  caseOf('arm', {
    ...pandaDoc,
    links: pandaDoc.links.map((l, i) => (i === 3 ? { ...l, mass: 'm4' } : l)),
    values: { ...(pandaDoc.values as object), m4: 2.5 },
    contacts: [{ name: 'wall', frame: 'link7', type: '6D' }],
  }),
];

const P = (c: Case) => c.robot.symbols.map((s) => c.robot.values[s]!);

function writeAll(sub: string, files: readonly { name: string; content: string }[]): string {
  const d = join(dir, sub);
  mkdirSync(d, { recursive: true });
  for (const f of files) writeFileSync(join(d, f.name), f.content);
  return d;
}
const generate = (c: Case, lang: Language) =>
  generateCode(c.robot, {
    lang,
    name: c.id,
    version: 'test',
    functions: [...CONTACT_FUNCTION_NAMES],
    split: lang === 'c',
  });

type Fn = (...args: ArrayLike<number>[]) => Float64Array | Record<string, Float64Array>;
async function jsModule(c: Case): Promise<Record<string, Fn>> {
  const d = writeAll(`js-${c.id}`, generate(c, 'js').files);
  return (await import(pathToFileURL(join(d, `${c.id}.js`)).href)) as Record<string, Fn>;
}

interface State {
  q: number[];
  qd: number[];
  tau: number[];
}
function states(c: Case, seed: number): State[] {
  const r = rng(seed);
  const n = c.robot.links.length;
  return [0, 1, 2].map(() => {
    const joints = Array.from({ length: n }, () => uniform(r, -1, 1));
    const q =
      c.nq === n
        ? joints
        : normalizedConfiguration(c.nr, [
            uniform(r, -0.2, 0.2),
            uniform(r, -0.2, 0.2),
            uniform(r, 0, 0.4),
            uniform(r, -1, 1),
            uniform(r, -1, 1),
            uniform(r, -1, 1),
            uniform(r, 0.5, 1),
            ...joints,
          ]);
    // away from q̇ = 0 (Coulomb friction's sgn jumps there)
    const qd = Array.from({ length: c.nv }, () => uniform(r, 0.2, 1) * (r() < 0.5 ? -1 : 1));
    const tau = Array.from({ length: c.nv }, (_, i) =>
      c.nq !== n && i < 6 ? 0 : uniform(r, -3, 3),
    );
    return { q, qd, tau };
  });
}

const FN_ARGS: Record<(typeof CONTACT_FUNCTION_NAMES)[number], readonly (keyof State)[]> = {
  contact_jacobian: ['q'],
  contact_drift: ['q', 'qd'],
  contact_fd: ['q', 'qd', 'tau'],
};
const FN_OUTS = (c: Case): Record<string, [string, number][]> => ({
  contact_jacobian: [['Jc', c.rows * c.nv]],
  contact_drift: [['gamma', c.rows]],
  contact_fd: [
    ['qdd', c.nv],
    ['lambda', c.rows],
  ],
});

async function expectedOf(c: Case, list: State[]): Promise<number[]> {
  const m = await jsModule(c);
  return list.flatMap((s) =>
    CONTACT_FUNCTION_NAMES.flatMap((fn) => {
      const res = m[fn]!(...FN_ARGS[fn].map((a) => s[a]), P(c));
      return res instanceof Float64Array
        ? Array.from(res)
        : FN_OUTS(c)[fn]!.flatMap(([o]) => Array.from(res[o]!));
    }),
  );
}

describe.each(CASES)('the contact functions of $id in JavaScript', (c) => {
  it('against the numbers: J_c, γ, and the constrained v̇ and λ', async () => {
    const m = await jsModule(c);
    for (const s of states(c, 51)) {
      const rows = contactRowsAt(c.nr, c.contacts, s.q, s.qd);
      const J = m.contact_jacobian!(s.q, P(c)) as Float64Array;
      expect(relativeError(Array.from(J), rows.J.flat(), 1)).toBeLessThan(1e-12);
      const gamma = m.contact_drift!(s.q, s.qd, P(c)) as Float64Array;
      expect(relativeError(Array.from(gamma), rows.gamma, 1)).toBeLessThan(1e-12);
      const got = m.contact_fd!(s.q, s.qd, s.tau, P(c)) as Record<string, Float64Array>;
      // the generated τ is the joints' own, friction in the bias as fd's
      const f = frictionTorque(c.nr, s.qd);
      const ref = contactForward(
        c.nr,
        c.contacts,
        s.q,
        s.qd,
        s.tau.map((t, i) => t - f[i]!),
      );
      expect(relativeError(Array.from(got.qdd!), ref.qdd, 1)).toBeLessThan(1e-9);
      expect(relativeError(Array.from(got.lambda!), ref.lambda, 1)).toBeLessThan(1e-9);
    }
  });
});

/** The harness: each state's q, q̇, τ; every function, its outputs. */
const harness = (c: Case): Harness => ({
  id: c.id,
  inputs: [
    ['q', c.nq],
    ['qd', c.nv],
    ['tau', c.nv],
  ],
  calls: CONTACT_FUNCTION_NAMES.map((fn) => ({ fn, args: FN_ARGS[fn], outs: FN_OUTS(c)[fn]! })),
  p: P(c),
});

describe.each(CASES)('the contact functions of $id in every language', (c) => {
  const list = states(c, 53);
  const h = harness(c);
  itRunsInEveryLanguage(
    h,
    dir,
    (lang) => generate(c, lang).files,
    stdinOf(h, list as unknown as Record<string, number[]>[]),
    () => expectedOf(c, list),
  );
});
