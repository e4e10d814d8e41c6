/** The C backend: C99, also valid C++ (languages.ts's interface). */
import type { GeneratedFunctions } from '../functions';
import { SINGULAR_PIVOT } from '../frame-functions';
import {
  header,
  literal,
  outputOf,
  unitLines,
  units,
  zeroBased,
  type CodeOptions,
  type GeneratedFile,
  type LanguageBackend,
  type Unit,
} from './backend';

/** C99 (and C++): void NAME_f(inputs…, const double *p, double *out). */
function cCode(g: GeneratedFunctions, o: CodeOptions): GeneratedFile[] {
  const N = o.name;
  // sgn x as a double, 0 at 0 (math.h has none)
  const syntax = zeroBased((fn, a) =>
    fn === 'sign' ? `(double)(((${a}) > 0) - ((${a}) < 0))` : `${fn}(${a})`,
  );
  const np = g.params.length;
  const all = units(g, o.functions);
  const proto = (u: Unit) =>
    `${u.check ? 'int' : 'void'} ${N}_${u.name}(${[...u.args.map((a) => `const double *${a}`), ...u.outs.map((x) => `double *${x.name}`)].join(', ')})`;
  const decls = [
    `extern const int ${N}_n;`,
    `extern const int ${N}_np;`,
    `extern const char *const ${N}_param_names[];`,
    ...all.map((u) => `/* ${u.doc} */\n${proto(u)};`),
  ];
  const defs = [
    `const int ${N}_n = ${g.n};`,
    `const int ${N}_np = ${np};`,
    `const char *const ${N}_param_names[] = {${np > 0 ? g.params.map((s) => `"${s}"`).join(', ') : '0'}};`,
  ];
  for (const u of all) {
    const { temps, results, checks } = unitLines(u, syntax);
    const text = [...temps.map((t) => t[1]), ...results, ...checks].join(' ');
    const unused = u.args.filter((a) => !new RegExp(`\\b${a}\\[`).test(text));
    defs.push(
      [
        `${proto(u)}`,
        '{',
        ...[...unused, ...(results.length === 0 ? u.outs.map((x) => x.name) : [])].map(
          (a) => `  (void)${a};`,
        ),
        ...temps.map(([t, e]) => `  const double ${t} = ${e};`),
        ...results.map((e, k) => {
          const { out, index } = outputOf(u, k);
          return `  ${out.name}[${index}] = ${e};`;
        }),
        ...(u.check ? cCheck(u, checks) : []),
        '}',
      ].join('\n'),
    );
  }
  const head = header(g, o, ' *').replace(/^ \*/, '/*');
  const top = `${head}\n */`;
  const guard = `${N.toUpperCase()}_DYNAMICS_H`;
  if (o.split) {
    return [
      {
        name: `${N}.h`,
        content: `${top}\n#ifndef ${guard}\n#define ${guard}\n#ifdef __cplusplus\nextern "C" {\n#endif\n\n${decls.join('\n')}\n\n#ifdef __cplusplus\n}\n#endif\n#endif\n`,
      },
      {
        name: `${N}.c`,
        content: `${top}\n#include <math.h>\n#include "${N}.h"\n\n${defs.join('\n\n')}\n`,
      },
    ];
  }
  return [
    {
      name: `${N}.c`,
      content: `${top}\n#include <math.h>\n\n${decls.join('\n')}\n\n${defs.join('\n\n')}\n`,
    },
  ];
}

/**
 * A unit's pivot check (frame-functions.ts): 0 when the smallest pivot is above SINGULAR_PIVOT
 * of the largest; else −1, and the outputs NaN rather than a matrix of garbage.
 */
export function cCheck(u: Unit, checks: readonly string[], scalar = 'double'): string[] {
  const m = checks.length;
  const S = (x: string) => (scalar === 'double' ? x : `S(${x})`);
  return [
    '  {',
    `    const ${scalar} piv[${m}] = {${checks.join(', ')}};`,
    `    ${scalar} lo = piv[0], hi = ${S('0.0')};`,
    '    int k;',
    `    for (k = 0; k < ${m}; k++) {`,
    '      if (piv[k] < lo) lo = piv[k];',
    '      if (piv[k] > hi) hi = piv[k];',
    '      if (-piv[k] > hi) hi = -piv[k];',
    '    }',
    `    /* ${u.check!.message.replace('%g', 'lo').replace(/\*\//g, '* /')} */`,
    `    if (!(lo > ${S(literal(SINGULAR_PIVOT))} * hi)) {`,
    ...u.outs.map(
      (x) => `      for (k = 0; k < ${x.roots.length}; k++) ${x.name}[k] = ${S('NAN')};`,
    ),
    '      return -1;',
    '    }',
    '  }',
    '  return 0;',
  ];
}

export const c: LanguageBackend = { files: cCode };
