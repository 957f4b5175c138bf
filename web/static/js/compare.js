// The Compare view: the Plan tab's request run with several algorithms at once
// (POST /api/v1/maps/{id}/routes/compare), their totals side by side and their paths drawn.
import * as L from '/web/vendor/leaflet/leaflet.esm.min.js';
import * as api from './api.js';
import { duration, el, fixed, shortDuration } from './format.js';
import * as layers from './layers.js';
import { missing, routeRequest } from './plan.js';
import { algorithmsFor, on, state } from './state.js';
import { showInfo, withBusy } from './ui.js';

const form = document.getElementById('compare-form');
const boxes = document.getElementById('compare-algorithms');
const submit = document.getElementById('compare-submit');
const result = document.getElementById('compare-result');
const COLOURS = ['#d62728', '#1f77b4', '#2ca02c', '#9467bd', '#ff7f0e', '#17becf', '#8c564b', '#e377c2'];
// The exact solver against the paper's algorithms: checked by default when they fit the mode.
const DEFAULTS = ['exact', 'goa', 'cta', 'dg-cta', 'w-dij', 'd-dij'];
let compareLayer = null;

on('charging', (mode) => {
  const algorithms = algorithmsFor(mode);
  boxes.replaceChildren(...algorithms.map((a) => el('label', { class: 'check', title: a.summary },
    el('input', { type: 'checkbox', name: 'algorithm', value: a.name, checked: DEFAULTS.includes(a.name) }),
    ` ${a.name}`)));
});

on('map', () => clear());
on('selection', ({ from, to }) => {
  document.getElementById('compare-route').textContent = from && to ? `${from} → ${to}` : 'not chosen yet';
});

function clear() {
  if (compareLayer) layers.removeOverlay(compareLayer);
  compareLayer = null;
  result.hidden = true;
}

form.addEventListener('submit', async (event) => {
  event.preventDefault();
  const lacking = missing();
  const chosen = [...boxes.querySelectorAll('input:checked')].map((b) => b.value);
  if (lacking || chosen.length === 0 || chosen.length > 8) {
    showInfo(lacking || (chosen.length ? 'The server compares at most 8 algorithms at once: untick some.' : 'Choose at least one algorithm.'));
    return;
  }
  const request = routeRequest();
  delete request.algorithm;
  request.algorithms = chosen;
  await withBusy(`Comparing ${chosen.length} algorithms`, [submit], async () => {
    const { body } = await api.post(`/api/v1/maps/${state.mapId}/routes/compare`, request);
    show(body);
  });
});

function show(body) {
  const results = body.results;
  const ok = results.filter((r) => r.totals.status !== 'no_route' && Number.isFinite(r.totals.total_min));
  const best = Math.min(...ok.map((r) => r.totals.total_min));
  const columns = [
    ['Status', (t) => (t.status === 'budget_exceeded' ? 'time limit' : t.status)],
    ['Total (h:mm)', (t) => shortDuration(t.total_min)],
    ['vs best (min)', (t) => (Number.isFinite(t.total_min) ? `+${fixed(t.total_min - best)}` : '')],
    ['Flying', (t) => shortDuration(t.flight_min)],
    ['Charging', (t) => shortDuration(t.charge_min)],
    ['Waiting', (t) => shortDuration(t.wait_min)],
    ['Distance', (t) => `${fixed(t.distance_km, 2)} km`],
    ['Stops', (t) => String(t.stops ?? '')],
    ['Search', (t) => `${fixed(t.runtime_ms)} ms`],
  ];
  const table = document.getElementById('compare-table');
  // Algorithms as columns, side by side; the measures as rows.
  table.tHead.replaceChildren(el('tr', {}, el('th', { scope: 'col', text: 'Algorithm' }),
    results.map((r, i) => el('th', { scope: 'col', dataset: { algorithm: r.algorithm } },
      el('span', { class: 'swatch line', style: `background:${COLOURS[i % COLOURS.length]}` }), r.algorithm))));
  table.tBodies[0].replaceChildren(...columns.map(([name, value]) => el('tr', {},
    el('th', { scope: 'row', text: name }),
    results.map((r) => el('td', {
      class: r.totals.total_min === best ? 'best' : '',
      dataset: { algorithm: r.algorithm, value: name.startsWith('Total') ? String(r.totals.total_min) : undefined },
    }, value(r.totals))))));
  result.hidden = false;

  if (compareLayer) layers.removeOverlay(compareLayer);
  compareLayer = L.layerGroup();
  results.forEach((r, i) => {
    const points = r.path.map((id) => layers.latLngOfId(id)).filter(Boolean);
    if (points.length < 2) return;
    // Offset dashes so that shared legs of several algorithms stay visible.
    L.polyline(points, {
      color: COLOURS[i % COLOURS.length], weight: 3, opacity: 0.85, dashArray: i ? `${6 + i * 2} 6` : null,
      className: `compare-path compare-${r.algorithm}`,
    }).bindTooltip(`${r.algorithm}: ${duration(r.totals.total_min)}`).addTo(compareLayer);
  });
  layers.overlay('Compared routes', compareLayer);
}
