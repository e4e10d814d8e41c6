/**
 * dynagen export ROBOT.json --format urdf: the robot as a URDF: its source file with the
 * robot's bodies written back (urdf/urdf-writeback.ts) when it was imported from one, else a
 * new file (urdf/urdf-export.ts).
 */
import { numericRobot } from '../numeric/numeric-robot';
import { identifiedUrdf } from '../urdf/urdf-writeback';
import { choice, parseArgs } from './args';
import { CliError } from './errors';
import { readRobot, withRobotFile } from './io';
import type { Io } from './main';

export function runExport(argv: readonly string[], io: Io): void {
  const { positional, options } = parseArgs(argv, { format: 'value' });
  if (positional.length !== 1) throw new CliError('export takes one robot file');
  choice('format', options.get('format'), ['urdf'] as const, 'urdf');
  const path = positional[0]!;
  const robot = readRobot(path, 'export');
  const written = withRobotFile(path, () => identifiedUrdf(robot, numericRobot(robot)));
  if (written.note) io.err(`dynagen: note: ${written.note}\n`);
  io.out(written.urdf);
}
