/**
 * URDF in the page: Open URDF… (the file picker) and a file dropped on the editor import
 * the robot in the browser, show the importer's notes, derive it and put it in the URL;
 * a bad file gives its message; Download URDF writes a file that imports back, and for an
 * imported robot the user's own file (byte for byte unchanged; after a geometry edit, a new
 * file and a status line saying why).
 */
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { importUrdf } from '../../src/urdf/urdf-import';
import { derivedAfter, derivedCount, dropFile, openPage, ROOT, useBrowser } from './browser';

const env = useBrowser({ beforeAll, afterAll });
const URDF = join(ROOT, 'tests', 'fixtures', 'urdf');

const open = () => openPage(env);

describe('URDF in the page', () => {
  it('Open URDF… imports the UR5, derives it and puts it in the URL', async () => {
    const page = await open();
    const gen = await derivedCount(page);
    await page.setInputFiles('#urdf-file', join(URDF, 'ur5_robot.urdf'));
    await derivedAfter(page, gen);
    expect(await page.locator('#notice').textContent()).toMatch(
      /^Imported ur5_robot\.urdf: 6 joints\. Links merged rigidly/,
    );
    expect(await page.locator('.entry[data-entry^="tau"]').count()).toBe(6);
    expect(await page.locator('#f-name').inputValue()).toContain('ur5');
    expect(await page.evaluate(() => location.hash)).toMatch(/^#r=1\./);
    await page.close();
  });

  it('a URDF dropped on the editor is imported; a bad one says why', async () => {
    const page = await open();
    await dropFile(page, 'broken.urdf', '<robot name="x"><link name="a">');
    await expect
      .poll(() => page.locator('#notice').textContent())
      .toMatch(/^broken\.urdf: not well-formed XML/);
    // a tree: imported whole (the arm and both fingers), one chain a click away
    let gen = await derivedCount(page);
    await dropFile(page, 'panda.urdf', readFileSync(join(URDF, 'panda.urdf'), 'utf8'));
    await expect
      .poll(() => page.locator('#notice').textContent())
      .toContain('Imported panda.urdf: 9 joints (the whole tree)');
    await derivedAfter(page, gen);
    // finger 2 mimics finger 1 (issue 33): the equations are in the 8 independent joints
    expect(await page.locator('.entry[data-entry^="tau"]').count()).toBe(8);
    expect(await page.locator('#coupling-note').textContent()).toMatch(
      /^coupled \(mimic\): the equations are in the 8 independent joints 1, 2, 3, 4, 5, 6, 7, 8; q9 = q8 \("panda_finger_joint2"\), replaced\.$/,
    );
    expect(await page.locator('.slider').count()).toBe(8);
    const tips = await page
      .locator('#urdf-tip option')
      .evaluateAll((os) => os.map((o) => o.textContent));
    expect(tips).toEqual(expect.arrayContaining(['panda_leftfinger', 'panda_rightfinger']));
    // the user picks a chain: the left finger's (8 joints)
    gen = await derivedCount(page);
    await page.selectOption('#urdf-tip', 'panda_leftfinger');
    await page.click('#urdf-tip-import');
    await derivedAfter(page, gen);
    expect(await page.locator('.entry[data-entry^="tau"]').count()).toBe(8);
    gen = await derivedCount(page);
    await dropFile(page, 'ur5.urdf', readFileSync(join(URDF, 'ur5_robot.urdf'), 'utf8'));
    await derivedAfter(page, gen);
    expect(await page.locator('.entry[data-entry^="tau"]').count()).toBe(6);
    await page.close();
  });

  it('Download URDF writes the current robot as a URDF that imports back', async () => {
    const page = await open();
    await page.selectOption('#example', 'puma560');
    const [download] = await Promise.all([
      page.waitForEvent('download'),
      page.click('#download-urdf'),
    ]);
    expect(download.suggestedFilename()).toMatch(/^puma-560.*\.urdf$/);
    const text = readFileSync((await download.path())!, 'utf8');
    expect(text).toContain('<robot name=');
    const back = importUrdf(text, { tip: 'link6' });
    expect((back.doc.links as unknown[]).length).toBe(6);
    await page.close();
  });
  it('Download URDF of an imported robot gives the file back as it came', async () => {
    const page = await open();
    const panda = readFileSync(join(URDF, 'panda.urdf'), 'utf8');
    const gen = await derivedCount(page);
    await dropFile(page, 'panda.urdf', panda);
    await derivedAfter(page, gen);
    const downloaded = async () => {
      const [d] = await Promise.all([page.waitForEvent('download'), page.click('#download-urdf')]);
      return readFileSync((await d.path())!, 'utf8');
    };
    expect(await downloaded()).toBe(panda);
    // a moved joint is no longer the file's robot: a new URDF, and the status says why
    await page.fill('#f-links-1-xyz-2-', '0.5');
    const edited = await downloaded();
    expect(edited).toContain('exported by dynagen');
    expect(await page.locator('#status').textContent()).toMatch(
      /geometry is no longer its source file's \(links\[1\]\.xyz\)/,
    );
    // an example loaded after it has no source file
    await page.selectOption('#example', 'puma560');
    expect(await downloaded()).toContain('exported by dynagen');
    await page.close();
  });

  it('snap numbers: the SO-101-like arm as its author wrote it; unticked, long and tiny numbers read right in their cells', async () => {
    const page = await open();
    const so101 = readFileSync(join(URDF, 'so101-like.urdf'), 'utf8');
    let gen = await derivedCount(page);
    await dropFile(page, 'so101-like.urdf', so101);
    await derivedAfter(page, gen);
    expect(await page.locator('#notice').textContent()).toContain(
      'numbers read as their author wrote them',
    );
    expect(await page.locator('#notice').textContent()).toContain('-3.14159 → -pi');
    const gravity = ['#f-gravity-0-', '#f-gravity-1-', '#f-gravity-2-'];
    const shown = () => Promise.all(gravity.map((c) => page.locator(c).inputValue()));
    expect(await shown()).toEqual(['0', '0', '9.81']);

    await page.uncheck('#urdf-snap');
    gen = await derivedCount(page);
    await dropFile(page, 'so101-like.urdf', so101);
    await derivedAfter(page, gen);
    const raw = importUrdf(so101, { snap: false }).doc;
    const g = raw.gravity as number[];
    const values = await shown();
    // each cell shows its number whole: it fits, and it reads as the number it holds
    for (const [k, c] of gravity.entries()) {
      const fits = await page
        .locator(c)
        .evaluate(
          (e) => (e as HTMLInputElement).scrollWidth <= (e as HTMLInputElement).clientWidth,
        );
      expect(fits, `${c} shows ${values[k]}`).toBe(true);
      expect(Math.abs(Number(values[k]) - g[k]!)).toBeLessThanOrEqual(0.05 * Math.abs(g[k]!));
      expect(await page.locator(c).getAttribute('title')).toContain(String(g[k]));
    }
    expect(values[0]).toMatch(/e-11$/);
    // every long or tiny number of the table fits its cell too
    const overflowing = await page
      .locator('input.cell')
      .evaluateAll((es) =>
        es
          .filter((e) => (e as HTMLInputElement).scrollWidth > (e as HTMLInputElement).clientWidth)
          .map((e) => (e as HTMLInputElement).value),
      );
    expect(overflowing.filter((v) => /^[-+]?[0-9.]+(e[-+]?[0-9]+)?$/.test(v))).toEqual([]);
    // edited, the cell holds the full text
    await page.focus('#f-gravity-1-');
    expect(Number(await page.locator('#f-gravity-1-').inputValue())).toBe(g[1]);
    await page.close();
  });
  it('Significance: a large numeric robot is printed filtered by default, with each bound; off prints it whole', async () => {
    const page = await open();
    let gen = await derivedCount(page);
    await page.setInputFiles('#urdf-file', join(URDF, 'xarm7-like.urdf'));
    await derivedAfter(page, gen);
    expect(await page.locator('#significance').inputValue()).toBe('auto');
    await expect
      .poll(() => page.locator('#significance-note').textContent())
      .toContain('Printed with significance 0.001');
    expect(await page.locator('.entry .dropped').count()).toBeGreaterThan(10);
    expect(await page.locator('.entry[data-entry="tau1"] .dropped').textContent()).toMatch(
      /^\|error\| <= .*\*\|qdd\|_1/,
    );
    gen = await derivedCount(page);
    await page.selectOption('#significance', 'off');
    await derivedAfter(page, gen);
    expect(await page.locator('#significance-note').count()).toBe(0);
    expect(await page.locator('.entry .dropped').count()).toBe(0);
    await page.close();
  });
});
