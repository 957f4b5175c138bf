// Weather: an area drawn on the map (click its corners) and submitted as a report (a GeoJSON
// Feature to POST /api/v1/maps/{map}/weather); the missions it re-planned are listed from the
// answer, and every report of the map (GET .../weather) is drawn as an area.
import * as L from '/web/vendor/leaflet/leaflet.esm.min.js';
import * as api from './api.js';
import { dateTime, el, localInputValue } from './format.js';
import { lazyOverlay, loadFleet } from './fleet-data.js';
import * as layers from './layers.js';
import { on, state } from './state.js';
import { showError, showInfo, withBusy } from './ui.js';

const $ = (id) => document.getElementById(id);
const areaLayer = lazyOverlay('Fleet: weather');
const KIND_COLOURS = { rain: '#0277bd', wind: '#6d4c41', cloud: '#616161' };
let drawing = null; // {points, shape} while drawing and until submitted

// The window starts at the fleet's clock and lasts two hours, unless the user chose one.
on('fleet', (fleet) => {
  if ($('weather-from').value || !fleet.clock) return;
  const clock = Date.parse(fleet.clock);
  $('weather-from').value = localInputValue(clock);
  $('weather-to').value = localInputValue(clock + 2 * 3600000);
});

on('map', () => {
  clearDrawing();
  $('reroutes').replaceChildren();
  loadReports();
});

async function loadReports() {
  const mapId = state.mapId;
  const reports = await api.get(`/api/v1/maps/${mapId}/weather`).catch((error) => {
    showError(error);
    return null;
  });
  if (!reports || mapId !== state.mapId) return;
  areaLayer().clearLayers();
  L.geoJSON(reports, {
    interactive: true,
    style: (f) => ({
      color: KIND_COLOURS[f.properties.kind] || '#333', weight: 2, fillOpacity: 0.15,
      className: `weather-area weather-${f.properties.kind}`,
    }),
    onEachFeature: (f, layer) => layer.bindTooltip(reportText(f)),
  }).addTo(areaLayer());
  $('weather-reports').replaceChildren(...reports.features.map((f) =>
    el('li', { dataset: { report: String(f.id) } }, reportText(f))));
}

// "report 2 (W1): rain 20 Mar 08:15 – 16:00, re-planned missions 2" (the feature's id is the
// server's; the property id is the reporter's, W1, W2, ... by position in its request).
function reportText(f) {
  const p = f.properties;
  const factor = p.kind === 'cloud' ? ` (charging × ${p.factor})` : '';
  const changed = p.changed?.length ? `re-planned mission${p.changed.length === 1 ? '' : 's'} ${p.changed.join(', ')}` : 'changed no mission';
  return `report ${f.id} (${p.id}): ${p.kind}${factor} ${dateTime(p.from)} – ${dateTime(p.to)}, ${changed}`;
}

$('weather-draw').addEventListener('click', () => {
  clearDrawing();
  drawing = { points: [], shape: L.polygon([], { color: '#0277bd', weight: 2, dashArray: '4 4', className: 'weather-drawing' }).addTo(areaLayer()) };
  layers.map().on('click', addCorner);
  layers.setPicking(false);
  $('weather-finish').disabled = false;
  showInfo('Click the corners of the area on the map, then press Finish.');
});
$('weather-finish').addEventListener('click', finishDrawing);
$('weather-clear').addEventListener('click', clearDrawing);

function addCorner(event) {
  drawing.points.push(event.latlng);
  drawing.shape.setLatLngs(drawing.points);
}

// The map's clicks pick places again.
function stopClicks() {
  layers.map().off('click', addCorner);
  layers.setPicking(true);
  $('weather-finish').disabled = true;
}

function finishDrawing() {
  stopClicks();
  if (drawing && drawing.points.length < 3) showInfo('An area needs at least three corners: press Draw and try again.');
}

function clearDrawing() {
  stopClicks();
  if (drawing) areaLayer().removeLayer(drawing.shape);
  drawing = null;
}

// The report as the API reads it: a Feature with the window in the map's local time.
function report() {
  const ring = drawing.points.map((p) => [p.lng, p.lat]);
  ring.push(ring[0]);
  const properties = { kind: $('weather-kind').value, from: `${$('weather-from').value}:00`.slice(0, 19), to: `${$('weather-to').value}:00`.slice(0, 19) };
  if (properties.kind === 'cloud') properties.factor = Number($('weather-factor').value);
  if ($('weather-ref').value) properties.id = $('weather-ref').value;
  return { type: 'Feature', properties, geometry: { type: 'Polygon', coordinates: [ring] } };
}

$('weather-form').addEventListener('submit', async (event) => {
  event.preventDefault();
  if (!drawing || drawing.points.length < 3) {
    showInfo('Draw the area first: press Draw and click at least three corners on the map.');
    return;
  }
  if (!$('weather-from').value || !$('weather-to').value) {
    showInfo('Give the window of the weather: from and to.');
    return;
  }
  stopClicks();
  await withBusy('Re-planning around the weather', [$('weather-submit')], async () => {
    const { body } = await api.post(`/api/v1/maps/${state.mapId}/weather`, report());
    showReroutes(body.changed);
    clearDrawing();
    $('weather-ref').value = '';
    await Promise.all([loadReports(), loadFleet()]);
  });
});

// Every mission the report changed, with its last event: rerouted (and why), delayed, undeliverable.
function showReroutes(changed) {
  $('reroutes').replaceChildren(...(changed.length ? changed.map((m) => {
    const e = m.last_event || {};
    const outcome = m.status === 'planned' ? `delivers ${dateTime(m.delivery)}, back ${dateTime(m.return)}` : `undeliverable${m.reason ? `: ${m.reason}` : ''}`;
    return el('li', { dataset: { mission: String(m.id), kind: e.kind, reason: e.reason } },
      el('strong', { text: m.ref }), ` (${m.uav || 'no UAV'}): ${e.kind}${e.reason ? ` for ${e.reason}` : ''}`,
      e.detail ? ` (${e.detail})` : '', `; ${outcome}`);
  }) : [el('li', { text: 'No mission crosses the area in that window: nothing was re-planned.' })]));
}
