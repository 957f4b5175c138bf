// The page loads with its layers, legend and controls, at a laptop's width and a phone's, and
// nothing goes wrong in the browser's console on the way.
import assert from 'node:assert/strict';
import { test } from 'node:test';
import { openPage, screenshot, TIMEOUT, withSite } from './harness.mjs';

for (const [name, size] of [['laptop', { width: 1280, height: 800 }], ['phone', { width: 390, height: 844 }]]) {
  test(`the page loads at a ${name}'s width with no console errors`, { timeout: 4 * TIMEOUT }, async () => {
    await withSite(size, async ({ server, page, problems }) => {
      await openPage(page, server.url);
      // The sample city's layers: 465 landing places, 15 stores, their service regions.
      assert.equal(await page.locator('path.place').count(), 465);
      assert.equal(await page.locator('.store-icon').count(), 15);
      assert.ok((await page.locator('.leaflet-overlay-pane path:not(.place)').count()) >= 15);
      assert.match(await page.locator('#map-note').textContent(), /465 landing places, 15 stores/);
      await page.waitForSelector('.legend');
      // Every control has a name a screen reader can say.
      const unnamed = await page.$$eval('#panel select, #panel input, #panel button', (controls) =>
        controls.filter((c) => !c.closest('[hidden]') && !c.labels?.length && !c.getAttribute('aria-label') && !c.textContent.trim())
          .map((c) => c.id || c.outerHTML.slice(0, 60)));
      assert.deepEqual(unnamed, []);
      // The tabs answer the keyboard.
      await page.focus('#tab-plan');
      await page.keyboard.press('ArrowRight');
      assert.equal(await page.getAttribute('#tab-compare', 'aria-selected'), 'true');
      assert.equal(await page.isVisible('#view-compare'), true);
      await page.keyboard.press('ArrowLeft');
      await screenshot(page, `page-loads-${name}`);
      assert.deepEqual(problems, []);
    });
  });
}
