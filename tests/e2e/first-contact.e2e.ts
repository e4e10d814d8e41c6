/**
 * The page's rough edges a new user met (issue "first contact"), each as it was seen in
 * Chromium at 1440×1000: a stale Symbols table, a stale "Nothing to simulate" message, raw
 * LaTeX before typesetting, equations cut off at the panel's edge, DH columns out of sight.
 */
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import type { Page } from 'playwright-core';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { derive } from '../../src/dynamics/derive';
import { latexDocument } from '../../src/dynamics/latex-document';
import { buildReport } from '../../src/dynamics/report';
import { parseRobotOrThrow } from '../../src/robot/parse';
import { derivedAfter, ROOT, SCREENSHOTS, useBrowser } from './browser';

const env = useBrowser({ beforeAll, afterAll });

async function open(viewport = { width: 1440, height: 1000 }): Promise<Page> {
  const page = await env.browser().newPage({ viewport });
  await page.goto(env.site().url);
  await page.waitForSelector('body[data-ready="true"]');
  await derivedAfter(page, 0);
  return page;
}

async function choose(page: Page, id: string): Promise<void> {
  const gen = Number(await page.evaluate(() => document.body.dataset.derived ?? 0));
  await page.selectOption('#example', id);
  await derivedAfter(page, gen);
}

const example = (id: string) =>
  parseRobotOrThrow(JSON.parse(readFileSync(join(ROOT, 'examples', `${id}.json`), 'utf8')));
const symbolsOf = (id: string) => example(id).symbols;

const shownSymbols = (page: Page) =>
  page.locator('#values .value label').evaluateAll((ls) => ls.map((l) => l.textContent));

describe('first contact', () => {
  it("the Symbols table is always the current robot's", async () => {
    const page = await open();
    expect(await shownSymbols(page)).toEqual(symbolsOf('stanford-1988'));
    await choose(page, 'puma560');
    expect(await shownSymbols(page)).toEqual([]);
    expect(await page.locator('#values').textContent()).toContain('no symbols');
    await choose(page, 'puma560-symbolic');
    expect(await shownSymbols(page)).toEqual(symbolsOf('puma560-symbolic'));
    await choose(page, 'stanford-1988');
    expect(await shownSymbols(page)).toEqual(symbolsOf('stanford-1988'));
    await page.close();
  });

  it('the simulation message follows the state: none once the equations are derived', async () => {
    const page = await open();
    const play = page.locator('#view3d button', { hasText: 'Play' });
    const message = page.locator('#view3d .sim-message');
    for (const id of ['puma560', 'planar-2r']) {
      await choose(page, id);
      await expect.poll(() => play.isEnabled(), { timeout: 30_000 }).toBe(true);
      expect(await message.isVisible()).toBe(false);
      expect(await message.textContent()).toBe('');
    }
    await page.close();
  });

  it('entries not typeset yet show their plain text, never LaTeX source', async () => {
    const page = await open();
    await choose(page, 'puma560');
    const pending = await page.locator('.entry .math:not(.typeset)').evaluateAll((ms) =>
      ms.map((m) => ({
        shown: m.textContent ?? '',
        label: m.getAttribute('aria-label') ?? '',
      })),
    );
    expect(pending.length).toBeGreaterThan(10); // D, C and G below the fold
    for (const { shown, label } of pending) {
      expect(shown).not.toMatch(/\\|_\{|\^\{/);
      const start = shown.replace(/…$/, '');
      expect(label.startsWith(start), `${shown} is the start of ${label}`).toBe(true);
    }
    await page.close();
  });

  for (const viewport of [
    { width: 1440, height: 1000 },
    { width: 390, height: 844 },
  ]) {
    it(`every equation entry fits its panel (${viewport.width} px): long ones break into lines`, async () => {
      const page = await open(viewport);
      await choose(page, 'puma560');
      const tau = page.locator('.entry[data-entry^="tau"] .math');
      // the first entries are typeset at once, the others as they come into view
      await expect.poll(() => tau.count()).toBe(6);
      for (let k = 0; k < 6; k++) {
        await tau.nth(k).scrollIntoViewIfNeeded();
        await expect
          .poll(() => tau.nth(k).evaluate((m) => m.classList.contains('typeset')))
          .toBe(true);
      }
      await tau.first().scrollIntoViewIfNeeded();
      const widths = await tau.evaluateAll((ms) =>
        ms.map((m) => ({
          scroll: m.scrollWidth,
          client: m.clientWidth,
          lines: m.querySelectorAll('.katex-base').length,
        })),
      );
      expect(widths).toHaveLength(6);
      for (const w of widths) expect(w.scroll).toBeLessThanOrEqual(w.client + 1);
      // τ1 of the PUMA is long: it is broken into many lines, not one line cut off
      expect(widths[0]!.lines).toBeGreaterThan(20);
      await page.screenshot({ path: join(SCREENSHOTS, `puma560-equations-${viewport.width}.png`) });
      await page.close();
    });
  }

  it('every column of the DH table is reachable, with a visible cue for those out of sight', async () => {
    const page = await open();
    const wrap = page.locator('.table-wrap');
    const hint = page.locator('.scroll-hint');
    await expect.poll(() => hint.isVisible()).toBe(true);
    const hidden = (await hint.getAttribute('data-hidden'))!.split(',');
    expect(hidden).toEqual(expect.arrayContaining(['COM z', 'Ixx', 'Iyz', 'Ia']));
    expect(await hint.textContent()).toContain('More columns →');
    // the cue scrolls to them
    await hint.click();
    await expect.poll(() => wrap.evaluate((w) => w.scrollLeft)).toBeGreaterThan(100);
    // every header and every cell of the last row can be brought into sight
    const box = (await wrap.boundingBox())!;
    for (const sel of ['thead th', 'tbody tr:last-child input']) {
      const cells = page.locator(`.table-wrap ${sel}`);
      const count = await cells.count();
      expect(count).toBeGreaterThan(10);
      for (let k = 0; k < count; k++) {
        await cells.nth(k).scrollIntoViewIfNeeded();
        const b = (await cells.nth(k).boundingBox())!;
        expect(b.x).toBeGreaterThanOrEqual(box.x - 1);
        expect(b.x + b.width).toBeLessThanOrEqual(box.x + box.width + 1);
      }
    }
    // scrolled to the end, the cue names what is now out of sight on the left
    await wrap.evaluate((w) => (w.scrollLeft = w.scrollWidth));
    await expect.poll(() => hint.textContent()).toContain('← More columns');
    await page.close();
  });

  it('Download .tex gives the document that the LaTeX tests compile (PUMA 560)', async () => {
    const page = await open();
    await choose(page, 'puma560');
    const [download] = await Promise.all([
      page.waitForEvent('download'),
      page.click('button:has-text("Download .tex")'),
    ]);
    expect(download.suggestedFilename()).toMatch(/^puma-560.*\.tex$/);
    const text = readFileSync((await download.path())!, 'utf8');
    expect(text).toBe(latexDocument(buildReport(derive(example('puma560')))));
    await page.close();
  });
});
