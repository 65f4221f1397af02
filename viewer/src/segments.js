// One LineSegments object whose vertex buffer is preallocated for the most
// segments the layer can show and rewritten in place: links, the BFS tree and
// the connection graph change every frame, and a new geometry per frame would
// churn both the JS heap and GPU buffers.

import { BufferAttribute, BufferGeometry, DynamicDrawUsage, LineBasicMaterial, LineSegments } from 'three';

export class SegmentLayer {
  /**
   * @param {number} maxSegments capacity of the buffer
   * @param {number} color sRGB hex
   * @param {number} opacity 0..1
   */
  constructor(maxSegments, color, opacity) {
    this.maxSegments = Math.max(1, maxSegments);
    this.positions = new Float32Array(this.maxSegments * 6);
    this.count = 0;
    this.attribute = new BufferAttribute(this.positions, 3).setUsage(DynamicDrawUsage);
    const geometry = new BufferGeometry().setAttribute('position', this.attribute);
    geometry.setDrawRange(0, 0);
    const material = new LineBasicMaterial({ color, transparent: opacity < 1, opacity, depthWrite: false });
    this.object = new LineSegments(geometry, material);
    // The segments move every frame; a bounding sphere computed once would cull them wrongly.
    this.object.frustumCulled = false;
    this.object.visible = false;
  }

  get visible() {
    return this.object.visible;
  }

  set visible(on) {
    this.object.visible = on;
  }

  /** Shows the first `count` segments written into `positions`, uploading only those. */
  commit(count) {
    this.count = count;
    this.object.geometry.setDrawRange(0, count * 2);
    this.attribute.clearUpdateRanges();
    if (count > 0) {
      this.attribute.addUpdateRange(0, count * 6);
      this.attribute.needsUpdate = true;
    }
  }
}

/** Writes robot→parent segments for frame `k` into `layer`; returns the count. */
export function writeTree(layer, current, parents, k, n) {
  const out = layer.positions;
  let count = 0;
  for (let i = 0; i < n; i++) {
    const p = parents[k * n + i];
    if (p < 0 || p >= n || p === i) continue;
    const o = count * 6;
    out[o] = current[3 * i]; out[o + 1] = current[3 * i + 1]; out[o + 2] = current[3 * i + 2];
    out[o + 3] = current[3 * p]; out[o + 4] = current[3 * p + 1]; out[o + 5] = current[3 * p + 2];
    count++;
  }
  return count;
}
