// What the browser tests share: the environment CTest gives them, a check that counts failures, the motionwave
// command on the test's library, `motionwave view --port 0` started and its address read, Debian's chromium
// launched headless (SwiftShader for WebGL), and waits on the page's state (window.motionwave, docs/viewer.md).
import { spawn, spawnSync } from 'node:child_process';
import fs from 'node:fs';
import path from 'node:path';
import { createRequire } from 'node:module';
import readline from 'node:readline';

const require = createRequire(import.meta.url);
const { chromium } = require(path.join(process.env.MW_NODE_MODULES, 'playwright-core'));

export const bin = process.env.MW_MOTIONWAVE_BIN;
export const data = process.env.MW_DATA_DIR;
export const work = process.env.MW_TEST_TMP;
export const shots = process.env.MW_SCREENSHOTS;
fs.rmSync(work, { recursive: true, force: true });
fs.mkdirSync(work, { recursive: true });
fs.mkdirSync(shots, { recursive: true });
export const library = path.join(work, 'lib.db');

let failures = 0;
export function check(ok, what, detail = '') {
  console.log((ok ? 'ok   ' : 'FAIL ') + what + (detail ? ': ' + detail : ''));
  if (!ok) failures++;
  return ok;
}

export function motionwave(...args) {
  const run = spawnSync(bin, ['--library', library, ...args], { encoding: 'utf8', maxBuffer: 1 << 26 });
  if (run.status !== 0) throw new Error('motionwave ' + args.join(' ') + ' failed: ' + run.stderr);
  return run.stdout;
}

export function startServer() {
  return new Promise((resolve, reject) => {
    const server = spawn(bin, ['--library', library, 'view', '--port', '0'], { stdio: ['ignore', 'pipe', 'inherit'] });
    const lines = readline.createInterface({ input: server.stdout });
    lines.once('line', (line) => resolve({ server, url: line.trim() }));
    server.once('exit', (code) => reject(new Error('motionwave view exited with ' + code)));
  });
}

export function launch() {
  return chromium.launch({
    executablePath: process.env.MW_CHROMIUM,
    args: ['--no-sandbox', '--use-gl=swiftshader', '--enable-unsafe-swiftshader'],
  });
}

// A page of `browser` at `viewport` whose console errors are collected in `errors`, with generous waits: the
// machine may be loaded (CTest runs tests in parallel), and the checks measure rates, not times.
export async function newPage(browser, viewport, errors) {
  const page = await browser.newPage({ viewport });
  page.setDefaultNavigationTimeout(180000);
  page.setDefaultTimeout(120000);
  page.on('console', (message) => { if (message.type() === 'error') errors.push(message.text()); });
  page.on('pageerror', (error) => errors.push(String(error)));
  return page;
}

// A page at `viewport` (1280x800 unless given) with what every test asks of it: its console errors, its state,
// a wait until it is ready, and its buttons by name.
export async function pageSession(browser, viewport = { width: 1280, height: 800 }) {
  const errors = [];
  const page = await newPage(browser, viewport, errors);
  return { page, viewport, errors, state: () => stateOf(page), ready: (body) => readyOn(page, body),
           button: (name) => page.getByRole('button', { name, exact: true }) };
}

export const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

// The page's state, as window.motionwave holds it, with the page's clock.
export const stateOf = (page) => page.evaluate(() => ({ ...window.motionwave, now: performance.now() }));

// Waits until the page has drawn what it opened (on `body` when given).
export const readyOn = (page, body) => page.waitForFunction((b) => window.motionwave && window.motionwave.ready &&
    (!b || window.motionwave.body === b), body, { timeout: 180000 });

// Stops the server with SIGINT, checks it exits cleanly, prints the tally and exits with it.
export async function finish(browser, server) {
  await browser.close();
  server.kill('SIGINT');
  const code = await new Promise((resolve) => server.once('exit', (c) => resolve(c)));
  check(code === 0, 'motionwave view stops cleanly on SIGINT', 'exit ' + code);
  console.log(failures ? failures + ' check(s) failed' : 'all checks passed');
  process.exit(failures ? 1 : 0);
}
