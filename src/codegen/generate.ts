/**
 * Code generation for one robot: `generateCode(robot, options)` gives the files of one
 * language and the operation count of each function (dynagen codegen, the page's Code
 * panel, the library).
 */
import type { RobotModel } from '../robot/types';
import { compactLatexDocument, compactLines, compactText, type CompactLine } from './compact';
import type { OpCount } from './dag';
import {
  DEFAULT_FUNCTIONS,
  generatedFunctions,
  type BaseParameterSet,
  type FunctionName,
  type ParamMode,
} from './functions';
import { functionCounts, generateFiles, type GeneratedFile, type Language } from './languages';

export type CodeLanguage = Language | 'compact';

export interface CodegenOptions {
  /** a language, or `compact`: the recursion for people, as text and LaTeX (compact.ts) */
  readonly lang: CodeLanguage;
  /** identifier for the generated functions (C: NAME_tau, MATLAB: NAME_tau.m, module NAME) */
  readonly name?: string;
  readonly functions?: readonly FunctionName[];
  /** C: NAME.h and NAME.c instead of one self-contained NAME.c */
  readonly split?: boolean;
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
  const functions = options.functions ?? DEFAULT_FUNCTIONS;
  const g = generatedFunctions(model, functions, {
    params: options.params,
    ...(options.base ? { base: options.base } : {}),
  });
  const counts = functionCounts(g, functions);
  const files = generateFiles(options.lang, g, {
    name,
    robotName: model.name,
    version: options.version,
    functions,
    split: options.split,
    counts,
  });
  return { files, counts, params: g.params };
}
