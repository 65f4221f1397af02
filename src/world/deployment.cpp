// Initial positions (docs/method-b.md §B.7): the leader at its start, followers uniform in a
// cube around it, redrawn until the swarm starts as one connected network that
// touches no obstacle (the paper's initialNetworkAssumption); or uniform in the
// periodic box (Vicsek 1995). And the initial headings, written or random.
#include <fmt/core.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <unordered_map>
#include <utility>
#include <string>
#include <vector>

#include "flocksim/deployment.hpp"
#include "flocksim/errors.hpp"
#include "flocksim/sensing.hpp"

namespace flocksim {

namespace {

[[noreturn]] void deployment_error(std::string key_path, std::string message) {
  throw ScenarioError({ScenarioIssue{"", 0, 0, std::move(key_path), std::move(message)}});
}

// The robots placed so far, hashed into cubic cells of twice the largest body
// radius (per axis, minimum image in a periodic box), so a draw checks only the
// 27 cells about it: placing N robots without overlap costs O(N), not O(N²).
class PlacedBodies {
 public:
  explicit PlacedBodies(const Model& model) : model_(model) {
    double r = 0.0;
    for (const RobotSpec& spec : model.robots) r = std::max(r, spec.body_radius);
    gap_ = model.deployment.no_overlap_gap;
    cell_ = r > 0.0 || gap_ > 0.0 ? 2.0 * r + gap_ : 1.0;
    if (const PeriodicBox* box = model.world.periodic())
      for (int k = 0; k < 3; ++k)
        if (box->periodic(k)) wrap_[k] = std::max<long long>(1, static_cast<long long>(std::floor(box->size[k] / cell_)));
  }
  void clear() {
    cells_.clear();
    placed_.clear();
  }
  /// True if robot i at p overlaps a placed body (centre distance < r_i + r_j + no_overlap_gap).
  bool overlaps(std::size_t i, const Vec3& p) const {
    const double ri = model_.robots[i].body_radius;
    const auto c = cell_of(p);
    std::vector<std::uint64_t> seen;
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz) {
          const std::uint64_t key = key_of({c[0] + dx, c[1] + dy, c[2] + dz});
          // In a periodic box of fewer than 3 cells the neighbours repeat.
          if (std::find(seen.begin(), seen.end(), key) != seen.end()) continue;
          seen.push_back(key);
          const auto it = cells_.find(key);
          if (it == cells_.end()) continue;
          for (std::size_t j : it->second)
            if (model_.world.offset(p, placed_[j].first).norm() < ri + model_.robots[placed_[j].second].body_radius + gap_)
              return true;
        }
    return false;
  }
  void add(std::size_t i, const Vec3& p) {
    cells_[key_of(cell_of(p))].push_back(placed_.size());
    placed_.emplace_back(p, i);
  }

 private:
  std::array<long long, 3> cell_of(const Vec3& p) const {
    std::array<long long, 3> c{};
    for (int k = 0; k < 3; ++k) c[static_cast<std::size_t>(k)] = static_cast<long long>(std::floor(p[k] / cell_));
    return c;
  }
  std::uint64_t key_of(std::array<long long, 3> c) const {
    std::uint64_t key = 0;
    for (std::size_t k = 0; k < 3; ++k) {
      long long v = c[k];
      if (wrap_[k] > 0) v = ((v % wrap_[k]) + wrap_[k]) % wrap_[k];
      key = key * 0x9E3779B97F4A7C15ULL + static_cast<std::uint64_t>(v) + 0x632BE59BD9B4E019ULL;
    }
    return key;
  }
  const Model& model_;
  double cell_ = 1.0;
  double gap_ = 0.0;  // m, Deployment::no_overlap_gap
  std::array<long long, 3> wrap_{0, 0, 0};
  std::unordered_map<std::uint64_t, std::vector<std::size_t>> cells_;
  std::vector<std::pair<Vec3, std::size_t>> placed_;
};

[[noreturn]] void overlap_error(std::size_t robot, int max_redraws) {
  deployment_error("swarm.deployment.no_overlap",
                   fmt::format("robot {} found no place clear of the robots placed before it in {} draws (the region "
                               "is too small for the bodies: enlarge it or raise swarm.deployment.max_redraws)",
                               robot, max_redraws));
}

// Vicsek et al. (1995): N particles uniform in the L×L box. Connectivity is
// not asked for (at low density the paper's swarm starts in pieces); only an
// obstacle overlap redraws the whole swarm.
std::vector<Vec3> draw_periodic_box(const Model& model, std::uint64_t seed) {
  const Deployment& deployment = model.deployment;
  const PeriodicBox* box = model.world.periodic();
  if (!box) deployment_error("swarm.deployment.region", "periodic_box needs world.periodic (the box to draw in)");
  if (deployment.max_redraws < 1)
    deployment_error("swarm.deployment.max_redraws", fmt::format("must be >= 1 (got {})", deployment.max_redraws));
  const std::size_t n = model.robots.size();
  Rng rng(derive_seed(seed, kStreamDeployment));
  std::vector<Vec3> positions(n, deployment.leader_position);
  PlacedBodies placed(model);
  for (int attempt = 0; attempt < deployment.max_redraws; ++attempt) {
    // By robot, then axis x, y, z (the stream order is part of reproducibility);
    // with no_overlap a robot is drawn again while it overlaps an earlier one.
    placed.clear();
    for (std::size_t i = 0; i < n; ++i) {
      for (int redraw = 0;; ++redraw) {
        for (int k = 0; k < 3; ++k)
          if (box->periodic(k)) positions[i][k] = rng.uniform(0.0, box->size[k]);
        if (!deployment.no_overlap || !placed.overlaps(i, positions[i])) break;
        if (redraw + 1 >= deployment.max_redraws) overlap_error(i, deployment.max_redraws);
      }
      if (deployment.no_overlap) placed.add(i, positions[i]);
    }
    bool clear = true;
    for (std::size_t i = 0; i < n && clear; ++i)
      clear = model.world.clearance(positions[i]) > model.robots[i].body_radius;
    if (clear) return positions;
  }
  deployment_error("swarm.deployment", fmt::format("no collision-free deployment in the periodic box found in {} draws",
                                                   deployment.max_redraws));
}

// Explicit positions moved per run (position_jitter), robot by robot and x, y, z
// in that order; a robot whose draw touches an obstacle or an earlier robot's
// body is redrawn, so the start is as sound as the written one.
std::vector<Vec3> jittered(const Model& model, std::uint64_t seed) {
  const Deployment& deployment = model.deployment;
  std::vector<Vec3> positions = deployment.positions;
  const Vec3& j = deployment.position_jitter;
  if (!(j.array() > 0.0).any()) return positions;
  Rng rng(derive_seed(seed, kStreamJitter));
  for (std::size_t i = 0; i < positions.size(); ++i) {
    const double body = model.robots[i].body_radius;
    for (int attempt = 0;; ++attempt) {
      Vec3 p = deployment.positions[i];
      for (int k = 0; k < 3; ++k)
        if (j[k] > 0.0) p[k] += rng.uniform(-j[k], j[k]);
      bool clear = model.world.clearance(p) > body;
      for (std::size_t m = 0; m < i && clear; ++m)
        clear = model.world.offset(p, positions[m]).norm() > body + model.robots[m].body_radius;
      if (clear) {
        positions[i] = p;
        break;
      }
      if (attempt + 1 >= deployment.max_redraws)
        deployment_error("swarm.deployment.position_jitter",
                         fmt::format("robot {} found no place clear of obstacles and robots in {} draws", i,
                                     deployment.max_redraws));
    }
  }
  return positions;
}

}  // namespace

std::vector<double> draw_headings(const Model& model, std::uint64_t seed) {
  const std::size_t n = model.robots.size();
  std::vector<double> headings(n, 0.0);
  if (model.deployment.random_headings) {
    Rng rng(derive_seed(seed, kStreamHeadings));
    for (double& h : headings) h = rng.uniform(-std::numbers::pi, std::numbers::pi);
    return headings;
  }
  for (std::size_t i = 0; i < n && i < model.deployment.headings.size(); ++i) headings[i] = model.deployment.headings[i];
  return headings;
}

std::vector<Vec3> draw_deployment(const Model& model, std::uint64_t seed) {
  const Deployment& deployment = model.deployment;
  const std::size_t n = model.robots.size();

  // Explicit positions are the user's choice and are returned as written (or
  // jittered); the loader has already checked them against the obstacles.
  if (!deployment.positions.empty()) {
    if (deployment.positions.size() != n)
      deployment_error("swarm.deployment.positions",
                       fmt::format("expected one position per robot ({}), got {}", n, deployment.positions.size()));
    std::vector<Vec3> positions = jittered(model, seed);
    // Written positions cannot be redrawn: with no_overlap an overlap is an error.
    if (deployment.no_overlap) {
      PlacedBodies placed(model);
      for (std::size_t i = 0; i < n; ++i) {
        if (placed.overlaps(i, positions[i]))
          deployment_error(fmt::format("swarm.deployment.positions[{}]", i),
                           "overlaps the body of an earlier robot (swarm.deployment.no_overlap is true)");
        placed.add(i, positions[i]);
      }
    }
    return positions;
  }
  if (n == 0) return {};
  if (deployment.region == DeploymentRegion::PeriodicBox) return draw_periodic_box(model, seed);

  // docs/baseline-models.md §C.5: uniform in a square at a given density, robot by robot;
  // obstacle contact is redrawn, and with no_overlap so is a body on a placed one (ARGoS's
  // placement); the swarm is dense enough to be connected, so connectivity is not asked.
  if (deployment.square_side > 0.0) {
    Rng rng(derive_seed(seed, kStreamDeployment));
    const double h = 0.5 * deployment.square_side;
    const Vec3& c = deployment.square_center;
    std::vector<Vec3> positions(n, c);
    PlacedBodies placed(model);
    for (std::size_t i = 0; i < n; ++i) {
      for (int attempt = 0;; ++attempt) {
        const double x = rng.uniform(-h, h);
        const double y = rng.uniform(-h, h);
        positions[i] = c + Vec3(x, y, 0.0);
        const bool clear = model.world.clearance(positions[i]) > model.robots[i].body_radius;
        if (clear && !(deployment.no_overlap && placed.overlaps(i, positions[i]))) break;
        if (attempt + 1 >= deployment.max_redraws) {
          if (clear) overlap_error(i, deployment.max_redraws);
          deployment_error("swarm.deployment.square_side",
                           fmt::format("robot {} found no obstacle-free place in {} draws", i, deployment.max_redraws));
        }
      }
      if (deployment.no_overlap) placed.add(i, positions[i]);
    }
    return positions;
  }

  // A Model may be built in code, so the drawing parameters are checked here too.
  const double half_width = deployment.follower_half_width;
  // The graph must be connected over the shortest radio link (docs/method-b.md §B.7: F_R).
  double link_range = kInfinity;
  for (const RobotSpec& r : model.robots) link_range = std::min(link_range, r.comm_range);
  const int leader_id = model.leader_id();
  const std::size_t leader_slot = leader_id >= 0 ? static_cast<std::size_t>(leader_id) : n;
  if (!(half_width > 0.0))
    deployment_error("swarm.deployment.follower_half_width", fmt::format("must be > 0 (got {})", half_width));
  if (deployment.max_redraws < 1)
    deployment_error("swarm.deployment.max_redraws", fmt::format("must be >= 1 (got {})", deployment.max_redraws));

  Rng rng(derive_seed(seed, kStreamDeployment));
  const Vec3& leader = deployment.leader_position;
  std::vector<Vec3> positions(n, leader);
  int collided = 0;
  int disconnected = 0;
  PlacedBodies placed(model);
  for (int attempt = 0; attempt < deployment.max_redraws; ++attempt) {
    // Every robot but the leader, by id, each drawn x, then y, then z (separate
    // statements: the evaluation order of constructor arguments is unspecified,
    // and the stream order is part of the reproducibility contract). With
    // no_overlap a robot is drawn again while it overlaps the leader or an earlier robot.
    placed.clear();
    if (deployment.no_overlap && leader_slot < n) placed.add(leader_slot, leader);
    for (std::size_t i = 0; i < n; ++i) {
      if (i == leader_slot) continue;
      for (int redraw = 0;; ++redraw) {
        const double x = rng.uniform(-half_width, half_width);
        const double y = rng.uniform(-half_width, half_width);
        const double z = rng.uniform(-half_width, half_width);
        positions[i] = leader + Vec3(x, y, z);
        if (!deployment.no_overlap || !placed.overlaps(i, positions[i])) break;
        if (redraw + 1 >= deployment.max_redraws) overlap_error(i, deployment.max_redraws);
      }
      if (deployment.no_overlap) placed.add(i, positions[i]);
    }
    if (leader_slot < n) positions[leader_slot] = leader;

    bool clear = true;
    for (std::size_t i = 0; i < n && clear; ++i)
      clear = model.world.clearance(positions[i]) > model.robots[i].body_radius;
    if (!clear) {
      ++collided;
      continue;
    }
    if (!neighbour_graph_connected(positions, link_range, model.world)) {
      ++disconnected;
      continue;
    }
    return positions;
  }
  deployment_error("swarm.deployment",
                   fmt::format("no connected, collision-free deployment found in {} draws (follower_half_width {} m, "
                               "link range {} m): {} touched an obstacle, {} were not connected",
                               deployment.max_redraws, half_width, link_range, collided, disconnected));
}

}  // namespace flocksim
