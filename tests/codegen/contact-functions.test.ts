/**
 * Generated code for contacts (issue 33 part 3, codegen/contact-functions.ts):
 * NAME_contact_jacobian, NAME_contact_drift, NAME_contact_fd. The JavaScript, imported and run,
 * against the numbers (numeric/contact-dynamics.ts: J_c, γ, the constrained v̇ and λ) to 1e-9
 * on Solo-12 standing on four feet (a floating base) and an arm with a symbolic mass pushing
 * on a wall; C, C++, Python, Octave and CasADi against the JavaScript to 1e-12.
 */
import { spawnSync } from 'node:child_process';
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
import { buildStrictC } from '../helpers/strict-c';

const dir = mkdtempSync(join(tmpdir(), 'dynagen-contact-code-'));
afterAll(() => rmSync(dir, { recursive: true, force: true }));
const has = (cmd: string, ...args: string[]) => spawnSync(cmd, args).status === 0;
const hasOctave = has('octave', '--version');
const PYTHON = process.env.DYNAGEN_PYTHON ?? 'python3';
const hasCasadi = spawnSync(PYTHON, ['-c', 'import casadi']).status === 0;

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

const stdin = (list: State[]) =>
  list.map((s) => [...s.q, ...s.qd, ...s.tau].join(' ')).join('\n') + '\n';

function cHarness(c: Case, cpp: boolean): string {
  const outs = FN_OUTS(c);
  const call = (fn: (typeof CONTACT_FUNCTION_NAMES)[number]) => {
    const o = outs[fn]!;
    const f = cpp ? `${c.id}::${fn}<double>` : `${c.id}_${fn}`;
    return [
      `    { double ${o.map(([x, size]) => `${x}[${size}]`).join(', ')};`,
      `      ${f}(${[...FN_ARGS[fn], 'p', ...o.map(([x]) => x)].join(', ')});`,
      ...o.map(([x, size]) => `      for (i = 0; i < ${size}; i++) printf("%.17g ", ${x}[i]);`),
      '    }',
    ].join('\n');
  };
  return `#include <stdio.h>
#include "${c.id}.${cpp ? 'hpp' : 'h'}"
int main(void) {
  double q[${c.nq}], qd[${c.nv}], tau[${c.nv}], p[${Math.max(1, P(c).length)}] = {${
    P(c)
      .map((x) => x.toPrecision(17))
      .join(', ') || '0'
  }};
  int i;
  for (;;) {
    for (i = 0; i < ${c.nq}; i++) if (scanf("%lf", &q[i]) != 1) return 0;
    for (i = 0; i < ${c.nv}; i++) if (scanf("%lf", &qd[i]) != 1) return 1;
    for (i = 0; i < ${c.nv}; i++) if (scanf("%lf", &tau[i]) != 1) return 1;
${CONTACT_FUNCTION_NAMES.map(call).join('\n')}
    printf("\\n");
  }
}
`;
}

const pyHarness = (c: Case, casadi: boolean) =>
  [
    'import sys, json',
    ...(casadi ? ['import casadi as ca'] : []),
    `import ${c.id} as r`,
    `p = [${P(c)
      .map((x) => x.toPrecision(17))
      .join(', ')}]`,
    'def flat(x):',
    casadi
      ? '    return [float(v) for v in ca.DM(x).full().flatten()]'
      : '    return [v for row in x for v in row] if x and isinstance(x[0], list) else list(x)',
    'out = []',
    'for line in sys.stdin.read().split("\\n"):',
    '    v = [float(x) for x in line.split()]',
    '    if not v: continue',
    `    nq, nv = ${c.nq}, ${c.nv}`,
    '    s = {"q": v[:nq], "qd": v[nq:nq+nv], "tau": v[nq+nv:]}',
    ...CONTACT_FUNCTION_NAMES.flatMap((fn) => [
      `    res = r.${fn}(${[...FN_ARGS[fn].map((a) => `s["${a}"]`), 'p'].join(', ')})`,
      `    for part in (${FN_OUTS(c)[fn]!.length === 1 ? '(res,)' : 'res'}): out.extend(flat(part))`,
    ]),
    'print(json.dumps(out))',
  ].join('\n');

describe.each(CASES)('the contact functions of $id in every language', (c) => {
  const list = states(c, 53);
  it('C (gcc -Wall -Wextra -pedantic -Werror) equals the JavaScript to 1e-12', async () => {
    const d = writeAll(`c-${c.id}`, generate(c, 'c').files);
    writeFileSync(join(d, 'main.c'), cHarness(c, false));
    expect(buildStrictC(d, `${c.id}.c`)).toBe('');
    const run = spawnSync(join(d, 'run'), { input: stdin(list), encoding: 'utf8' });
    expect(run.status).toBe(0);
    const got = run.stdout.trim().split(/\s+/).map(Number);
    expect(relativeError(got, await expectedOf(c, list))).toBeLessThan(1e-12);
  });

  it('C++ (templates on double, -Wall -Wextra -Werror) equals the JavaScript to 1e-12', async () => {
    const d = writeAll(`cpp-${c.id}`, generate(c, 'cpp').files);
    writeFileSync(join(d, 'main.cpp'), cHarness(c, true));
    const cc = spawnSync(
      'g++',
      ['-std=c++17', '-O1', '-Wall', '-Wextra', '-Werror', '-o', 'run', 'main.cpp'],
      { cwd: d, encoding: 'utf8' },
    );
    expect(cc.stderr).toBe('');
    const run = spawnSync(join(d, 'run'), { input: stdin(list), encoding: 'utf8' });
    expect(run.status).toBe(0);
    const got = run.stdout.trim().split(/\s+/).map(Number);
    expect(relativeError(got, await expectedOf(c, list))).toBeLessThan(1e-12);
  });

  it('Python equals the JavaScript to 1e-12', async () => {
    const d = writeAll(`py-${c.id}`, generate(c, 'python').files);
    writeFileSync(join(d, 'run.py'), pyHarness(c, false));
    const run = spawnSync('python3', ['run.py'], { cwd: d, input: stdin(list), encoding: 'utf8' });
    expect(run.stderr).toBe('');
    expect(relativeError(JSON.parse(run.stdout), await expectedOf(c, list))).toBeLessThan(1e-12);
  });

  it.skipIf(!hasCasadi && !process.env.CI)('CasADi equals the JavaScript to 1e-12', async () => {
    const d = writeAll(`casadi-${c.id}`, generate(c, 'casadi').files);
    writeFileSync(join(d, 'run.py'), pyHarness(c, true));
    const run = spawnSync(PYTHON, ['run.py'], { cwd: d, input: stdin(list), encoding: 'utf8' });
    expect(run.stderr).toBe('');
    expect(relativeError(JSON.parse(run.stdout), await expectedOf(c, list))).toBeLessThan(1e-12);
  });

  it.skipIf(!hasOctave && !process.env.CI)('Octave equals the JavaScript to 1e-12', async () => {
    const d = writeAll(`m-${c.id}`, generate(c, 'matlab').files);
    writeFileSync(join(d, 'input.txt'), stdin(list));
    const script = [
      `nq = ${c.nq}; nv = ${c.nv};`,
      `p = [${P(c)
        .map((x) => x.toPrecision(17))
        .join('; ')}];`,
      'f = fopen("input.txt"); out = [];',
      'while true',
      '  l = fgetl(f); if ~ischar(l) || isempty(l), break; end',
      "  v = str2num(l)';",
      '  q = v(1:nq); qd = v(nq+1:nq+nv); tau = v(nq+nv+1:end);',
      ...CONTACT_FUNCTION_NAMES.map((fn) => {
        const outs = FN_OUTS(c)[fn]!.map(([o]) => `o_${o}`);
        return `  [${outs.join(', ')}] = ${c.id}_${fn}(${[...FN_ARGS[fn], 'p'].join(', ')}); for m = {${outs.join(', ')}}, x = m{1}'; out = [out; x(:)]; end`;
      }),
      'end',
      'printf("%.17g ", out);',
    ].join('\n');
    writeFileSync(join(d, 'contacts_harness.m'), script);
    const run = spawnSync('octave', ['--no-gui', '--quiet', 'contacts_harness.m'], {
      cwd: d,
      encoding: 'utf8',
    });
    expect(run.status, run.stderr).toBe(0);
    const got = run.stdout.trim().split(/\s+/).map(Number);
    expect(relativeError(got, await expectedOf(c, list))).toBeLessThan(1e-12);
  });
});
