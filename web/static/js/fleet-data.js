// What the Fleet view's parts share: the map's fleet as the server has it (GET
// /api/v1/maps/{map}/missions, in state.fleet), loaded again after every change and announced
// as the 'fleet' event; the span of time its missions cover (the slider's range); where a place
// of a mission or reservation is; and map overlays made once the map exists.
import * as L from '/web/vendor/leaflet/leaflet.esm.min.js';
import * as api from './api.js';
import * as layers from './layers.js';
import { emit, state } from './state.js';

// Loads the fleet's missions (the first 1,000, in the order they came) and tells the views.
export async function loadFleet() {
  const mapId = state.mapId;
  const fleet = await api.get(`/api/v1/maps/${mapId}/missions`);
  if (mapId !== state.mapId) return; // another map was chosen meanwhile
  state.fleet = fleet;
  emit('fleet', fleet);
}

// [start, end] in ms of the fleet's missions: the first release (or the clock) to the last
// return (or delivery); null without missions.
export function fleetSpan(fleet = state.fleet) {
  const times = (key) => (fleet?.missions || []).map((m) => Date.parse(m[key])).filter(Number.isFinite);
  const starts = [...times('release'), ...times('departure')];
  const ends = [...times('return'), ...times('delivery'), ...starts];
  if (!starts.length) return null;
  return { start: Math.min(...starts), end: Math.max(...ends) };
}

// A place id as a position: a landing place or store of the map, or a point "@lon,lat" (a
// mission to [lon, lat] becomes such a place).
export function placeLatLng(id) {
  const point = /^@(-?[\d.]+),(-?[\d.]+)$/.exec(id || '');
  if (point) return L.latLng(Number(point[2]), Number(point[1]));
  return layers.latLngOfId(id);
}

// A mission's destination as text: a place id, or "lon, lat" for a point.
export function destination(to) {
  return Array.isArray(to) ? `${to[0]}, ${to[1]}` : String(to ?? '');
}

// An overlay of the Leaflet map, made when first used (the map exists only after start-up).
export function lazyOverlay(name) {
  let group = null;
  return () => {
    if (!group) group = layers.overlay(name, L.layerGroup());
    return group;
  };
}
