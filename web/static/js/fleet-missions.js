// The fleet's missions: one added to the Plan tab's destination (POST
// /api/v1/maps/{map}/missions), and the table of every mission (GET .../missions) with its state
// at the fleet's clock and at the slider's time.
import * as api from './api.js';
import { dateTime, el, localInputValue } from './format.js';
import { destination, loadFleet } from './fleet-data.js';
import { on, state } from './state.js';
import { showInfo, withBusy } from './ui.js';

const $ = (id) => document.getElementById(id);
const form = $('mission-form');
const release = $('mission-release');
const rows = $('fleet-missions').tBodies[0];

on('selection', ({ to }) => {
  $('mission-to').textContent = to || 'not chosen yet';
});

on('fleet', (fleet) => {
  const clock = fleet.clock ? `The fleet's clock: ${dateTime(fleet.clock)}. ` : '';
  const shown = fleet.missions.length < fleet.total ? ` (the first ${fleet.missions.length} shown)` : '';
  $('fleet-clock').textContent = `${clock}${fleet.total} mission${fleet.total === 1 ? '' : 's'}${shown}.`;
  $('fleet-empty').hidden = fleet.total > 0;
  // A new release starts at the clock (or tomorrow at 08:00 before the fleet's first mission).
  if (!release.value) {
    release.value = fleet.clock ? localInputValue(Date.parse(fleet.clock))
      : `${localInputValue(Date.now() + 86400000).slice(0, 10)}T08:00`;
  }
  rows.replaceChildren(...fleet.missions.map((m) => el('tr', { dataset: { mission: String(m.id), ref: m.ref } },
    el('th', { scope: 'row', title: `mission ${m.id}` }, m.ref),
    el('td', { text: destination(m.to) }),
    el('td', { text: m.uav || '' }),
    el('td', { text: dateTime(m.departure), dataset: { value: m.departure } }),
    el('td', { text: dateTime(m.delivery), dataset: { value: m.delivery } }),
    el('td', { text: dateTime(m.return), dataset: { value: m.return } }),
    el('td', { class: 'state', text: m.state, title: m.reason || '' }),
    el('td', { class: 'at-slider' }),
    el('td', { class: 'num', text: String(m.reroutes ?? 0) }))));
});

// Where each mission is at the slider's time: not left yet, its UAV's state, or back home.
on('fleet-time', ({ ms, uavs }) => {
  const byMission = new Map(uavs.filter((u) => u.mission !== undefined).map((u) => [u.mission, u]));
  const missions = new Map((state.fleet?.missions || []).map((m) => [m.id, m]));
  for (const row of rows.rows) {
    const m = missions.get(Number(row.dataset.mission));
    const uav = byMission.get(m?.id);
    let text = '';
    if (uav) text = uav.state;
    else if (m?.status === 'planned' && ms < Date.parse(m.departure)) text = 'not left';
    else if (m?.status === 'planned' && ms >= Date.parse(m.return)) text = 'back';
    row.querySelector('.at-slider').textContent = text;
  }
});

form.addEventListener('submit', async (event) => {
  event.preventDefault();
  const to = $('plan-to').value;
  if (!to) {
    showInfo('Choose the destination first: click a landing place on the map (or pick it in the Plan tab).');
    return;
  }
  if (!release.value) {
    showInfo('Give the release time: when the parcel is ready.');
    return;
  }
  const mission = { to, release: `${release.value}:00`.slice(0, 19), weight: Number($('mission-weight').value) };
  if ($('mission-ref').value) mission.id = $('mission-ref').value;
  await withBusy('Planning the mission', [$('mission-submit')], async () => {
    const { body } = await api.post(`/api/v1/maps/${state.mapId}/missions`, { missions: [mission] });
    const [added] = body.missions;
    const others = body.changed.length ? ` ${body.changed.length} other missions changed.` : '';
    showInfo(added.status === 'planned'
      ? `Mission ${added.ref} planned: ${added.uav} from ${added.store}, departs ${dateTime(added.departure)}, delivers ${dateTime(added.delivery)}.${others}`
      : `Mission ${added.ref} is undeliverable: ${added.reason || 'no plan fits'}.${others}`);
    $('mission-ref').value = '';
    await loadFleet();
  });
});
