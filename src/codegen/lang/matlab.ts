/** The MATLAB/Octave backend: one function file each, column vectors. */
import { straightLine, type Syntax } from '../straight-line';
import type { GeneratedFunctions } from '../functions';
import {
  header,
  literal,
  outputOf,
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
  const n = g.n;
  const head = header(g, o, '%');
  const files: GeneratedFile[] = units(g, o.functions).map((u) => {
    const { temps, results } = straightLine(u.roots, syntax);
    const assign = results.map((e, k) => {
      const { out, index } = outputOf(u, k);
      return out.matrix
        ? `${out.name}(${Math.floor(index / n) + 1},${(index % n) + 1}) = ${e};`
        : `${out.name}(${index + 1}) = ${e};`;
    });
    const names = u.outs.map((x) => x.name);
    return {
      name: `${o.name}_${u.name}.m`,
      content: [
        `function ${names.length === 1 ? names[0] : `[${names.join(', ')}]`} = ${o.name}_${u.name}(${u.args.join(', ')})`,
        `% ${o.name}_${u.name}: ${u.doc}`,
        head,
        ...temps.map(([t, e]) => `${t} = ${e};`),
        ...u.outs.map((x) =>
          x.matrix ? `${x.name} = zeros(${n}, ${n});` : `${x.name} = zeros(${x.roots.length}, 1);`,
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
