/**
 * The generated C built as the tests build it: gcc -std=c99 -Wall -Wextra -pedantic -Werror
 * (warning-free is part of what is tested), main.c and the generated file linked into `run`.
 */
import { spawnSync } from 'node:child_process';

/** gcc's messages on main.c + `source` in `dir` (empty when it built `dir/run` cleanly). */
export function buildStrictC(dir: string, source: string, optimize: string[] = ['-O1']): string {
  const cc = spawnSync(
    'gcc',
    [
      '-std=c99',
      ...optimize,
      '-Wall',
      '-Wextra',
      '-pedantic',
      '-Werror',
      '-o',
      'run',
      'main.c',
      source,
      '-lm',
    ],
    { cwd: dir, encoding: 'utf8' },
  );
  return cc.stderr;
}
