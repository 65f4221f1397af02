// Writes a synthetic `flocksim run` directory (trajectory.csv, summary.json,
// scenario.yaml) of a large Method B swarm, for the viewer's 1,000-robot
// smoke test: the simulator's own scenarios are 3 to 10 robots.
//
//   node tests/browser/synth_run.mjs DIR [ROBOTS] [STEPS]
//
// The swarm is a loose ball (radius ~25 m) drifting toward +x,+y,+z with a
// little noise, so neighbour links (range 10 m) are plentiful; the last
// robot is the leader, every follower keeps a parent and the swarm
// "gathers" during the middle fifth of the run, so every layer has content.

import { mkdirSync, writeFileSync } from 'node:fs';
import { join } from 'node:path';
import { pathToFileURL } from 'node:url';

/** Deterministic uniform numbers in [0, 1) (mulberry32), so the run is the same every time. */
function random(seed) {
  let a = seed >>> 0;
  return () => {
    a = (a + 0x6d2b79f5) >>> 0;
    let t = a;
    t = Math.imul(t ^ (t >>> 15), t | 1);
    t ^= t + Math.imul(t ^ (t >>> 7), t | 61);
    return ((t ^ (t >>> 14)) >>> 0) / 4294967296;
  };
}

const SCENARIO = `name: synthetic-swarm
description: "synthetic Method B run for the viewer's 1,000-robot smoke test"
controller: leader_flocking
time:
  dt: 1.0
world:
  obstacles:
    - sphere: {center: [90, 90, 60], radius: 15}
    - box: {min: [40, 120, 0], max: [70, 150, 40]}
mission:
  goal: [200, 200, 120]
leader_flocking:
  follower_range: 10
`;

/** Writes the run directory; returns its path. */
export function writeSyntheticRun(dir, robots = 1000, steps = 200) {
  mkdirSync(dir, { recursive: true });
  const rand = random(12345);
  const leader = robots - 1;
  const home = Array.from({ length: robots }, () => {
    // Uniform in a ball of radius 25 m (rejection sampling).
    for (;;) {
      const p = [0, 1, 2].map(() => (rand() * 2 - 1) * 25);
      if (Math.hypot(...p) <= 25) return p;
    }
  });
  const lines = ['step,time,robot,leader,x,y,z,heading,vx,vy,vz,speed,clearance,gathering,mode,hops,parent,epoch'];
  const gatherFrom = Math.floor(steps * 0.4), gatherTo = Math.floor(steps * 0.6);
  for (let k = 0; k < steps; k++) {
    const gathering = k >= gatherFrom && k < gatherTo ? 1 : 0;
    const drift = k * 0.6;
    for (let i = 0; i < robots; i++) {
      const [hx, hy, hz] = home[i];
      const wobble = Math.sin(0.05 * k + i) * 1.5;
      const x = hx + drift + wobble + (rand() - 0.5) * 0.4;
      const y = hy + drift - wobble + (rand() - 0.5) * 0.4;
      const z = hz + 0.5 * drift + (rand() - 0.5) * 0.4;
      const mode = i === leader ? (gathering ? 3 : 0) : gathering ? 1 + (i % 4) : 0;
      const parent = i === leader ? -1 : (i * 7 + 3) % robots === i ? leader : (i * 7 + 3) % robots;
      lines.push(`${k},${k.toFixed(3)},${i},${i === leader ? 1 : 0},${x.toFixed(6)},${y.toFixed(6)},${z.toFixed(6)},0,0.6,0.6,0.3,0.9,20,${gathering},${mode},1,${parent},1`);
    }
  }
  writeFileSync(join(dir, 'trajectory.csv'), `${lines.join('\n')}\n`);
  writeFileSync(join(dir, 'scenario.yaml'), SCENARIO);
  writeFileSync(join(dir, 'summary.json'), JSON.stringify({
    scenario: 'synthetic-swarm', seed: 1, success: false, end_reason: 'time_limit', collisions: 0, steps,
    time_to_goal_s: null, min_clearance_m: 20.0,
  }, null, 2));
  return dir;
}

if (import.meta.url === pathToFileURL(process.argv[1] ?? '').href) {
  const [dir, robots, steps] = process.argv.slice(2);
  if (!dir) {
    console.error('usage: node tests/browser/synth_run.mjs DIR [ROBOTS] [STEPS]');
    process.exit(2);
  }
  writeSyntheticRun(dir, Number(robots ?? 1000), Number(steps ?? 200));
  console.log(`wrote ${dir}`);
}
