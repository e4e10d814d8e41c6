/**
 * The Identify panel end to end: the PUMA 560's base parameters typeset in the worker; a
 * CSV log (a synthetic exciting trajectory of its own numbers, with noise) opened in the
 * panel gives the table of fitted values near the robot's and the plot of τ per joint;
 * friction parameters on demand; the synthetic log downloads as a CSV.
 */
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { excitationLog } from '../../src/identification/excitation';
import { formatLog } from '../../src/identification/log-csv';
import { numericRobot } from '../../src/numeric/numeric-robot';
import { parseRobotOrThrow } from '../../src/robot/parse';
import { importUrdf } from '../../src/urdf/urdf-import';
import type { Page } from 'playwright-core';
import { LOAD, loaded } from '../helpers/payload-load';
import { derivedAfter, SCREENSHOTS, useBrowser } from './browser';

const env = useBrowser({ beforeAll, afterAll });

describe('the Identify panel', () => {
  it('shows the PUMA 560 base parameters; a CSV log gives a table and a plot', async () => {
    const context = await env.browser().newContext({ viewport: { width: 1440, height: 1000 } });
    const page = await context.newPage();
    const errors: string[] = [];
    page.on('pageerror', (e) => errors.push(e.message));
    await page.goto(env.site().url);
    await page.waitForSelector('body[data-ready="true"]');
    const gen = await derivedAfter(page, 0);
    await page.selectOption('#example', 'puma560');
    await derivedAfter(page, gen);
    await page.waitForSelector('#identify-panel');
    await page.click('#identify-panel summary');
    await page.waitForSelector('#identify-panel[data-identified="40"]', { timeout: 60_000 });
    expect(await page.locator('.identify-param .katex').count()).toBe(40);
    expect(await page.locator('.identify-param[data-name="ZZ1R"]').textContent()).toContain('ZZ');

    const robot = parseRobotOrThrow(
      JSON.parse(readFileSync(join(__dirname, '..', '..', 'examples', 'puma560.json'), 'utf8')),
    );
    const csv = formatLog(
      6,
      excitationLog(numericRobot(robot), { samples: 1500, dt: 0.01, noise: 0.01, seed: 5 }),
    );
    await page.setInputFiles('#identify-file', {
      name: 'puma-log.csv',
      mimeType: 'text/csv',
      buffer: Buffer.from(csv),
    });
    await page.waitForSelector('#identify-panel[data-fitted="40"]', { timeout: 60_000 });
    const rows = page.locator('table.identify-table tr[data-name]');
    expect(await rows.count()).toBe(40);
    // ZZ1R fitted near the robot file's value
    const cells = await page.locator('tr[data-name="ZZ1R"] td').allTextContents();
    expect(Math.abs(Number(cells[0]) - Number(cells[3])) / Number(cells[3])).toBeLessThan(0.01);
    const box = await page.locator('#identify-plot').boundingBox();
    expect(box!.height).toBeGreaterThan(400);
    // one chart per joint, with ink, axes with units and a legend
    const charts = page.locator('#identify-plot .time-chart');
    expect(await charts.count()).toBe(6);
    expect(await inkOf(page, '#identify-plot canvas')).toBeGreaterThan(1000);
    const legend = await page.locator('#identify-plot .u-legend').first().textContent();
    expect(legend).toContain('measured τ1 (N·m)');
    expect(legend).toContain('predicted τ1 (N·m)');
    expect(await charts.first().getAttribute('aria-label')).toBe('τ1 (N·m) against t (s)');
    // zoom: a drag across the first chart narrows every chart's time axis alike
    const before = await charts.first().getAttribute('data-x-range');
    await page.locator('#identify-plot .u-over').first().scrollIntoViewIfNeeded();
    const over = await page.locator('#identify-plot .u-over').first().boundingBox();
    await page.mouse.move(over!.x + over!.width * 0.3, over!.y + over!.height / 2);
    await page.mouse.down();
    await page.mouse.move(over!.x + over!.width * 0.6, over!.y + over!.height / 2, { steps: 5 });
    await page.mouse.up();
    const ranges = await charts.evaluateAll((cs) =>
      cs.map((c) => (c as HTMLElement).dataset.xRange),
    );
    const [lo0, hi0] = before!.split(',').map(Number);
    const [lo1, hi1] = ranges[0]!.split(',').map(Number);
    expect(hi1! - lo1!).toBeLessThan(0.5 * (hi0! - lo0!));
    expect(new Set(ranges).size).toBe(1);
    await page
      .locator('#identify-panel')
      .screenshot({ path: join(SCREENSHOTS, 'identify-puma560.png') });
    // a payload: two noise-free logs, without and with a known load on link 6
    const log = (r: ReturnType<typeof numericRobot>, seed: number) =>
      Buffer.from(formatLog(6, excitationLog(r, { samples: 800, dt: 0.02, noise: 0, seed })));
    await page.setInputFiles('#identify-file', {
      name: 'without.csv',
      mimeType: 'text/csv',
      buffer: log(numericRobot(robot), 4),
    });
    await page.waitForFunction(
      () => !document.querySelector('#identify-payload')!.hasAttribute('disabled'),
    );
    await page.setInputFiles('#identify-payload-file', {
      name: 'with-load.csv',
      mimeType: 'text/csv',
      buffer: log(loaded(robot), 5),
    });
    await page.waitForSelector('#identify-panel[data-payload]', { timeout: 60_000 });
    const mass = Number(await page.getAttribute('#identify-panel', 'data-payload'));
    expect(Math.abs(mass - LOAD.mass)).toBeLessThan(1e-5);
    const com = await page
      .locator('#identify-payload-table tr')
      .nth(1)
      .locator('td')
      .allTextContents();
    com.forEach((c, k) => expect(Math.abs(Number(c) - LOAD.com[k]!)).toBeLessThan(1e-6));
    // friction parameters: 6 joints × (Fv, Fc) more
    await page.check('#identify-friction');
    await page.waitForSelector('#identify-panel[data-identified="52"]', { timeout: 60_000 });
    expect(await page.locator('.identify-param[data-name="Fc6"]').count()).toBe(1);
    // the synthetic log downloads as a CSV the panel can read
    const [download] = await Promise.all([
      page.waitForEvent('download'),
      page.click('#identify-synthetic'),
    ]);
    expect(download.suggestedFilename()).toMatch(/\.csv$/);
    const text = readFileSync((await download.path())!, 'utf8');
    expect(text.split('\n')[0]).toMatch(/^t,q1,.*,tau6$/);
    expect(text.trim().split('\n')).toHaveLength(2001);

    // a log as a robot records it: t, q (a 2¹⁸-count encoder) and τ at 1 kHz, no velocities
    await page.uncheck('#identify-friction');
    await page.waitForSelector('#identify-panel[data-identified="40"]', { timeout: 60_000 });
    const count = (2 * Math.PI) / 2 ** 18;
    const names = (p: string) => Array.from({ length: 6 }, (_, i) => `${p}${i + 1}`);
    const measured = [
      ['t', ...names('q'), ...names('tau')].join(','),
      ...excitationLog(numericRobot(robot), {
        samples: 12_000,
        dt: 0.001,
        noise: 0.01,
        seed: 6,
      }).map((r) =>
        [r.t.toFixed(3), ...r.q.map((x) => Math.round(x / count) * count), ...r.tau].join(','),
      ),
    ].join('\n');
    await page.setInputFiles('#identify-file', {
      name: 'puma-encoders.csv',
      mimeType: 'text/csv',
      buffer: Buffer.from(measured),
    });
    await expect
      .poll(() => page.locator('#identify-summary').textContent(), { timeout: 60_000 })
      .toContain('12000 rows of t, q, τ at 1000 Hz: q and τ low-passed alike');
    const zz = await page.locator('tr[data-name="ZZ1R"] td').allTextContents();
    expect(Math.abs(Number(zz[0]) - Number(zz[3])) / Number(zz[3])).toBeLessThan(0.02);

    // the consistent fit of that log: every link a body, and the identified URDF
    await page.check('#identify-consistent');
    await page.waitForSelector('#identify-panel[data-consistent="true"]', { timeout: 60_000 });
    expect(await page.locator('#identify-physical tr[data-fit="consistent"]').count()).toBe(6);
    const [urdfDownload] = await Promise.all([
      page.waitForEvent('download'),
      page.click('#identify-urdf'),
    ]);
    expect(urdfDownload.suggestedFilename()).toMatch(/-identified\.urdf$/);
    const identified = parseRobotOrThrow(
      importUrdf(readFileSync((await urdfDownload.path())!, 'utf8')).doc,
    );
    expect(identified.links).toHaveLength(6);
    await page.uncheck('#identify-consistent');

    // the experiment designed in the page: its log and coefficients, the condition numbers
    const started = Date.now();
    const downloads: string[] = [];
    page.on('download', (d) => downloads.push(d.suggestedFilename()));
    await page.click('#identify-design');
    await page.waitForSelector('#identify-panel[data-designed]', { timeout: 60_000 });
    const designMs = Date.now() - started;
    const status = await page.locator('#identify-panel [role="status"]').first().textContent();
    const m = /condition number ([\d.]+) \(the fixed series\) → ([\d.]+)/.exec(status ?? '');
    expect(m, status ?? '').not.toBeNull();
    expect(Number(m![1]) / Number(m![2])).toBeGreaterThanOrEqual(10);
    await expect.poll(() => downloads.length).toBe(2);
    // the designed q(t) plotted, one line per joint, t in s and q in rad
    const drawn = await inkOf(page, '#identify-trajectory canvas');
    expect(await page.locator('#identify-trajectory .time-chart').getAttribute('aria-label')).toBe(
      'q (rad) against t (s)',
    );
    expect(drawn).toBeGreaterThan(1000);
    expect(downloads.sort()).toEqual([
      expect.stringMatching(/-designed-coefficients\.json$/),
      expect.stringMatching(/-designed-log\.csv$/),
    ]);
    console.log(`designed in the page in ${designMs} ms`);
    expect(errors).toEqual([]);
    await context.close();
  });
});

/** The number of painted pixels on the canvases the selector finds. */
async function inkOf(page: Page, selector: string): Promise<number> {
  return page.locator(selector).evaluateAll((cs) => {
    let n = 0;
    for (const c of cs as HTMLCanvasElement[]) {
      const d = c.getContext('2d')!.getImageData(0, 0, c.width, c.height).data;
      for (let k = 3; k < d.length; k += 4) if (d[k]! > 0) n++;
    }
    return n;
  });
}
