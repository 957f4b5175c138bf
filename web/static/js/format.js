// Numbers and times as the page shows them. The server answers every time in UTC; a dispatcher
// thinks in the map's local time (its IANA zone), so times are shown there, with the day when a
// route runs over several.

let zone = 'UTC';

export function setTimeZone(name) {
  zone = name || 'UTC';
}

export function timeZone() {
  return zone;
}

function formatter(options) {
  return new Intl.DateTimeFormat('en-GB', { timeZone: zone, hourCycle: 'h23', ...options });
}

// "21 Jun 08:00"
export function dateTime(iso) {
  if (!iso) return '';
  const parts = Object.fromEntries(
    formatter({ day: 'numeric', month: 'short', hour: '2-digit', minute: '2-digit' })
      .formatToParts(new Date(iso))
      .map((p) => [p.type, p.value]),
  );
  return `${parts.day} ${parts.month} ${parts.hour}:${parts.minute}`;
}

// An instant as the API writes it, UTC to the second: "2025-03-20T15:20:00Z".
export function utc(ms) {
  return new Date(ms).toISOString().replace(/\.\d{3}Z$/, 'Z');
}

// "08:00"
export function clock(ms) {
  return formatter({ hour: '2-digit', minute: '2-digit' }).format(new Date(ms));
}

// "21 Jun"
export function day(ms) {
  return formatter({ day: 'numeric', month: 'short' }).format(new Date(ms));
}

// The wall-clock value for an <input type="datetime-local"> of an instant, in the map's zone.
export function localInputValue(ms) {
  const parts = Object.fromEntries(
    formatter({
      year: 'numeric', month: '2-digit', day: '2-digit', hour: '2-digit', minute: '2-digit',
    })
      .formatToParts(new Date(ms))
      .map((p) => [p.type, p.value]),
  );
  return `${parts.year}-${parts.month}-${parts.day}T${parts.hour}:${parts.minute}`;
}

// Minutes as "2 d 3 h 05 min", "3 h 05 min" or "12.4 min".
export function duration(minutes) {
  if (!Number.isFinite(minutes)) return '';
  if (minutes < 60) return `${minutes.toFixed(1)} min`;
  const total = Math.round(minutes);
  const d = Math.floor(total / 1440);
  const h = Math.floor((total % 1440) / 60);
  const m = String(total % 60).padStart(2, '0');
  return d > 0 ? `${d} d ${h} h ${m} min` : `${h} h ${m} min`;
}

// Minutes as "1d 01:37" or "2:29" (hours:minutes), for narrow side-by-side columns.
export function shortDuration(minutes) {
  if (!Number.isFinite(minutes)) return '';
  const total = Math.round(minutes);
  const d = Math.floor(total / 1440);
  const h = Math.floor((total % 1440) / 60);
  const m = String(total % 60).padStart(2, '0');
  return d > 0 ? `${d}d ${String(h).padStart(2, '0')}:${m}` : `${h}:${m}`;
}

export function fixed(value, digits = 1) {
  return Number.isFinite(value) ? value.toFixed(digits) : '';
}

// A battery fraction (0..1) as "74.9%".
export function percent(fraction) {
  return Number.isFinite(fraction) ? `${(fraction * 100).toFixed(1)}%` : '';
}

// An element with text, attributes and children: the page builds its DOM with this rather than
// innerHTML, so that names from uploaded files can never become markup.
export function el(tag, attributes = {}, ...children) {
  const node = document.createElement(tag);
  for (const [key, value] of Object.entries(attributes)) {
    if (value === undefined || value === null || value === false) continue;
    if (key === 'class') node.className = value;
    else if (key === 'text') node.textContent = value;
    else if (key.startsWith('on')) node.addEventListener(key.slice(2), value);
    else if (key === 'dataset') {
      for (const [name, data] of Object.entries(value)) if (data !== undefined) node.dataset[name] = data;
    }
    else node.setAttribute(key, value === true ? '' : value);
  }
  for (const child of children.flat()) {
    if (child === undefined || child === null) continue;
    node.append(child instanceof Node ? child : document.createTextNode(String(child)));
  }
  return node;
}

// The map's zone offset from UTC at an instant, in ms (Phoenix: -7 h), for round local ticks.
export function zoneOffset(ms) {
  const local = localInputValue(ms);
  const asUtc = Date.parse(`${local}:00Z`);
  return asUtc - Math.floor(ms / 60000) * 60000;
}

// The instant of a datetime-local value read in the map's zone (inverse of localInputValue).
export function instantOfLocal(value) {
  const guess = Date.parse(`${value}:00Z`);
  return guess - zoneOffset(guess - zoneOffset(guess));
}
