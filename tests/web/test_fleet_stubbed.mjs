// The fleet view's own logic, until the fleet API lands on the server: the browser answers the
// fleet endpoints itself (Playwright's page.route) with the planned shapes that docs/WEB.md
// lists, and the real server answers everything else. It checks that the view appears only
// when the OpenAPI document has the fleet paths, runs a simulation with progress, shows its rows
// and totals, moves UAVs with the slider, and submits a weather area drawn on the map.
// test_fleet.mjs is the real test against the real API; drop this one when that runs.
import assert from 'node:assert/strict';
import { test } from 'node:test';
import { openPage, screenshot, TIMEOUT, withSite } from './harness.mjs';

const S01 = [-112.0738, 33.4487];
const P0174 = [-112.0657825, 33.4553417];
const P0197 = [-112.0567636, 33.4620913];
const timeline = {
  type: 'FeatureCollection',
  features: [
    { type: 'Feature', properties: { uav_id: 1, mission_id: 1, start_time: '2026-06-21T15:00:00Z', end_time: '2026-06-21T15:17:00Z' }, geometry: { type: 'LineString', coordinates: [S01, P0174] } },
    { type: 'Feature', properties: { uav_id: 1, mission_id: 1, state: 'charging', start_time: '2026-06-21T15:17:00Z', end_time: '2026-06-21T18:00:00Z' }, geometry: { type: 'Point', coordinates: P0174 } },
    { type: 'Feature', properties: { uav_id: 1, mission_id: 1, start_time: '2026-06-21T18:00:00Z', end_time: '2026-06-21T18:20:00Z' }, geometry: { type: 'LineString', coordinates: [P0174, P0197] } },
    { type: 'Feature', properties: { uav_id: 2, mission_id: 2, start_time: '2026-06-21T16:00:00Z', end_time: '2026-06-21T16:30:00Z' }, geometry: { type: 'LineString', coordinates: [S01, P0197] } },
  ],
};
const done = {
  id: 1, state: 'done', progress: 1,
  totals: { missions: 2, total_mission_min: 320.5, mean_delivery_min: 160.2, p95_delivery_min: 190, delayed: 0, max_occupancy: 1, utilisation: 0.4 },
  missions: [
    { id: 1, store_id: 'S01', uav_id: 1, release: '2026-06-21T15:00:00Z', delivery: '2026-06-21T18:20:00Z', charge_min: 163, reroutes: 0 },
    { id: 2, store_id: 'S01', uav_id: 2, release: '2026-06-21T16:00:00Z', delivery: '2026-06-21T16:30:00Z', charge_min: 0, reroutes: 1 },
  ],
  timeline,
};

test('the fleet view against the planned API shapes (stubbed in the browser)', { timeout: 4 * TIMEOUT }, async () => {
  await withSite({}, async ({ server, page, problems }) => {
    const seen = [];
    let polls = 0;
    await page.route('**/openapi.json', async (route) => {
      const real = await (await route.fetch()).json();
      for (const path of ['/api/v1/maps/{map}/uavs', '/api/v1/maps/{map}/simulations', '/api/v1/maps/{map}/weather',
        '/api/v1/maps/{map}/reservations', '/api/v1/maps/{map}/missions', '/api/v1/missions/{mission}'])
        real.paths[path] = { get: {} };
      await route.fulfill({ json: real });
    });
    const answer = (status, json, headers = {}) => ({ status, contentType: 'application/json', body: JSON.stringify(json), headers });
    await page.route(/\/api\/v1\/(maps\/\d+\/(uavs|simulations|reservations|weather|missions)|simulations\/|missions\/)/, async (route) => {
      const request = route.request();
      const path = new URL(request.url()).pathname;
      seen.push(`${request.method()} ${path}`);
      if (path.endsWith('/uavs')) return route.fulfill(answer(200, { uavs: [{ id: 1, name: 'S01-1', store_id: 'S01', state: 'idle' }, { id: 2, name: 'S01-2', store_id: 'S01', state: 'idle' }] }));
      if (path.endsWith('/simulations') && request.method() === 'POST') {
        const body = request.postDataJSON();
        assert.equal(body.planner, 'prioritized');
        assert.equal(body.uavs_per_store, 2);
        return route.fulfill(answer(202, { id: 1, state: 'running', progress: 0 }, { Location: '/api/v1/simulations/1' }));
      }
      if (path === '/api/v1/simulations/1') {
        polls += 1;
        return route.fulfill(answer(200, polls < 2 ? { id: 1, state: 'running', progress: { done: 1, total: 2 } } : done));
      }
      if (path.endsWith('/reservations')) return route.fulfill(answer(200, { reservations: [{ place_id: 'P0174', uav_id: 1, mission_id: 1, from: '2026-06-21T15:17:00Z', to: '2026-06-21T18:00:00Z' }] }));
      if (path.endsWith('/weather')) {
        const body = request.postDataJSON();
        assert.equal(body.kind, 'rain');
        assert.equal(body.area.type, 'Polygon');
        assert.equal(body.area.coordinates[0].length, 5);
        return route.fulfill(answer(201, { id: 1, changed: [{ id: 2, reason: 'rain over its path 10:00–14:00' }] }));
      }
      if (path.endsWith('/missions') && request.method() === 'POST') {
        const [mission] = request.postDataJSON().missions;
        assert.equal(mission.to, 'P0250');
        assert.equal(mission.release, '2026-06-21T09:00:00');
        return route.fulfill(answer(201, { missions: [{ id: 5 }] }, { Location: '/api/v1/missions/5' }));
      }
      if (path === '/api/v1/missions/5') return route.fulfill(answer(200, { id: 5, state: 'planned', uav_id: 2 }));
      return route.fulfill(answer(404, { status: 404, code: 'NotFound', detail: `stub has no ${path}` }));
    });

    await openPage(page, server.url);
    await page.waitForSelector('body[data-fleet="on"]');
    await page.click('#tab-fleet');
    await page.fill('#sim-day', '2026-06-21');
    await page.click('#sim-submit');
    await page.waitForSelector('#sim-result:not([hidden])');
    assert.ok(polls >= 2);
    assert.equal(await page.locator('#sim-missions-table tbody tr').count(), 2);
    assert.match(await page.textContent('#sim-totals'), /total mission min/);
    assert.equal(await page.locator('path.reservation').count(), 1);

    // 15:00Z..18:20Z: at 16:10Z (about 35 % of the span) UAV 1 charges at P0174, UAV 2 flies.
    await page.fill('#sim-time', '350');
    await page.dispatchEvent('#sim-time', 'input');
    assert.equal(await page.getAttribute('#sim-now', 'data-uavs'), '2');
    assert.match(await page.textContent('#sim-now'), /1 charging, 1 flying|1 flying, 1 charging/);
    assert.equal(await page.locator('path.uav-flying').count(), 1);
    await screenshot(page, 'fleet-stubbed-slider');
    await page.click('#sim-play');
    await page.waitForFunction(() => Number(document.getElementById('sim-time').value) > 360);
    await page.click('#sim-play');

    assert.equal(await page.inputValue('#weather-from'), '2026-06-21T10:00'); // follows the day
    await page.click('#weather-draw');
    const box = await page.locator('#map').boundingBox();
    for (const [dx, dy] of [[0.45, 0.45], [0.55, 0.45], [0.55, 0.55], [0.45, 0.55]])
      await page.mouse.click(box.x + box.width * dx, box.y + box.height * dy);
    await page.click('#weather-finish');
    await page.selectOption('#weather-kind', 'rain');
    await page.click('#weather-submit');
    await page.waitForSelector('#reroutes li');
    assert.match(await page.textContent('#reroutes'), /mission 2: rain over its path/);
    await screenshot(page, 'fleet-stubbed-weather');

    // A mission to the Plan tab's destination, picked by a click on the map.
    await page.locator('path.place-P0250').click({ force: true });
    assert.equal(await page.inputValue('#plan-to'), 'P0250');
    await page.click('#mission-submit');
    await page.waitForSelector('#missions li');
    assert.equal(await page.textContent('#missions li'), 'mission 5 to P0250: planned, UAV 2');
    assert.ok(seen.includes('POST /api/v1/maps/1/weather'));
    assert.deepEqual(problems, []);
  });
});
