/**
 * What a user waits for when typing the command: `dynagen derive examples/planar-2r.json`
 * as a whole process, start-up and printing included, from the package as installed from
 * its tarball (`npm pack`, `npm install` into an empty folder), beside `npm run dynagen`
 * (the TypeScript sources through tsx) and beside npx's own launch (an empty bin).
 */
import { execFileSync, spawnSync } from 'node:child_process';
import { chmodSync, mkdirSync, mkdtempSync, rmSync, symlinkSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';

export interface StartupFigures {
  /** median wall seconds of each way of running the command */
  readonly npx: number;
  readonly bin: number;
  readonly npmRun: number;
  /** npx launching a bin that does nothing */
  readonly npxEmpty: number;
  readonly nodeEmpty: number;
}

function medianWall(cmd: string, args: readonly string[], cwd: string, runs: number): number {
  const times: number[] = [];
  for (let k = 0; k < runs; k++) {
    const t = performance.now();
    const r = spawnSync(cmd, args, { cwd, encoding: 'utf8' });
    times.push((performance.now() - t) / 1000);
    if (r.status !== 0) throw new Error(`${cmd} ${args.join(' ')} failed: ${r.stderr}`);
  }
  times.sort((a, b) => a - b);
  return times[Math.floor(times.length / 2)]!;
}

export function measureStartup(root: string): StartupFigures {
  const tmp = mkdtempSync(join(tmpdir(), 'dynagen-bench-'));
  try {
    const [packed] = JSON.parse(
      execFileSync('npm', ['pack', '--json', '--silent', '--pack-destination', tmp], {
        cwd: root,
        encoding: 'utf8',
      }),
    ) as { filename: string }[];
    const app = join(tmp, 'app');
    mkdirSync(app);
    writeFileSync(join(app, 'package.json'), '{"name":"app","private":true}');
    execFileSync(
      'npm',
      ['install', '--no-audit', '--no-fund', '--prefer-offline', join(tmp, packed!.filename)],
      { cwd: app, stdio: 'ignore' },
    );
    // an empty command beside it: what npx and node cost by themselves
    const empty = join(app, 'node_modules', 'empty-bin');
    mkdirSync(empty);
    writeFileSync(
      join(empty, 'package.json'),
      '{"name":"empty-bin","version":"1.0.0","bin":{"empty-bin":"empty.mjs"}}',
    );
    writeFileSync(join(empty, 'empty.mjs'), '#!/usr/bin/env node\n');
    chmodSync(join(empty, 'empty.mjs'), 0o755);
    symlinkSync('../empty-bin/empty.mjs', join(app, 'node_modules', '.bin', 'empty-bin'));

    const example = join(root, 'examples', 'planar-2r.json');
    const runs = 7;
    const npx = ['--no-install', 'dynagen', 'derive', example];
    medianWall('npx', npx, app, 1); // the first run fills the file cache
    return {
      npx: medianWall('npx', npx, app, runs),
      bin: medianWall(join(app, 'node_modules', '.bin', 'dynagen'), ['derive', example], app, runs),
      npmRun: medianWall('npm', ['run', '-s', 'dynagen', '--', 'derive', example], root, 3),
      npxEmpty: medianWall('npx', ['--no-install', 'empty-bin'], app, runs),
      nodeEmpty: medianWall(process.execPath, ['-e', '0'], app, runs),
    };
  } finally {
    rmSync(tmp, { recursive: true, force: true });
  }
}
