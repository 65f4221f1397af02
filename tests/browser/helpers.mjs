// Shared pieces of the viewer's browser tests: finding the tools, making
// replay pages, launching Chromium and talking to a page.

import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { existsSync, mkdirSync, mkdtempSync, readFileSync, readdirSync, rmSync, statSync } from 'node:fs';
import { createRequire } from 'node:module';
import { tmpdir } from 'node:os';
import { dirname, join, resolve } from 'node:path';
import { fileURLToPath, pathToFileURL } from 'node:url';

export const REPO = resolve(dirname(fileURLToPath(import.meta.url)), '..', '..');

// playwright-core is a devDependency of the viewer's npm project, so resolve it from there.
const require = createRequire(join(REPO, 'viewer', 'package.json'));
const { chromium } = require('playwright-core');

export const CHROMIUM = process.env.FLOCKSIM_CHROMIUM || '/usr/bin/chromium';
export const PYTHON = process.env.FLOCKSIM_PYTHON || '/usr/bin/python3';
const CHROMIUM_ARGS = ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
  '--disable-background-networking', '--disable-component-update', '--disable-sync'];
export const VIEWPORT = { width: 1280, height: 800 };

/** Where screenshots go: $FLOCKSIM_ARTIFACT_DIR or tests/browser/artifacts/. */
export function artifactDir() {
  const dir = process.env.FLOCKSIM_ARTIFACT_DIR || join(REPO, 'tests', 'browser', 'artifacts');
  mkdirSync(dir, { recursive: true });
  return dir;
}

const temporaries = [];
process.on('exit', () => {
  if (!process.env.FLOCKSIM_KEEP_TMP) for (const dir of temporaries) rmSync(dir, { recursive: true, force: true });
});

/** A fresh temporary directory, removed at exit unless FLOCKSIM_KEEP_TMP is set. */
export function tempDir(prefix) {
  const dir = mkdtempSync(join(tmpdir(), `flocksim-${prefix}-`));
  temporaries.push(dir);
  return dir;
}

/**
 * The flocksim binary: $FLOCKSIM_CLI, else build/release/flocksim, else the
 * newest build/<preset>/flocksim.
 */
export function findCli() {
  if (process.env.FLOCKSIM_CLI) return process.env.FLOCKSIM_CLI;
  const build = join(REPO, 'build');
  const release = join(build, 'release', 'flocksim');
  if (existsSync(release)) return release;
  const candidates = existsSync(build)
    ? readdirSync(build).map((d) => join(build, d, 'flocksim')).filter((p) => existsSync(p))
    : [];
  candidates.sort((a, b) => statSync(b).mtimeMs - statSync(a).mtimeMs);
  if (candidates.length === 0) {
    throw new Error(`no flocksim binary: set FLOCKSIM_CLI or build one (cmake --build build/release); looked in ${build}`);
  }
  return candidates[0];
}

/**
 * A Method B run whose followers stray and gather, so that it has a BFS tree to
 * draw: flocksim mode's body separation keeps scenario 4's three robots
 * together (no tree ever forms), so the tree tests run it with the separation off.
 */
export const GATHERING_RUN = ['--set', 'leader_flocking.separation.enabled=off'];

/** `flocksim run SCENARIO --out DIR [ARGS]` into a fresh directory; returns DIR. */
export function simulate(scenario, prefix, args = []) {
  const out = join(tempDir(prefix), 'run');
  execFileSync(findCli(), ['run', join(REPO, scenario), '--out', out, ...args], { stdio: 'pipe' });
  return out;
}

/** `flocksim compare SCENARIO --out DIR --no-plot [ARGS]` into a fresh directory; returns DIR. */
export function compareRun(scenario, prefix, args = []) {
  const out = join(tempDir(prefix), 'cmp');
  execFileSync(findCli(), ['compare', join(REPO, scenario), '--out', out, '--no-plot', ...args], { stdio: 'pipe' });
  return out;
}

/** A CSV file as { header: [names], rows: [[numbers or null]] } (empty cells: null). */
export function readCsv(path) {
  const lines = readFileSync(path, 'utf8').trim().split('\n');
  const header = lines[0].split(',');
  return { header, rows: lines.slice(1).map((l) => l.split(',').map((c) => (c === '' ? null : Number(c)))) };
}

/** `python3 -m flocksim_view RUN_DIR --out RUN_DIR/replay.html [ARGS]`; returns the HTML path. */
export function makeReplay(runDir, args = []) {
  const out = join(runDir, 'replay.html');
  execFileSync(PYTHON, ['-m', 'flocksim_view', runDir, '--out', out, ...args], {
    stdio: 'pipe',
    env: { ...process.env, PYTHONPATH: [join(REPO, 'python'), process.env.PYTHONPATH].filter(Boolean).join(':') },
  });
  return out;
}

/**
 * Headless Chromium. launch() starts it with a fresh temporary
 * --user-data-dir of its own (Playwright refuses the flag in launch()) and
 * removes it on close.
 */
export function launchBrowser() {
  return chromium.launch({ executablePath: CHROMIUM, args: CHROMIUM_ARGS });
}

/**
 * Opens `htmlPath` via file:// in a new context and waits for the viewer;
 * `problems` collects console errors, uncaught page errors and any request
 * for something other than the page itself (a replay must need no network
 * and no other file).
 */
export async function openReplay(browser, htmlPath) {
  const context = await browser.newContext({ viewport: VIEWPORT });
  const page = await context.newPage();
  const url = pathToFileURL(htmlPath).href;
  const problems = [];
  page.on('console', (msg) => {
    if (msg.type() === 'error') problems.push(`console.error: ${msg.text()}`);
  });
  page.on('pageerror', (err) => problems.push(`page error: ${err.message}`));
  page.on('request', (req) => {
    if (req.url() !== url && !/^(data|blob):/.test(req.url())) problems.push(`request: ${req.url()}`);
  });
  await page.goto(url);
  // A single replay sets window.flocksimViewer, a side-by-side comparison window.flocksimCompare.
  await page.waitForFunction(() => window.flocksimViewer !== undefined || window.flocksimCompare !== undefined, null, { timeout: 30_000 });
  await settle(page);
  return { page, problems, close: () => context.close() };
}

/** Waits until the viewer has drawn what was last asked of it (two animation frames). */
/** Opens a page, runs `body(page)`, then checks that the page logged no error. */
export async function withReplay(browser, html, body) {
  const { page, problems, close } = await openReplay(browser, html);
  try {
    await body(page);
    assert.deepEqual(problems, [], 'the page logged errors');
  } finally {
    await close();
  }
}

export function settle(page) {
  return page.evaluate(() => new Promise((done) => requestAnimationFrame(() => requestAnimationFrame(done))));
}

/** Moves the scrubber like a user: set its value and fire the input event. */
export async function scrubTo(page, frame) {
  await page.$eval('#scrubber', (el, v) => {
    el.value = String(v);
    el.dispatchEvent(new Event('input', { bubbles: true }));
  }, frame);
  await settle(page);
}

/** A screenshot, also saved as an artifact NAME.png. */
export async function shot(page, name) {
  return page.screenshot({ path: join(artifactDir(), `${name}.png`) });
}

/** Calls window.flocksimViewer[fn](...args) in the page. */
export function viewer(page, fn, ...args) {
  return page.evaluate(([f, a]) => {
    const v = window.flocksimViewer[f];
    return typeof v === 'function' ? v(...a) : v;
  }, [fn, args]);
}
