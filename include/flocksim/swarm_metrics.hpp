// Swarm metrics of docs/metrics.md §M, as pure functions of a snapshot
// (positions, velocities, and an obstacle view): no engine types, so any
// method, the run summary or an external tool can call them. docs/metrics.md
// gives each definition, unit, range, edge-case values and complexity.
//
// Inputs are assumed finite (the engine never produces NaN or infinite
// states); under that assumption every output is finite, including for N = 0,
// N = 1, graphs without links and zero velocities (values documented below).
#pragma once

#include <functional>
#include <vector>

#include "flocksim/core.hpp"
#include "flocksim/periodic.hpp"

namespace flocksim {

// ---- The neighbour graph G(t) of section M ----

/// How G links agents: i–j when ‖q_i − q_j‖ < range (strict, as SpatialGrid),
/// optionally only the k nearest of each agent within range, then symmetrised.
struct LinkOptions {
  double range = 1.0;  ///< link range r_link, m; finite (≤ 0 gives no links)
  int k_nearest = 0;   ///< > 0: keep each agent's k nearest (ties by index), then i–j if either keeps the other
  PeriodicBox box{};   ///< a periodic world's box: distances are minimum-image, links cross the seam (size 0: open)
};

/// Undirected neighbour graph in compressed rows: neighbours of i are
/// adjacency[offsets[i] .. offsets[i+1]), ascending, never i itself.
struct LinkGraph {
  std::vector<int> offsets{0};  ///< size N + 1
  std::vector<int> adjacency;   ///< size 2·|E|

  /// Number of agents N.
  int size() const { return static_cast<int>(offsets.size()) - 1; }
  /// Number of undirected links |E|.
  long long edge_count() const { return static_cast<long long>(adjacency.size()) / 2; }
  /// Number of neighbours of agent i.
  int degree(int i) const { return offsets[i + 1] - offsets[i]; }
};

/// Builds G from positions (m) with the spatial grid: O(N·k) expected for k
/// neighbours per agent (plus O(E log E) when k_nearest > 0).
/// Throws std::invalid_argument for a non-finite range or a negative k_nearest.
LinkGraph build_link_graph(const std::vector<Vec3>& positions, const LinkOptions& options);
/// Same, its rows found on up to `threads` threads (the caller's worker pool);
/// the graph does not depend on `threads`.
LinkGraph build_link_graph(const std::vector<Vec3>& positions, const LinkOptions& options, int threads);

/// Neighbour lists someone already found on the same positions: lists[i] holds,
/// ascending, every j (i may be among them) with ‖p_j − p_i‖ < reach (m; the
/// minimum-image distance in the box), as SpatialGrid::query(p_i, reach) gives them.
struct LinkCandidates {
  const std::vector<std::vector<int>>* lists = nullptr;  ///< one list per agent; null: none
  double reach = 0.0;                                    ///< m
  /// Optional, parallel to lists: (*offsets)[i][c] is lists[i][c]'s displacement
  /// from p_i, m, bit for bit the metrics' box.offset(p_i, p_j) (q − p in an open
  /// world), as SpatialGrid::query's offsets are; swarm_metrics then takes G's
  /// link lengths from their norms instead of recomputing each minimum image.
  const std::vector<std::vector<Vec3>>* offsets = nullptr;
};

/// G filtered from `candidates` instead of searched: the same graph as
/// build_link_graph(positions, options) whenever it applies (an r-disk G with
/// range ≤ reach and one list per agent); returns false, with `graph` untouched,
/// when it does not.
bool link_graph_from_candidates(const std::vector<Vec3>& positions, const LinkOptions& options,
                                const LinkCandidates& candidates, LinkGraph& graph);
/// Same, its rows on up to `threads` threads (the caller's worker pool), into
/// `graph`'s own storage; the graph does not depend on `threads`.
bool link_graph_from_candidates(const std::vector<Vec3>& positions, const LinkOptions& options,
                                const LinkCandidates& candidates, LinkGraph& graph, int threads);

/// Connected components of G; labels are numbered in order of their smallest agent.
struct Components {
  std::vector<int> label;  ///< component of each agent, 0 .. count − 1
  int count = 0;           ///< number of components (0 for N = 0)
  int largest = 0;         ///< agents in the largest component (0 for N = 0)
};

/// Components of G by breadth-first search, O(N + |E|).
Components connected_components(const LinkGraph& graph);
/// The same into `out`, with `queue` as the search's kept storage (a run's probe, every step).
void connected_components(const LinkGraph& graph, Components& out, std::vector<int>& queue);

// ---- Alignment (M "order") ----

/// Order: mean over agents of the mean cosine between v_i and v_j over i's
/// neighbours in G, in [−1, 1]. An agent without neighbours counts 1 (M); a
/// pair where either speed is below 1e-12 m/s counts cosine 0 (no heading).
/// N = 0 gives 1. O(N + |E|).
double order(const LinkGraph& graph, const std::vector<Vec3>& velocities);

/// Polarisation ‖Σ v_i‖ / Σ ‖v_i‖, in [0, 1] (Vicsek's v_a at equal speeds).
/// 0 when Σ ‖v_i‖ is below 1e-12 m/s (all agents at rest, or N = 0). O(N).
double polarisation(const std::vector<Vec3>& velocities);

// ---- Safety ----

/// Agent–agent safety 1 − (#pairs with ‖q_i − q_j‖ < 2 r_body) / (N(N−1)/2),
/// in [0, 1]. 1 for N < 2 or r_body ≤ 0. r_body: body radius, m. O(N·k).
/// box: a periodic world's box (minimum-image distances; size 0: open).
double safety(const std::vector<Vec3>& positions, double r_body, const PeriodicBox& box = {});

/// What the obstacle metrics need from the world, engine-independently.
struct ObstacleView {
  int count = 0;  ///< number of obstacles K
  /// Signed distance, m (< 0 inside), from p to the nearest obstacle surface;
  /// kInfinity (or any non-finite value) when there is none.
  std::function<double(const Vec3& p)> clearance;
  /// Number of obstacles whose signed distance from p is < range (range in m).
  std::function<int(const Vec3& p, double range)> count_within;
};

/// An ObstacleView over K obstacles from the signed distance (m) of p to
/// obstacle k's surface; both queries cost O(K) calls per agent.
ObstacleView obstacle_view(int count, std::function<double(const Vec3& p, int k)> distance);

/// The agent–obstacle metrics of M.
struct ObstacleSafety {
  /// 1 − (#agent–obstacle overlaps) / (N · K), in [0, 1]; an overlap is an
  /// agent whose centre is closer than r_body to the obstacle's surface (or inside).
  /// 1 when N = 0 or K = 0.
  double safety_obs = 1.0;
  /// Minimum over agents of (clearance − r_body): the gap between the body and
  /// the nearest obstacle surface, m, negative when overlapping.
  /// kNoObstacleGap when N = 0, K = 0 or no clearance is finite.
  double min_distance = 0.0;
};

/// min_distance when there is nothing to measure: finite, but larger than any real gap.
inline constexpr double kNoObstacleGap = std::numeric_limits<double>::max();

/// safety_obs and the minimum obstacle gap; O(N) calls of each view query.
ObstacleSafety obstacle_safety(const std::vector<Vec3>& positions, const ObstacleView& obstacles, double r_body);

// ---- Connectivity ----

/// Union (N − #components of G) / (N − 1), in [0, 1] (1 = one flock); 1 for N ≤ 1.
double union_fraction(const LinkGraph& graph);
/// Same, from components already computed for graph.
double union_fraction(const Components& components);

/// Largest-cluster fraction: agents in G's largest component / N, in (0, 1];
/// 1 for N = 0 (an empty swarm is not split).
double largest_cluster_fraction(const Components& components);

/// Which eigen-solver algebraic_connectivity uses.
enum class EigenMethod {
  kAuto,    ///< dense up to dense_max_agents agents, sparse above
  kDense,   ///< Eigen::SelfAdjointEigenSolver on the dense Laplacian, O(N³)
  kSparse,  ///< Spectra Lanczos on the sparse Laplacian; shift-invert (sparse Cholesky, CHOLMOD) when λ₂ is small
};

/// Options of algebraic_connectivity.
struct ConnectivityOptions {
  EigenMethod method = EigenMethod::kAuto;
  int dense_max_agents = 200;  ///< kAuto: dense up to this N
};

/// λ₂ of the Laplacian L = D − A of G (the Fiedler value, 1/link units:
/// a count of links), in [0, N]. Exactly 0 when G is disconnected (checked
/// first, O(N + |E|)) and for N ≤ 1 (Fiedler's a(K₁) = 0). Sparse is accurate
/// to ~1e-10 relative. Throws std::runtime_error if the sparse solver fails.
double fiedler_value(const LinkGraph& graph, const ConnectivityOptions& options = {});
/// Whether a Rayleigh quotient (of cos(π s), s an agent's position along an axis
/// scaled to [0, 1]) proves λ₂ of G below `bound`; never true for bound ≤ λ₂.
/// positions: G's agents', m. O(N + |E|).
bool fiedler_value_proven_below(const LinkGraph& graph, const std::vector<Vec3>& positions, double bound);

/// Algebraic connectivity of M: λ₂ / N, in [0, 1] (1 only for the complete graph); 0 for N ≤ 1.
double algebraic_connectivity(const LinkGraph& graph, const ConnectivityOptions& options = {});

/// λ₂ of a sequence of graphs that change little between calls (a run's G over
/// time): the sparse solver starts from the previous call's Fiedler vector and
/// goes straight to the solver path that converged last time. Same value as
/// fiedler_value to its accuracy (~1e-10 relative; tests/test_swarm_metrics.cpp).
class FiedlerTracker {
 public:
  explicit FiedlerTracker(ConnectivityOptions options = {}) : options_(options) {}
  /// λ₂ of `graph` (as fiedler_value); any N, but only same-N calls reuse the vector.
  double fiedler_value(const LinkGraph& graph);
  /// λ₂ / N (as algebraic_connectivity).
  double algebraic_connectivity(const LinkGraph& graph);
  /// The same, with G's agents at `positions` (m): the same value, and a solve
  /// that could only fall back to shift-invert is spared its plain step when a
  /// smooth function of the positions proves λ₂ below what that step resolves.
  double algebraic_connectivity(const LinkGraph& graph, const std::vector<Vec3>& positions);

 private:
  double solve(const LinkGraph& graph, const std::vector<Vec3>* positions);
  ConnectivityOptions options_;
  std::vector<double> vector_;  // the last Fiedler vector (empty: none yet)
  bool shift_invert_ = false;   // the last sparse solve needed the shift-invert fallback
};

// ---- Lattice quality and cohesion ----

/// Deviation energy (Olfati-Saber 2006, docs/metrics.md §M)
/// (1/(|E|+1)) Σ_{(i,j)∈E} (‖q_j − q_i‖ − d)², m², each undirected link of G once;
/// ≥ 0, and 0 when G has no links. d: desired inter-agent distance, m; box: a
/// periodic world's box (minimum-image lengths; size 0: open). O(N + |E|).
double deviation_energy(const LinkGraph& graph, const std::vector<Vec3>& positions, double d,
                        const PeriodicBox& box = {});

/// Cohesion radius: max ‖q_i − q̄‖ over agents, q̄ the centroid, m, ≥ 0; 0 for N ≤ 1. O(N).
/// In a periodic world it is taken in the wrapped coordinates (a centroid has no
/// meaning on a torus), so it measures nothing there.
double cohesion_radius(const std::vector<Vec3>& positions);

// ---- Speed ----

/// Speed statistics of M (m/s, except phi_vel).
struct SpeedStats {
  double mean = 0.0;     ///< mean ‖v_i‖, m/s (0 for N = 0)
  double stddev = 0.0;   ///< population standard deviation of ‖v_i‖, m/s (0 for N ≤ 1)
  double min = 0.0;      ///< smallest ‖v_i‖, m/s (0 for N = 0)
  double max = 0.0;      ///< largest ‖v_i‖, m/s (0 for N = 0)
  double phi_vel = 0.0;  ///< Vásárhelyi's φ_vel = mean / v_flock (0 when v_flock ≤ 0)
};

/// Speed statistics; v_flock: the flocking speed φ_vel is relative to, m/s. O(N).
SpeedStats speed_stats(const std::vector<Vec3>& velocities, double v_flock = 0.0);

// ---- Everything at once ----

/// Parameters of swarm_metrics.
struct SwarmMetricsOptions {
  LinkOptions link;                  ///< G
  double r_body = 0.0;               ///< body radius, m (safety, safety_obs)
  double desired_distance = 1.0;     ///< d of the deviation energy, m
  double v_flock = 0.0;              ///< m/s, for φ_vel
  bool connectivity = true;          ///< false: skip λ₂ (its cost dominates at large N); reported 0
  ConnectivityOptions eigen;         ///< λ₂ solver
  FiedlerTracker* tracker = nullptr; ///< set: λ₂ by this tracker (warm-started; its own options) instead of `eigen`
  int threads = 1;                   ///< threads sharing G and the per-agent sums; the values do not depend on it
  LinkCandidates candidates;         ///< set: G filtered from these lists (link_graph_from_candidates) when it can be
  LinkGraph* graph = nullptr;        ///< set: G built into this (its storage reused from call to call); else a local G
  bool connected_known = false;      ///< true: G is known to be connected (it holds a spanning graph); its components are not searched
};

/// Every metric of M for one snapshot.
struct SwarmMetrics {
  double order = 1.0;
  double polarisation = 0.0;
  double safety = 1.0;
  ObstacleSafety obstacles{1.0, kNoObstacleGap};
  double union_fraction = 1.0;
  int components = 0;
  double largest_cluster_fraction = 1.0;
  double algebraic_connectivity = 0.0;  ///< λ₂ / N
  double deviation_energy = 0.0;        ///< m²
  double cohesion_radius = 0.0;         ///< m
  long long links = 0;                  ///< |E|
  SpeedStats speed;
};

/// All of M for one snapshot, G built once. velocities.size() must equal positions.size()
/// (std::invalid_argument otherwise); obstacles may be empty (count 0).
SwarmMetrics swarm_metrics(const std::vector<Vec3>& positions, const std::vector<Vec3>& velocities,
                           const ObstacleView& obstacles, const SwarmMetricsOptions& options);

}  // namespace flocksim
