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
    // the plot has ink
    const ink = await page.evaluate(() => {
      const c = document.getElementById('identify-plot') as HTMLCanvasElement;
      const d = c.getContext('2d')!.getImageData(0, 0, c.width, c.height).data;
      let n = 0;
      for (let k = 3; k < d.length; k += 4) if (d[k]! > 0) n++;
      return n;
    });
    expect(ink).toBeGreaterThan(1000);
    await page
      .locator('#identify-panel')
      .screenshot({ path: join(SCREENSHOTS, 'identify-puma560.png') });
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
    // the designed q(t) plotted, one band per joint
    const drawn = await page.evaluate(() => {
      const c = document.getElementById('identify-trajectory') as HTMLCanvasElement | null;
      if (!c) return 0;
      const d = c.getContext('2d')!.getImageData(0, 0, c.width, c.height).data;
      let k = 0;
      for (let i = 3; i < d.length; i += 4) if (d[i]! > 0) k++;
      return k;
    });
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
