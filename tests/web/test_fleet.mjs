// The Fleet view against the real fleet API of the server the harness starts: missions added by
// clicking landing places; the time slider's UAVs (markers, states, table) equal to GET
// /api/v1/maps/1/uavs?at= at the slider's time; the reservations equal to GET .../reservations;
// a rain area drawn with four clicks and submitted, its reroutes equal to the weather answer;
// an error said in words; a simulated day with its progress, totals and rows equal to GET
// /api/v1/simulations/{id}. Every expected value is read from the API's own JSON.
import assert from 'node:assert/strict';
import { test } from 'node:test';
import { openPage, screenshot, TIMEOUT, withSite } from './harness.mjs';

// Three missions from S06 (the first two as in docs/API.md) and one from S01, on the equinox.
const MISSIONS = [
  { ref: 'A1', to: 'P0250', release: '2025-03-20T08:00' },
  { ref: 'A2', to: 'P0251', release: '2025-03-20T08:10' },
  { ref: 'B1', to: 'P0174', release: '2025-03-20T08:15' },
];
// docs/API.md's storm-1 area, across A2's way home from P0251 to S06 in the afternoon.
const STORM = [[-111.9875, 33.4695], [-111.9825, 33.4695], [-111.9825, 33.4725], [-111.9875, 33.4725]];

const utc = (ms) => new Date(ms).toISOString().replace(/\.\d{3}Z$/, 'Z');

test('the fleet view drives the real fleet API', { timeout: 10 * TIMEOUT }, async () => {
  await withSite({}, async ({ server, page, problems }) => {
    const get = async (path) => {
      const response = await fetch(`${server.url}${path}`);
      assert.equal(response.status, 200, `GET ${path}`);
      return response.json();
    };
    await openPage(page, server.url);
    await page.click('#tab-fleet');
    await page.waitForSelector('#fleet-empty:not([hidden])');
    assert.match(await page.textContent('#fleet-clock'), /^0 missions/);

    // --- missions, each to a landing place clicked on the map ---
    for (const m of MISSIONS) {
      await page.locator(`path.place-${m.to}`).click({ force: true }); // dots may overlap at this zoom
      assert.equal(await page.textContent('#mission-to'), m.to);
      await page.fill('#mission-release', m.release);
      await page.fill('#mission-ref', m.ref);
      await page.click('#mission-submit');
      await page.waitForSelector(`#fleet-missions tr[data-ref="${m.ref}"]`);
    }
    const fleet = await get('/api/v1/maps/1/missions');
    assert.equal(fleet.total, MISSIONS.length);
    const rows = await page.$$eval('#fleet-missions tbody tr', (trs) => trs.map((tr) => ({
      id: Number(tr.dataset.mission),
      ref: tr.dataset.ref,
      cells: [...tr.children].map((c) => c.dataset.value ?? c.textContent),
    })));
    assert.deepEqual(rows.map((r) => r.ref), MISSIONS.map((m) => m.ref));
    for (const [i, m] of fleet.missions.entries()) {
      const [ref, to, uav, departure, delivery, back, stateText, , reroutes] = rows[i].cells;
      assert.deepEqual([rows[i].id, ref, to, uav, departure, delivery, back, stateText, Number(reroutes)],
        [m.id, m.ref, m.to, m.uav, m.departure, m.delivery, m.return, m.state, m.reroutes]);
    }
    assert.match(await page.textContent('#message-text'), /^Mission B1 planned: S01-\d+ from S01/);
    await screenshot(page, 'fleet-missions');

    // --- the slider: from the first release to the last return, a minute a step ---
    const first = Math.min(...fleet.missions.map((m) => Date.parse(m.release)));
    const last = Math.max(...fleet.missions.map((m) => Date.parse(m.return)));
    assert.equal(Number(await page.getAttribute('#fleet-time', 'max')), Math.ceil((last - first) / 60000));
    const seen = new Set();
    for (const minutes of [5, 20, 60, 300]) { // 08:05, 08:20, 09:00 and 13:00 local
      const at = utc(first + minutes * 60000);
      await page.fill('#fleet-time', String(minutes));
      await page.dispatchEvent('#fleet-time', 'input');
      await page.waitForFunction((t) => {
        const now = document.getElementById('fleet-now');
        return now.dataset.at === t && now.dataset.state === 'ready';
      }, at);
      const { uavs } = await get(`/api/v1/maps/1/uavs?at=${at}`);
      const out = uavs.filter((u) => u.state !== 'idle');
      for (const state of ['flying', 'charging', 'waiting'])
        assert.equal(await page.locator(`path.uav-${state}`).count(), out.filter((u) => u.state === state).length, `${state} at ${at}`);
      assert.deepEqual(await page.$$eval('#fleet-uavs tbody tr', (trs) => trs.map((tr) => [tr.dataset.uav, tr.dataset.state, Number(tr.lastElementChild.dataset.value)])),
        out.map((u) => [u.id, u.state, u.energy]));
      const idle = uavs.length - out.length;
      assert.match(await page.textContent('#fleet-now'), new RegExp(`${idle} idle at their stores$`));
      // Each mission's UAV at that time, in the missions table.
      for (const u of out.filter((x) => x.mission !== undefined))
        assert.equal(await page.textContent(`#fleet-missions tr[data-mission="${u.mission}"] .at-slider`), u.state);
      out.forEach((u) => seen.add(u.state));
      await screenshot(page, `fleet-slider-${minutes}`);
    }
    assert.ok(seen.has('flying') && seen.has('charging'), `states seen: ${[...seen]}`);
    await page.click('#fleet-play');
    assert.equal(await page.getAttribute('#fleet-play', 'aria-pressed'), 'true');
    await page.waitForFunction(() => Number(document.getElementById('fleet-time').value) > 310);
    await page.click('#fleet-play');
    assert.equal(await page.getAttribute('#fleet-play', 'aria-pressed'), 'false');

    // --- reservations per place: the table equals the API's list, one ring per place ---
    const compareReservations = async () => {
      const { reservations } = await get('/api/v1/maps/1/reservations');
      const expected = reservations.map((r) => [r.place, r.from, r.to, r.uav, String(r.mission)]);
      const shown = () => page.$$eval('#fleet-reservations tbody tr', (trs) => trs.map((tr) =>
        [tr.dataset.place, tr.dataset.from, tr.dataset.to, tr.dataset.uav, tr.dataset.mission]));
      // The page reads them again after each change: wait until it shows the answer, then compare.
      await page.waitForFunction((want) => JSON.stringify([...document.querySelectorAll('#fleet-reservations tbody tr')]
        .map((tr) => [tr.dataset.place, tr.dataset.from, tr.dataset.to, tr.dataset.uav, tr.dataset.mission])) === want,
      JSON.stringify(expected)).catch(() => {});
      assert.deepEqual(await shown(), expected);
      assert.equal(await page.getAttribute('#reservation-note', 'data-count'), String(reservations.length));
      assert.equal(await page.locator('path.reservation').count(), new Set(reservations.map((r) => r.place)).size);
      return reservations;
    };
    const reservations = await compareReservations();
    assert.ok(reservations.length >= MISSIONS.length);
    await page.waitForFunction(() => document.getElementById('fleet-now').dataset.state === 'ready');
    const sliderAt = Date.parse(await page.getAttribute('#fleet-now', 'data-at'));
    assert.equal(await page.locator('#fleet-reservations tr.held').count(),
      reservations.filter((r) => Date.parse(r.from) <= sliderAt && sliderAt <= Date.parse(r.to)).length);
    await page.locator('#reservation-heading').scrollIntoViewIfNeeded();
    await screenshot(page, 'fleet-reservations');

    // --- a rain area drawn with four clicks (the map zoomed to it first), then submitted ---
    const corners = await page.evaluate(async (ring) => {
      const layers = await import('/web/js/layers.js');
      layers.map().setView([33.471, -111.985], 15, { animate: false });
      return ring.map(([lon, lat]) => {
        const p = layers.map().latLngToContainerPoint([lat, lon]);
        return [p.x, p.y];
      });
    }, STORM);
    await page.click('#weather-draw');
    const box = await page.locator('#map').boundingBox();
    for (const [x, y] of corners) await page.mouse.click(box.x + x, box.y + y);
    await page.click('#weather-finish');
    await page.selectOption('#weather-kind', 'rain');
    await page.fill('#weather-from', '2025-03-20T08:15');
    await page.fill('#weather-to', '2025-03-20T16:00');
    await page.fill('#weather-ref', 'storm-1');
    const answered = page.waitForResponse((r) => r.url().endsWith('/api/v1/maps/1/weather') && r.request().method() === 'POST');
    await page.click('#weather-submit');
    const response = await answered;
    assert.equal(response.status(), 200);
    const sent = response.request().postDataJSON();
    assert.equal(sent.type, 'Feature');
    assert.equal(sent.geometry.coordinates[0].length, 5);
    assert.deepEqual(sent.properties, { kind: 'rain', from: '2025-03-20T08:15:00', to: '2025-03-20T16:00:00', id: 'storm-1' });
    const answer = await response.json();
    assert.ok(answer.changed.length >= 1, 'the storm re-planned no mission');
    await page.waitForSelector('#reroutes li[data-mission]');
    assert.deepEqual(await page.$$eval('#reroutes li', (lis) => lis.map((li) => [Number(li.dataset.mission), li.dataset.kind, li.dataset.reason])),
      answer.changed.map((m) => [m.id, m.last_event.kind, m.last_event.reason]));
    for (const m of answer.changed) {
      assert.match(await page.textContent(`#reroutes li[data-mission="${m.id}"]`),
        new RegExp(`^${m.ref} \\(${m.uav}\\): rerouted for rain \\(rain report storm-1\\)`));
      // The table shows the new plan.
      await page.waitForFunction(({ id, back }) =>
        document.querySelector(`#fleet-missions tr[data-mission="${id}"] td:nth-child(6)`)?.dataset.value === back, { id: m.id, back: m.return });
    }
    const weather = await get('/api/v1/maps/1/weather');
    await page.waitForFunction((n) => document.querySelectorAll('#weather-reports li').length === n, weather.features.length);
    assert.equal(await page.locator('path.weather-area').count(), weather.features.length);
    assert.equal(await page.locator('path.weather-drawing').count(), 0);
    await compareReservations();
    await screenshot(page, 'fleet-weather');

    // --- an error in words: a release before the fleet's first day ---
    const refused = page.waitForResponse((r) => r.url().endsWith('/api/v1/maps/1/missions') && r.request().method() === 'POST');
    await page.fill('#mission-release', '2025-03-19T09:00');
    await page.click('#mission-submit');
    const problem = await (await refused).json();
    assert.equal(problem.pointer, '/missions/0/release');
    await page.waitForSelector('#message[data-kind="error"]:not([hidden])');
    assert.equal(await page.textContent('#message-text'), `The server refused this: ${problem.detail} (at the release time)`);

    // --- a simulated day: progress polled, then totals and rows as the API has them ---
    const polls = [];
    page.on('request', (r) => { if (/\/api\/v1\/simulations\/\d+$/.test(r.url())) polls.push(r.url()); });
    await page.locator('#sim-heading').scrollIntoViewIfNeeded();
    await page.fill('#sim-day', '2025-03-20');
    await page.fill('#sim-missions', '20');
    await page.fill('#sim-uavs', '2');
    const started = page.waitForResponse((r) => r.url().endsWith('/api/v1/maps/1/simulations'));
    await page.click('#sim-submit');
    const accepted = await started;
    assert.equal(accepted.status(), 202);
    assert.deepEqual(accepted.request().postDataJSON(),
      { generate: { count: 20, seed: 1, date: '2025-03-20' }, planner: 'prioritized', uavs_per_store: 2 });
    await page.waitForSelector('#sim-result:not([hidden])', { timeout: 8 * TIMEOUT });
    assert.ok(polls.length >= 1, 'the simulation was never polled');
    const simulation = await get(accepted.headers().location);
    assert.equal(simulation.state, 'done');
    assert.equal(await page.textContent('#sim-status'), `Simulation ${simulation.id} done: 20 of 20 missions`);
    for (const [key, value] of Object.entries(simulation.totals).filter(([, v]) => typeof v === 'number')) {
      const shown = page.locator(`#sim-totals dd[data-total="${key}"]`);
      if (await shown.count()) assert.equal(await shown.getAttribute('data-value'), String(value), key);
    }
    assert.equal(await page.getAttribute('#sim-totals dd[data-total="missions"]', 'data-value'), '20');
    assert.deepEqual(await page.$$eval('#sim-missions-table tbody tr', (trs) => trs.map((tr) =>
      [tr.dataset.mission, tr.dataset.status, tr.children[3].textContent, Number(tr.children[6].dataset.value)])),
    simulation.missions.map((m) => [m.id, m.status, m.uav ?? '', m.delivery_min]));
    const day = await get(await page.getAttribute('#sim-downloads a.download-geojson', 'href'));
    assert.equal(day.type, 'FeatureCollection');
    await page.locator('#sim-result').scrollIntoViewIfNeeded();
    await screenshot(page, 'fleet-simulation');
    // The refused mission's 422 is the one line in the console.
    assert.deepEqual(problems.filter((p) => !/status of 422/.test(p)), []);
    assert.equal(problems.length, 1);
  });
});
