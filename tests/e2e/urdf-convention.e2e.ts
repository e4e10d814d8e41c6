/**
 * The urdf convention in the page: the UR5 as URDF joints derives, its table has the
 * URDF columns (x y z, roll pitch yaw, axis), the arm is drawn and plays, the URL carries
 * it; identification and grouped parameters say they need DH frames; switching the
 * convention switches the columns and keeps what was typed.
 */
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { decodeRobot, fragmentValue } from '../../src/robot/url-codec';
import { derivedAfter, SCREENSHOTS, useBrowser } from './browser';
import { join } from 'node:path';

const env = useBrowser({ beforeAll, afterAll });

describe('URDF joints in the page', () => {
  it('the UR5 as URDF joints: columns, equations, 3-D view, simulation and URL', async () => {
    const page = await env.browser().newPage({ viewport: { width: 1440, height: 1000 } });
    const errors: string[] = [];
    page.on('pageerror', (e) => errors.push(e.message));
    await page.goto(env.site().url);
    await page.waitForSelector('body[data-ready="true"]');
    const gen = await derivedAfter(page, 0);
    await page.selectOption('#example', 'ur5-urdf-joints');
    await derivedAfter(page, gen);
    const heads = () => page.locator('table.dh thead th').allTextContents();
    expect(await heads()).toEqual(
      expect.arrayContaining(['x', 'y', 'z', 'roll', 'pitch', 'yaw', 'axis x', 'axis z', 'mass']),
    );
    expect(await heads()).not.toContain('α');
    expect(await page.locator('#f-convention').inputValue()).toBe('urdf');
    expect(await page.locator('.entry[data-entry^="tau"]').count()).toBe(6);
    // the link table's second joint: rpy pitch π/2, axis y, as the URDF has them
    expect(await page.locator('#f-links-1-rpy-1-').inputValue()).toBe('pi/2');
    expect(await page.locator('#f-links-1-axis-1-').inputValue()).toBe('1');
    // the URL holds the document in this convention
    const hash = await page.evaluate(() => location.hash);
    const decoded = decodeRobot(fragmentValue(hash)!);
    if (!decoded.ok) throw new Error(decoded.reason);
    const doc = decoded.doc as { convention: string; links: unknown[] };
    expect(doc.convention).toBe('urdf');
    expect(doc.links[1]).toHaveProperty('axis', ['0', '1', '0']);
    // the arm plays
    await page.waitForSelector('#sim-play:not([disabled])');
    const readouts = () => page.locator('.slider output').allTextContents();
    const before = await readouts();
    await page.click('#sim-play');
    await expect.poll(readouts, { timeout: 20_000 }).not.toEqual(before);
    await page.click('#sim-play');
    await page.locator('#view3d').screenshot({ path: join(SCREENSHOTS, 'ur5-urdf-joints.png') });

    // identification and the grouped parameters work in the joint frames
    await page.click('#identify-panel summary');
    await page.waitForSelector('#identify-panel[data-identified]', { timeout: 60_000 });
    const identified = await page.evaluate(() =>
      document.querySelector('#identify-panel')!.getAttribute('data-identified'),
    );
    expect(Number(identified)).toBeGreaterThan(0);
    await page.click('#code-panel summary');
    await page.waitForSelector('#code-panel[data-generated="c"]', { timeout: 60_000 });
    await page.selectOption('#code-params', 'grouped');
    await expect
      .poll(() => page.locator('#code-panel pre').first().textContent(), { timeout: 30_000 })
      .toContain('grouped');

    // switching to modified DH shows the DH columns; switching back restores the joints
    await page.selectOption('#f-convention', 'modified');
    expect(await heads()).toEqual(expect.arrayContaining(['θ', 'd', 'a', 'α']));
    await page.selectOption('#f-convention', 'urdf');
    expect(await page.locator('#f-links-1-rpy-1-').inputValue()).toBe('pi/2');
    expect(errors).toEqual([]);
    await page.close();
  });
});
