// The per-snapshot metrics of docs/metrics.md §M other than G and λ₂
// (link_graph.cpp, connectivity.cpp).
#include "flocksim/swarm_metrics.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <tuple>
#include <utility>

#include "flocksim/spatial_grid.hpp"

namespace flocksim {

namespace {

// Below this speed an agent has no heading (m/s).
constexpr double kTinySpeed = 1e-12;

}  // namespace

double order(const LinkGraph& graph, const std::vector<Vec3>& velocities) {
  const int n = graph.size();
  if (static_cast<int>(velocities.size()) != n) throw std::invalid_argument("order: one velocity per agent");
  if (n == 0) return 1.0;
  std::vector<Vec3> heading(n);
  for (int i = 0; i < n; ++i) heading[i] = safe_normalized(velocities[i], Vec3::Zero(), kTinySpeed);
  double total = 0.0;
  for (int i = 0; i < n; ++i) {
    const int k = graph.degree(i);
    if (k == 0) {
      total += 1.0;
      continue;
    }
    double sum = 0.0;
    for (int e = graph.offsets[i]; e < graph.offsets[i + 1]; ++e) sum += heading[i].dot(heading[graph.adjacency[e]]);
    total += sum / k;
  }
  return std::clamp(total / n, -1.0, 1.0);
}

double polarisation(const std::vector<Vec3>& velocities) {
  Vec3 sum = Vec3::Zero();
  double speeds = 0.0;
  for (const Vec3& v : velocities) {
    sum += v;
    speeds += v.norm();
  }
  return speeds < kTinySpeed ? 0.0 : std::min(1.0, sum.norm() / speeds);
}

double safety(const std::vector<Vec3>& positions, double r_body, const PeriodicBox& box) {
  const long long n = static_cast<long long>(positions.size());
  if (n < 2 || !(r_body > 0.0) || !std::isfinite(r_body)) return 1.0;
  const double contact = 2.0 * r_body;
  SpatialGrid grid;
  grid.build(positions, contact, is_periodic(box) ? &box : nullptr);
  std::vector<int> found;
  long long collisions = 0;
  for (int i = 0; i < static_cast<int>(n); ++i) {
    found.clear();
    grid.query(positions[i], contact, found);
    // Ascending indices: count each unordered pair once, from its smaller end.
    collisions += found.end() - std::upper_bound(found.begin(), found.end(), i);
  }
  const double pairs = 0.5 * static_cast<double>(n) * static_cast<double>(n - 1);
  return 1.0 - static_cast<double>(collisions) / pairs;
}

ObstacleView obstacle_view(int count, std::function<double(const Vec3& p, int k)> distance) {
  ObstacleView view;
  view.count = count;
  view.clearance = [count, distance](const Vec3& p) {
    double best = kInfinity;
    for (int k = 0; k < count; ++k) best = std::min(best, distance(p, k));
    return best;
  };
  view.count_within = [count, distance = std::move(distance)](const Vec3& p, double range) {
    int within = 0;
    for (int k = 0; k < count; ++k) within += distance(p, k) < range ? 1 : 0;
    return within;
  };
  return view;
}

ObstacleSafety obstacle_safety(const std::vector<Vec3>& positions, const ObstacleView& obstacles, double r_body) {
  ObstacleSafety out{1.0, kNoObstacleGap};
  const long long n = static_cast<long long>(positions.size());
  if (n == 0 || obstacles.count <= 0) return out;
  const double body = std::isfinite(r_body) ? std::max(0.0, r_body) : 0.0;
  long long overlaps = 0;
  for (const Vec3& p : positions) {
    if (obstacles.count_within) {
      overlaps += std::clamp(obstacles.count_within(p, body), 0, obstacles.count);
    }
    if (obstacles.clearance) {
      const double c = obstacles.clearance(p);
      if (std::isfinite(c)) out.min_distance = std::min(out.min_distance, c - body);
    }
  }
  out.safety_obs = 1.0 - static_cast<double>(overlaps) / (static_cast<double>(n) * obstacles.count);
  return out;
}

double deviation_energy(const LinkGraph& graph, const std::vector<Vec3>& positions, double d,
                        const PeriodicBox& box) {
  const int n = graph.size();
  if (static_cast<int>(positions.size()) != n) throw std::invalid_argument("deviation_energy: one position per agent");
  double sum = 0.0;
  for (int i = 0; i < n; ++i) {
    for (int e = graph.offsets[i]; e < graph.offsets[i + 1]; ++e) {
      const int j = graph.adjacency[e];
      if (j <= i) continue;  // each undirected link once
      const double dev = box.offset(positions[i], positions[j]).norm() - d;
      sum += dev * dev;
    }
  }
  return sum / (static_cast<double>(graph.edge_count()) + 1.0);
}

double cohesion_radius(const std::vector<Vec3>& positions) {
  if (positions.size() <= 1) return 0.0;
  Vec3 centroid = Vec3::Zero();
  for (const Vec3& p : positions) centroid += p;
  centroid /= static_cast<double>(positions.size());
  double radius = 0.0;
  for (const Vec3& p : positions) radius = std::max(radius, (p - centroid).norm());
  return radius;
}

SpeedStats speed_stats(const std::vector<Vec3>& velocities, double v_flock) {
  SpeedStats s;
  const std::size_t n = velocities.size();
  if (n == 0) return s;
  s.min = kInfinity;
  double sum = 0.0;
  for (const Vec3& v : velocities) {
    const double speed = v.norm();
    sum += speed;
    s.min = std::min(s.min, speed);
    s.max = std::max(s.max, speed);
  }
  s.mean = sum / static_cast<double>(n);
  // Two passes: the one-pass formula cancels catastrophically at equal speeds.
  double squares = 0.0;
  for (const Vec3& v : velocities) {
    const double dev = v.norm() - s.mean;
    squares += dev * dev;
  }
  s.stddev = std::sqrt(squares / static_cast<double>(n));
  s.phi_vel = v_flock > 0.0 && std::isfinite(v_flock) ? s.mean / v_flock : 0.0;
  return s;
}

namespace {

// Safety and the deviation energy from one pass over G's links when every contact
// pair is a link (2 r_body ≤ r_link, all of an r-disk G): the same pairs as
// safety()'s own grid, counted exactly, without a second grid, and each link's
// length computed once for both (box.offset(p, q).norm() is, in an open world,
// bit for bit the (q − p).norm() of SpatialGrid::within). Otherwise safety() and
// deviation_energy() themselves. Returns {safety, deviation energy}.
std::pair<double, double> safety_and_deviation(const LinkGraph& graph, const std::vector<Vec3>& positions,
                                               const SwarmMetricsOptions& options) {
  const double r_body = options.r_body;
  const double contact = 2.0 * r_body;
  const long long n = static_cast<long long>(positions.size());
  if (n < 2 || !(r_body > 0.0) || !std::isfinite(r_body) || options.link.k_nearest != 0 || !(contact <= options.link.range))
    return {safety(positions, r_body, options.link.box),
            deviation_energy(graph, positions, options.desired_distance, options.link.box)};
  const PeriodicBox& box = options.link.box;
  const double d = options.desired_distance;
  long long collisions = 0;
  double sum = 0.0;
  for (int i = 0; i < static_cast<int>(n); ++i) {
    const Vec3& p = positions[static_cast<std::size_t>(i)];
    for (int e = graph.offsets[i]; e < graph.offsets[i + 1]; ++e) {
      const int j = graph.adjacency[e];
      if (j <= i) continue;  // each undirected link once
      const double length = box.offset(p, positions[static_cast<std::size_t>(j)]).norm();
      collisions += length < contact ? 1 : 0;
      const double dev = length - d;
      sum += dev * dev;
    }
  }
  const double pairs = 0.5 * static_cast<double>(n) * static_cast<double>(n - 1);
  return {1.0 - static_cast<double>(collisions) / pairs, sum / (static_cast<double>(graph.edge_count()) + 1.0)};
}

}  // namespace

SwarmMetrics swarm_metrics(const std::vector<Vec3>& positions, const std::vector<Vec3>& velocities,
                           const ObstacleView& obstacles, const SwarmMetricsOptions& options) {
  if (positions.size() != velocities.size()) {
    throw std::invalid_argument("swarm_metrics: one velocity per position");
  }
  SwarmMetrics m;
  LinkGraph graph;
  if (!link_graph_from_candidates(positions, options.link, options.candidates, graph))
    graph = build_link_graph(positions, options.link, options.threads);
  const Components components = connected_components(graph);
  m.order = order(graph, velocities);
  m.polarisation = polarisation(velocities);
  std::tie(m.safety, m.deviation_energy) = safety_and_deviation(graph, positions, options);
  m.obstacles = obstacle_safety(positions, obstacles, options.r_body);
  m.union_fraction = union_fraction(components);
  m.components = components.count;
  m.largest_cluster_fraction = largest_cluster_fraction(components);
  if (options.connectivity)
    m.algebraic_connectivity = options.tracker != nullptr ? options.tracker->algebraic_connectivity(graph)
                                                          : algebraic_connectivity(graph, options.eigen);
  m.cohesion_radius = cohesion_radius(positions);
  m.links = graph.edge_count();
  m.speed = speed_stats(velocities, options.v_flock);
  return m;
}

}  // namespace flocksim
