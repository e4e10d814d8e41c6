import { launch, serveDist } from '/work/main/tests/e2e/browser';
const site = await serveDist();
const browser = await launch();
const page = await browser.newPage({ viewport: { width: 390, height: 844 } });
await page.goto(site.url + '#');
await page.waitForFunction(() => Number(document.body.dataset.derived ?? 0) > 0);
await page.selectOption('#example', 'puma560');
await page.waitForFunction(() => Number(document.body.dataset.derived ?? 0) > 1);
await page.waitForTimeout(1000);
console.log(
  await page.evaluate(() =>
    [...document.querySelectorAll('.entry[data-entry^="tau"] .math')].map((m) => {
      const cw = (m as HTMLElement).clientWidth;
      return [
        cw,
        ...[...m.querySelectorAll('.katex-base')]
          .filter((b) => (b as HTMLElement).getBoundingClientRect().width > cw)
          .map(
            (b) =>
              Math.round(b.getBoundingClientRect().width) +
              ':' +
              (b.textContent ?? '').slice(0, 80),
          ),
      ];
    }),
  ),
);
await browser.close();
await site.stop();
