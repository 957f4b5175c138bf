// Planning a route by clicking: a click on store S01 and one on landing place P0250, a departure,
// then "Plan the route". The route is drawn (legs and stops), and the schedule table holds the
// API's own numbers for that route: compared with GET /api/v1/routes/{id} and with a fresh
// POST of the same request made outside the browser.
import assert from 'node:assert/strict';
import { test } from 'node:test';
import { openPage, planByClicking, screenshot, TIMEOUT, withSite } from './harness.mjs';

test('planning a route by clicking draws it and fills the schedule with the API\'s numbers', { timeout: 4 * TIMEOUT }, async () => {
  await withSite({}, async ({ server, page, problems }) => {
    await openPage(page, server.url);
    await planByClicking(page, { from: 'S01', to: 'P0250', depart: '2026-06-21T08:00', charging: 'dynamic' });
    assert.equal(await page.inputValue('#plan-from'), 'S01');
    assert.equal(await page.inputValue('#plan-to'), 'P0250');
    const id = await page.getAttribute('#route-result', 'data-route-id');
    assert.match(id, /^\d+$/);

    // What the server stored for this route, and what it answers to the same request now.
    const stored = await (await fetch(`${server.url}/api/v1/routes/${id}`)).json();
    const fresh = await (await fetch(`${server.url}/api/v1/maps/1/routes`, {
      method: 'POST',
      headers: { 'Content-Type': 'application/json' },
      body: JSON.stringify({ from: 'S01', to: 'P0250', depart: '2026-06-21T08:00:00', charging: 'dynamic', algorithm: 'exact', charging_model: 'kaplanis' }),
    })).json();
    const stopsOf = (route) => route.features.filter((f) => f.properties.kind === 'stop')
      .map((f) => f.properties).sort((a, b) => a.seq - b.seq);
    const expected = stopsOf(stored);
    assert.deepEqual(stopsOf(fresh), expected);
    assert.ok(expected.length >= 3);

    // The drawn route: one line per leg, one dot per stop.
    const legs = stored.features.filter((f) => f.properties.kind === 'leg').length;
    assert.equal(await page.locator('path.route-leg').count(), legs);
    assert.equal(await page.locator('path.route-stop').count(), expected.length);

    // The schedule, row by row: place, times and the raw numbers behind the rounded text.
    const rows = await page.$$eval('#schedule tbody tr', (trs) => trs.map((tr) => ({
      place: tr.dataset.place,
      role: tr.dataset.role,
      cells: [...tr.querySelectorAll('td[data-value]')].map((td) => td.dataset.value),
      text: [...tr.cells].map((c) => c.textContent),
    })));
    assert.equal(rows.length, expected.length);
    rows.forEach((row, i) => {
      const stop = expected[i];
      assert.equal(row.place, stop.place_id);
      assert.equal(row.role, stop.role);
      assert.equal(row.text[0].trim(), `${stop.place_id} (${{ source: 'start', target: 'destination' }[stop.role] || stop.role})`);
      const [arrival, departure, charge, wait, energyIn, energyOut] = row.cells;
      assert.equal(arrival, stop.arrival);
      assert.equal(departure, stop.departure);
      assert.equal(Number(charge), stop.charge_min);
      assert.equal(Number(wait), stop.wait_min);
      assert.equal(Number(energyIn), stop.energy_in);
      assert.equal(Number(energyOut), stop.energy_out);
      // and the text shows them rounded: minutes to 0.1, battery to 0.1 %
      assert.equal(row.text[3], stop.charge_min.toFixed(1));
      assert.equal(row.text[5], `${(stop.energy_in * 100).toFixed(1)}%`);
    });
    // Times in the map's zone: the departure at 08:00 in Phoenix (15:00Z).
    assert.equal(rows[0].text[2], "21 Jun 08:00");

    // The totals and the chart.
    assert.equal(await page.textContent('[data-total="stops"]'), String(stored.totals.stops));
    assert.equal(await page.locator('#route-chart polyline.battery-line').count(), 1);
    assert.equal(await page.locator('#route-chart rect.span-flying').count(), legs);
    assert.ok((await page.locator('#route-chart rect.span-charging').count()) >= 1);
    await screenshot(page, 'plan-route-drawn');
    await page.locator('#schedule').scrollIntoViewIfNeeded();
    await screenshot(page, 'plan-schedule');
    assert.deepEqual(problems, []);
  });
});
