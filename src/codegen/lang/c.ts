/** The C backend: C99, also valid C++ (languages.ts's interface). */
import { straightLine } from '../straight-line';
import type { GeneratedFunctions } from '../functions';
import {
  header,
  outputOf,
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
    `void ${N}_${u.name}(${[...u.args.map((a) => `const double *${a}`), ...u.outs.map((x) => `double *${x.name}`)].join(', ')})`;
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
    const { temps, results } = straightLine(u.roots, syntax);
    const text = [...temps.map((t) => t[1]), ...results].join(' ');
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

export const c: LanguageBackend = { files: cCode };
