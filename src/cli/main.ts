/**
 * dynagen command line.
 *
 *   dynagen derive ROBOT.json [--format text|latex|json|compact|compact-latex]
 *       [--method energy|lagrange-euler] [--max-terms N] [--exact] [--coordinates auto|joint|absolute]
 *   dynagen eval ROBOT.json STATES.json [--method symbolic|recursion|newton-euler] [--max-terms N]
 *       [--exact] [--frames F1,F2]
 *   dynagen url ROBOT.json [--base URL]    the shareable fragment #r=1.<base64url>
 *   dynagen derive ROBOT.json --format steps|steps-latex|steps-json [--link N]
 *   dynagen check ROBOT.json ENTRY EXPR    exit 0 equal, 1 not (the difference printed), 2 bad input
 *   dynagen simulate, codegen, import, export: see USAGE
 *
 * Bad input prints one line naming the file and field to standard error and exits 2.
 */
import { compactForm, compactLatexDocument, compactText } from '../codegen/compact';
import { DEFAULT_SIZE_ADVICE, TermBudgetExceeded } from '../cas/term-budget';
import { ABSOLUTE_FROM, COORDINATES, derive, METHODS } from '../dynamics/derive';
import { formatReport, OUTPUT_FORMATS } from '../dynamics/format-report';
import { CheckError, checkAnswer } from '../dynamics/check-answer';
import { formatSteps, isStepsFormat, STEPS_FORMATS } from '../dynamics/steps-format';
import { buildStepsReport } from '../dynamics/steps-report';
import { buildReport } from '../dynamics/report';
import { deriveFloating } from '../dynamics/floating-derive';
import { buildFloatingReport } from '../dynamics/floating-report';
import { evaluateDerivation, evaluateFloating } from '../numeric/evaluate-derivation';
import { centroidalN, frictionTorque, newtonEulerDynamics } from '../numeric/newton-euler';
import { checkConfiguration, normalizedConfiguration } from '../numeric/configuration';
import { frictionOptions, numericRobot, type NumericRobot } from '../numeric/numeric-robot';
import type { RobotModel } from '../robot/types';
import { instantiate, SingularInertiaError } from '../numeric/compiled-dynamics';
import { simulationSpec } from '../codegen/simulation-spec';
import { CLOSED_FORM_MAX_JOINTS, hasGenericAngles } from '../robot/generic-geometry';
import { recursionSpec } from '../codegen/simulation-spec';
import { chooseIntegrator, simulate, SimulationError } from '../numeric/simulate';
import { robotFragment } from '../robot/url-codec';
import { choice, frameList, maxTermsOption, parseArgs } from './args';
import { CliError } from './errors';
import { notePhysicalIssues, readJson, readRobot, withRobotFile } from './io';
import { runCodegen } from './codegen';
import { closedChainCoordinates, closedChainForCli, evalClosedChain } from './closed-chain';
import { refuseConstraints } from '../robot/loop-support';
import { closedChainModel, type ClosedChainModel } from '../numeric/closed-chain-model';
import { instantiateClosedChainKernel } from '../numeric/closed-chain-kernel';
import { closedChainSpec } from '../codegen/closed-chain-spec';
import { loopError, type ClosedChain } from '../numeric/closed-chain';
import { contactInverse, contactsOf } from '../numeric/contact-dynamics';
import { contactModel } from '../numeric/contact-model';
import { runExport } from './export';
import { runExcite, runIdentify } from './identify';
import { runImport } from './import';
import { parseStates, type EvalState } from './states';
import { couplingOf } from '../model/coupling';
import { coupledForces } from '../algorithms/coupled-dynamics';
import { numberField } from '../spatial/field';
import { refuseCoupled } from '../robot/coupling-support';
import { coupledCoordinatesText } from '../model/coupled-coordinates';
import {
  coupledDynamicsAtState,
  coupledFrictionOptions,
  coupledFrictionTorque,
  treeState,
} from '../numeric/coupled';

import {
  DEFAULT_WRENCH_REFERENCE,
  externalTorques,
  resolveWrenches,
  WRENCH_REFERENCES,
  type ExternalWrench,
} from '../numeric/wrenches';
import type { JacobianReference } from '../algorithms/frame-kinematics';
import { framesAtState } from '../numeric/frames';
import { findFrame } from '../robot/frame-names';

export const USAGE = `usage:
  dynagen derive ROBOT.json [--format text|latex|json|compact|compact-latex]
      [--method energy|lagrange-euler] [--max-terms N] [--exact]
      [--coordinates auto|joint|absolute] [--significance EPS] [--frames F1,F2]
  dynagen derive ROBOT.json --format steps|steps-latex|steps-json [--link N]
  dynagen check ROBOT.json ENTRY 'EXPRESSION' [--format text|json] [--frame F]
  dynagen eval ROBOT.json STATES.json [--method symbolic|recursion|newton-euler] [--max-terms N]
      [--exact] [--frames F1,F2]
  dynagen url ROBOT.json [--base https://host/path/]
  dynagen simulate ROBOT.json [--q0 0.1,0.2,...] [--qd0 ...] [--t 2] [--dt 1e-3]
      [--torque zero|gravity|pd] [--integrator auto|rk4|symplectic|implicit] [--every N]
      [--target ...] [--kp ...] [--kd ...] [--friction ...] [--max-terms N] [--no-limits]
      [--wrench FRAME:fx,fy,fz,mx,my,mz[:local|world|local_world_aligned]]...
  dynagen codegen ROBOT.json --lang c|python|matlab|js|cpp|casadi [--name NAME]
      [--functions tau,M,G,Cqd,C,fd,dtau,dfd,fk,jacobian,drift,lambda,com,tau_ext,fd_ext,
       dtau_ext,dfd_ext|all] [--frames F1,F2] [--params standard|grouped|base] [--out DIR]
      [--count]
  dynagen identify ROBOT.json [STATES.json] [--data LOG.csv] [--friction]
      [--cutoff HZ] [--decimate N] [--consistent [--write-urdf OUT.urdf]]
      [--payload LOADED.csv] [--format text|latex|json] [--max-terms N]
  dynagen excite ROBOT.json [--samples 2000] [--dt 0.01] [--noise SIGMA] [--seed K]
      [--optimize [--period 10] [--harmonics 5] [--qd-max 1] [--qdd-max 2]
       [--evaluations 1000] [--coefficients FILE.json] [--friction]]
  dynagen import ROBOT.urdf [--tip LINK] [--base LINK] [--gravity gx,gy,gz]
      [--convention modified|urdf] [--floating] [--no-mimic] [--no-snap] [--no-source]
  dynagen export ROBOT.json --format urdf
  dynagen help

ROBOT.json follows docs/robot-format.md (a ROBOT.urdf is imported as dynagen import does);
STATES.json is {"states": [{"q": [...], "qd": [...], "qdd": [...], "wrenches": [...]}]}
(wrenches, optional: [{"frame", "force": [fx,fy,fz], "moment": [mx,my,mz], "reference":
local|world|local_world_aligned (the default)}], acting at the frame's origin: then tau is
M qdd + C qd + G - tauExt, tauExt = sum J_F^T w_F, and eval prints tauExt too);
LOG.csv has a header naming q1..qn, qd1..qn, qdd1..qn, tau1..taun (what excite writes), or
t, q1..qn, tau1..taun only (filtered, differentiated and decimated: --cutoff, --decimate).
Decimals (0.4318) are measured numbers, kept as doubles with the sines and cosines of
constant angles; --exact keeps every number an exact rational instead (slower).
--coordinates absolute prints a chain of parallel axes in its absolute angles
phi_k = q_a + ... + q_k (auto: from a chain of ${ABSOLUTE_FROM} joints); joint keeps q.
--significance 1e-3 prints each entry without its terms below 1e-3 of the entry's largest
magnitude over the joint ranges, with the bound on what was left out (a real arm's
equations to read; eval, simulate and codegen always use the full model).
import reads 1.5708 as pi/2 and CAD noise (1e-17) as 0, and says so; --no-snap keeps the
file's numbers. A URDF with several chains and no --tip is imported whole, as a tree in the
urdf convention (a link's "parent" names the link it hangs from). --floating frees the root
link (a legged robot, a humanoid): then STATES' q is [x y z qx qy qz qw, the joints] and qd,
qdd are [v, w of the base in its axes, the joints] (Pinocchio's free-flyer), eval adds
"centroidal" (mass, com, Ag, dAg_v, hg) and simulate "hg". A URDF's <mimic> joints follow
their joints (a link's "mimic"; a "coupling" matrix couples them generally): STATES, eval,
simulate and codegen are then in the independent joints; --no-mimic makes each its own.`;

export interface Io {
  out(s: string): void;
  err(s: string): void;
}

function runDerive(argv: readonly string[], io: Io): void {
  const { positional, options } = parseArgs(argv, {
    format: 'value',
    method: 'value',
    'max-terms': 'value',
    exact: 'flag',
    coordinates: 'value',
    significance: 'value',
    link: 'value',
    frames: 'value',
  });
  if (positional.length !== 1) throw new CliError('derive takes one robot file');
  const sigText = options.get('significance');
  const significance = sigText === undefined ? undefined : Number(sigText);
  if (significance !== undefined && !(significance > 0 && significance < 1))
    throw new CliError(
      `--significance must be a number between 0 and 1 (a share of each entry, such as 1e-3), not "${sigText}"`,
    );
  // the filter works in the joint angles: auto means q with it
  const coordinates = choice(
    'coordinates',
    options.get('coordinates'),
    COORDINATES,
    significance === undefined ? 'auto' : 'joint',
  );
  if (significance !== undefined && coordinates === 'absolute')
    throw new CliError(
      '--significance works in the joint angles q: leave out --coordinates absolute',
    );
  const maxTerms = maxTermsOption(options.get('max-terms'));
  const format = choice(
    'format',
    options.get('format'),
    [...OUTPUT_FORMATS, 'compact', 'compact-latex', ...STEPS_FORMATS] as const,
    'text',
  );
  const method = choice('method', options.get('method'), METHODS, 'energy');
  const path = positional[0]!;
  const robot = readRobot(path, 'derive (the closed form)');
  notePhysicalIssues(robot, io);
  if (format === 'compact' || format === 'compact-latex') {
    // the Newton-Euler recursion, without expanding the equations at all
    const lines = withRobotFile(path, () => compactForm(robot));
    io.out(format === 'compact' ? compactText(robot, lines) : compactLatexDocument(robot, lines));
    return;
  }
  const exact = options.has('exact');
  if (robot.base === 'floating') {
    // the base's quasi-velocities: one route (Lagrange's, from M), in the joint angles
    if (isStepsFormat(format))
      throw new CliError(
        `--format ${format} follows the 1988 paper for a fixed base; a floating base's closed form is printed by --format text, latex or json ("base": "fixed" bolts it down for the steps)`,
      );
    if (options.has('method') || coordinates === 'absolute')
      throw new CliError(
        "a floating base's closed form has one route (Lagrange's equations with the base's quasi-velocities, in the joint angles q): leave out --method and --coordinates",
      );
  }
  // coupled joints (issue 33): the closed form in the independent joints, not yet the rest
  if (couplingOf(robot))
    withRobotFile(path, () => {
      if (isStepsFormat(format)) refuseCoupled(robot, `--format ${format}`);
      if (coordinates === 'absolute') refuseCoupled(robot, '--coordinates absolute');
      if (options.has('frames')) refuseCoupled(robot, '--frames');
    });
  if (isStepsFormat(format)) {
    if (coordinates === 'absolute' || significance !== undefined)
      throw new CliError(
        `--format ${format} follows the paper in the joint angles q: leave out --coordinates absolute and --significance`,
      );
    const linkText = options.get('link');
    const link = linkText === undefined ? undefined : Number(linkText) - 1;
    if (link !== undefined && !(Number.isInteger(link) && link >= 0 && link < robot.links.length))
      throw new CliError(
        `--link must be a link of the robot, 1 to ${robot.links.length}, not "${linkText}"`,
      );
    const steps = withRobotFile(path, () =>
      buildStepsReport(derive(robot, { method, maxTerms, exact, coordinates: 'joint' }), {
        maxTerms,
        ...(link !== undefined ? { link } : {}),
      }),
    );
    io.out(formatSteps(steps, format));
    return;
  }
  if (options.has('link'))
    throw new CliError('--link N goes with --format steps, steps-latex or steps-json');
  const frames = frameList(options.get('frames'));
  // (a frame that is not there is said before the derivation)
  if (frames) withRobotFile(path, () => frames.forEach((f) => findFrame(robot, f)));
  const reportOptions = {
    ...(significance === undefined ? {} : { significance }),
    ...(frames ? { frames } : {}),
  };
  const report = withRobotFile(path, () =>
    robot.base === 'floating'
      ? buildFloatingReport(deriveFloating(robot, { maxTerms, exact }), undefined, reportOptions)
      : buildReport(
          derive(robot, { method, maxTerms, exact, coordinates }),
          undefined,
          reportOptions,
        ),
  );
  io.out(formatReport(report, format));
}

/** dynagen check ROBOT ENTRY EXPR: 0 equal, 1 not (the difference on stdout), 2 bad input. */
function runCheck(argv: readonly string[], io: Io): number {
  const { positional, options } = parseArgs(argv, {
    'max-terms': 'value',
    format: 'value',
    frame: 'value',
  });
  if (positional.length !== 3)
    throw new CliError(
      "check takes a robot file, an entry (D12, c123, C12, G1, tau1, U21, U211, A1, T1, J1, or a frame's J11, J[2,3], T0F) and your expression, quoted",
    );
  const [path, entry, answer] = positional as [string, string, string];
  const format = choice('format', options.get('format'), ['text', 'json'] as const, 'text');
  const maxTerms = maxTermsOption(options.get('max-terms'));
  const robot = readRobot(path, 'the answer checker');
  const result = withRobotFile(path, () => {
    const frame = options.get('frame');
    if (frame !== undefined) findFrame(robot, frame);
    const d = derive(robot, { maxTerms, exact: true, coordinates: 'joint' });
    try {
      return checkAnswer(d, entry, answer, frame === undefined ? {} : { frame });
    } catch (e) {
      if (e instanceof CheckError) throw new CliError(e.message);
      throw e;
    }
  });
  if (format === 'json') io.out(JSON.stringify(result, null, 1) + '\n');
  else if (result.equal) io.out(`equal: your ${result.entry} is dynagen's\n`);
  else
    io.out(
      [
        `not equal: your ${result.entry} is not dynagen's`,
        ...result.findings,
        `difference (yours - dynagen's): ${result.difference!.text}`,
        ...(result.expected ? [`dynagen's ${result.entry} = ${result.expected.text}`] : []),
      ].join('\n') + '\n',
    );
  return result.equal ? 0 : 1;
}

function runUrl(argv: readonly string[], io: Io): void {
  const { positional, options } = parseArgs(argv, { base: 'value' });
  if (positional.length !== 1) throw new CliError('url takes one robot file');
  const doc = readJson(positional[0]!);
  readRobot(positional[0]!); // validates, with the same messages as derive
  io.out(`${options.get('base') ?? ''}${robotFragment(doc)}\n`);
}

/** A comma-separated list of n finite numbers. */
function numberList(
  name: string,
  value: string | undefined,
  n: number,
  fallback: number,
): number[] {
  if (value === undefined) return new Array<number>(n).fill(fallback);
  const parts = value.split(',').map((x) => x.trim());
  if (parts.length !== n)
    throw new CliError(
      `--${name} needs ${n} comma-separated numbers (one per joint), got ${parts.length}`,
    );
  return parts.map((x, i) => {
    const v = x === '' ? NaN : Number(x);
    if (!Number.isFinite(v))
      throw new CliError(`--${name}: entry ${i + 1} is not a number: "${x}"`);
    return v;
  });
}

function positiveNumber(
  name: string,
  value: string | undefined,
  fallback: number,
  allowZero = false,
): number {
  if (value === undefined) return fallback;
  const v = Number(value);
  if (value.trim() === '' || !Number.isFinite(v) || v < 0 || (!allowZero && v === 0)) {
    throw new CliError(
      `--${name} must be a ${allowZero ? 'non-negative' : 'positive'} number, not "${value}"`,
    );
  }
  return v;
}

/**
 * `--wrench FRAME:fx,fy,fz,mx,my,mz[:REFERENCE]`: a constant wrench at the frame's origin
 * (reference local | world | local_world_aligned, the default).
 */
export function wrenchOption(text: string): ExternalWrench {
  const parts = text.split(':');
  const last = parts[parts.length - 1]!;
  const reference = (WRENCH_REFERENCES as readonly string[]).includes(last)
    ? (parts.pop() as JacobianReference)
    : DEFAULT_WRENCH_REFERENCE;
  const numbers = parts.pop();
  const frame = parts.join(':');
  const values = numbers?.split(',').map((x) => (x.trim() === '' ? NaN : Number(x)));
  if (frame === '' || !values || values.length !== 6 || !values.every(Number.isFinite))
    throw new CliError(
      `--wrench must be FRAME:fx,fy,fz,mx,my,mz[:${WRENCH_REFERENCES.join('|')}] (six numbers, N and N·m), not "${text}"`,
    );
  return {
    frame,
    force: [values[0]!, values[1]!, values[2]!],
    moment: [values[3]!, values[4]!, values[5]!],
    reference,
  };
}

function runSimulate(argv: readonly string[], io: Io): void {
  const known = {
    q0: 'value',
    qd0: 'value',
    t: 'value',
    dt: 'value',
    torque: 'value',
    integrator: 'value',
    every: 'value',
    target: 'value',
    kp: 'value',
    kd: 'value',
    friction: 'value',
    wrench: 'values',
    'max-terms': 'value',
    'no-limits': 'flag',
  } as const;
  const { positional, options, lists } = parseArgs(argv, known);
  if (positional.length !== 1) throw new CliError('simulate takes one robot file');
  const robot = readRobot(positional[0]!);
  notePhysicalIssues(robot, io, 'the simulated motion may be meaningless');
  // closed loops (issue 33): the motion of the actuated joints q_a, the loops closed each step
  const chain = withRobotFile(positional[0]!, () => closedChainForCli(robot, io));
  // coupled joints (issue 33): the motion of the independent coordinates y
  const coupling = couplingOf(robot);
  const n = chain?.active.length ?? coupling?.m ?? robot.links.length;
  const torque = choice(
    'torque',
    options.get('torque'),
    ['zero', 'gravity', 'pd'] as const,
    'zero',
  );
  const askedIntegrator = choice(
    'integrator',
    options.get('integrator'),
    ['auto', 'rk4', 'symplectic', 'implicit'] as const,
    'auto',
  );
  // a floating robot: the joints' values alone (the base at rest at the origin, upright), or
  // the whole configuration, q of 7 + n and q̇ of 6 + n
  const floating = robot.base === 'floating';
  const q0 = floatingList('q0', options.get('q0'), n, floating ? [0, 0, 0, 0, 0, 0, 1] : []);
  const qd0 = floatingList('qd0', options.get('qd0'), n, floating ? [0, 0, 0, 0, 0, 0] : []);
  const duration = positiveNumber('t', options.get('t'), 2, true);
  const dt = positiveNumber('dt', options.get('dt'), 1e-3);
  const everyText = options.get('every');
  const every = everyText === undefined ? 1 : Number(everyText);
  if (!Number.isInteger(every) || every < 1)
    throw new CliError(`--every must be a whole number of at least 1, not "${everyText}"`);
  if (duration / dt > 1e7)
    throw new CliError(`--t / --dt is ${Math.round(duration / dt)} steps; at most 10,000,000`);
  const maxTerms = maxTermsOption(options.get('max-terms'));
  // (the generated kernels: codegen/closed-chain-spec.ts)
  const closed =
    chain &&
    withRobotFile(positional[0]!, () =>
      closedChainModel(
        chain,
        instantiateClosedChainKernel(chain, closedChainSpec(robot, chain.rows)),
      ),
    );
  const [freeModel, nr] = withRobotFile(
    positional[0]!,
    () =>
      [closed ?? instantiate(simulationSpec(robot, { maxTerms })), numericRobot(robot)] as const,
  );
  // contacts with the ground (issue 33): held where they are at the start (numeric/contact-model.ts)
  const contacts = withRobotFile(positional[0]!, () => contactsOf(robot));
  if (contacts && askedIntegrator !== 'auto' && askedIntegrator !== 'rk4')
    throw new CliError(
      `--integrator ${askedIntegrator}: a robot with contacts is integrated by rk4 (the other steps work on the free robot's M)`,
    );
  if (contacts && !options.has('no-limits') && robot.links.some((l) => l.limits))
    io.err(
      "dynagen: note: the joints' stops are off for a robot with contacts (they would act on the free robot): the motion may pass its limits\n",
    );
  if (floating) {
    withRobotFile(positional[0]!, () =>
      checkConfiguration(
        nr,
        coupling ? treeState(nr, coupling, { q: q0, qd: qd0 }) : { q: q0, qd: qd0 },
        '--q0/--qd0',
      ),
    );
    q0.splice(0, q0.length, ...normalizedConfiguration(nr, q0));
  }
  const extraViscous = numberList('friction', options.get('friction'), n, 0);
  const friction = coupling
    ? withRobotFile(positional[0]!, () => {
        const own = frictionOptions(nr);
        const y = coupledFrictionOptions(coupling, own.friction, own.coulomb);
        // (a floating base's six first, without friction)
        const lead = y.friction.length - n;
        return { ...y, friction: y.friction.map((f, j) => f + (extraViscous[j - lead] ?? 0)) };
      })
    : chain
      ? {
          // the actuated joints' own (the passive joints' act through the model: Wᵀ τ_f,p)
          friction: chain.active.map((j, i) => nr.links[j]!.viscous + extraViscous[i]!),
          coulomb: chain.active.map((j) => nr.links[j]!.coulomb),
        }
      : frictionOptions(nr, extraViscous);
  if (coupling && lists.get('wrench')) refuseCoupled(robot, '--wrench');
  if (chain && lists.get('wrench'))
    withRobotFile(positional[0]!, () => refuseConstraints(robot, '--wrench'));
  // one value per simulated velocity coordinate: a floating base's six (none) first
  const perCoordinate = (x: number[]) => (floating ? [...new Array<number>(6).fill(0), ...x] : x);
  const wrenches = withRobotFile(positional[0]!, () =>
    resolveWrenches(robot, (lists.get('wrench') ?? []).map(wrenchOption)),
  );
  // a coupled robot's stops: its independent joints' (a mimic's are its primary's, scaled)
  // a closed chain's: its actuated joints' (the passive joints follow the loops)
  const limits = robot.links
    .map((l) => l.limits)
    .filter((_, i) =>
      chain ? chain.active.includes(i) : !coupling || coupling.independent?.includes(i),
    );
  const model = contacts ? contactModel(freeModel, nr, contacts, q0) : freeModel;
  const trajectory = simulate(
    model,
    q0,
    qd0,
    {
      dt,
      torque,
      integrator: contacts
        ? 'rk4'
        : chooseIntegrator(askedIntegrator, friction.friction, friction.coulomb),
      target: perCoordinate(numberList('target', options.get('target'), n, 0)),
      kp: perCoordinate(numberList('kp', options.get('kp'), n, 100)),
      kd: perCoordinate(numberList('kd', options.get('kd'), n, 20)),
      ...friction,
      ...(wrenches.length > 0
        ? { external: (q, out) => out.set(externalTorques(nr, wrenches, q)) }
        : {}),
      // the links' limits are stops (numeric/joint-stops.ts) unless --no-limits
      ...(options.has('no-limits') || contacts || (coupling && !coupling.independent)
        ? {}
        : { limits }),
    },
    duration,
    every,
  );
  // a floating robot's momentum about its centre of mass, [linear; angular], world axes
  const withMomentum = floating
    ? {
        ...trajectory,
        hg: trajectory.q.map((q, k) => {
          const t = coupling
            ? treeState(nr, coupling, { q, qd: trajectory.qd[k]! })
            : { q, qd: trajectory.qd[k]! };
          return centroidalN(nr, t.q, t.qd).hg;
        }),
      }
    : closed
      ? closedChainFrames(trajectory, closed, chain!)
      : trajectory;
  io.out(JSON.stringify(withMomentum) + '\n');
}

/** A closed chain's trajectory with every joint's q (the tree's) and the loops' closure error. */
function closedChainFrames<T extends { q: number[][] }>(
  trajectory: T,
  model: ClosedChainModel,
  chain: ClosedChain,
) {
  const tree = trajectory.q.map((qa) => model.treeConfiguration(qa));
  return { ...trajectory, tree, loopError: tree.map((q) => loopError(chain, q)) };
}

/**
 * --q0 / --qd0: one number per joint, or with a floating base (`base` its values at rest)
 * the whole configuration too, 7 + n or 6 + n numbers.
 */
function floatingList(
  name: string,
  value: string | undefined,
  n: number,
  base: readonly number[],
): number[] {
  if (base.length === 0 || value === undefined) return [...base, ...numberList(name, value, n, 0)];
  const count = value.split(',').length;
  if (count === n) return [...base, ...numberList(name, value, n, 0)];
  if (count === base.length + n) return numberList(name, value, count, 0);
  throw new CliError(
    `--${name} needs ${n} comma-separated numbers (one per joint; the base at ${name === 'q0' ? 'the origin, upright' : 'rest'}) or ${base.length + n} (${name === 'q0' ? 'x y z qx qy qz qw' : "the base's v and ω in its axes"}, then the joints), got ${count}`,
  );
}

function runEval(argv: readonly string[], io: Io): void {
  const { positional, options } = parseArgs(argv, {
    method: 'value',
    'max-terms': 'value',
    exact: 'flag',
    frames: 'value',
  });
  if (positional.length !== 2) throw new CliError('eval takes a robot file and a states file');
  const frameNames = frameList(options.get('frames'));
  const maxTerms = maxTermsOption(options.get('max-terms'));
  const asked = choice(
    'method',
    options.get('method'),
    ['symbolic', 'recursion', 'newton-euler'] as const,
    'symbolic',
  );
  const robot = readRobot(positional[0]!);
  // closed loops (issue 33): the states are in the actuated joints q_a
  const chain = withRobotFile(positional[0]!, () => closedChainForCli(robot, io));
  if (chain) {
    if (asked !== 'newton-euler' && options.get('method') !== undefined)
      throw new CliError(
        `--method ${asked}: a closed chain is evaluated by Newton-Euler on its tree (its closed form is not written yet)`,
      );
    if (frameNames) withRobotFile(positional[0]!, () => refuseConstraints(robot, '--frames'));
    const states = parseStates(
      readJson(positional[1]!),
      chain.active.length,
      positional[1]!,
      false,
      closedChainCoordinates(chain),
    );
    if (states.some((s) => s.wrenches))
      withRobotFile(positional[0]!, () => refuseConstraints(robot, "a state's wrenches"));
    io.out(JSON.stringify({ results: evalClosedChain(chain, states) }, null, 1) + '\n');
    return;
  }
  const floating = robot.base === 'floating';
  // coupled joints (issue 33): the states are in the independent coordinates y
  const coupling = couplingOf(robot);
  const parsed = parseStates(
    readJson(positional[1]!),
    coupling?.m ?? robot.links.length,
    positional[1]!,
    floating,
    coupling && coupledCoordinatesText(robot, coupling),
  );
  // generic twists or offsets, or more joints than a closed form can hold: the closed form
  // would be huge (or over its budget after seconds of work), the recursion answers at once
  const why = floating
    ? 'a floating base (its closed form is often past its budget: a humanoid is)'
    : coupling && !coupling.independent
      ? 'a coupling matrix (its closed form is not written yet)'
      : hasGenericAngles(robot)
        ? 'generic twists or offsets'
        : robot.links.length > CLOSED_FORM_MAX_JOINTS
          ? `${robot.links.length} joints (a closed form of more than ${CLOSED_FORM_MAX_JOINTS} is over its budget)`
          : undefined;
  const method = options.get('method') === undefined && why ? 'recursion' : asked;
  if (method !== asked)
    io.err(
      `dynagen: note: ${why}: evaluated by the generated Newton-Euler recursion (--method symbolic ${floating ? 'evaluates' : 'forces'} the closed form)\n`,
    );
  // (also checks that every symbol has a number, and that the wrenches' frames are there,
  // before the derivation)
  const nr = withRobotFile(positional[0]!, () => numericRobot(robot));
  // a floating base's quaternion: unit within QUATERNION_TOLERANCE, then made exactly unit
  if (floating)
    withRobotFile(positional[1]!, () =>
      parsed.forEach((s, k) =>
        checkConfiguration(nr, coupling ? treeState(nr, coupling, s) : s, `states[${k}]`),
      ),
    );
  const states = floating
    ? parsed.map((s) => ({ ...s, q: normalizedConfiguration(nr, s.q) }))
    : parsed;
  const wrenches = withRobotFile(positional[0]!, () =>
    states.map((s) => (s.wrenches ? resolveWrenches(robot, s.wrenches) : undefined)),
  );
  const results = withRobotFile(positional[0]!, () => {
    if (method === 'newton-euler')
      return states.map((s) =>
        coupling
          ? coupledDynamicsAtState(nr, coupling, Array.from(s.q), s.qd!, s.qdd!)
          : newtonEulerDynamics(nr, Array.from(s.q), Array.from(s.qd!), Array.from(s.qdd!)),
      );
    if (method === 'recursion') return byRecursion(robot, nr, states);
    try {
      const exact = options.has('exact');
      if (floating) {
        const f = deriveFloating(robot, { maxTerms, exact });
        return states.map((s) => evaluateFloating(f, nr.gravity, s));
      }
      const d = derive(robot, { maxTerms, exact });
      return states.map((s) => evaluateDerivation(d, s));
    } catch (e) {
      // the closed form is over its budget: unless it was asked for, the recursion answers
      if (!(e instanceof TermBudgetExceeded) || options.get('method') !== undefined) throw e;
      io.err(
        `dynagen: note: the closed form is over its term budget (${e.message}): evaluated by the generated Newton-Euler recursion (--method symbolic insists on the closed form)\n`,
      );
      return byRecursion(robot, nr, states);
    }
  });
  // the states' wrenches: τ = M q̈ + C q̇ + G + τ_f − τ_ext, and τ_ext itself
  const withWrenches = results.map((r, k) => {
    const w = wrenches[k];
    if (!w) return r;
    // coupled joints: the tree's J_Fᵀ w at q(y), by Gᵀ
    const tauExt = coupling
      ? coupledForces(
          numberField,
          coupling,
          externalTorques(nr, w, treeState(nr, coupling, states[k]!).q),
          floating ? 6 : 0,
        )
      : externalTorques(nr, w, states[k]!.q);
    return { ...r, tau: r.tau.map((t, i) => t - tauExt[i]!), tauExt };
  });
  // --frames: each state's frames (pose, Jacobians, drift, Λ), centre of mass and its Jacobian
  const withFrames = frameNames
    ? withRobotFile(positional[0]!, () => {
        const said = new Set<string>();
        return withWrenches.map((r, k) => {
          const s = states[k]!;
          const f = framesAtState(robot, nr, frameNames, s.q, s.qd!);
          for (const note of f.notes)
            if (!said.has(note)) {
              said.add(note);
              io.err(`dynagen: note: ${note}\n`);
            }
          return { ...r, frames: f.frames, com: f.com, Jcom: f.Jcom };
        });
      })
    : withWrenches;
  // a floating robot's centroidal momentum (Pinocchio's ccrba, dccrba)
  const withCentroidal = floating
    ? withFrames.map((r, k) => {
        const s = states[k]!;
        // coupled joints: the tree's at q(y), A_G's joint columns by G (A_G,y = A_G G)
        const t = coupling ? treeState(nr, coupling, s) : { q: Array.from(s.q), qd: s.qd };
        const c = centroidalN(nr, t.q, t.qd);
        const Ag = coupling
          ? c.Ag.map((row) => coupledForces(numberField, coupling, row, 6))
          : c.Ag;
        return {
          ...r,
          centroidal: { mass: c.mass, com: [...c.com], Ag, dAg_v: c.dAgV, hg: c.hg },
        };
      })
    : withFrames;
  // contacts with the ground (issue 33): the motion's torques with the contact forces of
  // least norm (numeric/contact-dynamics.ts), and the contacts' Jacobians
  const contacts = withRobotFile(positional[0]!, () => contactsOf(robot));
  const withContacts = contacts
    ? withCentroidal.map((r, k) => {
        const s = states[k]!;
        const inv = contactInverse(nr, contacts, s.q, s.qd!, s.qdd!, floating ? 6 : 0);
        return {
          ...r,
          contacts: {
            names: contacts.map((c) => c.name),
            tau: inv.tau,
            lambda: inv.lambda,
            unbalanced: inv.unbalanced,
            Jc: inv.J,
          },
        };
      })
    : withCentroidal;
  io.out(JSON.stringify({ results: withContacts }, null, 1) + '\n');
}

/** τ, M, G and C q̇ at each state by the generated recursion (its code grows linearly with n). */
function byRecursion(robot: RobotModel, nr: NumericRobot, states: readonly EvalState[]) {
  const model = instantiate(recursionSpec(robot));
  const coupling = couplingOf(robot);
  const n = model.n;
  return states.map((s) => {
    const D = new Float64Array(n * n);
    const Cqd = new Float64Array(n);
    const G = new Float64Array(n);
    model.evaluate(s.q, s.qd!, D, Cqd, G);
    const M = Array.from({ length: n }, (_, i) => Array.from(D.subarray(i * n, i * n + n)));
    const F = coupling ? coupledFrictionTorque(nr, coupling, s.qd!) : frictionTorque(nr, s.qd!);
    const tau = M.map((row, i) =>
      row.reduce((a, m, k) => a + m * s.qdd![k]!, Cqd[i]! + G[i]! + F[i]!),
    );
    return { tau, M, G: Array.from(G), Cqd: Array.from(Cqd) };
  });
}

/** One line: how far the derivation got and what to do instead. */
function tooLargeMessage(argv: readonly string[], e: TermBudgetExceeded): string {
  const file = argv.slice(1).find((a) => !a.startsWith('--')) ?? 'the robot';
  const advice = e.advice ?? DEFAULT_SIZE_ADVICE;
  return (
    `${file}: ${e.message}. ${advice.cause}: ` +
    (argv[0] === 'eval' ? 'use --method recursion or newton-euler, ' : '') +
    'use dynagen derive --format compact or dynagen codegen (the Newton-Euler recursion, small for any robot), ' +
    `${advice.remedy}, or raise --max-terms`
  );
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
      case 'check':
        return runCheck(rest, io);
      case 'url':
        runUrl(rest, io);
        return 0;
      case 'simulate':
        runSimulate(rest, io);
        return 0;
      case 'codegen':
        runCodegen(rest, io);
        return 0;
      case 'import':
        runImport(rest, io);
        return 0;
      case 'export':
        runExport(rest, io);
        return 0;
      case 'identify':
        runIdentify(rest, io);
        return 0;
      case 'excite':
        runExcite(rest, io);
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
    else if (e instanceof TermBudgetExceeded) io.err(`dynagen: ${tooLargeMessage(argv, e)}\n`);
    else if (e instanceof SimulationError || e instanceof SingularInertiaError)
      io.err(`dynagen: simulation stopped: ${e.message}\n`);
    else io.err(`dynagen: internal error: ${(e as Error).message}\n`);
    // check's 1 means "not equal": an internal error there never leaves with an answer's code
    if (argv[0] === 'check' && !(e instanceof CliError) && !(e instanceof TermBudgetExceeded))
      return 4;
    return e instanceof CliError
      ? 2
      : e instanceof SimulationError ||
          e instanceof SingularInertiaError ||
          e instanceof TermBudgetExceeded
        ? 3
        : 1;
  }
}
