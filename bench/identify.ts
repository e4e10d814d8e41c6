/**
 * Identification figures for npm run bench: the base parameters and the closed-form base
 * regressor Y_b (derivation over the standard parameters, Y read off τ, grouping, exact
 * checks of the remaining dependencies) for the fully symbolic PUMA 560 and 7-joint arm,
 * then printing them (text and LaTeX of β and Y_b); and a fit of 10,000 samples of the
 * 7-joint arm (numeric Newton-Euler regressor and weighted least squares). Each in a
 * fresh process (the caller runs this file per case), medians of 3.
 */
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { baseParameters } from '../src/identification/base-params';
import { excitationLog } from '../src/identification/excitation';
import { designExcitation } from '../src/identification/excitation-design';
import { consistentFit } from '../src/identification/consistent-fit';
import { fitBaseParameters } from '../src/identification/fit';
import { identificationReport } from '../src/identification/report';
import { identificationModel } from '../src/identification/standard-params';
import { numericRobot } from '../src/numeric/numeric-robot';
import { parseRobotOrThrow } from '../src/robot/parse';

const load = (examples: string, f: string) =>
  parseRobotOrThrow(JSON.parse(readFileSync(join(examples, f), 'utf8')));

export function identifyCase(
  examples: string,
  file: string,
): { base: number; baseMs: number; printMs: number } {
  const model = load(examples, file);
  const t0 = performance.now();
  const b = baseParameters(identificationModel(model));
  const t1 = performance.now();
  identificationReport(b);
  const t2 = performance.now();
  return { base: b.base.length, baseMs: t1 - t0, printMs: t2 - t1 };
}

export function fitCase(examples: string): {
  samples: number;
  ms: number;
  base: number;
  consistentMs: number;
} {
  const model = load(examples, 'panda7-symbolic.json');
  const b = baseParameters(identificationModel(model, { friction: true }));
  const log = excitationLog(numericRobot(model), {
    samples: 10_000,
    dt: 0.01,
    noise: 0.01,
    seed: 1,
  });
  const times: number[] = [];
  for (let k = 0; k < 3; k++) {
    const t0 = performance.now();
    fitBaseParameters(b, log);
    times.push(performance.now() - t0);
  }
  times.sort((a, c) => a - c);
  // the consistent fit on top of the fit (its cost does not grow with the log)
  const t0 = performance.now();
  consistentFit(b, fitBaseParameters(b, log));
  const consistentMs = performance.now() - t0;
  return { samples: log.length, ms: times[1]!, base: b.base.length, consistentMs };
}

/** The designed experiment (excite --optimize) for the PUMA 560 and the Panda: time, condition. */
export function designCase(examples: string): {
  label: string;
  ms: number;
  fixed: number;
  designed: number;
  logDet: [number, number];
}[] {
  return [
    ['PUMA 560 (numeric)', 'puma560.json'],
    ['Franka Panda (URDF)', 'panda.json'],
  ].map(([label, file]) => {
    const model = load(examples, file!);
    const t0 = performance.now();
    const d = designExcitation(model, baseParameters(identificationModel(model)), { dt: 0.01 });
    return {
      label: label!,
      ms: performance.now() - t0,
      fixed: d.fixed.condition,
      designed: d.condition,
      logDet: [d.fixed.logDet, d.logDet],
    };
  });
}
