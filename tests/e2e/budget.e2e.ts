/**
 * Robots whose expanded equations are too large (6R and 7R arms with generic twists, as
 * decimals with symbolic inertials and as symbols) in the page: the derivation stops with
 * the message in the status line, the page stays responsive, the arm still simulates (from
 * the Newton-Euler recursion), and the Code panel still gives the compact form.
 */
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { encodeRobot } from '../../src/robot/url-codec';
import { genericArm } from '../helpers/generic-robots';
import { useBrowser } from './browser';

const env = useBrowser({ beforeAll, afterAll });

describe('a robot whose expanded equations are too large', () => {
  for (const n of [6, 7]) {
    for (const twists of ['decimal', 'symbolic'] as const) {
      it(`${n}R with ${twists} generic twists: stops with a message, stays responsive`, async () => {
        const page = await env.browser().newPage({ viewport: { width: 1440, height: 1000 } });
        const errors: string[] = [];
        page.on('pageerror', (e) => errors.push(e.message));
        await page.goto(`${env.site().url}#r=${encodeRobot(genericArm(n, twists))}`);
        await page.waitForSelector('body[data-ready="true"]');
        // responsive while the worker derives
        const t0 = Date.now();
        await page.evaluate(() => new Promise((r) => requestAnimationFrame(() => r(null))));
        expect(Date.now() - t0).toBeLessThan(1000);
        // the recursion's equations arrive before the closed form gives up: Play is ready early
        await expect
          .poll(() => page.locator('#sim-play').isEnabled(), { timeout: 10_000 })
          .toBe(true);
        expect(await page.evaluate(() => document.body.dataset.stopped)).toBeUndefined();
        await page.waitForSelector('body[data-stopped]', { timeout: 90_000 });
        const status = await page.locator('#status').textContent();
        expect(status).toMatch(
          /^Stopped: the expanded equations (grew past the budget of 400,000 terms|have [\d,]+ terms, more than the budget of 400,000)/,
        );
        expect(status).toContain('Generic twists and offsets');
        expect(status).toContain('compact form');
        // the arm still simulates, from the Newton-Euler recursion
        const play = page.locator('#sim-play');
        await expect.poll(() => play.isEnabled(), { timeout: 30_000 }).toBe(true);
        expect(await page.locator('#view3d .sim-message').textContent()).toBe('');
        await play.click();
        await page.waitForSelector('#view3d[data-sim="playing"]', { timeout: 30_000 });
        await page.waitForTimeout(500);
        await play.click();
        await page.waitForSelector('#view3d[data-sim="paused"]', { timeout: 30_000 });
        await page.click('#code-panel summary');
        await page.selectOption('#code-lang', 'compact');
        await page.waitForSelector('#code-panel[data-generated="compact"]', { timeout: 60_000 });
        expect(await page.locator('.compact-lines .katex').count()).toBeGreaterThan(100);
        expect(errors).toEqual([]);
        await page.close();
      });
    }
  }
});
