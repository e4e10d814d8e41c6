/**
 * The Steps panel and "Check an answer" in headless Chromium (issue 24): the paper's
 * Stanford arm worked step by step (sections typeset when opened), an answer checked under
 * a step and under an Equations entry (equal, and the paper's misprint not equal, said
 * where), the worked solution downloaded, and a 6-joint robot offered one link at a time.
 */
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import type { Locator } from 'playwright-core';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { derivedAfter, SCREENSHOTS, useBrowser } from './browser';

const env = useBrowser({ beforeAll, afterAll });

async function check(field: Locator, answer: string): Promise<string> {
  // the sections around it open, then the field itself
  await field.evaluate((d) => {
    for (let p = d.parentElement; p; p = p.parentElement)
      if (p instanceof HTMLDetailsElement) p.open = true;
  });
  if (!(await field.evaluate((d) => (d as HTMLDetailsElement).open)))
    await field.locator(':scope > summary').click();
  await field.locator('input.check-answer').fill(answer);
  await field.locator('button[type="submit"]').click();
  await expect.poll(() => field.getAttribute('data-equal'), { timeout: 30_000 }).not.toBeNull();
  return (await field.getAttribute('data-equal'))!;
}

describe('the Steps panel', () => {
  it('works the Stanford arm through; answers are checked; the solution downloads', async () => {
    const context = await env.browser().newContext({
      viewport: { width: 1440, height: 1000 },
      acceptDownloads: true,
    });
    const page = await context.newPage();
    const errors: string[] = [];
    page.on('pageerror', (e) => errors.push(e.message));
    await page.goto(env.site().url);
    await page.waitForSelector('body[data-ready="true"]');
    await derivedAfter(page, 0); // the default robot is the paper's Stanford arm
    await page.waitForSelector('#steps-panel');
    await page.click('#steps-panel summary');
    await page.waitForSelector('#steps-panel[data-ready]', { timeout: 30_000 });
    const sections = page.locator('#steps-panel .steps-section');
    expect(await sections.count()).toBe(9);
    // the last: the tool's Jacobian column by column; its entries are checked as J[r,c]
    const jacobian = sections.nth(8);
    expect(await jacobian.locator(':scope > summary').textContent()).toBe(
      '9. The Jacobian of frame link3, column by column',
    );
    await jacobian.locator(':scope > summary').click();
    const j11 = page.locator('#steps-panel .entry[data-entry="J[1,1]"]');
    await expect.poll(() => j11.locator('.katex').count()).toBeGreaterThan(0);
    const printed = (await j11.locator('.math').getAttribute('aria-label'))!.replace(
      /^J\[1,1\] = /,
      '',
    );
    const jField = page.locator('#steps-panel .check-field[data-check="J[1,1]"]');
    expect(await check(jField, printed)).toBe('true');
    expect(await check(jField, `${printed} + 1`)).toBe('false');
    // the open sections are typeset; the D section when opened
    expect(await sections.nth(0).locator('.katex').count()).toBeGreaterThan(3);
    await sections.nth(3).locator(':scope > summary').click();
    const d11 = page.locator('#steps-panel .entry[data-entry="D11"]');
    await expect.poll(() => d11.locator('.katex').count()).toBeGreaterThan(3);
    expect(await d11.textContent()).toContain('Tr');
    // an answer under a step: D22 as corrected, then as the paper misprinted it
    const field = page.locator('#steps-panel .check-field[data-check="D22"]');
    expect(await check(field, 'IYY2 + IYY3 + q3*M3*(q3 + 2*Z3) + Ia2')).toBe('true');
    expect(await check(field, 'IYY2 + IYY3 + q3*M3*(q3 + Z3) - Ia2')).toBe('false');
    expect(await field.locator('.check-result').textContent()).toMatch(/sign of Ia2 flipped/);
    expect(await field.locator('.check-result .katex').count()).toBe(1);
    // a bad answer: a message, not a stack trace
    expect(await check(field, 'tan(q2)')).toBe('error');
    expect(await field.locator('.check-result').textContent()).toMatch(/unknown function "tan"/);
    // under an entry of the Equations panel, in another written form
    const g3 = page.locator('#equations .check-field[data-check="G3"]');
    expect(await check(g3, 'M3*G*sin(q2 + pi/2)')).toBe('true');
    await page
      .locator('#steps-panel')
      .screenshot({ path: join(SCREENSHOTS, 'steps-stanford-1988.png') });
    // the worked solution
    const [dl] = await Promise.all([page.waitForEvent('download'), page.click('#steps-download')]);
    expect(dl.suggestedFilename()).toMatch(/worked-solution\.tex$/);
    const tex = readFileSync((await dl.path())!, 'utf8');
    expect(tex).toContain('\\tag{2.6}');
    expect(tex).toContain('\\subsection*{Problem}');
    expect(errors).toEqual([]);
    await context.close();
  });

  it('offers a 6-joint robot one link at a time', async () => {
    const page = await env.browser().newPage({ viewport: { width: 1280, height: 900 } });
    await page.goto(env.site().url);
    await page.waitForSelector('body[data-ready="true"]');
    const gen = await derivedAfter(page, 0);
    await page.selectOption('#example', 'puma560');
    await derivedAfter(page, gen);
    await page.click('#steps-panel summary');
    await page.waitForSelector('#steps-panel[data-ready]', { timeout: 30_000 });
    expect(await page.locator('#steps-link').isVisible()).toBe(true);
    // the last link first: its D row, D61 … D66
    expect(
      await page
        .locator('#steps-panel .entry[data-entry^="D"]')
        .evaluateAll((es) => es.map((e) => e.getAttribute('data-entry'))),
    ).toEqual(['D61', 'D62', 'D63', 'D64', 'D65', 'D66']);
    await page.selectOption('#steps-link', { value: '1' }); // link 2
    await expect
      .poll(() => page.locator('#steps-panel .entry[data-entry="D21"]').count(), {
        timeout: 30_000,
      })
      .toBe(1);
    await page.close();
  });
});
