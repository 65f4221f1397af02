// Fading trails of the last `length` frames of every robot, as one indexed
// LineSegments in a ring buffer. Vertex slot s holds every robot's position
// at the frame j with j mod length = s, and segment slot s joins slot s − 1
// to slot s, so each position is stored and transformed once although two
// segments share it. During playback a new frame rewrites one contiguous
// block of N vertices and two blocks of N index pairs (the new segment, and
// the one from the newest back to the oldest frame, which is made
// degenerate), and uploads only those, instead of rewriting N × length
// segments. The fade is computed on the GPU from each vertex's frame number
// and the current frame (a uniform), so ageing a trail costs nothing on the
// CPU. A large swarm keeps every `stride`-th frame only: the trails span the
// same time with fewer vertices, and at a few pixels per robot the corners
// are invisible.

import { BufferAttribute, BufferGeometry, DynamicDrawUsage, LineSegments, ShaderMaterial } from 'three';

/** How many frames of history a trail shows. */
export const TRAIL_FRAMES = 100;

const vertexShader = /* glsl */ `
attribute vec3 aColor;
attribute float aFrame;
uniform float uFrame;
uniform float uLength;
varying vec3 vColor;
varying float vAlpha;
void main() {
  vColor = aColor;
  float age = uFrame - aFrame;
  // aFrame < 0 marks an empty slot; a slot from the future is stale after a jump back.
  vAlpha = (aFrame < 0.0 || age < 0.0) ? 0.0 : clamp(1.0 - age / uLength, 0.0, 1.0);
  gl_Position = projectionMatrix * modelViewMatrix * vec4(position, 1.0);
}`;

const fragmentShader = /* glsl */ `
uniform float uOpacity;
varying vec3 vColor;
varying float vAlpha;
void main() {
  if (vAlpha <= 0.0) discard;
  gl_FragColor = vec4(vColor, vAlpha * uOpacity);
}`;

export class TrailLayer {
  /**
   * @param {object} replay decoded replay (positions per frame)
   * @param {Float32Array} robotColors sRGB r, g, b in 0..1 per robot
   * @param {number} length frames a trail spans
   * @param {number} stride keep every stride-th frame
   */
  constructor(replay, robotColors, length, stride = 1) {
    this.replay = replay;
    const n = (this.n = replay.robotCount);
    this.stride = Math.max(1, Math.floor(stride));
    // Ring slots, each holding one kept frame ("tick" = frame / stride).
    this.length = Math.max(2, Math.min(Math.ceil(length / this.stride), Math.ceil(replay.frameCount / this.stride)));
    const vertices = this.length * n;
    this.position = new BufferAttribute(new Float32Array(vertices * 3), 3).setUsage(DynamicDrawUsage);
    this.frame = new BufferAttribute(new Float32Array(vertices).fill(-1), 1).setUsage(DynamicDrawUsage);
    this.index = new BufferAttribute(new Uint32Array(vertices * 2), 1).setUsage(DynamicDrawUsage);
    const colors = new Float32Array(vertices * 3);
    for (let v = 0; v < vertices; v++) colors.set(robotColors.subarray(3 * (v % n), 3 * (v % n) + 3), 3 * v);
    const geometry = new BufferGeometry()
      .setAttribute('position', this.position)
      .setAttribute('aFrame', this.frame)
      .setAttribute('aColor', new BufferAttribute(colors, 3))
      .setIndex(this.index);
    this.material = new ShaderMaterial({
      vertexShader,
      fragmentShader,
      uniforms: { uFrame: { value: 0 }, uLength: { value: this.length * this.stride }, uOpacity: { value: 0.8 } },
      transparent: true,
      depthWrite: false,
    });
    this.object = new LineSegments(geometry, this.material);
    this.object.frustumCulled = false;
    this.shown = -1;
    // Several frames may be set between two renders, so upload ranges must
    // accumulate until three.js uploads them; and once a rebuild has asked
    // for a whole buffer, later ranges must not shrink that to a part.
    this.wholePending = new Set();
    for (const a of [this.position, this.frame, this.index]) a.onUpload(() => this.wholePending.delete(a));
  }

  get visible() {
    return this.object.visible;
  }

  set visible(on) {
    // Hidden trails are not kept up to date (uploads would queue up unused):
    // showing them again rebuilds them at the next frame.
    if (on && !this.object.visible) this.shown = -1;
    this.object.visible = on;
  }

  /** Makes the trails end at frame `k` (at the last kept frame at or before it). */
  setFrame(frame) {
    this.material.uniforms.uFrame.value = frame;
    const k = Math.floor(frame / this.stride);
    if (k === this.shown || !this.object.visible) return;
    if (this.shown >= 0 && k > this.shown && k - this.shown < this.length) {
      for (let j = this.shown + 1; j <= k; j++) {
        this.#writeVertices(j, true);
        this.#writeSegments(j, true, true); // frame j − 1 → j
        this.#writeSegments(j + 1, false, true); // newest → oldest: not a trail
      }
    } else {
      // A jump (scrubbing, or backwards): rebuild every slot, uploading whole buffers.
      const oldest = Math.max(0, k - this.length + 1);
      this.frame.array.fill(-1);
      for (let j = oldest; j <= k; j++) this.#writeVertices(j, false);
      for (let j = k + 1; j <= k + this.length; j++) this.#writeSegments(j, j - this.length > oldest, false);
      this.#upload(this.position, -1);
      this.#upload(this.frame, -1);
      this.#upload(this.index, -1);
    }
    this.shown = k;
  }

  /** Every robot's position at tick j (frame j · stride) into vertex slot j mod length. */
  #writeVertices(j, partial) {
    const { n } = this;
    const from = j * this.stride * n * 3;
    const base = (j % this.length) * n;
    const src = this.replay.positions, dst = this.position.array;
    for (let v = 0; v < n * 3; v++) dst[base * 3 + v] = src[from + v];
    this.frame.array.fill(j * this.stride, base, base + n);
    if (partial) {
      this.#upload(this.position, base * 3, n * 3);
      this.#upload(this.frame, base, n);
    }
  }

  /** Segment slot j mod length: joined to the slot before it when `joined`, else degenerate. */
  #writeSegments(j, joined, partial) {
    const { n, length } = this;
    const slot = j % length;
    const prev = (slot + length - 1) % length;
    const index = this.index.array;
    for (let i = 0; i < n; i++) {
      index[2 * (slot * n + i)] = (joined ? prev : slot) * n + i;
      index[2 * (slot * n + i) + 1] = slot * n + i;
    }
    if (partial) this.#upload(this.index, 2 * slot * n, 2 * n);
  }

  /** Queues `count` elements from `start` of `attribute` for upload, or all of it when start < 0. */
  #upload(attribute, start, count) {
    if (start < 0) {
      attribute.clearUpdateRanges();
      this.wholePending.add(attribute);
    } else if (!this.wholePending.has(attribute)) {
      attribute.addUpdateRange(start, count);
    }
    attribute.needsUpdate = true;
  }
}
