// The page's start: the map, the server's info, the list of maps, then the first map (or the one
// the address names: #map=2). Each view is its own module and listens to the shared state.
import * as api from './api.js';
import { el, setTimeZone } from './format.js';
import * as layers from './layers.js';
import { emit, on, state } from './state.js';
import { showError, withBusy } from './ui.js';
import './plan.js';
import './compare.js';
import './files.js';
import { applySavedTiles } from './settings.js';
import './fleet.js';

const mapSelect = document.getElementById('map-select');
const mapNote = document.getElementById('map-note');

async function listMaps(selected) {
  const { maps } = await api.get('/api/v1/maps');
  mapSelect.replaceChildren(...maps.map((m) =>
    el('option', { value: String(m.id), selected: m.id === selected }, `${m.id}: ${m.name}`)));
  return maps;
}

async function showMap(id) {
  await withBusy('Loading the map', [mapSelect], async () => {
    state.mapId = id;
    state.mapInfo = await api.get(`/api/v1/maps/${id}`);
    setTimeZone(state.mapInfo.time_zone);
    const { stores, places } = await layers.loadMapLayers(id);
    state.stores = stores;
    state.places = places;
    mapSelect.value = String(id);
    mapNote.textContent = `${places.length} landing places, ${stores.length} stores; times in ${state.mapInfo.time_zone}`;
    history.replaceState(null, '', `#map=${id}`);
    emit('map', state.mapInfo);
  });
  document.body.dataset.ready = 'true'; // the browser tests wait for this
}

mapSelect.addEventListener('change', () => showMap(Number(mapSelect.value)));
on('select-map', (id) => showMap(id));
on('maps-changed', (id) => listMaps(state.mapId ?? id));

async function start() {
  layers.createMap(document.getElementById('map'));
  applySavedTiles();
  try {
    state.info = await api.get('/api/v1/info');
    emit('info', state.info);
    state.profiles = (await api.get('/api/v1/uav-profiles')).profiles;
    emit('profiles', state.profiles);
    const maps = await listMaps();
    if (maps.length === 0) {
      mapNote.textContent = 'No maps yet: upload one in the Files tab.';
      document.body.dataset.ready = 'true';
      return;
    }
    const wanted = Number(new URLSearchParams(location.hash.slice(1)).get('map'));
    const id = maps.some((m) => m.id === wanted) ? wanted : maps[0].id;
    await showMap(id);
  } catch (error) {
    showError(error);
    document.body.dataset.ready = 'true';
  }
}

start();
