// Planning for an operator's own drone on the page: a profile stored through the API appears in
// the Plan form's drone list with its numbers; choosing it with a parcel plans the route the API
// plans for the same request (stop for stop), and the totals name the drone and the parcel.
import assert from 'node:assert/strict';
import { test } from 'node:test';
import { openPage, planByClicking, screenshot, TIMEOUT, withSite } from './harness.mjs';

const X6 = {
  id: 'x6', name: 'six-kilometre quad', max_range_km: 6, cruise_speed_kmh: 54,
  full_charge_min: 90, max_payload_kg: 2.5, range_at_max_payload_km: 4, reserve: 0.1,
};

test('a stored drone profile plans with its parcel on the page as through the API', { timeout: 4 * TIMEOUT }, async () => {
  await withSite({}, async ({ server, page, problems }) => {
    const created = await fetch(`${server.url}/api/v1/uav-profiles`, {
      method: 'POST', headers: { 'Content-Type': 'application/json' }, body: JSON.stringify(X6),
    });
    assert.equal(created.status, 201);
    await openPage(page, server.url);
    const options = await page.$$eval('#plan-uav option', (os) => os.map((o) => o.value));
    assert.deepEqual(options, ['paper-2022', 'x6']);
    assert.equal(await page.isDisabled('#plan-payload'), true); // paper-2022 carries nothing

    await page.selectOption('#plan-uav', 'x6');
    assert.equal(await page.isDisabled('#plan-payload'), false);
    assert.equal(await page.inputValue('#plan-reserve'), '10'); // the profile's reserve
    assert.match(await page.textContent('#plan-uav-note'), /6 km at 54\.0 km\/h.*up to 2\.5 kg \(4 km with it\)/);
    await page.fill('#plan-payload', '2');
    await planByClicking(page, { from: 'S01', to: 'P0250', depart: '2026-06-21T08:00' });
    const id = await page.getAttribute('#route-result', 'data-route-id');
    const stored = await (await fetch(`${server.url}/api/v1/routes/${id}`)).json();
    assert.equal(stored.request.uav, 'x6');
    assert.equal(stored.request.payload_kg, 2);
    assert.equal(stored.request.reserve, 0.1);
    assert.equal(stored.request.max_range_km, 4.4); // 6 - (6 - 4) * 2 / 2.5

    // The same request outside the browser plans the same stops.
    const fresh = await (await fetch(`${server.url}/api/v1/maps/1/routes`, {
      method: 'POST',
      headers: { 'Content-Type': 'application/json' },
      body: JSON.stringify({ from: 'S01', to: 'P0250', depart: '2026-06-21T08:00:00', uav: 'x6', payload_kg: 2 }),
    })).json();
    const stopsOf = (route) => route.features.filter((f) => f.properties.kind === 'stop')
      .map((f) => [f.properties.place_id, f.properties.charge_min]);
    assert.deepEqual(stopsOf(stored), stopsOf(fresh));
    const rows = await page.$$eval('#schedule tbody tr', (trs) => trs.map((tr) => tr.dataset.place));
    assert.deepEqual(rows, stopsOf(fresh).map(([place]) => place));
    assert.equal(await page.textContent('[data-total="drone"]'), 'x6, 2 kg parcel (4.40 km range)');

    // Over the drone's payload: the API's words, and nothing planned.
    await page.fill('#plan-payload', '3');
    await page.click('#plan-submit');
    await page.waitForSelector('text=/over the drone\'s max_payload_kg 2.5/');
    await screenshot(page, 'plan-drone-profile');
    assert.deepEqual(problems.filter((p) => !/422/.test(p)), []);
  });
});
