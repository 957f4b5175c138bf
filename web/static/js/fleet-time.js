// The fleet over time: a slider across the span of its missions (first release to last return)
// and, at its time, where every UAV is (GET /api/v1/maps/{map}/uavs?at=): the UAVs out drawn on
// the map coloured by state and listed, the idle ones counted. Play moves the slider on.
import * as L from '/web/vendor/leaflet/leaflet.esm.min.js';
import * as api from './api.js';
import { dateTime, el, percent, utc } from './format.js';
import { fleetSpan, lazyOverlay } from './fleet-data.js';
import { emit, on, state } from './state.js';
import { showError } from './ui.js';

const $ = (id) => document.getElementById(id);
const slider = $('fleet-time');
const label = $('fleet-time-label');
const now = $('fleet-now');
const play = $('fleet-play');
const uavLayer = lazyOverlay('Fleet: UAVs');
export const STATE_COLOURS = { flying: '#1565c0', charging: '#fbc02d', waiting: '#9e9e9e' };
const PLAY_STEP_MIN = 5;
let span = null; // {start, end} in ms: the slider's 0 and its max (in minutes)
let playing = false;

function sliderMs() {
  return span ? span.start + Number(slider.value) * 60000 : null;
}

on('map', () => {
  stop();
  span = null;
  uavLayer().clearLayers();
  $('fleet-uavs').tBodies[0].replaceChildren();
  now.textContent = '';
});

// The fleet changed: the slider covers its missions, and keeps its time if it can (else the clock).
on('fleet', (fleet) => {
  const previous = sliderMs();
  span = fleetSpan(fleet);
  const disabled = !span;
  slider.disabled = disabled;
  play.disabled = disabled;
  if (!span) {
    now.textContent = 'The slider covers the fleet\'s missions once it has some.';
    return;
  }
  slider.max = String(Math.ceil((span.end - span.start) / 60000));
  const clock = fleet.clock ? Date.parse(fleet.clock) : span.start;
  const at = Math.min(Math.max(previous ?? clock, span.start), span.end);
  slider.value = String(Math.round((at - span.start) / 60000));
  showAt(sliderMs());
});

slider.addEventListener('input', () => showAt(sliderMs()));
play.addEventListener('click', () => (playing ? stop() : start()));

// One request at a time: while one is out, only the latest time asked for is fetched next.
let wanted = null;
let pumping = null;
export function showAt(ms) {
  wanted = ms;
  label.textContent = dateTime(ms);
  if (!pumping) pumping = pump().finally(() => { pumping = null; });
  return pumping;
}

async function pump() {
  now.dataset.state = 'loading';
  try {
    while (wanted !== null) {
      const ms = wanted;
      wanted = null;
      const mapId = state.mapId;
      const body = await api.get(`/api/v1/maps/${mapId}/uavs?at=${encodeURIComponent(utc(ms))}`);
      if (wanted === null && mapId === state.mapId) draw(ms, body);
    }
  } catch (error) {
    stop();
    showError(error);
  } finally {
    now.dataset.state = 'ready';
  }
}

function draw(ms, body) {
  const out = body.uavs.filter((u) => u.state !== 'idle');
  const layer = uavLayer();
  layer.clearLayers();
  for (const u of out) {
    const [lon, lat] = u.position;
    L.circleMarker([lat, lon], {
      radius: 6, color: '#000', weight: 1, fillOpacity: 1,
      fillColor: STATE_COLOURS[u.state] || '#43a047', className: `uav uav-${u.state}`,
    }).bindTooltip(`${u.id}: ${u.state}${u.mission_ref ? ` (mission ${u.mission_ref})` : ''}, battery ${percent(u.energy)}`)
      .addTo(layer);
  }
  const counts = {};
  for (const u of body.uavs) counts[u.state] = (counts[u.state] || 0) + 1;
  const order = ['flying', 'charging', 'waiting', 'idle'];
  const words = Object.keys(counts).sort((a, b) => order.indexOf(a) - order.indexOf(b))
    .map((s) => `${counts[s]} ${s}${s === 'idle' ? ' at their stores' : ''}`);
  now.textContent = `${dateTime(ms)}: ${words.join(', ') || 'no UAVs'}`;
  now.dataset.at = body.at;
  now.dataset.out = String(out.length);
  $('fleet-uavs').tBodies[0].replaceChildren(...out.map((u) => el('tr', { dataset: { uav: u.id, state: u.state } },
    el('th', { scope: 'row', text: u.id }),
    el('td', { text: u.state }),
    el('td', { text: u.mission_ref ?? '' }),
    el('td', { text: u.state === 'flying' ? `${u.from} → ${u.to}` : u.place ?? '' }),
    el('td', { class: 'num', text: percent(u.energy), dataset: { value: String(u.energy) } }))));
  emit('fleet-time', { ms, uavs: body.uavs });
}

// Play: the slider moves on by a few minutes once the last positions are drawn.
function start() {
  if (!span) return;
  if (Number(slider.value) >= Number(slider.max)) slider.value = '0';
  playing = true;
  play.textContent = 'Pause';
  play.setAttribute('aria-pressed', 'true');
  step();
}

async function step() {
  if (!playing) return;
  const next = Math.min(Number(slider.value) + PLAY_STEP_MIN, Number(slider.max));
  slider.value = String(next);
  await showAt(sliderMs());
  if (next >= Number(slider.max)) stop();
  else setTimeout(step, 150);
}

function stop() {
  playing = false;
  play.textContent = 'Play';
  play.setAttribute('aria-pressed', 'false');
}
