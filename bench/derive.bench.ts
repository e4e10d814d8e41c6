/**
 * npm run bench: the command's wall time as a user runs it (bench/startup.ts), derivation
 * times, peak memory and result sizes for the cases of the symbolic-core issue, and the
 * compiled forward-dynamics rate. Each case runs in its own
 * Node process (so its peak memory is its own); times exclude Node's start-up.
 *
 *   npm run bench               all cases
 *   npm run bench -- --case X   one case, as JSON (used by the parent)
 */
import { execFileSync } from 'node:child_process';
import { mkdtempSync, readFileSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import type * as cliModule from '../src/cli/main';
import { tuneV8ForOneCommand } from '../src/cli/v8-tuning';
import { fileURLToPath, pathToFileURL } from 'node:url';
import { derive, derivationSize, type Method } from '../src/dynamics/derive';
import { buildReport } from '../src/dynamics/report';
import { instantiate } from '../src/numeric/compiled-dynamics';
import { simulationSpec } from '../src/codegen/simulation-spec';
import { newtonEulerModel } from '../src/numeric/forward-model';
import { numericRobot } from '../src/numeric/numeric-robot';
import { parseRobotOrThrow } from '../src/robot/parse';
import { codegenCounts, codegenRates } from './codegen';
import { derivativeRates } from './derivatives';
import { floatingRates } from './floating';
import { closedChainRates } from './closed-chain';
import { compileTimes } from './compile-time';
import { frameRates } from './frames';
import { designCase, fitCase, identifyCase } from './identify';
import { realRobotLines } from './real-robots';
import { largeRobotCase, largeRobotLines, treeLines } from './trees';
import { measureStartup } from './startup';
import { bundleCli } from './cli-bundle';
import { genericArm } from '../tests/helpers/generic-robots';
import { planarArm } from '../tests/helpers/planar-arm';

const here = fileURLToPath(new URL('.', import.meta.url));
const examples = join(here, '..', 'examples');

interface Case {
  readonly id: string;
  readonly label: string;
  readonly file: string;
  readonly method: Method;
  /** target in ms, or undefined */
  readonly targetMs?: number;
  /** a budget other than the default (dynagen derive --max-terms) */
  readonly maxTerms?: number;
}

const CASES: Case[] = [
  { id: 'planar2r', label: 'planar 2R', file: 'planar-2r.json', method: 'energy' },
  {
    id: 'stanford3',
    label: 'Stanford 3-joint (the paper; 35-41 s on an 80286)',
    file: 'stanford-1988.json',
    method: 'energy',
    targetMs: 20,
  },
  {
    id: 'puma-sym',
    label: 'PUMA 560, fully symbolic, full tensors',
    file: 'puma560-symbolic.json',
    method: 'energy',
    targetMs: 1000,
  },
  {
    id: 'stanford6',
    label: 'Stanford 6-joint, fully symbolic, full tensors',
    file: 'stanford6-symbolic.json',
    method: 'energy',
  },
  {
    id: 'panda7',
    label: '7 joints (Panda-like), fully symbolic, full tensors',
    file: 'panda7-symbolic.json',
    method: 'energy',
    targetMs: 4000,
  },
  {
    id: 'puma-num',
    label: 'PUMA 560 numeric',
    file: 'puma560.json',
    method: 'energy',
    targetMs: 200,
  },
  {
    id: 'ur5',
    label: 'UR5 from its URDF (dynagen import)',
    file: 'ur5.json',
    method: 'energy',
    targetMs: 300,
  },
  {
    id: 'panda',
    label: 'Franka Panda from its URDF (dynagen import)',
    file: 'panda.json',
    method: 'energy',
    targetMs: 1000,
  },
  {
    id: 'generic6',
    label: 'numeric 6R, generic twists and offsets',
    file: 'generic:6',
    method: 'energy',
    targetMs: 300,
  },
  {
    id: 'generic7',
    label: 'numeric 7R, generic twists and offsets (--max-terms 2000000)',
    file: 'generic:7',
    method: 'energy',
    targetMs: 1000,
    maxTerms: 2_000_000,
  },
  {
    id: 'puma-sym-le',
    label: 'Lagrange-Euler route, PUMA 560 fully symbolic',
    file: 'puma560-symbolic.json',
    method: 'lagrange-euler',
    targetMs: 3000,
  },
];

function load(file: string) {
  if (file.startsWith('generic:')) return parseRobotOrThrow(numericGeneric(Number(file.slice(8))));
  return parseRobotOrThrow(JSON.parse(readFileSync(join(examples, file), 'utf8')));
}

function median(xs: number[]): number {
  const s = [...xs].sort((a, b) => a - b);
  return s[Math.floor(s.length / 2)]!;
}

function runCase(c: Case) {
  const model = load(c.file);
  const first = performance.now();
  const options = { method: c.method, ...(c.maxTerms ? { maxTerms: c.maxTerms } : {}) };
  let d = derive(model, options);
  const coldMs = performance.now() - first;
  const times: number[] = [];
  const deadline = performance.now() + 3000;
  for (let k = 0; k < 7 && (k < 2 || performance.now() < deadline); k++) {
    const t = performance.now();
    d = derive(model, options);
    times.push(performance.now() - t);
  }
  const t = performance.now();
  buildReport(d);
  const printMs = performance.now() - t;
  return {
    coldMs,
    medianMs: median(times),
    minMs: Math.min(...times),
    runs: times.length,
    printMs,
    terms: derivationSize(d),
    peakRssMiB: process.resourceUsage().maxRSS / 1024,
  };
}

/**
 * The robots of the whole-command table: example files, and generated generic arms. The
 * issue's targets for the generic numeric arms are their derivation's ("derived in ≤ 0.3 s",
 * the table above); their whole command prints every term of a closed form that size
 * (126 MB of JSON for the 6R) or stops at the term budget (the 7R), and is shown for scale.
 */
const COMMAND_CASES: readonly { id: string; label: string; targetMs?: number; note?: string }[] = [
  { id: 'puma560-symbolic.json', label: 'PUMA 560, fully symbolic', targetMs: 250 },
  { id: 'panda7-symbolic.json', label: '7 joints, fully symbolic', targetMs: 1000 },
  { id: 'ur5.json', label: 'UR5 from its URDF', targetMs: 300 },
  { id: 'ur5-urdf-joints.json', label: 'UR5, URDF joints (--convention urdf)', targetMs: 300 },
  { id: 'panda.json', label: 'Franka Panda from its URDF', targetMs: 1000 },
  { id: 'satellite-arm.json', label: 'satellite with a 3-joint arm, floating base (closed form)' },
  { id: 'solo12-floating.json', label: 'Solo-12 quadruped, floating base (closed form)' },
  {
    id: 'generic:6',
    label: 'numeric 6R, generic twists and offsets',
    note: 'its target, <= 300 ms, is the derivation: see the table above',
  },
  {
    id: 'generic:7',
    label: 'numeric 7R, generic twists and offsets',
    note: 'its target, <= 1000 ms, is the derivation: see the table above',
  },
  { id: 'planar:8', label: 'planar 8R, symbolic (absolute angles)' },
  { id: 'planar:12', label: 'planar 12R, symbolic (absolute angles)', targetMs: 1000 },
  { id: 'planar:20', label: 'planar 20R, symbolic (absolute angles)', targetMs: 5000 },
  { id: 'planar:12:joint', label: 'planar 12R, --coordinates joint (in q)' },
];

/**
 * `dynagen derive FILE --format json` in a fresh process, timed from the call to the last
 * byte written (what the user waits for after Node's start-up): derivation, factoring for
 * display, LaTeX and JSON. Also the printed size. The command is the one the package
 * installs, bundled as lib/cli.js is (bench/cli-bundle.ts: the parent bundles it into
 * DYNAGEN_BENCH_CLI), and V8 is set up as the command's entry sets it (src/cli/v8-tuning.ts).
 */
async function runCommand(id: string) {
  const bundle = process.env.DYNAGEN_BENCH_CLI ?? bundleCli();
  const { run } = (await import(pathToFileURL(bundle).href)) as typeof cliModule;
  tuneV8ForOneCommand(); // as the command's entry does (src/cli/entry.ts)
  let path = join(examples, id);
  const extra: string[] = [];
  if (id.startsWith('generic:') || id.startsWith('planar:')) {
    const [kind, n, coordinates] = id.split(':') as [string, string, string | undefined];
    if (coordinates) extra.push('--coordinates', coordinates);
    path = join(mkdtempSync(join(tmpdir(), 'dynagen-bench-')), 'arm.json');
    const doc = kind === 'generic' ? numericGeneric(Number(n)) : planarArm(Number(n));
    writeFileSync(path, JSON.stringify(doc));
  }
  let chars = 0;
  let err = '';
  const t = performance.now();
  const status = run(['derive', path, '--format', 'json', ...extra], {
    out: (x) => (chars += x.length),
    err: (x) => (err += x),
  });
  return { ms: performance.now() - t, chars, status, err: err.trim() };
}

function runForward(file = 'puma560.json') {
  const model = load(file);
  const d = derive(model);
  const c = instantiate(simulationSpec(model));
  const nr = numericRobot(model);
  const n = d.n;
  const q = Float64Array.from({ length: n }, (_, i) => 0.1 * (i + 1));
  const qd = Float64Array.from({ length: n }, (_, i) => 0.2 - 0.05 * i);
  const tau = new Float64Array(n);
  const qdd = new Float64Array(n);
  /** Evaluations per second over `ms` of calling f. */
  const during = (f: () => void, ms: number) => {
    let count = 0;
    const t0 = performance.now();
    while (performance.now() - t0 < ms) {
      for (let k = 0; k < 50; k++) f();
      count += 50;
    }
    return count / ((performance.now() - t0) / 1000);
  };
  // the JIT needs a while for thousands of terms of straight-line code: the first half
  // second is reported, then 3 s of warm-up, then 2 s measured
  let coldRate = 0;
  const rate = (f: () => void) => {
    coldRate = during(f, 500);
    during(f, 3000);
    return during(f, 2000);
  };
  const compiled = rate(() => c.forward(q, qd, tau, qdd));
  const compiledCold = coldRate;
  // Newton-Euler forward dynamics: C q̇ + G by one RNEA, M by composite rigid bodies, then a Cholesky solve
  const neModel = newtonEulerModel(nr);
  const ne = rate(() => neModel.forward(q, qd, tau, qdd));
  return { compiled, compiledCold, ne, generated: c.generated };
}

/** Time to the first integration step: simulationSpec (derive or recursion) + compile + 10 steps. */
function runSimStart() {
  const robots: [string, Record<string, unknown>][] = [
    ['UR5 (URDF)', JSON.parse(readFileSync(join(examples, 'ur5.json'), 'utf8'))],
    ['Panda (URDF)', JSON.parse(readFileSync(join(examples, 'panda.json'), 'utf8'))],
    ['numeric 6R, generic twists and offsets', numericGeneric(6)],
    ['numeric 7R, generic twists and offsets', numericGeneric(7)],
  ];
  return robots.map(([label, doc]) => {
    const model = parseRobotOrThrow(doc);
    const t0 = performance.now();
    const spec = simulationSpec(model);
    const c = instantiate(spec);
    const n = model.links.length;
    const q = new Float64Array(n);
    const out = new Float64Array(n);
    for (let k = 0; k < 10; k++) c.forward(q, q, q, out);
    return { label, ms: performance.now() - t0, kind: spec.kind ?? 'closed-form' };
  });
}

/** The same fixed integer loop five times: how fast (and how steady) this machine is now. */
function calibration() {
  const times: number[] = [];
  for (let k = 0; k < 5; k++) {
    const t = performance.now();
    let s = 0;
    for (let i = 0; i < 3e8; i++) s += i % 7;
    times.push(performance.now() - t);
    if (s < 0) console.log(s); // keeps the loop from being optimized away
  }
  return { median: median(times), min: Math.min(...times), max: Math.max(...times) };
}

/** genericArm with every symbol replaced by its number. */
function numericGeneric(n: number): Record<string, unknown> {
  const doc = genericArm(n, 'decimal') as { values: Record<string, number>; links: unknown[] };
  const sub = (x: unknown): unknown =>
    typeof x === 'string' && x in doc.values
      ? doc.values[x]
      : Array.isArray(x)
        ? x.map(sub)
        : x && typeof x === 'object'
          ? Object.fromEntries(Object.entries(x).map(([k, v]) => [k, sub(v)]))
          : x;
  return { ...doc, links: doc.links.map(sub), gravity: [0.3, -0.2, -9.81], values: {} };
}

const argv = process.argv.slice(2);
const ci = argv.indexOf('--case');
if (ci >= 0) {
  const id = argv[ci + 1];
  const out =
    id === 'forward'
      ? runForward()
      : id?.startsWith('command:')
        ? await runCommand(id.slice('command:'.length))
        : id === 'simstart'
          ? runSimStart()
          : id === 'forward7'
            ? runForward('panda7-symbolic.json')
            : id?.startsWith('identify:')
              ? identifyCase(examples, id.slice('identify:'.length))
              : id === 'fit'
                ? fitCase(examples)
                : id === 'design'
                  ? designCase(examples)
                  : id === 'large'
                    ? await largeRobotCase(process.env.DYNAGEN_BENCH_CLI ?? bundleCli())
                    : runCase(CASES.find((c) => c.id === id)!);
  process.stdout.write(JSON.stringify(out));
} else {
  const self = fileURLToPath(import.meta.url);
  // the command line as the package bundles it, once for every child (runCommand)
  process.env.DYNAGEN_BENCH_CLI = bundleCli();
  const child = (id: string) =>
    JSON.parse(
      execFileSync(process.execPath, ['--import', 'tsx', self, '--case', id], {
        encoding: 'utf8',
        maxBuffer: 1 << 26,
      }),
    );
  console.log(`dynagen benchmark: Node ${process.version}, ${new Date().toISOString()}`);
  const loop = calibration();
  console.log(
    `machine speed: a fixed loop of 3e8 integer steps takes ${loop.median.toFixed(0)} ms (median of 5; ${loop.min.toFixed(0)}-${loop.max.toFixed(0)}): compare figures across machines by it`,
  );
  console.log('');
  const st = measureStartup(join(here, '..'));
  const sec = (x: number) => `${x.toFixed(2)} s`;
  console.log(
    'the command as a whole process: dynagen derive examples/planar-2r.json (median wall time, start-up and printing included)',
  );
  console.log(
    `  installed package, its bin (what a shell runs):  ${sec(st.bin)}  (target <= 0.3 s: ${st.bin <= 0.3 ? 'meets' : 'MISSES'}; node -e 0 takes ${sec(st.nodeEmpty)})`,
  );
  console.log(
    `  npx dynagen (installed package):                 ${sec(st.npx)}  (npx launching an empty bin takes ${sec(st.npxEmpty)} by itself)`,
  );
  console.log(`  npm run dynagen (sources through tsx):           ${sec(st.npmRun)}`);
  console.log('');
  console.log(
    'derivation of T_0i, D, Christoffel symbols, C, G and tau in canonical form (each case in its own process)',
  );
  const rows: string[][] = [
    [
      'case',
      'route',
      'median ms',
      'min ms',
      'cold ms',
      'print ms',
      'terms',
      'peak RSS MiB',
      'target',
      '',
    ],
  ];
  for (const c of CASES) {
    const r = child(c.id);
    const ok = c.targetMs === undefined ? '' : r.medianMs <= c.targetMs ? 'meets' : 'MISSES';
    rows.push([
      c.label,
      c.method,
      r.medianMs.toFixed(1),
      r.minMs.toFixed(1),
      r.coldMs.toFixed(1),
      r.printMs.toFixed(0),
      String(r.terms),
      r.peakRssMiB.toFixed(0),
      c.targetMs ? `<= ${c.targetMs} ms` : '',
      ok,
    ]);
  }
  const widths = rows[0]!.map((_, k) => Math.max(...rows.map((r) => r[k]!.length)));
  for (const r of rows)
    console.log(
      r.map((x, k) => (k === 0 ? x.padEnd(widths[k]!) : x.padStart(widths[k]!))).join('  '),
    );
  console.log('');
  console.log(
    'the whole command after start-up: dynagen derive FILE --format json, bundled as installed (derivation, factoring, text, LaTeX, JSON; fresh process, first run; median of 5 processes, 3 past a second, their range in parentheses)',
  );
  for (const c of COMMAND_CASES) {
    type Run = { ms: number; chars: number; status: number; err: string };
    // fresh processes (this machine is shared: one run can be 40% off), the median shown
    // with the range: five of a case under a second, three under 5 s, else one (and one of
    // a case that fails)
    const runs: Run[] = [child(`command:${c.id}`) as Run];
    const count = runs[0]!.status !== 0 ? 1 : runs[0]!.ms < 1000 ? 5 : runs[0]!.ms < 5000 ? 3 : 1;
    while (runs.length < count) runs.push(child(`command:${c.id}`) as Run);
    const sorted = [...runs].sort((a, b) => a.ms - b.ms);
    const r = sorted[Math.floor(sorted.length / 2)]!;
    const range =
      runs.length > 1
        ? ` (${(sorted[0]!.ms / 1000).toFixed(2)}-${(sorted[sorted.length - 1]!.ms / 1000).toFixed(2)})`
        : '';
    const what =
      r.status === 0
        ? `${(r.ms / 1000).toFixed(2)} s${range}, ${r.chars.toLocaleString('en')} characters`
        : `exit ${r.status} after ${(r.ms / 1000).toFixed(2)} s: ${r.err.slice(0, 90)}…`;
    const verdict =
      c.targetMs === undefined ? '' : r.status === 0 && r.ms <= c.targetMs ? 'meets' : 'MISSES';
    const target =
      c.targetMs !== undefined
        ? `  (target <= ${c.targetMs} ms: ${verdict})`
        : c.note
          ? `  (${c.note})`
          : '';
    console.log(`  ${c.label.padEnd(40)} ${what}${target}`);
  }
  console.log('');
  const f = child('forward');
  console.log(
    'forward dynamics, PUMA 560 numeric: qdd = D^-1 (tau - C qd - G), compiled as the simulation compiles it',
  );
  console.log(
    `  compiled closed form (${f.generated ? 'generated code' : 'interpreter'}): ${Math.round(f.compiled).toLocaleString('en')} evaluations/s (target >= 200,000: ${f.compiled >= 200000 ? 'meets' : 'MISSES'})`,
  );
  console.log(
    `  numeric Newton-Euler (RNEA, M by composite bodies, Cholesky):  ${Math.round(f.ne).toLocaleString('en')} evaluations/s`,
  );
  console.log(`  ratio compiled / Newton-Euler: ${(f.compiled / f.ne).toFixed(2)}`);
  const f7 = child('forward7');
  console.log(
    'forward dynamics, 7-joint arm (its numbers substituted, as the simulation compiles it)',
  );
  console.log(
    `  compiled closed form: ${Math.round(f7.compiled).toLocaleString('en')} evaluations/s; numeric Newton-Euler: ${Math.round(f7.ne).toLocaleString('en')} evaluations/s; ratio ${(f7.compiled / f7.ne).toFixed(2)}`,
  );
  console.log(
    `  (RK4 at 1 kHz needs 4,000 evaluations/s: ${(f7.compiled / 4000).toFixed(0)}x headroom; in the first 0.5 s, before the JIT has optimized the code: ${Math.round(f7.compiledCold).toLocaleString('en')} evaluations/s)`,
  );
  console.log('');
  console.log(
    'simulation start: equations ready and 10 steps taken (closed form, or the Newton-Euler recursion for generic geometry)',
  );
  for (const r of child('simstart') as { label: string; ms: number; kind: string }[])
    console.log(
      `  ${r.label.padEnd(40)} ${r.ms.toFixed(0).padStart(6)} ms  (${r.kind}; target < 1000 ms: ${r.ms < 1000 ? 'meets' : 'MISSES'})`,
    );
  console.log('');
  for (const line of codegenCounts()) console.log(line);
  console.log('');
  for (const line of codegenRates(examples)) console.log(line);
  console.log('');
  for (const line of derivativeRates(join(here, '..', 'tests', 'fixtures', 'urdf')))
    console.log(line);
  console.log('');
  for (const line of frameRates(join(here, '..', 'tests', 'fixtures', 'urdf'))) console.log(line);
  console.log('');
  for (const line of floatingRates(join(here, '..', 'tests', 'fixtures', 'urdf')))
    console.log(line);
  console.log('');
  for (const line of await closedChainRates(examples)) console.log(line);
  console.log('');
  for (const line of compileTimes(join(here, '..', 'tests', 'fixtures', 'urdf'))) console.log(line);
  console.log('');
  console.log('identification (each in a fresh process)');
  for (const [file, label, target] of [
    ['puma560-symbolic.json', 'PUMA 560, fully symbolic', 1000],
    ['panda7-symbolic.json', '7-joint arm, fully symbolic', 5000],
  ] as const) {
    const r = child(`identify:${file}`) as { base: number; baseMs: number; printMs: number };
    console.log(
      `  ${label.padEnd(28)} ${r.base} base parameters and closed-form Y_b in ${r.baseMs.toFixed(0)} ms (target <= ${target} ms: ${r.baseMs <= target ? 'meets' : 'MISSES'}); printing beta and Y_b (text, LaTeX) ${r.printMs.toFixed(0)} ms more`,
    );
  }
  for (const d of child('design') as ReturnType<typeof designCase>)
    console.log(
      `  designed experiment, ${d.label.padEnd(20)} ${d.ms.toFixed(0)} ms (target <= 10000 ms in the page: ${d.ms <= 10_000 ? 'meets' : 'MISSES'}); condition number ${d.fixed.toFixed(0)} (fixed series) -> ${d.designed.toFixed(0)} (${(d.fixed / d.designed).toFixed(1)}x; target >= 10x: ${d.fixed / d.designed >= 10 ? 'meets' : 'MISSES'}); log det ${d.logDet[0].toFixed(1)} -> ${d.logDet[1].toFixed(1)}`,
    );
  const fit = child('fit') as ReturnType<typeof fitCase>;
  console.log(
    `  fit, 7-joint arm with friction: ${fit.samples.toLocaleString('en')} samples, ${fit.base} base parameters, ${fit.ms.toFixed(0)} ms (median of 3; target <= 1000 ms: ${fit.ms <= 1000 ? 'meets' : 'MISSES'}); consistent (--consistent, fit included) ${fit.consistentMs.toFixed(0)} ms (target <= 5000 ms: ${fit.consistentMs <= 5000 ? 'meets' : 'MISSES'})`,
  );
  console.log('');
  for (const line of realRobotLines(join(here, '..', 'tests', 'fixtures', 'urdf')))
    console.log(line);
  console.log('');
  for (const line of treeLines(join(here, '..'))) console.log(line);
  console.log('');
  for (const line of largeRobotLines(child('large') as Awaited<ReturnType<typeof largeRobotCase>>))
    console.log(line);
}
