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
