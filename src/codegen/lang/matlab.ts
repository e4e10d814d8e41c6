/** The MATLAB/Octave backend: one function file each, column vectors. */
import type { Syntax } from '../straight-line';
import type { GeneratedFunctions } from '../functions';
import { SINGULAR_PIVOT } from '../frame-functions';
import {
  header,
  literal,
  outputOf,
  unitLines,
  units,
  type CodeOptions,
  type GeneratedFile,
  type LanguageBackend,
} from './backend';

/** MATLAB/Octave: one function file each, column vectors in and out. */
function matlabCode(g: GeneratedFunctions, o: CodeOptions): GeneratedFile[] {
  const syntax: Syntax = {
    input: (a, i) => `${a}(${i + 1})`,
    constant: literal,
    call: (fn, a) => `${fn}(${a})`,
    temp: (k) => `t${k}`,
  };
  const head = header(g, o, '%');
  const files: GeneratedFile[] = units(g, o.functions).map((u) => {
    const { temps, results, checks } = unitLines(u, syntax);
    const assign = results.map((e, k) => {
      const { out, index } = outputOf(u, k);
      return out.matrix
        ? `${out.name}(${Math.floor(index / out.cols) + 1},${(index % out.cols) + 1}) = ${e};`
        : `${out.name}(${index + 1}) = ${e};`;
    });
    // a unit's pivot check (frame-functions.ts): an error saying why, with the smallest pivot
    const check = u.check
      ? [
          `pv = [${checks.join(', ')}];`,
          `if ~(min(pv) > ${literal(SINGULAR_PIVOT)} * max(abs(pv)))`,
          `  error('dynagen:singular', '${u.check.message.replace(/'/g, "''")}', min(pv));`,
          'end',
        ]
      : [];
    const names = u.outs.map((x) => x.name);
    return {
      name: `${o.name}_${u.name}.m`,
      content: [
        `function ${names.length === 1 ? names[0] : `[${names.join(', ')}]`} = ${o.name}_${u.name}(${u.args.join(', ')})`,
        `% ${o.name}_${u.name}: ${u.doc}`,
        head,
        ...temps.map(([t, e]) => `${t} = ${e};`),
        ...check,
        ...u.outs.map((x) =>
          x.matrix
            ? `${x.name} = zeros(${x.rows}, ${x.cols});`
            : `${x.name} = zeros(${x.roots.length}, 1);`,
        ),
        ...assign,
        'end',
        '',
      ].join('\n'),
    };
  });
  files.push({
    name: `${o.name}_param_names.m`,
    content: [
      `function names = ${o.name}_param_names()`,
      `% ${o.name}_param_names: the order of the parameter vector p`,
      head,
      `names = {${g.params.map((s) => `'${s}'`).join(', ')}};`,
      'end',
      '',
    ].join('\n'),
  });
  return files;
}

export const matlab: LanguageBackend = { files: matlabCode };
