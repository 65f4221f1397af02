// Uniform hash grid over robot positions for fixed-radius neighbour queries.
#pragma once

#include <cmath>
#include <cstdint>
#include <vector>

#include "flocksim/core.hpp"
#include "flocksim/periodic.hpp"

namespace flocksim {

/// Buckets points into cubic cells so a radius query touches only nearby cells;
/// rebuilt every step in O(N + cells) (O(N log N) for a sparse cloud), queried
/// in O(neighbours + visited cells).
///
/// A cell is found in O(1): a dense table over the occupied bounding box of
/// cells when that box holds at most about 2N cells (a swarm), else an
/// open-addressing hash table of the occupied cells (a few robots far apart).
/// Each cell lists its points in ascending index, so the per-cell runs of a
/// query merge into ascending output without a sort.
///
/// With a periodic box the grid itself is periodic: along a periodic axis of
/// length L there are n = max(1, ⌊L / cell_size⌋) cells of edge L / n (≥
/// cell_size), cell indices wrap modulo n and distances are minimum-image, so a
/// query near one face finds the points just across the seam. Chosen over ghost
/// queries in the sensing code because every user of the grid (sensing, radio,
/// contacts, metrics) then sees across the seam without code of its own.
class SpatialGrid {
 public:
  /// Rebuilds the grid over `points` with cubic cells of edge `cell_size` (m, > 0);
  /// `box` (copied), if given, makes it periodic (points should lie in the box).
  void build(const std::vector<Vec3>& points, double cell_size, const PeriodicBox* box = nullptr);

  /// Appends to `out` the indices j with ‖points[j] − p‖ < radius (the
  /// minimum-image distance in a periodic grid), ascending, each once.
  /// radius may exceed the cell size (more cells are visited).
  void query(const Vec3& p, double radius, std::vector<int>& out) const;

  /// query, and also sets `offsets` (if given) to out's length with, parallel
  /// to out, each point's displacement from p, m: bit for bit
  /// PeriodicBox::offset(p, q) in a periodic grid, q − p otherwise.
  void query(const Vec3& p, double radius, std::vector<int>& out, std::vector<Vec3>* offsets) const;

  /// True if points[j] passes query's test at p for `radius` (m): ‖points[j] − p‖
  /// < radius, minimum-image in a periodic grid. Filtering query(p, R) by it
  /// with radius ≤ R gives query(p, radius) exactly, so one query serves both.
  bool within(const Vec3& p, int j, double radius) const {
    const Vec3& q = (*points_)[static_cast<std::size_t>(j)];
    return periodic_ ? box_.offset(p, q).norm() < radius : (q - p).norm() < radius;
  }

 private:
  struct Slot {  // a hash-table slot: the occupied cell `key` holds entries_[begin, end)
    std::uint64_t key = 0;
    int begin = 0;
    int end = 0;  // 0: empty slot (an occupied cell has end > begin >= 0)
  };
  std::uint64_t key_of(long long cx, long long cy, long long cz) const;
  // Inline (a build and every query call them per point and per axis): the
  // cell coordinate ⌊v / edge⌋, clamped to ±4·10¹⁸ so it converts and the cell
  // loops cannot overflow; and c wrapped into [0, n) on a periodic axis, where a
  // coordinate within one period of the box (every query's) needs no division.
  long long raw_coord(double v, int axis) const {
    constexpr double kMaxCellCoord = 4.0e18;
    const double c = std::floor(v / edge_[axis]);
    if (!(c > -kMaxCellCoord)) return static_cast<long long>(-kMaxCellCoord);  // also NaN
    if (c > kMaxCellCoord) return static_cast<long long>(kMaxCellCoord);
    return static_cast<long long>(c);
  }
  long long wrap_coord(long long c, int axis) const {
    const long long n = cells_[axis];
    if (n == 0) return c;
    if (c >= 0 && c < n) return c;
    if (c < 0 && c >= -n) return c + n;
    if (c >= n && c - n < n) return c - n;
    const long long m = c % n;
    return m < 0 ? m + n : m;
  }
  const Slot* find_slot(std::uint64_t key) const;
  // Sorts a dense query's `count` distinct hits v (with their offsets d, if
  // given) ascending through a bitmap; false, untouched, where that is slower.
  bool order_by_bits(int* v, Vec3* d, std::size_t count) const;
  static constexpr std::size_t kBitsHitsMax = 255;  // a hit's place fits a byte

  const std::vector<Vec3>* points_ = nullptr;
  std::vector<int> entries_;  // point indices grouped by cell, ascending within a cell
  bool periodic_ = false;
  PeriodicBox box_;
  Vec3 edge_{1, 1, 1};              // cell edge per axis, m (cell_size on open axes)
  long long cells_[3] = {0, 0, 0};  // cells along each periodic axis (0: open)
  long long lo_[3] = {0, 0, 0};     // occupied bounding box of cell coordinates (wrapped), inclusive
  long long hi_[3] = {-1, -1, -1};
  bool dense_ = true;
  std::vector<int> cell_start_;  // dense: entries_ of cell c are [cell_start_[c], cell_start_[c + 1])
  std::vector<Slot> slots_;      // hashed: power-of-two open-addressing table
  std::vector<long long> point_cells_;     // build scratch: 3 cell coordinates per point
  std::vector<std::uint64_t> point_keys_;  // build scratch (hashed): cell key per point
};

}  // namespace flocksim
