/**
 * npm run bench:page: the page's speed in headless Chromium (Debian's chromium), on the
 * built site served locally: page load to interactive, and the time from pressing Derive
 * to the equations being visible (τ_i shown: typeset, or as text where they are too long
 * to typeset), for the paper's Stanford arm, PUMA 560 fully symbolic, the 7-joint arm and
 * a 14-joint tree (two Panda arms from one URDF); the live simulation's frame rate; designing
 * an exciting trajectory in the Identify panel (PUMA 560, Panda); and the bundle's size.
 */
import { readdirSync, readFileSync, statSync } from 'node:fs';
import { join } from 'node:path';
import { gzipSync } from 'node:zlib';
import { encodeRobot } from '../src/robot/url-codec';
import { importUrdf } from '../src/urdf/urdf-import';
import { launch, ROOT, serveDist } from '../tests/e2e/browser';
import { planarArm } from '../tests/helpers/planar-arm';

const CASES: { file: string; label: string; targetMs?: number }[] = [
  { file: 'stanford-1988.json', label: 'Stanford 3-joint (the paper)', targetMs: 150 },
  { file: 'puma560-symbolic.json', label: 'PUMA 560, fully symbolic', targetMs: 2000 },
  { file: 'panda7-symbolic.json', label: '7 joints, fully symbolic', targetMs: 6000 },
  // planar arms with symbolic inertials, shown in their absolute angles
  { file: 'planar:12', label: 'planar 12R, symbolic' },
  { file: 'planar:20', label: 'planar 20R, symbolic' },
  // a tree (issue 21): two Panda arms on a torso, one URDF imported whole
  { file: 'urdf:dual-panda.urdf', label: 'two Panda arms (14-joint tree)', targetMs: 2000 },
  // floating bases (issue 32): the closed form of the satellite and of a quadruped, and a
  // 29-joint humanoid, whose closed form is past the budget: its summary (the message, the
  // Code panel's recursion and the simulation) is what shows (target <= 3 s)
  { file: 'satellite-arm.json', label: 'satellite, floating base' },
  { file: 'solo12-floating.json', label: 'Solo-12 quadruped, floating', targetMs: 3000 },
  { file: 'urdf-floating:g1_29dof.urdf', label: 'G1 humanoid (29), floating', targetMs: 3000 },
];

const median = (xs: number[]) => [...xs].sort((a, b) => a - b)[Math.floor(xs.length / 2)]!;

const site = await serveDist();
const browser = await launch();
try {
  console.log(`dynagen page benchmark: ${new Date().toISOString()}, headless Chromium`);
  const loads: number[] = [];
  for (let k = 0; k < 5; k++) {
    const page = await browser.newPage({ viewport: { width: 1280, height: 800 } });
    await page.goto(site.url);
    await page.waitForSelector('body[data-ready="true"]');
    // the page's own clock: from navigation start to the form working
    loads.push(Number(await page.evaluate('document.body.dataset.readyAt')));
    await page.close();
  }
  console.log(
    `page load to interactive (navigation to a working form): median ${median(loads)} ms (target <= 1000 ms: ${median(loads) <= 1000 ? 'meets' : 'MISSES'})`,
  );
  console.log('');
  console.log(
    'Derive pressed -> equations visible (median of 3, after the first derivation warmed the worker)',
  );
  const only = process.env.DYNAGEN_PAGE_CASES;
  for (const c of CASES.filter((x) => !only || new RegExp(only).test(x.label))) {
    const floating = c.file.startsWith('urdf-floating:');
    const doc = floating
      ? importUrdf(
          readFileSync(
            join(ROOT, 'tests', 'fixtures', 'urdf', c.file.slice('urdf-floating:'.length)),
            'utf8',
          ),
          { floating: true },
        ).doc
      : c.file.startsWith('planar:')
        ? planarArm(Number(c.file.slice('planar:'.length)))
        : c.file.startsWith('urdf:')
          ? importUrdf(
              readFileSync(
                join(ROOT, 'tests', 'fixtures', 'urdf', c.file.slice('urdf:'.length)),
                'utf8',
              ),
            ).doc
          : JSON.parse(readFileSync(join(ROOT, 'examples', c.file), 'utf8'));
    const page = await browser.newPage({ viewport: { width: 1280, height: 800 } });
    await page.goto(`${site.url}#r=${encodeRobot(doc)}`);
    await page.waitForFunction(
      () =>
        Number(document.body.dataset.derived ?? 0) + Number(document.body.dataset.stopped ?? 0) > 0,
      undefined,
      { timeout: 120_000 },
    );
    const times: number[] = [];
    for (let k = 0; k < 3; k++) {
      // a string, not a function: tsx would wrap a function's inner functions in __name()
      // (a robot past the budget: until the page says so, its summary shown)
      const ms = (await page.evaluate(`new Promise((resolve) => {
        const count = () => Number(document.body.dataset.derived ?? 0) + Number(document.body.dataset.stopped ?? 0);
        const before = count();
        const t0 = performance.now();
        const check = () => {
          if (count() > before &&
              (document.body.dataset.stopped ||
               document.querySelector('[data-entry="tau1"] .math.typeset, [data-entry="tau1"] .math.preview, [data-entry="f_x"] .math.typeset, [data-entry="f_x"] .math.preview'))) {
            requestAnimationFrame(() => resolve(performance.now() - t0));
          } else setTimeout(check, 2);
        };
        document.getElementById('derive').click();
        check();
      })`)) as number;
      times.push(ms);
    }
    const m = median(times);
    const status = await page.locator('#status').textContent();
    console.log(
      `  ${c.label.padEnd(30)} ${m.toFixed(0).padStart(6)} ms  ${c.targetMs === undefined ? '' : `(target <= ${c.targetMs} ms: ${m <= c.targetMs ? 'meets' : 'MISSES'})  `}[${status}]`,
    );
    await page.close();
  }
  console.log('');
  {
    const doc = JSON.parse(readFileSync(join(ROOT, 'examples', 'panda7-symbolic.json'), 'utf8'));
    const page = await browser.newPage({ viewport: { width: 1280, height: 1000 } });
    await page.goto(`${site.url}#r=${encodeRobot(doc)}`);
    await page.waitForSelector('#sim-play:not([disabled])', { timeout: 120_000 });
    await page.click('#sim-play');
    // the compiled code (thousands of terms in small functions) takes a few seconds of
    // running before the JIT has optimized all of it; measure after that warm-up
    await page.waitForTimeout(6000);
    const read = () =>
      page.evaluate('({ ...globalThis.__dynagenSim, t: performance.now() })') as Promise<{
        frames: number;
        physicsSteps: number;
        physicsMs: number;
        renderMs: number;
        t: number;
      }>;
    const a = await read();
    // the intervals between animation frames over the 5 s, recorded in the page
    const gaps = (await page.evaluate(`new Promise((resolve) => {
      const gaps = [];
      let last = performance.now();
      const end = last + 5000;
      const f = (t) => {
        gaps.push(t - last);
        last = t;
        if (t < end) requestAnimationFrame(f);
        else resolve(gaps);
      };
      requestAnimationFrame(f);
    })`)) as number[];
    const b = await read();
    const long = gaps.filter((g) => g > 20);
    const secs = (b.t - a.t) / 1000;
    const fps = (b.frames - a.frames) / secs;
    const hz = (b.physicsSteps - a.physicsSteps) / secs;
    const physicsShare = (b.physicsMs - a.physicsMs) / (b.t - a.t);
    const drawMs = (b.renderMs - a.renderMs) / Math.max(1, b.frames - a.frames);
    console.log(
      `  physics in the simulation worker: ${(physicsShare * 100).toFixed(1)}% of one core; on the main thread the WebGL draw call takes ${drawMs.toFixed(2)} ms per frame`,
    );
    console.log(
      `  frames longer than 20 ms: ${long.length} of ${gaps.length} (longest ${Math.max(...gaps).toFixed(0)} ms)`,
    );
    console.log(
      `simulating the 7-joint arm (RK4, 1 ms physics step, 3-D view drawn every frame; 5 s measured after 6 s of warm-up): ${fps.toFixed(1)} frames/s, ${hz.toFixed(0)} physics steps/s (targets: 60 frames/s at 1000 steps/s: ${fps >= 58 && hz >= 990 ? 'meets' : 'MISSES'})`,
    );
    await page.close();
  }
  console.log('');
  // issue 33: the Delta robot's loops closed at every physics step in the page's worker
  {
    const doc = JSON.parse(readFileSync(join(ROOT, 'examples', 'loops', 'delta.json'), 'utf8'));
    const page = await browser.newPage({ viewport: { width: 1280, height: 1000 } });
    await page.goto(`${site.url}#r=${encodeRobot(doc)}`);
    await page.waitForSelector('#sim-play:not([disabled])', { timeout: 120_000 });
    await page.selectOption('#sim-torque', 'pd');
    await page.fill('#sim-qd0', '2, -1, 1.5');
    await page.click('#sim-play');
    await page.waitForTimeout(3000);
    const read = () =>
      page.evaluate('({ ...globalThis.__dynagenSim, t: performance.now() })') as Promise<{
        frames: number;
        physicsSteps: number;
        physicsMs: number;
        t: number;
      }>;
    const a = await read();
    await page.waitForTimeout(5000);
    const b = await read();
    const secs = (b.t - a.t) / 1000;
    const hz = (b.physicsSteps - a.physicsSteps) / secs;
    const perStep = (b.physicsMs - a.physicsMs) / Math.max(1, b.physicsSteps - a.physicsSteps);
    console.log(
      `simulating the Delta robot (3 loops closed by Newton each evaluation, RK4, 1 ms step; 5 s after 3 s): ${hz.toFixed(0)} physics steps/s, ${(perStep * 1000).toFixed(0)} µs of worker time per step, so at most ${(1000 / perStep).toFixed(0)} steps/s (target >= 1 kHz: ${hz >= 990 && perStep < 1 ? 'meets' : 'MISSES'})`,
    );
    await page.close();
  }
  console.log('');
  // issue 31: dragging the 7-joint arm's tool (inverse kinematics, the ellipsoid drawn)
  {
    const page = await browser.newPage({ viewport: { width: 1280, height: 1000 } });
    await page.goto(site.url);
    await page.waitForFunction(() => Number(document.body.dataset.derived ?? 0) > 0);
    await page.selectOption('#example', 'panda');
    await page.waitForSelector('#sim-play:not([disabled])', { timeout: 120_000 });
    for (const [i, v] of [
      [2, '0.4'],
      [4, '-1.6'],
      [6, '1.2'],
    ] as const)
      await page.locator(`#q-slider-${i}`).fill(v);
    await page.selectOption('#frame-select', 'link7');
    await page.waitForTimeout(300);
    type Stats = { frames: number; drawn: number; t: number; drags: number; ikMs: number };
    const read = () =>
      page.evaluate(
        '({ ...globalThis.__dynagenSim, drags: globalThis.__dynagenFrame.drags, ikMs: globalThis.__dynagenFrame.ikMs, t: performance.now() })',
      ) as Promise<Stats>;
    // the pointer moved once per animation frame for 4 s, from inside the page (a user's
    // pointer reports at the display's rate; the test driver's round trips would not)
    const a = await read();
    await page.evaluate(`new Promise((resolve) => {
      const canvas = document.querySelector('#view3d canvas');
      const [x, y] = globalThis.__dynagenFrame.handle;
      const at = (type, cx, cy) => canvas.dispatchEvent(new PointerEvent(type, {
        pointerId: 7, clientX: cx, clientY: cy, button: 0, buttons: 1, bubbles: true }));
      at('pointerdown', x, y);
      const end = performance.now() + 4000;
      let k = 0;
      const f = (t) => {
        k++;
        at('pointermove', x + 40 * Math.sin(k / 20), y + 30 * (1 - Math.cos(k / 20)));
        if (t < end) requestAnimationFrame(f);
        else { at('pointerup', x, y); resolve(); }
      };
      requestAnimationFrame(f);
    })`);
    const b = await read();
    const secs = (b.t - a.t) / 1000;
    const fps = (b.drawn - a.drawn) / secs;
    const moves = b.drags - a.drags;
    console.log(
      `dragging the 7-joint arm's tool (damped least squares on the generated Jacobian, the ellipsoid drawn; 4 s): ${fps.toFixed(1)} frames/s drawn, ${(moves / secs).toFixed(0)} pointer moves/s, ${((b.ikMs - a.ikMs) / Math.max(1, moves)).toFixed(3)} ms of IK per move (target >= 50 frames/s: ${fps >= 50 ? 'meets' : 'MISSES'})`,
    );
    await page.close();
  }
  console.log('');
  // issue 24: the Steps panel for the paper's Stanford arm (the default robot)
  {
    const page = await browser.newPage({ viewport: { width: 1280, height: 900 } });
    await page.goto(site.url);
    await page.waitForFunction(() => Number(document.body.dataset.derived ?? 0) > 0);
    await page.waitForSelector('#steps-panel');
    const ready = `new Promise((resolve) => {
      const t0 = performance.now();
      const check = () => {
        const p = document.getElementById('steps-panel');
        if (p && p.dataset.ready !== undefined && p.querySelector('.steps-section .katex'))
          requestAnimationFrame(() => resolve(performance.now() - t0));
        else setTimeout(check, 2);
      };
      document.querySelector('#steps-panel summary').click();
      check();
    })`;
    const cold = (await page.evaluate(ready)) as number;
    // open, then the robot derived again: from the equations shown to the steps shown
    const after: number[] = [];
    for (let k = 0; k < 3; k++) {
      after.push(
        (await page.evaluate(`new Promise((resolve) => {
          const before = Number(document.body.dataset.derived ?? 0);
          let derivedAt;
          const check = () => {
            const p = document.getElementById('steps-panel');
            if (derivedAt === undefined && Number(document.body.dataset.derived ?? 0) > before)
              derivedAt = performance.now();
            if (derivedAt !== undefined && p.dataset.ready !== undefined && p.querySelector('.steps-section .katex'))
              requestAnimationFrame(() => resolve(performance.now() - derivedAt));
            else setTimeout(check, 2);
          };
          document.getElementById('derive').click();
          check();
        })`)) as number,
      );
    }
    const m = median(after);
    console.log(
      `Steps panel, Stanford 3-joint: ${cold.toFixed(0)} ms from opening it (its worker started cold); ${m.toFixed(0)} ms after the equations appear when it is open (median of 3; target <= 200 ms: ${m <= 200 ? 'meets' : 'MISSES'})`,
    );
    await page.close();
  }
  console.log('');
  // issue 23: designing an exciting trajectory in the Identify panel (its worker)
  for (const [id, label] of [
    ['puma560', 'PUMA 560'],
    ['panda', 'Panda (7 joints)'],
  ] as const) {
    const page = await browser.newPage({ viewport: { width: 1280, height: 800 } });
    await page.goto(site.url);
    await page.waitForSelector('body[data-ready="true"]');
    const derived = () => page.evaluate(() => Number(document.body.dataset.derived ?? 0));
    const before = await derived();
    await page.selectOption('#example', id);
    await page.waitForFunction((n) => Number(document.body.dataset.derived ?? 0) > n, before, {
      timeout: 120_000,
    });
    await page.click('#identify-panel summary');
    await page.waitForSelector('#identify-panel[data-identified]', { timeout: 120_000 });
    const t0 = Date.now();
    await page.click('#identify-design');
    await page.waitForSelector('#identify-panel[data-designed]', { timeout: 120_000 });
    const ms = Date.now() - t0;
    const status = await page.locator('#identify-panel [role="status"]').first().textContent();
    const m = /condition number ([\d.]+) \(the fixed series\) → ([\d.]+)/.exec(status ?? '');
    console.log(
      `design an exciting trajectory in the page, ${label}: ${ms} ms from the click to the plot (target <= 10000 ms: ${ms <= 10_000 ? 'meets' : 'MISSES'}); condition number ${m?.[1]} -> ${m?.[2]}`,
    );
    await page.close();
  }
  console.log('');
  const dir = join(ROOT, 'dist', 'assets');
  let js = 0;
  let jsGz = 0;
  let css = 0;
  let fonts = 0;
  const rows: string[] = [];
  for (const f of readdirSync(dir)) {
    const p = join(dir, f);
    const size = statSync(p).size;
    if (f.endsWith('.js')) {
      const gz = gzipSync(readFileSync(p)).length;
      js += size;
      jsGz += gz;
      rows.push(
        `  ${f.padEnd(40)} ${(size / 1024).toFixed(0).padStart(6)} KiB  (gzip ${(gz / 1024).toFixed(0)} KiB)`,
      );
    } else if (f.endsWith('.css')) css += size;
    else fonts += size;
  }
  console.log('production bundle (dist/assets):');
  for (const r of rows) console.log(r);
  console.log(
    `  JavaScript ${(js / 1024).toFixed(0)} KiB (gzip ${(jsGz / 1024).toFixed(0)} KiB), CSS ${(css / 1024).toFixed(0)} KiB, KaTeX fonts ${(fonts / 1024).toFixed(0)} KiB (loaded on use, once)`,
  );
} finally {
  await browser.close();
  await site.stop();
}
