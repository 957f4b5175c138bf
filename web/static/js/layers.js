// The map and its vector layers: service regions, landing places (coloured by efficiency rho,
// sized by capacity, grey while closed), stores; a legend and a layer switch. No tiles by
// default: the page works without internet on a plain background, and a tile URL can be set.
import * as L from '/web/vendor/leaflet/leaflet.esm.min.js';
import * as api from './api.js';
import { el, dateTime } from './format.js';

// Efficiency classes of rho (the paper's solar-panel efficiency, 0.2..1), light to dark, as the
// QGIS project of docs/qgis shows them.
export const RHO_CLASSES = [
  { below: 0.36, colour: '#fff3b0', label: 'under 0.36' },
  { below: 0.52, colour: '#fdd262', label: '0.36 – 0.52' },
  { below: 0.68, colour: '#f59e2c', label: '0.52 – 0.68' },
  { below: 0.84, colour: '#d9600f', label: '0.68 – 0.84' },
  { below: Infinity, colour: '#8c2d04', label: '0.84 and more' },
];
const CLOSED = '#9e9e9e';
const STORE_COLOURS = ['#1f77b4', '#2ca02c', '#9467bd', '#17becf', '#e377c2', '#8c564b',
  '#bcbd22', '#7f7f7f', '#393b79', '#637939', '#843c39', '#7b4173', '#3182bd', '#31a354',
  '#756bb1', '#636363'];

export function rhoColour(rho) {
  return RHO_CLASSES.find((c) => rho < c.below).colour;
}

// Radius in pixels for a capacity (how many UAVs land there at once): 1 -> 4 px, 6+ -> 9 px.
export function capacityRadius(capacity) {
  return 3 + Math.min(Math.max(capacity || 1, 1), 6);
}

const state = {
  map: null,
  regions: null,
  places: null,
  stores: null,
  base: { plain: null, tiles: null },
  control: null,
  placeFeatures: new Map(), // id -> {feature, layer}
  storeFeatures: new Map(), // id -> {feature, layer}
  storeColour: new Map(),
  departMs: null,
  pickListeners: [],
  selection: L.layerGroup(),
};

export function map() {
  return state.map;
}

export function createMap(element) {
  // SVG renders markers as DOM paths, which the tests and assistive tools can address.
  state.map = L.map(element, { preferCanvas: false, zoomSnap: 0.5, keyboard: true });
  state.map.attributionControl.setPrefix(false);
  state.base.plain = L.layerGroup(); // a plain background: nothing to load
  state.base.plain.addTo(state.map);
  state.control = L.control.layers({ 'Plain background': state.base.plain }, {}, {
    collapsed: window.matchMedia('(max-width: 700px)').matches,
  }).addTo(state.map);
  state.selection.addTo(state.map);
  state.map.on('click', onMapClick);
  addLegend();
  state.map.setView([33.45, -112.07], 11);
  return state.map;
}

// A tile background from the settings ("" removes it).
export function setTiles(url, attribution) {
  if (state.base.tiles) {
    state.control.removeLayer(state.base.tiles);
    state.map.removeLayer(state.base.tiles);
    state.base.tiles = null;
  }
  if (!url) {
    state.base.plain.addTo(state.map);
    return;
  }
  state.base.tiles = L.tileLayer(url, { attribution: attribution || '', maxZoom: 19 });
  state.control.addBaseLayer(state.base.tiles, 'Tiles');
  state.map.removeLayer(state.base.plain);
  state.base.tiles.addTo(state.map);
}

// An overlay other modules draw into (route, compared routes, fleet), listed in the switch.
export function overlay(name, layer) {
  layer.addTo(state.map);
  state.control.addOverlay(layer, name);
  return layer;
}

export function removeOverlay(layer) {
  state.control.removeLayer(layer);
  state.map.removeLayer(layer);
}

// Clicks on a store pick the start, on a landing place the destination.
export function onPick(listener) {
  state.pickListeners.push(listener);
}

// Off while the map's clicks mean something else (drawing a weather area).
let picking = true;
export function setPicking(enabled) {
  picking = enabled;
}

function pick(kind, id) {
  if (!picking) return;
  for (const listener of state.pickListeners) listener(kind, id);
}

// A click beside the dots picks the nearest one within reach of a finger (24 px).
function onMapClick(event) {
  if (!picking) return;
  const at = state.map.latLngToContainerPoint(event.latlng);
  let best = null;
  for (const [kind, features] of [['store', state.storeFeatures], ['place', state.placeFeatures]]) {
    for (const [id, { latlng }] of features) {
      const d = state.map.latLngToContainerPoint(latlng).distanceTo(at);
      if (d < 24 && (!best || d < best.d)) best = { kind, id, d };
    }
  }
  if (best) pick(best.kind, best.id);
}

function latLngOf(feature) {
  const [lon, lat] = feature.geometry.coordinates;
  return L.latLng(lat, lon);
}

// Whether a place is closed at the departure (by its first closure, the one the layer carries).
function closedAt(properties, ms) {
  if (!properties.closed_from || !properties.closed_to) return false;
  const at = ms ?? Date.now();
  return Date.parse(properties.closed_from) <= at && at < Date.parse(properties.closed_to);
}

function placeStyle(properties) {
  const closed = closedAt(properties, state.departMs);
  return {
    radius: capacityRadius(properties.capacity),
    color: closed ? '#616161' : '#5a3a1a',
    weight: 1,
    dashArray: closed ? '2 2' : null,
    fillColor: closed ? CLOSED : rhoColour(properties.rho),
    fillOpacity: closed ? 0.6 : 0.9,
  };
}

function placeTooltip(properties) {
  const closed = properties.closed_from
    ? `<br>closed ${dateTime(properties.closed_from)} – ${dateTime(properties.closed_to)}` : '';
  return `<strong>${escape(properties.id)}</strong> ${escape(properties.name || '')}<br>` +
    `efficiency ρ ${properties.rho}, capacity ${properties.capacity}, store ${escape(properties.store_id || '–')}${closed}`;
}

// Tooltips are HTML in Leaflet: names from uploaded files are escaped.
function escape(text) {
  return String(text).replace(/[&<>"']/g, (c) => `&#${c.charCodeAt(0)};`);
}

function storeIcon(colour) {
  return L.divIcon({
    className: 'store-icon',
    html: `<span style="background:${colour}"></span>`,
    iconSize: [16, 16],
    iconAnchor: [8, 8],
  });
}

// Fetches the map's three layers and draws them; answers the stores and places (features).
export async function loadMapLayers(mapId) {
  const [regions, places, stores] = await Promise.all([
    api.get(`/api/v1/maps/${mapId}/regions`),
    api.get(`/api/v1/maps/${mapId}/landing-places`),
    api.get(`/api/v1/maps/${mapId}/stores`),
  ]);
  for (const layer of [state.regions, state.places, state.stores]) if (layer) removeOverlay(layer);
  state.placeFeatures.clear();
  state.storeFeatures.clear();
  state.storeColour.clear();
  state.selection.clearLayers();
  stores.features.forEach((f, i) =>
    state.storeColour.set(f.properties.id, STORE_COLOURS[i % STORE_COLOURS.length]));

  state.regions = L.geoJSON(regions, {
    interactive: false, // clicks go through to the places and the map
    style: (f) => ({
      color: state.storeColour.get(f.properties.store_id) || '#555',
      weight: 2,
      opacity: 0.8,
      fillOpacity: 0.06,
      dashArray: f.properties.generated ? '6 4' : null,
    }),
  });
  state.places = L.layerGroup();
  for (const feature of places.features) {
    const p = feature.properties;
    const latlng = latLngOf(feature);
    const layer = L.circleMarker(latlng, { ...placeStyle(p), className: `place place-${p.id}` });
    layer.bindTooltip(() => placeTooltip(p));
    layer.on('click', (event) => {
      if (!picking) return; // the click goes on to the map (a corner of a drawn area)
      L.DomEvent.stopPropagation(event);
      pick('place', p.id);
    });
    layer.addTo(state.places);
    state.placeFeatures.set(p.id, { feature, layer, latlng });
  }
  state.stores = L.layerGroup();
  for (const feature of stores.features) {
    const p = feature.properties;
    const latlng = latLngOf(feature);
    const layer = L.marker(latlng, {
      icon: storeIcon(state.storeColour.get(p.id)),
      title: `Store ${p.id} ${p.name || ''}`,
      alt: `Store ${p.id}`,
      keyboard: true,
      riseOnHover: true,
    });
    layer.bindTooltip(`<strong>${escape(p.id)}</strong> ${escape(p.name || '')}<br>fleet ${p.fleet_size ?? '–'}`);
    layer.on('click', (event) => {
      if (!picking) return;
      L.DomEvent.stopPropagation(event);
      pick('store', p.id);
    });
    layer.on('add', () => layer.getElement()?.classList.add(`store-${p.id}`));
    layer.addTo(state.stores);
    state.storeFeatures.set(p.id, { feature, layer, latlng });
  }
  overlay('Service regions', state.regions);
  overlay('Landing places', state.places);
  overlay('Stores', state.stores);

  const bounds = L.latLngBounds([...state.placeFeatures.values(), ...state.storeFeatures.values()]
    .map((f) => f.latlng));
  if (bounds.isValid()) state.map.fitBounds(bounds, { padding: [20, 20] });
  return {
    stores: stores.features.map((f) => f.properties),
    places: places.features.map((f) => f.properties),
  };
}

// The departure decides which places show as closed.
export function setDeparture(ms) {
  state.departMs = ms;
  for (const { feature, layer } of state.placeFeatures.values())
    layer.setStyle(placeStyle(feature.properties));
}

// Where a place or store id is ([lat, lng]), for drawing compared paths.
export function latLngOfId(id) {
  return (state.placeFeatures.get(id) || state.storeFeatures.get(id))?.latlng;
}

// Rings around the chosen start and destination.
export function showSelection(from, to) {
  state.selection.clearLayers();
  for (const [id, colour] of [[from, '#2e7d32'], [to, '#6a1b9a']]) {
    const at = latLngOfId(id);
    if (at) {
      L.circleMarker(at, {
        radius: 13, color: colour, weight: 3, fill: false, interactive: false,
        className: `selected selected-${id}`,
      }).addTo(state.selection);
    }
  }
}

function addLegend() {
  const legend = L.control({ position: 'bottomleft' });
  legend.onAdd = () => {
    const swatch = (colour, label, shape = 'dot') =>
      el('li', {}, el('span', { class: `swatch ${shape}`, style: `background:${colour}` }), label);
    const box = el('details', { class: 'legend', open: !window.matchMedia('(max-width: 700px)').matches },
      el('summary', { text: 'Legend' }),
      el('h4', { text: 'Landing places: efficiency ρ' }),
      el('ul', {}, RHO_CLASSES.map((c) => swatch(c.colour, c.label))),
      el('ul', {}, swatch(CLOSED, 'closed at the departure')),
      el('p', { class: 'small', text: 'Dot size: capacity (UAVs at once), 1 to 6+' }),
      el('h4', { text: 'Stores and regions' }),
      el('ul', {},
        swatch('#1f77b4', 'store (its region has its colour)', 'square'),
        swatch('transparent', 'dashed outline: generated region', 'outline')),
      el('h4', { text: 'Route' }),
      el('ul', {},
        swatch('#e65100', 'flight leg', 'line'),
        swatch('#2e7d32', 'start (store)'),
        swatch('#fbc02d', 'charging stop'),
        swatch('#6a1b9a', 'destination')));
    L.DomEvent.disableClickPropagation(box);
    L.DomEvent.disableScrollPropagation(box);
    return box;
  };
  legend.addTo(state.map);
}
