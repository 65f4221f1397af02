// Uniform hash grid over robot positions for fixed-radius neighbour queries.
#pragma once

#include <cstdint>
#include <vector>

#include "flocksim/core.hpp"

namespace flocksim {

/// Buckets points into cubic cells so a radius query touches only nearby cells;
/// rebuilt every step in O(N log N), queried in O(neighbours).
class SpatialGrid {
 public:
  /// Rebuilds the grid over `points` with cubic cells of edge `cell_size` (m, > 0).
  void build(const std::vector<Vec3>& points, double cell_size);

  /// Appends to `out` the indices j with ‖points[j] − p‖ < radius, ascending.
  /// radius may exceed the cell size (more cells are visited).
  void query(const Vec3& p, double radius, std::vector<int>& out) const;

 private:
  struct Entry {
    std::uint64_t key;
    int index;
  };
  std::uint64_t key_of(long long cx, long long cy, long long cz) const;
  long long cell_coord(double v) const;

  double cell_size_ = 1.0;
  const std::vector<Vec3>* points_ = nullptr;
  std::vector<Entry> entries_;  // sorted by (key, index)
};

}  // namespace flocksim
