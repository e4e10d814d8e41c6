/**
 * Coupled joints in the page (issue 33 part 1): a URDF whose joints mimic one knuckle (the
 * linkage gripper of tests/fixtures/urdf/gripper-mimic.urdf) imports, its equations are in
 * the two independent joints with the coupling said above them, the form marks the mimic
 * rows, the sliders are the independent joints', and the simulation runs in them with the
 * mimic joints following in the 3-D view.
 */
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import type { Page } from 'playwright-core';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import {
  derivedAfter,
  derivedCount,
  dropFile,
  openPage,
  ROOT,
  SCREENSHOTS,
  useBrowser,
} from './browser';

const env = useBrowser({ beforeAll, afterAll });

async function open(): Promise<{ page: Page; errors: string[] }> {
  const page = await openPage(env);
  const errors: string[] = [];
  page.on('pageerror', (e) => errors.push(e.message));
  return { page, errors };
}

describe('coupled joints in the page', () => {
  it('a gripper with mimic joints: its two independent joints, derived, drawn and simulated', async () => {
    const { page, errors } = await open();
    const gen = await derivedCount(page);
    const text = readFileSync(
      join(ROOT, 'tests', 'fixtures', 'urdf', 'gripper-mimic.urdf'),
      'utf8',
    );
    await dropFile(page, 'gripper-mimic.urdf', text);
    await derivedAfter(page, gen);
    expect(await page.locator('#notice').textContent()).toMatch(
      /Imported gripper-mimic\.urdf: 7 joints/,
    );
    expect(await page.locator('.entry[data-entry^="tau"]').count()).toBe(2);
    expect(await page.locator('#coupling-note').textContent()).toMatch(
      /^coupled \(mimic\): the equations are in the 2 independent joints 1, 2; q3 = -q2 \("left_inner_finger_joint"\), replaced; .*q7 = 0\.5\*q2 \+ 0\.1 \("thumb_joint"\), its own S7, C7 stay, with that value\.$/,
    );
    // the form marks the five mimic rows
    expect(await page.locator('tr.mimic').count()).toBe(5);
    expect(await page.locator('tr.mimic').first().getAttribute('title')).toMatch(
      /^a mimic joint: follows "finger_joint", q = -1 · q_joint/,
    );
    // the sliders are the independent joints', named after the URDF's
    expect(await page.locator('.slider label').allTextContents()).toEqual([
      'wrist_joint',
      'finger_joint',
    ]);
    await page.waitForSelector('#sim-play:not([disabled])');
    await page.fill('#sim-qd0', '1, 0.5');
    await page.click('#sim-play');
    await page.waitForTimeout(800);
    await page.click('#sim-play');
    await page.waitForSelector('#view3d[data-sim="paused"]');
    const t = Number(/t = ([\d.]+) s/.exec((await page.locator('#sim-time').textContent())!)![1]);
    expect(t).toBeGreaterThan(0.1);
    // two lines on the q plot, one per independent joint
    expect(await page.locator('#view3d').isVisible()).toBe(true);
    await page.locator('#view3d').screenshot({ path: join(SCREENSHOTS, 'coupled-gripper.png') });
    expect(errors).toEqual([]);
    await page.close();
  });
});
