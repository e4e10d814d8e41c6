/**
 * What a user pays before the first call (issue 32 part 4): gcc -O2 on the generated C of a
 * 29-joint humanoid (the Unitree G1, fixed base, every function: `codegen --lang c --functions
 * all`), and g++ -O2 on the C++ header with tau, fd and fd_derivatives instantiated on double.
 * The target is every function in 30 s; a large function is written in parts
 * (src/codegen/lang/parts.ts), so the figure also gives how the parts stand against one
 * function body (`--whole`: the same code with parts off, for comparison; minutes).
 *
 *   npx tsx bench/compile-time.ts [--whole]   (also part of npm run bench)
 */
import { spawnSync } from 'node:child_process';
import { mkdtempSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { FRAME_FUNCTION_NAMES } from '../src/codegen/frame-functions';
import { FUNCTION_NAMES } from '../src/codegen/functions';
import { generateCode } from '../src/codegen/generate';
import { parseRobotOrThrow } from '../src/robot/parse';
import { importUrdf } from '../src/urdf/urdf-import';

const TARGET_S = 30;

/** Seconds of `cmd args` in `cwd`, or why it failed. */
function timed(cmd: string, args: string[], cwd: string): number | string {
  const t = performance.now();
  const r = spawnSync(cmd, args, { cwd, encoding: 'utf8', maxBuffer: 1 << 26 });
  if (r.status !== 0) return `${cmd} failed: ${(r.stderr || String(r.error)).slice(0, 200)}`;
  return (performance.now() - t) / 1000;
}

export function compileTimes(urdfDir: string, whole = false): string[] {
  const model = parseRobotOrThrow(
    importUrdf(readFileSync(join(urdfDir, 'g1_29dof.urdf'), 'utf8')).doc,
  );
  const dir = mkdtempSync(join(tmpdir(), 'dynagen-bench-compile-'));
  const lines = [
    `compile time: the 29-joint Unitree G1 (fixed base), gcc/g++ -O2 (target: every function <= ${TARGET_S} s)`,
  ];
  try {
    const variants = whole
      ? ([
          ['in parts', undefined],
          ['whole (parts off)', { from: Infinity, size: 1 }],
        ] as const)
      : ([['in parts', undefined]] as const);
    for (const [label, parts] of variants) {
      const c = generateCode(model, {
        lang: 'c',
        name: 'g1',
        version: 'bench',
        functions: [...FUNCTION_NAMES, ...FRAME_FUNCTION_NAMES],
        ...(parts ? { parts } : {}),
      }).files[0]!;
      writeFileSync(join(dir, 'g1.c'), c.content);
      const s = timed('gcc', ['-O2', '-c', 'g1.c', '-o', 'g1.o'], dir);
      const mb = (c.content.length / 1e6).toFixed(1);
      lines.push(
        typeof s === 'string'
          ? `  C, every function (${mb} MB), ${label}: ${s}`
          : `  C, every function (${mb} MB), ${label}: ${s.toFixed(1)} s (${s <= TARGET_S ? 'meets' : 'MISSES'})`,
      );
    }
    const hpp = generateCode(model, {
      lang: 'cpp',
      name: 'g1',
      version: 'bench',
      functions: ['tau', 'fd', 'dfd'],
    }).files[0]!;
    writeFileSync(join(dir, 'g1.hpp'), hpp.content);
    writeFileSync(
      join(dir, 'use.cpp'),
      `#include "g1.hpp"
template void g1::tau<double>(const double *, const double *, const double *, const double *, double *);
template void g1::fd<double>(const double *, const double *, const double *, const double *, double *);
template void g1::fd_derivatives<double>(const double *, const double *, const double *, const double *, double *, double *, double *);
`,
    );
    const s = timed('g++', ['-std=c++17', '-O2', '-c', 'use.cpp', '-o', 'use.o'], dir);
    lines.push(
      typeof s === 'string'
        ? `  C++ header, tau, fd and fd_derivatives on double: ${s}`
        : `  C++ header, tau, fd and fd_derivatives on double: ${s.toFixed(1)} s (${s <= TARGET_S ? 'meets' : 'MISSES'})`,
    );
  } finally {
    rmSync(dir, { recursive: true, force: true });
  }
  return lines;
}

if (process.argv[1] === fileURLToPath(import.meta.url))
  for (const line of compileTimes(
    join(import.meta.dirname, '..', 'tests', 'fixtures', 'urdf'),
    process.argv.includes('--whole'),
  ))
    console.log(line);
