/**
 * The package as a user gets it: `npm pack`, install the tarball into an empty folder, then
 * run the installed command and import the API from an ES module and from TypeScript
 * (type-checked by the project's tsc against the package's own .d.ts, compiled and run).
 */
import { execFileSync, spawnSync } from 'node:child_process';
import { mkdirSync, mkdtempSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { run } from '../../src/cli/main';

const ROOT = join(__dirname, '..', '..');
const TSC = join(ROOT, 'node_modules', 'typescript', 'bin', 'tsc');
let tmp = '';
let app = '';

function sh(cmd: string, args: string[], cwd: string) {
  return spawnSync(cmd, args, { cwd, encoding: 'utf8', env: { ...process.env, CI: 'true' } });
}

beforeAll(() => {
  tmp = mkdtempSync(join(tmpdir(), 'dynagen-pack-'));
  const packed = JSON.parse(
    execFileSync('npm', ['pack', '--json', '--silent', '--pack-destination', tmp], {
      cwd: ROOT,
      encoding: 'utf8',
    }),
  ) as { filename: string; files: { path: string }[] }[];
  const tarball = join(tmp, packed[0]!.filename);
  const files = packed[0]!.files.map((f) => f.path);
  // compiled code and types ship; the TypeScript sources and tests do not
  expect(files).toEqual(
    expect.arrayContaining(['lib/index.js', 'lib/index.d.ts', 'lib/cli.js', 'bin/dynagen.mjs']),
  );
  expect(files.some((f) => f.startsWith('src/') || f.startsWith('tests/'))).toBe(false);
  app = join(tmp, 'app');
  mkdirSync(app);
  writeFileSync(
    join(app, 'package.json'),
    JSON.stringify({ name: 'app', private: true, type: 'module' }),
  );
  const install = sh(
    'npm',
    ['install', '--no-audit', '--no-fund', '--prefer-offline', tarball],
    app,
  );
  expect(install.status, install.stderr).toBe(0);
}, 180_000);

afterAll(() => {
  if (tmp) rmSync(tmp, { recursive: true, force: true });
});

describe('the packed and installed package', () => {
  it('installs with no dependencies of its own', () => {
    const pkg = JSON.parse(readFileSync(join(app, 'node_modules/dynagen/package.json'), 'utf8'));
    expect(pkg.dependencies ?? {}).toEqual({});
    expect(pkg.exports['.'].types).toBe('./lib/index.d.ts');
  });

  it('runs `npx dynagen derive` on an example, printing what the sources print', () => {
    const example = join(app, 'node_modules/dynagen/examples/planar-2r.json');
    const r = sh('npx', ['--no-install', 'dynagen', 'derive', example], app);
    expect(r.stderr).toBe('');
    expect(r.status).toBe(0);
    let expected = '';
    run(['derive', example], { out: (s) => (expected += s), err: () => {} });
    expect(r.stdout).toBe(expected);
    expect(r.stdout).toContain('tau1 =');
  });

  it('gives the installed command the same one-line errors (exit 2)', () => {
    const r = sh('npx', ['--no-install', 'dynagen', 'derive', 'missing.json'], app);
    expect(r.status).toBe(2);
    expect(r.stderr).toBe('dynagen: missing.json: cannot read file (no such file)\n');
  });

  it('imports the API from an ES module and derives the planar 2R arm', () => {
    writeFileSync(
      join(app, 'main.mjs'),
      `import { readFileSync } from 'node:fs';
import { loadRobot, derive, formatDerivation, evaluate, newtonEuler, compileRobot, simulate, frames, externalTorque, VERSION } from 'dynagen';
const doc = JSON.parse(readFileSync('node_modules/dynagen/examples/planar-2r.json', 'utf8'));
const robot = loadRobot(doc);
const d = derive(robot);
const state = { q: [0.3, -0.7], qd: [0.2, 0.5], qdd: [1.1, -0.4] };
const model = compileRobot(robot);
const traj = simulate(model, [0.1, 0.2], [0, 0], { dt: 1e-3, torque: 'zero', integrator: 'rk4' }, 0.1, 50);
let error = '';
try { loadRobot({ ...doc, links: [{ ...doc.links[0], alpha: 'foo(1)' }] }); } catch (e) { error = e.errors[0].path + ': ' + e.errors[0].message; }
console.log(JSON.stringify({
  version: VERSION,
  text: formatDerivation(d, 'text'),
  symbolic: evaluate(d, state).tau,
  newtonEuler: newtonEuler(robot, state).tau,
  samples: traj.t.length,
  error,
  tip: frames(robot, ['link2'], state).frames.link2.pose,
  pushed: externalTorque(robot, state, [{ frame: 'link2', force: [0, 1, 0], moment: [0, 0, 0], reference: 'local_world_aligned' }]),
}));
`,
    );
    const r = sh('node', ['main.mjs'], app);
    expect(r.stderr).toBe('');
    const out = JSON.parse(r.stdout);
    expect(out.version).toBe(JSON.parse(readFileSync(join(ROOT, 'package.json'), 'utf8')).version);
    expect(out.text).toContain('tau2 =');
    expect(out.symbolic).toHaveLength(2);
    out.symbolic.forEach((x: number, i: number) =>
      expect(Math.abs(x - out.newtonEuler[i])).toBeLessThan(1e-9 * Math.max(1, Math.abs(x))),
    );
    expect(out.samples).toBe(3);
    expect(out.error).toMatch(/^links\[0\]\.alpha: unknown function "foo"/);
    // a force of 1 N along y at the tip: joint 1's torque is the tip's x
    expect(out.tip).toHaveLength(4);
    expect(out.pushed[0]).toBeCloseTo(out.tip[0][3], 12);
  });

  it("runs the README's Library example as written", () => {
    const readme = readFileSync(join(ROOT, 'README.md'), 'utf8');
    const example = /## Library[\s\S]*?```js\n([\s\S]*?)```/.exec(readme)?.[1];
    expect(example).toContain("from 'dynagen'");
    writeFileSync(join(app, 'readme.mjs'), example!);
    const r = sh('node', ['readme.mjs'], app);
    expect(r.stderr).toBe('');
    expect(r.status).toBe(0);
    expect(r.stdout).toContain('tau1 =');
  });

  it('type-checks and runs a TypeScript program against the package types', () => {
    writeFileSync(
      join(app, 'tsconfig.json'),
      JSON.stringify({
        compilerOptions: {
          target: 'ES2022',
          module: 'NodeNext',
          moduleResolution: 'NodeNext',
          strict: true,
          types: [],
          outDir: 'out',
        },
        files: ['main.ts'],
      }),
    );
    writeFileSync(
      join(app, 'main.ts'),
      `import { derive, formatDerivation, loadRobot, newtonEuler, evaluate, type Derivation, type RobotModel } from 'dynagen';
const robot: RobotModel = loadRobot({
  name: 'planar 2R',
  convention: 'standard',
  inertiaFrame: 'com',
  gravity: ['0', '-g', '0'],
  links: [
    { type: 'R', theta: '0', d: '0', a: 'l1', alpha: '0', mass: 'm1', com: ['0', '0', '0'],
      inertia: { xx: '0', yy: '0', zz: '0' }, Ia: '0' },
    { type: 'R', theta: '0', d: '0', a: 'l2', alpha: '0', mass: 'm2', com: ['0', '0', '0'],
      inertia: { xx: '0', yy: '0', zz: '0' }, Ia: '0' },
  ],
  values: { g: 9.81, l1: 1, l2: 0.8, m1: 2, m2: 1.5 },
});
const d: Derivation = derive(robot, { method: 'lagrange-euler' });
const n: number = d.n;
export function typeErrors(): void {
  // @ts-expect-error the format is 'text' | 'latex' | 'json'
  formatDerivation(d, 'html');
  // @ts-expect-error a state needs q
  evaluate(d, { qd: [0, 0] });
}
let sizeError = '';
try { evaluate(d, { q: [1, 2, 3] }); } catch (e) { sizeError = (e as Error).message; }
const state = { q: [0.4, 1.2], qd: [-0.3, 0.9], qdd: [0.5, 0.1] };
const a: number[] = evaluate(d, state).tau;
const b: number[] = newtonEuler(robot, state).tau;
const latex: string = formatDerivation(d, 'latex');
console.log(JSON.stringify({ n, a, b, sizeError, latex: latex.includes('\\\\begin{document}') }));
`,
    );
    const tsc = sh('node', [TSC, '-p', 'tsconfig.json'], app);
    expect(tsc.stdout + tsc.stderr).toBe('');
    expect(tsc.status).toBe(0);
    const r = sh('node', ['out/main.js'], app);
    expect(r.stderr).toBe('');
    const out = JSON.parse(r.stdout);
    expect(out.n).toBe(2);
    expect(out.latex).toBe(true);
    expect(out.sizeError).toBe('state.q has 3 entries; the robot has 2 joints');
    out.a.forEach((x: number, i: number) =>
      expect(Math.abs(x - out.b[i])).toBeLessThan(1e-9 * Math.max(1, Math.abs(x))),
    );
  });
});
