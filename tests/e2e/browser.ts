/**
 * Shared set-up for the end-to-end tests: the built site (dist/) served by `vite preview`
 * on a free local port, and Debian's Chromium driven by playwright-core (browser
 * downloads are impossible here, so the system browser is used).
 */
import { spawn, type ChildProcess } from 'node:child_process';
import { existsSync, mkdirSync } from 'node:fs';
import { createServer } from 'node:net';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { chromium, type Browser, type Page } from 'playwright-core';

const here = dirname(fileURLToPath(import.meta.url));
export const ROOT = join(here, '..', '..');
export const SCREENSHOTS = join(here, '__screenshots__');

export const CHROMIUM = process.env.CHROMIUM_PATH ?? '/usr/bin/chromium';

async function freePort(): Promise<number> {
  return new Promise((resolve, reject) => {
    const s = createServer();
    s.listen(0, '127.0.0.1', () => {
      const a = s.address();
      s.close(() => (typeof a === 'object' && a ? resolve(a.port) : reject(new Error('no port'))));
    });
  });
}

export interface Site {
  url: string;
  stop(): Promise<void>;
}

export async function serveDist(): Promise<Site> {
  if (!existsSync(join(ROOT, 'dist', 'index.html')))
    throw new Error('dist/ is missing: run `npm run build` first');
  const port = await freePort();
  const child: ChildProcess = spawn(
    process.execPath,
    [
      join(ROOT, 'node_modules', 'vite', 'bin', 'vite.js'),
      'preview',
      '--port',
      String(port),
      '--strictPort',
      '--host',
      '127.0.0.1',
    ],
    { cwd: ROOT, stdio: 'pipe' },
  );
  const url = `http://127.0.0.1:${port}/`;
  const deadline = Date.now() + 60_000;
  let output = '';
  child.stdout?.on('data', (d) => (output += String(d)));
  child.stderr?.on('data', (d) => (output += String(d)));
  for (;;) {
    try {
      const r = await fetch(url);
      if (r.ok) break;
    } catch {
      // not up yet
    }
    if (Date.now() > deadline) {
      child.kill();
      throw new Error(`vite preview did not start: ${output}`);
    }
    await new Promise((r) => setTimeout(r, 100));
  }
  return {
    url,
    stop: () =>
      new Promise<void>((resolve) => {
        child.once('exit', () => resolve());
        child.kill();
      }),
  };
}

export async function launch(): Promise<Browser> {
  return chromium.launch({
    executablePath: CHROMIUM,
    args: [
      '--headless',
      '--no-sandbox',
      '--disable-gpu',
      '--disable-background-networking',
      '--disable-quic',
      '--no-first-run',
      '--disable-component-update',
      '--disable-sync',
      '--use-gl=swiftshader',
      '--enable-unsafe-swiftshader',
    ],
  });
}

/** beforeAll/afterAll for a test file: the served site and a browser, shared by its tests. */
export function useBrowser(hooks: {
  beforeAll: (f: () => Promise<void>) => void;
  afterAll: (f: () => Promise<void>) => void;
}): { site: () => Site; browser: () => Browser } {
  let site: Site | undefined;
  let browser: Browser | undefined;
  hooks.beforeAll(async () => {
    site = await serveDist();
    browser = await launch();
    mkdirSync(SCREENSHOTS, { recursive: true });
  });
  hooks.afterAll(async () => {
    await browser?.close();
    await site?.stop();
  });
  return { site: () => site!, browser: () => browser! };
}

/** Waits until the page has finished a derivation numbered above `after`; its number. */
export async function derivedAfter(page: Page, after: number): Promise<number> {
  await page.waitForFunction((a) => Number(document.body.dataset.derived ?? 0) > a, after, {
    timeout: 60_000,
  });
  return Number(await page.evaluate(() => document.body.dataset.derived));
}

/** A new 1440 × 1000 page on the site, the form working and the first derivation shown. */
export async function openPage(env: { site: () => Site; browser: () => Browser }): Promise<Page> {
  const page = await env.browser().newPage({ viewport: { width: 1440, height: 1000 } });
  await page.goto(env.site().url);
  await page.waitForSelector('body[data-ready="true"]');
  await page.waitForFunction(() => Number(document.body.dataset.derived ?? 0) > 0);
  return page;
}

/** The number of the page's last finished derivation. */
export const derivedCount = (page: Page): Promise<number> =>
  page.evaluate(() => Number(document.body.dataset.derived ?? 0));

/** A file dropped on the editor, as a user drags it there (dragover, then drop). */
export const dropFile = (page: Page, name: string, text: string): Promise<void> =>
  page.evaluate(
    ([n, t]) => {
      const dt = new DataTransfer();
      dt.items.add(new File([t!], n!, { type: 'text/xml' }));
      const editor = document.querySelector('section.editor')!;
      editor.dispatchEvent(
        new DragEvent('dragover', { dataTransfer: dt, bubbles: true, cancelable: true }),
      );
      editor.dispatchEvent(
        new DragEvent('drop', { dataTransfer: dt, bubbles: true, cancelable: true }),
      );
    },
    [name, text],
  );
