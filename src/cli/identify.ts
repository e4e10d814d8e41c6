/**
 * dynagen identify ROBOT.json [STATES.json] [--data LOG.csv [--cutoff HZ] [--decimate N]
 *     [--consistent [--write-urdf OUT.urdf]] [--payload LOADED.csv]] [--friction]
 *     [--format text|latex|json]
 *     [--max-terms N]
 * dynagen excite ROBOT.json [--samples N] [--dt S] [--noise SIGMA] [--seed K]
 *     [--optimize [--period S] [--harmonics L] [--qd-max X] [--qdd-max Y] [--evaluations N]
 *      [--coefficients FILE] [--friction]]
 *
 * identify: the standard and base parameters and the base regressor Y_b (identification/);
 * with STATES.json, Y_b at each state as JSON {"base": [{name, expression, value}],
 * "results": [{"Y": [[…]]}]}; with --data, the base parameters fitted to the log by
 * weighted least squares (text or JSON). The log is read line by line (any size); one of
 * t, q and τ only is filtered, differentiated and decimated (identification/log-stream.ts;
 * --cutoff and --decimate override the defaults fs/50 and fs/(4·cutoff)). excite: a synthetic log (CSV) of an exciting
 * trajectory with the robot's own numbers, optionally noisy, to try the loop; with
 * --optimize, the trajectory designed for the best-conditioned base regressor within the
 * joints' limits (identification/excitation-design.ts), its coefficients as JSON with
 * --coefficients, the condition numbers before and after on standard error.
 */
import { regressorEvaluator } from '../identification/evaluate';
import { writeFileSync } from 'node:fs';
import { baseParameters } from '../identification/base-params';
import { excitationLog } from '../identification/excitation';
import {
  consistentFit,
  ConsistencyError,
  type ConsistentFit,
  type LinkPhysics,
  type StandardFit,
} from '../identification/consistent-fit';
import { designExcitation } from '../identification/excitation-design';
import { identifiedRobot } from '../identification/identified-robot';
import { identifyPayload, type Payload } from '../identification/payload';
import { identifiedUrdf } from '../urdf/urdf-writeback';
import { trajectoryJson } from '../identification/fourier-trajectory';
import { identificationModel } from '../identification/standard-params';
import { fitBaseParameters, FitError, type FitResult } from '../identification/fit';
import { formatLog } from '../identification/log-csv';
import { LogError, LogReader, type LogSummary } from '../identification/log-stream';
import {
  identificationLatex,
  identificationText,
  identify,
  type IdentificationReport,
} from '../identification/report';
import { numericRobot } from '../numeric/numeric-robot';
import { choice, maxTermsOption, parseArgs } from './args';
import { CliError } from './errors';
import { readJson, readLines, readRobot, withRobotFile } from './io';
import { refuseFloating } from '../robot/base-support';
import { couplingOf } from '../model/coupling';
import type { Io } from './main';
import { parseStates } from './states';

/** A log file read line by line, filtered as the options say; a LogError names the file. */
function readLogFile(file: string, n: number, options: ReadonlyMap<string, string>) {
  try {
    const reader = new LogReader(n, logOptions(options));
    readLines(file, (text, lineNo) => reader.line(text, lineNo));
    return reader.finish();
  } catch (e) {
    if (e instanceof LogError) throw new CliError(`${file}: ${e.message}`);
    throw e;
  }
}

export function runIdentify(argv: readonly string[], io: Io): void {
  const { positional, options } = parseArgs(argv, {
    format: 'value',
    friction: 'flag',
    data: 'value',
    cutoff: 'value',
    decimate: 'value',
    consistent: 'flag',
    'write-urdf': 'value',
    payload: 'value',
    'max-terms': 'value',
  });
  if (positional.length < 1 || positional.length > 2)
    throw new CliError('identify takes a robot file, and optionally a states file');
  const format = choice(
    'format',
    options.get('format'),
    ['text', 'latex', 'json'] as const,
    'text',
  );
  const path = positional[0]!;
  const robot = readRobot(path, 'identify');
  withRobotFile(path, () => refuseFloating(robot, 'identification'));
  // coupled joints (issue 33): the states and logs in the independent coordinates y
  const coupling = couplingOf(robot);
  const coordinates = coupling?.m ?? robot.links.length;
  const maxTerms = maxTermsOption(options.get('max-terms'));
  const data = options.get('data');
  const { b, report } = withRobotFile(path, () =>
    identify(robot, { friction: options.has('friction'), maxTerms }),
  );
  if (positional.length === 2) {
    const states = parseStates(readJson(positional[1]!), coordinates, positional[1]!);
    const pushed = states.findIndex((s) => s.wrenches);
    if (pushed >= 0)
      throw new CliError(
        `${positional[1]!}: states[${pushed}].wrenches: identify evaluates Y_b at q, q̇, q̈ only (the regressor has no external forces); remove the wrenches`,
      );
    const ev = withRobotFile(path, () => {
      try {
        return regressorEvaluator(b);
      } catch (e) {
        if (e instanceof RangeError)
          throw new CliError(`${path}: ${e.message} (needed to evaluate Y_b)`);
        throw e;
      }
    });
    const out = new Float64Array(ev.n * ev.B);
    const results = states.map((s) => {
      const zero = new Array<number>(ev.n).fill(0);
      ev.evaluate({ q: s.q, qd: s.qd ?? zero, qdd: s.qdd ?? zero }, out);
      return {
        Y: Array.from({ length: ev.n }, (_, i) =>
          Array.from(out.subarray(i * ev.B, (i + 1) * ev.B)),
        ),
      };
    });
    io.out(JSON.stringify({ base: baseList(report), results }, null, 1) + '\n');
    return;
  }
  const loaded = options.get('payload');
  if (loaded !== undefined) {
    if (data === undefined)
      throw new CliError('--payload LOADED.csv needs --data LOG.csv, the log without the load');
    const read = (file: string) => readLogFile(file, coordinates, options).samples;
    const [without, withLoad] = [read(data), read(loaded)];
    let p: Payload;
    try {
      p = withRobotFile(path, () => identifyPayload(b, without, withLoad));
    } catch (e) {
      if (e instanceof FitError) throw new CliError(`${loaded}: ${e.message}`);
      throw e;
    }
    const g = (x: number) => Number(x.toPrecision(6)).toString();
    io.out(
      format === 'json'
        ? JSON.stringify({ payload: p }, null, 1) + '\n'
        : [
            `# payload held by link ${robot.links.length}, from ${data} (${p.samples[0]} samples, without it) and ${loaded} (${p.samples[1]} samples, with it); in link ${robot.links.length}'s frame`,
            `mass            ${g(p.mass)}`,
            `centre of mass  ${p.com.map(g).join(', ')}`,
            `inertia about the centre of mass:`,
            ...p.inertia.map((r) => `  ${r.map((x) => g(x).padStart(14)).join(' ')}`),
          ].join('\n') + '\n',
    );
    return;
  }
  const writeUrdf = options.get('write-urdf');
  if (writeUrdf !== undefined && (data === undefined || !options.has('consistent')))
    throw new CliError(
      '--write-urdf writes the identified bodies: it needs --data LOG.csv and --consistent (least squares alone may give links no body can have)',
    );
  if (data !== undefined) {
    let fit: FitResult;
    let log: LogSummary;
    let consistent: ConsistentFit | undefined;
    try {
      const read = readLogFile(data, coordinates, options);
      log = read.summary;
      fit = withRobotFile(path, () => fitBaseParameters(b, read.samples));
      if (options.has('consistent')) consistent = consistentFit(b, fit);
      if (writeUrdf !== undefined && consistent) {
        const identified = identifiedRobot(
          b.idm,
          withRobotFile(path, () => numericRobot(robot)),
          consistent.consistent.standard,
        );
        const written = identifiedUrdf(robot, identified);
        if (written.note) io.err(`dynagen: note: --write-urdf: ${written.note}\n`);
        try {
          writeFileSync(writeUrdf, written.urdf);
        } catch (e) {
          throw new CliError(
            `--write-urdf ${writeUrdf}: cannot write (${(e as NodeJS.ErrnoException).code ?? (e as Error).message})`,
          );
        }
      }
    } catch (e) {
      if (e instanceof ConsistencyError) throw new CliError(`${path}: ${e.message}`);
      if (e instanceof LogError || e instanceof FitError)
        throw new CliError(`${data}: ${e.message}`);
      throw e;
    }
    // the robot file's own values of β, as the report has them (all, or none without numbers)
    const own = report.base.every((x) => x.value !== null)
      ? report.base.map((x) => x.value!)
      : undefined;
    if (format === 'json') {
      io.out(
        JSON.stringify(
          {
            samples: fit.samples,
            log,
            condition: fit.condition,
            notes: fit.notes,
            rms: fit.rms,
            base: report.base.map((x, k) => ({
              name: x.name,
              expression: x.expression.text,
              value: fit.params[k]!.value,
              sd: fit.params[k]!.sd,
              relativeSd: fit.params[k]!.relativeSd,
              robotValue: own ? own[k]! : null,
              ...(consistent ? { consistent: consistent.consistent.base[k]! } : {}),
            })),
            ...(consistent
              ? {
                  consistent: {
                    iterations: consistent.iterations,
                    leastSquares: physicalJson(report, consistent.leastSquares),
                    consistent: physicalJson(report, consistent.consistent),
                  },
                }
              : {}),
          },
          null,
          1,
        ) + '\n',
      );
      return;
    }
    io.out(fitText(report, fit, own, log) + (consistent ? consistentText(consistent) : ''));
    return;
  }
  if (format === 'json') io.out(JSON.stringify(report, null, 1) + '\n');
  else if (format === 'latex') io.out(identificationLatex(report));
  else io.out(identificationText(report));
}

function baseList(r: IdentificationReport) {
  return r.base.map((x) => ({ name: x.name, expression: x.expression.text, value: x.value }));
}

function physicalJson(r: IdentificationReport, f: StandardFit) {
  return {
    rms: f.rms,
    standard: r.standard.map((p, k) => ({ name: p.name, value: f.standard[k]! })),
    links: f.links,
  };
}

/** Both fits of π, link by link: mass, COM, principal moments, and whether J > 0. */
function consistentText(c: ConsistentFit): string {
  const g = (x: number) => Number(x.toPrecision(5)).toString();
  const line = (j: number, what: string, l: LinkPhysics) =>
    `${String(j + 1).padEnd(5)} ${what.padEnd(14)} ${g(l.mass).padStart(11)}  ${l.com.map(g).join(', ').padEnd(36)} ${l.principal.map(g).join(', ').padEnd(36)} ${l.consistent ? 'yes' : 'NO'}`;
  return (
    [
      '',
      `# physically consistent fit: every link's pseudo-inertia J positive definite (log-Cholesky parameters, Levenberg-Marquardt, ${c.iterations} iterations), with a small pull toward the robot file's values`,
      `# residual RMS per joint: least squares ${c.leastSquares.rms.map(g).join(', ')}; consistent ${c.consistent.rms.map(g).join(', ')}`,
      `${'link'.padEnd(5)} ${'fit'.padEnd(14)} ${'mass'.padStart(11)}  ${'centre of mass'.padEnd(36)} ${'principal moments'.padEnd(36)} J > 0`,
      ...c.leastSquares.links.flatMap((l, j) => [
        line(j, 'least squares', l),
        line(j, 'consistent', c.consistent.links[j]!),
      ]),
    ].join('\n') + '\n'
  );
}

/** --cutoff HZ and --decimate N (logs of q and τ only). */
function logOptions(options: ReadonlyMap<string, string>) {
  const cutoff = options.get('cutoff');
  const decimate = options.get('decimate');
  const c = Number(cutoff);
  const d = Number(decimate);
  if (cutoff !== undefined && !(c > 0 && Number.isFinite(c)))
    throw new CliError(`--cutoff must be a frequency in Hz above 0, not "${cutoff}"`);
  if (decimate !== undefined && !(Number.isInteger(d) && d >= 1 && d <= 1e6))
    throw new CliError(`--decimate must be a whole number from 1 to 1,000,000, not "${decimate}"`);
  return {
    ...(cutoff !== undefined ? { cutoff: c } : {}),
    ...(decimate !== undefined ? { decimate: d } : {}),
  };
}

function fitText(
  r: IdentificationReport,
  fit: FitResult,
  own: readonly number[] | undefined,
  log: LogSummary,
): string {
  const g = (x: number) => Number(x.toPrecision(6)).toString();
  const w = Math.max(...r.base.map((b) => b.name.length), 4);
  const p = log.processed;
  const lines = [
    ...(p
      ? [
          `# log: ${log.rows} rows of t, q, tau at ${g(p.rate)} Hz; q and tau low-passed alike (zero-phase 4th-order Butterworth, cut-off ${g(p.cutoff)} Hz), qd and qdd by central differences, ${p.decimate === 1 ? 'every sample' : `1 sample in ${p.decimate}`} kept: ${log.kept} samples`,
        ]
      : []),
    `# ${r.name || 'robot'}: ${r.base.length} base parameters fitted to ${fit.samples} samples (weighted least squares)`,
    `# condition number of the weighted regressor: ${g(fit.condition)}`,
    `# residual RMS per joint: ${fit.rms.map(g).join(', ')}`,
    ...fit.notes.map((x) => `# note: ${x}`),
    '',
    `${'name'.padEnd(w)}  ${'value'.padStart(14)}  ${'sd'.padStart(12)}  ${'sd %'.padStart(9)}${own ? `  ${'robot file'.padStart(14)}` : ''}`,
    ...fit.params.map(
      (p, k) =>
        `${p.name.padEnd(w)}  ${g(p.value).padStart(14)}  ${g(p.sd).padStart(12)}  ${(Number.isFinite(p.relativeSd) ? p.relativeSd.toFixed(2) : 'inf').padStart(9)}${own ? `  ${g(own[k]!).padStart(14)}` : ''}`,
    ),
  ];
  return lines.join('\n') + '\n';
}

export function runExcite(argv: readonly string[], io: Io): void {
  const { positional, options } = parseArgs(argv, {
    samples: 'value',
    dt: 'value',
    noise: 'value',
    seed: 'value',
    optimize: 'flag',
    period: 'value',
    harmonics: 'value',
    'qd-max': 'value',
    'qdd-max': 'value',
    evaluations: 'value',
    coefficients: 'value',
    friction: 'flag',
  });
  if (positional.length !== 1) throw new CliError('excite takes one robot file');
  const path = positional[0]!;
  const robot = readRobot(path, 'excite');
  withRobotFile(path, () => refuseFloating(robot, 'identification'));
  // coupled joints (issue 33): the states and logs in the independent coordinates y
  const coupling = couplingOf(robot);
  const coordinates = coupling?.m ?? robot.links.length;
  const number = (name: string, fallback: number, ok: (x: number) => boolean, what: string) => {
    const t = options.get(name);
    if (t === undefined) return fallback;
    const x = Number(t);
    if (!ok(x)) throw new CliError(`--${name} must be ${what}, not "${t}"`);
    return x;
  };
  const samples = number(
    'samples',
    2000,
    (x) => Number.isInteger(x) && x >= 1 && x <= 1e6,
    'a whole number from 1 to 1,000,000',
  );
  const dt = number(
    'dt',
    0.01,
    (x) => x > 0 && x <= 10,
    'a positive sampling period in seconds (at most 10)',
  );
  const noise = number(
    'noise',
    0,
    (x) => x >= 0 && Number.isFinite(x),
    'a standard deviation ≥ 0 (N·m or N)',
  );
  const seed = number('seed', 1, (x) => Number.isInteger(x) && x >= 0, 'a whole number ≥ 0');
  const nr = withRobotFile(path, () => numericRobot(robot));
  const n = coordinates;
  const designOnly = [
    'period',
    'harmonics',
    'qd-max',
    'qdd-max',
    'evaluations',
    'coefficients',
    'friction',
  ];
  if (!options.has('optimize')) {
    const stray = designOnly.find((k) => options.has(k));
    if (stray) throw new CliError(`--${stray} designs a trajectory: add --optimize`);
    io.out(
      formatLog(
        n,
        excitationLog(nr, { samples, dt, noise, seed, ...(coupling ? { coupling } : {}) }),
      ),
    );
    return;
  }
  const limit = (name: string, fallback: number, unit: string) => {
    const t = options.get(name);
    if (t === undefined) return fallback;
    const xs = t.split(',').map((x) => Number(x.trim()));
    if (!xs.every((x) => x > 0 && Number.isFinite(x)) || (xs.length !== 1 && xs.length !== n))
      throw new CliError(
        `--${name} must be one limit above 0 (${unit}) or ${n} of them, comma-separated, not "${t}"`,
      );
    return xs.length === 1 ? xs[0]! : xs;
  };
  const started = performance.now();
  const design = withRobotFile(path, () => {
    const b = baseParameters(
      // friction's parameters when asked for or when the file has friction (as identify)
      identificationModel(robot, { friction: options.has('friction') }),
    );
    return designExcitation(robot, b, {
      period: number('period', 10, (x) => x > 0 && x <= 1000, 'a period in seconds (0 to 1000)'),
      harmonics: number(
        'harmonics',
        5,
        (x) => Number.isInteger(x) && x >= 1 && x <= 20,
        'a whole number from 1 to 20',
      ),
      qdMax: limit('qd-max', 1, 'rad/s or m/s'),
      qddMax: limit('qdd-max', 2, 'rad/s² or m/s²'),
      evaluations: number(
        'evaluations',
        1000,
        (x) => Number.isInteger(x) && x >= 1 && x <= 1e6,
        'a whole number from 1 to 1,000,000',
      ),
      seed,
      dt,
    });
  });
  const g = (x: number) => Number(x.toPrecision(4)).toString();
  io.err(
    `dynagen: note: trajectory designed in ${((performance.now() - started) / 1000).toFixed(1)} s (${design.evaluations} candidates): condition number of the base regressor over one period ${g(design.fixed.condition)} (the fixed series of seed ${seed}) -> ${g(design.condition)}; log det(W'W/N) ${design.fixed.logDet.toFixed(1)} -> ${design.logDet.toFixed(1)}\n`,
  );
  const file = options.get('coefficients');
  if (file !== undefined) {
    try {
      writeFileSync(
        file,
        JSON.stringify(
          {
            ...trajectoryJson(design.trajectory),
            limits: design.limits,
            condition: design.condition,
            logDet: design.logDet,
          },
          null,
          1,
        ) + '\n',
      );
    } catch (e) {
      throw new CliError(
        `--coefficients ${file}: cannot write (${(e as NodeJS.ErrnoException).code ?? (e as Error).message})`,
      );
    }
  }
  io.out(
    formatLog(
      n,
      excitationLog(nr, {
        samples,
        dt,
        noise,
        seed,
        trajectory: design.trajectory,
        ...(coupling ? { coupling } : {}),
      }),
    ),
  );
}
