// The Fleet view: a simulated day on a time slider (UAV positions and states at that time),
// reservations per place, weather areas drawn on the map and submitted, missions and the
// reroutes a report caused.
//
// The fleet API is newer than the rest of the server, so the view appears only where the server
// has it: its OpenAPI document lists /api/v1/maps/{map}/uavs and that answers. The JSON shapes
// are read leniently (see field()), since they were designed alongside this page; docs/WEB.md
// lists what the view expects.
import * as L from '/web/vendor/leaflet/leaflet.esm.min.js';
import * as api from './api.js';
import { dateTime, el, fixed, localInputValue } from './format.js';
import * as layers from './layers.js';
import { on, state } from './state.js';
import { setBusyText, showError, showInfo, withBusy } from './ui.js';

const view = document.getElementById('view-fleet');
const tab = document.getElementById('tab-fleet');
let available = false;
let built = false;
const overlays = { uavs: null, weather: null, reservations: null, drawing: null };
let timeline = null; // {features, start, end}
let playTimer = null;

// The first of several names a field may have, so small differences of shape do not break it.
function field(object, ...names) {
  for (const name of names) if (object && object[name] !== undefined) return object[name];
  return undefined;
}

function listOf(body, ...names) {
  if (Array.isArray(body)) return body;
  const found = field(body, ...names);
  return Array.isArray(found) ? found : [];
}

// Whether this server has the fleet API; shows or hides the tab. Never answers an error: a
// server without it is normal.
export async function detectFleet(mapId) {
  available = false;
  try {
    if (!state.openapi) state.openapi = await api.get('/openapi.json');
    // Compared with the parameters' names left out ({map} or {id}).
    const shape = (path) => path.replace(/\{[^}]*\}/g, '{}');
    const paths = Object.keys(state.openapi.paths || {}).map(shape);
    const needed = ['/api/v1/maps/{}/uavs', '/api/v1/maps/{}/simulations'];
    if (needed.every((p) => paths.includes(p))) {
      await api.get(`/api/v1/maps/${mapId}/uavs`);
      available = true;
    }
  } catch {
    available = false;
  }
  tab.hidden = !available;
  document.body.dataset.fleet = available ? 'on' : 'off';
  if (available && !built) build();
  if (available) await refreshUavs();
}

const $ = (id) => document.getElementById(id);

function build() {
  built = true;
  const now = Date.now() + 86400000;
  const dayValue = localInputValue(now).slice(0, 10);
  view.replaceChildren(
    el('section', { class: 'fleet-section', 'aria-labelledby': 'sim-heading' },
      el('h2', { id: 'sim-heading', text: 'Simulate a day' }),
      el('form', { id: 'sim-form', class: 'form' },
        el('label', {}, 'Day', el('input', { id: 'sim-day', type: 'date', value: dayValue, required: true })),
        el('label', {}, 'Planner', el('select', { id: 'sim-planner' },
          el('option', { value: 'prioritized' }, 'prioritized (reservations first)'),
          el('option', { value: 'rank' }, 'rank (the paper\'s protocol)'))),
        el('label', {}, 'UAVs per store', el('input', { id: 'sim-uavs', type: 'number', min: 1, max: 50, value: 2 })),
        el('label', {}, 'Missions (generated over the day)', el('input', { id: 'sim-missions', type: 'number', min: 1, max: 5000, value: 40 })),
        el('button', { type: 'submit', id: 'sim-submit', class: 'primary' }, 'Run the simulation')),
      el('progress', { id: 'sim-progress', max: 1, value: 0, hidden: true, 'aria-label': 'Simulation progress' }),
      el('div', { id: 'sim-result', hidden: true },
        el('dl', { id: 'sim-totals', class: 'totals' }),
        el('div', { class: 'slider' },
          el('button', { type: 'button', id: 'sim-play', 'aria-pressed': 'false' }, 'Play'),
          el('label', {}, 'Time ', el('input', { id: 'sim-time', type: 'range', min: 0, max: 1000, value: 0, step: 1 })),
          el('output', { id: 'sim-clock', for: 'sim-time' })),
        el('p', { id: 'sim-now', class: 'hint', 'aria-live': 'polite' }),
        el('div', { class: 'table-wrap', tabindex: 0, role: 'region', 'aria-label': 'Missions of the simulation' },
          el('table', { id: 'sim-missions-table', class: 'table' }, el('thead'), el('tbody'))))),
    el('section', { class: 'fleet-section', 'aria-labelledby': 'weather-heading' },
      el('h2', { id: 'weather-heading', text: 'Weather report' }),
      el('p', { class: 'hint', text: 'Draw the area: press "Draw", click its corners on the map, then "Finish".' }),
      el('form', { id: 'weather-form', class: 'form' },
        el('div', { class: 'row' },
          el('button', { type: 'button', id: 'weather-draw' }, 'Draw'),
          el('button', { type: 'button', id: 'weather-finish', disabled: true }, 'Finish'),
          el('button', { type: 'button', id: 'weather-clear' }, 'Clear')),
        el('label', {}, 'Kind', el('select', { id: 'weather-kind' },
          el('option', { value: 'cloud' }, 'cloud (less charging)'),
          el('option', { value: 'rain' }, 'rain (no flying)'),
          el('option', { value: 'wind' }, 'wind (no flying)'))),
        el('label', {}, 'Charging factor (cloud, 0–1)', el('input', { id: 'weather-factor', type: 'number', min: 0, max: 1, step: 0.05, value: 0.4 })),
        el('label', {}, 'From', el('input', { id: 'weather-from', type: 'datetime-local', value: `${dayValue}T10:00` })),
        el('label', {}, 'To', el('input', { id: 'weather-to', type: 'datetime-local', value: `${dayValue}T14:00` })),
        el('button', { type: 'submit', id: 'weather-submit', class: 'primary' }, 'Submit the report')),
      el('h3', { text: 'Reroutes' }),
      el('ul', { id: 'reroutes', class: 'plain' })),
    el('section', { class: 'fleet-section', 'aria-labelledby': 'mission-heading' },
      el('h2', { id: 'mission-heading', text: 'Add a mission' }),
      el('form', { id: 'mission-form', class: 'form' },
        el('p', { class: 'hint', text: 'The destination is the Plan tab\'s "To" (click a landing place).' }),
        el('label', {}, 'Release', el('input', { id: 'mission-release', type: 'datetime-local', value: `${dayValue}T09:00` })),
        el('label', {}, 'Weight (kg)', el('input', { id: 'mission-weight', type: 'number', min: 0, step: 0.1, value: 1 })),
        el('button', { type: 'submit', id: 'mission-submit', class: 'primary' }, 'Add the mission')),
      el('ul', { id: 'missions', class: 'plain' })),
    el('section', { class: 'fleet-section', 'aria-labelledby': 'uav-heading' },
      el('h2', { id: 'uav-heading', text: 'UAVs and reservations' }),
      el('div', { class: 'table-wrap', tabindex: 0, role: 'region', 'aria-label': 'UAVs' },
        el('table', { id: 'uav-table', class: 'table' }, el('thead'), el('tbody'))),
      el('p', { id: 'reservation-note', class: 'hint' })),
  );
  overlays.uavs = layers.overlay('Fleet: UAVs', L.layerGroup());
  overlays.weather = layers.overlay('Fleet: weather', L.layerGroup());
  overlays.reservations = layers.overlay('Fleet: reservations', L.layerGroup());
  $('sim-form').addEventListener('submit', runSimulation);
  // The report's window and the mission's release follow the day chosen for the simulation.
  $('sim-day').addEventListener('change', () => {
    const day = $('sim-day').value;
    if (!day) return;
    for (const [id, time] of [['weather-from', '10:00'], ['weather-to', '14:00'], ['mission-release', '09:00']])
      $(id).value = `${day}T${time}`;
  });
  $('sim-time').addEventListener('input', () => showTime(sliderTime()));
  $('sim-play').addEventListener('click', togglePlay);
  $('weather-draw').addEventListener('click', startDrawing);
  $('weather-finish').addEventListener('click', finishDrawing);
  $('weather-clear').addEventListener('click', clearDrawing);
  $('weather-form').addEventListener('submit', submitWeather);
  $('mission-form').addEventListener('submit', submitMission);
}

on('map', () => {
  stopPlay();
  timeline = null;
  for (const layer of Object.values(overlays)) layer?.clearLayers?.();
});

async function refreshUavs() {
  const body = await api.get(`/api/v1/maps/${state.mapId}/uavs`).catch(() => []);
  const uavs = listOf(body, 'uavs', 'items');
  $('uav-table').tHead.replaceChildren(el('tr', {}, ['UAV', 'Store', 'State', 'Busy until'].map((h) => el('th', { scope: 'col', text: h }))));
  $('uav-table').tBodies[0].replaceChildren(...uavs.map((u) => el('tr', {},
    el('th', { scope: 'row', text: String(field(u, 'name', 'id')) }),
    el('td', { text: String(field(u, 'store_id', 'store') ?? '') }),
    el('td', { text: String(field(u, 'state') ?? '') }),
    el('td', { text: dateTime(field(u, 'busy_until')) }))));
}

// --- the simulation: start it, poll it with progress, then play its timeline ---

async function runSimulation(event) {
  event.preventDefault();
  stopPlay();
  const body = {
    day: $('sim-day').value,
    planner: $('sim-planner').value,
    uavs_per_store: Number($('sim-uavs').value),
    generate: { missions: Number($('sim-missions').value) },
  };
  const progress = $('sim-progress');
  await withBusy('Simulating the day', [$('sim-submit')], async () => {
    progress.hidden = false;
    progress.value = 0;
    const { body: started, location } = await api.post(`/api/v1/maps/${state.mapId}/simulations`, body);
    let simulation = started;
    const where = location || field(started, 'links')?.self || `/api/v1/simulations/${field(started, 'id')}`;
    // A long run answers at once (202) and reports its progress; a short one may be done already.
    for (let i = 0; !done(simulation) && i < 3600; i++) {
      await new Promise((resolve) => setTimeout(resolve, 500));
      simulation = await api.get(where);
      const fraction = progressOf(simulation);
      progress.value = fraction;
      setBusyText(`Simulating the day… ${Math.round(fraction * 100)} %`);
    }
    progress.value = 1;
    if (field(simulation, 'state', 'status') === 'failed')
      throw new api.ApiError({ code: 'Internal', detail: field(simulation, 'error', 'detail') || 'the simulation failed' });
    await showSimulation(simulation, where);
  });
  progress.hidden = true;
}

function done(simulation) {
  const s = field(simulation, 'state', 'status');
  return s === undefined ? Boolean(field(simulation, 'totals')) : ['done', 'finished', 'complete', 'completed', 'failed'].includes(s);
}

function progressOf(simulation) {
  const p = field(simulation, 'progress');
  if (typeof p === 'number') return p > 1 ? p / 100 : p;
  if (p && p.total) return (p.done ?? 0) / p.total;
  return 0;
}

// A value of a row or total as text: whole numbers as they are, others to two places, times
// in the map's zone.
function shown(value) {
  if (typeof value === 'number') return Number.isInteger(value) ? String(value) : fixed(value, 2);
  if (typeof value === 'string' && /^\d{4}-\d\d-\d\dT/.test(value)) return dateTime(value);
  return String(value ?? '');
}

async function showSimulation(simulation, where) {
  const totals = field(simulation, 'totals') || {};
  $('sim-totals').replaceChildren(...Object.entries(totals).flatMap(([k, v]) =>
    [el('dt', { text: k.replace(/_/g, ' ') }), el('dd', { text: shown(v) })]));
  const rows = listOf(simulation, 'missions', 'rows');
  const columns = rows.length ? Object.keys(rows[0]).filter((k) => typeof rows[0][k] !== 'object') : [];
  $('sim-missions-table').tHead.replaceChildren(el('tr', {}, columns.map((c) => el('th', { scope: 'col', text: c.replace(/_/g, ' ') }))));
  $('sim-missions-table').tBodies[0].replaceChildren(...rows.map((r) => el('tr', {},
    columns.map((c) => el('td', { text: shown(r[c]) })))));
  let geojson = field(simulation, 'timeline', 'geojson');
  if (typeof geojson === 'string') geojson = await api.get(geojson); // a link to it
  if (!geojson) geojson = await api.get(`${where}${where.includes('?') ? '&' : '?'}f=geojson`);
  const features = (geojson?.features || []).filter((f) => f.properties?.start_time);
  const times = features.flatMap((f) => [Date.parse(f.properties.start_time), Date.parse(f.properties.end_time || f.properties.start_time)]);
  timeline = { features, start: Math.min(...times), end: Math.max(...times) };
  $('sim-result').hidden = false;
  $('sim-time').value = 0;
  showTime(timeline.start);
  await showReservations(timeline.start, timeline.end);
}

function sliderTime() {
  if (!timeline) return 0;
  return timeline.start + (Number($('sim-time').value) / 1000) * (timeline.end - timeline.start);
}

// Where each UAV is at `ms`: on a track (interpolated along it) or at a stop.
function positionsAt(ms) {
  const byUav = new Map();
  for (const f of timeline.features) {
    const p = f.properties;
    const from = Date.parse(p.start_time);
    const to = Date.parse(p.end_time || p.start_time);
    if (ms < from || ms > to) continue;
    const uav = field(p, 'uav_id', 'uav', 'uav_name') ?? '?';
    let latlng;
    let status;
    if (f.geometry.type === 'LineString') {
      latlng = along(f.geometry.coordinates, to > from ? (ms - from) / (to - from) : 0);
      status = 'flying';
    } else if (f.geometry.type === 'Point') {
      latlng = L.latLng(f.geometry.coordinates[1], f.geometry.coordinates[0]);
      status = field(p, 'state', 'role', 'kind') || 'on the ground';
      if (status === 'stop') status = p.charge_min > 0 ? 'charging' : 'waiting';
    } else continue;
    byUav.set(uav, { latlng, status, mission: field(p, 'mission_id', 'mission') });
  }
  return byUav;
}

function along(coordinates, fraction) {
  const points = coordinates.map(([lon, lat]) => L.latLng(lat, lon));
  if (points.length === 1) return points[0];
  const lengths = points.slice(1).map((p, i) => points[i].distanceTo(p));
  let left = fraction * lengths.reduce((a, b) => a + b, 0);
  for (let i = 0; i < lengths.length; i++) {
    if (left <= lengths[i] || i === lengths.length - 1) {
      const t = lengths[i] ? Math.min(left / lengths[i], 1) : 0;
      return L.latLng(points[i].lat + t * (points[i + 1].lat - points[i].lat),
        points[i].lng + t * (points[i + 1].lng - points[i].lng));
    }
    left -= lengths[i];
  }
  return points[points.length - 1];
}

const STATUS_COLOURS = { flying: '#1565c0', charging: '#fbc02d', waiting: '#9e9e9e' };

function showTime(ms) {
  if (!timeline) return;
  $('sim-clock').textContent = dateTime(new Date(ms).toISOString());
  overlays.uavs.clearLayers();
  const counts = {};
  for (const [uav, { latlng, status }] of positionsAt(ms)) {
    counts[status] = (counts[status] || 0) + 1;
    L.circleMarker(latlng, {
      radius: 6, color: '#000', weight: 1, fillOpacity: 1,
      fillColor: STATUS_COLOURS[status] || '#43a047', className: `uav uav-${status}`,
    }).bindTooltip(`UAV ${uav}: ${status}`).addTo(overlays.uavs);
  }
  const summary = Object.entries(counts).map(([s, n]) => `${n} ${s}`).join(', ');
  $('sim-now').textContent = `${dateTime(new Date(ms).toISOString())}: ${summary || 'no UAV out'}`;
  $('sim-now').dataset.uavs = String(overlays.uavs.getLayers().length);
}

function togglePlay() {
  if (playTimer) {
    stopPlay();
    return;
  }
  $('sim-play').textContent = 'Pause';
  $('sim-play').setAttribute('aria-pressed', 'true');
  // A day in about 30 s: 1000 slider steps, one every 30 ms.
  playTimer = setInterval(() => {
    const slider = $('sim-time');
    const next = Number(slider.value) + 1;
    if (next > 1000) {
      stopPlay();
      return;
    }
    slider.value = next;
    showTime(sliderTime());
  }, 30);
}

function stopPlay() {
  if (!playTimer) return;
  clearInterval(playTimer);
  playTimer = null;
  $('sim-play').textContent = 'Play';
  $('sim-play').setAttribute('aria-pressed', 'false');
}

// Reservations of the day: how many slots each place has held at most, against its capacity.
async function showReservations(fromMs, toMs) {
  const query = new URLSearchParams({ from: new Date(fromMs).toISOString(), to: new Date(toMs).toISOString() });
  const body = await api.get(`/api/v1/maps/${state.mapId}/reservations?${query}`).catch((e) => {
    showError(e);
    return [];
  });
  const reservations = listOf(body, 'reservations', 'items');
  const perPlace = new Map();
  for (const r of reservations) {
    const place = field(r, 'place_id', 'place');
    perPlace.set(place, (perPlace.get(place) || 0) + 1);
  }
  overlays.reservations.clearLayers();
  for (const [place, count] of perPlace) {
    const at = layers.latLngOfId(place);
    if (!at) continue;
    L.circleMarker(at, { radius: 10 + Math.min(count, 10), color: '#6a1b9a', weight: 2, fill: false, className: 'reservation' })
      .bindTooltip(`${place}: ${count} reservations`).addTo(overlays.reservations);
  }
  $('reservation-note').textContent = `${reservations.length} reservations at ${perPlace.size} places in the simulated day (purple rings).`;
}

// --- weather: a polygon drawn on the map, submitted as a report ---

let drawing = null; // {points, line}

function startDrawing() {
  clearDrawing();
  drawing = { points: [], shape: L.polygon([], { color: '#0277bd', weight: 2, dashArray: '4 4' }).addTo(overlays.weather) };
  layers.map().on('click', addCorner);
  layers.setPicking(false);
  $('weather-finish').disabled = false;
  showInfo('Click the corners of the area on the map, then press Finish.');
}

function addCorner(event) {
  drawing.points.push(event.latlng);
  drawing.shape.setLatLngs(drawing.points);
}

function finishDrawing() {
  layers.map().off('click', addCorner);
  layers.setPicking(true);
  $('weather-finish').disabled = true;
  if (!drawing || drawing.points.length < 3) showInfo('An area needs at least three corners: press Draw and try again.');
}

function clearDrawing() {
  layers.map().off('click', addCorner);
  layers.setPicking(true);
  if (drawing) overlays.weather.removeLayer(drawing.shape);
  drawing = null;
}

async function submitWeather(event) {
  event.preventDefault();
  if (!drawing || drawing.points.length < 3) {
    showInfo('Draw the area first (at least three corners).');
    return;
  }
  const ring = drawing.points.map((p) => [p.lng, p.lat]);
  ring.push(ring[0]);
  const kind = $('weather-kind').value;
  const body = {
    kind,
    area: { type: 'Polygon', coordinates: [ring] },
    from: `${$('weather-from').value}:00`,
    to: `${$('weather-to').value}:00`,
  };
  if (kind === 'cloud') body.charging_factor = Number($('weather-factor').value);
  await withBusy('Submitting the report', [$('weather-submit')], async () => {
    const { body: answer } = await api.post(`/api/v1/maps/${state.mapId}/weather`, body);
    const changed = listOf(answer, 'changed', 'rerouted', 'missions');
    $('reroutes').replaceChildren(...(changed.length ? changed.map((m) => el('li', {},
      `mission ${field(m, 'id', 'mission_id') ?? m}: ${field(m, 'reason', 'kind') || 'rerouted'}`)) : [el('li', { text: 'no mission was affected' })]));
    drawing = null;
  });
}

// --- missions: one added from the Plan tab's destination ---

async function submitMission(event) {
  event.preventDefault();
  const to = document.getElementById('plan-to').value;
  if (!to) {
    showInfo('Choose the destination in the Plan tab first (click a landing place).');
    return;
  }
  const mission = { to, release: `${$('mission-release').value}:00`, weight_kg: Number($('mission-weight').value) };
  await withBusy('Adding the mission', [$('mission-submit')], async () => {
    const { body, location } = await api.post(`/api/v1/maps/${state.mapId}/missions`, { missions: [mission] });
    const created = listOf(body, 'missions')[0] || body;
    const id = field(created, 'id') ?? (location || '').split('/').pop();
    const detail = await api.get(`/api/v1/missions/${id}`);
    $('missions').prepend(el('li', {}, `mission ${id} to ${to}: ${field(detail, 'state') || 'planned'}` +
      (field(detail, 'uav_id') ? `, UAV ${detail.uav_id}` : '')));
    await refreshUavs();
  });
}
