#include "flocksim/spatial_grid.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace flocksim {

namespace {

// Cell coordinates are clamped to this magnitude so that floor(v / cell) can
// always be converted to long long and the cell loops cannot overflow.
constexpr double kMaxCellCoord = 4.0e18;

// A query's runs (one per non-empty visited cell) are merged pairwise; past
// this many runs (a radius of many cells) one sort is cheaper than the levels.
constexpr std::size_t kMaxMergedRuns = 64;

// Merges the ascending runs out[bounds[r], bounds[r + 1]) into one ascending
// range in place. Bottom-up, through a per-thread buffer: query is const and
// runs on several threads at once.
void merge_runs(std::vector<int>& out, std::vector<std::size_t>& bounds) {
  thread_local std::vector<int> buffer;
  const std::size_t first = bounds.front();
  buffer.resize(out.size() - first);
  while (bounds.size() > 2) {
    std::size_t w = 0;  // bounds rewritten in place: merged run r/2 starts at bounds[r]
    std::size_t r = 0;
    for (; r + 2 < bounds.size(); r += 2) {
      std::merge(out.begin() + static_cast<std::ptrdiff_t>(bounds[r]),
                 out.begin() + static_cast<std::ptrdiff_t>(bounds[r + 1]),
                 out.begin() + static_cast<std::ptrdiff_t>(bounds[r + 1]),
                 out.begin() + static_cast<std::ptrdiff_t>(bounds[r + 2]),
                 buffer.begin() + static_cast<std::ptrdiff_t>(bounds[r] - first));
      bounds[w++] = bounds[r];
    }
    if (r + 2 == bounds.size()) {  // an odd run left over: copied as is
      std::copy(out.begin() + static_cast<std::ptrdiff_t>(bounds[r]),
                out.begin() + static_cast<std::ptrdiff_t>(bounds[r + 1]),
                buffer.begin() + static_cast<std::ptrdiff_t>(bounds[r] - first));
      bounds[w++] = bounds[r];
    }
    bounds[w++] = bounds.back();
    bounds.resize(w);
    std::copy(buffer.begin(), buffer.end(), out.begin() + static_cast<std::ptrdiff_t>(first));
  }
}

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

long long SpatialGrid::raw_coord(double v, int axis) const {
  const double c = std::floor(v / edge_[axis]);
  if (!(c > -kMaxCellCoord)) return static_cast<long long>(-kMaxCellCoord);  // also NaN
  if (c > kMaxCellCoord) return static_cast<long long>(kMaxCellCoord);
  return static_cast<long long>(c);
}

long long SpatialGrid::wrap_coord(long long c, int axis) const {
  const long long n = cells_[axis];
  if (n == 0) return c;
  const long long m = c % n;
  return m < 0 ? m + n : m;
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

void SpatialGrid::query(const Vec3& p, double radius, std::vector<int>& out) const {
  if (points_ == nullptr || entries_.empty() || !(radius > 0.0) || !is_finite(p)) return;
  const std::size_t first = out.size();

  // Positions are read from the caller's vector, not copied at build: a caller
  // may move points between build and query (Simulation::resolve_contacts does),
  // and the distance test is on where they are now.
  const std::vector<Vec3>& points = *points_;
  auto accept = [&](int j) {
    if (within(p, j, radius)) out.push_back(j);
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
  thread_local std::vector<long long> axis[3];
  for (int k = 0; k < 3; ++k) {
    axis[k].clear();
    if (cells_[k] == 0) {
      // An open axis: cells beyond the occupied box hold nothing.
      lo[k] = std::max(lo[k], lo_[k]);
      hi[k] = std::min(hi[k], hi_[k]);
    }
    for (long long c = lo[k]; c <= hi[k]; ++c) {
      const long long w = wrap_coord(c, k);
      if (w >= lo_[k] && w <= hi_[k]) axis[k].push_back(w);
    }
    if (axis[k].empty()) return;
  }

  thread_local std::vector<std::size_t> bounds;  // starts of the non-empty runs in out, then its end
  bounds.clear();
  auto visit = [&](int begin, int end) {
    const std::size_t run = out.size();
    for (int e = begin; e < end; ++e) accept(entries_[static_cast<std::size_t>(e)]);
    if (out.size() > run) bounds.push_back(run);
  };
  if (dense_) {
    const long long ey = hi_[1] - lo_[1] + 1, ez = hi_[2] - lo_[2] + 1;
    for (const long long cx : axis[0])
      for (const long long cy : axis[1]) {
        const long long row = ((cx - lo_[0]) * ey + (cy - lo_[1])) * ez - lo_[2];
        for (const long long cz : axis[2]) {
          const std::size_t c = static_cast<std::size_t>(row + cz);
          visit(cell_start_[c], cell_start_[c + 1]);
        }
      }
  } else {
    for (const long long cx : axis[0])
      for (const long long cy : axis[1])
        for (const long long cz : axis[2])
          if (const Slot* slot = find_slot(key_of(cx, cy, cz))) visit(slot->begin, slot->end);
  }
  if (bounds.size() <= 1) return;  // one run is ascending already
  if (bounds.size() > kMaxMergedRuns) {
    std::sort(out.begin() + static_cast<std::ptrdiff_t>(first), out.end());
  } else {
    bounds.push_back(out.size());
    merge_runs(out, bounds);
  }
  // Two visited cells whose keys collide share a slot, which is then reported twice.
  if (!dense_) out.erase(std::unique(out.begin() + static_cast<std::ptrdiff_t>(first), out.end()), out.end());
}

}  // namespace flocksim
