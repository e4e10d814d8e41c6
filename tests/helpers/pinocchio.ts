/**
 * Running the Pinocchio scripts beside tests/urdf/pinocchio/ on a URDF and a JSON input (the
 * frame, wrench and floating-base tests): the python that has `pin` (DYNAGEN_PYTHON, else
 * python3), whether it has it, and one call that writes FILE.urdf and FILE.json and runs
 * SCRIPT on them.
 */
import { spawnSync, type SpawnSyncReturns } from 'node:child_process';
import { writeFileSync } from 'node:fs';
import { join } from 'node:path';

export const PYTHON = process.env.DYNAGEN_PYTHON ?? 'python3';
export const hasPinocchio = spawnSync(PYTHON, ['-c', 'import pinocchio']).status === 0;

/** `python SCRIPT FILE.urdf FILE.json ...extra` (SCRIPT in tests/urdf/pinocchio/), its output. */
export function runPinocchioScript(
  script: string,
  file: string,
  urdf: string,
  input: unknown,
  extra: readonly string[] = [],
): SpawnSyncReturns<string> {
  writeFileSync(`${file}.urdf`, urdf);
  writeFileSync(`${file}.json`, JSON.stringify(input));
  return spawnSync(
    PYTHON,
    [join(__dirname, '..', 'urdf', 'pinocchio', script), `${file}.urdf`, `${file}.json`, ...extra],
    { encoding: 'utf8', maxBuffer: 1 << 28 },
  );
}
