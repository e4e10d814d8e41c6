/**
 * Robots that branch, in the page (issue 21): the two-branch example derives with D
 * block-diagonal (its zeros shown), its parent column edits the tree, it simulates and its
 * view draws both branches; two Panda arms on a torso, dropped as one URDF, import whole; a
 * 101-joint dual-arm mobile manipulator imports, is drawn and simulates, its sliders named after
 * its joints and its import notes summarized.
 */
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import type { Page } from 'playwright-core';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { mobileManipulatorUrdf } from '../helpers/mobile-manipulator';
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

const open = () => openPage(env);
const label = (page: Page, entry: string) =>
  page.locator(`.entry[data-entry="${entry}"] .math`).getAttribute('aria-label');

describe('trees in the page', () => {
  it('the two-branch example: D block-diagonal, a parent column, a simulation of both branches', async () => {
    const page = await open();
    const errors: string[] = [];
    page.on('pageerror', (e) => errors.push(e.message));
    let gen = await derivedCount(page);
    await page.selectOption('#example', 'two-branch');
    await derivedAfter(page, gen);
    expect(await page.locator('.entry[data-entry^="tau"]').count()).toBe(6);
    // the 2R's joints and the SCARA's do not couple
    for (const e of ['D13', 'D14', 'D23', 'D26']) expect(await label(page, e)).toBe(`${e} = 0`);
    expect(await label(page, 'D12')).not.toBe('D12 = 0');
    // the parent column: link 3 hangs from the base; link 2 from link 1 (the default)
    expect(await page.locator('#f-links-2-parent').inputValue()).toBe('0');
    expect(await page.locator('#f-links-1-parent').inputValue()).toBe('');
    expect(await page.locator('#f-links-1-parent').getAttribute('placeholder')).toBe('1');
    // the URL carries the tree
    expect(await page.evaluate(() => location.hash)).toMatch(/^#r=1\./);
    // the SCARA's first link moved onto the 2R's tip: now they couple
    gen = await derivedCount(page);
    await page.fill('#f-links-2-parent', '2');
    await page.click('#derive');
    await derivedAfter(page, gen);
    expect(await label(page, 'D13')).not.toBe('D13 = 0');
    await page.fill('#f-links-2-parent', '0');
    gen = await derivedCount(page);
    await page.click('#derive');
    await derivedAfter(page, gen);
    // it plays
    await page.waitForSelector('#sim-play:not([disabled])', { timeout: 60_000 });
    const readouts = () => page.locator('.slider output').allTextContents();
    const before = await readouts();
    await page.click('#sim-play');
    await expect.poll(readouts, { timeout: 20_000 }).not.toEqual(before);
    await page.click('#sim-play');
    await page.locator('#view3d').screenshot({ path: join(SCREENSHOTS, 'two-branch.png') });
    expect(errors).toEqual([]);
    await page.close();
  });

  it('a 101-joint dual-arm mobile manipulator: imported, drawn, simulated, its joints named', async () => {
    const page = await open();
    const errors: string[] = [];
    page.on('pageerror', (e) => errors.push(e.message));
    const t0 = Date.now();
    await dropFile(page, 'dual_arm_mobile.urdf', mobileManipulatorUrdf(101));
    await expect
      .poll(() => page.locator('#notice').textContent(), { timeout: 20_000 })
      .toContain('Imported dual_arm_mobile.urdf: 101 joints (the whole tree).');
    // the notes summarized: counts in the line, the names behind a disclosure
    const notice = page.locator('#notice');
    expect(await notice.locator('details.import-notes').count()).toBe(1);
    expect(await notice.locator('details.import-notes').getAttribute('open')).toBeNull();
    expect(await notice.textContent()).toMatch(
      /[Ll]inks merged rigidly into the joints' links \(\d+\)/,
    );
    // the sliders read the URDF's joint names
    await page.waitForSelector('#sim-play:not([disabled])', { timeout: 60_000 });
    const ready = Date.now() - t0;
    const labels = await page.locator('.slider label').allTextContents();
    expect(labels).toHaveLength(101);
    expect(labels[0]).toBe('wheel_left_joint');
    expect(labels).toContain('arm_left_7_joint');
    // drawn, and it plays
    const readouts = () => page.locator('.slider output').allTextContents();
    const before = await readouts();
    await page.click('#sim-play');
    await expect.poll(readouts, { timeout: 30_000 }).not.toEqual(before);
    await page.click('#sim-play');
    await page.locator('#view3d').screenshot({ path: join(SCREENSHOTS, 'mobile-manipulator.png') });
    console.log(`101-joint robot: ready to play ${ready} ms after the drop`);
    expect(errors).toEqual([]);
    await page.close();
  });

  it('two Panda arms on a torso, dropped as one URDF: 14 joints, imported whole', async () => {
    const page = await open();
    const gen = await derivedCount(page);
    const text = readFileSync(join(ROOT, 'tests', 'fixtures', 'urdf', 'dual-panda.urdf'), 'utf8');
    const t0 = Date.now();
    await dropFile(page, 'dual-panda.urdf', text);
    await derivedAfter(page, gen);
    await page.waitForSelector(
      '[data-entry="tau1"] .math.typeset, [data-entry="tau1"] .math.preview',
    );
    console.log(
      `dual-panda.urdf dropped -> tau1 shown: ${Date.now() - t0} ms (incl. the test's own polling)`,
    );
    expect(await page.locator('.entry[data-entry^="tau"]').count()).toBe(14);
    expect(await page.locator('#notice').textContent()).toContain('14 joints (the whole tree)');
    // the left arm's joints do not couple with the right arm's
    expect(await label(page, 'D18')).toBe('D18 = 0');
    await page.close();
  });
});
