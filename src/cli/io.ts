/** Reading the command line's input files, with errors that name the file and field. */
import { readFileSync, statSync } from 'node:fs';
import { physicalIssues } from '../numeric/physical-consistency';
import { parseRobot } from '../robot/parse';
import type { Io } from './main';
import { RobotConfigError, type ConfigError, type RobotModel } from '../robot/types';
import { CliError } from './errors';

export const MAX_INPUT_BYTES = 20 * 1024 * 1024;

/** A file's text, or a CliError naming it (missing, a directory, unreadable, too large). */
export function readText(path: string, maxBytes = MAX_INPUT_BYTES): string {
  try {
    if (statSync(path).size > maxBytes)
      throw new CliError(`${path}: file is larger than ${maxBytes} bytes`);
    return readFileSync(path, 'utf8');
  } catch (e) {
    if (e instanceof CliError) throw e;
    const code = (e as NodeJS.ErrnoException).code;
    const why =
      code === 'ENOENT'
        ? 'no such file'
        : code === 'EISDIR'
          ? 'is a directory'
          : code === 'EACCES'
            ? 'permission denied'
            : (e as Error).message;
    throw new CliError(`${path}: cannot read file (${why})`);
  }
}

export function readJson(path: string): unknown {
  const text = readText(path);
  try {
    return JSON.parse(text);
  } catch (e) {
    throw new CliError(`${path}: invalid JSON (${(e as Error).message})`);
  }
}

/** One line for the robot file's first problem: `robot.json: links[2].alpha: … (and 2 more)`. */
function robotErrorLine(path: string, errors: readonly ConfigError[]): string {
  const first = errors[0]!;
  const more = errors.length > 1 ? ` (and ${errors.length - 1} more)` : '';
  return `${path}: ${first.path ? `${first.path}: ` : ''}${first.message}${more}`;
}

export function readRobot(path: string): RobotModel {
  const r = parseRobot(readJson(path));
  if (!r.ok) throw new CliError(robotErrorLine(path, r.errors));
  return r.robot;
}

/**
 * Runs a command's work on the robot read from `path`: a problem found in the robot later
 * (while deriving, compiling or evaluating it) names the file as a parse error does.
 */
export function withRobotFile<T>(path: string, work: () => T): T {
  try {
    return work();
  } catch (e) {
    if (e instanceof RobotConfigError) throw new CliError(robotErrorLine(path, e.errors));
    throw e;
  }
}

/**
 * Notes on standard error for inertials that no body can have (a mass <= 0, a tensor failing
 * the triangle inequality): the command still runs; `consequence` says what it may spoil.
 */
export function notePhysicalIssues(robot: RobotModel, io: Io, consequence = ''): void {
  for (const x of physicalIssues(robot))
    io.err(`dynagen: note: ${x.message}${consequence ? `; ${consequence}` : ''}\n`);
}
