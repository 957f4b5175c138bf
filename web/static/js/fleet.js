// The Fleet view: the map's fleet and simulated days, one module per part:
//   fleet-missions.js      add a mission to the Plan tab's destination; every mission's state
//   fleet-time.js          the time slider: where each UAV is then (GET .../uavs?at=)
//   fleet-reservations.js  the slots UAVs hold, per place
//   fleet-weather.js       a weather area drawn and reported; the missions it re-planned
//   fleet-simulation.js    a simulated day with its progress, totals and rows
// They share the fleet's missions (fleet-data.js: loaded for each map and after every change,
// announced as the 'fleet' event) and the slider's time (the 'fleet-time' event).
import { loadFleet } from './fleet-data.js';
import './fleet-missions.js';
import './fleet-time.js';
import './fleet-reservations.js';
import './fleet-weather.js';
import './fleet-simulation.js';
import { on, state } from './state.js';
import { showError } from './ui.js';

on('map', () => {
  state.fleet = null;
  loadFleet().catch(showError);
});
