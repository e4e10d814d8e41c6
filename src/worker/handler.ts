/**
 * What the worker does with one request, as a plain function of the request (shared by the
 * worker shell and the in-page fallback): parse, derive, print, compile; progress and
 * errors as messages.
 */
import { couplingOf } from '../model/coupling';
import { version } from '../../package.json';
import { generateCode } from '../codegen/generate';
import { withBaseParameters } from '../identification/base-code';
import { DEFAULT_MAX_TERMS, DEFAULT_SIZE_ADVICE, TermBudgetExceeded } from '../cas/term-budget';
import { COORDINATES, derivationSize, derive, type Derivation } from '../dynamics/derive';
import { CheckError, checkAnswer } from '../dynamics/check-answer';
import { buildStepsReport } from '../dynamics/steps-report';
import { autoSignificance } from '../dynamics/significance';
import { DerivationCancelled, type RunControl } from '../dynamics/progress';
import { buildReport } from '../dynamics/report';
import { deriveFloating, floatingSize } from '../dynamics/floating-derive';
import { buildFloatingReport } from '../dynamics/floating-report';
import { simulationSpec } from '../codegen/simulation-spec';
import { hasGenericAngles } from '../robot/generic-geometry';
import type { DynamicsSpec } from '../numeric/compiled-dynamics';
import { recursionSpec } from '../codegen/simulation-spec';
import { baseParameters, type BaseParameters } from '../identification/base-params';
import { consistentFit, physics } from '../identification/consistent-fit';
import { identifiedRobot } from '../identification/identified-robot';
import { identifiedUrdf } from '../urdf/urdf-writeback';
import { excitationLog } from '../identification/excitation';
import { designExcitation } from '../identification/excitation-design';
import { trajectoryJson } from '../identification/fourier-trajectory';
import { identificationModel, standardValues } from '../identification/standard-params';
import { fitBaseParameters, type FitResult } from '../identification/fit';
import { formatLog } from '../identification/log-csv';
import { LineSplitter } from '../identification/line-splitter';
import { LogError, LogReader, readLog } from '../identification/log-stream';
import { identify } from '../identification/report';
import { identifyPayload } from '../identification/payload';
import { numericRobot } from '../numeric/numeric-robot';
import { parseRobotOrThrow } from '../robot/parse';
import { refuseConstraints } from '../robot/loop-support';
import { closedChainSimulationSpec } from '../codegen/closed-chain-spec';
import { RobotConfigError, type RobotModel } from '../robot/types';
import {
  PROTOCOL_VERSION,
  type ErrorData,
  type WorkerRequest,
  type WorkerResponse,
} from './protocol';

export function errorData(e: unknown): ErrorData {
  if (e instanceof DerivationCancelled)
    return { name: e.name, code: 'cancelled', message: e.message };
  if (e instanceof TermBudgetExceeded)
    return {
      name: e.name,
      code: 'too-large',
      message: e.message,
      advice: e.advice ?? DEFAULT_SIZE_ADVICE,
    };
  if (e instanceof RobotConfigError) {
    const first = e.errors[0];
    const missing = first?.path.startsWith('values.') && /no number/.test(first.message);
    return {
      name: e.name,
      code: missing ? 'missing-values' : 'invalid-robot',
      message: first ? (first.path ? `${first.path}: ${first.message}` : first.message) : e.message,
      ...(first?.path ? { path: first.path } : {}),
      errors: e.errors.map((x) => ({ path: x.path, message: x.message })),
    };
  }
  if (e instanceof CheckError) return { name: e.name, code: 'bad-answer', message: e.message };
  const err = e instanceof Error ? e : new Error(String(e));
  return { name: err.name, code: 'internal', message: err.message };
}

/**
 * The robot of a request; one with closed loops or contacts is refused with a message naming
 * them (the Steps and Identify panels are written for open chains without contacts; a
 * derivation goes to closedChainResult or derives the free robot, and codegen writes both).
 */
function parseOpenRobot(raw: unknown): RobotModel {
  const robot = parseRobotOrThrow(raw);
  refuseConstraints(robot, 'the page');
  return robot;
}

export function handleRequest(
  req: WorkerRequest,
  post: (r: WorkerResponse) => void,
  isCancelled: () => boolean = () => false,
): void {
  const v = PROTOCOL_VERSION;
  if (req.type === 'codegen') {
    try {
      // (codegen writes a closed chain's and a robot's contacts' functions itself)
      const robot = parseRobotOrThrow(req.robot);
      const t0 = performance.now();
      const code = generateCode(
        robot,
        withBaseParameters(robot, {
          lang: req.lang,
          name: req.name,
          functions: req.functions,
          ...(req.frames && req.frames.length > 0 ? { frames: req.frames } : {}),
          params: req.params === 'grouped' || req.params === 'base' ? req.params : 'standard',
          split: true,
          version,
        }),
      );
      post({
        v,
        id: req.id,
        type: 'code',
        files: code.files,
        counts: code.counts,
        ...(code.lines ? { lines: code.lines } : {}),
        ms: performance.now() - t0,
      });
    } catch (e) {
      post({ v, id: req.id, type: 'error', error: errorData(e) });
    }
    return;
  }
  if (req.type === 'steps' || req.type === 'check') {
    try {
      post(req.type === 'steps' ? stepsResponse(req) : checkResponse(req));
    } catch (e) {
      post({ v, id: req.id, type: 'error', error: errorData(e) });
    }
    return;
  }
  if (req.type === 'identify' && req.log !== undefined) {
    // a dropped file, read as a stream: memory for what is kept, not the file
    const n = parseOpenRobot(req.robot).links.length;
    const { log, payloadLog } = req;
    (async () => {
      const read = await readLogBlob(log, n);
      const loaded = payloadLog
        ? await readLogBlob(payloadLog, n).catch((e: unknown) => {
            throw e instanceof LogError
              ? new LogError(`the log with the payload: ${e.message}`)
              : e;
          })
        : undefined;
      return identifyResponse(req, read, loaded);
    })().then(post, (e: unknown) => post({ v, id: req.id, type: 'error', error: errorData(e) }));
    return;
  }
  if (req.type === 'identify' || req.type === 'excite') {
    try {
      post(
        req.type === 'identify'
          ? identifyResponse(
              req,
              req.csv === undefined
                ? undefined
                : readLog(req.csv, parseOpenRobot(req.robot).links.length),
            )
          : exciteResponse(req),
      );
    } catch (e) {
      post({ v, id: req.id, type: 'error', error: errorData(e) });
    }
    return;
  }
  if (req.type !== 'derive') return;
  // generic geometry: the simulation runs on the recursion, which is ready long before
  // the closed form (if that fits its budget at all)
  let early: DynamicsSpec | undefined;
  let robot: RobotModel | undefined;
  try {
    const parsed = parseRobotOrThrow(req.robot);
    // a closed chain (issue 33): no closed form yet, said, and its simulation on the loops'
    // generated kernels (codegen/closed-chain-spec.ts)
    if (parsed.loops?.length) {
      post(closedChainResult(req, parsed));
      return;
    }
    // contacts (issue 33) leave the free robot's equations as they are: the page derives them,
    // and its simulation holds the contacts (ui/sim-panel.ts wraps the spec)
    robot = parsed;
    let last = -1;
    const control: RunControl = {
      isCancelled,
      onProgress: (e) => {
        // at most ~100 progress messages, one per new percent
        const f = Math.floor(e.fraction * 100);
        if (f === last) return;
        last = f;
        post({ v, id: req.id, type: 'progress', stage: e.stage, fraction: e.fraction });
      },
    };
    if (robot.base === 'floating') {
      post(floatingResult(req, robot, control));
      return;
    }
    if (hasGenericAngles(robot)) {
      try {
        early = recursionSpec(robot);
        post({ v, id: req.id, type: 'dynamics', spec: early });
      } catch {
        early = undefined; // a symbol without a number: said with the result
      }
    }
    const t0 = performance.now();
    const coordinates = COORDINATES.includes(req.coordinates!) ? req.coordinates : 'auto';
    const d = derive(robot, { method: req.method, coordinates, ...control });
    const t1 = performance.now();
    const significance = significanceOf(req, d, derivationSize(d));
    const report = buildReport(d, control, significance === undefined ? {} : { significance });
    const t2 = performance.now();
    let dynamics: Extract<WorkerResponse, { type: 'result' }>['dynamics'];
    try {
      dynamics = { ok: true, spec: early ?? simulationSpec(robot) };
    } catch (e) {
      dynamics = { ok: false, error: errorData(e) };
    }
    post({
      v,
      id: req.id,
      type: 'result',
      report,
      timings: { deriveMs: t1 - t0, printMs: t2 - t1 },
      dynamics,
    });
  } catch (e) {
    let dynamics: { ok: true; spec: DynamicsSpec } | undefined;
    // over budget, or a floating base with mimic joints (no closed form yet): the recursion
    // still simulates it
    const noClosedForm = robot?.base === 'floating' && couplingOf(robot) !== undefined;
    if ((e instanceof TermBudgetExceeded || noClosedForm) && robot) {
      try {
        dynamics = { ok: true, spec: early ?? recursionSpec(robot) };
      } catch {
        dynamics = undefined; // a symbol without a number: nothing to simulate
      }
    }
    post({ v, id: req.id, type: 'error', error: errorData(e), ...(dynamics ? { dynamics } : {}) });
  }
}

/**
 * A robot with loops: the page's equations panel says that its closed form is not written yet
 * (the error), and the simulation runs on the closed chain's kernels; a loop that does not
 * close, or a robot the chain refuses, is the error alone.
 */
function closedChainResult(
  req: Extract<WorkerRequest, { type: 'derive' }>,
  robot: RobotModel,
): WorkerResponse {
  let dynamics: { ok: true; spec: DynamicsSpec } | undefined;
  let error: unknown;
  try {
    if (robot.contacts?.length)
      throw new RobotConfigError([
        { path: 'contacts', message: 'contacts together with closed loops are not written yet' },
      ]);
    dynamics = { ok: true, spec: closedChainSimulationSpec(robot) };
    refuseConstraints(robot, 'the closed form (the equations panel)');
  } catch (e) {
    error = e;
  }
  return {
    v: PROTOCOL_VERSION,
    id: req.id,
    type: 'error',
    error: errorData(error),
    ...(dynamics ? { dynamics } : {}),
  };
}

/**
 * The significance the page asked for, as the report takes it: `off` none, `auto` the
 * derivation's own (significance.ts: a large numeric closed form is printed filtered), a
 * number in (0, 1) itself (none in absolute angles: the filter works in q).
 */
function significanceOf(
  req: Extract<WorkerRequest, { type: 'derive' }>,
  d: Derivation,
  terms: number,
): number | undefined {
  const asked = req.significance ?? 'auto';
  if (asked === 'off') return undefined;
  if (asked === 'auto') return autoSignificance(d, terms);
  return typeof asked === 'number' && asked > 0 && asked < 1 && !d.absolute ? asked : undefined;
}

/**
 * The page's term budget for a floating robot's closed form: a humanoid's is past any budget
 * (the G1's stops within the first 17 of its 29 links' composite inertias), and the page says so, with
 * its recursion and simulation, within 3 s (issue 32) rather than after the default budget's
 * 4-5 s of work; a quadruped's (16,000 terms) is far inside it. `dynagen derive` keeps
 * DEFAULT_MAX_TERMS (and --max-terms).
 */
export const FLOATING_PAGE_MAX_TERMS = 150_000;

/**
 * A floating robot's closed form (floating-derive.ts), printed filtered when it is large as a
 * fixed robot's is (significance `auto`), and its simulation on the recursion (the closed
 * form in base axes does not integrate the base's pose; the recursion does, on its group).
 */
function floatingResult(
  req: Extract<WorkerRequest, { type: 'derive' }>,
  robot: RobotModel,
  control: RunControl,
): WorkerResponse {
  const t0 = performance.now();
  const f = deriveFloating(robot, { ...control, maxTerms: FLOATING_PAGE_MAX_TERMS });
  const t1 = performance.now();
  const significance = significanceOf(req, f.joints, floatingSize(f));
  const report = buildFloatingReport(
    f,
    control,
    significance === undefined ? {} : { significance },
  );
  const t2 = performance.now();
  let dynamics: Extract<WorkerResponse, { type: 'result' }>['dynamics'];
  try {
    dynamics = { ok: true, spec: recursionSpec(robot) };
  } catch (e) {
    dynamics = { ok: false, error: errorData(e) };
  }
  return {
    v: PROTOCOL_VERSION,
    id: req.id,
    type: 'result',
    report,
    timings: { deriveMs: t1 - t0, printMs: t2 - t1 },
    dynamics,
  };
}

/** Checks the shape of an incoming message before it is trusted. */
export function isRequest(x: unknown): x is WorkerRequest {
  if (typeof x !== 'object' || x === null) return false;
  const r = x as Record<string, unknown>;
  return (
    r.v === PROTOCOL_VERSION &&
    typeof r.id === 'number' &&
    (r.type === 'derive' ||
      r.type === 'codegen' ||
      r.type === 'identify' ||
      r.type === 'excite' ||
      r.type === 'steps' ||
      r.type === 'check' ||
      r.type === 'cancel')
  );
}

/** At most this many points per joint in the fit's plot. */
const PLOT_POINTS = 1500;

/** A log file's lines through a LogReader, as they come. */
async function readLogBlob(blob: Blob, n: number): Promise<ReturnType<LogReader['finish']>> {
  const reader = new LogReader(n);
  const chunks = blob.stream().pipeThrough(new TextDecoderStream()).getReader();
  const lines = new LineSplitter((text, lineNo) => reader.line(text, lineNo));
  for (;;) {
    const { done, value } = await chunks.read();
    if (done) break;
    lines.push(value);
  }
  lines.end();
  return reader.finish();
}

/** Both fits of the standard parameters link by link, the file's, and the identified URDF. */
function physicalFit(robot: RobotModel, b: BaseParameters, f: FitResult) {
  const c = consistentFit(b, f);
  const own = standardValues(b.idm);
  const per = b.idm.params.length / robot.links.length;
  const nr = numericRobot(robot);
  return {
    leastSquares: c.leastSquares.links,
    consistent: c.consistent.links,
    ...(own ? { file: robot.links.map((_, j) => physics(own.slice(j * per, j * per + 10))) } : {}),
    rms: c.consistent.rms,
    urdf: identifiedUrdf(robot, identifiedRobot(b.idm, nr, c.consistent.standard)).urdf,
  };
}

function identifyResponse(
  req: Extract<WorkerRequest, { type: 'identify' }>,
  read: ReturnType<LogReader['finish']> | undefined,
  loaded?: ReturnType<LogReader['finish']>,
): WorkerResponse {
  const t0 = performance.now();
  const robot = parseOpenRobot(req.robot);
  const { b, report } = identify(robot, { friction: req.friction });
  let fit: Extract<WorkerResponse, { type: 'identified' }>['fit'];
  if (read !== undefined) {
    const samples = read.samples;
    const f = fitBaseParameters(b, samples);
    const step = Math.max(1, Math.ceil(samples.length / PLOT_POINTS));
    const thin = <T>(xs: readonly T[]) => xs.filter((_, k) => k % step === 0);
    fit = {
      samples: f.samples,
      condition: f.condition,
      notes: f.notes,
      rms: f.rms,
      params: f.params,
      measured: thin(samples).map((s) => s.tau),
      predicted: thin(f.predicted),
      ...(read.time ? { time: thin(read.time) } : {}),
      joints: robot.links.map((l) => l.type),
      log: read.summary,
      ...(req.consistent ? { physical: physicalFit(robot, b, f) } : {}),
      ...(loaded ? { payload: identifyPayload(b, samples, loaded.samples) } : {}),
    };
  }
  return {
    v: PROTOCOL_VERSION,
    id: req.id,
    type: 'identified',
    report,
    ...(fit ? { fit } : {}),
    ms: performance.now() - t0,
  };
}

/**
 * The last derivation the steps or the checker used, by the robot's JSON and the arithmetic:
 * a student checks answer after answer on one robot.
 */
let lastDerivation: { key: string; d: Derivation } | undefined;

function derivationFor(robot: unknown, exact: boolean): Derivation {
  const key = `${exact}:${JSON.stringify(robot)}`;
  if (lastDerivation?.key !== key)
    lastDerivation = {
      key,
      d: derive(parseOpenRobot(robot), { exact, coordinates: 'joint' }),
    };
  return lastDerivation.d;
}

function stepsResponse(req: Extract<WorkerRequest, { type: 'steps' }>): WorkerResponse {
  const t0 = performance.now();
  const d = derivationFor(req.robot, false);
  if (req.link !== undefined && !(Number.isInteger(req.link) && req.link >= 0 && req.link < d.n))
    throw new RangeError(`link ${req.link + 1} is not a link of this ${d.n}-joint robot`);
  const report = buildStepsReport(d, {
    maxTerms: DEFAULT_MAX_TERMS,
    ...(req.link !== undefined ? { link: req.link } : {}),
  });
  return { v: PROTOCOL_VERSION, id: req.id, type: 'steps', report, ms: performance.now() - t0 };
}

function checkResponse(req: Extract<WorkerRequest, { type: 'check' }>): WorkerResponse {
  const t0 = performance.now();
  const result = checkAnswer(derivationFor(req.robot, true), req.entry, req.answer);
  return { v: PROTOCOL_VERSION, id: req.id, type: 'checked', result, ms: performance.now() - t0 };
}

function exciteResponse(req: Extract<WorkerRequest, { type: 'excite' }>): WorkerResponse {
  const robot = parseOpenRobot(req.robot);
  const dt = 0.01;
  const t0 = performance.now();
  const design = req.optimize
    ? designExcitation(robot, baseParameters(identificationModel(robot)), { dt })
    : undefined;
  const rows = excitationLog(numericRobot(robot), {
    samples: Math.min(Math.max(1, Math.floor(req.samples)), 100_000),
    dt,
    noise: Math.max(0, req.noise),
    seed: 1,
    ...(design ? { trajectory: design.trajectory } : {}),
  });
  return {
    v: PROTOCOL_VERSION,
    id: req.id,
    type: 'log',
    csv: formatLog(robot.links.length, rows),
    ...(design
      ? {
          design: {
            coefficients:
              JSON.stringify(
                { ...trajectoryJson(design.trajectory), limits: design.limits },
                null,
                1,
              ) + '\n',
            condition: design.condition,
            logDet: design.logDet,
            fixed: design.fixed,
            joints: robot.links.map((l) => l.type),
            ms: performance.now() - t0,
          },
        }
      : {}),
  };
}
