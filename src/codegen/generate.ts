/**
 * Code generation for one robot: `generateCode(robot, options)` gives the files of one
 * language and the operation count of each function (dynagen codegen, the page's Code
 * panel, the library).
 */
import { refuseCoupled } from '../robot/coupling-support';
import { RobotConfigError, type RobotModel } from '../robot/types';
import { compactLatexDocument, compactLines, compactText, type CompactLine } from './compact';
import type { OpCount } from './dag';
import {
  DEFAULT_FUNCTIONS,
  FUNCTION_NAMES,
  generatedFunctions,
  type BaseParameterSet,
  type FunctionName,
  type ParamMode,
} from './functions';
import { functionCounts, generateFiles, type GeneratedFile, type Language } from './languages';
import {
  FRAME_FUNCTION_NAMES,
  frameUnits,
  needsJointDynamics,
  type FrameFunctionName,
} from './frame-functions';
import { defaultFrameName } from '../robot/frame-names';
import { refuseConstraints } from '../robot/loop-support';
import { closedChainOf } from '../numeric/closed-chain';
import { LOOP_FUNCTION_NAMES, loopUnits, type LoopFunctionName } from './loop-functions';
import {
  CONTACT_FUNCTION_NAMES,
  contactUnits,
  type ContactFunctionName,
} from './contact-functions';

export type CodeLanguage = Language | 'compact';

export interface CodegenOptions {
  /** a language, or `compact`: the recursion for people, as text and LaTeX (compact.ts) */
  readonly lang: CodeLanguage;
  /** identifier for the generated functions (C: NAME_tau, MATLAB: NAME_tau.m, module NAME) */
  readonly name?: string;
  /** the dynamics (functions.ts) and the frame and wrench functions (frame-functions.ts) */
  readonly functions?: readonly (
    FunctionName | FrameFunctionName | LoopFunctionName | ContactFunctionName
  )[];
  /**
   * The frames of fk, jacobian, drift, lambda, and those whose wrenches tau_ext and fd_ext take
   * (robot/frame-names.ts; default: the tool, defaultFrameName)
   */
  readonly frames?: readonly string[];
  /** C: NAME.h and NAME.c instead of one self-contained NAME.c */
  readonly split?: boolean;
  /**
   * C and C++: a function of more than `from` statements is written as parts of `size`
   * (lang/parts.ts; default PART_FROM, PART_SIZE), their workspace on the stack up to `stack`
   * scalars (default 32,768), else on the heap: what the tests lower to split small robots.
   */
  readonly parts?: { readonly from: number; readonly size: number; readonly stack?: number };
  /** what p holds (functions.ts): the robot's own symbols (default), or grouped parameters */
  readonly params?: ParamMode;
  /** `params: 'base'`: the base parameters (identification/base-params.ts) */
  readonly base?: BaseParameterSet;
  readonly version: string;
}

export interface GeneratedCode {
  readonly files: readonly GeneratedFile[];
  readonly counts: Readonly<Record<string, OpCount>>;
  readonly params: readonly string[];
  /** `compact` only: the recursion line by line, as text and LaTeX */
  readonly lines?: readonly CompactLine[];
}

export const CODE_NAME = /^[A-Za-z][A-Za-z0-9_]{0,39}$/;

export function generateCode(model: RobotModel, options: CodegenOptions): GeneratedCode {
  const name = options.name ?? 'robot';
  if (!CODE_NAME.test(name))
    throw new RangeError(`name "${name}" must be a letter then letters, digits or _ (at most 40)`);
  if (options.lang === 'compact') {
    refuseConstraints(model, 'the compact form (the open recursion of τ)');
    const g = generatedFunctions(model, ['tau'], { readable: true });
    const lines = compactLines(g);
    return {
      files: [
        { name: `${name}-recursion.txt`, content: compactText(model, lines) },
        { name: `${name}-recursion.tex`, content: compactLatexDocument(model, lines) },
      ],
      counts: functionCounts(g, ['tau']),
      params: g.params,
      lines,
    };
  }
  const asked =
    options.functions ??
    (model.loops?.length
      ? LOOP_FUNCTION_NAMES
      : model.contacts?.length
        ? [...DEFAULT_FUNCTIONS, ...CONTACT_FUNCTION_NAMES]
        : DEFAULT_FUNCTIONS);
  if (model.loops?.length) return closedChainCode(model, options, asked);
  const loopFns = LOOP_FUNCTION_NAMES.filter((f) => asked.includes(f));
  if (loopFns.length > 0)
    throw new RobotConfigError([
      {
        path: 'loops',
        message: `none are given: ${loopFns.join(', ')} ${loopFns.length === 1 ? 'is a closed chain’s function' : 'are a closed chain’s functions'} (give the robot its "loops")`,
      },
    ]);
  const contactFns = CONTACT_FUNCTION_NAMES.filter((f) => asked.includes(f));
  if (contactFns.length > 0 && !model.contacts?.length)
    throw new RobotConfigError([
      {
        path: 'contacts',
        message: `none are given: ${contactFns.join(', ')} ${contactFns.length === 1 ? 'is a function' : 'are functions'} of a robot's contacts`,
      },
    ]);
  const functions = FUNCTION_NAMES.filter((f) => asked.includes(f));
  const frameFns = FRAME_FUNCTION_NAMES.filter((f) => asked.includes(f));
  // (the frame functions are the tree's, every joint its own: issue 33)
  if (frameFns.length > 0) refuseCoupled(model, `the frame functions (${frameFns.join(', ')})`);
  if (contactFns.length > 0)
    refuseCoupled(model, `the contact functions (${contactFns.join(', ')})`);
  if (frameFns.length > 0 && options.params && options.params !== 'standard')
    throw new RangeError(
      `${frameFns.join(', ')} are generated over the robot's own parameters: leave out params ${options.params}`,
    );
  // lambda, the wrenches' functions and contact_fd are built on τ and M
  const joint = needsJointDynamics(frameFns) || contactFns.includes('contact_fd');
  const built = generatedFunctions(
    model,
    joint ? [...new Set<FunctionName>([...functions, 'tau', 'M'])] : functions,
    {
      params: options.params,
      ...(options.base ? { base: options.base } : {}),
    },
  );
  const frames = options.frames ?? [defaultFrameName(model)];
  const dyn = joint ? { tau: built.outputs.tau, M: built.outputs.M } : undefined;
  const extra = [
    ...(frameFns.length > 0
      ? frameUnits(built.dag, built.robot, model, frames, frameFns, dyn)
      : []),
    ...(contactFns.length > 0 ? contactUnits(built.dag, built.robot, model, contactFns, dyn) : []),
  ];
  const g = extra.length === 0 ? built : { ...built, extra };
  const counts = functionCounts(g, functions);
  const files = generateFiles(options.lang, g, {
    name,
    robotName: model.name,
    version: options.version,
    functions,
    split: options.split,
    ...(options.parts ? { parts: options.parts } : {}),
    counts,
  });
  return { files, counts, params: g.params };
}

/**
 * A robot with loops (issue 33): the closed chain's functions (loop-functions.ts) on the
 * tree's τ and M; the open tree's own functions are refused (they would answer for the tree
 * with its loops cut).
 */
function closedChainCode(
  model: RobotModel,
  options: CodegenOptions,
  asked: readonly string[],
): GeneratedCode {
  const open = asked.filter((f) => !(LOOP_FUNCTION_NAMES as readonly string[]).includes(f));
  if (open.length > 0)
    refuseConstraints(
      model,
      `codegen of ${open.join(', ')} (with loops it writes ${LOOP_FUNCTION_NAMES.join(', ')})`,
    );
  if (options.params && options.params !== 'standard')
    throw new RangeError(
      `a closed chain's functions are generated over the robot's own parameters: leave out params ${options.params}`,
    );
  // the rows the loops impose, decided in numbers at the assembled q = 0 (and its checks)
  const chain = closedChainOf(model)!;
  const built = generatedFunctions(model, ['tau', 'M']);
  const which = LOOP_FUNCTION_NAMES.filter((f) => asked.includes(f));
  const g = {
    ...built,
    extra: loopUnits(built.dag, built.robot, model, chain.rows, which, {
      tau: built.outputs.tau,
      M: built.outputs.M,
    }),
  };
  const counts = functionCounts(g, []);
  const name = options.name ?? 'robot';
  const files = generateFiles(options.lang as Language, g, {
    name,
    robotName: model.name,
    version: options.version,
    functions: [],
    split: options.split,
    ...(options.parts ? { parts: options.parts } : {}),
    counts,
  });
  return { files, counts, params: g.params };
}
