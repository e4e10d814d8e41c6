/**
 * The page in real headless Chromium: examples, editing, errors, sharing, hostile links,
 * cancellation; a screenshot of the main view is kept under tests/e2e/__screenshots__/.
 */
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import type { Page } from 'playwright-core';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { encodeRobot } from '../../src/robot/url-codec';
import { planarArm } from '../helpers/planar-arm';
import { ROOT, SCREENSHOTS, useBrowser } from './browser';

const env = useBrowser({ beforeAll, afterAll });

async function open(
  hash = '',
  viewport = { width: 1280, height: 800 },
): Promise<{ page: Page; errors: string[] }> {
  const page = await env.browser().newPage({ viewport });
  const errors: string[] = [];
  page.on('pageerror', (e) => errors.push(e.message));
  page.on('dialog', (d) => {
    errors.push(`dialog: ${d.message()}`);
    void d.dismiss();
  });
  await page.goto(env.site().url + hash);
  await page.waitForSelector('body[data-ready="true"]');
  return { page, errors };
}

/** Waits for derivation number > `after` and a typeset equation. */
async function derived(page: Page, after = 0, timeout = 60_000): Promise<number> {
  await page.waitForFunction((a) => Number(document.body.dataset.derived ?? 0) > a, after, {
    timeout,
  });
  await page.waitForSelector('.entry .math.typeset, .entry .math.preview', { timeout });
  return Number(await page.evaluate(() => document.body.dataset.derived));
}

const firstEquation = (page: Page) =>
  page.locator('[data-entry="tau1"] .math').getAttribute('aria-label');

describe('the page', () => {
  it("loads the paper's robot and typesets its equations", async () => {
    const { page, errors } = await open();
    await derived(page);
    expect(await page.locator('#f-name').inputValue()).toContain('Stanford');
    expect(await page.locator('[data-entry="tau3"] .math').getAttribute('aria-label')).toContain(
      '(Ia3 + M3)*qdd3',
    );
    expect(await page.locator('.entry .katex').count()).toBeGreaterThan(3);
    await page.screenshot({ path: join(SCREENSHOTS, 'main-view.png') });
    expect(errors).toEqual([]);
    await page.close();
  });

  it('derives every example from the menu', async () => {
    const { page, errors } = await open();
    let gen = await derived(page);
    const ids = await page
      .locator('#example option')
      .evaluateAll((os) => os.map((o) => (o as HTMLOptionElement).value));
    expect(ids.length).toBeGreaterThanOrEqual(9);
    // start from another robot, so that selecting the first example is a change
    await page.selectOption('#example', ids[1]!);
    gen = await derived(page, gen);
    for (const id of ids) {
      const doc = JSON.parse(readFileSync(join(ROOT, 'examples', `${id}.json`), 'utf8'));
      await page.selectOption('#example', id);
      gen = await derived(page, gen, 90_000);
      expect(await page.locator('.entry[data-entry^="tau"]').count(), id).toBe(doc.links.length);
      // a floating base's closed form: the base's six rows (f_x … n_z) before the joints'
      if (doc.base === 'floating')
        expect(await page.locator('.entry[data-entry="n_z"]').count(), id).toBe(1);
    }
    expect(errors).toEqual([]);
    await page.close();
  });

  it('re-derives when a cell is edited', async () => {
    const { page } = await open();
    const gen = await derived(page);
    const before = await firstEquation(page);
    await page.fill('#f-links-1-d', 'D2 + L');
    await derived(page, gen);
    const after = await firstEquation(page);
    expect(after).not.toBe(before);
    expect(after).toContain('L');
    expect(await page.locator('#v-L').count()).toBe(1); // the new symbol is listed
    await page.close();
  });

  it('marks a bad cell with its message and keeps working', async () => {
    const { page, errors } = await open();
    await derived(page);
    await page.fill('#f-links-1-alpha', 'foo(3)');
    await expect
      .poll(() => page.locator('#f-links-1-alpha-err').textContent())
      .toContain('unknown function "foo"');
    expect(await page.locator('#f-links-1-alpha').getAttribute('aria-invalid')).toBe('true');
    await page.fill('#f-links-1-alpha', '2*(pi');
    await expect
      .poll(() => page.locator('#f-links-1-alpha-err').textContent())
      .toContain('cannot parse');
    await page.fill('#f-links-1-alpha', 'pi/2');
    await expect.poll(() => page.locator('#f-links-1-alpha-err').textContent()).toBe('');
    expect(errors).toEqual([]);
    await page.close();
  });

  it('opens a shared link with the same robot', async () => {
    const doc = JSON.parse(readFileSync(join(ROOT, 'examples', 'planar-3r.json'), 'utf8'));
    const { page } = await open(`#r=${encodeRobot(doc)}`);
    await derived(page);
    expect(await page.locator('#f-name').inputValue()).toBe(doc.name);
    expect(await page.locator('.entry[data-entry^="tau"]').count()).toBe(3);
    expect(await page.locator('#notice').isHidden()).toBe(true);
    // the page's own link round-trips too
    await page.fill('#f-links-0-a', 'l1 + 0.1');
    await page.waitForFunction(() => location.hash.startsWith('#r=1.'));
    const url = await page.evaluate(() => location.href);
    const again = await env.browser().newPage();
    await again.goto(url);
    await again.waitForSelector('body[data-ready="true"]');
    expect(await again.locator('#f-links-0-a').inputValue()).toBe('l1 + 0.1');
    await again.close();
    await page.close();
  });

  const hostile: [string, string][] = [
    ['truncated', `#r=${encodeRobot({ links: [{ type: 'R', mass: 1 }] }).slice(0, 12)}`],
    ['corrupted', '#r=1.%%%%'],
    ['future version', `#r=9.${encodeRobot({ links: [{ type: 'R', mass: 1 }] }).slice(2)}`],
    [
      'script in a name',
      `#r=${encodeRobot({ name: '<img src=x onerror=alert(1)>', links: [{ type: 'R', mass: 1 }] })}`,
    ],
    [
      '__proto__ keys',
      `#r=${encodeRobot(JSON.parse('{"__proto__": {"polluted": 1}, "links": [{"type": "R", "mass": 1}]}'))}`,
    ],
    [
      '1000 links',
      `#r=${encodeRobot({ links: Array.from({ length: 1000 }, () => ({ type: 'R', mass: '1' })) })}`,
    ],
    [
      'a 10 MB string',
      `#r=${encodeRobot({ name: 'x'.repeat(10_000_000), links: [{ type: 'R', mass: 1 }] })}`,
    ],
  ];
  for (const [what, hash] of hostile) {
    it(`opens a hostile link (${what}) with a notice and the default robot`, async () => {
      const { page, errors } = await open(hash);
      await expect.poll(() => page.locator('#notice').isVisible()).toBe(true);
      expect(await page.locator('#notice').textContent()).toMatch(/could not be opened/);
      expect(await page.locator('#f-name').inputValue()).toContain('Stanford');
      await derived(page);
      expect(
        await page.evaluate(() => ({}) as Record<string, unknown>).then((o) => o.polluted),
      ).toBeUndefined();
      expect(await page.evaluate(() => document.querySelectorAll('img').length)).toBe(0);
      expect(errors).toEqual([]);
      await page.close();
    });
  }

  it('shows a long planar chain in its absolute angles (12 links, symbolic)', async () => {
    const { page, errors } = await open(`#r=${encodeRobot(planarArm(12))}`);
    await derived(page);
    expect(await page.locator('[data-entry="phi12"]').count()).toBe(1);
    expect(await page.locator('[data-entry="tauphi12"]').count()).toBe(1);
    expect(await firstEquation(page)).toBe(
      `tau1 = ${Array.from({ length: 12 }, (_, i) => `tauphi${i + 1}`).join(' + ')}`,
    );
    expect(await page.locator('[data-entry="phi3"] .math').getAttribute('aria-label')).toBe(
      'phi3 = q1 + q2 + q3',
    );
    expect(await page.locator('details.eq-section summary').first().textContent()).toContain(
      'Absolute angles φ',
    );
    expect(await page.locator('#status').textContent()).not.toMatch(/budget|error/i);
    expect(errors).toEqual([]);
    await page.close();
  });

  it('shows the equations in joint angles when Angles says so', async () => {
    const { page, errors } = await open(`#r=${encodeRobot(planarArm(5))}`);
    let gen = await derived(page);
    expect(await page.locator('[data-entry="phi5"]').count()).toBe(1);
    await page.selectOption('#coordinates', 'joint');
    gen = await derived(page, gen);
    expect(await page.locator('[data-entry="phi5"]').count()).toBe(0);
    expect(await firstEquation(page)).toMatch(/^tau1 = .*qdd1/);
    await page.selectOption('#coordinates', 'absolute');
    await derived(page, gen);
    expect(await firstEquation(page)).toBe(
      'tau1 = tauphi1 + tauphi2 + tauphi3 + tauphi4 + tauphi5',
    );
    expect(errors).toEqual([]);
    await page.close();
  });

  it('cancels a long derivation (7 joints, fully symbolic) and responds within 200 ms', async () => {
    const { page } = await open();
    await derived(page);
    await page.selectOption('#example', 'panda7-symbolic');
    await page.waitForSelector('#cancel:not([hidden])');
    await page.waitForTimeout(300);
    await page.click('#cancel');
    const t0 = Date.now();
    await page.evaluate(() => new Promise((r) => requestAnimationFrame(() => r(null))));
    const dt = Date.now() - t0;
    expect(dt).toBeLessThan(200);
    expect(await page.locator('#status').textContent()).toContain('Cancelled');
    expect(await page.locator('#cancel').isHidden()).toBe(true);
    // and the page still derives afterwards
    const gen = Number(await page.evaluate(() => document.body.dataset.derived));
    await page.selectOption('#example', 'planar-2r');
    await derived(page, gen);
    await page.close();
  });

  it('works on a narrow screen, with labels on every input', async () => {
    const { page } = await open('', { width: 390, height: 844 });
    await derived(page);
    const unlabeled = await page.evaluate(
      () =>
        [...document.querySelectorAll('input, select')].filter(
          (e) =>
            !e.getAttribute('aria-label') &&
            !(e.id && document.querySelector(`label[for="${e.id}"]`)),
        ).length,
    );
    expect(unlabeled).toBe(0);
    const overflow = await page.evaluate(
      () => document.documentElement.scrollWidth - window.innerWidth,
    );
    expect(overflow).toBeLessThanOrEqual(1);
    await page.keyboard.press('Tab');
    expect(await page.evaluate(() => document.activeElement?.tagName)).toBe('SELECT');
    await page.screenshot({ path: join(SCREENSHOTS, 'narrow-view.png'), fullPage: false });
    await page.close();
  });
});
