import { spawnSync } from 'node:child_process';
import { mkdtempSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import { relativeError } from '../helpers/compare';
import { genericArm } from '../helpers/generic-robots';
import { planarArm } from '../helpers/planar-arm';
import { cli } from '../helpers/cli';
import { VECTORS_DIR } from '../helpers/paths';
import { baseParameters } from '../../src/identification/base-params';
import { numericRegressor } from '../../src/identification/numeric-regressor';
import { identificationModel } from '../../src/identification/standard-params';
import { newtonEulerDynamics } from '../../src/numeric/newton-euler';
import { numericRobot } from '../../src/numeric/numeric-robot';
import { parseRobotOrThrow } from '../../src/robot/parse';
import { importUrdf } from '../../src/urdf/urdf-import';

const dir = mkdtempSync(join(tmpdir(), 'dynagen-cli-'));
function file(name: string, content: string): string {
  const p = join(dir, name);
  writeFileSync(p, content);
  return p;
}
const EX = join(__dirname, '../../examples');
const URDF_DIR = join(__dirname, '../fixtures/urdf');

describe('dynagen derive', () => {
  it('prints the equations as text', () => {
    const r = cli('derive', join(EX, 'stanford-1988.json'));
    expect(r.status).toBe(0);
    expect(r.out).toContain('tau3 = -D2*M3*S2*qdd1 + (Ia3 + M3)*qdd3');
    expect(r.out).toContain('D33 = Ia3 + M3');
  });
  it('prints a long planar chain in its absolute angles, or in q with --coordinates joint', () => {
    const arm = file('planar6.json', JSON.stringify(planarArm(6)));
    const abs = JSON.parse(cli('derive', arm, '--format', 'json').out);
    expect(abs.coordinates.angles[5].text).toBe('q1 + q2 + q3 + q4 + q5 + q6');
    expect(abs.tau[4].text).toBe('tauphi5 + tauphi6');
    const joint = JSON.parse(cli('derive', arm, '--format', 'json', '--coordinates', 'joint').out);
    expect(joint.coordinates).toBeUndefined();
    expect(joint.terms).toBeGreaterThan(4 * abs.terms);
    // the PUMA's two parallel axes print in q unless asked
    const puma = join(EX, 'puma560.json');
    expect(cli('derive', puma).out).not.toContain('phi');
    expect(cli('derive', puma, '--coordinates', 'absolute').out).toContain('phi3 = q2 + q3\n');
  });
  it('prints LaTeX and JSON with every entry', () => {
    const tex = cli('derive', join(EX, 'planar-2r.json'), '--format', 'latex');
    expect(tex.status).toBe(0);
    expect(tex.out).toMatch(/\\begin\{document\}[\s\S]*D_\{12\}[\s\S]*\\end\{document\}/);
    const js = cli(
      'derive',
      join(EX, 'planar-2r.json'),
      '--format=json',
      '--method',
      'lagrange-euler',
    );
    expect(js.status).toBe(0);
    const j = JSON.parse(js.out);
    expect(j.method).toBe('lagrange-euler');
    expect(j.D).toHaveLength(2);
    expect(j.D[0][1].text).toBeTypeOf('string');
    expect(j.D[0][1].latex).toBeTypeOf('string');
    expect(j.christoffel[0][0]).toHaveLength(2);
    expect(j.C[1]).toHaveLength(2);
    expect(j.G).toHaveLength(2);
    expect(j.tau).toHaveLength(2);
  });
});

describe('dynagen derive: floating point, --exact, the urdf convention', () => {
  const arm = file(
    'measured.json',
    JSON.stringify({
      links: [
        { type: 'R', a: 0.31, alpha: 0.3, mass: 1.7, com: [0.1, 0, 0] },
        { type: 'R', a: 0.27, alpha: 0, mass: 1.1, com: [0.12, 0, 0] },
      ],
    }),
  );
  it('keeps measured numbers as doubles, or exact with --exact', () => {
    const f = cli('derive', arm);
    expect(f.status).toBe(0);
    expect(f.out).not.toMatch(/sin\(0\.3\)/);
    expect(f.out).toMatch(/0\.295520206661/); // sin 0.3 in 12 digits
    const e = cli('derive', arm, '--exact');
    expect(e.status).toBe(0);
    expect(e.out).toMatch(/sin\(0\.3\)/);
    const states = file(
      'm-states.json',
      JSON.stringify({ states: [{ q: [0.3, -0.4], qd: [1, 2], qdd: [0.5, -1] }] }),
    );
    const a = JSON.parse(cli('eval', arm, states, '--method', 'symbolic').out).results[0];
    const b = JSON.parse(cli('eval', arm, states, '--method', 'symbolic', '--exact').out)
      .results[0];
    a.tau.forEach((t: number, i: number) => expect(t).toBeCloseTo(b.tau[i], 12));
  });
  it('import --convention urdf prints URDF joints that derive like the modified-DH import', () => {
    const urdf = join(URDF_DIR, 'ur5_robot.urdf');
    const r = cli('import', urdf, '--convention', 'urdf');
    expect(r.status).toBe(0);
    const doc = JSON.parse(r.out);
    expect(doc.convention).toBe('urdf');
    expect(doc.links[1]).toMatchObject({ rpy: ['0', 'pi/2', '0'], axis: [0, 1, 0] });
    const u = file('ur5-urdf.json', r.out);
    const m = file('ur5-dh.json', cli('import', urdf).out);
    const states = file(
      'ur5-states.json',
      JSON.stringify({
        states: [
          {
            q: [0.1, -0.7, 1.2, 0.3, -0.5, 0.9],
            qd: [1, 0.5, -0.2, 0.3, 0.1, -1],
            qdd: [0.2, 0.1, 0.3, -0.4, 0.5, 0.6],
          },
        ],
      }),
    );
    const a = JSON.parse(cli('eval', u, states).out).results[0];
    const b = JSON.parse(cli('eval', m, states).out).results[0];
    a.tau.forEach((t: number, i: number) =>
      expect(Math.abs(t - b.tau[i])).toBeLessThan(1e-9 * (1 + Math.abs(t))),
    );
    expect(cli('import', urdf, '--convention', 'dh').err).toMatch(/--convention/);
    // identification in the joint frames: as many base parameters as in modified DH
    const count = (out: string) => /(\d+) base parameters/.exec(out)![1];
    const ui = cli('identify', u);
    expect(ui.status).toBe(0);
    expect(ui.out).toContain('in its joint frame (the urdf convention):');
    expect(count(ui.out)).toBe(count(cli('identify', m).out));
  });
});

describe('dynagen eval', () => {
  for (const name of ['planar2r', 'stanford3', 'puma560']) {
    for (const variant of ['numeric', 'symbolic']) {
      for (const method of ['symbolic', 'recursion', 'newton-euler']) {
        it(`${name}.${variant} by ${method} agrees with the reference to 1e-9`, () => {
          const r = cli(
            'eval',
            join(VECTORS_DIR, `${name}.${variant}.json`),
            join(VECTORS_DIR, `${name}.states.json`),
            '--method',
            method,
          );
          expect(r.err).toBe('');
          expect(r.status).toBe(0);
          const got = JSON.parse(r.out).results;
          const ref = JSON.parse(
            readFileSync(join(VECTORS_DIR, `${name}.expected.json`), 'utf8'),
          ).results;
          expect(got).toHaveLength(ref.length);
          got.forEach((g: Record<string, number[]>, k: number) => {
            for (const key of ['tau', 'M', 'G', 'Cqd'])
              expect(relativeError(g[key]!, ref[k][key])).toBeLessThan(1e-9);
          });
        });
      }
    }
  }
});

describe('bad input: one line naming the field, exit 2', () => {
  const robot = join(EX, 'planar-2r.json');
  const states = file(
    's.json',
    JSON.stringify({ states: [{ q: [0, 0], qd: [0, 0], qdd: [0, 0] }] }),
  );
  const cases: [string, string[], RegExp][] = [
    [
      'unreadable file',
      ['derive', join(dir, 'nope.json')],
      /nope\.json: cannot read file \(no such file\)/,
    ],
    ['invalid JSON', ['derive', file('bad.json', '{ "links": [')], /bad\.json: invalid JSON/],
    [
      'unknown field',
      ['derive', file('u.json', JSON.stringify({ links: [{ type: 'R', mass: 1, colour: 2 }] }))],
      /links\[0\]\.colour: unknown field/,
    ],
    [
      'wrong type',
      ['derive', file('w.json', JSON.stringify({ links: [{ type: 'R', mass: [1] }] }))],
      /links\[0\]\.mass: must be a number or an expression string/,
    ],
    [
      'empty expression',
      ['derive', file('e.json', JSON.stringify({ links: [{ type: 'R', mass: '' }] }))],
      /links\[0\]\.mass: empty expression/,
    ],
    [
      'unparsable expression',
      ['derive', file('p.json', JSON.stringify({ links: [{ type: 'R', mass: '2**' }] }))],
      /links\[0\]\.mass: cannot parse/,
    ],
    [
      'reserved symbol',
      ['derive', file('r.json', JSON.stringify({ links: [{ type: 'R', mass: 'qdd1' }] }))],
      /links\[0\]\.mass: "qdd1" is reserved/,
    ],
    [
      'unknown function',
      ['derive', file('f.json', JSON.stringify({ links: [{ type: 'R', mass: 'exp(1)' }] }))],
      /links\[0\]\.mass: unknown function "exp"/,
    ],
    [
      'zero joints',
      ['derive', file('z.json', JSON.stringify({ links: [] }))],
      /links: a robot needs at least one joint/,
    ],
    [
      'symbol without value',
      [
        'eval',
        file('nv.json', JSON.stringify({ links: [{ type: 'R', mass: 'm1', a: 1 }] })),
        file('s1.json', JSON.stringify({ states: [{ q: [0] }] })),
      ],
      /values\.m1: no number for symbol "m1"/,
    ],
    [
      'wrong state length',
      ['eval', robot, file('s3.json', JSON.stringify({ states: [{ q: [0, 0, 0] }] }))],
      /states\[0\]\.q: has 3 entries, the robot has 2 joints/,
    ],
    [
      'state not numbers',
      ['eval', robot, file('s4.json', JSON.stringify({ states: [{ q: [0, 'a'] }] }))],
      /states\[0\]\.q\[1\]: must be a finite number/,
    ],
    ['unknown option', ['derive', robot, '--colour', 'red'], /unknown option --colour/],
    [
      'bad format',
      ['derive', robot, '--format', 'pdf'],
      /--format must be one of text, latex, json, compact, compact-latex, steps, steps-latex, steps-json, not "pdf"/,
    ],
    [
      'bad method',
      ['eval', robot, states, '--method', 'magic'],
      /--method must be one of symbolic, recursion, newton-euler/,
    ],
    [
      'bad coordinates',
      ['derive', robot, '--coordinates', 'polar'],
      /--coordinates must be one of auto, joint, absolute, not "polar"/,
    ],
    ['unknown command', ['frobnicate'], /unknown command "frobnicate"/],
  ];
  for (const [what, argv, re] of cases) {
    it(what, () => {
      const r = cli(...argv);
      expect(r.status).toBe(2);
      expect(r.out).toBe('');
      expect(r.err).toMatch(re);
      expect(r.err.trim().split('\n')).toHaveLength(1);
      expect(r.err).not.toMatch(/\n\s+at /);
    });
  }
});

describe('dynagen eval of a robot with generic twists', () => {
  it('uses the Newton-Euler recursion by itself (with a note), agreeing with Newton-Euler', () => {
    const doc = JSON.parse(JSON.stringify(genericArm(6, 'decimal'))) as Record<string, unknown>;
    const robot = file('generic6.json', JSON.stringify(doc));
    const states = file(
      'generic6-states.json',
      JSON.stringify({
        states: [
          { q: [0.1, 0.2, 0.3, 0.4, 0.5, 0.6], qd: [1, 0, 0, 0, 0, 1], qdd: [0, 1, 0, 0, 0, 0] },
        ],
      }),
    );
    const r = cli('eval', robot, states);
    expect(r.status).toBe(0);
    expect(r.err).toMatch(
      /^dynagen: note: generic twists or offsets: evaluated by the generated Newton-Euler recursion/,
    );
    const ne = cli('eval', robot, states, '--method', 'newton-euler');
    const a = JSON.parse(r.out).results[0];
    const b = JSON.parse(ne.out).results[0];
    for (const k of ['tau', 'M', 'G', 'Cqd']) expect(relativeError(a[k], b[k])).toBeLessThan(1e-12);
  });
});

describe('dynagen codegen', () => {
  const robot = join(EX, 'planar-2r.json');
  it('prints one self-contained C file that gcc compiles', () => {
    const r = cli('codegen', robot, '--lang', 'c', '--name', 'arm');
    expect(r.err).toBe('');
    expect(r.out).toContain(
      'void arm_tau(const double *q, const double *qd, const double *qdd, const double *p, double *tau)',
    );
    expect(r.out).toContain('const char *const arm_param_names[] = {"g", "l1", "l2", "m1", "m2"};');
    const c = file('arm.c', r.out);
    const cc = spawnSync(
      'gcc',
      ['-std=c99', '-Wall', '-Wextra', '-pedantic', '-Werror', '-c', c, '-o', join(dir, 'arm.o')],
      { encoding: 'utf8' },
    );
    expect(cc.stderr).toBe('');
    expect(cc.status).toBe(0);
  });
  it('writes the files of a language with --out and lists them', () => {
    const out = join(dir, 'matlab-out');
    const r = cli('codegen', robot, '--lang', 'matlab', '--functions', 'M,tau', '--out', out);
    expect(r.status).toBe(0);
    expect(
      r.out
        .trim()
        .split('\n')
        .map((l) => l.replace(/^.*\//, '')),
    ).toEqual(['robot_tau.m', 'robot_M.m', 'robot_param_names.m']);
    expect(readFileSync(join(out, 'robot_M.m'), 'utf8')).toMatch(/^function M = robot_M\(q, p\)/);
  });
  it('prints the operation counts as JSON', () => {
    const r = cli('codegen', join(EX, 'puma560.json'), '--count', '--functions', 'tau,fd');
    expect(r.status).toBe(0);
    const counts = JSON.parse(r.out);
    expect(Object.keys(counts)).toEqual(['tau', 'fd']);
    expect(counts.tau.mul).toBeGreaterThan(100);
    expect(counts.tau.add).toBeGreaterThan(100);
  });
  it('--params grouped: p holds the grouped parameters, grouped(ps) computes them', () => {
    const sym = join(EX, 'puma560-symbolic.json');
    const std = JSON.parse(cli('codegen', sym, '--count', '--functions', 'tau').out);
    const r = cli('codegen', sym, '--count', '--functions', 'tau', '--params', 'grouped');
    expect(r.status).toBe(0);
    const grouped = JSON.parse(r.out);
    expect(Object.keys(grouped)).toEqual(['tau', 'grouped']);
    expect(grouped.tau.mul).toBeLessThan(std.tau.mul);
    expect(grouped.tau.add).toBeLessThan(std.tau.add);
    const base = JSON.parse(
      cli('codegen', sym, '--count', '--functions', 'tau', '--params', 'base').out,
    );
    expect(base.tau.add).toBeLessThan(std.tau.add);
    const py = cli('codegen', sym, '--lang', 'python', '--params', 'grouped');
    expect(py.out).toContain('def grouped(ps):');
    expect(py.out).toMatch(/PARAM_NAMES = \([^)]*"ZZ1R"/);
  });
  it('the derivatives: only when asked for (dtau, dfd, or all), counted, in the header', () => {
    const plain = JSON.parse(cli('codegen', robot, '--count').out);
    expect(Object.keys(plain)).toEqual(['tau', 'M', 'G', 'Cqd', 'C', 'fd']);
    const all = JSON.parse(cli('codegen', robot, '--count', '--functions', 'all').out);
    // all: the dynamics, their derivatives, then the frame functions (the tool: link n's frame)
    const n = JSON.parse(readFileSync(robot, 'utf8')).links.length;
    expect(Object.keys(all)).toEqual([
      'tau',
      'M',
      'G',
      'Cqd',
      'C',
      'fd',
      'dtau',
      'dfd',
      ...['fk', 'jacobian', 'drift', 'lambda', 'lambda_position'].map((f) => `${f}_link${n}`),
      'com',
      'centroidal',
      'tau_ext',
      'fd_ext',
      'tau_ext_derivatives',
      'fd_ext_derivatives',
    ]);
    // over grouped parameters, `all` is the dynamics
    const grouped = JSON.parse(
      cli('codegen', robot, '--count', '--functions', 'all', '--params', 'grouped').out,
    );
    expect(Object.keys(grouped)).toEqual([
      'tau',
      'M',
      'G',
      'Cqd',
      'C',
      'fd',
      'dtau',
      'dfd',
      'grouped',
    ]);
    expect(
      cli('codegen', robot, '--count', '--functions', 'fk', '--params', 'grouped').err,
    ).toMatch(/--functions fk are generated over the robot's own parameters/);
    expect(all.dtau.mul).toBeGreaterThan(all.tau.mul);
    const c = cli('codegen', robot, '--lang', 'c', '--functions', 'dtau,dfd');
    expect(c.out).toContain(
      'void robot_tau_derivatives(const double *q, const double *qd, const double *qdd, const double *p, double *dtau_dq, double *dtau_dqd)',
    );
    expect(c.out).toContain(
      'void robot_fd_derivatives(const double *q, const double *qd, const double *tau, const double *p, double *dqdd_dq, double *dqdd_dqd, double *Minv)',
    );
    expect(c.out).toMatch(/ \* {3}tau_derivatives \d+ multiplications/);
    const m = cli('codegen', robot, '--lang', 'matlab', '--functions', 'dtau');
    expect(m.out).toContain('function [dtau_dq, dtau_dqd] = robot_tau_derivatives(q, qd, qdd, p)');
    const cpp = cli('codegen', robot, '--lang', 'cpp', '--name', 'arm', '--functions', 'tau');
    expect(cpp.out).toContain('namespace arm {');
    expect(cpp.out).toContain(
      'void tau(const S *q, const S *qd, const S *qdd, const S *p, S *tau)',
    );
    const cas = cli('codegen', robot, '--lang', 'casadi', '--functions', 'fd');
    expect(cas.out).toContain('import casadi as ca');
    expect(cas.out).toContain('def fd(q, qd, tau, p=()):');
  });
  const bad: [string[], RegExp][] = [
    [['codegen', robot], /codegen needs --lang/],
    [
      ['codegen', robot, '--lang', 'c', '--params', 'basic'],
      /--params must be one of standard, grouped, base, not "basic"/,
    ],
    [
      ['codegen', robot, '--lang', 'fortran'],
      /--lang must be one of c, python, matlab, js, cpp, casadi, not "fortran"/,
    ],
    [
      ['codegen', robot, '--lang', 'c', '--functions', 'tau,foo'],
      /--functions: unknown function "foo"/,
    ],
    [['codegen', robot, '--lang', 'c', '--name', '1x'], /--name must be a letter/],
    [['codegen', robot, '--lang', 'cpp', '--name', 'random'], /--name "random" is taken in C\+\+/],
    [
      [
        'codegen',
        file(
          'pw.json',
          JSON.stringify({ links: [{ type: 'R', a: 1, mass: 'm^0.5' }], values: { m: 1 } }),
        ),
        '--lang',
        'c',
      ],
      /pw\.json: links\[0\]\.mass: only integer powers/,
    ],
  ];
  for (const [argv, re] of bad) {
    it(`refuses ${argv.slice(2).join(' ') || 'no --lang'} with one line, exit 2`, () => {
      const r = cli(...argv);
      expect(r.status).toBe(2);
      expect(r.err).toMatch(re);
      expect(r.err.trim().split('\n')).toHaveLength(1);
    });
  }
});

describe('a problem found in a robot after parsing names its file too', () => {
  const huge = file(
    'huge-exponent.json',
    JSON.stringify({ links: [{ type: 'R', a: 1, mass: 'm^99999999' }], values: { m: 1 } }),
  );
  const unvalued = file(
    'unvalued.json',
    JSON.stringify({ links: [{ type: 'R', mass: 'm1', a: 1 }] }),
  );
  const one = file('one-state.json', JSON.stringify({ states: [{ q: [0] }] }));
  const cases: [string, string[], string][] = [
    ['derive', ['derive', huge], `${huge}: links[0].mass: exponent 99999999 is too large`],
    ['eval', ['eval', huge, one], `${huge}: links[0].mass: exponent 99999999 is too large`],
    ['simulate', ['simulate', huge], `${huge}: links[0].mass: exponent 99999999 is too large`],
    ['simulate without a value', ['simulate', unvalued], `${unvalued}: values.m1: no number`],
  ];
  for (const [what, argv, start] of cases) {
    it(what, () => {
      const r = cli(...argv);
      expect(r.status).toBe(2);
      expect(r.err.startsWith(`dynagen: ${start}`), r.err).toBe(true);
      expect(r.err.trim().split('\n')).toHaveLength(1);
    });
  }
});

describe('dynagen simulate', () => {
  const robot = join(EX, 'planar-2r.json');
  it('prints the trajectory: every N-th step and always the last', () => {
    const r = cli(
      'simulate',
      robot,
      '--q0',
      '0.5,-0.3',
      '--qd0',
      '0,0.1',
      '--t',
      '0.0105',
      '--dt',
      '1e-3',
      '--every',
      '4',
    );
    expect(r.err).toBe('');
    expect(r.status).toBe(0);
    const tr = JSON.parse(r.out);
    expect(tr.t.map((t: number) => Number(t.toFixed(6)))).toEqual([0, 0.004, 0.008, 0.011]);
    expect(tr.q).toHaveLength(4);
    expect(tr.qd[0]).toEqual([0, 0.1]);
    expect(tr.energy).toHaveLength(4);
    expect(Math.abs(tr.energy[3] - tr.energy[0])).toBeLessThan(1e-9);
  });
  it('holds still under gravity compensation, with the symplectic integrator too', () => {
    for (const integrator of ['rk4', 'symplectic']) {
      const r = cli(
        'simulate',
        robot,
        '--q0',
        '0.5,-0.3',
        '--torque',
        'gravity',
        '--integrator',
        integrator,
        '--t',
        '0.5',
        '--every',
        '500',
      );
      expect(r.status).toBe(0);
      const tr = JSON.parse(r.out);
      expect(Math.max(...tr.qd.at(-1).map(Math.abs))).toBeLessThan(1e-9);
    }
  });
  const bad: [string, string[], RegExp][] = [
    ['wrong q0 length', ['--q0', '1,2,3'], /--q0 needs 2 comma-separated numbers/],
    ['q0 not numbers', ['--q0', '1,x'], /--q0: entry 2 is not a number: "x"/],
    ['negative dt', ['--dt', '-1'], /--dt must be a positive number/],
    ['zero dt', ['--dt', '0'], /--dt must be a positive number/],
    ['bad every', ['--every', '2.5'], /--every must be a whole number/],
    ['bad torque', ['--torque', 'magic'], /--torque must be one of zero, gravity, pd/],
    [
      'bad integrator',
      ['--integrator', 'euler'],
      /--integrator must be one of auto, rk4, symplectic, implicit/,
    ],
    ['too many steps', ['--t', '1e6'], /steps; at most 10,000,000/],
    ['unknown option', ['--speed', '2'], /unknown option --speed/],
  ];
  for (const [what, args, re] of bad) {
    it(`rejects ${what} with exit 2`, () => {
      const r = cli('simulate', robot, ...args);
      expect(r.status).toBe(2);
      expect(r.err).toMatch(re);
      expect(r.err.trim().split('\n')).toHaveLength(1);
    });
  }
  it('names a symbol without a number', () => {
    const f = file('nosim.json', JSON.stringify({ links: [{ type: 'R', a: 'L', mass: 1 }] }));
    const r = cli('simulate', f);
    expect(r.status).toBe(2);
    expect(r.err).toMatch(/values\.L: no number for symbol "L"/);
  });
  it('stops a blow-up with a message (exit 3)', () => {
    const r = cli('simulate', robot, '--qd0', '5000,0', '--t', '0.01');
    expect(r.status).toBe(3);
    expect(r.err).toMatch(/simulation stopped: the simulation blew up/);
  });
});

describe('dynagen identify and excite', () => {
  const planar = join(EX, 'planar-2r.json');
  it('prints the base parameters and Y_b as text, LaTeX and JSON', () => {
    const text = cli('identify', planar);
    expect(text.status).toBe(0);
    expect(text.out).toContain('ZZ1R = M2*l1^2 + Ia1 + ZZ1   [= 3.5]');
    expect(text.out).toContain('Yb[1,MX1R] = g*C1');
    const json = JSON.parse(cli('identify', planar, '--format', 'json').out);
    expect(json.base.map((b: { name: string }) => b.name)).toEqual([
      'ZZ1R',
      'MX1R',
      'MY1',
      'ZZ2',
      'MX2',
      'MY2',
      'Ia2',
    ]);
    expect(json.rank).toBe(7);
    expect(cli('identify', planar, '--format', 'latex').out).toMatch(/^\\documentclass/);
    const fr = JSON.parse(cli('identify', planar, '--friction', '--format', 'json').out);
    expect(fr.base.map((b: { name: string }) => b.name)).toContain('Fc2');
  });
  it('evaluates Y_b at states', () => {
    const states = file(
      'id-states.json',
      JSON.stringify({ states: [{ q: [0, 0], qd: [0, 0], qdd: [1, 0] }] }),
    );
    const r = JSON.parse(cli('identify', planar, states).out);
    expect(r.base[0]).toEqual({ name: 'ZZ1R', expression: 'M2*l1^2 + Ia1 + ZZ1', value: 3.5 });
    expect(r.results[0].Y[0][0]).toBe(1); // ∂τ1/∂ZZ1R = q̈1
  });
  it('excite writes a log that identify --data fits back to the robot', () => {
    const log = cli('excite', join(EX, 'puma560.json'), '--samples', '800');
    expect(log.status).toBe(0);
    expect(log.out.split('\n')[0]).toMatch(/^t,q1,.*,tau6$/);
    const path = file('puma-log.csv', log.out);
    const fit = JSON.parse(
      cli('identify', join(EX, 'puma560.json'), '--data', path, '--format', 'json').out,
    );
    expect(fit.samples).toBe(800);
    for (const b of fit.base)
      expect(Math.abs(b.value - b.robotValue)).toBeLessThan(
        1e-6 * Math.max(1, Math.abs(b.robotValue)),
      );
  });
  const bad: [string[], RegExp][] = [
    [['identify'], /identify takes a robot file/],
    [['identify', planar, '--format', 'pdf'], /--format must be one of text, latex, json/],
    [['identify', planar, '--data', '/nonexistent.csv'], /cannot read file \(no such file\)/],
    [['excite', planar, '--samples', '0'], /--samples must be a whole number/],
    [['excite', planar, '--noise', '-1'], /--noise must be a standard deviation/],
    [['identify', planar, '--data', 'x.csv', '--cutoff', '0'], /--cutoff must be a frequency/],
    [['excite', planar, '--period', '5'], /--period designs a trajectory: add --optimize/],
    [['identify', planar, '--payload', 'x.csv'], /--payload LOADED.csv needs --data LOG.csv/],
    [
      ['excite', planar, '--optimize', '--qd-max', '1,2,3'],
      /--qd-max must be one limit above 0 \(rad\/s or m\/s\) or 2 of them/,
    ],
    [['identify', planar, '--data', 'x.csv', '--decimate', '1.5'], /--decimate must be a whole/],
  ];
  for (const [args, message] of bad)
    it(`${args.slice(0, 1).concat(args.slice(2)).join(' ')}: exit 2, one line`, () => {
      const r = cli(...args);
      expect(r.status).toBe(2);
      expect(r.err).toMatch(message);
      expect(r.err.trim().split('\n')).toHaveLength(1);
    });
  it('excite --optimize: the designed trajectory as CSV, its coefficients as JSON, the condition numbers', () => {
    const coefficients = join(dir, 'coefficients.json');
    const r = cli(
      'excite',
      planar,
      '--optimize',
      '--evaluations',
      '300',
      '--qd-max',
      '0.8',
      '--samples',
      '500',
      '--coefficients',
      coefficients,
    );
    expect(r.status).toBe(0);
    const m =
      /condition number of the base regressor over one period ([\d.e+]+) \(the fixed series of seed 1\) -> ([\d.e+]+)/.exec(
        r.err,
      );
    expect(m).not.toBeNull();
    expect(Number(m![2])).toBeLessThan(Number(m![1]));
    const rows = r.out.trim().split('\n');
    expect(rows).toHaveLength(501);
    expect(rows[0]).toBe('t,q1,q2,qd1,qd2,qdd1,qdd2,tau1,tau2');
    // at rest at t = 0, |qd| within its limit everywhere
    const first = rows[1]!.split(',').map(Number);
    expect(Math.abs(first[3]!)).toBeLessThan(1e-12);
    for (const row of rows.slice(1)) {
      const v = row.split(',').map(Number);
      expect(Math.max(Math.abs(v[3]!), Math.abs(v[4]!))).toBeLessThanOrEqual(0.8);
    }
    const json = JSON.parse(readFileSync(coefficients, 'utf8'));
    expect(json.period).toBe(10);
    expect(json.harmonics).toBe(5);
    expect(json.joints).toHaveLength(2);
    expect(json.joints[0].a).toHaveLength(5);
    expect(json.limits.qd).toEqual([0.8, 0.8]);
  });
  it('identify --payload: the same log twice carries no load', () => {
    const puma = join(EX, 'puma560.json');
    const path = file('puma-p.csv', cli('excite', puma, '--samples', '400', '--dt', '0.02').out);
    const r = cli('identify', puma, '--data', path, '--payload', path, '--format', 'json');
    expect(r.status).toBe(0);
    const p = JSON.parse(r.out).payload;
    expect(Math.abs(p.mass)).toBeLessThan(1e-9);
    expect(p.samples).toEqual([400, 400]);
    const text = cli('identify', puma, '--data', path, '--payload', path).out;
    expect(text).toMatch(/^# payload held by link 6/);
    expect(text).toContain('inertia about the centre of mass:');
  });
  it('identify --consistent: both fits of the standard parameters, link by link', () => {
    const log = cli(
      'excite',
      join(EX, 'puma560.json'),
      '--noise',
      '0.3',
      '--samples',
      '600',
      '--dt',
      '0.02',
      '--seed',
      '2',
    );
    const path = file('noisy-puma.csv', log.out);
    const r = cli('identify', join(EX, 'puma560.json'), '--data', path, '--consistent');
    expect(r.status).toBe(0);
    expect(r.out).toContain(
      "# physically consistent fit: every link's pseudo-inertia J positive definite",
    );
    const rows = r.out.split('\n').filter((l) => /^\d+\s+(least squares|consistent)/.test(l));
    expect(rows).toHaveLength(12);
    expect(rows.filter((l) => l.includes('consistent ') && l.endsWith('yes'))).toHaveLength(6);
    expect(rows.some((l) => l.includes('least squares') && l.endsWith('NO'))).toBe(true);
    const json = JSON.parse(
      cli('identify', join(EX, 'puma560.json'), '--data', path, '--consistent', '--format', 'json')
        .out,
    );
    expect(
      json.consistent.consistent.links.every((l: { consistent: boolean }) => l.consistent),
    ).toBe(true);
    expect(json.base[0].consistent).toEqual(expect.any(Number));
  });
  it('identify ROBOT.urdf --consistent --write-urdf: the identified URDF reproduces the fitted τ', () => {
    const urdf = join(URDF_DIR, 'ur5_robot.urdf');
    const log = cli('excite', urdf, '--noise', '0.2', '--samples', '800', '--dt', '0.02');
    expect(log.status).toBe(0);
    const path = file('ur5-log.csv', log.out);
    const out = join(dir, 'ur5-identified.urdf');
    const r = cli(
      'identify',
      urdf,
      '--data',
      path,
      '--consistent',
      '--friction',
      '--write-urdf',
      out,
      '--format',
      'json',
    );
    expect(r.err).toBe('');
    const fit = JSON.parse(r.out);
    const pi = fit.consistent.consistent.standard.map((p: { value: number }) => p.value);
    // τ = Y π of the fit, against the exported URDF imported and evaluated
    const model = parseRobotOrThrow(importUrdf(readFileSync(urdf, 'utf8')).doc);
    const reg = numericRegressor(
      baseParameters(identificationModel(model, { friction: true })).idm,
    );
    const back = numericRobot(parseRobotOrThrow(importUrdf(readFileSync(out, 'utf8')).doc));
    const Y = new Float64Array(reg.n * reg.P);
    for (const row of log.out.trim().split('\n').slice(1, 40)) {
      const v = row.split(',').map(Number);
      const [q, qd, qdd] = [v.slice(1, 7), v.slice(7, 13), v.slice(13, 19)];
      reg.evaluate(q, qd, qdd, Y);
      const fitted = Array.from({ length: 6 }, (_, i) =>
        pi.reduce((s: number, p: number, k: number) => s + Y[i * reg.P + k]! * p, 0),
      );
      expect(relativeError(newtonEulerDynamics(back, q, qd, qdd).tau, fitted)).toBeLessThan(1e-9);
    }
    const refused = cli('identify', urdf, '--data', path, '--write-urdf', out);
    expect(refused.status).toBe(2);
    expect(refused.err).toMatch(
      /--write-urdf writes the identified bodies: it needs --data LOG.csv and --consistent/,
    );
  });
  it('a log of t, q and tau only: filtered, differentiated, decimated, and said so', () => {
    // the planar 2R's excitation with its velocity columns dropped, at 1 kHz
    const log = cli('excite', planar, '--samples', '10000', '--dt', '0.001');
    const rows = log.out
      .trim()
      .split('\n')
      .map((l) => l.split(','));
    const keep = rows[0]!.flatMap((h, k) => (/^(t|q\d|tau\d)$/.test(h) ? [k] : []));
    const path = file(
      'qtau.csv',
      rows.map((r) => keep.map((k) => r[k]).join(',')).join('\n') + '\n',
    );
    const text = cli('identify', planar, '--data', path);
    expect(text.err).toBe('');
    expect(text.out).toContain(
      '# log: 10000 rows of t, q, tau at 1000 Hz; q and tau low-passed alike (zero-phase 4th-order Butterworth, cut-off 20 Hz), qd and qdd by central differences, 1 sample in 12 kept: 780 samples',
    );
    const json = JSON.parse(
      cli(
        'identify',
        planar,
        '--data',
        path,
        '--cutoff',
        '10',
        '--decimate',
        '5',
        '--format',
        'json',
      ).out,
    );
    expect(json.log).toEqual({
      rows: 10_000,
      kept: 1758,
      processed: { rate: 1000, cutoff: 10, decimate: 5 },
    });
    // a noise-free log: the fit recovers the robot's own values closely
    for (const b of json.base)
      expect(Math.abs(b.value - b.robotValue)).toBeLessThan(
        1e-3 * Math.max(1, Math.abs(b.robotValue)),
      );
    const gap = file(
      'gap.csv',
      't,q1,q2,tau1,tau2\n0,0,0,0,0\n0.001,0,0,0,0\n0.002,0,0,0,0\n0.004,0,0,0,0\n',
    );
    const r = cli('identify', planar, '--data', gap);
    expect(r.status).toBe(2);
    expect(r.err).toMatch(
      /gap\.csv: line 5, column "t": a step of 0\.002 s where the log's is 0\.001 s/,
    );
  });
  it('a log with a bad cell names its line and column', () => {
    const path = file('bad-log.csv', 'q1,q2,qd1,qd2,qdd1,qdd2,tau1,tau2\n1,2,3,4,5,6,7,oops\n');
    const r = cli('identify', planar, '--data', path);
    expect(r.status).toBe(2);
    expect(r.err).toMatch(/bad-log\.csv: line 2, column "tau2": not a number \("oops"\)/);
  });
});
