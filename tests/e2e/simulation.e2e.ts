/** The arm and its simulation in headless Chromium: play, see it move, pause, see it stop. */
import { join } from 'node:path';
import type { Page } from 'playwright-core';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { SCREENSHOTS, useBrowser } from './browser';

const env = useBrowser({ beforeAll, afterAll });

const readouts = (page: Page) => page.locator('.slider output').allTextContents();

async function openExample(id: string): Promise<{ page: Page; errors: string[] }> {
  const page = await env.browser().newPage({ viewport: { width: 1280, height: 1100 } });
  const errors: string[] = [];
  page.on('pageerror', (e) => errors.push(e.message));
  await page.goto(env.site().url);
  await page.waitForFunction(() => Number(document.body.dataset.derived ?? 0) > 0);
  await page.selectOption('#example', id);
  await page.waitForFunction(() => Number(document.body.dataset.derived ?? 0) > 1, undefined, {
    timeout: 60_000,
  });
  await page.waitForSelector('#sim-play:not([disabled])');
  return { page, errors };
}

describe('the simulation in the page', () => {
  it('PUMA 560: play moves the arm, pause stops it', async () => {
    const { page, errors } = await openExample('puma560');
    const before = await readouts(page);
    await page.click('#sim-play');
    await page.waitForTimeout(400);
    const a = await readouts(page);
    await page.waitForTimeout(400);
    const b = await readouts(page);
    expect(await page.getAttribute('#view3d', 'data-sim-worker')).toBe('true');
    expect(a).not.toEqual(before);
    expect(b).not.toEqual(a); // joint values change between frames
    expect(await page.locator('#sim-drift').textContent()).toMatch(
      /drift from the start \d\.\d\de-\d+/,
    );
    // the live plots: q per joint in rad and the energy in J, with legends, drawn
    expect(await page.locator('#sim-q-plot .time-chart').getAttribute('aria-label')).toBe(
      'q (rad) against t (s)',
    );
    expect(await page.locator('#sim-q-plot .u-legend').textContent()).toContain('q6 (rad)');
    expect(await page.locator('#sim-energy-plot .time-chart').getAttribute('aria-label')).toBe(
      'energy (J) against t (s)',
    );
    const ink = await page.locator('#sim-q-plot canvas').evaluate((c: HTMLCanvasElement) => {
      const d = c.getContext('2d')!.getImageData(0, 0, c.width, c.height).data;
      let n = 0;
      for (let k = 3; k < d.length; k += 4) if (d[k]! > 0) n++;
      return n;
    });
    expect(ink).toBeGreaterThan(500);
    await page.locator('#view3d').screenshot({ path: join(SCREENSHOTS, 'simulation-puma560.png') });
    await page.click('#sim-play'); // pause
    await page.waitForSelector('#view3d[data-sim="paused"]'); // the worker's last state shown
    const c = await readouts(page);
    await page.waitForTimeout(400);
    expect(await readouts(page)).toEqual(c);
    expect(await page.locator('#sim-play').textContent()).toBe('Play');
    expect(errors).toEqual([]);
    await page.close();
  });

  it('gravity compensation holds the arm still; a blow-up stops with a message', async () => {
    const { page, errors } = await openExample('planar-2r');
    await page.evaluate(() => {
      const s = document.getElementById('q-slider-1') as HTMLInputElement;
      s.value = '0.7';
      s.dispatchEvent(new Event('input'));
    });
    await page.selectOption('#sim-torque', 'gravity');
    const start = await readouts(page);
    await page.click('#sim-play');
    await page.waitForTimeout(500);
    expect(await readouts(page)).toEqual(start);
    await page.click('#sim-play');
    await page.click('#sim-reset');
    await page.selectOption('#sim-torque', 'zero');
    await page.fill('#sim-qd0', '5000');
    await page.click('#sim-play');
    await expect
      .poll(() => page.locator('.sim-message').textContent())
      .toMatch(/The simulation stopped: the simulation blew up/);
    expect(await page.locator('#sim-play').textContent()).toBe('Play');
    // the page keeps working
    await page.fill('#sim-qd0', '0');
    await page.click('#sim-step');
    await expect.poll(() => page.locator('#sim-time').textContent()).toBe('t = 0.001 s');
    expect(errors).toEqual([]);
    await page.close();
  });

  it('a symbol without a number says so instead of simulating', async () => {
    const { page } = await openExample('planar-2r');
    await page.fill('#v-m1', '');
    await expect
      .poll(() => page.locator('.sim-message').textContent(), { timeout: 20_000 })
      .toMatch(/values\.m1: no number for symbol "m1"|Cannot draw the arm: values\.m1/);
    await page.close();
  });

  it("the joints' limits are stops: the cylindrical arm rests on its floor", async () => {
    const { page, errors } = await openExample('cylindrical');
    // τ = 0: the vertical prismatic joint (limits [0, 0.8]) falls onto its lower stop
    await page.selectOption('#sim-torque', 'zero');
    await page.click('#sim-play');
    await page.waitForTimeout(1500);
    await page.click('#sim-play');
    await page.waitForSelector('#view3d[data-sim="paused"]');
    const t = Number(/t = ([\d.]+) s/.exec((await page.locator('#sim-time').textContent())!)![1]);
    expect(t).toBeGreaterThan(0.5); // long enough to fall 0.4 m (0.29 s)
    const [, d] = (await readouts(page)).map(Number);
    expect(d).toBe(0);
    expect(errors).toEqual([]);
    await page.close();
  });
});
