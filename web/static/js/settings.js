// The Settings view: an optional tile background, kept in this browser (localStorage). Without
// one the map is vector layers on a plain background, which needs no internet.
import * as layers from './layers.js';
import { showInfo } from './ui.js';

const KEY = 'sunroute.tiles';
const form = document.getElementById('settings-form');
const url = document.getElementById('settings-tiles');
const attribution = document.getElementById('settings-attribution');

function load() {
  try {
    return JSON.parse(localStorage.getItem(KEY) || '{}');
  } catch {
    return {}; // a value another version wrote: start plain
  }
}

export function applySavedTiles() {
  const saved = load();
  url.value = saved.url || '';
  attribution.value = saved.attribution || '';
  layers.setTiles(saved.url || '', saved.attribution || '');
}

form.addEventListener('submit', (event) => {
  event.preventDefault();
  const value = url.value.trim();
  if (value && !/^https?:\/\/.*\{z\}.*\{x\}.*\{y\}/.test(value)) {
    showInfo('A tile URL looks like https://host/{z}/{x}/{y}.png: it needs {z}, {x} and {y}.');
    return;
  }
  localStorage.setItem(KEY, JSON.stringify({ url: value, attribution: attribution.value.trim() }));
  layers.setTiles(value, attribution.value.trim());
  showInfo(value ? 'Tiles on: the map loads them from that address.' : 'Plain background.');
});

document.getElementById('settings-clear').addEventListener('click', () => {
  localStorage.removeItem(KEY);
  url.value = '';
  attribution.value = '';
  layers.setTiles('', '');
});
