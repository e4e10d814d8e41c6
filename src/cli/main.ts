/**
 * dynagen command line.
 *
 *   dynagen derive ROBOT.json [--format text|latex|json] [--method energy|lagrange-euler]
 *   dynagen eval ROBOT.json STATES.json [--method symbolic|newton-euler]
 *
 * Bad input prints one line naming the file and field to standard error and exits 2.
 */
import { derive, METHODS } from '../dynamics/derive';
import { latexDocument } from '../dynamics/latex-document';
import { buildReport, type DerivationReport } from '../dynamics/report';
import { evaluateDerivation } from '../numeric/evaluate-derivation';
import { newtonEulerDynamics } from '../numeric/newton-euler';
import { numericRobot } from '../numeric/numeric-robot';
import { RobotConfigError } from '../robot/types';
import { choice, parseArgs } from './args';
import { CliError } from './errors';
import { readJson, readRobot } from './io';
import { parseStates } from './states';

export const USAGE = `usage:
  dynagen derive ROBOT.json [--format text|latex|json] [--method energy|lagrange-euler]
  dynagen eval ROBOT.json STATES.json [--method symbolic|newton-euler]
  dynagen help

ROBOT.json follows docs/robot-format.md; STATES.json is {"states": [{"q": [...], "qd": [...], "qdd": [...]}]}.`;

export interface Io {
  out(s: string): void;
  err(s: string): void;
}

function textReport(r: DerivationReport): string {
  const lines: string[] = [];
  lines.push(
    `# ${r.name || 'robot'}: ${r.n} joints (${r.jointTypes}), ${r.convention} DH, inertia about the ${r.inertiaFrame}`,
  );
  lines.push(
    `# tau = D(q) qdd + C(q, qd) qd + G(q); S1 = sin(q1), C1 = cos(q1); route: ${r.method}; ${r.terms} terms`,
  );
  lines.push('', '## Equations of motion');
  r.equations.forEach((e, i) => lines.push(`tau${i + 1} = ${e.text}`));
  lines.push('', '## Inertia matrix D (symmetric; upper triangle)');
  for (let i = 0; i < r.n; i++)
    for (let k = i; k < r.n; k++) lines.push(`D${i + 1}${k + 1} = ${r.D[i]![k]!.text}`);
  lines.push('', '## Christoffel symbols c_ijk (nonzero, j <= k; c_ijk = c_ikj)');
  for (let i = 0; i < r.n; i++) {
    for (let j = 0; j < r.n; j++) {
      for (let k = j; k < r.n; k++) {
        const c = r.christoffel[i]![j]![k]!.text;
        if (c !== '0') lines.push(`c${i + 1}${j + 1}${k + 1} = ${c}`);
      }
    }
  }
  lines.push('', '## Gravity vector G');
  r.G.forEach((g, i) => lines.push(`G${i + 1} = ${g.text}`));
  lines.push('', `## Transform T0${r.n} (rows)`);
  for (const row of r.T0[r.n - 1]!) lines.push(`[ ${row.map((x) => x.text).join(', ')} ]`);
  return lines.join('\n') + '\n';
}

function runDerive(argv: readonly string[], io: Io): void {
  const { positional, options } = parseArgs(argv, { format: 'value', method: 'value' });
  if (positional.length !== 1) throw new CliError('derive takes one robot file');
  const format = choice(
    'format',
    options.get('format'),
    ['text', 'latex', 'json'] as const,
    'text',
  );
  const method = choice('method', options.get('method'), METHODS, 'energy');
  const robot = readRobot(positional[0]!);
  const report = buildReport(derive(robot, { method }));
  if (format === 'json') io.out(JSON.stringify(report, null, 1) + '\n');
  else if (format === 'latex') io.out(latexDocument(report));
  else io.out(textReport(report));
}

function runEval(argv: readonly string[], io: Io): void {
  const { positional, options } = parseArgs(argv, { method: 'value' });
  if (positional.length !== 2) throw new CliError('eval takes a robot file and a states file');
  const method = choice(
    'method',
    options.get('method'),
    ['symbolic', 'newton-euler'] as const,
    'symbolic',
  );
  const robot = readRobot(positional[0]!);
  const states = parseStates(readJson(positional[1]!), robot.links.length, positional[1]!);
  let results;
  if (method === 'newton-euler') {
    const nr = numericRobot(robot);
    results = states.map((s) => newtonEulerDynamics(nr, s.q, s.qd!, s.qdd!));
  } else {
    numericRobot(robot); // checks every symbol has a number before the derivation
    const d = derive(robot);
    results = states.map((s) => evaluateDerivation(d, s));
  }
  io.out(JSON.stringify({ results }, null, 1) + '\n');
}

/** Runs the command line; returns the exit status. */
export function run(argv: readonly string[], io: Io): number {
  try {
    const [cmd, ...rest] = argv;
    switch (cmd) {
      case 'derive':
        runDerive(rest, io);
        return 0;
      case 'eval':
        runEval(rest, io);
        return 0;
      case 'help':
      case '--help':
      case '-h':
        io.out(USAGE + '\n');
        return 0;
      case undefined:
        io.err(USAGE + '\n');
        return 2;
      default:
        throw new CliError(`unknown command "${cmd}" (try: dynagen help)`);
    }
  } catch (e) {
    if (e instanceof CliError) io.err(`dynagen: ${e.message}\n`);
    else if (e instanceof RobotConfigError)
      io.err(
        `dynagen: ${e.errors.map((x) => (x.path ? `${x.path}: ${x.message}` : x.message))[0]}\n`,
      );
    else io.err(`dynagen: internal error: ${(e as Error).message}\n`);
    return e instanceof CliError || e instanceof RobotConfigError ? 2 : 1;
  }
}
