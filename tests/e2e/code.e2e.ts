/**
 * The Code panel end to end: C for the PUMA 560 generated in the worker, highlighted,
 * counted, copied and downloaded (a .zip of robot.h and robot.c that gcc compiles); the
 * SymPy figures beside the symbolic PUMA's counts, and under them over the grouped
 * parameters; the compact form typeset.
 */
import { spawnSync } from 'node:child_process';
import { mkdtempSync, readFileSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { strFromU8, unzipSync } from 'fflate';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { derivedAfter, SCREENSHOTS, useBrowser } from './browser';

const env = useBrowser({ beforeAll, afterAll });

describe('the Code panel', () => {
  it('generates C for the PUMA 560: highlighted, counted, copied and downloaded', async () => {
    const context = await env.browser().newContext({ viewport: { width: 1440, height: 1000 } });
    await context.grantPermissions(['clipboard-read', 'clipboard-write']);
    const page = await context.newPage();
    const errors: string[] = [];
    page.on('pageerror', (e) => errors.push(e.message));
    await page.goto(env.site().url);
    await page.waitForSelector('body[data-ready="true"]');
    let gen = await derivedAfter(page, 0);
    await page.selectOption('#example', 'puma560');
    gen = await derivedAfter(page, gen);
    await page.waitForSelector('#code-panel');
    await page.click('#code-panel summary');
    await page.waitForSelector('#code-panel[data-generated="c"]', { timeout: 60_000 });
    const code = page.locator('.code-file[data-file="robot.c"] code');
    expect(await code.textContent()).toContain('void robot_tau(const double *q');
    expect(await code.locator('span').count()).toBeGreaterThan(50); // highlighted
    const rows = await page
      .locator('table.code-counts tr[data-fn]')
      .evaluateAll((rs) => rs.map((r) => r.getAttribute('data-fn')));
    expect(rows).toEqual(['tau', 'M', 'G', 'Cqd', 'C', 'fd']);
    const tauMul = Number(await page.locator('tr[data-fn="tau"] td').first().textContent());
    expect(tauMul).toBeGreaterThan(100);

    await page.click('.code-file[data-file="robot.c"] button:has-text("Copy")');
    await expect
      .poll(() => page.evaluate(() => navigator.clipboard.readText()))
      .toContain('void robot_fd(');

    const [download] = await Promise.all([
      page.waitForEvent('download'),
      page.click('#code-download'),
    ]);
    expect(download.suggestedFilename()).toBe('robot-c.zip');
    const files = unzipSync(readFileSync((await download.path())!));
    expect(Object.keys(files).sort()).toEqual(['robot.c', 'robot.h']);
    const dir = mkdtempSync(join(tmpdir(), 'dynagen-e2e-code-'));
    for (const [name, data] of Object.entries(files))
      writeFileSync(join(dir, name), strFromU8(data));
    const cc = spawnSync(
      'gcc',
      ['-std=c99', '-O2', '-Wall', '-Wextra', '-pedantic', '-Werror', '-c', 'robot.c'],
      { cwd: dir, encoding: 'utf8' },
    );
    expect(cc.stderr).toBe('');
    expect(cc.status).toBe(0);
    await page.screenshot({ path: join(SCREENSHOTS, 'code-panel-puma560.png'), fullPage: false });

    // the symbolic PUMA: its τ count beside SymPy's
    await page.selectOption('#example', 'puma560-symbolic');
    await derivedAfter(page, gen);
    await expect
      .poll(() => page.locator('tr[data-fn="tau"] td').last().textContent(), { timeout: 60_000 })
      .toBe('432 / 344');
    // over the grouped parameters: at most 0.8× SymPy's τ, and the function that makes them
    await page.selectOption('#code-params', 'grouped');
    await page.waitForSelector('#code-panel[data-generated="c"][data-params="grouped"]', {
      timeout: 60_000,
    });
    const cells = await page.locator('tr[data-fn="tau"] td').allTextContents();
    expect(Number(cells[0])).toBeLessThanOrEqual(0.8 * 432);
    expect(Number(cells[1])).toBeLessThanOrEqual(0.8 * 344);
    expect(await page.locator('tr[data-fn="grouped"]').count()).toBe(1);
    expect(await page.locator('.code-file[data-file="robot.h"] code').textContent()).toContain(
      'void robot_grouped(const double *ps, double *p);',
    );
    // over the base parameters of identification: the same, and the header says so
    await page.selectOption('#code-params', 'base');
    await page.waitForSelector('#code-panel[data-generated="c"][data-params="base"]', {
      timeout: 60_000,
    });
    const header = await page.locator('.code-file[data-file="robot.h"] code').textContent();
    expect(header).toContain('p holds the base parameters of dynagen identify');
    expect(header).toContain('ZZ1R');
    const base = await page.locator('tr[data-fn="tau"] td').allTextContents();
    expect(Number(base[0])).toBeLessThanOrEqual(0.8 * 432);
    expect(Number(base[1])).toBeLessThanOrEqual(0.8 * 344);

    // the compact form, typeset
    await page.selectOption('#code-lang', 'compact');
    await page.waitForSelector('#code-panel[data-generated="compact"]', { timeout: 60_000 });
    expect(await page.locator('.compact-lines .katex').count()).toBeGreaterThan(50);
    expect(
      await page.locator('.code-file[data-file="robot-recursion.txt"] code').textContent(),
    ).toContain('tau6 = ');
    // a narrow screen: the panel fits
    await page.setViewportSize({ width: 390, height: 844 });
    await expect
      .poll(() => page.evaluate(() => document.documentElement.scrollWidth - window.innerWidth))
      .toBeLessThanOrEqual(1);
    await page.setViewportSize({ width: 1440, height: 1000 });
    // an invalid cell: no stale code, a message; fixed, the code comes back
    await page.fill('#f-links-1-alpha', 'foo(3)');
    await expect
      .poll(() => page.locator('#code-panel .code-controls [role="status"]').textContent())
      .toBe('Fix the invalid fields to generate code.');
    expect(await page.locator('.code-file').count()).toBe(0);
    await page.fill('#f-links-1-alpha', '0');
    await page.waitForSelector('#code-panel[data-generated="compact"]', { timeout: 60_000 });
    expect(errors).toEqual([]);
    await context.close();
  });

  it('offers the derivatives, C++ and CasADi: counted, and the C++ compiles', async () => {
    const context = await env.browser().newContext({ viewport: { width: 1440, height: 1000 } });
    const page = await context.newPage();
    const errors: string[] = [];
    page.on('pageerror', (e) => errors.push(e.message));
    await page.goto(env.site().url);
    await page.waitForSelector('body[data-ready="true"]');
    const gen = await derivedAfter(page, 0);
    await page.selectOption('#example', 'ur5');
    await derivedAfter(page, gen);
    await page.click('#code-panel summary');
    await page.waitForSelector('#code-panel[data-generated="c"]', { timeout: 60_000 });
    // the derivatives are offered, not checked until asked for
    expect(await page.isChecked('#code-fn-dtau')).toBe(false);
    await page.check('#code-fn-dtau');
    await page.check('#code-fn-dfd');
    await page.selectOption('#code-lang', 'cpp');
    await page.waitForSelector('#code-panel[data-generated="cpp"]', { timeout: 60_000 });
    await expect
      .poll(() =>
        page
          .locator('table.code-counts tr[data-fn]')
          .evaluateAll((rs) => rs.map((r) => r.getAttribute('data-fn'))),
      )
      .toEqual(['tau', 'M', 'G', 'Cqd', 'C', 'fd', 'dtau', 'dfd']);
    const dtauMul = Number(await page.locator('tr[data-fn="dtau"] td').first().textContent());
    const tauMul = Number(await page.locator('tr[data-fn="tau"] td').first().textContent());
    expect(dtauMul).toBeGreaterThan(tauMul);
    const [download] = await Promise.all([
      page.waitForEvent('download'),
      page.click('#code-download'),
    ]);
    expect(download.suggestedFilename()).toBe('robot.hpp');
    const dir = mkdtempSync(join(tmpdir(), 'dynagen-e2e-cpp-'));
    writeFileSync(join(dir, 'robot.hpp'), readFileSync((await download.path())!, 'utf8'));
    writeFileSync(
      join(dir, 'main.cpp'),
      '#include "robot.hpp"\nint main() { double q[6] = {0}, a[36], b[36]; robot::tau_derivatives(q, q, q, q, a, b); return a[0] > 1e300; }\n',
    );
    const cc = spawnSync(
      'g++',
      ['-std=c++17', '-Wall', '-Wextra', '-pedantic', '-Werror', 'main.cpp'],
      {
        cwd: dir,
        encoding: 'utf8',
      },
    );
    expect(cc.stderr).toBe('');
    expect(cc.status).toBe(0);
    // CasADi: one Python module with functions()
    await page.selectOption('#code-lang', 'casadi');
    await page.waitForSelector('#code-panel[data-generated="casadi"]', { timeout: 60_000 });
    const module = await page.locator('.code-file[data-file="robot.py"] code').textContent();
    expect(module).toContain('import casadi as ca');
    expect(module).toContain('def fd_derivatives(q, qd, tau, p=()):');
    expect(module).toContain('def functions(sym=ca.SX):');
    expect(errors).toEqual([]);
    await context.close();
  });
});
