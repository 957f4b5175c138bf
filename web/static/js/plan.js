// The Plan view: the route request (from clicks on the map or the lists), the route drawn with
// its legs and stops, the schedule table, the battery chart, the totals and the downloads.
import * as L from '/web/vendor/leaflet/leaflet.esm.min.js';
import * as api from './api.js';
import { drawChart } from './chart.js';
import {
  dateTime, duration, el, fixed, instantOfLocal, localInputValue, percent, zoneOffset,
} from './format.js';
import * as layers from './layers.js';
import { algorithmsFor, emit, modelsFor, on, state } from './state.js';
import { showInfo, withBusy } from './ui.js';

const form = document.getElementById('plan-form');
const from = document.getElementById('plan-from');
const to = document.getElementById('plan-to');
const depart = document.getElementById('plan-depart');
const charging = document.getElementById('plan-charging');
const model = document.getElementById('plan-model');
const algorithm = document.getElementById('plan-algorithm');
const reserve = document.getElementById('plan-reserve');
const night = document.getElementById('plan-night');
const uav = document.getElementById('plan-uav');
const payload = document.getElementById('plan-payload');
const uavNote = document.getElementById('plan-uav-note');
const submit = document.getElementById('plan-submit');
const result = document.getElementById('route-result');

export const ROLE_COLOURS = { source: '#2e7d32', charging: '#fbc02d', target: '#6a1b9a' };
const ROLE_NAMES = { source: 'start', charging: 'charging', target: 'destination' };
let routeLayer = null;

// The route request the form describes (Compare sends the same with `algorithms`).
export function routeRequest() {
  const body = {
    from: from.value,
    to: to.value,
    depart: `${depart.value}:00`.slice(0, 19), // local time of the map: the API reads it so
    charging: charging.value,
    algorithm: algorithm.value,
  };
  if (charging.value === 'dynamic' && model.value) body.charging_model = model.value;
  if (uav.value && uav.value !== 'paper-2022') body.uav = uav.value;
  const parcel = Number(payload.value);
  if (parcel > 0) body.payload_kg = parcel;
  // The form shows the drone's defaults once it is chosen, so what it shows is what is sent.
  const reserveFraction = Number(reserve.value) / 100;
  if (reserveFraction > 0 || body.uav) body.reserve = reserveFraction;
  if (night.checked || body.uav) body.night_flight = night.checked;
  return body;
}

function chosenProfile() {
  return state.profiles.find((p) => p.id === uav.value) || state.profiles[0];
}

// A drone chosen: its reserve and night flight become the form's, its payload bounds the parcel.
function refreshProfile() {
  const profile = chosenProfile();
  if (!profile) return;
  reserve.value = String(Math.round(profile.reserve * 100));
  night.checked = profile.night_flight;
  payload.max = String(profile.max_payload_kg);
  payload.disabled = !(profile.max_payload_kg > 0);
  if (payload.disabled) payload.value = '0';
  uavNote.textContent = `${profile.max_range_km} km at ${fixed(profile.cruise_speed_kmh)} km/h, `
    + `${duration(profile.full_charge_min)} for a full charge`
    + (profile.max_payload_kg > 0
      ? `; up to ${profile.max_payload_kg} kg (${profile.range_at_max_payload_km} km with it)` : '; no parcel modelled');
}

on('profiles', (profiles) => {
  const keep = uav.value || 'paper-2022';
  fillOptions(uav, profiles.map((p) => ({ value: p.id, name: p.name })),
    (p) => (p.name ? `${p.value} – ${p.name}` : p.value), profiles.some((p) => p.id === keep) ? keep : 'paper-2022');
  refreshProfile();
});

// What the form lacks, in words, before anything is sent.
export function missing() {
  if (!from.value) return 'Choose a store to start from: click one on the map or pick it in the list.';
  if (!to.value) return 'Choose a destination: click a landing place on the map or pick it in the list.';
  if (!depart.value) return 'Give a departure time.';
  return '';
}

function fillOptions(select, items, label, selected) {
  select.replaceChildren(...items.map((item) =>
    el('option', { value: item.value, selected: item.value === selected }, label(item))));
}

function refreshAlgorithms() {
  const mode = charging.value;
  const keep = algorithm.value || 'exact';
  const algorithms = algorithmsFor(mode);
  fillOptions(algorithm, algorithms.map((a) => ({ ...a, value: a.name })),
    (a) => `${a.name}: ${a.summary}`, algorithms.some((a) => a.name === keep) ? keep : 'exact');
  const models = modelsFor(mode);
  const keepModel = model.value;
  fillOptions(model, models.map((m) => ({ value: m })), (m) => m.value,
    models.includes(keepModel) ? keepModel : models[0]);
  model.disabled = mode !== 'dynamic';
  emit('charging', mode);
}

function refreshSelection() {
  layers.showSelection(from.value, to.value);
  emit('selection', { from: from.value, to: to.value });
}

// A new map: fill the lists, keep the form's other choices.
on('map', () => {
  const storeItems = state.stores.map((s) => ({ value: s.id, name: s.name }));
  const placeItems = state.places.map((p) => ({ value: p.id, name: p.name }));
  const named = (item) => (item.name ? `${item.value} – ${item.name}` : item.value);
  fillOptions(from, [{ value: '', name: '' }, ...storeItems], (i) => (i.value ? named(i) : 'choose a store…'), '');
  fillOptions(to, [{ value: '', name: '' }, ...placeItems], (i) => (i.value ? named(i) : 'choose a landing place…'), '');
  if (!depart.value) {
    // Tomorrow at 08:00 in the map's time zone: a morning with the sun ahead.
    const tomorrow = localInputValue(Date.now() + 86400000).slice(0, 10);
    depart.value = `${tomorrow}T08:00`;
  }
  layers.setDeparture(instantOfLocal(depart.value));
  clearRoute();
});

on('info', refreshAlgorithms);
charging.addEventListener('change', refreshAlgorithms);
uav.addEventListener('change', refreshProfile);
from.addEventListener('change', refreshSelection);
to.addEventListener('change', refreshSelection);
depart.addEventListener('change', () => {
  if (depart.value) layers.setDeparture(instantOfLocal(depart.value));
});

// A store clicked is the start, a landing place the destination, whichever tab is open (Compare
// and the fleet's missions use them too).
layers.onPick((kind, id) => {
  if (kind === 'store') from.value = id;
  else to.value = id;
  refreshSelection();
});

form.addEventListener('submit', async (event) => {
  event.preventDefault();
  const lacking = missing();
  if (lacking) {
    showInfo(lacking);
    return;
  }
  await withBusy('Planning the route', [submit], async () => {
    const { body, location } = await api.post(`/api/v1/maps/${state.mapId}/routes`, routeRequest());
    const id = Number((location || '').split('/').pop());
    showRoute(id, body);
  });
});

function clearRoute() {
  if (routeLayer) layers.removeOverlay(routeLayer);
  routeLayer = null;
  result.hidden = true;
  state.route = null;
  emit('route', null);
}

export function showRoute(id, geojson) {
  state.route = { id, geojson };
  drawRoute(geojson);
  fillTotals(geojson.totals, geojson.request);
  fillSchedule(geojson);
  const start = Date.parse(geojson.totals.depart);
  drawChart(document.getElementById('route-chart'), document.getElementById('chart-legend'), geojson,
    zoneOffset(start));
  document.getElementById('route-title').textContent =
    `${id}: ${geojson.request.from} → ${geojson.request.to}`;
  result.hidden = false;
  result.dataset.routeId = String(id);
  emit('route', state.route);
}

function drawRoute(geojson) {
  if (routeLayer) layers.removeOverlay(routeLayer);
  routeLayer = L.geoJSON(geojson, {
    filter: (f) => f.properties.kind === 'leg' || f.properties.kind === 'stop',
    // Lines only: a style given to the stops' circle markers would replace their class.
    style: (f) => (f.properties.kind === 'leg'
      ? { color: '#e65100', weight: 4, opacity: 0.9, className: 'route-leg' } : {}),
    pointToLayer: (feature, latlng) => L.circleMarker(latlng, {
      radius: feature.properties.role === 'charging' ? 7 : 9,
      color: '#212121',
      weight: 1.5,
      fillColor: ROLE_COLOURS[feature.properties.role] || '#fbc02d',
      fillOpacity: 1,
      className: `route-stop route-stop-${feature.properties.role}`,
    }),
    onEachFeature: (feature, layer) => {
      const p = feature.properties;
      layer.bindTooltip(p.kind === 'leg'
        ? `leg ${p.seq}: ${p.from_id} → ${p.to_id}, ${fixed(p.dist_km, 2)} km, ${fixed(p.flight_min)} min`
        : `${p.place_id} (${p.role}): charge ${fixed(p.charge_min)} min, battery ${percent(p.energy_in)} → ${percent(p.energy_out)}`);
    },
  });
  layers.overlay('Route', routeLayer);
  routeLayer.bringToFront();
  const bounds = routeLayer.getBounds();
  // Keep the route clear of the legend in the bottom-left corner when it is open.
  const legend = document.querySelector('.legend[open]');
  const left = legend ? legend.offsetWidth + 30 : 40;
  if (bounds.isValid())
    layers.map().fitBounds(bounds, { paddingTopLeft: [left, 40], paddingBottomRight: [40, 40], maxZoom: 14 });
}

function fillTotals(totals, request) {
  const rows = [
    ['Status', totals.status === 'ok' ? 'ok' : `${totals.status}${totals.reason ? `: ${totals.reason}` : ''}`],
    ['Departs', dateTime(totals.depart)],
    ['Arrives', dateTime(totals.arrive)],
    ['Total time', duration(totals.total_min)],
    ['Flying', duration(totals.flight_min)],
    ['Charging', duration(totals.charge_min)],
    ['Waiting', duration(totals.wait_min)],
    ['Distance', `${fixed(totals.distance_km, 2)} km`],
    ['Stops', String(totals.stops)],
    ['Algorithm', `${totals.algorithm} (${request.charging_model})`],
    ['Drone', `${request.uav}${request.payload_kg > 0 ? `, ${request.payload_kg} kg parcel` : ''} (${fixed(request.max_range_km, 2)} km range)`],
    ['Search', `${fixed(totals.runtime_ms)} ms`],
  ];
  if (totals.optimality_gap_min !== undefined)
    rows.push(['Optimality gap', `at most ${fixed(totals.optimality_gap_min, 2)} min`]);
  if (totals.left_out_closed?.length) rows.push(['Left out (closed)', totals.left_out_closed.join(', ')]);
  if (totals.warnings?.length) rows.push(['Warnings', totals.warnings.join('; ')]);
  const list = document.getElementById('route-totals');
  list.replaceChildren(...rows.flatMap(([name, value]) => [el('dt', { text: name }),
    el('dd', { text: value, dataset: { total: name.toLowerCase().replace(/\W+/g, '-') } })]));
}

// "21 Jun 08:17" on two lines (day above time), so that the table fits a laptop's panel.
function timeCell(iso) {
  const [dayPart, timePart] = [dateTime(iso).slice(0, -6), dateTime(iso).slice(-5)];
  return el('td', { class: 'time', dataset: { value: iso } }, el('span', { class: 'day', text: dayPart }), ' ', timePart);
}

// One row per stop, in order; the cells carry the API's raw numbers in data-value (what the
// browser test compares against a direct API call), the text shows them rounded.
function fillSchedule(geojson) {
  const stops = geojson.features.filter((f) => f.properties.kind === 'stop')
    .map((f) => f.properties).sort((a, b) => a.seq - b.seq);
  const number = (value, text) => el('td', { class: 'num', dataset: { value: String(value) } }, text);
  const rows = stops.map((s) => el('tr', { dataset: { place: s.place_id, role: s.role } },
    el('th', { scope: 'row', title: `stop ${s.seq}: ${ROLE_NAMES[s.role] || s.role}` },
      el('span', { class: 'swatch dot', style: `background:${ROLE_COLOURS[s.role] || '#fbc02d'}`, 'aria-hidden': 'true' }),
      ` ${s.place_id}`, el('span', { class: 'sr-only', text: ` (${ROLE_NAMES[s.role] || s.role})` })),
    timeCell(s.arrival),
    timeCell(s.departure),
    number(s.charge_min, fixed(s.charge_min)),
    number(s.wait_min, fixed(s.wait_min)),
    number(s.energy_in, percent(s.energy_in)),
    number(s.energy_out, percent(s.energy_out))));
  document.querySelector('#schedule tbody').replaceChildren(...rows);
}
