/** The JavaScript backend: an ES module on Float64Arrays, with its .d.ts. */
import type { Syntax } from '../straight-line';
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
} from './backend';

/** JavaScript expressions: q[i], Math.sin(x) (the JS module and the simulation's recursion). */
export const JS_SYNTAX: Syntax = zeroBased((fn, a) => `Math.${fn}(${a})`);

/** JavaScript: an ES module on Float64Arrays (any array-like in), and its .d.ts. */
function jsCode(g: GeneratedFunctions, o: CodeOptions): GeneratedFile[] {
  const syntax = JS_SYNTAX;
  const n = g.n;
  const head = header(g, o, ' *').replace(/^ \*/, '/**');
  const js = [
    `${head}\n */`,
    `export const N = ${n};`,
    `export const PARAM_NAMES = Object.freeze([${g.params.map((s) => `'${s}'`).join(', ')}]);`,
    ...(g.grouping
      ? [
          `export const ROBOT_PARAM_NAMES = Object.freeze([${g.robot.params.map((s) => `'${s}'`).join(', ')}]);`,
        ]
      : []),
  ];
  const dts = [
    `${head}\n */`,
    `export declare const N: ${n};`,
    'export declare const PARAM_NAMES: readonly string[];',
    ...(g.grouping ? ['export declare const ROBOT_PARAM_NAMES: readonly string[];'] : []),
  ];
  for (const u of units(g, o.functions)) {
    const { temps, results, checks } = unitLines(u, syntax);
    const args = [
      ...u.args.map((a) => (a === 'p' ? 'p = []' : a)),
      ...u.outs.map((x) => `${x.name} = new Float64Array(${x.roots.length})`),
    ];
    // one output: it; several (the derivatives): an object of them by name
    const names = u.outs.map((x) => x.name);
    const ret = names.length === 1 ? names[0]! : `{ ${names.join(', ')} }`;
    js.push(
      '',
      `/** ${u.doc} */`,
      `export function ${u.name}(${args.join(', ')}) {`,
      ...temps.map(([t, e]) => `  const ${t} = ${e};`),
      ...results.map((e, k) => {
        const { out, index } = outputOf(u, k);
        return `  ${out.name}[${index}] = ${e};`;
      }),
      // a unit's pivot check (frame-functions.ts): a RangeError saying why
      ...(u.check
        ? [
            `  const piv = [${checks.join(', ')}];`,
            '  const lo = Math.min(...piv);',
            `  if (!(lo > ${literal(SINGULAR_PIVOT)} * Math.max(...piv.map(Math.abs))))`,
            `    throw new RangeError(${u.check.message
              .split('%g')
              .map((x) => JSON.stringify(x))
              .join(' + Number(lo.toPrecision(3)) + ')});`,
          ]
        : []),
      `  return ${ret};`,
      '}',
    );
    const retType =
      names.length === 1
        ? 'Float64Array'
        : `{ ${names.map((x) => `${x}: Float64Array`).join('; ')} }`;
    dts.push(
      `/** ${u.doc} */`,
      `export declare function ${u.name}(${[...u.args.map((a) => (a === 'p' ? 'p?: ArrayLike<number>' : `${a}: ArrayLike<number>`)), ...names.map((x) => `${x}?: Float64Array`)].join(', ')}): ${retType};`,
    );
  }
  return [
    { name: `${o.name}.js`, content: js.join('\n') + '\n' },
    { name: `${o.name}.d.ts`, content: dts.join('\n') + '\n' },
  ];
}

export const js: LanguageBackend = { files: jsCode };
