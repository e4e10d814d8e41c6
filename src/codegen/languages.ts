/**
 * The generated functions written out in C (C99, also valid C++), Python (standard library
 * only), MATLAB/Octave, JavaScript (an ES module with its .d.ts) and C++ (templates on the
 * scalar type) and CasADi (a Python module of CasADi expressions): one backend each
 * (lang/c.ts, lang/python.ts, lang/matlab.ts, lang/js.ts, lang/cpp.ts, lang/casadi.ts) behind
 * one interface
 * (lang/backend.ts's LanguageBackend).
 */
import { countOps, type OpCount } from './dag';
import type { FunctionName, GeneratedFunctions } from './functions';
import type { CodeOptions, GeneratedFile, LanguageBackend } from './lang/backend';
import { c } from './lang/c';
import { casadi } from './lang/casadi';
import { cpp, cppNameProblem } from './lang/cpp';
import { js } from './lang/js';
import { matlab } from './lang/matlab';
import { python } from './lang/python';

export type { CodeOptions, GeneratedFile } from './lang/backend';
export { JS_SYNTAX } from './lang/js';

export const LANGUAGES = ['c', 'python', 'matlab', 'js', 'cpp', 'casadi'] as const;
export type Language = (typeof LANGUAGES)[number];

const BACKENDS: Record<Language, LanguageBackend> = { c, python, matlab, js, cpp, casadi };

/** Why `name` cannot name the code in `lang`, or undefined (C++: its keywords, libc's names). */
export function nameProblem(lang: Language, name: string): string | undefined {
  return lang === 'cpp' ? cppNameProblem(name) : undefined;
}

export function generateFiles(
  lang: Language,
  g: GeneratedFunctions,
  o: CodeOptions,
): GeneratedFile[] {
  return BACKENDS[lang].files(g, o);
}

export function functionCounts(
  g: GeneratedFunctions,
  functions: readonly FunctionName[],
): Record<string, OpCount> {
  const counts: Record<string, OpCount> = Object.fromEntries(
    functions.map((f) => [f, countOps(g.outputs[f])]),
  );
  for (const x of g.extra ?? [])
    counts[x.name] = countOps([...x.outs.flatMap((o) => o.roots), ...(x.check?.roots ?? [])]);
  if (g.grouping) counts.grouped = countOps(g.grouping.p);
  return counts;
}
