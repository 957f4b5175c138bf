// The page's shared chrome: the message bar (errors in words), the busy indicator, and the tabs
// (a WAI-ARIA tab list: arrow keys move between tabs, so every view is keyboard reachable).
import { describe } from './api.js';

const message = document.getElementById('message');
const messageText = document.getElementById('message-text');
const busy = document.getElementById('busy');

document.getElementById('message-close').addEventListener('click', () => clearMessage());

export function showError(error) {
  show(describe(error), 'error');
}

export function showInfo(text) {
  show(text, 'info');
}

function show(text, kind) {
  messageText.textContent = text;
  message.dataset.kind = kind;
  message.hidden = false;
}

export function clearMessage() {
  message.hidden = true;
  messageText.textContent = '';
}

// Runs `work` with the busy indicator on and its controls disabled; errors go to the message bar.
// Answers what `work` answers, or undefined after an error.
let running = 0;
export async function withBusy(label, controls, work) {
  running += 1;
  busy.textContent = `${label}…`;
  for (const control of controls) control.disabled = true;
  try {
    clearMessage();
    return await work();
  } catch (error) {
    showError(error);
    return undefined;
  } finally {
    for (const control of controls) control.disabled = false;
    running -= 1;
    if (running === 0) busy.textContent = '';
  }
}

export function setBusyText(text) {
  busy.textContent = text;
}

const tabs = [...document.querySelectorAll('[role="tab"]')];
const listeners = [];

export function onTab(listener) {
  listeners.push(listener);
}

export function selectTab(id) {
  for (const tab of tabs) {
    const selected = tab.id === id;
    tab.setAttribute('aria-selected', String(selected));
    tab.tabIndex = selected ? 0 : -1;
    document.getElementById(tab.getAttribute('aria-controls')).hidden = !selected;
  }
  for (const listener of listeners) listener(id);
}

for (const tab of tabs) {
  tab.addEventListener('click', () => selectTab(tab.id));
  tab.addEventListener('keydown', (event) => {
    const visible = tabs.filter((t) => !t.hidden);
    const at = visible.indexOf(tab);
    let next = null;
    if (event.key === 'ArrowRight') next = visible[(at + 1) % visible.length];
    else if (event.key === 'ArrowLeft') next = visible[(at - 1 + visible.length) % visible.length];
    else if (event.key === 'Home') next = visible[0];
    else if (event.key === 'End') next = visible[visible.length - 1];
    if (next) {
      event.preventDefault();
      selectTab(next.id);
      next.focus();
    }
  });
}
