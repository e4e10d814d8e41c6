/**
 * A floating base in the page (issue 32): the satellite example simulates on the generated
 * recursion, its momentum about the centre of mass plotted and kept while the arm moves and
 * the base turns; the quadruped falls at g; the URDF import's floating-base checkbox makes the
 * root link free; the page shows the floating closed form (the 6 + n equations, M in blocks)
 * and gives the code.
 */
import { join } from 'node:path';
import type { Page } from 'playwright-core';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { SCREENSHOTS, useBrowser } from './browser';

const env = useBrowser({ beforeAll, afterAll });
const URDF = join(__dirname, '..', 'fixtures', 'urdf');

async function open(): Promise<{ page: Page; errors: string[] }> {
  const page = await env.browser().newPage({ viewport: { width: 1280, height: 1100 } });
  const errors: string[] = [];
  page.on('pageerror', (e) => errors.push(e.message));
  await page.goto(env.site().url);
  await page.waitForFunction(() => Number(document.body.dataset.derived ?? 0) > 0);
  return { page, errors };
}

/** Selects an example and waits for its closed form. */
async function choose(page: Page, example: string): Promise<void> {
  const before = Number(await page.evaluate(() => document.body.dataset.derived ?? 0));
  await page.selectOption('#example', example);
  await page.waitForFunction((n) => Number(document.body.dataset.derived ?? 0) > n, before, {
    timeout: 60_000,
  });
}

/** The base's position and quaternion from the readout beside the sliders. */
async function basePose(page: Page): Promise<number[]> {
  const text = (await page.locator('.tmatrix').textContent()) ?? '';
  const m = /base at \(([^)]*)\),\s*quaternion \(([^)]*)\)/.exec(text);
  if (!m) throw new Error(`no base readout in ${JSON.stringify(text)}`);
  return [...m[1]!.split(','), ...m[2]!.split(',')].map(Number);
}

describe('a floating base in the page', () => {
  it('the satellite: the arm moves, the base turns, the momentum is kept and plotted', async () => {
    const { page, errors } = await open();
    await choose(page, 'satellite-arm');
    // the closed form: the base's six rows first, then the joints', and M's base block
    const rows = await page.locator('#equations .eq-section').first().locator('.entry');
    expect(await rows.count()).toBe(9);
    expect(await rows.first().getAttribute('data-entry')).toBe('f_x');
    const titles = await page.locator('#equations .eq-section summary').allTextContents();
    expect(
      titles.some((t) => t.startsWith('Base block M_bb: the whole robot about the base origin')),
    ).toBe(true);
    expect(titles.some((t) => t.startsWith('Coupling M_bj'))).toBe(true);
    expect(await page.locator('[data-entry="m"]').getAttribute('class')).toBe('entry');
    expect(await page.locator('[data-entry="m"] .math').getAttribute('aria-label')).toBe('m = 224');
    await page.waitForSelector('[data-entry="f_x"] .katex');
    await page
      .locator('#equations')
      .screenshot({ path: join(SCREENSHOTS, 'floating-equations.png') });
    await page.waitForSelector('#sim-play:not([disabled])');
    expect(await page.locator('#floating-base legend').textContent()).toMatch(
      /Floating base "bus"/,
    );
    // the base's fields are named where they show, and stay inside the Robot panel
    expect(await page.locator('#floating-base .base-name').allTextContents()).toEqual([
      'm',
      'COM',
      'I',
    ]);
    expect(await page.locator('.settings .gravity legend').first().textContent()).toBe(
      'Gravity (world frame)',
    );
    for (const width of [1280, 1440]) {
      await page.setViewportSize({ width, height: 1100 });
      const overflow = await page.evaluate(() => {
        const f = document.getElementById('floating-base')!.getBoundingClientRect();
        const panel = document.querySelector('section.editor')!.getBoundingClientRect();
        return f.right - panel.right;
      });
      expect(overflow, `at ${width} px wide`).toBeLessThanOrEqual(0);
    }
    await page
      .locator('#form .settings')
      .screenshot({ path: join(SCREENSHOTS, 'floating-form.png') });
    expect(await page.locator('.slider label').allTextContents()).toEqual([
      'shoulder_yaw',
      'shoulder_pitch',
      'elbow',
    ]);
    await page.fill('#sim-qd0', '2, -1.5, 2.5');
    const before = await basePose(page);
    expect(before).toEqual([0, 0, 0, 0, 0, 0, 1]);
    await page.click('#sim-play');
    await page.waitForTimeout(1500);
    await page.click('#sim-play'); // pause
    await page.waitForSelector('#view3d[data-sim="paused"]');
    const after = await basePose(page);
    // the base turned (its quaternion's vector part is no longer 0) and drifted
    expect(Math.hypot(after[3]!, after[4]!, after[5]!)).toBeGreaterThan(1e-3);
    expect(Math.hypot(after[3]!, after[4]!, after[5]!, after[6]!)).toBeCloseTo(1, 3);
    const momentum = (await page.locator('#sim-momentum').textContent()) ?? '';
    const change = Number(/largest relative change from the start ([\d.e+-]+)/.exec(momentum)![1]);
    expect(change).toBeLessThan(1e-9);
    expect(await page.locator('#sim-momentum-plot').isVisible()).toBe(true);
    expect(await page.locator('#sim-momentum-plot svg, #sim-momentum-plot canvas').count()).toBe(1);
    await page.locator('#view3d').screenshot({ path: join(SCREENSHOTS, 'floating-satellite.png') });
    expect(errors).toEqual([]);
    await page.close();
  });

  it('the Solo-12 quadruped falls at g with its joints held, named after the URDF', async () => {
    const { page, errors } = await open();
    await choose(page, 'solo12-floating');
    expect(await page.locator('#status').textContent()).toMatch(
      /12 joints on a floating base, [\d,]+ terms; derived in/,
    );
    await page.waitForSelector('#sim-play:not([disabled])');
    expect((await page.locator('.slider label').allTextContents()).slice(0, 3)).toEqual([
      'FL_HAA',
      'FL_HFE',
      'FL_KFE',
    ]);
    // gains for its 0.15 kg legs (the default 100, 20 make them stiffer than a 1 ms step)
    await page.selectOption('#sim-torque', 'pd');
    await page.fill('#sim-kp', '2');
    await page.fill('#sim-kd', '0.05');
    await page.click('#sim-play');
    await page.waitForTimeout(800);
    await page.click('#sim-play');
    await page.waitForSelector('#view3d[data-sim="paused"]');
    const [x, y, z] = await basePose(page);
    const t = Number(/t = ([\d.]+) s/.exec((await page.locator('#sim-time').textContent())!)![1]);
    // the centre of mass falls as ½ g t²; the base with it, give or take the legs' swing
    expect(z!).toBeLessThan(-0.5 * 9.81 * t * t * 0.8);
    expect(Math.hypot(x!, y!)).toBeLessThan(0.05);
    expect(errors).toEqual([]);
    await page.close();
  });

  it('Open URDF with "floating base" makes the root link free', async () => {
    const { page, errors } = await open();
    await page.check('#urdf-floating');
    await page.setInputFiles('#urdf-file', join(URDF, 'solo12.urdf'));
    await page.waitForFunction(() =>
      document.querySelector('#notice')?.textContent?.includes('Imported'),
    );
    expect(await page.locator('#notice').textContent()).toMatch(
      /Imported solo12\.urdf: 12 joints on a floating base/,
    );
    await page.waitForSelector('#floating-base');
    await page.waitForSelector('#sim-play:not([disabled])', { timeout: 60_000 });
    // the code of a floating robot: q of 7 + n
    await page.click('#code-panel summary');
    await page.waitForSelector('#code-panel[data-generated="c"]', { timeout: 60_000 });
    expect(await page.locator('#code-panel .code-output').textContent()).toMatch(
      /Floating base \(Pinocchio's free-flyer\): q = \[x y z qx qy qz qw, the 12 joints\]/,
    );
    expect(errors).toEqual([]);
    await page.close();
  });
});
