// Errors in words, and closures on the map: a place closed at the departure is grey; a request
// the API refuses (NoRoute) and a server that is gone are each told to the user in a sentence.
import assert from 'node:assert/strict';
import { test } from 'node:test';
import { openPage, screenshot, TIMEOUT, withSite } from './harness.mjs';

test('errors are shown in words; a place closed at the departure is grey', { timeout: 4 * TIMEOUT }, async () => {
  await withSite({}, async ({ server, page, problems }) => {
    const patched = await fetch(`${server.url}/api/v1/maps/1/landing-places/P0174`, {
      method: 'PATCH',
      headers: { 'Content-Type': 'application/json' },
      body: JSON.stringify({ closed: [{ from: '2026-06-21T00:00:00', to: '2026-06-22T00:00:00' }] }),
    });
    assert.equal(patched.status, 200);
    await openPage(page, server.url);
    const fill = () => page.getAttribute('path.place-P0174', 'fill');
    await page.fill('#plan-depart', '2026-06-21T08:00');
    assert.equal(await fill(), '#9e9e9e');
    await page.fill('#plan-depart', '2026-06-23T08:00');
    assert.notEqual(await fill(), '#9e9e9e');

    // A 90 % reserve leaves 150 m of range: no route, said as such.
    await page.selectOption('#plan-from', 'S01');
    await page.selectOption('#plan-to', 'P0250');
    await page.click('#plan-form summary');
    await page.fill('#plan-reserve', '90');
    await page.click('#plan-submit');
    await page.waitForSelector('#message:not([hidden])');
    assert.equal(await page.textContent('#message-text'),
      'No route: no chain of legs of at most 0.15 km connects S01 to P0250');
    await screenshot(page, 'error-no-route');
    // Missing choices are told before anything is sent.
    await page.selectOption('#plan-to', '');
    await page.click('#plan-submit');
    assert.match(await page.textContent('#message-text'), /^Choose a destination/);

    // The server goes away.
    await page.selectOption('#plan-to', 'P0250');
    await page.fill('#plan-reserve', '0');
    await server.stop();
    await page.click('#plan-submit');
    await page.waitForFunction(() => /did not answer/.test(document.getElementById('message-text').textContent));
    assert.match(await page.textContent('#message-text'), /^The server did not answer \(.*\)\. Is sunroute serve still running\?$/);
    await screenshot(page, 'error-server-gone');
    // What the browser itself logged: the 422 answer and the refused connection, nothing else.
    const unexpected = problems.filter((p) => !/status of 422|ERR_CONNECTION_REFUSED|Failed to fetch/.test(p));
    assert.deepEqual(unexpected, []);
  });
});
