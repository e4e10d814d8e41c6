/**
 * No robot runs without bound: a derivation works within its term budget and stops early
 * with TermBudgetExceeded (the CLI: exit 3, one line saying how far it got and what to
 * do). The generic 6R and 7R arms (twists and offsets as decimals with symbolic
 * inertials, and as symbols) would otherwise exhaust memory after minutes.
 */
import { spawnSync } from 'node:child_process';
import { mkdtempSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { afterAll, describe, expect, it } from 'vitest';
import { TermBudgetExceeded } from '../../src/cas/term-budget';
import { derive } from '../../src/dynamics/derive';
import { parseRobotOrThrow } from '../../src/robot/parse';
import { genericArm } from '../helpers/generic-robots';

const ROOT = join(__dirname, '..', '..');
const dir = mkdtempSync(join(tmpdir(), 'dynagen-budget-'));
afterAll(() => rmSync(dir, { recursive: true, force: true }));

describe('the term budget', () => {
  it('stops a derivation past the budget, naming the stage', () => {
    const puma = parseRobotOrThrow(
      JSON.parse(readFileSync(join(ROOT, 'examples', 'puma560-symbolic.json'), 'utf8')),
    );
    expect(() => derive(puma, { maxTerms: 2000 })).toThrow(TermBudgetExceeded);
    try {
      derive(puma, { maxTerms: 2000 });
    } catch (e) {
      expect((e as TermBudgetExceeded).message).toMatch(
        /grew past the budget of 2,000 terms \(stopped in \w+, step \d+ of \d+\)/,
      );
    }
    // a finished closed form larger than the budget says its size
    expect(() => derive(puma, { maxTerms: 20_000 })).toThrow(
      /have 21,113 terms, more than the budget/,
    );
    expect(derive(puma).n).toBe(6);
  });

  for (const n of [6, 7]) {
    for (const twists of ['decimal', 'symbolic'] as const) {
      it(`a ${n}R arm with ${twists} generic twists ends with the message (exit 3), not out of memory`, () => {
        const file = join(dir, `generic${n}-${twists}.json`);
        writeFileSync(file, JSON.stringify(genericArm(n, twists)));
        const r = spawnSync(
          process.execPath,
          ['--import', 'tsx', join(ROOT, 'src/cli/entry.ts'), 'derive', file, '--format', 'json'],
          { cwd: ROOT, encoding: 'utf8', timeout: 120_000, maxBuffer: 1 << 28 },
        );
        expect(r.status, r.stderr).toBe(3);
        expect(r.stdout).toBe('');
        expect(r.stderr.trim().split('\n')).toHaveLength(1);
        // stopped while building (grew past the budget) or once built (have N terms, more
        // than the budget): which depends on how much work each term cost
        expect(r.stderr).toMatch(
          /^dynagen: .*: the expanded equations (grew past the budget of 400,000 terms|have [\d,]+ terms, more than the budget of 400,000)/,
        );
        expect(r.stderr).toContain('--format compact');
        expect(r.stderr).toContain('Generic twists and offsets');
      }, 130_000);
    }
  }
});
