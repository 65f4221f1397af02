// Browser tests of the replay viewer (viewer/ + python/flocksim_view): real
// replay pages opened in headless Chromium via file://, driven through the
// page's controls and window.flocksimViewer.
//
//   node --test tests/browser/test_viewer.mjs      (tests/browser/run.sh builds first)
//
// Environment: FLOCKSIM_REPLAY — a Method B replay page to test instead of
// generating one from kim2023/scenario4; FLOCKSIM_CLI — the flocksim binary;
// FLOCKSIM_ARTIFACT_DIR — where screenshots go (default tests/browser/artifacts/).

import assert from 'node:assert/strict';
import { after, before, describe, test } from 'node:test';
import { execFileSync } from 'node:child_process';
import { join } from 'node:path';
import {
  GATHERING_RUN, PYTHON, REPO, launchBrowser, makeReplay, openReplay, withReplay as withReplayIn, scrubTo, settle, shot, simulate, tempDir, viewer,
} from './helpers.mjs';
import { writeSyntheticRun } from './synth_run.mjs';

const TIMEOUT = 180_000;

let browser;
before(async () => {
  browser = await launchBrowser();
});
after(async () => {
  await browser?.close();
});

const withReplay = (html, body) => withReplayIn(browser, html, body);

/** Whether the `#toggle-ID` checkbox is checked after clicking it. */
async function clickToggle(page, id) {
  await page.click(`#toggle-${id}`);
  await settle(page);
  return page.$eval(`#toggle-${id}`, (el) => el.checked);
}

/** The first frame at or after `from` where layer `name` draws something, or -1. */
function firstFrameWith(page, name, from = 0) {
  return page.evaluate(([layer, start]) => {
    const v = window.flocksimViewer;
    for (let k = start; k < v.stepCount; k++) {
      v.setStep(k);
      if (v.segmentCount(layer) > 0) return k;
    }
    return -1;
  }, [name, from]);
}

describe('Method B replay (3D, leader_flocking)', { timeout: TIMEOUT }, () => {
  let html;
  before(() => {
    html = process.env.FLOCKSIM_REPLAY || makeReplay(simulate('scenarios/kim2023/scenario4.yaml', 'view-b', GATHERING_RUN));
  });

  test('scrubbing from the start to the middle moves the robots', async () => {
    await withReplay(html, async (page) => {
      assert.equal(await viewer(page, 'view'), 'orbit');
      const count = await viewer(page, 'stepCount');
      assert.ok(count > 10, `a replay of ${count} frames is too short to scrub`);
      await scrubTo(page, 0);
      assert.equal(await viewer(page, 'getStep'), 0);
      const startText = await page.textContent('#readout');
      assert.match(startText, /^step 0 \//);
      assert.match(startText, /gathering|flocking/);
      const start = await shot(page, 'method-b-start');

      const middle = Math.floor(count / 2);
      await scrubTo(page, middle);
      assert.equal(await viewer(page, 'getStep'), middle);
      assert.notEqual(await page.textContent('#readout'), startText);
      const mid = await shot(page, 'method-b-middle');
      assert.ok(!start.equals(mid), 'the picture did not change between the start and the middle');
    });
  });

  test('neighbour links and the BFS tree toggle on and draw segments', async () => {
    await withReplay(html, async (page) => {
      assert.equal(await clickToggle(page, 'links'), true);
      assert.equal(await clickToggle(page, 'tree'), true);
      const linkFrame = await firstFrameWith(page, 'links');
      assert.ok(linkFrame >= 0, 'no frame has a neighbour link');
      const treeFrame = await firstFrameWith(page, 'tree');
      assert.ok(treeFrame >= 0, 'no frame has a BFS tree edge (the run never gathers?)');
      await settle(page);
      const on = await shot(page, 'method-b-links-tree');
      assert.equal(await clickToggle(page, 'tree'), false);
      assert.equal(await clickToggle(page, 'links'), false);
      assert.equal(await viewer(page, 'segmentCount', 'tree'), 0);
      const off = await shot(page, 'method-b-links-tree-off');
      assert.ok(!on.equals(off), 'hiding links and tree did not change the picture');
    });
  });

  test('trails drawn step by step match trails rebuilt after a jump', async () => {
    await withReplay(html, async (page) => {
      const count = await viewer(page, 'stepCount');
      const target = Math.min(count - 1, 60);
      await viewer(page, 'setStep', target - 15);
      for (let k = target - 14; k <= target; k++) await viewer(page, 'setStep', k); // incremental ring updates
      await settle(page);
      const stepped = await shot(page, 'method-b-trails-stepped');
      await viewer(page, 'setStep', 0);
      await settle(page);
      await viewer(page, 'setStep', target); // one jump: full rebuild
      await settle(page);
      const jumped = await shot(page, 'method-b-trails-jumped');
      assert.ok(stepped.equals(jumped), 'incremental and rebuilt trails differ');
    });
  });

  test('play advances the replay, pause stops it', async () => {
    await withReplay(html, async (page) => {
      await page.click('#play');
      await page.waitForFunction(() => window.flocksimViewer.getStep() >= 3, null, { timeout: 20_000 });
      await page.click('#play');
      const paused = await viewer(page, 'getStep');
      assert.equal(await viewer(page, 'isPlaying'), false);
      await page.waitForTimeout(300);
      assert.equal(await viewer(page, 'getStep'), paused);
    });
  });
});

describe('Method A replay (2D, sa_flocking)', { timeout: TIMEOUT }, () => {
  test('renders with the top view and its connection graph', async () => {
    const html = makeReplay(simulate('scenarios/cheng2020/mobilesim.yaml', 'view-a'));
    await withReplay(html, async (page) => {
      assert.equal(await viewer(page, 'view'), 'top');
      assert.equal(await viewer(page, 'dims'), 2);
      assert.equal(await viewer(page, 'planar'), true);
      const start = await shot(page, 'method-a-start');
      await scrubTo(page, Math.floor((await viewer(page, 'stepCount')) / 2));
      assert.equal(await clickToggle(page, 'links'), true);
      assert.equal(await clickToggle(page, 'tree'), true);
      // Five robots with unlimited comm range: the connection graph is complete.
      assert.equal(await viewer(page, 'segmentCount', 'tree'), 10);
      const mid = await shot(page, 'method-a-middle');
      assert.ok(!start.equals(mid), 'the top view did not change between the start and the middle');
      assert.doesNotMatch(await page.textContent('#readout'), /gathering|flocking/);
    });
  });
});

// Frame rate is a benchmark, not a test (a loaded CI machine renders in
// software WebGL at whatever speed it can): these tests ask only that
// playback advances and that every robot is drawn in every frame it renders;
// how long that may take is the ctest TIMEOUT of browser_viewer_tests.

/** Plays until the replay has advanced and `frames` more renders happened; returns [step, renders]. */
async function playUntilRendered(page, frames) {
  const renders = await viewer(page, 'renderCount');
  await page.click('#play');
  await page.waitForFunction((r0) => window.flocksimViewer.getStep() > 0 && window.flocksimViewer.renderCount() >= r0,
    renders + frames, { timeout: 0, polling: 100 });
  await page.click('#play');
  return [await viewer(page, 'getStep'), (await viewer(page, 'renderCount')) - renders];
}

describe('1,000-robot replay', { timeout: TIMEOUT }, () => {
  test('plays: frames advance and every robot is drawn as an instance', async (t) => {
    const html = makeReplay(writeSyntheticRun(tempDir('view-big'), 1000, 200));
    await withReplay(html, async (page) => {
      assert.equal(await viewer(page, 'stepCount'), 200);
      assert.equal(await clickToggle(page, 'links'), true);
      const [step, renders] = await playUntilRendered(page, 10);
      await shot(page, 'big-swarm');
      t.diagnostic(`${renders} renders, reached frame ${step}`);
      assert.ok(step > 0, 'playback did not advance');
      assert.equal(await viewer(page, 'drawnRobots'), 1000);
      assert.ok((await viewer(page, 'segmentCount', 'links')) > 0, 'a dense swarm showed no links');
    });
  });
});

// 10^4 robots from a trajectory.h5 (tests/browser/synth_run_h5.py): the viewer
// reads only the frames the replay keeps, and draws the robots as one Points
// cloud (viewer/src/robots.js, HUGE_SWARM).
describe('10,000-robot replay from trajectory.h5', { timeout: TIMEOUT }, () => {
  test('decimates to the robot-step budget, draws all 10,000 robots and keeps playing', async (t) => {
    const dir = join(tempDir('view-10k'), 'run');
    execFileSync(PYTHON, [join(REPO, 'tests', 'browser', 'synth_run_h5.py'), dir, '10000', '80'], { stdio: 'pipe' });
    // 80 steps × 10^4 robots over a budget of 4·10^5 robot-steps: every 2nd step, and the last.
    const html = makeReplay(dir, ['--max-robot-steps', '400000']);
    await withReplay(html, async (page) => {
      assert.equal(await viewer(page, 'stepCount'), 41);
      // Above HUGE_SWARM robots the viewer draws points and starts without trails.
      assert.equal(await page.$eval('#toggle-trails', (el) => el.checked), false);
      const before = await shot(page, 'swarm-10k-start');
      const [step, renders] = await playUntilRendered(page, 3);
      const later = await shot(page, 'swarm-10k');
      t.diagnostic(`${renders} renders, reached frame ${step}`);
      assert.ok(step > 0, 'playback did not advance');
      assert.equal(await viewer(page, 'drawnRobots'), 10000);
      assert.ok(!before.equals(later), 'the picture did not change while playing');
    });
  });
});
