// What the views share: the server's info, the map shown, and the route planned last. Views
// listen for changes instead of calling each other, so each stays a small module.

export const state = {
  info: null, // GET /api/v1/info
  mapId: null,
  mapInfo: null, // GET /api/v1/maps/{id}
  stores: [], // properties of the map's stores
  places: [], // properties of its landing places
  route: null, // {id, geojson} of the last planned route
  fleet: null, // GET /api/v1/maps/{id}/missions: the map's fleet ({clock, total, missions})
  profiles: [], // GET /api/v1/uav-profiles: the drone profiles, paper-2022 first
};

const listeners = new Map();

export function on(event, listener) {
  if (!listeners.has(event)) listeners.set(event, []);
  listeners.get(event).push(listener);
}

export function emit(event, detail) {
  for (const listener of listeners.get(event) || []) listener(detail);
}

// The algorithms that work with a charging mode ("static" or "dynamic").
export function algorithmsFor(charging) {
  return (state.info?.algorithms || []).filter((a) => (charging === 'dynamic' ? a.dynamic : a.static));
}

// The charging models of a mode: "static" for static charging, the sun models otherwise.
export function modelsFor(charging) {
  const models = state.info?.charging_models || [];
  return charging === 'dynamic' ? models.filter((m) => m !== 'static') : models.filter((m) => m === 'static');
}
