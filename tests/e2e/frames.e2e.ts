/**
 * Frames in the page (issue 31 part 6): the frames listed beside the 3-D view; choosing one
 * typesets its pose and Jacobian with its manipulability; dragging its handle moves the arm by
 * inverse kinematics (the joints change and the frame follows the pointer within 1 mm); a
 * wrench at the frame moves an arm that floats (τ = G) in the simulation.
 */
import { join } from 'node:path';
import type { Page } from 'playwright-core';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { SCREENSHOTS, useBrowser } from './browser';

const env = useBrowser({ beforeAll, afterAll });

interface FrameStats {
  frame?: string;
  pos?: number[];
  handle?: [number, number];
  target?: number[];
  drags: number;
}
const stats = (page: Page) =>
  page.evaluate(() => (globalThis as unknown as { __dynagenFrame: FrameStats }).__dynagenFrame);
const readouts = (page: Page) => page.locator('.slider output').allTextContents();

async function openPanda(): Promise<{ page: Page; errors: string[] }> {
  const page = await env.browser().newPage({ viewport: { width: 1280, height: 1100 } });
  const errors: string[] = [];
  page.on('pageerror', (e) => errors.push(e.message));
  await page.goto(env.site().url);
  await page.waitForFunction(() => Number(document.body.dataset.derived ?? 0) > 0);
  await page.selectOption('#example', 'panda');
  await page.waitForFunction(() => Number(document.body.dataset.derived ?? 0) > 1, undefined, {
    timeout: 60_000,
  });
  await page.waitForSelector('#sim-play:not([disabled])');
  await page.waitForSelector('#frame-select option', { state: 'attached' });
  return { page, errors };
}

describe('frames in the page', () => {
  it('choosing a frame typesets its pose, Jacobian and manipulability', async () => {
    const { page, errors } = await openPanda();
    const options = await page.locator('#frame-select option').allTextContents();
    expect(options).toContain('link7');
    expect(options).toContain('link1');
    await page.selectOption('#frame-select', 'link4');
    await expect.poll(async () => (await stats(page)).frame, { timeout: 10_000 }).toBe('link4');
    const jac = page.locator('#frame-info .frame-jacobian');
    await jac.locator('.katex').first().waitFor();
    const rows = JSON.parse(
      (await jac.getAttribute('aria-label'))!.replace(/^J = /, ''),
    ) as string[][];
    expect(rows).toHaveLength(6);
    expect(rows[0]).toHaveLength(7);
    // link 4 moves with joints 1-4 only
    expect(rows.every((r) => r.slice(4).every((x) => x === '0'))).toBe(true);
    expect(await page.locator('#frame-info .frame-pose .katex').count()).toBe(1);
    expect(await page.locator('#frame-info .frame-manipulability').textContent()).toMatch(
      /singular values [\d.]+, [\d.]+, [\d.]+; Yoshikawa's/,
    );
    // the readout follows the sliders
    const before = await jac.getAttribute('aria-label');
    await page.locator('#q-slider-2').fill('0.7');
    await expect.poll(() => jac.getAttribute('aria-label'), { timeout: 10_000 }).not.toBe(before);
    expect(errors).toEqual([]);
    await page.close();
  });

  it('dragging the tool moves the arm; the frame follows the pointer within 1 mm', async () => {
    const { page, errors } = await openPanda();
    // a pose away from singularities
    for (const [i, v] of [
      [2, '0.4'],
      [4, '-1.6'],
      [6, '1.2'],
    ] as const)
      await page.locator(`#q-slider-${i}`).fill(v);
    await page.selectOption('#frame-select', 'link7');
    await expect.poll(async () => (await stats(page)).frame, { timeout: 10_000 }).toBe('link7');
    await page.waitForTimeout(200);
    const s0 = await stats(page);
    const q0 = await readouts(page);
    const [x, y] = s0.handle!;
    await page.mouse.move(x, y);
    await page.mouse.down();
    for (let k = 1; k <= 10; k++) await page.mouse.move(x + 4 * k, y - 3 * k);
    await page.mouse.up();
    const s1 = await stats(page);
    expect(s1.drags).toBeGreaterThan(s0.drags);
    expect(await readouts(page)).not.toEqual(q0);
    const miss = Math.hypot(...s1.pos!.map((p, i) => p - s1.target![i]!));
    expect(miss).toBeLessThan(1e-3);
    // it moved by what the pointer asked (40 × 30 px on the screen: several centimetres)
    expect(Math.hypot(...s1.pos!.map((p, i) => p - s0.pos![i]!))).toBeGreaterThan(0.01);
    await page.locator('#view3d').screenshot({ path: join(SCREENSHOTS, 'frames-drag.png') });
    expect(errors).toEqual([]);
    await page.close();
  });

  it('a wrench at the frame moves the floating arm', async () => {
    const { page, errors } = await openPanda();
    await page.selectOption('#sim-torque', 'gravity');
    const start = await readouts(page);
    await page.click('#sim-play');
    await page.waitForTimeout(500);
    await page.click('#sim-play');
    await page.waitForSelector('#view3d[data-sim="paused"]');
    const still = await readouts(page);
    // τ = G: it floats where it is
    expect(still.every((x, i) => Math.abs(Number(x) - Number(start[i])) < 2e-3)).toBe(true);
    await page.click('#sim-reset');
    await page.fill('#sim-wrench', '0, 0, -30, 0, 0, 0');
    await page.locator('#sim-wrench').dispatchEvent('change');
    await page.click('#sim-play');
    await page.waitForTimeout(500);
    await page.click('#sim-play');
    await page.waitForSelector('#view3d[data-sim="paused"]');
    const pushed = await readouts(page);
    expect(pushed.some((x, i) => Math.abs(Number(x) - Number(start[i])) > 0.01)).toBe(true);
    expect(errors).toEqual([]);
    await page.close();
  });
});
