/**
 * The printed equations are a function of the robot alone: the same in a fresh process as
 * after other robots were derived (which gives the variables other indices, and fills the
 * factoring memo), as in the page's worker when the user switches examples.
 */
import { spawnSync } from 'node:child_process';
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import { derive } from '../../src/dynamics/derive';
import { buildReport } from '../../src/dynamics/report';
import { textReport } from '../../src/dynamics/text-report';
import { parseRobotOrThrow } from '../../src/robot/parse';
import { EXAMPLES_DIR } from '../helpers/paths';

const ROOT = join(__dirname, '..', '..');
const load = (f: string) =>
  parseRobotOrThrow(JSON.parse(readFileSync(join(EXAMPLES_DIR, f), 'utf8')));

describe('printing does not depend on what the process derived before', () => {
  it('PUMA 560 (symbolic) after the 7-joint arm, Stanford 6 and the UR5 = in a fresh process', () => {
    // first other robots, whose variables (q1 … q7, their parameters) take the low indices
    for (const f of ['panda7-symbolic.json', 'stanford6-symbolic.json', 'ur5.json'])
      buildReport(derive(load(f)));
    const here = textReport(buildReport(derive(load('puma560-symbolic.json'))));
    const fresh = spawnSync(
      process.execPath,
      [
        '--import',
        'tsx',
        join(ROOT, 'src/cli/entry.ts'),
        'derive',
        join(EXAMPLES_DIR, 'puma560-symbolic.json'),
      ],
      { cwd: ROOT, encoding: 'utf8', maxBuffer: 1 << 26 },
    );
    expect(fresh.status, fresh.stderr).toBe(0);
    expect(here).toBe(fresh.stdout);
  }, 60_000);
});
