// What every browser test shares: a real `sunroute serve` on a free port with a temporary
// database (seeded with the sample city), Debian's Chromium driven by playwright-core with a
// fresh profile, console errors collected, and screenshots kept as artifacts.
//
// Environment (set by tests/web/CMakeLists.txt): SUNROUTE_BIN (the executable), SUNROUTE_SOURCE
// (the repository), SUNROUTE_WEB_ARTIFACTS (where screenshots go), CHROMIUM (default
// /usr/bin/chromium).
import { spawn } from 'node:child_process';
import { mkdirSync, mkdtempSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { chromium } from 'playwright-core';

const SOURCE = process.env.SUNROUTE_SOURCE || new URL('../..', import.meta.url).pathname;
const BIN = process.env.SUNROUTE_BIN || join(SOURCE, 'build', 'sunroute');
export const ARTIFACTS = process.env.SUNROUTE_WEB_ARTIFACTS || join(tmpdir(), 'sunroute-web-artifacts');
export const TIMEOUT = 60_000; // generous: the machine is small and shared

// Starts the server on port 0 and reads the port it took from its first line on stderr.
export async function startServer() {
  const dir = mkdtempSync(join(tmpdir(), 'sunroute-web-'));
  const child = spawn(BIN, ['serve', '--db', join(dir, 'web.db'), '--port', '0', '--threads', '2',
    '--web-root', join(SOURCE, 'web', 'static')], { stdio: ['ignore', 'ignore', 'pipe'] });
  let log = '';
  const url = await new Promise((resolve, reject) => {
    const timer = setTimeout(() => reject(new Error(`sunroute serve did not start:\n${log}`)), TIMEOUT);
    child.stderr.on('data', (chunk) => {
      log += chunk;
      const found = /sunroute serving (http:\/\/[\d.]+:\d+)\//.exec(log);
      if (found) {
        clearTimeout(timer);
        resolve(found[1]);
      }
    });
    child.on('exit', (code) => reject(new Error(`sunroute serve exited (${code}):\n${log}`)));
  });
  // Ready when /health answers (the listener is up once the line is printed; this checks it).
  for (let i = 0; ; i++) {
    try {
      if ((await fetch(`${url}/health`)).ok) break;
    } catch (error) {
      if (i > 100) throw error;
    }
    await new Promise((r) => setTimeout(r, 100));
  }
  return {
    url,
    log: () => log,
    async stop() { // may be called twice (a test that stops it, then withSite)
      if (child.exitCode === null && child.signalCode === null) {
        const exited = new Promise((resolve) => child.once('exit', resolve));
        child.kill('SIGTERM');
        await exited;
      }
      rmSync(dir, { recursive: true, force: true });
    },
  };
}

// Chromium with a fresh profile and the flags a closed network needs (without them it keeps
// trying Google's services and the machine refuses each connection).
export async function launch({ width = 1280, height = 800 } = {}) {
  const profile = mkdtempSync(join(tmpdir(), 'sunroute-chromium-'));
  const context = await chromium.launchPersistentContext(profile, {
    executablePath: process.env.CHROMIUM || '/usr/bin/chromium',
    headless: true,
    args: ['--no-sandbox', '--disable-gpu', '--disable-background-networking',
      '--disable-component-update', '--disable-sync', '--no-first-run', '--disable-quic',
      '--disable-dev-shm-usage'],
    viewport: { width, height },
    acceptDownloads: true,
    timeout: TIMEOUT,
  });
  context.setDefaultTimeout(TIMEOUT);
  const page = context.pages()[0] || (await context.newPage());
  const problems = [];
  page.on('console', (message) => {
    if (message.type() === 'error') problems.push(`console: ${message.text()}`);
  });
  page.on('pageerror', (error) => problems.push(`page error: ${error.message}`));
  page.on('requestfailed', (request) => {
    // A download the test saves is "aborted" by the browser's download handling: not an error.
    if (!/net::ERR_ABORTED/.test(request.failure()?.errorText || ''))
      problems.push(`request failed: ${request.url()} ${request.failure()?.errorText}`);
  });
  return {
    context,
    page,
    problems,
    async close() {
      await context.close();
      rmSync(profile, { recursive: true, force: true });
    },
  };
}

// Opens the page and waits until it has loaded its first map.
export async function openPage(page, url) {
  await page.goto(`${url}/`);
  await page.waitForSelector('body[data-ready="true"]');
}

let shots = 0;
export async function screenshot(page, name) {
  mkdirSync(ARTIFACTS, { recursive: true });
  shots += 1;
  const file = join(ARTIFACTS, `${name}.png`);
  await page.screenshot({ path: file, fullPage: false });
  return file;
}

// One test's server and browser, closed whatever happens.
export async function withSite(options, body) {
  const server = await startServer();
  let browser;
  try {
    browser = await launch(options);
    await body({ server, ...browser });
  } finally {
    if (browser) await browser.close();
    await server.stop();
  }
}

// Plans a route the way a user does: a click on the store, a click on the place, then the form.
export async function planByClicking(page, { from, to, depart, charging = 'static', algorithm }) {
  await page.locator(`.store-${from}`).click();
  await page.locator(`path.place-${to}`).click({ force: true }); // dots may overlap at this zoom
  await page.fill('#plan-depart', depart);
  await page.selectOption('#plan-charging', charging);
  if (algorithm) await page.selectOption('#plan-algorithm', algorithm);
  await page.click('#plan-submit');
  await page.waitForSelector('#route-result:not([hidden])');
}
