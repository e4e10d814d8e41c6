/**
 * Generated functions run for real in every language against the JavaScript (the closed
 * chain's and the contacts' code tests): one harness per language that reads states from
 * standard input (or a file, for Octave), calls each function and prints every output, and the
 * five `it`s that build, run and compare them to 1e-12.
 */
import { spawnSync } from 'node:child_process';
import { mkdirSync, writeFileSync } from 'node:fs';
import { join } from 'node:path';
import { expect, it } from 'vitest';
import type { Language } from '../../src/codegen/languages';
import { relativeError } from './compare';
import { buildStrictC } from './strict-c';

export interface HarnessCall {
  readonly fn: string;
  readonly args: readonly string[];
  /** each output's name and length */
  readonly outs: readonly (readonly [string, number])[];
}

export interface Harness {
  /** the generated code's name (NAME_fn in C, NAME::fn in C++, module NAME) */
  readonly id: string;
  /** the inputs one line of a state holds, in order, with their lengths */
  readonly inputs: readonly (readonly [string, number])[];
  readonly calls: readonly HarnessCall[];
  /** the parameters p */
  readonly p: readonly number[];
}

const literal = (p: readonly number[]) => p.map((x) => x.toPrecision(17));

/** The states as lines of numbers, each its inputs one after the other. */
export const stdinOf = (h: Harness, states: readonly Record<string, readonly number[]>[]) =>
  states.map((s) => h.inputs.flatMap(([name]) => s[name]!).join(' ')).join('\n') + '\n';

function cHarness(h: Harness, cpp: boolean): string {
  const call = (x: HarnessCall) => {
    const f = cpp ? `${h.id}::${x.fn}<double>` : `${h.id}_${x.fn}`;
    return [
      `    { double ${x.outs.map(([o, size]) => `${o}[${size}]`).join(', ')};`,
      `      ${f}(${[...x.args, 'p', ...x.outs.map(([o]) => o)].join(', ')});`,
      ...x.outs.map(
        ([o, size]) => `      for (i = 0; i < ${size}; i++) printf("%.17g ", ${o}[i]);`,
      ),
      '    }',
    ].join('\n');
  };
  return `#include <stdio.h>
#include "${h.id}.${cpp ? 'hpp' : 'h'}"
int main(void) {
  double ${h.inputs.map(([name, size]) => `${name}[${size}]`).join(', ')}, p[${Math.max(1, h.p.length)}] = {${literal(h.p).join(', ') || '0'}};
  int i;
  for (;;) {
${h.inputs
  .map(
    ([name, size], k) =>
      `    for (i = 0; i < ${size}; i++) if (scanf("%lf", &${name}[i]) != 1) return ${k === 0 ? 0 : 1};`,
  )
  .join('\n')}
${h.calls.map(call).join('\n')}
    printf("\\n");
  }
}
`;
}

function pyHarness(h: Harness, casadi: boolean): string {
  let at = 0;
  const slices = h.inputs.map(([name, size]) => {
    const s = `"${name}": v[${at}:${at + size}]`;
    at += size;
    return s;
  });
  return [
    'import sys, json',
    ...(casadi ? ['import casadi as ca'] : []),
    `import ${h.id} as r`,
    `p = [${literal(h.p).join(', ')}]`,
    'def flat(x):',
    casadi
      ? '    return [float(v) for v in ca.DM(x).full().flatten()]'
      : '    return [v for row in x for v in row] if x and isinstance(x[0], list) else list(x)',
    'out = []',
    'for line in sys.stdin.read().split("\\n"):',
    '    v = [float(x) for x in line.split()]',
    '    if not v: continue',
    `    s = {${slices.join(', ')}}`,
    ...h.calls.flatMap((x) => [
      `    res = r.${x.fn}(${[...x.args.map((a) => `s["${a}"]`), 'p'].join(', ')})`,
      `    for part in (${x.outs.length === 1 ? '(res,)' : 'res'}): out.extend(flat(part))`,
    ]),
    'print(json.dumps(out))',
  ].join('\n');
}

function octaveScript(h: Harness): string {
  let at = 1;
  const slices = h.inputs.map(([name, size]) => {
    const s = `${name} = v(${at}:${at + size - 1});`;
    at += size;
    return s;
  });
  return [
    `p = [${literal(h.p).join('; ')}];`,
    'f = fopen("input.txt"); out = [];',
    'while true',
    '  l = fgetl(f); if ~ischar(l) || isempty(l), break; end',
    "  v = str2num(l)';",
    `  ${slices.join(' ')}`,
    ...h.calls.map((x) => {
      // (named apart: an output must not overwrite an input of the same name)
      const outs = x.outs.map(([o]) => `o_${o}`);
      return `  [${outs.join(', ')}] = ${h.id}_${x.fn}(${[...x.args, 'p'].join(', ')}); for m = {${outs.join(', ')}}, x = m{1}'; out = [out; x(:)]; end`;
    }),
    'end',
    'printf("%.17g ", out);',
  ].join('\n');
}

/**
 * The five languages' `it`s: C (gcc -Werror), C++ (templates on double), Python, CasADi and
 * Octave (these two where installed, and always on CI), each equal to `expected` to 1e-12.
 */
export function itRunsInEveryLanguage(
  h: Harness,
  dir: string,
  files: (lang: Language) => readonly { name: string; content: string }[],
  input: string,
  expected: () => Promise<number[]>,
): void {
  const has = (cmd: string, ...args: string[]) => spawnSync(cmd, args).status === 0;
  const python = process.env.DYNAGEN_PYTHON ?? 'python3';
  const write = (sub: string, lang: Language) => {
    const d = join(dir, `${sub}-${h.id}`);
    mkdirSync(d, { recursive: true });
    for (const f of files(lang)) writeFileSync(join(d, f.name), f.content);
    return d;
  };
  const numbers = (stdout: string) => stdout.trim().split(/\s+/).map(Number);
  it('C (gcc -Wall -Wextra -pedantic -Werror) equals the JavaScript to 1e-12', async () => {
    const d = write('c', 'c');
    writeFileSync(join(d, 'main.c'), cHarness(h, false));
    expect(buildStrictC(d, `${h.id}.c`)).toBe('');
    const run = spawnSync(join(d, 'run'), { input, encoding: 'utf8' });
    expect(run.status).toBe(0);
    expect(relativeError(numbers(run.stdout), await expected())).toBeLessThan(1e-12);
  });
  it('C++ (templates on double, -Wall -Wextra -Werror) equals the JavaScript to 1e-12', async () => {
    const d = write('cpp', 'cpp');
    writeFileSync(join(d, 'main.cpp'), cHarness(h, true));
    const cc = spawnSync(
      'g++',
      ['-std=c++17', '-O1', '-Wall', '-Wextra', '-Werror', '-o', 'run', 'main.cpp'],
      { cwd: d, encoding: 'utf8' },
    );
    expect(cc.stderr).toBe('');
    const run = spawnSync(join(d, 'run'), { input, encoding: 'utf8' });
    expect(run.status).toBe(0);
    expect(relativeError(numbers(run.stdout), await expected())).toBeLessThan(1e-12);
  });
  it('Python equals the JavaScript to 1e-12', async () => {
    const d = write('py', 'python');
    writeFileSync(join(d, 'run.py'), pyHarness(h, false));
    const run = spawnSync('python3', ['run.py'], { cwd: d, input, encoding: 'utf8' });
    expect(run.stderr).toBe('');
    expect(relativeError(JSON.parse(run.stdout), await expected())).toBeLessThan(1e-12);
  });
  const hasCasadi = spawnSync(python, ['-c', 'import casadi']).status === 0;
  it.skipIf(!hasCasadi && !process.env.CI)('CasADi equals the JavaScript to 1e-12', async () => {
    const d = write('casadi', 'casadi');
    writeFileSync(join(d, 'run.py'), pyHarness(h, true));
    const run = spawnSync(python, ['run.py'], { cwd: d, input, encoding: 'utf8' });
    expect(run.stderr).toBe('');
    expect(relativeError(JSON.parse(run.stdout), await expected())).toBeLessThan(1e-12);
  });
  it.skipIf(!has('octave', '--version') && !process.env.CI)(
    'Octave equals the JavaScript to 1e-12',
    async () => {
      const d = write('m', 'matlab');
      writeFileSync(join(d, 'input.txt'), input);
      writeFileSync(join(d, 'harness.m'), octaveScript(h));
      const run = spawnSync('octave', ['--no-gui', '--quiet', 'harness.m'], {
        cwd: d,
        encoding: 'utf8',
      });
      expect(run.status, run.stderr).toBe(0);
      expect(relativeError(numbers(run.stdout), await expected())).toBeLessThan(1e-12);
    },
  );
}
