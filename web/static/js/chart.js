// The battery chart of a route, as SVG drawn here (no charting library: one line, one step line
// and shaded spans do not need one). Over the route's time: the battery level (left axis, %),
// the charging rate (right axis, % per hour), flying spans and ground spans shaded.
//
// What the API gives, and so what is drawn: the battery at every landing and take-off
// (energy_in, energy_out) and each stop's minutes of charging and of waiting, not their order.
// A stop is drawn charging first (the line rising from the level at arrival to the level at
// departure), then waiting (flat, shaded grey: a night, or a closed hour). The rate is each
// stop's mean (energy gained / charge minutes): exact under static charging, an average under
// the time-dependent sun.
import { clock, day } from './format.js';

const SVG = 'http://www.w3.org/2000/svg';
const W = 640;
const H = 230;
const PAD = { left: 44, right: 48, top: 12, bottom: 34 };
export const COLOURS = {
  flying: '#bbdefb',
  charging: '#fff59d',
  waiting: '#e0e0e0',
  battery: '#1b5e20',
  rate: '#e65100',
};

function svg(tag, attributes = {}, text = undefined) {
  const node = document.createElementNS(SVG, tag);
  for (const [key, value] of Object.entries(attributes)) node.setAttribute(key, value);
  if (text !== undefined) node.textContent = text;
  return node;
}

// The route as spans and points in time (ms since 1970).
export function timeline(route) {
  const legs = [];
  const stops = [];
  for (const feature of route.features) {
    const p = feature.properties;
    if (p.kind === 'leg') {
      legs.push({ from: Date.parse(p.start_time), to: Date.parse(p.end_time), seq: p.seq,
        name: p.name, energy: p.energy });
    } else if (p.kind === 'stop') {
      stops.push({ from: Date.parse(p.arrival), to: Date.parse(p.departure), seq: p.seq,
        place: p.place_id, role: p.role, charge: p.charge_min, wait: p.wait_min,
        energyIn: p.energy_in, energyOut: p.energy_out });
    }
  }
  legs.sort((a, b) => a.from - b.from);
  stops.sort((a, b) => a.seq - b.seq);
  const battery = [];
  const ground = []; // {from, to, kind: 'charging' | 'waiting'}
  for (const stop of stops) {
    const charged = stop.from + (stop.charge || 0) * 60000;
    battery.push([stop.from, stop.energyIn]);
    if (stop.charge > 0) ground.push({ from: stop.from, to: Math.min(charged, stop.to), kind: 'charging' });
    if (stop.to > charged) {
      battery.push([charged, stop.energyOut]);
      ground.push({ from: charged, to: stop.to, kind: 'waiting' });
    }
    battery.push([stop.to, stop.energyOut]);
  }
  battery.sort((a, b) => a[0] - b[0]);
  const rates = stops.filter((s) => s.charge > 0).map((s) => ({
    from: s.from, to: s.from + s.charge * 60000,
    perHour: ((s.energyOut - s.energyIn) / s.charge) * 60 * 100,
  }));
  const start = Math.min(...stops.map((s) => s.from), ...legs.map((l) => l.from));
  const end = Math.max(...stops.map((s) => s.to), ...legs.map((l) => l.to));
  return { legs, stops, ground, battery, rates, start, end };
}

// Tick spacing for a span: a round step giving about six ticks.
function tickStep(spanMs) {
  const minutes = [15, 30, 60, 120, 180, 360, 720, 1440, 2880];
  const target = spanMs / 6 / 60000;
  return (minutes.find((m) => m >= target) || 2880) * 60000;
}

export function drawChart(container, legendBox, route, zoneOffsetMs) {
  const t = timeline(route);
  container.replaceChildren();
  legendBox.replaceChildren();
  if (!(t.end > t.start)) return t;
  const span = t.end - t.start;
  const x = (ms) => PAD.left + ((ms - t.start) / span) * (W - PAD.left - PAD.right);
  const yBattery = (f) => H - PAD.bottom - f * (H - PAD.top - PAD.bottom);
  const maxRate = Math.max(10, ...t.rates.map((r) => r.perHour)) * 1.1;
  const yRate = (r) => H - PAD.bottom - (r / maxRate) * (H - PAD.top - PAD.bottom);

  const root = svg('svg', { viewBox: `0 0 ${W} ${H}`, class: 'chart-svg', 'aria-hidden': 'true' });
  const spans = svg('g', { class: 'spans' });
  for (const leg of t.legs) {
    spans.append(svg('rect', { x: x(leg.from), y: PAD.top, width: Math.max(1, x(leg.to) - x(leg.from)),
      height: H - PAD.top - PAD.bottom, fill: COLOURS.flying, class: 'span-flying' }));
  }
  for (const span of t.ground) {
    if (!(span.to > span.from)) continue;
    spans.append(svg('rect', { x: x(span.from), y: PAD.top, width: Math.max(1, x(span.to) - x(span.from)),
      height: H - PAD.top - PAD.bottom, fill: COLOURS[span.kind], class: `span-${span.kind}` }));
  }
  root.append(spans);

  // Axes: battery 0..100 % on the left, rate on the right, time below in the map's zone.
  const axes = svg('g', { class: 'axes', 'font-size': 10, fill: '#333' });
  for (const f of [0, 0.25, 0.5, 0.75, 1]) {
    axes.append(svg('line', { x1: PAD.left, x2: W - PAD.right, y1: yBattery(f), y2: yBattery(f),
      stroke: '#ccc', 'stroke-width': 0.5 }));
    axes.append(svg('text', { x: PAD.left - 4, y: yBattery(f) + 3, 'text-anchor': 'end' }, `${f * 100}%`));
    axes.append(svg('text', { x: W - PAD.right + 4, y: yBattery(f) + 3, fill: COLOURS.rate },
      (f * maxRate).toFixed(0)));
  }
  axes.append(svg('text', { x: W - 4, y: PAD.top + 2, 'text-anchor': 'end', fill: COLOURS.rate }, '%/h'));
  const step = tickStep(span);
  // Ticks on round local times: offset by the zone so that 00:00 local is a multiple of a day.
  const first = Math.ceil((t.start + zoneOffsetMs) / step) * step - zoneOffsetMs;
  for (let ms = first; ms <= t.end; ms += step) {
    axes.append(svg('line', { x1: x(ms), x2: x(ms), y1: H - PAD.bottom, y2: H - PAD.bottom + 4, stroke: '#333' }));
    const local = new Date(ms + zoneOffsetMs);
    const midnight = local.getUTCHours() === 0 && local.getUTCMinutes() === 0;
    axes.append(svg('text', { x: x(ms), y: H - PAD.bottom + 15, 'text-anchor': 'middle' },
      midnight || step >= 86400000 ? day(ms) : clock(ms)));
  }
  axes.append(svg('line', { x1: PAD.left, x2: W - PAD.right, y1: H - PAD.bottom, y2: H - PAD.bottom, stroke: '#333' }));
  root.append(axes);

  // The charging rate as steps, one per stop that charges.
  const rate = svg('g', { class: 'rate' });
  for (const r of t.rates) {
    rate.append(svg('line', { x1: x(r.from), x2: x(r.to), y1: yRate(r.perHour), y2: yRate(r.perHour),
      stroke: COLOURS.rate, 'stroke-width': 2, 'stroke-dasharray': '4 2' }));
  }
  root.append(rate);

  const points = t.battery.map(([ms, f]) => `${x(ms).toFixed(1)},${yBattery(f).toFixed(1)}`).join(' ');
  root.append(svg('polyline', { points, fill: 'none', stroke: COLOURS.battery, 'stroke-width': 2,
    class: 'battery-line' }));
  container.append(root);

  const items = [
    ['battery level (%)', COLOURS.battery, 'line'],
    ['charging rate (%/h, mean per stop)', COLOURS.rate, 'dash'],
    ['flying', COLOURS.flying, 'box'],
    ['charging', COLOURS.charging, 'box'],
    ['waiting (drawn after the charging)', COLOURS.waiting, 'box'],
  ];
  for (const [label, colour, shape] of items) {
    const key = document.createElement('span');
    key.className = `key ${shape}`;
    key.style.setProperty('--key', colour);
    legendBox.append(key, document.createTextNode(label), ' ');
  }
  const lowest = Math.min(...t.battery.map(([, f]) => f));
  container.setAttribute('aria-label',
    `Battery level over the route: ${t.legs.length} flights and ${t.rates.length} charging stops; ` +
    `lowest level ${(lowest * 100).toFixed(0)} %. The schedule table below has every number.`);
  return t;
}
