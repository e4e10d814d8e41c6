/**
 * The refactoring guard of issue 21 (one multibody core): a SHA-256 of everything the
 * command line prints for every example and every fixture URDF, so that moving the
 * algorithms into one core can be checked to change no output.
 *
 *   npx tsx scripts/output-hashes.ts            prints the hashes as JSON
 *   npx tsx scripts/output-hashes.ts --write    writes them to scripts/output-hashes.json
 *   npx tsx scripts/output-hashes.ts --check    compares with that file, exits 1 on a change
 *
 * Per robot: derive (text, json, latex), eval at fixed states (the closed form, the
 * generated recursion and the numeric Newton-Euler), codegen in each language with every
 * function (standard, grouped and base parameters, where the robot allows them), the
 * operation counts, and identify (text). A command that fails is hashed by its message, so
 * a robot that stops (or starts) working shows as a change too. Runs in process, reading
 * only files of this repository.
 */
import { createHash } from 'node:crypto';
import { mkdtempSync, readdirSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { run } from '../src/cli/main';

const ROOT = join(import.meta.dirname, '..');
const EXAMPLES = join(ROOT, 'examples');
const URDF = join(ROOT, 'tests/fixtures/urdf');
const FILE = join(ROOT, 'scripts/output-hashes.json');

function runCli(argv: string[]): { status: number; out: string; err: string } {
  let out = '';
  let err = '';
  const status = run(argv, { out: (s) => (out += s), err: (s) => (err += s) });
  return { status, out, err };
}

/** Where the robot files of this run are: messages name them, so they are hashed as <tmp>. */
let scratch = '';

/**
 * Everything a command gives: its status, standard output and standard error, with the
 * paths of this checkout and of the scratch directory written as placeholders (messages
 * name the file).
 */
function cli(argv: string[]): string {
  const { status, out, err } = runCli(argv);
  return `${status}\n${out}\n${err}`.replaceAll(scratch, '<tmp>').replaceAll(ROOT, '<root>');
}

/** The chain of a fixture that is a tree (the Panda with its fingers): its arm. */
const TIPS: Record<string, string> = { 'panda.urdf': 'panda_link7' };

const sha = (s: string) => createHash('sha256').update(s).digest('hex').slice(0, 16);

/** Three seeded states for a robot of n joints (the same every run). */
function states(n: number): string {
  let x = 12345;
  const r = () => ((x = (x * 1103515245 + 12345) % 2147483648) / 2147483648) * 2 - 1;
  const v = () => Array.from({ length: n }, () => Number(r().toFixed(6)));
  return JSON.stringify({ states: [0, 1, 2].map(() => ({ q: v(), qd: v(), qdd: v() })) });
}

function hashesOf(robotFile: string, n: number, dir: string): Record<string, string> {
  const out: Record<string, string> = {};
  const statesFile = join(dir, 'states.json');
  writeFileSync(statesFile, states(n));
  for (const format of ['text', 'json', 'latex'])
    out[`derive ${format}`] = sha(cli(['derive', robotFile, '--format', format]));
  for (const method of ['symbolic', 'recursion', 'newton-euler'])
    out[`eval ${method}`] = sha(cli(['eval', robotFile, statesFile, '--method', method]));
  for (const lang of ['c', 'python', 'matlab', 'js'])
    for (const params of ['standard', 'grouped', 'base'])
      out[`codegen ${lang} ${params}`] = sha(
        cli([
          'codegen',
          robotFile,
          '--lang',
          lang,
          '--functions',
          'tau,M,G,Cqd,C,fd',
          '--params',
          params,
        ]),
      );
  out['codegen count'] = sha(cli(['codegen', robotFile, '--lang', 'c', '--count']));
  out['identify'] = sha(cli(['identify', robotFile]));
  return out;
}

function allHashes(): Record<string, Record<string, string>> {
  const dir = mkdtempSync(join(tmpdir(), 'dynagen-hashes-'));
  scratch = dir;
  const result: Record<string, Record<string, string>> = {};
  try {
    for (const f of readdirSync(EXAMPLES)
      .filter((x) => x.endsWith('.json'))
      .sort()) {
      const path = join(EXAMPLES, f);
      const n = (JSON.parse(readFileSync(path, 'utf8')) as { links: unknown[] }).links.length;
      result[`examples/${f}`] = hashesOf(path, n, dir);
    }
    const imports: [string, string, string[]][] = readdirSync(URDF)
      .filter((x) => x.endsWith('.urdf'))
      .sort()
      .map((f) => [f, f, TIPS[f] ? ['--tip', TIPS[f]] : []]);
    // the trees imported whole (issue 21)
    for (const f of Object.keys(TIPS)) imports.push([`${f} (whole tree)`, f, []]);
    for (const [label, f, args] of imports) {
      const imported = runCli(['import', join(URDF, f), ...args]);
      const path = join(dir, `${label.replace(/\W+/g, '-')}.json`);
      writeFileSync(path, imported.out);
      const n = (JSON.parse(imported.out) as { links: unknown[] }).links.length;
      result[`tests/fixtures/urdf/${label}`] = {
        import: sha(
          `${imported.status}\n${imported.out}\n${imported.err}`.replaceAll(ROOT, '<root>'),
        ),
        ...hashesOf(path, n, dir),
      };
    }
  } finally {
    rmSync(dir, { recursive: true, force: true });
  }
  return result;
}

const mode = process.argv[2];
const now = allHashes();
if (mode === '--write') {
  writeFileSync(FILE, JSON.stringify(now, null, 2) + '\n');
  console.log(`wrote ${FILE}`);
} else if (mode === '--check') {
  const before = JSON.parse(readFileSync(FILE, 'utf8')) as Record<string, Record<string, string>>;
  const changed: string[] = [];
  for (const robot of new Set([...Object.keys(before), ...Object.keys(now)]))
    for (const what of new Set([
      ...Object.keys(before[robot] ?? {}),
      ...Object.keys(now[robot] ?? {}),
    ]))
      if (before[robot]?.[what] !== now[robot]?.[what]) changed.push(`${robot}: ${what}`);
  if (changed.length > 0) {
    console.log(`${changed.length} outputs changed:\n  ${changed.join('\n  ')}`);
    process.exit(1);
  }
  console.log('every output is unchanged');
} else console.log(JSON.stringify(now, null, 1));
