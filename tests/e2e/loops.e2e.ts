/**
 * Closed loops and contacts in the page (issue 33 part 5): a four-bar and the Delta robot
 * opened by their links; the equations panel says there is no closed form yet, the form marks
 * the passive rows, the sliders are the actuated joints', and the simulation runs in them with
 * the loops closed (the passive joints following in the 3-D view, the closure error shown).
 * Solo-12 with its four feet held: its free equations derived, the simulation held by the
 * contacts, their forces drawn and carrying its weight.
 */
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import type { Page } from 'playwright-core';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { robotFragment } from '../../src/robot/url-codec';
import { importUrdf } from '../../src/urdf/urdf-import';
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

describe('contacts in the page', () => {
  it('Solo-12 standing on its four feet: derived free, simulated held, the forces drawn', async () => {
    const doc = importUrdf(
      readFileSync(join(ROOT, 'tests', 'fixtures', 'urdf', 'solo12.urdf'), 'utf8'),
      { floating: true },
    ).doc as Record<string, unknown>;
    const feet = ['FL_FOOT', 'FR_FOOT', 'HL_FOOT', 'HR_FOOT'];
    const robot = { ...doc, contacts: feet.map((frame) => ({ frame })) };
    const page = await env.browser().newPage({ viewport: { width: 1440, height: 1000 } });
    const errors: string[] = [];
    page.on('pageerror', (e) => errors.push(e.message));
    await page.goto(env.site().url + robotFragment(robot));
    await page.waitForSelector('body[data-ready="true"]');
    await page.waitForFunction(() => Number(document.body.dataset.derived ?? 0) > 0, undefined, {
      timeout: 60_000,
    });
    await page.waitForSelector('#sim-play:not([disabled])');
    // standing, knees bent, held by soft PD gains (its light legs)
    const stand = '0, 0.8, -1.6, 0, 0.8, -1.6, 0, -0.8, 1.6, 0, -0.8, 1.6';
    await page.selectOption('#sim-torque', 'pd');
    await page.fill('#sim-kp', '3');
    await page.fill('#sim-kd', '0.05');
    await page.fill('#sim-target', stand);
    for (const [i, v] of stand.split(', ').entries())
      await page.locator('.slider input').nth(i).fill(v);
    await page.click('#sim-play');
    await page.waitForTimeout(800);
    await page.click('#sim-play');
    await page.waitForSelector('#view3d[data-sim="paused"]');
    const lift = Number(await page.locator('#view3d').getAttribute('data-contact-lift'));
    // the feet carry the robot's weight (m·g = 24.5 N), give or take its sagging
    expect(lift).toBeGreaterThan(15);
    expect(lift).toBeLessThan(35);
    await page.locator('#view3d').screenshot({ path: join(SCREENSHOTS, 'contacts-solo.png') });
    expect(errors).toEqual([]);
    await page.close();
  });
});
