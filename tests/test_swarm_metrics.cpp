// The swarm metrics of docs/metrics.md §M on configurations whose values are known
// by hand or analytically, against brute force on random ones, and at the edges.
#include "flocksim/swarm_metrics.hpp"

#include "flocksim/spatial_grid.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

namespace flocksim {
namespace {

constexpr double kTol = 1e-12;

std::vector<Vec3> line(int n, double spacing) {
  std::vector<Vec3> q;
  for (int i = 0; i < n; ++i) q.emplace_back(i * spacing, 0.0, 0.0);
  return q;
}

std::vector<Vec3> random_points(int n, double side, std::uint64_t seed, bool planar) {
  Rng rng(seed);
  std::vector<Vec3> q(n);
  for (auto& p : q) p = Vec3(rng.uniform(0, side), rng.uniform(0, side), planar ? 0.0 : rng.uniform(0, side));
  return q;
}

ConnectivityOptions solver(EigenMethod m) { return ConnectivityOptions{m, 200}; }

double path_fiedler(int n) { return 2.0 * (1.0 - std::cos(std::numbers::pi / n)); }

// ---- G ----

TEST(LinkGraph, RDiskMatchesBruteForce) {
  const auto q = random_points(400, 10.0, 3, false);
  const double r = 1.3;
  const LinkGraph g = build_link_graph(q, {r, 0});
  ASSERT_EQ(g.size(), 400);
  long long edges = 0;
  for (int i = 0; i < 400; ++i) {
    std::vector<int> expected;
    for (int j = 0; j < 400; ++j) {
      if (j != i && (q[j] - q[i]).norm() < r) expected.push_back(j);
    }
    edges += static_cast<long long>(expected.size());
    const std::vector<int> row(g.adjacency.begin() + g.offsets[i], g.adjacency.begin() + g.offsets[i + 1]);
    EXPECT_EQ(row, expected) << "agent " << i;
  }
  EXPECT_EQ(g.edge_count() * 2, edges);
}

// The same on threads, in the plane, and at the strict boundary: a lattice of
// spacing exactly r has no links (‖q − p‖ < r), one of spacing just below has.
TEST(LinkGraph, RDiskOnThreadsAndAtTheBoundary) {
  const auto q = random_points(500, 8.0, 4, true);
  for (int threads : {1, 2, 3}) {
    const LinkGraph g = build_link_graph(q, {0.9, 0}, threads);
    for (int i = 0; i < 500; ++i) {
      std::vector<int> expected;
      for (int j = 0; j < 500; ++j)
        if (j != i && (q[j] - q[i]).norm() < 0.9) expected.push_back(j);
      const std::vector<int> row(g.adjacency.begin() + g.offsets[i], g.adjacency.begin() + g.offsets[i + 1]);
      ASSERT_EQ(row, expected) << "agent " << i << ", " << threads << " threads";
    }
  }
  std::vector<Vec3> lattice;
  for (int x = 0; x < 10; ++x)
    for (int y = 0; y < 10; ++y) lattice.emplace_back(0.1 * x, 0.1 * y, 0.0);
  long long exact = 0;
  for (int i = 0; i < 100; ++i)
    for (int j = 0; j < 100; ++j) exact += i != j && (lattice[j] - lattice[i]).norm() < 0.1 ? 1 : 0;
  EXPECT_EQ(build_link_graph(lattice, {0.1, 0}).edge_count() * 2, exact);
  EXPECT_EQ(build_link_graph(lattice, {0.1 * (1 + 1e-15), 0}, 2).edge_count(),
            build_link_graph(lattice, {0.1 * (1 + 1e-15), 0}).edge_count());
  EXPECT_EQ(build_link_graph(lattice, {0.1000001, 0}).edge_count(), 180);  // 2·10·9 lattice links
}

// G filtered from the engine's lists (Simulation::neighbour_candidates) is the
// searched G, open and periodic, at and below the lists' reach, including the
// lattice at spacing exactly r; a reach below r, a k-nearest G or a wrong list
// count is refused.
TEST(LinkGraph, FromCandidatesIsTheSearchedGraph) {
  const auto same = [](const LinkGraph& a, const LinkGraph& b) { return a.offsets == b.offsets && a.adjacency == b.adjacency; };
  std::vector<Vec3> lattice;
  for (int x = 0; x < 10; ++x)
    for (int y = 0; y < 10; ++y) lattice.emplace_back(0.1 * x, 0.1 * y, 0.0);
  const PeriodicBox box{Vec3(8.0, 8.0, 0.0)};
  struct Case {
    std::vector<Vec3> q;
    PeriodicBox box;
    double reach, r;
  };
  const std::vector<Case> cases = {{random_points(500, 8.0, 5, true), {}, 1.3, 0.9},
                                   {random_points(500, 8.0, 6, false), {}, 0.9, 0.9},
                                   {random_points(500, 8.0, 7, true), box, 1.2, 1.0},
                                   {lattice, {}, 0.1, 0.1},
                                   {lattice, {}, 0.15, 0.1 * (1 + 1e-15)}};
  for (const Case& c : cases) {
    SpatialGrid grid;
    grid.build(c.q, c.reach, is_periodic(c.box) ? &c.box : nullptr);
    std::vector<std::vector<int>> lists(c.q.size());
    for (std::size_t i = 0; i < c.q.size(); ++i) grid.query(c.q[i], c.reach, lists[i]);
    const LinkOptions link{c.r, 0, c.box};
    LinkGraph g;
    ASSERT_TRUE(link_graph_from_candidates(c.q, link, {&lists, c.reach}, g));
    EXPECT_TRUE(same(g, build_link_graph(c.q, link))) << "reach " << c.reach << ", r " << c.r;
    if (c.r != 0.1) {
      EXPECT_GT(g.edge_count(), 0);
    }  // the lattice at spacing exactly r has none
    LinkGraph untouched;
    EXPECT_FALSE(link_graph_from_candidates(c.q, LinkOptions{c.reach * 1.01, 0, c.box}, {&lists, c.reach}, untouched));
    EXPECT_FALSE(link_graph_from_candidates(c.q, LinkOptions{c.r, 3, c.box}, {&lists, c.reach}, untouched));
    EXPECT_EQ(untouched.adjacency.size(), 0u);
  }
  std::vector<std::vector<int>> short_lists(3);
  LinkGraph g;
  EXPECT_FALSE(link_graph_from_candidates(line(5, 1.0), {1.5, 0}, {&short_lists, 2.0}, g));
  EXPECT_FALSE(link_graph_from_candidates(line(5, 1.0), {1.5, 0}, {}, g));
}

TEST(LinkGraph, KNearestIsSymmetrisedWithTiesByIndex) {
  // Inner agents have two neighbours at distance 1: the tie goes to the lower index.
  const LinkGraph g = build_link_graph(line(4, 1.0), {10.0, 1});
  EXPECT_EQ(g.edge_count(), 3);
  EXPECT_EQ(g.offsets, (std::vector<int>{0, 1, 3, 5, 6}));
  EXPECT_EQ(g.adjacency, (std::vector<int>{1, 0, 2, 1, 3, 2}));
}

TEST(LinkGraph, NoRangeNoLinksAndBadOptionsThrow) {
  EXPECT_EQ(build_link_graph(line(5, 1.0), {0.0, 0}).edge_count(), 0);
  EXPECT_EQ(build_link_graph(line(5, 1.0), {0.5, 0}).edge_count(), 0);
  EXPECT_THROW(build_link_graph(line(5, 1.0), {kInfinity, 0}), std::invalid_argument);
  EXPECT_THROW(build_link_graph(line(5, 1.0), {1.0, -1}), std::invalid_argument);
}

// ---- Hand-computed configurations ----

// Three robots at x = 0, 1, 2.5 with r = 2: links 0–1 (1 m) and 1–2 (1.5 m), the path P₃.
TEST(SwarmMetrics, LineOfThree) {
  const std::vector<Vec3> q{{0, 0, 0}, {1, 0, 0}, {2.5, 0, 0}};
  const std::vector<Vec3> v{{2, 0, 0}, {0, 1, 0}, {-1, 0, 0}};
  const LinkGraph g = build_link_graph(q, {2.0, 0});
  EXPECT_EQ(g.edge_count(), 2);
  EXPECT_NEAR(deviation_energy(g, q, 1.0), (0.0 + 0.25) / 3.0, kTol);
  EXPECT_NEAR(fiedler_value(g, solver(EigenMethod::kDense)), 1.0, kTol);  // λ₂(P₃) = 1
  EXPECT_NEAR(fiedler_value(g, solver(EigenMethod::kSparse)), 1.0, 1e-10);
  EXPECT_NEAR(algebraic_connectivity(g), 1.0 / 3.0, kTol);
  EXPECT_DOUBLE_EQ(union_fraction(g), 1.0);
  EXPECT_NEAR(cohesion_radius(q), 2.5 - 3.5 / 3.0, kTol);
  EXPECT_NEAR(safety(q, 0.6), 1.0 - 1.0 / 3.0, kTol);  // only 0–1 closer than 1.2 m
  EXPECT_DOUBLE_EQ(safety(q, 0.4), 1.0);
  EXPECT_NEAR(order(g, v), 0.0, kTol);  // every linked pair is perpendicular
  EXPECT_NEAR(polarisation(v), std::sqrt(2.0) / 4.0, kTol);
  const SpeedStats s = speed_stats(v, 2.0);
  EXPECT_NEAR(s.mean, 4.0 / 3.0, kTol);
  EXPECT_NEAR(s.stddev, std::sqrt(2.0 / 9.0), kTol);
  EXPECT_DOUBLE_EQ(s.min, 1.0);
  EXPECT_DOUBLE_EQ(s.max, 2.0);
  EXPECT_NEAR(s.phi_vel, 2.0 / 3.0, kTol);
}

// 3×3 lattice, spacing 1: r = 1.2 links the 12 lattice edges (the grid graph
// P₃ □ P₃, λ₂ = λ₂(P₃) = 1); r = 1.5 adds the 8 diagonals of √2 m.
TEST(SwarmMetrics, SquareLattice) {
  std::vector<Vec3> q;
  for (int x = 0; x < 3; ++x) {
    for (int y = 0; y < 3; ++y) q.emplace_back(x, y, 0.0);
  }
  const LinkGraph g = build_link_graph(q, {1.2, 0});
  EXPECT_EQ(g.edge_count(), 12);
  EXPECT_NEAR(deviation_energy(g, q, 1.0), 0.0, kTol);
  EXPECT_NEAR(deviation_energy(g, q, 0.9), 12 * 0.01 / 13.0, kTol);
  EXPECT_NEAR(fiedler_value(g), 1.0, 1e-12);
  EXPECT_NEAR(fiedler_value(g, solver(EigenMethod::kSparse)), 1.0, 1e-10);
  EXPECT_NEAR(cohesion_radius(q), std::sqrt(2.0), kTol);

  const LinkGraph diag = build_link_graph(q, {1.5, 0});
  EXPECT_EQ(diag.edge_count(), 20);
  const double dev = std::sqrt(2.0) - 1.0;
  EXPECT_NEAR(deviation_energy(diag, q, 1.0), 8 * dev * dev / 21.0, kTol);
  // King's graph on 3×3 (P₃ ⊠ P₃): λ₂ = 4 − √3, from its 9×9 Laplacian (numpy).
  EXPECT_NEAR(fiedler_value(diag), 4.0 - std::sqrt(3.0), 1e-12);
  EXPECT_NEAR(fiedler_value(diag, solver(EigenMethod::kSparse)), 4.0 - std::sqrt(3.0), 1e-10);
}

TEST(SwarmMetrics, TwoSeparateClusters) {
  const std::vector<Vec3> q{{0, 0, 0}, {1, 0, 0}, {10, 0, 0}, {11, 0, 0}, {12, 0, 0}};
  const LinkGraph g = build_link_graph(q, {2.0, 0});
  const Components c = connected_components(g);
  EXPECT_EQ(c.count, 2);
  EXPECT_EQ(c.label, (std::vector<int>{0, 0, 1, 1, 1}));
  EXPECT_EQ(c.largest, 3);
  EXPECT_DOUBLE_EQ(union_fraction(c), (5.0 - 2.0) / 4.0);
  EXPECT_DOUBLE_EQ(largest_cluster_fraction(c), 3.0 / 5.0);
  EXPECT_EQ(fiedler_value(g, solver(EigenMethod::kDense)), 0.0);
  EXPECT_EQ(fiedler_value(g, solver(EigenMethod::kSparse)), 0.0);
  EXPECT_EQ(algebraic_connectivity(g), 0.0);
}

TEST(SwarmMetrics, CompleteGraphHasUnitConnectivity) {
  const auto q = random_points(12, 1.0, 5, false);  // diameter < √3 < r
  const LinkGraph g = build_link_graph(q, {2.0, 0});
  EXPECT_EQ(g.edge_count(), 12 * 11 / 2);
  EXPECT_NEAR(algebraic_connectivity(g), 1.0, 1e-12);  // λ₂(K_n) = n
}

TEST(SwarmMetrics, AlignedAndOpposedVelocities) {
  const auto q = line(6, 1.0);
  const LinkGraph g = build_link_graph(q, {1.5, 0});
  const std::vector<Vec3> aligned(6, Vec3(0.3, -0.4, 1.2));
  EXPECT_NEAR(order(g, aligned), 1.0, kTol);
  EXPECT_NEAR(polarisation(aligned), 1.0, kTol);

  // Alternating ±v: every linked pair is opposed (cosine −1) and the sum vanishes.
  std::vector<Vec3> opposed;
  for (int i = 0; i < 6; ++i) opposed.push_back((i % 2 ? -1.0 : 1.0) * Vec3(1, 2, 0));
  EXPECT_NEAR(polarisation(opposed), 0.0, kTol);
  EXPECT_NEAR(order(g, opposed), -1.0, kTol);

  // Two halves flying apart: only the middle link is opposed.
  std::vector<Vec3> halves;
  for (int i = 0; i < 6; ++i) halves.push_back(Vec3(i < 3 ? -1.0 : 1.0, 0, 0));
  EXPECT_NEAR(polarisation(halves), 0.0, kTol);
  // Agents 2 and 3 each average (+1 − 1)/2 = 0; the other four average 1.
  EXPECT_NEAR(order(g, halves), 4.0 / 6.0, kTol);
}

// ---- λ₂ against analytic values and across solvers ----

TEST(Connectivity, PathGraphMatchesAnalyticFiedlerValue) {
  for (int n : {2, 3, 4, 7, 50}) {
    const LinkGraph g = build_link_graph(line(n, 1.0), {1.5, 0});
    EXPECT_NEAR(fiedler_value(g, solver(EigenMethod::kDense)), path_fiedler(n), 1e-12 * n) << n;
    EXPECT_NEAR(fiedler_value(g, solver(EigenMethod::kSparse)) / path_fiedler(n), 1.0, 1e-9) << n;
  }
  // A long path: λ₂ ≈ π²/n² ≈ 2.5e-6, far below every other scale of L.
  const int n = 2000;
  const LinkGraph g = build_link_graph(line(n, 1.0), {1.5, 0});
  EXPECT_NEAR(fiedler_value(g) / path_fiedler(n), 1.0, 1e-8);  // kAuto: sparse
}

TEST(Connectivity, DenseAndSparseAgreeOnRandomGeometricGraph) {
  const int n = 500;
  const auto q = random_points(n, 1.0, 11, true);
  const LinkGraph g = build_link_graph(q, {0.12, 0});
  ASSERT_EQ(connected_components(g).count, 1) << "pick a seed whose graph is connected";
  const double dense = fiedler_value(g, solver(EigenMethod::kDense));
  const double sparse = fiedler_value(g, solver(EigenMethod::kSparse));
  EXPECT_GT(dense, 0.0);
  EXPECT_NEAR(sparse / dense, 1.0, 1e-8) << dense << " vs " << sparse;
}

// The warm-started tracker of a run's λ₂ against the exact (dense) value along a
// moving swarm: a well-connected 3D cloud (the plain Lanczos path) and a long
// planar strip whose λ₂ is tiny against its degrees (the shift-invert path).
TEST(Connectivity, TrackerMatchesTheExactValueAlongAMovingSwarm) {
  struct Case {
    const char* name;
    int n;
    Vec3 extent;
    double range;
  };
  for (const Case& c : {Case{"cloud", 400, Vec3(3, 3, 3), 0.9}, Case{"strip", 400, Vec3(40, 1, 0), 0.7}}) {
    Rng rng(23);
    std::vector<Vec3> q(static_cast<std::size_t>(c.n));
    for (auto& p : q) p = Vec3(rng.uniform(0, c.extent.x()), rng.uniform(0, c.extent.y()), rng.uniform(0, c.extent.z()));
    FiedlerTracker tracker(solver(EigenMethod::kSparse));
    int checked = 0;
    for (int step = 0; step < 6; ++step) {
      const LinkGraph g = build_link_graph(q, {c.range, 0});
      if (connected_components(g).count == 1) {
        const double exact = fiedler_value(g, solver(EigenMethod::kDense));
        EXPECT_GT(exact, 0.0);
        EXPECT_NEAR(tracker.fiedler_value(g) / exact, 1.0, 1e-8) << c.name << " step " << step;
        EXPECT_NEAR(fiedler_value(g, solver(EigenMethod::kSparse)) / exact, 1.0, 1e-8) << c.name << " step " << step;
        // Again on the same graph (started on its own Fiedler vector): still the exact value.
        EXPECT_NEAR(tracker.algebraic_connectivity(g) * c.n / exact, 1.0, 1e-8) << c.name << " step " << step;
        EXPECT_NEAR(tracker.fiedler_value(g) / exact, 1.0, 1e-8) << c.name << " step " << step;
        ++checked;
      } else {
        EXPECT_EQ(tracker.fiedler_value(g), 0.0);
      }
      // A step of a swarm: every agent moves a little.
      for (auto& p : q) p += 0.05 * Vec3(rng.uniform(-1, 1), rng.uniform(-1, 1), c.extent.z() > 0 ? rng.uniform(-1, 1) : 0.0);
    }
    EXPECT_GE(checked, 4) << c.name << ": pick a geometry whose graph stays connected";
  }
  // A graph of another size starts afresh (no vector of the wrong length is reused).
  FiedlerTracker tracker(solver(EigenMethod::kSparse));
  for (int n : {50, 80, 50}) {
    const LinkGraph g = build_link_graph(line(n, 1.0), {1.5, 0});
    EXPECT_NEAR(tracker.fiedler_value(g) / path_fiedler(n), 1.0, 1e-8) << n;
  }
}

// The Rayleigh bound that lets a run's tracker skip a hopeless plain Lanczos
// step: never below λ₂ (random clouds, strips, a line, coincident axes), tight
// on a uniformly filled wide square; and the tracker given the positions
// returns exactly the value it returns without them.
TEST(Connectivity, RayleighBoundIsSoundAndTheHintChangesNoValue) {
  struct Case {
    const char* name;
    int n;
    Vec3 extent;
    double range;
  };
  int proven_tight = 0, proven_hopeless = 0;
  for (const Case& c : {Case{"cloud", 400, Vec3(3, 3, 3), 0.9}, Case{"strip", 400, Vec3(40, 1, 0), 0.7},
                        Case{"square", 900, Vec3(12, 12, 0), 1.0}, Case{"flat cloud", 300, Vec3(4, 4, 0.0), 0.8},
                        Case{"lattice strip", 400, Vec3(40, 1.6, 0), 1.0}}) {
    Rng rng(31);
    std::vector<Vec3> q(static_cast<std::size_t>(c.n));
    for (auto& p : q) p = Vec3(rng.uniform(0, c.extent.x()), rng.uniform(0, c.extent.y()), rng.uniform(0, c.extent.z()));
    // Evenly filled, as a deployment without overlaps: jittered lattices, 30 × 30 and 100 × 4.
    const int columns = std::string(c.name) == "square" ? 30 : std::string(c.name) == "lattice strip" ? 100 : 0;
    for (int k = 0; columns > 0 && k < c.n; ++k)
      q[static_cast<std::size_t>(k)] =
          Vec3(0.4 * (k % columns) + rng.uniform(-0.1, 0.1), 0.4 * (k / columns) + rng.uniform(-0.1, 0.1), 0.0);
    const LinkGraph g = build_link_graph(q, {c.range, 0});
    ASSERT_EQ(connected_components(g).count, 1) << c.name;
    const double exact = fiedler_value(g, solver(EigenMethod::kDense));
    EXPECT_FALSE(fiedler_value_proven_below(g, q, exact)) << c.name;
    EXPECT_FALSE(fiedler_value_proven_below(g, q, exact * (1.0 - 1e-9))) << c.name;
    if (fiedler_value_proven_below(g, q, 1.1 * exact)) ++proven_tight;
    // The plain step's resolution (connectivity.cpp): on the strip the tracker given q skips it.
    int max_degree = 0;
    for (int i = 0; i < c.n; ++i) max_degree = std::max(max_degree, g.degree(i));
    if (fiedler_value_proven_below(g, q, 0.999e-3 * 2.0 * max_degree)) ++proven_hopeless;
    FiedlerTracker with(solver(EigenMethod::kSparse)), without(solver(EigenMethod::kSparse));
    EXPECT_EQ(with.algebraic_connectivity(g, q), without.algebraic_connectivity(g)) << c.name;
    EXPECT_NEAR(with.algebraic_connectivity(g, q) * c.n / exact, 1.0, 1e-8) << c.name;
  }
  EXPECT_GE(proven_tight, 2);     // the lattices (a box's Fiedler function is the cosine)
  EXPECT_GE(proven_hopeless, 1);  // the strip: the values above compared the skipping path
  const LinkGraph path = build_link_graph(line(50, 1.0), {1.5, 0});
  EXPECT_FALSE(fiedler_value_proven_below(path, line(50, 1.0), path_fiedler(50)));
  EXPECT_TRUE(fiedler_value_proven_below(path, line(50, 1.0), 1.01 * path_fiedler(50)));  // the path's own Fiedler vector
  EXPECT_FALSE(fiedler_value_proven_below(path, std::vector<Vec3>(50, Vec3::Zero()), 1e9));  // no extent: nothing proven
}

// ---- Agent–agent safety against brute force ----

TEST(SwarmMetrics, SafetyMatchesBruteForce) {
  const auto q = random_points(300, 6.0, 17, false);
  const double r_body = 0.2;
  long long close = 0;
  for (int i = 0; i < 300; ++i) {
    for (int j = i + 1; j < 300; ++j) close += (q[i] - q[j]).norm() < 2 * r_body ? 1 : 0;
  }
  ASSERT_GT(close, 0);
  EXPECT_NEAR(safety(q, r_body), 1.0 - close / (300.0 * 299.0 / 2.0), kTol);
}

// swarm_metrics counts contacts on G's links when they all are links (2 r_body ≤
// r_link) and builds G on threads: the same values as the one-thread, own-grid path.
TEST(SwarmMetrics, SafetyFromTheGraphAndThreadsChangeNothing) {
  const auto q = random_points(600, 6.0, 17, false);
  const auto v = random_points(600, 1.0, 18, false);
  for (const double range : {0.5, 0.3}) {  // 2 r_body = 0.4: within G, then not
    SwarmMetricsOptions o;
    o.link.range = range;
    o.r_body = 0.2;
    o.connectivity = false;
    const SwarmMetrics one = swarm_metrics(q, v, {}, o);
    EXPECT_EQ(one.safety, safety(q, o.r_body)) << range;
    EXPECT_LT(one.safety, 1.0);
    o.threads = 2;
    const SwarmMetrics two = swarm_metrics(q, v, {}, o);
    EXPECT_EQ(two.safety, one.safety);
    EXPECT_EQ(two.order, one.order);
    EXPECT_EQ(two.deviation_energy, one.deviation_energy);
    EXPECT_EQ(two.links, one.links);
    const LinkGraph a = build_link_graph(q, o.link), b = build_link_graph(q, o.link, 3);
    EXPECT_EQ(a.offsets, b.offsets);
    EXPECT_EQ(a.adjacency, b.adjacency);
  }
}

// swarm_metrics takes order, the deviation energy, |E| and the components from
// one pass over G on threads, into a G kept between calls: bit for bit the
// one-thread public functions on build_link_graph's G, for an open r-disk G,
// a periodic one, a k-nearest one and from the engine-style candidate lists,
// at 1 and 3 threads (and from 2048 agents the totals and the components' search
// side by side), with the same storage reused across differently sized calls.
TEST(SwarmMetrics, OnePassOnThreadsIsEachMetricsOwnLoop) {
  const PeriodicBox box{Vec3(6.0, 6.0, 0.0)};
  struct Case {
    int n;
    LinkOptions link;
    int candidates;  // 0: none, 1: the lists, 2: the lists and their offsets (the link lengths from them)
  };
  const std::vector<Case> cases = {{700, {0.6, 0, {}}, 0},
                                   {500, {0.5, 0, box}, 0},
                                   {400, {0.9, 4, {}}, 0},
                                   {800, {0.45, 0, {}}, 1},
                                   {300, {0.45, 0, box}, 1},
                                   {800, {0.45, 0, {}}, 2},
                                   {300, {0.45, 0, box}, 2},
                                   {600, {0.35, 0, box}, 2},  // G a filtered subset of the lists
                                   {2500, {0.3, 0, {}}, 0}};  // ≥ 2048: the totals beside the search
  LinkGraph kept;
  int most_components = 0;
  for (const Case& c : cases) {
    // Sparse enough (300 agents in the 6 m box) to leave G in pieces.
    const auto q = random_points(c.n, c.n == 300 ? 6.0 : 10.0, 40 + c.n, true);
    const auto v = random_points(c.n, 1.0, 41 + c.n, false);
    SpatialGrid grid;
    grid.build(q, 0.45, is_periodic(c.link.box) ? &c.link.box : nullptr);
    std::vector<std::vector<int>> lists(q.size());
    std::vector<std::vector<Vec3>> offsets(q.size());
    for (std::size_t i = 0; i < q.size(); ++i) grid.query(q[i], 0.45, lists[i], &offsets[i]);
    const LinkGraph g = build_link_graph(q, c.link);
    const Components comp = connected_components(g);
    for (const int threads : {1, 3}) {
      SwarmMetricsOptions o;
      o.link = c.link;
      o.r_body = 0.1;
      o.desired_distance = 0.4;
      o.connectivity = false;
      o.threads = threads;
      o.graph = &kept;
      if (c.candidates > 0) o.candidates = {&lists, 0.45, c.candidates == 2 ? &offsets : nullptr};
      const SwarmMetrics m = swarm_metrics(q, v, {}, o);
      EXPECT_EQ(m.order, order(g, v)) << c.n << " " << threads;
      EXPECT_EQ(m.deviation_energy, deviation_energy(g, q, 0.4, c.link.box)) << c.n << " " << threads;
      EXPECT_EQ(m.links, g.edge_count());
      EXPECT_EQ(m.components, comp.count);
      EXPECT_EQ(m.largest_cluster_fraction, largest_cluster_fraction(comp));
      EXPECT_EQ(m.safety, safety(q, 0.1, c.link.box)) << c.n << " " << threads;
      EXPECT_EQ(kept.adjacency, g.adjacency);
      EXPECT_GT(m.links, 0);
    }
    most_components = std::max(most_components, comp.count);
  }
  EXPECT_GT(most_components, 1);
}

// connected_known (the engine found a spanning radio graph inside G): the same
// metrics as the search gives on a connected G, without searching it.
TEST(SwarmMetrics, KnownConnectedGraphGivesTheSearchedComponents) {
  for (const int n : {1, 300, 2500}) {
    // Dense enough to be one component: 2.5 agents per unit square within 1.5 of each other.
    const double side = std::sqrt(n / 2.5);
    const auto q = random_points(n, side, 70 + n, true);
    const auto v = random_points(n, 1.0, 71 + n, false);
    SwarmMetricsOptions o;
    o.link = {1.5, 0, {}};
    o.r_body = 0.1;
    o.connectivity = false;
    o.threads = 2;
    const LinkGraph g = build_link_graph(q, o.link);
    ASSERT_EQ(connected_components(g).count, 1) << n;
    const SwarmMetrics searched = swarm_metrics(q, v, {}, o);
    o.connected_known = true;
    const SwarmMetrics known = swarm_metrics(q, v, {}, o);
    EXPECT_EQ(known.components, 1);
    EXPECT_EQ(known.components, searched.components);
    EXPECT_EQ(known.union_fraction, searched.union_fraction);
    EXPECT_EQ(known.largest_cluster_fraction, searched.largest_cluster_fraction);
    EXPECT_EQ(known.order, searched.order);
    EXPECT_EQ(known.deviation_energy, searched.deviation_energy);
    EXPECT_EQ(known.links, searched.links);
  }
}

// ---- Obstacles ----

TEST(SwarmMetrics, ObstacleSafetyAndGap) {
  // Sphere of radius 1 at the origin; a second one far away.
  const auto sphere = [](const Vec3& c, double r) { return [c, r](const Vec3& p) { return (p - c).norm() - r; }; };
  const auto near = sphere(Vec3::Zero(), 1.0);
  const auto far = sphere(Vec3(100, 0, 0), 1.0);
  const std::vector<Vec3> q{{0.5, 0, 0}, {1.2, 0, 0}, {5, 0, 0}};  // signed distances −0.5, 0.2, 4
  const double r_body = 0.3;

  const ObstacleView one = obstacle_view(1, [&](const Vec3& p, int) { return near(p); });
  ObstacleSafety s = obstacle_safety(q, one, r_body);
  EXPECT_NEAR(s.safety_obs, 1.0 - 2.0 / 3.0, kTol);
  EXPECT_NEAR(s.min_distance, -0.5 - 0.3, kTol);

  const ObstacleView two = obstacle_view(2, [&](const Vec3& p, int k) { return k == 0 ? near(p) : far(p); });
  s = obstacle_safety(q, two, r_body);
  EXPECT_NEAR(s.safety_obs, 1.0 - 2.0 / 6.0, kTol);
  EXPECT_NEAR(s.min_distance, -0.8, kTol);

  // r_body = 0: only the centre inside the sphere overlaps.
  EXPECT_NEAR(obstacle_safety(q, one, 0.0).safety_obs, 1.0 - 1.0 / 3.0, kTol);

  s = obstacle_safety(q, ObstacleView{}, r_body);
  EXPECT_DOUBLE_EQ(s.safety_obs, 1.0);
  EXPECT_EQ(s.min_distance, kNoObstacleGap);
}

// ---- Edge cases: every output finite, with the documented values ----

void expect_all_finite(const SwarmMetrics& m) {
  for (double x : {m.order, m.polarisation, m.safety, m.obstacles.safety_obs, m.obstacles.min_distance,
                   m.union_fraction, m.largest_cluster_fraction, m.algebraic_connectivity, m.deviation_energy,
                   m.cohesion_radius, m.speed.mean, m.speed.stddev, m.speed.min, m.speed.max, m.speed.phi_vel}) {
    EXPECT_TRUE(std::isfinite(x));
  }
}

TEST(SwarmMetricsEdges, EmptySwarm) {
  const SwarmMetrics m = swarm_metrics({}, {}, ObstacleView{}, SwarmMetricsOptions{});
  expect_all_finite(m);
  EXPECT_EQ(m.order, 1.0);
  EXPECT_EQ(m.polarisation, 0.0);
  EXPECT_EQ(m.safety, 1.0);
  EXPECT_EQ(m.union_fraction, 1.0);
  EXPECT_EQ(m.components, 0);
  EXPECT_EQ(m.largest_cluster_fraction, 1.0);
  EXPECT_EQ(m.algebraic_connectivity, 0.0);
  EXPECT_EQ(m.deviation_energy, 0.0);
  EXPECT_EQ(m.cohesion_radius, 0.0);
  EXPECT_EQ(m.speed.mean, 0.0);
  EXPECT_EQ(m.speed.min, 0.0);
}

TEST(SwarmMetricsEdges, OneRobotAtRest) {
  SwarmMetricsOptions o;
  o.r_body = 0.5;
  o.v_flock = 1.0;
  const ObstacleView obstacles = obstacle_view(1, [](const Vec3& p, int) { return p.norm() - 1.0; });
  const SwarmMetrics m = swarm_metrics({Vec3(3, 4, 0)}, {Vec3::Zero()}, obstacles, o);
  expect_all_finite(m);
  EXPECT_EQ(m.order, 1.0);         // no neighbours
  EXPECT_EQ(m.polarisation, 0.0);  // at rest
  EXPECT_EQ(m.safety, 1.0);
  EXPECT_EQ(m.union_fraction, 1.0);
  EXPECT_EQ(m.largest_cluster_fraction, 1.0);
  EXPECT_EQ(m.algebraic_connectivity, 0.0);
  EXPECT_EQ(m.cohesion_radius, 0.0);
  EXPECT_NEAR(m.obstacles.min_distance, 5.0 - 1.0 - 0.5, kTol);
  EXPECT_EQ(m.speed.phi_vel, 0.0);
}

TEST(SwarmMetricsEdges, NoLinksAndZeroVelocities) {
  SwarmMetricsOptions o;
  o.link.range = 0.5;
  o.r_body = 0.1;
  o.desired_distance = 1.0;
  const auto q = line(5, 1.0);
  const std::vector<Vec3> v(5, Vec3::Zero());
  const SwarmMetrics m = swarm_metrics(q, v, ObstacleView{}, o);
  expect_all_finite(m);
  EXPECT_EQ(m.links, 0);
  EXPECT_EQ(m.order, 1.0);
  EXPECT_EQ(m.polarisation, 0.0);
  EXPECT_EQ(m.deviation_energy, 0.0);
  EXPECT_EQ(m.components, 5);
  EXPECT_EQ(m.union_fraction, 0.0);
  EXPECT_DOUBLE_EQ(m.largest_cluster_fraction, 0.2);
  EXPECT_EQ(m.algebraic_connectivity, 0.0);

  // Linked but at rest: a pair with a zero speed has no heading, cosine 0.
  const LinkGraph g = build_link_graph(q, {1.5, 0});
  EXPECT_EQ(order(g, v), 0.0);
}

TEST(SwarmMetricsEdges, CoincidentRobots) {
  const std::vector<Vec3> q(4, Vec3(1, 1, 1));
  SwarmMetricsOptions o;
  o.r_body = 0.1;
  const SwarmMetrics m = swarm_metrics(q, std::vector<Vec3>(4, Vec3(1, 0, 0)), ObstacleView{}, o);
  expect_all_finite(m);
  EXPECT_EQ(m.safety, 0.0);  // every pair overlaps
  EXPECT_NEAR(m.algebraic_connectivity, 1.0, 1e-12);
  EXPECT_NEAR(m.deviation_energy, 6.0 / 7.0, kTol);  // six links of length 0, d = 1
}

TEST(SwarmMetricsEdges, MismatchedSizesThrow) {
  EXPECT_THROW(swarm_metrics(line(3, 1.0), {Vec3::Zero()}, ObstacleView{}, SwarmMetricsOptions{}),
               std::invalid_argument);
}

}  // namespace
}  // namespace flocksim

namespace flocksim {
namespace {

// Agents 0.2 m apart across the x seam of a 10 m periodic box, and a third far away.
TEST(SwarmMetricsPeriodic, LinksSafetyAndLengthsCrossTheSeam) {
  const std::vector<Vec3> q{{0.1, 5.0, 0.0}, {9.9, 5.0, 0.0}, {5.0, 5.0, 0.0}};
  const PeriodicBox box{Vec3(10.0, 10.0, 0.0)};
  const LinkGraph open = build_link_graph(q, {.range = 0.5});
  const LinkGraph wrapped = build_link_graph(q, {.range = 0.5, .box = box});
  EXPECT_EQ(open.edge_count(), 0);
  ASSERT_EQ(wrapped.edge_count(), 1);
  EXPECT_EQ(wrapped.adjacency[0], 1);
  EXPECT_EQ(connected_components(wrapped).count, 2);
  EXPECT_DOUBLE_EQ(safety(q, 0.15), 1.0);
  EXPECT_DOUBLE_EQ(safety(q, 0.15, box), 1.0 - 1.0 / 3.0);
  EXPECT_NEAR(deviation_energy(wrapped, q, 0.0, box), 0.2 * 0.2 / 2.0, 1e-12);
  // k nearest ranks by the minimum image too: agent 0's nearest is across the seam.
  const LinkGraph nearest = build_link_graph(q, {.range = 3.0, .k_nearest = 1, .box = box});
  EXPECT_EQ(nearest.degree(0), 1);
  EXPECT_EQ(nearest.adjacency[static_cast<std::size_t>(nearest.offsets[0])], 1);
}

}  // namespace
}  // namespace flocksim
