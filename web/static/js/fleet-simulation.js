// A simulated day, apart from the fleet: POST /api/v1/maps/{map}/simulations (a generated day),
// then GET of its Location every half second with its progress until it is done or failed; its
// totals, per-mission rows and the links to its GeoJSON day and CSV rows.
import * as api from './api.js';
import { dateTime, duration, el, fixed, localInputValue, percent } from './format.js';
import { on, state } from './state.js';
import { setBusyText, withBusy } from './ui.js';

const $ = (id) => document.getElementById(id);
const progress = $('sim-progress');
const status = $('sim-status');
const POLL_MS = 500;

on('fleet', (fleet) => {
  if ($('sim-day').value) return;
  const day = fleet.clock ? Date.parse(fleet.clock) : Date.now() + 86400000;
  $('sim-day').value = localInputValue(day).slice(0, 10);
});

on('map', () => {
  $('sim-result').hidden = true;
  status.textContent = '';
});

$('sim-form').addEventListener('submit', async (event) => {
  event.preventDefault();
  const request = {
    generate: { count: Number($('sim-missions').value), seed: Number($('sim-seed').value), date: $('sim-day').value },
    planner: $('sim-planner').value,
    uavs_per_store: Number($('sim-uavs').value),
  };
  $('sim-result').hidden = true;
  await withBusy('Simulating the day', [$('sim-submit')], async () => {
    progress.value = 0;
    progress.hidden = false;
    try {
      const { body, location } = await api.post(`/api/v1/maps/${state.mapId}/simulations`, request);
      const where = location || body.links.self;
      let simulation = body;
      showProgress(simulation);
      while (simulation.state === 'queued' || simulation.state === 'running') {
        await new Promise((resolve) => setTimeout(resolve, POLL_MS));
        simulation = await api.get(where);
        showProgress(simulation);
      }
      if (simulation.state === 'failed')
        throw new api.ApiError({ code: 'SimulationFailed', detail: simulation.error || 'no reason given' });
      showResult(simulation);
    } finally {
      progress.hidden = true;
    }
  });
});

function showProgress(simulation) {
  const p = simulation.progress || {};
  const fraction = p.total ? p.done / p.total : 0;
  progress.value = simulation.state === 'done' ? 1 : fraction;
  // phase: plan, repair or simulate while running (done at the end: the state says it)
  const phase = p.phase && p.phase !== simulation.state ? `${p.phase}, ` : '';
  const counted = p.total ? `: ${phase}${p.done} of ${p.total} missions` : '';
  const clock = p.clock ? `, the day's clock at ${dateTime(p.clock)}` : '';
  status.textContent = `Simulation ${simulation.id} ${simulation.state}${counted}${clock}`;
  status.dataset.state = simulation.state;
  setBusyText(`Simulating the day… ${Math.round(fraction * 100)} %`);
}

// Totals in words; data-value keeps the API's number for the tests.
const TOTALS = [
  ['missions', 'Missions', String],
  ['planned', 'Planned', String],
  ['undeliverable', 'Undeliverable', String],
  ['delayed', 'Delayed to a later day', String],
  ['reroutes', 'Reroutes', String],
  ['total_mission_min', 'Total mission time (Eq. 7)', duration],
  ['mean_delivery_min', 'Mean delivery time', duration],
  ['p95_delivery_min', '95th percentile delivery', duration],
  ['total_charge_min', 'Charging', duration],
  ['total_waiting_min', 'Waiting', duration],
  ['uav_utilisation', 'UAV utilisation', percent],
  ['uavs', 'UAVs', String],
  ['run_ms', 'Run time', (ms) => `${fixed(ms)} ms`],
];

function showResult(simulation) {
  const t = simulation.totals;
  const items = TOTALS.filter(([key]) => typeof t[key] === 'number').map(([key, name, show]) =>
    [name, show(t[key]), { total: key, value: String(t[key]) }]);
  const occupancy = Object.entries(t.max_occupancy || {});
  if (occupancy.length) {
    const most = Math.max(...occupancy.map(([, n]) => n));
    const where = occupancy.filter(([, n]) => n === most).map(([p]) => p);
    items.push(['Most UAVs at one place', `${most} (${where.join(', ')})`, { total: 'max_occupancy', value: String(most) }]);
  }
  items.push(['Capacity violations', String(t.capacity_violations?.length ?? 0), { total: 'capacity_violations' }]);
  $('sim-totals').replaceChildren(...items.flatMap(([name, text, data]) =>
    [el('dt', { text: name }), el('dd', { text, dataset: data })]));
  $('sim-downloads').replaceChildren(
    el('li', {}, el('a', { href: simulation.links.geojson, download: `simulation-${simulation.id}.geojson`, class: 'download download-geojson' }, 'The day as GeoJSON (QGIS Temporal Controller)')),
    el('li', {}, el('a', { href: simulation.links.csv, download: `simulation-${simulation.id}.csv`, class: 'download download-csv' }, 'The rows as CSV')));
  $('sim-missions-table').tBodies[0].replaceChildren(...simulation.missions.map((m) => el('tr', { dataset: { mission: m.id, status: m.status } },
    el('th', { scope: 'row', text: m.id }),
    el('td', { text: m.status, title: m.reason || '' }),
    el('td', { text: m.destination ?? '' }),
    el('td', { text: m.uav ?? '' }),
    el('td', { text: dateTime(m.release) }),
    el('td', { text: dateTime(m.delivery) }),
    el('td', { class: 'num', text: fixed(m.delivery_min), dataset: { value: String(m.delivery_min ?? '') } }),
    el('td', { class: 'num', text: fixed(m.charge_min) }),
    el('td', { class: 'num', text: String(m.delay_days ?? '') }),
    el('td', { class: 'num', text: String(m.reroutes?.length ?? 0), title: (m.reroutes || []).map((r) => r.reason).join(', ') }))));
  $('sim-result').hidden = false;
}
