// The fleet view plays a simulated day: the simulation runs with its progress shown, its
// per-mission rows and totals appear, and the time slider moves UAVs over the map; a weather
// area drawn on the map is submitted and the reroutes it caused are listed.
//
// PENDING THE FLEET API (issue 7): until the server documents /api/v1/maps/{map}/uavs and
// /api/v1/maps/{map}/simulations in its OpenAPI document, this test prints "SKIPPED: ..." and
// ctest reports it as skipped (SKIP_REGULAR_EXPRESSION in CMakeLists.txt). The JSON shapes it
// reads are the planned ones (docs/WEB.md); check them when the API lands.
import assert from 'node:assert/strict';
import { test } from 'node:test';
import { openPage, screenshot, startServer, TIMEOUT, withSite } from './harness.mjs';

const NEEDED = ['/api/v1/maps/{map}/uavs', '/api/v1/maps/{map}/simulations', '/api/v1/maps/{map}/weather',
  '/api/v1/maps/{map}/reservations', '/api/v1/maps/{map}/missions', '/api/v1/missions/{mission}'];

async function missingEndpoints() {
  const server = await startServer();
  try {
    // Compared with the parameters' names left out: {mission} may be spelled {mid}.
    const shape = (path) => path.replace(/\{[^}]*\}/g, '{}');
    const paths = Object.keys((await (await fetch(`${server.url}/openapi.json`)).json()).paths).map(shape);
    return NEEDED.filter((p) => !paths.includes(shape(p)));
  } finally {
    await server.stop();
  }
}

// The fleet API has landed, but the page's fleet view still uses the shapes planned before it
// (docs/WEB.md): wiring it to the real API is issue 8's remaining work. Until then this test
// runs only when asked (SUNROUTE_WEB_FLEET=1), and is reported skipped otherwise.
const wired = process.env.SUNROUTE_WEB_FLEET === '1';
const missing = wired ? await missingEndpoints() : ['(the fleet view is not wired to the real API yet)'];
if (missing.length) console.log(`SKIPPED: the fleet view cannot play a real day yet (missing ${missing.join(', ')})`);

test('the fleet view plays a simulated day', { timeout: 10 * TIMEOUT, skip: missing.length ? 'the fleet API is not on this server yet' : false }, async () => {
  await withSite({}, async ({ server, page, problems }) => {
    await openPage(page, server.url);
    await page.waitForSelector('body[data-fleet="on"]');
    await page.click('#tab-fleet');
    await page.fill('#sim-day', '2026-06-21');
    await page.fill('#sim-uavs', '2');
    await page.fill('#sim-missions', '20');
    await page.click('#sim-submit');
    await page.waitForSelector('#sim-progress:not([hidden])');
    await screenshot(page, 'fleet-simulating');
    await page.waitForSelector('#sim-result:not([hidden])', { timeout: 8 * TIMEOUT });
    assert.ok((await page.locator('#sim-totals dt').count()) > 0);
    assert.ok((await page.locator('#sim-missions-table tbody tr').count()) > 0);
    await screenshot(page, 'fleet-simulated');

    // Through the day: somewhere along the slider UAVs are out, and they move.
    let seen = 0;
    for (const at of [100, 250, 400, 550, 700]) {
      await page.fill('#sim-time', String(at));
      await page.dispatchEvent('#sim-time', 'input');
      seen = Math.max(seen, Number(await page.getAttribute('#sim-now', 'data-uavs')));
      await screenshot(page, `fleet-at-${at}`);
    }
    assert.ok(seen > 0, 'no UAV on the map at any time of the day');
    await page.click('#sim-play');
    await page.waitForTimeout(1000);
    assert.equal(await page.getAttribute('#sim-play', 'aria-pressed'), 'true');
    await page.click('#sim-play');

    // A rain area over the city centre, drawn with four clicks.
    await page.click('#weather-draw');
    const box = await page.locator('#map').boundingBox();
    for (const [dx, dy] of [[0.4, 0.4], [0.6, 0.4], [0.6, 0.6], [0.4, 0.6]])
      await page.mouse.click(box.x + box.width * dx, box.y + box.height * dy);
    await page.click('#weather-finish');
    await page.selectOption('#weather-kind', 'rain');
    await page.fill('#weather-from', '2026-06-21T10:00');
    await page.fill('#weather-to', '2026-06-21T14:00');
    await page.click('#weather-submit');
    await page.waitForSelector('#reroutes li');
    await screenshot(page, 'fleet-weather');
    assert.deepEqual(problems, []);
  });
});
