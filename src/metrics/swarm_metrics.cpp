// The per-snapshot metrics of docs/metrics.md §M other than G and λ₂
// (link_graph.cpp, connectivity.cpp).
#include "flocksim/swarm_metrics.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

#include "flocksim/spatial_grid.hpp"
#include "world/parallel_for.hpp"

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

struct GraphFigures {
  double order = 1.0;
  double deviation_sum = 0.0;  // Σ (‖p_j − p_i‖ − d)² over the links
  long long contacts = 0;      // links shorter than 2 r_body (when counted)
  long long links = 0;         // |E|
  Components components;
};

// Per-call buffers kept per calling thread: a run measures every step at the
// same N, and fresh arrays of 10⁴ robots' links were new pages each time.
struct Scratch {
  std::vector<Vec3> heading;
  std::vector<double> term, link_value;
  std::vector<long long> upper, contacts;
  std::vector<int> degree, queue;
};

// Order, the deviation energy's sum, the contacts on the links (with
// `count_contacts`), |E| and the components, from one pass over G's rows spread
// over `threads` threads, then the totals taken serially in index order (and
// each row's in its own order): bit for bit the one-thread loops of order(),
// deviation_energy() and connected_components() on G, at any thread count.
//
// With `from` (G filtered from those candidates, which carry their offsets) a
// link's length is the norm of its kept offset: the candidates' tail after i
// holds G's links j > i in the same order (a row is a subsequence of its list),
// and the offset is box.offset(p_i, p_j)'s bits, so the length is too. Walking
// the list beside the row replaces a minimum image (a division and a rounding
// per axis) per link.
GraphFigures graph_pass(const LinkGraph& graph, const std::vector<Vec3>& positions, const std::vector<Vec3>& velocities,
                        const SwarmMetricsOptions& options, bool count_contacts, const LinkCandidates* from) {
  GraphFigures f;
  const int n = graph.size();
  const auto row = [&](int i) -> std::pair<const int*, const int*> {
    const int* a = graph.adjacency.data();
    return {a + graph.offsets[i], a + graph.offsets[i + 1]};
  };
  if (n == 0) return f;
  // A reference: the lambdas below run on other threads, where the name of a
  // thread_local would be that thread's own copy.
  thread_local Scratch mine;
  Scratch& s = mine;
  const PeriodicBox& box = options.link.box;
  const double d = options.desired_distance, contact = 2.0 * options.r_body;
  const int threads = options.threads;
  s.heading.resize(static_cast<std::size_t>(n));
  s.term.resize(static_cast<std::size_t>(n));
  s.upper.assign(static_cast<std::size_t>(n) + 1, 0);
  s.contacts.resize(static_cast<std::size_t>(n));
  s.degree.resize(static_cast<std::size_t>(n));
  // G's rows ascend (as every builder writes them): a row's links j > i are its
  // tail after i, found by bisection.
  parallel_for(n, threads, [&](int i) {
    const auto [b, e] = row(i);
    s.degree[static_cast<std::size_t>(i)] = static_cast<int>(e - b);
    s.upper[static_cast<std::size_t>(i) + 1] = e - std::upper_bound(b, e, i);
    s.heading[static_cast<std::size_t>(i)] = safe_normalized(velocities[i], Vec3::Zero(), kTinySpeed);
  });
  for (int i = 0; i < n; ++i) s.upper[static_cast<std::size_t>(i) + 1] += s.upper[static_cast<std::size_t>(i)];
  s.link_value.resize(static_cast<std::size_t>(s.upper[static_cast<std::size_t>(n)]));
  // A row costs its degree (the order's sum) and its tail (the link lengths):
  // the tails shrink along the index, so equal index ranges were unequal work.
  const auto cost_before = [&](int i) {
    return static_cast<long long>(graph.offsets[static_cast<std::size_t>(i)]) + s.upper[static_cast<std::size_t>(i)];
  };
  parallel_for_ranges(cost_bounds(n, threads, cost_before), [&](int i) {
    const std::size_t si = static_cast<std::size_t>(i);
    const auto [b, e] = row(i);
    const int k = s.degree[si];
    if (k == 0) {
      s.term[si] = 1.0;
    } else {
      double sum = 0.0;
      for (const int* j = b; j != e; ++j) sum += s.heading[si].dot(s.heading[static_cast<std::size_t>(*j)]);
      s.term[si] = sum / k;
    }
    double* out = s.link_value.data() + s.upper[si];
    long long touching = 0;
    const Vec3& p = positions[si];
    const int* const tail = e - (s.upper[si + 1] - s.upper[si]);
    const auto add_link = [&](double length) {
      touching += count_contacts && length < contact ? 1 : 0;
      const double dev = length - d;
      *out++ = dev * dev;
    };
    if (from != nullptr && (*from->offsets)[si].size() == (*from->lists)[si].size()) {
      const std::vector<int>& near = (*from->lists)[si];
      const Vec3* kept = (*from->offsets)[si].data();
      std::size_t c = static_cast<std::size_t>(std::upper_bound(near.begin(), near.end(), i) - near.begin());
      for (const int* j = tail; j != e; ++j, ++c) {
        while (near[c] != *j) ++c;
        add_link(kept[c].norm());
      }
    } else {
      for (const int* j = tail; j != e; ++j) add_link(box.offset(p, positions[static_cast<std::size_t>(*j)]).norm());
    }
    s.contacts[si] = touching;
  });
  // The totals (serial, in index order) and the components' search are
  // independent: with a second thread they run side by side.
  const auto totals = [&] {
    double total = 0.0;
    long long degrees = 0;
    for (int i = 0; i < n; ++i) {
      total += s.term[static_cast<std::size_t>(i)];
      degrees += s.degree[static_cast<std::size_t>(i)];
      f.contacts += s.contacts[static_cast<std::size_t>(i)];
    }
    f.order = std::clamp(total / n, -1.0, 1.0);
    for (const double v : s.link_value) f.deviation_sum += v;
    f.links = degrees / 2;
  };
  const auto search = [&] {
    if (!options.connected_known) return connected_components(graph, f.components, s.queue);
    // One component: exactly the search's labels and counts on a connected G.
    f.components.label.assign(static_cast<std::size_t>(n), 0);
    f.components.count = 1;
    f.components.largest = n;
  };
  if (threads >= 2 && n >= 2048 && !options.connected_known && !WorkerPool::inside_a_part()) {
    WorkerPool::for_this_thread(1).run([&](int part) {
      if (part == 0) search();
      if (part == 1) totals();
    });
  } else {
    totals();
    search();
  }
  return f;
}

}  // namespace

SwarmMetrics swarm_metrics(const std::vector<Vec3>& positions, const std::vector<Vec3>& velocities,
                           const ObstacleView& obstacles, const SwarmMetricsOptions& options) {
  if (positions.size() != velocities.size()) {
    throw std::invalid_argument("swarm_metrics: one velocity per position");
  }
  SwarmMetrics m;
  const int n = static_cast<int>(positions.size());
  // G in storage kept from call to call (a run's probe), filtered from the
  // engine's own neighbour lists when it can be (parallel, contiguous: its
  // rows are walked three times below, faster than the lists themselves).
  LinkGraph local;
  LinkGraph& graph = options.graph != nullptr ? *options.graph : local;
  const LinkCandidates& candidates = options.candidates;
  const bool from_candidates = link_graph_from_candidates(positions, options.link, candidates, graph, options.threads);
  if (!from_candidates) graph = build_link_graph(positions, options.link, options.threads);
  // Only a periodic world gains by them: there the minimum image costs a
  // division and a rounding per axis, while in an open world the difference of
  // two positions is cheaper than reading the kept offsets back from memory
  // (the ARGoS 10⁴ workload: 13 MB of offsets a step, the graph pass 1.9× slower).
  const bool kept_offsets = from_candidates && is_periodic(options.link.box) && candidates.offsets != nullptr &&
                            candidates.offsets->size() == candidates.lists->size();
  // Contacts on G's links when every contact pair is a link (2 r_body ≤ r_link,
  // an r-disk G): the same pairs as safety()'s own grid, counted exactly, each
  // link's length computed once for both (box.offset(p, q).norm() is, in an
  // open world, bit for bit the (q − p).norm() of SpatialGrid::within).
  const double r_body = options.r_body;
  const bool contacts_on_links = n >= 2 && r_body > 0.0 && std::isfinite(r_body) && options.link.k_nearest == 0 &&
                                 2.0 * r_body <= options.link.range;
  const GraphFigures g =
      graph_pass(graph, positions, velocities, options, contacts_on_links, kept_offsets ? &candidates : nullptr);
  m.order = g.order;
  m.polarisation = polarisation(velocities);
  if (contacts_on_links) {
    const double pairs = 0.5 * static_cast<double>(n) * static_cast<double>(n - 1);
    m.safety = 1.0 - static_cast<double>(g.contacts) / pairs;
  } else {
    m.safety = safety(positions, r_body, options.link.box);
  }
  m.deviation_energy = g.deviation_sum / (static_cast<double>(g.links) + 1.0);
  m.obstacles = obstacle_safety(positions, obstacles, options.r_body);
  const Components& components = g.components;
  m.union_fraction = union_fraction(components);
  m.components = components.count;
  m.largest_cluster_fraction = largest_cluster_fraction(components);
  if (options.connectivity)
    m.algebraic_connectivity = options.tracker != nullptr ? options.tracker->algebraic_connectivity(graph, positions)
                                                          : algebraic_connectivity(graph, options.eigen);
  m.cohesion_radius = cohesion_radius(positions);
  m.links = g.links;
  m.speed = speed_stats(velocities, options.v_flock);
  return m;
}

}  // namespace flocksim
