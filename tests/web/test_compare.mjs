// Compare: the Plan tab's request run with several algorithms at once. The table shows at
// least three of them side by side with the API's totals, and their paths are drawn.
import assert from 'node:assert/strict';
import { test } from 'node:test';
import { openPage, screenshot, TIMEOUT, withSite } from './harness.mjs';

test('compare shows at least three algorithms side by side', { timeout: 4 * TIMEOUT }, async () => {
  await withSite({}, async ({ server, page, problems }) => {
    await openPage(page, server.url);
    // Chosen from the lists this time (the keyboard's way), static charging.
    await page.selectOption('#plan-from', 'S01');
    await page.selectOption('#plan-to', 'P0250');
    await page.fill('#plan-depart', '2026-06-21T08:00');
    await page.selectOption('#plan-charging', 'static');
    await page.click('#tab-compare');
    const checked = await page.$$eval('#compare-algorithms input:checked', (boxes) => boxes.map((b) => b.value));
    assert.ok(checked.length >= 3, `default algorithms: ${checked}`);
    assert.ok(checked.includes('exact'));
    await page.click('#compare-submit');
    await page.waitForSelector('#compare-result:not([hidden])');

    const shown = await page.$$eval('#compare-table thead th[data-algorithm]', (ths) => ths.map((th) => th.dataset.algorithm));
    assert.deepEqual(shown, checked);
    const totals = Object.fromEntries(await page.$$eval('#compare-table td[data-value]', (tds) =>
      tds.map((td) => [td.dataset.algorithm, Number(td.dataset.value)])));

    const answer = await (await fetch(`${server.url}/api/v1/maps/1/routes/compare`, {
      method: 'POST',
      headers: { 'Content-Type': 'application/json' },
      body: JSON.stringify({ from: 'S01', to: 'P0250', depart: '2026-06-21T08:00:00', charging: 'static', algorithms: checked }),
    })).json();
    for (const result of answer.results) assert.equal(totals[result.algorithm], result.totals.total_min, result.algorithm);
    // The exact solver is never worse than the paper's algorithms, and is marked best.
    const exact = totals.exact;
    for (const [name, total] of Object.entries(totals)) assert.ok(exact <= total + 1e-9, `${name}: ${total} < exact ${exact}`);
    assert.ok((await page.locator('#compare-table td.best[data-algorithm="exact"]').count()) >= 1);
    assert.ok((await page.locator('path.compare-path').count()) >= 3);
    await screenshot(page, 'compare');
    assert.deepEqual(problems, []);
  });
});
