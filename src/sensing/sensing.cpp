#include "flocksim/sensing.hpp"

#include <algorithm>
#include <cmath>

namespace flocksim {

void sense_neighbours(int i, double range, const std::vector<Vec3>& positions, const World& world,
                      const SpatialGrid& grid, std::vector<int>& scratch, std::vector<NeighbourReading>& out) {
  out.clear();
  scratch.clear();
  const Vec3& self = positions[static_cast<std::size_t>(i)];
  grid.query(self, range, scratch);
  // scratch is ascending, so out inherits the ascending-id order controllers rely on.
  for (int j : scratch) {
    if (j == i) continue;
    const Vec3& other = positions[static_cast<std::size_t>(j)];
    if (world.segment_blocked(self, other)) continue;
    NeighbourReading r;
    r.id = j;
    r.relative_position = other - self;
    r.distance = r.relative_position.norm();
    out.push_back(r);
  }
}

void sense_sonar(const Vec3& position, double range, const World& world, std::vector<Vec3>& out) {
  out.clear();
  // Range 0 means "no sonar" (RobotSpec), which must stay silent even when the
  // robot has ended up inside an obstacle (negative distance).
  if (!(range > 0.0)) return;
  // Reused per thread: sonar runs for every robot every step, often from a thread pool.
  thread_local std::vector<BoundaryPoint> hits;
  hits.clear();
  for (int k = 0, n = world.obstacle_count(); k < n; ++k) {
    const BoundaryPoint bp = world.closest_on(k, position);
    if (bp.distance < range) hits.push_back(bp);
  }
  std::sort(hits.begin(), hits.end(), [](const BoundaryPoint& a, const BoundaryPoint& b) {
    return a.distance != b.distance ? a.distance < b.distance : a.obstacle < b.obstacle;
  });
  for (const BoundaryPoint& bp : hits) out.push_back(bp.point - position);
}

bool neighbour_graph_connected(const std::vector<Vec3>& positions, double link_range, const World& world) {
  const int n = static_cast<int>(positions.size());
  if (n <= 1) return true;
  if (!(link_range > 0.0)) return false;

  const bool use_grid = std::isfinite(link_range);
  SpatialGrid grid;
  if (use_grid) grid.build(positions, link_range);

  std::vector<char> visited(static_cast<std::size_t>(n), 0);
  std::vector<int> frontier{0};
  std::vector<int> candidates;
  visited[0] = 1;
  int reached = 1;
  while (!frontier.empty() && reached < n) {
    const int u = frontier.back();
    frontier.pop_back();
    const Vec3& pu = positions[static_cast<std::size_t>(u)];
    candidates.clear();
    if (use_grid) {
      grid.query(pu, link_range, candidates);
    } else {
      for (int j = 0; j < n; ++j) candidates.push_back(j);
    }
    for (int v : candidates) {
      if (visited[static_cast<std::size_t>(v)]) continue;
      const Vec3& pv = positions[static_cast<std::size_t>(v)];
      // Line of sight is the expensive test, so it runs only for unvisited robots in range.
      if (!((pv - pu).norm() < link_range) || world.segment_blocked(pu, pv)) continue;
      visited[static_cast<std::size_t>(v)] = 1;
      ++reached;
      frontier.push_back(v);
    }
  }
  return reached == n;
}

}  // namespace flocksim
