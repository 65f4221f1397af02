// The per-snapshot metrics of docs/metrics.md §M other than G and λ₂
// (link_graph.cpp, connectivity.cpp).
#include "flocksim/swarm_metrics.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <tuple>
#include <utility>

#include "flocksim/spatial_grid.hpp"
#include "world/parallel_for.hpp"

namespace flocksim {

namespace {

// Below this speed an agent has no heading (m/s).
constexpr double kTinySpeed = 1e-12;

}  // namespace

namespace {

// Per-call buffers kept per calling thread: a run measures every step at the
// same N, and fresh arrays of 10⁴ robots' links were new pages each time.
struct Scratch {
  std::vector<Vec3> heading;
  std::vector<double> term;
  std::vector<long long> upper;
  std::vector<double> link_value;
};
Scratch& scratch() {
  thread_local Scratch s;
  return s;
}

// Σ f(i, j) over G's links j > i, i ascending and each row in its order: the
// terms are found on up to `threads` threads, the sum taken serially in that
// order, so it is bit for bit the one-thread loop's `sum += f(i, j)`.
// value(i, j, count) may add to `count`, an integer total (any order). Returns {sum, count}.
template <class Value>
std::pair<double, long long> upper_link_sum(const LinkGraph& graph, int threads, Value&& value) {
  const int n = graph.size();
  Scratch& s = scratch();
  s.upper.assign(static_cast<std::size_t>(n) + 1, 0);
  std::vector<long long> counted(static_cast<std::size_t>(n), 0);
  parallel_for(n, threads, [&](int i) {
    long long k = 0;
    for (int e = graph.offsets[i]; e < graph.offsets[i + 1]; ++e) k += graph.adjacency[e] > i ? 1 : 0;
    s.upper[static_cast<std::size_t>(i) + 1] = k;
  });
  for (int i = 0; i < n; ++i) s.upper[static_cast<std::size_t>(i) + 1] += s.upper[static_cast<std::size_t>(i)];
  s.link_value.resize(static_cast<std::size_t>(s.upper[static_cast<std::size_t>(n)]));
  parallel_for(n, threads, [&](int i) {
    double* out = s.link_value.data() + s.upper[static_cast<std::size_t>(i)];
    long long c = 0;
    for (int e = graph.offsets[i]; e < graph.offsets[i + 1]; ++e) {
      const int j = graph.adjacency[e];
      if (j <= i) continue;  // each undirected link once
      *out++ = value(i, j, c);
    }
    counted[static_cast<std::size_t>(i)] = c;
  });
  double sum = 0.0;
  for (const double v : s.link_value) sum += v;
  long long total = 0;
  for (const long long c : counted) total += c;
  return {sum, total};
}

double order_on(const LinkGraph& graph, const std::vector<Vec3>& velocities, int threads) {
  const int n = graph.size();
  if (static_cast<int>(velocities.size()) != n) throw std::invalid_argument("order: one velocity per agent");
  if (n == 0) return 1.0;
  Scratch& s = scratch();
  s.heading.resize(static_cast<std::size_t>(n));
  s.term.resize(static_cast<std::size_t>(n));
  parallel_for(n, threads, [&](int i) { s.heading[i] = safe_normalized(velocities[i], Vec3::Zero(), kTinySpeed); });
  // Each agent's mean cosine on the threads, their total in index order (the
  // one-thread loop's sums, bit for bit).
  parallel_for(n, threads, [&](int i) {
    const int k = graph.degree(i);
    if (k == 0) {
      s.term[i] = 1.0;
      return;
    }
    double sum = 0.0;
    for (int e = graph.offsets[i]; e < graph.offsets[i + 1]; ++e) sum += s.heading[i].dot(s.heading[graph.adjacency[e]]);
    s.term[i] = sum / k;
  });
  double total = 0.0;
  for (int i = 0; i < n; ++i) total += s.term[i];
  return std::clamp(total / n, -1.0, 1.0);
}

}  // namespace

double order(const LinkGraph& graph, const std::vector<Vec3>& velocities) { return order_on(graph, velocities, 1); }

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

namespace {

double deviation_energy_on(const LinkGraph& graph, const std::vector<Vec3>& positions, double d, const PeriodicBox& box,
                           int threads) {
  const int n = graph.size();
  if (static_cast<int>(positions.size()) != n) throw std::invalid_argument("deviation_energy: one position per agent");
  const double sum = upper_link_sum(
                         graph, threads,
                         [&](int i, int j, long long&) {
                           const double dev = box.offset(positions[i], positions[j]).norm() - d;
                           return dev * dev;
                         })
                         .first;
  return sum / (static_cast<double>(graph.edge_count()) + 1.0);
}

}  // namespace

double deviation_energy(const LinkGraph& graph, const std::vector<Vec3>& positions, double d,
                        const PeriodicBox& box) {
  return deviation_energy_on(graph, positions, d, box, 1);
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
            deviation_energy_on(graph, positions, options.desired_distance, options.link.box, options.threads)};
  const PeriodicBox& box = options.link.box;
  const double d = options.desired_distance;
  // Each link's length once for both; the contacts counted beside the energy's terms.
  const auto [sum, collisions] =
      upper_link_sum(graph, options.threads, [&](int i, int j, long long& contacts) {
        const double length =
            box.offset(positions[static_cast<std::size_t>(i)], positions[static_cast<std::size_t>(j)]).norm();
        contacts += length < contact ? 1 : 0;
        const double dev = length - d;
        return dev * dev;
      });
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
  LinkGraph local;
  LinkGraph& graph = options.graph != nullptr ? *options.graph : local;
  if (!link_graph_from_candidates(positions, options.link, options.candidates, graph, options.threads))
    graph = build_link_graph(positions, options.link, options.threads);
  const Components components = connected_components(graph);
  m.order = order_on(graph, velocities, options.threads);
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
