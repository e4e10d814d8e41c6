/** Reading the command line's input files, with errors that name the file and field. */
import { refuseConstraints } from '../robot/loop-support';
import { LineSplitter } from '../identification/line-splitter';
import { closeSync, openSync, readFileSync, readSync, statSync } from 'node:fs';
import { StringDecoder } from 'node:string_decoder';
import { physicalIssues } from '../numeric/physical-consistency';
import { parseRobot } from '../robot/parse';
import { importUrdf, withSource } from '../urdf/urdf-import';
import { UrdfError } from '../urdf/urdf-model';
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
    throw cannotRead(path, e);
  }
}

function cannotRead(path: string, e: unknown): CliError {
  const code = (e as NodeJS.ErrnoException).code;
  const why =
    code === 'ENOENT'
      ? 'no such file'
      : code === 'EISDIR'
        ? 'is a directory'
        : code === 'EACCES'
          ? 'permission denied'
          : (e as Error).message;
  return new CliError(`${path}: cannot read file (${why})`);
}

/**
 * The file's lines one by one (numbered from 1), read in chunks of 1 MiB: memory for a
 * chunk and a line, whatever the file's size (a log of 10⁸ rows). Errors of `line` pass.
 */
export function readLines(path: string, line: (text: string, lineNo: number) => void): void {
  let fd: number;
  try {
    fd = openSync(path, 'r');
  } catch (e) {
    throw cannotRead(path, e);
  }
  try {
    const buf = Buffer.alloc(1 << 20);
    const decoder = new StringDecoder('utf8');
    const lines = new LineSplitter(line);
    for (;;) {
      let got: number;
      try {
        got = readSync(fd, buf, 0, buf.length, null);
      } catch (e) {
        throw cannotRead(path, e);
      }
      if (got === 0) break;
      lines.push(decoder.write(buf.subarray(0, got)));
    }
    lines.push(decoder.end());
    lines.end();
  } finally {
    closeSync(fd);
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

/** A robot file: JSON in the robot format, or a URDF (imported as `dynagen import` does). */
export function readRobot(path: string, refuseConstraintsFor?: string): RobotModel {
  const robot = readRobotFile(path);
  // a command not written for closed chains names itself (robot/loop-support.ts)
  if (refuseConstraintsFor)
    withRobotFile(path, () => refuseConstraints(robot, refuseConstraintsFor));
  return robot;
}

function readRobotFile(path: string): RobotModel {
  if (/\.urdf$/i.test(path)) {
    let doc: Record<string, unknown>;
    try {
      const text = readText(path);
      // the file kept as the robot's source: identify and export write it back
      doc = withSource(importUrdf(text).doc, text);
    } catch (e) {
      if (e instanceof UrdfError) throw new CliError(`${path}: ${e.message}`);
      throw e;
    }
    const r = parseRobot(doc);
    if (!r.ok) throw new CliError(robotErrorLine(path, r.errors));
    return r.robot;
  }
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
