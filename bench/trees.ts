/**
 * The tree figures of npm run bench (issue 21): the Panda with its two fingers and two
 * Panda arms on a torso (tests/fixtures/urdf, imported whole) and the two-branch example:
 * import, derivation and the printed report in process (after a warm-up run of each), the
 * base parameters, and the generated C tau of the tree against its single arm.
 */
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { derive, derivationSize } from '../src/dynamics/derive';
import { formatReport } from '../src/dynamics/format-report';
import { buildReport } from '../src/dynamics/report';
import { baseParameters } from '../src/identification/base-params';
import { identificationModel } from '../src/identification/standard-params';
import { parseRobotOrThrow } from '../src/robot/parse';
import { importUrdf } from '../src/urdf/urdf-import';
import { treeCodegenRates } from './codegen';

const ms = (f: () => void) => {
  f(); // warm-up
  const t = performance.now();
  f();
  return performance.now() - t;
};

export function treeLines(root: string): string[] {
  const urdf = join(root, 'tests', 'fixtures', 'urdf');
  const lines = ['trees (in process, after a warm-up run of each)'];
  const cases: [string, () => Record<string, unknown>][] = [
    [
      'two-branch.json (2R + SCARA)',
      () => JSON.parse(readFileSync(join(root, 'examples', 'two-branch.json'), 'utf8')),
    ],
    [
      'panda.urdf whole (arm + 2 fingers)',
      () => importUrdf(readFileSync(join(urdf, 'panda.urdf'), 'utf8')).doc,
    ],
    [
      'dual-panda.urdf whole (two arms)',
      () => importUrdf(readFileSync(join(urdf, 'dual-panda.urdf'), 'utf8')).doc,
    ],
  ];
  for (const [label, doc] of cases) {
    let robot = parseRobotOrThrow(doc());
    const importMs = ms(() => (robot = parseRobotOrThrow(doc())));
    let d = derive(robot);
    const deriveMs = ms(() => (d = derive(robot)));
    let chars = 0;
    const printMs = ms(() => (chars = formatReport(buildReport(d), 'text').length));
    let base = 0;
    const baseMs = ms(() => (base = baseParameters(identificationModel(robot)).base.length));
    const target =
      robot.links.length === 14
        ? ' (target: derived and printed <= 2000 ms: ' +
          (deriveMs + printMs <= 2000 ? 'meets' : 'MISSES') +
          ')'
        : '';
    lines.push(
      `  ${label.padEnd(36)} ${String(robot.links.length).padStart(2)} joints  import ${importMs.toFixed(0).padStart(4)} ms  derive ${deriveMs.toFixed(0).padStart(4)} ms (${derivationSize(d).toLocaleString('en')} terms)  print ${printMs.toFixed(0).padStart(5)} ms (${(chars / 1000).toFixed(0)} kB)  ${base} base parameters in ${baseMs.toFixed(0)} ms${target}`,
    );
  }
  lines.push('  (the page: npm run bench:page, "two Panda arms" row)');
  lines.push('');
  lines.push(...treeCodegenRates(urdf));
  return lines;
}

/**
 * Robots of any size (issue 32 part 1), in a fresh process as the user runs them: the
 * 101-joint dual-arm mobile manipulator (tests/helpers/mobile-manipulator.ts) as a URDF file,
 * `dynagen codegen ROBOT.urdf --lang c` (import and the default functions, files written) and
 * `dynagen eval ROBOT.urdf STATES.json` of 10 states (the recursion, chosen by itself), timed
 * from the call to the last byte, with the bundled command (bench/cli-bundle.ts).
 */
export async function largeRobotCase(bundle: string) {
  const { mkdtempSync, writeFileSync, readdirSync, statSync } = await import('node:fs');
  const { tmpdir } = await import('node:os');
  const { mobileManipulatorUrdf } = await import('../tests/helpers/mobile-manipulator');
  const { pathToFileURL } = await import('node:url');
  const { run } = (await import(pathToFileURL(bundle).href)) as typeof import('../src/cli/main');
  const dir = mkdtempSync(join(tmpdir(), 'dynagen-bench-large-'));
  const urdf = join(dir, 'dual_arm_mobile.urdf');
  writeFileSync(urdf, mobileManipulatorUrdf(101));
  const states = join(dir, 'states.json');
  const v = (k: number) => Array.from({ length: 101 }, (_, i) => Math.sin(i + k));
  writeFileSync(
    states,
    JSON.stringify({
      states: Array.from({ length: 10 }, (_, k) => ({ q: v(k), qd: v(k + 1), qdd: v(k + 2) })),
    }),
  );
  const io = { out: () => undefined, err: () => undefined };
  let t = performance.now();
  const codegenStatus = run(['codegen', urdf, '--lang', 'c', '--out', join(dir, 'c')], io);
  const codegenMs = performance.now() - t;
  const bytes = readdirSync(join(dir, 'c')).reduce(
    (s, f) => s + statSync(join(dir, 'c', f)).size,
    0,
  );
  t = performance.now();
  const evalStatus = run(['eval', urdf, states], io);
  const evalMs = performance.now() - t;
  return { codegenMs, codegenStatus, bytes, evalMs, evalStatus };
}

/** The lines of largeRobotCase's figures. */
export function largeRobotLines(f: Awaited<ReturnType<typeof largeRobotCase>>): string[] {
  return [
    'robots of any size: a 101-joint dual-arm mobile manipulator (URDF, a fresh process)',
    `  dynagen codegen ROBOT.urdf --lang c (import + tau, M, G, Cqd, C, fd): ${f.codegenMs.toFixed(0)} ms, ${(f.bytes / 1e6).toFixed(1)} MB of C (target <= 2000 ms: ${f.codegenStatus === 0 && f.codegenMs <= 2000 ? 'meets' : 'MISSES'})`,
    `  dynagen eval ROBOT.urdf STATES.json (10 states, the recursion): ${f.evalMs.toFixed(0)} ms${f.evalStatus === 0 ? '' : ' (FAILED)'}`,
  ];
}
