// Fixed-radius pair search on a uniform grid. Neighbour links are recomputed
// every rendered frame from interpolated positions, so the search must be
// O(N·k) (k neighbours per robot) rather than O(N²), and must allocate
// nothing: the grid's cell lists are preallocated linked lists in typed
// arrays (head per cell, next per point), rebuilt in one pass per call.

const MAX_CELLS = 1 << 16;

export class PairGrid {
  /** @param {number} capacity the most points one search will see */
  constructor(capacity) {
    this.head = new Int32Array(MAX_CELLS);
    this.next = new Int32Array(capacity);
    this.cell = new Int32Array(capacity * 3); // each point's (cx, cy, cz)
    this.truncated = false;
  }

  #dims = [1, 1, 1];

  /**
   * Writes a segment (6 floats) into `out` for every pair of the first `n`
   * points of `p` (xyz triples) closer than `range`, at most `maxSegments`;
   * returns the count and sets `truncated` when the cap cut the list short.
   */
  pairs(p, n, range, out, maxSegments) {
    this.truncated = false;
    if (n < 2 || !(range > 0) || maxSegments <= 0) return 0;
    const dims = this.#build(p, n, range);
    const r2 = range * range;
    const { head, next, cell } = this;
    let count = 0;
    for (let i = 0; i < n; i++) {
      const cx = cell[3 * i], cy = cell[3 * i + 1], cz = cell[3 * i + 2];
      const xi = p[3 * i], yi = p[3 * i + 1], zi = p[3 * i + 2];
      // Cells are at least `range` wide, so every partner is in the 3×3×3 block.
      for (let z = Math.max(cz - 1, 0); z <= Math.min(cz + 1, dims[2] - 1); z++) {
        for (let y = Math.max(cy - 1, 0); y <= Math.min(cy + 1, dims[1] - 1); y++) {
          for (let x = Math.max(cx - 1, 0); x <= Math.min(cx + 1, dims[0] - 1); x++) {
            for (let j = head[(z * dims[1] + y) * dims[0] + x]; j >= 0; j = next[j]) {
              if (j <= i) continue; // each pair once
              const dx = p[3 * j] - xi, dy = p[3 * j + 1] - yi, dz = p[3 * j + 2] - zi;
              if (dx * dx + dy * dy + dz * dz >= r2) continue;
              if (count === maxSegments) {
                this.truncated = true;
                return count;
              }
              const o = count * 6;
              out[o] = xi; out[o + 1] = yi; out[o + 2] = zi;
              out[o + 3] = p[3 * j]; out[o + 4] = p[3 * j + 1]; out[o + 5] = p[3 * j + 2];
              count++;
            }
          }
        }
      }
    }
    return count;
  }

  /** Bins the points; returns the grid's cell counts per axis (reused array). */
  #build(p, n, range) {
    let minX = Infinity, minY = Infinity, minZ = Infinity, maxX = -Infinity, maxY = -Infinity, maxZ = -Infinity;
    for (let i = 0; i < n; i++) {
      const x = p[3 * i], y = p[3 * i + 1], z = p[3 * i + 2];
      if (x < minX) minX = x; if (x > maxX) maxX = x;
      if (y < minY) minY = y; if (y > maxY) maxY = y;
      if (z < minZ) minZ = z; if (z > maxZ) maxZ = z;
    }
    // A spread-out swarm with a short range would need more cells than the
    // table holds: widen the cells until it fits (still correct, a bit slower).
    let size = range;
    const dims = this.#dims;
    for (;;) {
      dims[0] = Math.floor((maxX - minX) / size) + 1;
      dims[1] = Math.floor((maxY - minY) / size) + 1;
      dims[2] = Math.floor((maxZ - minZ) / size) + 1;
      if (dims[0] * dims[1] * dims[2] <= MAX_CELLS) break;
      size *= 1.5;
    }
    this.head.fill(-1, 0, dims[0] * dims[1] * dims[2]);
    for (let i = 0; i < n; i++) {
      const cx = Math.min(Math.floor((p[3 * i] - minX) / size), dims[0] - 1);
      const cy = Math.min(Math.floor((p[3 * i + 1] - minY) / size), dims[1] - 1);
      const cz = Math.min(Math.floor((p[3 * i + 2] - minZ) / size), dims[2] - 1);
      this.cell[3 * i] = cx; this.cell[3 * i + 1] = cy; this.cell[3 * i + 2] = cz;
      const c = (cz * dims[1] + cy) * dims[0] + cx;
      this.next[i] = this.head[c];
      this.head[c] = i;
    }
    return dims;
  }
}
