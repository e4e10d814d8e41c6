/**
 * The real-robot figures of npm run bench (issue 20): the xArm7-like and SO-101-like URDF
 * fixtures (tests/fixtures/urdf), imported raw (--no-snap) and snapped: derivation time,
 * terms and the printed text's size (derive --format text); their identification (base
 * parameters by the numeric route, and a fit); the friction simulation's step rate.
 */
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { derive, derivationSize } from '../src/dynamics/derive';
import { formatReport } from '../src/dynamics/format-report';
import { buildReport } from '../src/dynamics/report';
import { baseParameters } from '../src/identification/base-params';
import { excitationLog } from '../src/identification/excitation';
import { fitBaseParameters } from '../src/identification/fit';
import { identificationReport } from '../src/identification/report';
import { identificationModel } from '../src/identification/standard-params';
import { instantiate } from '../src/numeric/compiled-dynamics';
import { simulationSpec } from '../src/codegen/simulation-spec';
import { frictionOptions, numericRobot } from '../src/numeric/numeric-robot';
import { Simulator } from '../src/numeric/simulate';
import { parseRobotOrThrow } from '../src/robot/parse';
import { importUrdf } from '../src/urdf/urdf-import';

const kB = (chars: number) =>
  `${(chars / 1000).toLocaleString('en', { maximumFractionDigits: 0 })} kB`;

export function realRobotLines(urdfDir: string): string[] {
  const lines = ['real robots (URDF fixtures; in process, after a warm-up derivation of each)'];
  const robots: Record<string, ReturnType<typeof parseRobotOrThrow>> = {};
  for (const file of ['xarm7-like.urdf', 'so101-like.urdf'])
    for (const snap of [false, true]) {
      const label = `${file.replace('.urdf', '')}${snap ? ', snapped' : ', raw (--no-snap)'}`;
      const robot = parseRobotOrThrow(
        importUrdf(readFileSync(join(urdfDir, file), 'utf8'), { snap }).doc,
      );
      robots[label] = robot;
      try {
        derive(robot);
        const t0 = performance.now();
        const d = derive(robot);
        const t1 = performance.now();
        const text = formatReport(buildReport(d), 'text');
        const t2 = performance.now();
        const filtered = formatReport(buildReport(d, undefined, { significance: 1e-3 }), 'text');
        const t3 = performance.now();
        lines.push(
          `  ${label.padEnd(34)} derive ${(t1 - t0).toFixed(0)} ms + print ${(t2 - t1).toFixed(0)} ms, ${derivationSize(d).toLocaleString('en')} terms, ${kB(text.length)} of text; --significance 1e-3: ${kB(filtered.length)} (${(t3 - t2).toFixed(0)} ms${snap ? `; target <= 100 kB: ${filtered.length <= 100_000 ? 'meets' : 'MISSES'}` : '; the target is for the import as a user makes it, snapped'})`,
        );
      } catch (e) {
        lines.push(`  ${label.padEnd(34)} ${(e as Error).message.slice(0, 90)}`);
      }
    }
  for (const label of ['xarm7-like, snapped', 'xarm7-like, raw (--no-snap)']) {
    const robot = robots[label]!;
    const t0 = performance.now();
    const idm = identificationModel(robot);
    const b = baseParameters(idm);
    identificationReport(b);
    const t1 = performance.now();
    const log = excitationLog(numericRobot(robot), {
      samples: 2000,
      dt: 0.01,
      noise: 0.01,
      seed: 1,
    });
    const t2 = performance.now();
    let fit: string;
    try {
      fitBaseParameters(b, log);
      fit = `fit of 2,000 samples ${(performance.now() - t2).toFixed(0)} ms`;
    } catch (e) {
      fit = `fit: ${(e as Error).message.slice(0, 60)}`;
    }
    lines.push(
      `  identify ${label.padEnd(27)} ${b.base.length} base parameters and the report in ${(t1 - t0).toFixed(0)} ms (target <= 2000 ms: ${t1 - t0 <= 2000 ? 'meets' : 'MISSES'}); ${fit}`,
    );
  }
  const robot = robots['xarm7-like, snapped']!;
  const model = instantiate(simulationSpec(robot));
  const f = frictionOptions(numericRobot(robot));
  const sim = new Simulator(model, new Array(7).fill(0.3), new Array(7).fill(0), {
    dt: 1e-3,
    torque: 'zero',
    integrator: 'implicit',
    ...f,
  });
  const t0 = performance.now();
  for (let k = 0; k < 5000; k++) sim.step();
  const ms = performance.now() - t0;
  lines.push(
    `  simulate xarm7-like (damping, Coulomb; implicit friction step): ${Math.round(5000 / (ms / 1000)).toLocaleString('en')} steps/s (the page needs 1,000)`,
  );
  return lines;
}
