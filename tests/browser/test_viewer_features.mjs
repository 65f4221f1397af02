// Browser tests of the replay's inspection and presentation features (issue
// 23, items 14–21): robot inspector, ranges, the ARGoS light, axes and scale
// bar, metrics panel, WebM/PNG export, the side-by-side compare view, and the
// 3D opening and "follow" framing. Each test checks what the page shows
// against the run directory's own files (trajectory.csv, metrics.csv,
// model.json), not against constants.
//
//   node --test tests/browser/test_viewer_features.mjs   (tests/browser/run.sh builds first)

import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { after, before, describe, test } from 'node:test';
import {
  GATHERING_RUN, compareRun, launchBrowser, makeReplay, openReplay, withReplay as withReplayIn, readCsv, scrubTo, settle, shot, simulate, viewer,
} from './helpers.mjs';

const TIMEOUT = 240_000;

let browser;
before(async () => {
  browser = await launchBrowser();
});
after(async () => {
  await browser?.close();
});

const withReplay = (html, body) => withReplayIn(browser, html, body);

const model = (dir) => JSON.parse(readFileSync(join(dir, 'model.json'), 'utf8'));

/** trajectory.csv rows of simulation step `step`, by robot id: {column: value}. */
function trajectoryAt(dir, step) {
  const { header, rows } = readCsv(join(dir, 'trajectory.csv'));
  const out = new Map();
  for (const r of rows) {
    if (r[0] !== step) continue;
    out.set(r[2], Object.fromEntries(header.map((h, j) => [h, r[j]])));
  }
  assert.ok(out.size > 0, `trajectory.csv has no row of step ${step}`);
  return out;
}

/** A robot index whose centre is drawn inside the free area, away from the others' centres by `gap` px. */
async function freeRobot(page, gap = 0) {
  return page.evaluate((g) => {
    const v = window.flocksimViewer;
    const [l, t, r, b] = v.freeRect();
    const n = v.robotIds.length;
    const p = Array.from({ length: n }, (_, i) => v.robotScreen(i));
    for (let i = 0; i < n; i++) {
      const [x, y] = p[i];
      if (x < l + 20 || x > r - 20 || y < t + 20 || y > b - 20) continue;
      if (p.every(([u, w], j) => j === i || Math.hypot(u - x, w - y) > g)) return i;
    }
    return -1;
  }, gap);
}

// ---------------------------------------------------------------------------

describe('ARGoS foot-bots (2D, light, metrics)', { timeout: TIMEOUT }, () => {
  let dir, html;
  before(() => {
    dir = simulate('scenarios/stress/argos_100.yaml', 'feat-argos', ['--set', 'time.max_steps=120']);
    html = makeReplay(dir);
  });

  test('14: clicking a robot shows its state, neighbours and last command from the trajectory', async () => {
    await withReplay(html, async (page) => {
      const k = 60;
      await scrubTo(page, k);
      const i = await freeRobot(page, 14);
      assert.ok(i >= 0, 'no robot drawn clear of the others in the free area');
      const [x, y] = await viewer(page, 'robotScreen', i);
      assert.equal(await page.isHidden('#inspector'), true);
      await page.mouse.click(x, y);
      await settle(page);
      assert.equal(await viewer(page, 'selected'), i);
      assert.equal(await page.isVisible('#inspector'), true);
      const field = (name) => page.textContent(`#inspector dd[data-field="${name}"]`);
      const id = (await viewer(page, 'robotIds'))[i];
      assert.equal(await field('robot'), String(id));

      const step = await viewer(page, 'simStep', k);
      const rows = trajectoryAt(dir, step);
      const row = rows.get(id);
      const [px, py] = (await field('position')).replace(' m', '').split(',').map(Number);
      assert.ok(Math.abs(px - row.x) <= 1.5e-3 && Math.abs(py - row.y) <= 1.5e-3, `position ${px}, ${py} vs ${row.x}, ${row.y}`);
      const command = await field('command');
      const v = command.match(/v = \(([-\d.]+), ([-\d.]+)\)/);
      assert.ok(v, `no velocity in '${command}'`);
      assert.ok(Math.abs(Number(v[1]) - row.vx) <= 1.5e-3 && Math.abs(Number(v[2]) - row.vy) <= 1.5e-3);
      assert.match(command, new RegExp(`turning ${row.turning}\\b`));
      assert.match(command, new RegExp(`blobs ${row.blobs}\\b`));
      // Neighbours: robots within the model's sensing range of it at that step, from the file.
      const range = model(dir).robots.find((r) => r.id === id).sensing_range;
      let expected = 0;
      for (const [j, o] of rows) if (j !== id && Math.hypot(o.x - row.x, o.y - row.y) <= range) expected++;
      const shown = Number((await field('neighbours')).split(':')[0]);
      assert.ok(Math.abs(shown - expected) <= 1, `${shown} neighbours shown, ${expected} within ${range} m in trajectory.csv`);
      assert.match(await field('parent'), /^none/);
      await shot(page, 'feature-inspector');

      // Clicking empty space (the far corner of the free area) clears it.
      const [, , r, b] = await viewer(page, 'freeRect');
      await page.mouse.click(r - 3, b - 3);
      await settle(page);
      assert.equal(await viewer(page, 'selected'), -1);
      assert.equal(await page.isHidden('#inspector'), true);
    });
  });

  test('15: the selected robot\'s sensing, radio and sonar ranges are drawn at the model\'s radii', async () => {
    await withReplay(html, async (page) => {
      await viewer(page, 'select', 5);
      await settle(page);
      const r = model(dir).robots[5];
      assert.deepEqual(await viewer(page, 'rangeRadii'), [r.sensing_range, r.comm_range, r.sonar_range]);
      const on = await shot(page, 'feature-ranges');
      await page.click('#toggle-ranges');
      await settle(page);
      assert.deepEqual(await viewer(page, 'rangeSegments'), [0, 0, 0]);
      const off = await shot(page, 'feature-ranges-off');
      assert.ok(!on.equals(off), 'hiding the ranges did not change the picture');
    });
  });

  test('16: the ARGoS light is drawn at the model\'s world.light', async () => {
    await withReplay(html, async (page) => {
      const [lx, ly, lz] = model(dir).world.light;
      assert.deepEqual(await viewer(page, 'light'), [lx, ly, lz]);
      assert.match(await page.textContent('.fs-legend'), /light/);
      const [x, y] = await viewer(page, 'project', lx, ly, 0);
      const [l, t, r, b] = await viewer(page, 'freeRect');
      assert.ok(x > l && x < r && y > t && y < b, 'the light is outside the free area');
      const [red, green, blue] = await viewer(page, 'pixel', x, y);
      assert.ok(red > 200 && green > 170 && blue < 90, `the pixel at the light is ${red},${green},${blue}, not yellow`);
    });
  });

  test('17: axes and a scale bar whose length matches the zoom', async () => {
    await withReplay(html, async (page) => {
      assert.equal((await viewer(page, 'axes')).visible, true);
      assert.equal(await page.isVisible('.fs-axis-x'), true);
      assert.equal(await page.isVisible('.fs-axis-y'), true);
      const check = async () => {
        const { metres, pixels } = await page.$eval('#scale-bar', (e) => ({ metres: Number(e.dataset.metres), pixels: Number(e.dataset.pixels) }));
        const mpp = await viewer(page, 'metresPerPixel');
        assert.ok(Math.abs(pixels * mpp - metres) <= 1e-4 * metres, `${pixels} px × ${mpp} m/px is not ${metres} m`);
        assert.match(String(metres / 10 ** Math.floor(Math.log10(metres) + 1e-9)), /^(1|2|5)(\.0+)?$|^(1|2|5)$/);
        const width = await page.$eval('.fs-scale-line', (e) => e.getBoundingClientRect().width);
        assert.ok(Math.abs(width - pixels) <= 1.5, `the bar is ${width} px wide, ${pixels} px expected`);
        return metres;
      };
      const before = await check();
      await page.mouse.move(700, 400);
      for (let j = 0; j < 5; j++) await page.mouse.wheel(0, -400); // zoom in
      // Until the camera's damping has come to rest (the bar follows the last render).
      for (let last = -1, now = await viewer(page, 'metresPerPixel'); now !== last; last = now, now = await viewer(page, 'metresPerPixel')) {
        await page.waitForTimeout(250);
        await settle(page);
      }
      const zoomed = await check();
      assert.ok(zoomed < before, `zooming in kept the bar at ${zoomed} m`);
      await shot(page, 'feature-axes-scale');
    });
  });

  test('18: the metrics panel\'s cursor shows metrics.csv\'s values at the scrubbed step', async () => {
    const metrics = readCsv(join(dir, 'metrics.csv'));
    const col = (name) => metrics.header.indexOf(name);
    await withReplay(html, async (page) => {
      const count = await viewer(page, 'stepCount');
      let lastX = -Infinity;
      for (const k of [0, 17, Math.floor(count / 2), count - 1]) {
        await scrubTo(page, k);
        const step = await viewer(page, 'simStep', k);
        const row = metrics.rows.find((r) => r[0] === step);
        assert.ok(row, `metrics.csv has no row of step ${step}`);
        for (const name of ['order', 'safety', 'union']) {
          const text = await page.textContent(`[data-metric="${name}"]`);
          assert.equal(text, row[col(name)].toFixed(3), `${name} at step ${step}`);
        }
        // The closest centre distance, recomputed from trajectory.csv.
        const pos = [...trajectoryAt(dir, step).values()];
        let closest = Infinity;
        for (let a = 0; a < pos.length; a++) for (let b = a + 1; b < pos.length; b++) closest = Math.min(closest, Math.hypot(pos[a].x - pos[b].x, pos[a].y - pos[b].y));
        const shown = parseFloat(await page.textContent('[data-metric="closest_m"]'));
        assert.ok(Math.abs(shown - closest) <= 1.5e-3, `closest ${shown} m shown, ${closest} m in trajectory.csv`);
        const x = Number(await page.$eval('#metrics-chart', (e) => e.dataset.cursorX));
        assert.ok(x > lastX, 'the cursor did not move right with the scrubber');
        lastX = x;
      }
      await shot(page, 'feature-metrics');
    });
  });

  test('19: export gives a WebM video and a PNG frame', async () => {
    await withReplay(html, async (page) => {
      const webm = await viewer(page, 'exportWebm', { from: 0, to: 20, fps: 30 });
      assert.equal(webm.type, 'video/webm');
      assert.ok(webm.size > 1000, `a ${webm.size}-byte video`);
      assert.deepEqual(webm.head, [0x1a, 0x45, 0xdf, 0xa3], 'not a Matroska/WebM file (EBML header)');
      assert.equal(await viewer(page, 'getStep'), 20);
      const png = await viewer(page, 'exportPng');
      assert.deepEqual(png.head, [0x89, 0x50, 0x4e, 0x47, 0x0d, 0x0a, 0x1a, 0x0a]);
      assert.ok(png.size > 1000);
      const [download] = await Promise.all([page.waitForEvent('download'), page.click('#export-png')]);
      assert.match(download.suggestedFilename(), /^argos-flocking-100-step\d+\.png$/);
    });
  });
});

describe('Method A with a sonar ring (2D)', { timeout: TIMEOUT }, () => {
  test('15: the sonar ring is drawn as one cone per sonar', async () => {
    const dir = simulate('scenarios/cheng2020/mobilesim.yaml', 'feat-mobilesim', ['--set', 'time.max_steps=40']);
    await withReplay(makeReplay(dir), async (page) => {
      await viewer(page, 'select', 0);
      await settle(page);
      const ring = model(dir).robots[0].sonar_ring;
      const [sense, radio, sonar] = await viewer(page, 'rangeRadii');
      assert.equal(sonar, ring.max_range);
      // Unlimited ranges (1e9 m) are not drawn.
      assert.equal(sense, model(dir).robots[0].sensing_range >= 1e8 ? null : model(dir).robots[0].sensing_range);
      assert.equal(radio, model(dir).robots[0].comm_range >= 1e8 ? null : model(dir).robots[0].comm_range);
      // Each sonar: two edges and an 8-segment arc.
      assert.equal((await viewer(page, 'rangeSegments'))[2], ring.bearings_deg.length * 10);
      await shot(page, 'feature-sonar-ring');
    });
  });
});

describe('Method B (3D, goal, spheres)', { timeout: TIMEOUT }, () => {
  let dir, html;
  before(() => {
    dir = simulate('scenarios/kim2023/scenario4.yaml', 'feat-kim', GATHERING_RUN);
    html = makeReplay(dir);
  });

  /** Canvas pixels of every robot at frame k and the goal, and whether each lies in the free area and the depth range. */
  const framing = (page, k) => page.evaluate((frame) => {
    const v = window.flocksimViewer;
    v.setStep(frame);
    const [l, t, r, b] = v.freeRect();
    const pts = v.robotIds.map((_, i) => v.robotScreen(i));
    pts.push(v.project(...v.goal));
    return pts.map(([x, y, z]) => ({ x, y, z, inside: x >= l && x <= r && y >= t && y <= b && z > -1 && z < 1 }));
  }, k);

  test('21: the opening 3D view frames every robot and the goal in the free area', async () => {
    await withReplay(html, async (page) => {
      assert.equal(await viewer(page, 'view'), 'orbit');
      const count = await viewer(page, 'stepCount');
      for (const k of [0, Math.floor(count / 2), count - 1]) {
        const out = (await framing(page, k)).filter((p) => !p.inside);
        assert.deepEqual(out, [], `frame ${k}: robots or the goal outside the opening view`);
      }
      await viewer(page, 'setStep', 0);
      await settle(page);
      await shot(page, 'feature-opening-3d');
    });
  });

  test('21: with "follow" on, every obstacle stays in view', async () => {
    await withReplay(html, async (page) => {
      const corners = await viewer(page, 'obstaclePoints');
      assert.ok(corners.length >= 6, 'the scenario has no bounded obstacle');
      await page.click('#toggle-follow');
      const count = await viewer(page, 'stepCount');
      for (const k of [0, Math.floor(count / 3), Math.floor((2 * count) / 3), count - 1]) {
        const bad = await page.evaluate(([frame, pts]) => {
          const v = window.flocksimViewer;
          v.setStep(frame);
          const [l, t, r, b] = v.freeRect();
          const out = [];
          for (let j = 0; j < pts.length; j += 3) {
            const [x, y, z] = v.project(pts[j], pts[j + 1], pts[j + 2]);
            if (!(x >= l && x <= r && y >= t && y <= b && z > -1 && z < 1)) out.push([pts[j], pts[j + 1], pts[j + 2]]);
          }
          return out;
        }, [k, corners]);
        assert.deepEqual(bad, [], `frame ${k}: obstacle corners out of view while following`);
      }
      await shot(page, 'feature-follow-3d');
    });
  });

  test('14: a follower\'s parent in the BFS tree is the trajectory\'s', async () => {
    await withReplay(html, async (page) => {
      const { header, rows } = readCsv(join(dir, 'trajectory.csv'));
      const c = (n) => header.indexOf(n);
      const row = rows.find((r) => r[c('parent')] !== null && r[c('parent')] >= 0);
      assert.ok(row, 'no robot ever has a parent in this run');
      const step = row[0], id = row[2];
      const k = await page.evaluate((s) => {
        const v = window.flocksimViewer;
        for (let j = 0; j < v.stepCount; j++) if (v.simStep(j) === s) return j;
        return -1;
      }, step);
      assert.ok(k >= 0);
      await viewer(page, 'setStep', k);
      const i = (await viewer(page, 'robotIds')).indexOf(id);
      await viewer(page, 'select', i);
      await settle(page);
      assert.equal(await page.textContent('#inspector dd[data-field="parent"]'), String(row[c('parent')]));
    });
  });
});

describe('side-by-side compare replay', { timeout: TIMEOUT }, () => {
  test('20: one pane per method that ran, all on the same clock', async () => {
    const dir = compareRun('scenarios/baselines/compare/cheng2d.yaml', 'feat-cmp',
      ['--methods', 'sa_flocking,reynolds,vicsek', '--runs', '1', '--set', 'time.max_steps=120']);
    const table = JSON.parse(readFileSync(join(dir, 'comparison.json'), 'utf8'));
    const ran = table.rows.filter((r) => r.runs).map((r) => r.method);
    assert.ok(ran.length >= 2, `only ${ran.join(', ')} ran`);
    // Each method's replay run is run 0 of its batch: same seed, same outcome.
    for (const m of ran) {
      const first = JSON.parse(readFileSync(join(dir, m, 'mc_summary.json'), 'utf8')).per_run[0];
      const run = JSON.parse(readFileSync(join(dir, m, 'run', 'summary.json'), 'utf8'));
      for (const key of ['seed', 'steps', 'min_interrobot_m', 'success']) assert.deepEqual(run[key], first[key], `${m}: ${key}`);
    }
    const html = makeReplay(dir);
    const { page, problems, close } = await openReplay(browser, html);
    try {
      await page.waitForFunction(() => window.flocksimCompare !== undefined);
      const cmp = (fn, ...a) => page.evaluate(([f, args]) => {
        const v = window.flocksimCompare[f];
        return typeof v === 'function' ? v(...args) : v;
      }, [fn, a]);
      assert.deepEqual(await cmp('methods'), ran);
      assert.equal(await page.locator('.fs-pane > canvas').count(), ran.length);
      const ends = await cmp('ends');
      const end = Math.max(...ends);
      for (const t of [0, Math.min(...ends) / 2, end / 2, end]) {
        await cmp('setTime', t);
        const times = await cmp('paneTimes');
        // A run that ended earlier stays on its last frame.
        for (const [j, pt] of times.entries()) assert.ok(Math.abs(pt - Math.min(t, ends[j])) < 1e-6, `${ran[j]} shows t = ${pt} s, the clock ${t} s`);
        const readouts = await page.locator('.fs-pane #readout').allTextContents();
        const shown = readouts.map((r) => Number(r.match(/t = ([\d.]+) s/)[1]));
        // Each readout shows its frame's time: within one of its frame intervals of the clock.
        for (const [j, s] of shown.entries()) assert.ok(s <= Math.min(t, ends[j]) + 0.05 && s >= Math.min(t, ends[j]) - 1, `${ran[j]}'s readout says ${s} s at ${t} s`);
      }
      // Playing moves every pane on together.
      await cmp('setTime', 0);
      await page.click('#play');
      await page.waitForFunction(() => window.flocksimCompare.time() > 0, null, { timeout: 60_000 });
      await page.click('#play');
      const t = await cmp('time');
      const times = await cmp('paneTimes');
      for (const [j, pt] of times.entries()) assert.ok(Math.abs(pt - Math.min(t, ends[j])) < 1e-6);
      await shot(page, 'feature-compare');
      assert.deepEqual(problems, [], 'the page logged errors');
    } finally {
      await close();
    }
  });
});
