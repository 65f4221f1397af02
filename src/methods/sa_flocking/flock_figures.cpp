// The flock figures were pair loops over every robot, which at 10⁴ robots cost
// more than the run's steps (issue 22). Each function here gives the pair
// loop's result bit for bit (the largest heading difference: to rounding above
// kAllPairsHeadings robots), from the pairs that can matter.
#include "methods/sa_flocking/flock_figures.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <numbers>
#include <numeric>

#include "flocksim/spatial_grid.hpp"
#include "flocksim/unicycle.hpp"
#include "methods/sa_flocking/sa_flocking.hpp"

namespace flocksim {

namespace {

// Up to this many robots the heading figure is the plain pair loop (every
// shipped scenario; a few million remainders at most).
constexpr std::size_t kAllPairsHeadings = 2048;
// Up to this many robots a pair loop is cheaper than building a grid.
constexpr std::size_t kAllPairsDistances = 256;

// Diagonal of the positions' bounding box, m (0 for fewer than two).
double extent(const std::vector<Vec3>& positions) {
  if (positions.size() < 2) return 0.0;
  Vec3 lo = positions.front(), hi = positions.front();
  for (const Vec3& p : positions) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  return (hi - lo).norm();
}

}  // namespace

std::vector<double> flock_v_alpha(const std::vector<Vec3>& positions, double desired_spacing,
                                  const std::vector<double>& ranges) {
  const std::size_t n = positions.size();
  std::vector<double> v(n, 0.0);
  double reach = 0.0;
  for (std::size_t i = 0; i < n && i < ranges.size(); ++i) reach = std::max(reach, ranges[i]);
  const auto in_range = [&](std::size_t i, std::size_t j, double& r) {
    r = (positions[i] - positions[j]).norm();
    return i != j && r < ranges[i];
  };
  const double span = extent(positions);
  if (n <= kAllPairsDistances || !(reach < span) || !std::isfinite(span)) {
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = 0; j < n; ++j)
        if (double r; in_range(i, j, r)) v[i] += inter_robot_potential(r, desired_spacing);
    return v;
  }
  // The grid's candidates (ascending, as the loop visits them) with a slack
  // over the exact test above, which then decides.
  SpatialGrid grid;
  grid.build(positions, reach);
  std::vector<int> near;
  for (std::size_t i = 0; i < n; ++i) {
    near.clear();
    grid.query(positions[i], ranges[i] * (1.0 + 1e-9), near);
    for (const int jj : near)
      if (double r; in_range(i, static_cast<std::size_t>(jj), r)) v[i] += inter_robot_potential(r, desired_spacing);
  }
  return v;
}

double largest_heading_difference(const std::vector<double>& headings) {
  const std::size_t n = headings.size();
  double spread = 0.0;
  const auto difference = [&](std::size_t i, std::size_t j) { return std::abs(wrap_angle(headings[i] - headings[j])); };
  if (n <= kAllPairsHeadings) {
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = i + 1; j < n; ++j) spread = std::max(spread, difference(i, j));
    return spread;
  }
  // The largest difference from robot i is to the heading nearest its opposite:
  // on the circle sorted by wrapped heading, the few around the opposite point
  // (rounding may reorder ties, hence two on each side).
  std::vector<double> angle(n);
  for (std::size_t i = 0; i < n; ++i) angle[i] = wrap_angle(headings[i]);
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return angle[a] < angle[b]; });
  std::vector<double> sorted(n);
  for (std::size_t k = 0; k < n; ++k) sorted[k] = angle[order[k]];
  for (std::size_t i = 0; i < n; ++i) {
    const double opposite = wrap_angle(angle[i] + std::numbers::pi);
    const auto at = static_cast<std::ptrdiff_t>(std::lower_bound(sorted.begin(), sorted.end(), opposite) - sorted.begin());
    for (std::ptrdiff_t d = -2; d <= 1; ++d) {
      const auto k = static_cast<std::size_t>(((at + d) % static_cast<std::ptrdiff_t>(n) + static_cast<std::ptrdiff_t>(n)) %
                                              static_cast<std::ptrdiff_t>(n));
      if (order[k] != i) spread = std::max(spread, difference(i, order[k]));
    }
  }
  return spread;
}

std::vector<double> nearest_neighbour_distances(const std::vector<Vec3>& positions) {
  const std::size_t n = positions.size();
  std::vector<double> nearest(n, kInfinity);
  const double span = extent(positions);
  if (n <= kAllPairsDistances || !std::isfinite(span) || !(span > 0.0)) {
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = 0; j < n; ++j)
        if (j != i) nearest[i] = std::min(nearest[i], (positions[i] - positions[j]).norm());
    return nearest;
  }
  // Cells about the mean spacing; a robot with no other within a query's
  // radius (less a slack over the grid's own test) asks again twice as far.
  bool planar = true;
  for (const Vec3& p : positions) planar = planar && p.z() == positions.front().z();
  const double cell = span / std::pow(static_cast<double>(n), planar ? 0.5 : 1.0 / 3.0);
  SpatialGrid grid;
  grid.build(positions, cell);
  std::vector<int> near;
  for (std::size_t i = 0; i < n; ++i) {
    for (double radius = cell;; radius *= 2.0) {
      near.clear();
      grid.query(positions[i], radius, near);
      double best = kInfinity;
      for (const int j : near)
        if (static_cast<std::size_t>(j) != i) best = std::min(best, (positions[i] - positions[static_cast<std::size_t>(j)]).norm());
      if (best < radius * (1.0 - 1e-9) || radius > 2.0 * span) {
        nearest[i] = best;
        break;
      }
    }
  }
  return nearest;
}

}  // namespace flocksim
