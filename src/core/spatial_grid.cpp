#include "flocksim/spatial_grid.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace flocksim {

namespace {

// A query's runs (one per non-empty visited cell) are sorted into one ascending
// list: by insertion up to this many indices (a swarm's query), else std::sort.
constexpr std::size_t kInsertionSortMax = 48;

}  // namespace

std::uint64_t SpatialGrid::key_of(long long cx, long long cy, long long cz) const {
  // Chained splitmix64 rounds: every input bit affects every output bit, so
  // neighbouring cells do not cluster. Collisions only cost time, since query
  // re-checks the true distance and removes duplicates.
  std::uint64_t h = mix64(static_cast<std::uint64_t>(cx));
  h = mix64(h ^ static_cast<std::uint64_t>(cy));
  h = mix64(h ^ static_cast<std::uint64_t>(cz));
  return h;
}

const SpatialGrid::Slot* SpatialGrid::find_slot(std::uint64_t key) const {
  // Keys are already mixed, so their low bits index the table directly.
  const std::size_t mask = slots_.size() - 1;
  for (std::size_t s = static_cast<std::size_t>(key) & mask;; s = (s + 1) & mask) {
    const Slot& slot = slots_[s];
    if (slot.end == 0) return nullptr;
    if (slot.key == key) return &slot;
  }
}

void SpatialGrid::build(const std::vector<Vec3>& points, double cell_size, const PeriodicBox* box) {
  if (!std::isfinite(cell_size) || !(cell_size > 0.0)) {
    throw std::invalid_argument("SpatialGrid::build: cell_size must be finite and > 0");
  }
  points_ = &points;
  periodic_ = box != nullptr;
  if (periodic_) box_ = *box;
  for (int k = 0; k < 3; ++k) {
    if (periodic_ && box_.periodic(k)) {
      // Whole cells tile the period, each at least cell_size wide.
      cells_[k] = std::max(1LL, static_cast<long long>(std::min(1e9, std::floor(box_.size[k] / cell_size))));
      edge_[k] = box_.size[k] / static_cast<double>(cells_[k]);
    } else {
      cells_[k] = 0;
      edge_[k] = cell_size;
    }
  }
  const std::size_t n = points.size();
  entries_.resize(n);
  cell_start_.clear();
  slots_.clear();
  if (n == 0) return;

  point_cells_.resize(3 * n);
  for (int k = 0; k < 3; ++k) {
    lo_[k] = std::numeric_limits<long long>::max();
    hi_[k] = std::numeric_limits<long long>::min();
  }
  for (std::size_t i = 0; i < n; ++i) {
    for (int k = 0; k < 3; ++k) {
      const long long c = wrap_coord(raw_coord(points[i][k], k), k);
      point_cells_[3 * i + static_cast<std::size_t>(k)] = c;
      lo_[k] = std::min(lo_[k], c);
      hi_[k] = std::max(hi_[k], c);
    }
  }
  // Counted in double: a far-flung (or non-finite) point makes the box huge.
  const double volume = (static_cast<double>(hi_[0] - lo_[0]) + 1.0) * (static_cast<double>(hi_[1] - lo_[1]) + 1.0) *
                        (static_cast<double>(hi_[2] - lo_[2]) + 1.0);
  dense_ = volume <= 2.0 * static_cast<double>(n) + 64.0;

  if (dense_) {
    // Counting sort by cell; stable, so every cell lists its points ascending.
    const long long ey = hi_[1] - lo_[1] + 1, ez = hi_[2] - lo_[2] + 1;
    auto cell_of = [&](std::size_t i) {
      const long long* c = &point_cells_[3 * i];
      return static_cast<std::size_t>(((c[0] - lo_[0]) * ey + (c[1] - lo_[1])) * ez + (c[2] - lo_[2]));
    };
    cell_start_.assign(static_cast<std::size_t>(volume) + 1, 0);
    for (std::size_t i = 0; i < n; ++i) ++cell_start_[cell_of(i) + 1];
    for (std::size_t c = 1; c < cell_start_.size(); ++c) cell_start_[c] += cell_start_[c - 1];
    // cell_start_[c] is advanced past each placed point, then shifted back.
    for (std::size_t i = 0; i < n; ++i)
      entries_[static_cast<std::size_t>(cell_start_[cell_of(i)]++)] = static_cast<int>(i);
    for (std::size_t c = cell_start_.size() - 1; c > 0; --c) cell_start_[c] = cell_start_[c - 1];
    cell_start_[0] = 0;
    return;
  }

  // Sparse: entries sorted by (cell key, index), each occupied cell one slot.
  point_keys_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const long long* c = &point_cells_[3 * i];
    point_keys_[i] = key_of(c[0], c[1], c[2]);
  }
  std::vector<int>& order = cell_start_;  // borrowed as scratch; the dense table is unused here
  order.resize(n);
  for (std::size_t i = 0; i < n; ++i) order[i] = static_cast<int>(i);
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    const std::uint64_t ka = point_keys_[static_cast<std::size_t>(a)], kb = point_keys_[static_cast<std::size_t>(b)];
    return ka != kb ? ka < kb : a < b;
  });
  std::size_t occupied = 0;
  for (std::size_t e = 0; e < n; ++e) {
    const int i = order[e];
    entries_[e] = i;
    if (e == 0 || point_keys_[static_cast<std::size_t>(i)] != point_keys_[static_cast<std::size_t>(order[e - 1])])
      ++occupied;
  }
  std::size_t capacity = 16;
  while (capacity < 2 * occupied) capacity *= 2;
  slots_.assign(capacity, Slot{});
  for (std::size_t e = 0; e < n;) {
    const std::uint64_t key = point_keys_[static_cast<std::size_t>(order[e])];
    std::size_t end = e + 1;
    while (end < n && point_keys_[static_cast<std::size_t>(order[end])] == key) ++end;
    std::size_t s = static_cast<std::size_t>(key) & (capacity - 1);
    while (slots_[s].end != 0) s = (s + 1) & (capacity - 1);
    slots_[s] = Slot{key, static_cast<int>(e), static_cast<int>(end)};
    e = end;
  }
  cell_start_.clear();
}

void SpatialGrid::query(const Vec3& p, double radius, std::vector<int>& out) const { query(p, radius, out, nullptr); }

bool SpatialGrid::order_by_bits(int* v, Vec3* d, std::size_t count) const {
  // The hits, distinct indices in a dense grid, become bits of a bitmap over
  // the points, read back in ascending order: O(hits + words) with one
  // data-dependent branch per word, where sorting by insertion mispredicts the
  // end of every element's shift (a third of a Vicsek run's query). A second
  // level, one bit per word of the map, is read first, so only words holding a
  // hit are visited: a swarm's indices carry no spatial order, so a query's
  // few dozen hits spread over much of the map (the ARGoS 10⁴ workload: about
  // a hundred empty words a query, 12 % of its run, before the second level).
  // Chosen only while the second level's words spanned are few against the
  // hits; each word read is zeroed, so both maps are clean for the next query.
  if (count > kBitsHitsMax) return false;
  int lo = v[0], hi = v[0];
  for (std::size_t i = 1; i < count; ++i) {
    lo = std::min(lo, v[i]);
    hi = std::max(hi, v[i]);
  }
  // An index j is bit j % 64 of word j / 64; word w is bit w % 64 of the second level's word w / 64.
  constexpr int kWord = 6, kBlock = 2 * kWord;  // log2 of the indices a word and a second-level word cover
  const std::size_t s_lo = static_cast<std::size_t>(lo) >> kBlock, s_hi = static_cast<std::size_t>(hi) >> kBlock;
  if (s_hi - s_lo + 1 > 4 * count + 8) return false;
  thread_local std::vector<std::uint64_t> bits, words;  // the map, and its words' map
  thread_local std::vector<std::uint8_t> slot;           // a hit's place in v, by index
  const std::size_t n = points_->size();
  if (bits.size() < (n >> kWord) + 1) bits.resize((n >> kWord) + 1, 0);
  if (words.size() < (n >> kBlock) + 1) words.resize((n >> kBlock) + 1, 0);
  if (slot.size() < n) slot.resize(n);
  std::uint64_t* const b = bits.data();
  std::uint64_t* const top = words.data();
  std::uint8_t* const at = slot.data();
  for (std::size_t i = 0; i < count; ++i) {
    const auto j = static_cast<std::size_t>(v[i]);
    b[j >> kWord] |= std::uint64_t{1} << (j & 63);
    top[j >> kBlock] |= std::uint64_t{1} << ((j >> kWord) & 63);
    at[j] = static_cast<std::uint8_t>(i);
  }
  Vec3 moved[kBitsHitsMax];
  if (d) std::copy(d, d + count, moved);
  std::size_t w = 0;
  for (std::size_t s = s_lo; s <= s_hi; ++s) {
    std::uint64_t t = top[s];
    top[s] = 0;
    while (t != 0) {
      const std::size_t word = (s << kWord) + static_cast<std::size_t>(std::countr_zero(t));
      t &= t - 1;
      std::uint64_t m = b[word];
      b[word] = 0;
      while (m != 0) {
        const std::size_t j = (word << kWord) + static_cast<std::size_t>(std::countr_zero(m));
        m &= m - 1;
        v[w] = static_cast<int>(j);
        if (d) d[w] = moved[at[j]];
        ++w;
      }
    }
  }
  return true;
}

void SpatialGrid::query(const Vec3& p, double radius, std::vector<int>& out, std::vector<Vec3>* offsets) const {
  const std::size_t first = out.size();
  if (offsets) offsets->resize(first);
  if (points_ == nullptr || entries_.empty() || !(radius > 0.0) || !is_finite(p)) return;

  // Positions are read from the caller's vector, not copied at build: a caller
  // may move points between build and query (Simulation::resolve_contacts does),
  // and the distance test is on where they are now.
  const std::vector<Vec3>& points = *points_;
  auto accept = [&](int j) {
    const Vec3& q = points[static_cast<std::size_t>(j)];
    const Vec3 d = periodic_ ? box_.offset(p, q) : Vec3(q - p);
    if (d.norm() < radius) {
      out.push_back(j);
      if (offsets) offsets->push_back(d);
    }
  };

  // The padding covers rounding in p ± radius, so a point whose computed
  // distance is just below radius is never in a cell outside the visited range.
  const double reach = radius + 8.0 * std::numeric_limits<double>::epsilon() * (radius + p.cwiseAbs().maxCoeff());
  long long lo[3], hi[3];
  for (int k = 0; k < 3; ++k) {
    lo[k] = raw_coord(p[k] - reach, k);
    hi[k] = raw_coord(p[k] + reach, k);
    // A range covering a whole period visits each of its cells once.
    if (cells_[k] > 0 && hi[k] - lo[k] + 1 >= cells_[k]) {
      lo[k] = 0;
      hi[k] = cells_[k] - 1;
    }
  }
  // Counted in double: a huge radius would overflow an integer product.
  const double cells = (static_cast<double>(hi[0] - lo[0]) + 1.0) * (static_cast<double>(hi[1] - lo[1]) + 1.0) *
                       (static_cast<double>(hi[2] - lo[2]) + 1.0);

  if (cells > static_cast<double>(entries_.size())) {
    // Visiting more cells than there are points is slower than a plain scan,
    // and the scan already yields ascending indices.
    for (int j = 0, n = static_cast<int>(points.size()); j < n; ++j) accept(j);
    return;
  }

  // The occupied cell coordinates (wrapped) each axis visits; a periodic range
  // shorter than the period never meets the same cell twice. The choice of scan
  // above is made on the unclipped range, as it always was: with points moved
  // since the build the scan and the cells can differ, and that must not change.
  // A few cells per axis (every swarm query) live on the stack: no thread_local
  // lookup per query.
  constexpr long long kStackCells = 16;
  long long axis_buf[3][kStackCells];
  // Per visited cell, the period multiple s its points' minimum image subtracts
  // (see visit below): w − c over the period for the raw coordinate c wrapped
  // to w; NaN past one period, which sends those points to the exact test.
  double shift_buf[3][kStackCells];
  thread_local std::vector<long long> axis_heap[3];
  thread_local std::vector<double> shift_heap[3];
  const long long* axis[3];
  const double* shift[3];
  std::size_t axis_n[3];
  for (int k = 0; k < 3; ++k) {
    if (cells_[k] == 0) {
      // An open axis: cells beyond the occupied box hold nothing.
      lo[k] = std::max(lo[k], lo_[k]);
      hi[k] = std::min(hi[k], hi_[k]);
    }
    const bool small = hi[k] - lo[k] + 1 <= kStackCells;
    long long* ax = small ? axis_buf[k] : nullptr;
    double* sh = small ? shift_buf[k] : nullptr;
    if (!small) {
      axis_heap[k].clear();
      shift_heap[k].clear();
    }
    std::size_t count = 0;
    const bool wraps = periodic_ && box_.periodic(k);
    for (long long c = lo[k]; c <= hi[k]; ++c) {
      const long long w = wrap_coord(c, k);
      if (w < lo_[k] || w > hi_[k]) continue;
      const long long m = wraps ? (w - c) / cells_[k] : 0;
      const double sm = m >= -1 && m <= 1 ? static_cast<double>(m) : std::numeric_limits<double>::quiet_NaN();
      if (small) {
        ax[count] = w;
        sh[count] = sm;
      } else {
        axis_heap[k].push_back(w);
        shift_heap[k].push_back(sm);
      }
      ++count;
    }
    if (count == 0) return;
    axis[k] = small ? ax : axis_heap[k].data();
    shift[k] = small ? sh : shift_heap[k].data();
    axis_n[k] = count;
  }

  // Points are appended cell by cell (each cell ascending) and the runs are
  // sorted at the end: a few dozen indices sort faster by insertion than they
  // merge run by run.
  const bool wrap0 = periodic_ && box_.periodic(0), wrap1 = periodic_ && box_.periodic(1),
             wrap2 = periodic_ && box_.periodic(2);
  const double limit0 = 0.4 * box_.size[0], limit1 = 0.4 * box_.size[1], limit2 = 0.4 * box_.size[2];
  // The visited cells' entry ranges first, then one pass over their points
  // written through raw pointers into room made once (no push_back, whose
  // possible reallocation would make every captured value be reloaded per point).
  struct Cell {
    int begin, end;
    double l0, l1, l2;  // L·s per axis, −0 at s = 0 (see below)
  };
  constexpr std::size_t kStackVisited = 64;
  Cell cell_buf[kStackVisited];
  thread_local std::vector<Cell> cell_heap;
  const std::size_t visited_max = axis_n[0] * axis_n[1] * axis_n[2];
  Cell* cells_visited = cell_buf;
  if (visited_max > kStackVisited) {
    cell_heap.resize(visited_max);
    cells_visited = cell_heap.data();
  }
  std::size_t visited = 0, total = 0;
  auto add = [&](int begin, int end, double s0, double s1, double s2) {
    if (end <= begin) return;
    const auto times_period = [&](int k, double shift_k) { return shift_k == 0.0 ? -0.0 : box_.size[k] * shift_k; };
    cells_visited[visited++] = Cell{begin, end, times_period(0, s0), times_period(1, s1), times_period(2, s2)};
    total += static_cast<std::size_t>(end - begin);
  };
  if (dense_) {
    const long long ey = hi_[1] - lo_[1] + 1, ez = hi_[2] - lo_[2] + 1;
    for (std::size_t a = 0; a < axis_n[0]; ++a)
      for (std::size_t b = 0; b < axis_n[1]; ++b) {
        const long long row = ((axis[0][a] - lo_[0]) * ey + (axis[1][b] - lo_[1])) * ez - lo_[2];
        for (std::size_t c = 0; c < axis_n[2]; ++c) {
          const std::size_t cell = static_cast<std::size_t>(row + axis[2][c]);
          add(cell_start_[cell], cell_start_[cell + 1], shift[0][a], shift[1][b], shift[2][c]);
        }
      }
  } else {
    for (std::size_t a = 0; a < axis_n[0]; ++a)
      for (std::size_t b = 0; b < axis_n[1]; ++b)
        for (std::size_t c = 0; c < axis_n[2]; ++c)
          if (const Slot* slot = find_slot(key_of(axis[0][a], axis[1][b], axis[2][c])))
            add(slot->begin, slot->end, shift[0][a], shift[1][b], shift[2][c]);
  }
  if (total == 0) return;
  out.resize(first + total);
  if (offsets) offsets->resize(first + total);
  int* const out_j = out.data() + first;
  Vec3* const out_d = offsets ? offsets->data() + first : nullptr;
  const int* const entries = entries_.data();
  const Vec3* const pts = points.data();
  std::size_t found = 0, runs = 0;
  const double px = p[0], py = p[1], pz = p[2];
  for (std::size_t v = 0; v < visited; ++v) {
    const Cell cell = cells_visited[v];
    const std::size_t run = found;
    // PeriodicBox::offset without its division and rounding per axis. A point
    // of a cell visited at shift s (its image near p is s periods away) has
    // round((q − p) / L) = s as long as the shifted component is within 0.4 L
    // (rounding moves the quotient by far less than the 0.1 to spare), and
    // then offset's own arithmetic is d − L·s, or d − L·(±0) at s = 0, which
    // is d − (−0) bit for bit (−0 becomes +0 either way): the same bits. A
    // point farther out (moved since the build, or a p far outside the box)
    // takes the exact offset.
    // Scalars, not a Vec3 patched per component (its partial stores stalled
    // the wide reload of the norm), and a branch-free append: about a third of
    // the candidates pass, at random. sqrt((x² + y²) + z²) is Eigen's norm()
    // of a Vec3 operation for operation.
    for (int e = cell.begin; e < cell.end; ++e) {
      const int j = entries[e];
      const Vec3& q = pts[j];
      double dx = q[0] - px, dy = q[1] - py, dz = q[2] - pz;
      if (wrap0) dx -= cell.l0;
      if (wrap1) dy -= cell.l1;
      if (wrap2) dz -= cell.l2;
      if ((wrap0 && !(std::abs(dx) <= limit0)) || (wrap1 && !(std::abs(dy) <= limit1)) ||
          (wrap2 && !(std::abs(dz) <= limit2))) [[unlikely]] {
        const Vec3 d = box_.offset(p, q);
        dx = d[0];
        dy = d[1];
        dz = d[2];
      }
      const double dist = std::sqrt((dx * dx + dy * dy) + dz * dz);
      out_j[found] = j;
      if (out_d) out_d[found] = Vec3(dx, dy, dz);
      found += dist < radius ? 1 : 0;
    }
    if (found > run) ++runs;
  }
  out.resize(first + found);
  if (offsets) offsets->resize(first + found);
  if (runs > 1) {
    const auto begin = out.begin() + static_cast<std::ptrdiff_t>(first);
    if (dense_ && order_by_bits(out.data() + first, offsets ? offsets->data() + first : nullptr, found)) {
      // done: ascending, each once (a dense grid lists every point in one cell)
    } else if (out.size() - first <= kInsertionSortMax) {
      Vec3* d = offsets ? offsets->data() + first : nullptr;
      int* v = out.data() + first;
      const std::size_t count = out.size() - first;
      for (std::size_t i = 1; i < count; ++i) {
        const int key = v[i];
        std::size_t hole = i;
        if (d) {
          const Vec3 dk = d[i];
          for (; hole > 0 && v[hole - 1] > key; --hole) {
            v[hole] = v[hole - 1];
            d[hole] = d[hole - 1];
          }
          d[hole] = dk;
        } else {
          for (; hole > 0 && v[hole - 1] > key; --hole) v[hole] = v[hole - 1];
        }
        v[hole] = key;
      }
    } else if (!offsets) {
      std::sort(begin, out.end());
    } else {
      thread_local std::vector<std::pair<int, Vec3>> pairs;
      pairs.clear();
      for (std::size_t i = first; i < out.size(); ++i) pairs.emplace_back(out[i], (*offsets)[i]);
      std::sort(pairs.begin(), pairs.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
      for (std::size_t i = first; i < out.size(); ++i) {
        out[i] = pairs[i - first].first;
        (*offsets)[i] = pairs[i - first].second;
      }
    }
    // Two visited cells whose keys collide share a slot, which is then reported twice.
    if (!dense_) {
      std::size_t w = first;
      for (std::size_t i = first; i < out.size(); ++i) {
        if (i > first && out[i] == out[w - 1]) continue;
        out[w] = out[i];
        if (offsets) (*offsets)[w] = (*offsets)[i];
        ++w;
      }
      out.resize(w);
      if (offsets) offsets->resize(w);
    }
  }
}

}  // namespace flocksim
