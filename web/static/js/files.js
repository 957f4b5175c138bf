// The Files view: the planned route in every export format the server offers, and the upload of
// a GIS file as a new map, with the importer's error (its detail and where: file, layer,
// feature, field) shown when the file is refused.
import * as api from './api.js';
import { el } from './format.js';
import { emit, on, state } from './state.js';
import { showInfo, withBusy } from './ui.js';

const NAMES = {
  geojson: ['GeoJSON', '.geojson'],
  gpkg: ['GeoPackage', '.gpkg'],
  kml: ['KML (Google Earth)', '.kml'],
  gpx: ['GPX', '.gpx'],
  shp: ['Shapefile (zipped)', '.shp.zip'],
  plan: ['QGroundControl mission', '.plan'],
};

function downloadLinks(route) {
  return (state.info?.route_formats || Object.keys(NAMES)).map((format) => {
    const [name, extension] = NAMES[format] || [format, `.${format}`];
    return el('li', {}, el('a', {
      href: `/api/v1/routes/${route.id}?f=${format}`,
      download: `route-${route.id}${extension}`,
      class: `download download-${format}`,
    }, `${name} (${extension})`));
  });
}

on('route', (route) => {
  const lists = [document.getElementById('downloads'), document.getElementById('files-downloads')];
  for (const list of lists) list.replaceChildren(...(route ? downloadLinks(route) : []));
  document.getElementById('files-none').hidden = Boolean(route);
});

const form = document.getElementById('upload-form');
const file = document.getElementById('upload-file');
const format = document.getElementById('upload-format');
const name = document.getElementById('upload-name');
const submit = document.getElementById('upload-submit');
const result = document.getElementById('upload-result');

// The format from the file name when the user leaves it to us.
function formatOf(fileName) {
  const lower = fileName.toLowerCase();
  if (lower.endsWith('.geojson') || lower.endsWith('.json')) return 'geojson';
  if (lower.endsWith('.zip')) return 'shp';
  if (lower.endsWith('.gpkg')) return 'gpkg';
  if (lower.endsWith('.csv')) return 'csv';
  if (lower.endsWith('.kml')) return 'kml';
  return '';
}

form.addEventListener('submit', async (event) => {
  event.preventDefault();
  const chosen = file.files[0];
  if (!chosen) {
    showInfo('Choose a file to upload first.');
    return;
  }
  const kind = format.value || formatOf(chosen.name);
  if (!kind) {
    showInfo(`Say the format of "${chosen.name}": its name does not tell (GeoJSON, zipped Shapefile, GeoPackage, CSV or KML).`);
    return;
  }
  const mapName = name.value || chosen.name.replace(/\.[^.]*$/, '').replace(/[^A-Za-z0-9_-]/g, '_');
  result.hidden = true;
  result.replaceChildren();
  await withBusy('Uploading and importing', [submit], async () => {
    try {
      const { body } = await api.upload('/api/v1/maps', chosen, { format: kind, name: mapName });
      result.dataset.outcome = 'ok';
      result.replaceChildren(
        el('p', { class: 'ok', text: `Imported map ${body.id} "${body.map}": ${body.places} landing places, ${body.stores} stores, ${body.regions} service regions.` }),
        body.warnings?.length ? el('ul', {}, body.warnings.map((w) => el('li', { text: w }))) : '',
        el('button', { type: 'button', class: 'primary', onclick: () => emit('select-map', body.id) },
          'Show it'));
      result.hidden = false;
      emit('maps-changed', body.id);
    } catch (error) {
      // Shown here beside the form as well as in the message bar: an import error names the
      // feature and field to fix, which the user wants in front of them while fixing the file.
      result.dataset.outcome = 'error';
      const where = error.pointer ? el('p', {}, 'Where: ', el('code', { class: 'pointer', text: error.pointer })) : '';
      result.replaceChildren(
        el('p', { class: 'error-title', text: `"${chosen.name}" was not imported.` }),
        el('p', { class: 'detail', text: error.detail || error.message }),
        where);
      result.hidden = false;
      throw error;
    }
  });
});
