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
import { bodyStatements, partBody, partMacro, splitBody, STACK_SLOTS, type Parts } from './parts';

/** What the caller must not do (parts.ts's bodyStatements writes each output when it is made). */
export const OVERLAP =
  'Each output is written as soon as it is computed: output arrays must not overlap the inputs.';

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
  let heap = false;
  let split = false;
  for (const u of all) {
    const { temps, results, checks } = unitLines(u, syntax);
    // a large function in parts (parts.ts), a Λ with its pivot check whole
    const statements = bodyStatements(temps, results);
    const parts = u.check ? undefined : splitBody(statements, o.parts?.from, o.parts?.size);
    if (parts) {
      split = true;
      const stack = o.parts?.stack ?? STACK_SLOTS;
      heap ||= parts.slots > stack;
      defs.push(...cParts(N, u, parts, proto(u), stack));
      continue;
    }
    const text = [...temps.map((t) => t[1]), ...results, ...checks].join(' ');
    const unused = u.args.filter((a) => !new RegExp(`\\b${a}\\[`).test(text));
    defs.push(
      [
        `${proto(u)}`,
        '{',
        ...[...unused, ...(results.length === 0 ? u.outs.map((x) => x.name) : [])].map(
          (a) => `  (void)${a};`,
        ),
        ...statements.map((st) => {
          if (st.defines) return `  const double ${st.defines} = ${st.expression};`;
          const { out, index } = outputOf(u, st.index);
          return `  ${out.name}[${index}] = ${st.expression};`;
        }),
        ...(u.check ? cCheck(u, checks) : []),
        '}',
      ].join('\n'),
    );
  }
  const head = header(g, o, ' *').replace(/^ \*/, '/*');
  const top = `${head}\n * ${OVERLAP}\n */`;
  const includes = `#include <math.h>${heap ? '\n#include <stdlib.h>' : ''}${split ? `\n\n${partMacro(N, 'static ').join('\n')}` : ''}`;
  const guard = `${N.toUpperCase()}_DYNAMICS_H`;
  if (o.split) {
    return [
      {
        name: `${N}.h`,
        content: `${top}\n#ifndef ${guard}\n#define ${guard}\n#ifdef __cplusplus\nextern "C" {\n#endif\n\n${decls.join('\n')}\n\n#ifdef __cplusplus\n}\n#endif\n#endif\n`,
      },
      {
        name: `${N}.c`,
        content: `${top}\n${includes}\n#include "${N}.h"\n\n${defs.join('\n\n')}\n`,
      },
    ];
  }
  return [
    {
      name: `${N}.c`,
      content: `${top}\n${includes}\n\n${decls.join('\n')}\n\n${defs.join('\n\n')}\n`,
    },
  ];
}

/**
 * A large unit as its parts (parts.ts) and the function that runs them in order over one
 * workspace: the temporaries that cross from a part to a later one.
 */
function cParts(N: string, u: Unit, p: Parts, proto: string, stack: number): string[] {
  const names = [...u.args, ...u.outs.map((x) => x.name)];
  const params = [
    ...u.args.map((a) => `const double *${a}`),
    ...u.outs.map((x) => `double *${x.name}`),
    'double *scratch',
  ].join(', ');
  const partName = (k: number) => `${N}_${u.name}_part${k}`;
  const defs = p.parts.map((part, k) =>
    [
      `${N.toUpperCase()}_PART void ${partName(k)}(${params})`,
      '{',
      ...partBody(u, part, 'double'),
      '}',
    ].join('\n'),
  );
  const slots = Math.max(1, p.slots);
  const heap = slots > stack;
  const calls = p.parts.map((_, k) => `  ${partName(k)}(${[...names, 'scratch'].join(', ')});`);
  const body = heap
    ? [
        `  double *scratch = (double *)malloc(${slots} * sizeof(double));`,
        '  int k;',
        '  if (!scratch) {',
        ...u.outs.map((x) => `    for (k = 0; k < ${x.roots.length}; k++) ${x.name}[k] = NAN;`),
        '    return;',
        '  }',
        ...calls,
        '  free(scratch);',
      ]
    : [`  double scratch[${slots}];`, ...calls];
  return [...defs, [proto, '{', ...body, '}'].join('\n')];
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
