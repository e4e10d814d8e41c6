/** dynagen export ROBOT.json --format urdf: the robot as a URDF (urdf/urdf-export.ts). */
import { exportUrdf } from '../urdf/urdf-export';
import { choice, parseArgs } from './args';
import { CliError } from './errors';
import { readRobot, withRobotFile } from './io';
import type { Io } from './main';

export function runExport(argv: readonly string[], io: Io): void {
  const { positional, options } = parseArgs(argv, { format: 'value' });
  if (positional.length !== 1) throw new CliError('export takes one robot file');
  choice('format', options.get('format'), ['urdf'] as const, 'urdf');
  const path = positional[0]!;
  const robot = readRobot(path);
  io.out(withRobotFile(path, () => exportUrdf(robot)));
}
