// Static scenery: obstacles, the goal, the ground grid, and the bounds that
// frame the cameras. Built once; nothing here changes during playback.

import {
  BoxGeometry, CylinderGeometry, DoubleSide, EdgesGeometry, ExtrudeGeometry, GridHelper, Group, LineBasicMaterial,
  LineLoop, LineSegments, BufferGeometry, Float32BufferAttribute, Mesh, MeshLambertMaterial, MeshBasicMaterial,
  PlaneGeometry, Quaternion, RingGeometry, Shape, ShapeGeometry, SphereGeometry, Vector3,
} from 'three';
import { GOAL, GRID, LIGHT, OBSTACLE } from './palette.js';

const solid = () => new MeshLambertMaterial({ color: OBSTACLE, transparent: true, opacity: 0.5, depthWrite: false });
const flat = () => new MeshBasicMaterial({ color: OBSTACLE, transparent: true, opacity: 0.55, side: DoubleSide, depthWrite: false });
const outline = () => new LineBasicMaterial({ color: 0xc4ccd8 });

/** Bounds of the run and everything drawn with it: { min: [x,y,z], max: [x,y,z] }. */
export function sceneBounds(replay) {
  const min = [...replay.bounds.min];
  const max = [...replay.bounds.max];
  const grow = (x, y, z, r) => {
    const p = [x, y, z];
    for (let d = 0; d < 3; d++) {
      min[d] = Math.min(min[d], p[d] - r);
      max[d] = Math.max(max[d], p[d] + r);
    }
  };
  const o = replay.obstacles;
  for (const [x, y, z, r] of o.spheres ?? []) grow(x, y, z, r);
  for (const [x0, y0, z0, x1, y1, z1] of o.boxes ?? []) { grow(x0, y0, z0, 0); grow(x1, y1, z1, 0); }
  for (const [x, y, r] of o.circles ?? []) grow(x, y, 0, 0), grow(x - r, y - r, 0, 0), grow(x + r, y + r, 0, 0);
  for (const poly of o.polygons ?? []) for (const [x, y] of poly) grow(x, y, 0, 0);
  // Cylinders by their finite caps (none: like a circle, at z = 0); planes are
  // unbounded and span whatever the rest does.
  for (const [x, y, r, z0, z1] of o.cylinders ?? []) {
    const zs = [z0, z1].filter((z) => z !== null && Number.isFinite(z));
    for (const z of zs.length ? zs : [0]) grow(x - r, y - r, z, 0), grow(x + r, y + r, z, 0);
  }
  if (replay.goal) grow(...replay.goal, replay.goalTolerance ?? 0);
  if (replay.light) grow(...replay.light, 0);
  if (replay.dims === 2) min[2] = max[2] = 0; // flat shapes must not give a 2D run a height
  return { min, max };
}

/** Extent: the diagonal of the bounds (at least 1 m, so a parked swarm still frames). */
export function extentOf(bounds) {
  return Math.max(1, Math.hypot(...bounds.max.map((v, d) => v - bounds.min[d])));
}

function shapeOf(vertices) {
  const s = new Shape();
  vertices.forEach(([x, y], i) => (i === 0 ? s.moveTo(x, y) : s.lineTo(x, y)));
  s.closePath();
  return s;
}

function circleShape(x, y, r) {
  const s = new Shape();
  s.absarc(x, y, r, 0, 2 * Math.PI, false);
  return s;
}

/**
 * A 2D obstacle (circle or polygon). A 2D run shows it flat with an outline;
 * in a 3D run it is a prism over the run's height, since 2D shapes are
 * vertical walls of unbounded height to the simulator.
 */
function planarObstacle(shape, outlinePoints, replay, bounds) {
  const g = new Group();
  if (replay.dims === 2) {
    const fill = new Mesh(new ShapeGeometry(shape, 32), flat());
    fill.position.z = -0.002 * extentOf(bounds);
    g.add(fill);
    const pts = new Float32Array(outlinePoints.flatMap(([x, y]) => [x, y, 0]));
    g.add(new LineLoop(new BufferGeometry().setAttribute('position', new Float32BufferAttribute(pts, 3)), outline()));
  } else {
    const height = Math.max(bounds.max[2] - bounds.min[2], 1);
    const prism = new Mesh(new ExtrudeGeometry(shape, { depth: height, bevelEnabled: false, curveSegments: 32 }), solid());
    prism.position.z = bounds.min[2];
    g.add(prism);
  }
  return g;
}

function circlePoints(x, y, r, n = 64) {
  return Array.from({ length: n }, (_, k) => [x + r * Math.cos((2 * Math.PI * k) / n), y + r * Math.sin((2 * Math.PI * k) / n)]);
}

/**
 * A vertical cylinder [x, y, r, z_min, z_max] (null: no cap). A 2D run shows
 * it as a circle; in 3D an absent cap ends at the bounds.
 */
function cylinderObstacle([x, y, r, zMin, zMax], replay, bounds) {
  if (replay.dims === 2) return planarObstacle(circleShape(x, y, r), circlePoints(x, y, r), replay, bounds);
  const z0 = zMin ?? Math.min(bounds.min[2], zMax ?? bounds.min[2]);
  const z1 = zMax ?? Math.max(bounds.max[2], z0 + 1);
  const geometry = new CylinderGeometry(r, r, Math.max(z1 - z0, 1e-6), 48);
  const m = new Mesh(geometry, solid());
  m.rotation.x = Math.PI / 2; // three's cylinder axis is y
  m.position.set(x, y, (z0 + z1) / 2);
  return m;
}

/**
 * A wall [point, unit outward normal] (solid behind it), drawn around the
 * bounds' centre: in a 2D run as its trace on z = 0, in 3D as a translucent
 * square twice the scene's extent.
 */
function planeObstacle([px, py, pz, nx, ny, nz], replay, bounds) {
  const size = 2 * extentOf(bounds);
  const c = bounds.min.map((v, d) => (v + bounds.max[d]) / 2);
  const n = new Vector3(nx, ny, nz).normalize();
  const h = (c[0] - px) * n.x + (c[1] - py) * n.y + (c[2] - pz) * n.z;
  const foot = new Vector3(c[0] - h * n.x, c[1] - h * n.y, c[2] - h * n.z);
  if (replay.dims === 2) {
    const t = Math.hypot(n.x, n.y);
    if (t < 1e-9) return new Group(); // a floor or ceiling: nothing to draw in the plane
    const dx = (-n.y / t) * size / 2, dy = (n.x / t) * size / 2;
    const pts = new Float32Array([foot.x - dx, foot.y - dy, 0, foot.x + dx, foot.y + dy, 0]);
    return new LineSegments(new BufferGeometry().setAttribute('position', new Float32BufferAttribute(pts, 3)), outline());
  }
  const m = new Mesh(new PlaneGeometry(size, size), flat());
  m.quaternion.copy(new Quaternion().setFromUnitVectors(new Vector3(0, 0, 1), n));
  m.position.copy(foot);
  return m;
}

/** Every obstacle of the scenario as one group. */
export function obstacleGroup(replay, bounds) {
  const g = new Group();
  const o = replay.obstacles;
  for (const [x, y, z, r] of o.spheres ?? []) {
    const m = new Mesh(new SphereGeometry(r, 40, 24), solid());
    m.position.set(x, y, z);
    g.add(m);
  }
  for (const [x0, y0, z0, x1, y1, z1] of o.boxes ?? []) {
    const geometry = new BoxGeometry(x1 - x0, y1 - y0, z1 - z0);
    const m = new Mesh(geometry, solid());
    m.position.set((x0 + x1) / 2, (y0 + y1) / 2, (z0 + z1) / 2);
    m.add(new LineSegments(new EdgesGeometry(geometry), outline()));
    g.add(m);
  }
  for (const [x, y, r] of o.circles ?? []) g.add(planarObstacle(circleShape(x, y, r), circlePoints(x, y, r), replay, bounds));
  for (const poly of o.polygons ?? []) g.add(planarObstacle(shapeOf(poly), poly, replay, bounds));
  for (const c of o.cylinders ?? []) g.add(cylinderObstacle(c, replay, bounds));
  for (const p of o.planes ?? []) g.add(planeObstacle(p, replay, bounds));
  return g;
}

/** The goal as a translucent green ball of the goal tolerance (or a visible minimum). */
export function goalMarker(replay, minRadius) {
  if (!replay.goal) return null;
  const r = Math.max(replay.goalTolerance ?? 0, minRadius);
  const m = new Mesh(new SphereGeometry(r, 24, 16), new MeshBasicMaterial({ color: GOAL, transparent: true, opacity: 0.45, depthWrite: false }));
  m.position.set(...replay.goal);
  return m;
}

/**
 * A square grid under the run on the x–y plane (GridHelper draws in x–z, so
 * it is turned up) at a round spacing (10 to 100 lines across the run). It
 * spans `scale` times the run: a top view should not show its edge.
 */
export function groundGrid(bounds, scale) {
  const sx = bounds.max[0] - bounds.min[0], sy = bounds.max[1] - bounds.min[1];
  const run = Math.max(sx, sy, 1);
  const size = run * scale;
  const spacing = 10 ** Math.floor(Math.log10(run / 10 * 1.3));
  const divisions = 2 * Math.ceil(size / spacing / 2); // even, so lines fall on the snapped centre
  const grid = new GridHelper(divisions * spacing, divisions, GRID, GRID);
  grid.rotation.x = Math.PI / 2;
  // Snap the centre to the spacing so grid lines fall on round coordinates.
  const snap = (v) => Math.round(v / spacing) * spacing;
  grid.position.set(snap((bounds.min[0] + bounds.max[0]) / 2), snap((bounds.min[1] + bounds.max[1]) / 2), bounds.min[2] - 0.004 * size);
  grid.material.transparent = true;
  grid.material.opacity = 0.7;
  grid.material.depthWrite = false;
  return { object: grid, spacing };
}

/**
 * The world's light (model.json world.light, which the robots' light sensors
 * read within their range when no body is on the ray): a yellow core with a
 * halo ring, `size` m across, drawn over everything.
 */
export function lightMarker(replay, size) {
  if (!replay.light) return null;
  const g = new Group();
  const core = new Mesh(new SphereGeometry(size / 2, 24, 16), new MeshBasicMaterial({ color: LIGHT }));
  const halo = new Mesh(new RingGeometry(size * 0.75, size * 1.25, 48),
    new MeshBasicMaterial({ color: LIGHT, transparent: true, opacity: 0.35, side: DoubleSide, depthWrite: false }));
  g.add(core, halo);
  g.position.set(...replay.light);
  g.name = 'light';
  return g;
}
