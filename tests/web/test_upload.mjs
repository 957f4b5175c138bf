// Uploads: a map file with bad data is refused, and the page shows the importer's words and
// where the problem is (file, layer, feature, field); a good file becomes a new map.
import assert from 'node:assert/strict';
import { test } from 'node:test';
import { openPage, screenshot, TIMEOUT, withSite } from './harness.mjs';

const bad = JSON.stringify({
  type: 'FeatureCollection',
  features: [{ type: 'Feature', properties: { id: 'P1', rho: 3 }, geometry: { type: 'Point', coordinates: [-112.07, 33.45] } }],
});

test('a bad upload shows its error; a good one adds a map', { timeout: 4 * TIMEOUT }, async () => {
  await withSite({}, async ({ server, page, problems }) => {
    // The refused upload answers 422 on purpose: Chromium logs every 4xx answer to the console,
    // so that one line is expected here and nothing else.
    await openPage(page, server.url);
    await page.click('#tab-files');
    await page.setInputFiles('#upload-file', { name: 'bad.geojson', mimeType: 'application/geo+json', buffer: Buffer.from(bad) });
    await page.fill('#upload-name', 'bad');
    await page.click('#upload-submit');
    await page.waitForSelector('#upload-result[data-outcome="error"]');
    const detail = await page.textContent('#upload-result .detail');
    const pointer = await page.textContent('#upload-result .pointer');
    // Exactly the API's problem: the same request made directly.
    const direct = await (await fetch(`${server.url}/api/v1/maps?format=geojson&name=bad`, { method: 'POST', body: bad })).json();
    assert.equal(direct.status, 422);
    assert.equal(detail, direct.detail);
    assert.equal(pointer, direct.pointer);
    assert.match(detail, /rho must be in \[0\.01, 1\]/);
    assert.match(pointer, /feature 0, field rho/);
    // and in words in the message bar
    assert.equal(await page.isVisible('#message'), true);
    assert.match(await page.textContent('#message-text'), /^The server refused this: bad.geojson, layer bad, feature 0, field rho: rho must be in \[0\.01, 1\]/);
    await screenshot(page, 'upload-error');
    assert.deepEqual(problems.filter((p) => !/status of 422/.test(p)), []);
    assert.equal(problems.length, 1);

    // A good file: 40 of the sample city's landing places, without their stores (and so without
    // the store_id that would name one).
    const places = await (await fetch(`${server.url}/api/v1/maps/1/landing-places`)).json();
    const features = places.features.slice(0, 40).map((f) => {
      const { store_id: _, ...properties } = f.properties;
      return { ...f, properties };
    });
    const good = { type: 'FeatureCollection', features };
    await page.setInputFiles('#upload-file', { name: 'small.geojson', mimeType: 'application/geo+json', buffer: Buffer.from(JSON.stringify(good)) });
    await page.fill('#upload-name', 'small');
    await page.click('#upload-submit');
    await page.waitForSelector('#upload-result[data-outcome="ok"]');
    assert.match(await page.textContent('#upload-result'), /Imported map 2 "small": 40 landing places/);
    await page.click('#upload-result button');
    await page.waitForFunction(() => document.getElementById('map-select').value === '2');
    await page.waitForFunction(() => document.querySelectorAll('path.place').length === 40);
    await screenshot(page, 'upload-ok');
  });
});
