// Downloads: after planning, every export format has a link; the GeoJSON one saves a valid
// RFC 7946 FeatureCollection (legs as LineStrings, stops as Points, [lon, lat] in range), the
// same document the API stored, and each other link answers its format.
import assert from 'node:assert/strict';
import { readFile } from 'node:fs/promises';
import { join } from 'node:path';
import { test } from 'node:test';
import { ARTIFACTS, openPage, planByClicking, screenshot, TIMEOUT, withSite } from './harness.mjs';

test('a GeoJSON download is a valid FeatureCollection', { timeout: 4 * TIMEOUT }, async () => {
  await withSite({}, async ({ server, page, problems }) => {
    await openPage(page, server.url);
    await planByClicking(page, { from: 'S01', to: 'P0250', depart: '2026-06-21T08:00', charging: 'static' });
    const id = await page.getAttribute('#route-result', 'data-route-id');
    const formats = await page.$$eval('#downloads a', (links) => links.map((a) => a.className.replace(/.*download-/, '')));
    assert.deepEqual(formats, ['geojson', 'gpkg', 'kml', 'gpx', 'shp', 'plan']);
    await page.click('#tab-files');
    await screenshot(page, 'download-links');

    const [download] = await Promise.all([page.waitForEvent('download'), page.click('#files-downloads a.download-geojson')]);
    assert.equal(download.suggestedFilename(), `route-${id}.geojson`);
    const saved = join(ARTIFACTS, download.suggestedFilename());
    await download.saveAs(saved);
    const collection = JSON.parse(await readFile(saved, 'utf8'));
    assert.equal(collection.type, 'FeatureCollection');
    assert.ok(Array.isArray(collection.features) && collection.features.length > 2);
    for (const feature of collection.features) {
      assert.equal(feature.type, 'Feature');
      assert.ok(feature.properties && typeof feature.properties === 'object');
      const { type, coordinates } = feature.geometry;
      const points = type === 'Point' ? [coordinates] : coordinates;
      assert.ok(['Point', 'LineString'].includes(type), type);
      if (type === 'LineString') assert.ok(points.length >= 2);
      for (const [lon, lat] of points) assert.ok(Math.abs(lon) <= 180 && Math.abs(lat) <= 90);
    }
    const kinds = new Set(collection.features.map((f) => f.properties.kind));
    assert.deepEqual([...kinds].sort(), ['leg', 'stop']);
    const stored = await (await fetch(`${server.url}/api/v1/routes/${id}`)).json();
    assert.deepEqual(collection, stored);

    // The other links: each answers 200 with its own media type and file name.
    const types = { gpkg: 'application/geopackage+sqlite3', kml: 'application/vnd.google-earth.kml+xml',
      gpx: 'application/gpx+xml', shp: 'application/zip', plan: 'application/json' };
    for (const [format, type] of Object.entries(types)) {
      const href = await page.getAttribute(`#files-downloads a.download-${format}`, 'href');
      const answer = await fetch(new URL(href, server.url));
      assert.equal(answer.status, 200, format);
      assert.equal(answer.headers.get('content-type'), type, format);
      assert.match(answer.headers.get('content-disposition'), new RegExp(`route-${id}\\.`), format);
    }
    assert.deepEqual(problems, []);
  });
});
