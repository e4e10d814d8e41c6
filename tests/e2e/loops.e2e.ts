/**
 * Closed loops in the page (issue 33 part 5): a four-bar and the Delta robot opened by their
 * links; the equations panel says there is no closed form yet, the form marks the passive
 * rows, the sliders are the actuated joints', and the simulation runs in them with the loops
 * closed (the passive joints following in the 3-D view, the closure error shown).
 */
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import type { Page } from 'playwright-core';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { robotFragment } from '../../src/robot/url-codec';
import { ROOT, SCREENSHOTS, useBrowser } from './browser';

const env = useBrowser({ beforeAll, afterAll });

async function openRobot(file: string): Promise<{ page: Page; errors: string[] }> {
  const doc = JSON.parse(readFileSync(join(ROOT, 'examples', 'loops', file), 'utf8')) as unknown;
  const page = await env.browser().newPage({ viewport: { width: 1440, height: 1000 } });
  const errors: string[] = [];
  page.on('pageerror', (e) => errors.push(e.message));
  await page.goto(env.site().url + robotFragment(doc));
  await page.waitForSelector('body[data-ready="true"]');
  await page.waitForFunction(() => Number(document.body.dataset.derived ?? 0) > 0);
  return { page, errors };
}

describe('closed loops in the page', () => {
  it.each([
    ['four-bar.json', ['crank'], 2],
    ['delta.json', ['hip1', 'hip2', 'hip3'], 9],
  ] as const)(
    '%s: passive rows marked, the actuated joints simulated with the loops closed',
    async (file, sliders, passive) => {
      const { page, errors } = await openRobot(file);
      expect(await page.locator('#equations').textContent()).toMatch(
        /This robot closes loops: loops: closes (a loop|3 loops): the closed form/,
      );
      expect(await page.locator('#status').textContent()).toMatch(
        new RegExp(`A closed chain of ${sliders.length} actuated joints`),
      );
      expect(await page.locator('tr.passive').count()).toBe(passive);
      expect(await page.locator('.slider label').allTextContents()).toEqual(sliders);
      await page.waitForSelector('#sim-play:not([disabled])');
      await page.fill('#sim-qd0', sliders.map(() => '1').join(', '));
      await page.click('#sim-play');
      await page.waitForTimeout(800);
      await page.click('#sim-play');
      await page.waitForSelector('#view3d[data-sim="paused"]');
      const t = Number(/t = ([\d.]+) s/.exec((await page.locator('#sim-time').textContent())!)![1]);
      expect(t).toBeGreaterThan(0.1);
      const closure = Number(await page.locator('#view3d').getAttribute('data-loop-error'));
      expect(closure).toBeLessThan(1e-12);
      expect(await page.locator('.sim-physics').textContent()).toMatch(/^Loops closed to /);
      await page.locator('#view3d').screenshot({
        path: join(SCREENSHOTS, `loops-${file.replace('.json', '')}.png`),
      });
      expect(errors).toEqual([]);
      await page.close();
    },
  );
});
