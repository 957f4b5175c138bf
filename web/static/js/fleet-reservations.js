// Reservations: the slots UAVs hold at places (GET /api/v1/maps/{map}/reservations, all of the
// fleet's), listed per place and drawn as rings on the map; a ring is bold, and its rows marked,
// while a slot is held at the slider's time.
import * as L from '/web/vendor/leaflet/leaflet.esm.min.js';
import * as api from './api.js';
import { dateTime, el } from './format.js';
import { lazyOverlay, placeLatLng } from './fleet-data.js';
import { on, state } from './state.js';
import { showError } from './ui.js';

const rows = document.getElementById('fleet-reservations').tBodies[0];
const note = document.getElementById('reservation-note');
const ringLayer = lazyOverlay('Fleet: reservations');
let reservations = [];
const rings = new Map(); // place -> circle marker
let sliderMs = null;

on('map', () => {
  reservations = [];
  sliderMs = null;
  rings.clear();
  ringLayer().clearLayers();
  rows.replaceChildren();
});

on('fleet', async () => {
  const mapId = state.mapId;
  let body;
  try {
    body = await api.get(`/api/v1/maps/${mapId}/reservations`);
  } catch (error) {
    showError(error);
    return;
  }
  if (mapId !== state.mapId) return;
  reservations = body.reservations; // by place, then time
  show();
});

function capacityOf(place) {
  if (place.startsWith('@')) return 1; // a point destination holds one UAV
  return state.places.find((p) => p.id === place)?.capacity
    ?? (state.stores.some((s) => s.id === place) ? 'the store\'s fleet' : '?');
}

function show() {
  const perPlace = new Map();
  for (const r of reservations) {
    if (!perPlace.has(r.place)) perPlace.set(r.place, []);
    perPlace.get(r.place).push(r);
  }
  rows.replaceChildren(...[...perPlace].flatMap(([place, slots]) => slots.map((r, i) =>
    el('tr', { dataset: { place: r.place, uav: r.uav, mission: String(r.mission), from: r.from, to: r.to } },
      i === 0 ? el('th', { scope: 'rowgroup', rowspan: slots.length, title: `capacity ${capacityOf(place)}` }, place) : null,
      el('td', { text: dateTime(r.from) }),
      el('td', { text: dateTime(r.to) }),
      el('td', { text: r.uav }),
      el('td', { text: r.mission_ref, title: `mission ${r.mission}` })))));
  ringLayer().clearLayers();
  rings.clear();
  for (const [place, slots] of perPlace) {
    const at = placeLatLng(place);
    if (!at) continue;
    const ring = L.circleMarker(at, { radius: 11, color: '#6a1b9a', weight: 1.5, fill: false, className: 'reservation' })
      .bindTooltip(() => `${place} (capacity ${capacityOf(place)}): ${slots.length} slot${slots.length === 1 ? '' : 's'}` +
        `${ring.held ? `, ${ring.held} held at the slider's time` : ''}`);
    ring.addTo(ringLayer());
    rings.set(place, ring);
  }
  note.textContent = `${reservations.length} reservations at ${perPlace.size} places (rings on the map; bold while held at the slider's time).`;
  note.dataset.count = String(reservations.length);
  markHeld();
}

// Held at the slider's time: from <= t <= to (a span is closed; an arrival is an instant).
on('fleet-time', ({ ms }) => {
  sliderMs = ms;
  markHeld();
});

function markHeld() {
  if (sliderMs === null) return;
  const heldAt = (r) => Date.parse(r.from) <= sliderMs && sliderMs <= Date.parse(r.to);
  for (const row of rows.rows) row.classList.toggle('held', heldAt(row.dataset));
  const held = new Map();
  for (const r of reservations) if (heldAt(r)) held.set(r.place, (held.get(r.place) || 0) + 1);
  for (const [place, ring] of rings) {
    ring.held = held.get(place) || 0;
    ring.setStyle({ weight: ring.held ? 4 : 1.5 });
    ring.getElement()?.classList.toggle('reservation-held', ring.held > 0);
  }
}
