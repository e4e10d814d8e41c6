/**
 * dynagen codegen ROBOT.json --lang c|python|matlab|js [--name NAME]
 *     [--functions tau,M,G,Cqd,C,fd,dtau,dfd,fk,jacobian,drift,lambda,com,tau_ext,fd_ext,
 *      dtau_ext,dfd_ext,centroidal,loop_residual,loop_jacobian,loop_drift,constrained_fd|all]
 *     [--frames F1,F2] [--params standard|grouped|base] [--out DIR]
 *     [--count]
 *
 * The frame functions (frame-functions.ts): NAME_fk_F, NAME_jacobian_F, NAME_drift_F,
 * NAME_lambda_F and NAME_lambda_position_F for each frame F of --frames (default: the tool),
 * NAME_com, NAME_centroidal (mass, com, A_G, h_G, Ȧ_G q̇), and NAME_tau_ext / NAME_fd_ext
 * (and their derivatives) with the wrenches w at those frames. A floating robot's code takes
 * q of 7 + n (x y z qx qy qz qw, then the joints) and q̇, q̈, τ of 6 + n, its derivatives in the
 * tangent space as Pinocchio's (codegen/tangent.ts). A robot with loops gets its closed chain's
 * functions (codegen/loop-functions.ts: NAME_loop_residual, NAME_loop_jacobian, NAME_loop_drift,
 * NAME_constrained_fd), and only those.
 *
 * --functions defaults to tau, M, G, Cqd, C and fd; dtau (NAME_tau_derivatives: ∂τ/∂q, ∂τ/∂q̇)
 * and dfd (NAME_fd_derivatives: ∂q̈/∂q, ∂q̈/∂q̇, M⁻¹) are written when named, or with `all`.
 * Without --out the code goes to standard output: one self-contained C file, one Python
 * module, the JavaScript module, or the MATLAB function files one after the other (each
 * under a `% file: NAME_f.m` line; --out writes them as files). --count prints the
 * operation counts of the functions as JSON instead. --params grouped: p holds the grouped
 * inertial parameters (functions.ts), and a `grouped` function computes them; --params base:
 * p holds the base parameters of dynagen identify (fitted values can go straight in).
 */
import { LOOP_FUNCTION_NAMES, type LoopFunctionName } from '../codegen/loop-functions';
import { CONTACT_FUNCTION_NAMES, type ContactFunctionName } from '../codegen/contact-functions';
import { mkdirSync, writeFileSync } from 'node:fs';
import { join } from 'node:path';
import { version } from '../../package.json';
import { DEFAULT_FUNCTIONS, FUNCTION_NAMES, type FunctionName } from '../codegen/functions';
import { FRAME_FUNCTION_NAMES, type FrameFunctionName } from '../codegen/frame-functions';
import { findFrame } from '../robot/frame-names';
import { CODE_NAME, generateCode } from '../codegen/generate';
import { withBaseParameters } from '../identification/base-code';
import { LANGUAGES, nameProblem } from '../codegen/languages';
import { choice, frameList, parseArgs } from './args';
import { CliError } from './errors';
import { readRobot, withRobotFile } from './io';
import type { Io } from './main';

const ALL_FUNCTIONS = [
  ...FUNCTION_NAMES,
  ...FRAME_FUNCTION_NAMES,
  ...LOOP_FUNCTION_NAMES,
  ...CONTACT_FUNCTION_NAMES,
] as const;

const isFrameFunction = (f: string): f is FrameFunctionName =>
  (FRAME_FUNCTION_NAMES as readonly string[]).includes(f);

function functionList(
  text: string | undefined,
  params: string,
  loops: boolean,
  contacts: boolean,
): (FunctionName | FrameFunctionName | LoopFunctionName | ContactFunctionName)[] {
  // a closed chain: its own functions (codegen/loop-functions.ts), not the open tree's
  if (loops && (text === undefined || text.trim() === 'all')) return [...LOOP_FUNCTION_NAMES];
  if (text === undefined)
    return contacts ? [...DEFAULT_FUNCTIONS, ...CONTACT_FUNCTION_NAMES] : [...DEFAULT_FUNCTIONS];
  const names = text.split(',').map((x) => x.trim());
  // `all`: the dynamics, their derivatives, the frames' and the wrenches' functions; over
  // grouped or base parameters the dynamics (the frame functions need the robot's own)
  if (names.includes('all'))
    return params === 'standard'
      ? [...FUNCTION_NAMES, ...FRAME_FUNCTION_NAMES, ...(contacts ? CONTACT_FUNCTION_NAMES : [])]
      : [...FUNCTION_NAMES];
  for (const f of names)
    if (!(ALL_FUNCTIONS as readonly string[]).includes(f))
      throw new CliError(
        `--functions: unknown function "${f}" (choose from ${ALL_FUNCTIONS.join(', ')}, or all)`,
      );
  // in the canonical order, each once
  return ALL_FUNCTIONS.filter((f) => names.includes(f));
}

export function runCodegen(argv: readonly string[], io: Io): void {
  const { positional, options } = parseArgs(argv, {
    lang: 'value',
    name: 'value',
    functions: 'value',
    out: 'value',
    count: 'flag',
    params: 'value',
    frames: 'value',
  });
  if (positional.length !== 1) throw new CliError('codegen takes one robot file');
  if (!options.has('lang') && !options.has('count'))
    throw new CliError(`codegen needs --lang (one of ${LANGUAGES.join(', ')})`);
  const lang = choice('lang', options.get('lang'), LANGUAGES, 'c');
  const name = options.get('name') ?? 'robot';
  if (!CODE_NAME.test(name))
    throw new CliError(
      `--name must be a letter then letters, digits or _ (at most 40), not "${name}"`,
    );
  const taken = nameProblem(lang, name);
  if (taken) throw new CliError(`--name ${taken}`);
  const params = choice(
    'params',
    options.get('params'),
    ['standard', 'grouped', 'base'] as const,
    'standard',
  );
  const path = positional[0]!;
  const robot = readRobot(path);
  const functions = functionList(
    options.get('functions'),
    params,
    !!robot.loops?.length,
    !!robot.contacts?.length,
  );
  const out = options.get('out');
  const frames = frameList(options.get('frames'));
  if (frames) withRobotFile(path, () => frames.forEach((f) => findFrame(robot, f)));
  const frameFunctions = functions.filter(isFrameFunction);
  if (frameFunctions.length > 0 && params !== 'standard')
    throw new CliError(
      `--functions ${frameFunctions.join(',')} are generated over the robot's own parameters: leave out --params ${params} (or generate them apart)`,
    );
  const code = withRobotFile(path, () =>
    generateCode(
      robot,
      withBaseParameters(robot, {
        lang,
        name,
        functions,
        params,
        ...(frames ? { frames } : {}),
        split: out !== undefined,
        version,
      }),
    ),
  );
  if (options.has('count')) {
    io.out(JSON.stringify(code.counts, null, 1) + '\n');
    return;
  }
  if (out !== undefined) {
    try {
      mkdirSync(out, { recursive: true });
      for (const f of code.files) writeFileSync(join(out, f.name), f.content);
    } catch (e) {
      throw new CliError(
        `--out ${out}: cannot write (${(e as NodeJS.ErrnoException).code ?? (e as Error).message})`,
      );
    }
    for (const f of code.files) io.out(`${join(out, f.name)}\n`);
    return;
  }
  const printed = lang === 'js' ? code.files.filter((f) => f.name.endsWith('.js')) : code.files;
  io.out(
    printed
      .map((f) => (printed.length > 1 ? `% file: ${f.name}\n${f.content}` : f.content))
      .join('\n'),
  );
}
