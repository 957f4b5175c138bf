// Makes docs/figures/web-page.png, the README's picture of the page (not a test):
//   node tests/web/readme_figure.mjs [SUNROUTE_BIN]
// A dynamic-charging route from S01 to P0250 on the sample city, at a laptop's size.
import { join } from 'node:path';
import { launch, openPage, planByClicking, startServer } from './harness.mjs';

if (process.argv[2]) process.env.SUNROUTE_BIN = process.argv[2];
const out = join(new URL('../..', import.meta.url).pathname, 'docs', 'figures', 'web-page.png');
const server = await startServer();
const browser = await launch({ width: 1280, height: 800 });
try {
  const { page } = browser;
  await openPage(page, server.url);
  await planByClicking(page, { from: 'S01', to: 'P0250', depart: '2026-06-21T08:00', charging: 'dynamic' });
  // The panel scrolled to the route: its totals, the battery chart and the schedule's start.
  await page.evaluate(() => {
    const panel = document.getElementById('panel');
    panel.scrollTop = document.getElementById('route-result').offsetTop - panel.offsetTop - 40;
  });
  await page.mouse.move(0, 0);
  await page.screenshot({ path: out });
  console.log(`wrote ${out}`);
} finally {
  await browser.close();
  await server.stop();
}
