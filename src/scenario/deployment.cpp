// Initial positions (SPEC B.7): the leader at its start, followers uniform in a
// cube around it, redrawn until the swarm starts as one connected network that
// touches no obstacle (the paper's initialNetworkAssumption).
#include <fmt/core.h>

#include <string>
#include <vector>

#include "flocksim/scenario.hpp"
#include "flocksim/sensing.hpp"

namespace flocksim {

namespace {

[[noreturn]] void deployment_error(std::string key_path, std::string message) {
  throw ScenarioError({ScenarioIssue{"", 0, 0, std::move(key_path), std::move(message)}});
}

}  // namespace

std::vector<Vec3> draw_deployment(const Model& model, std::uint64_t seed) {
  const Deployment& deployment = model.deployment;
  const std::size_t n = model.robots.size();

  // Explicit positions are the user's choice and are returned as written; the
  // loader has already checked them against the obstacles.
  if (!deployment.positions.empty()) {
    if (deployment.positions.size() != n)
      deployment_error("swarm.deployment.positions",
                       fmt::format("expected one position per robot ({}), got {}", n, deployment.positions.size()));
    return deployment.positions;
  }
  if (n == 0) return {};

  // A Model may be built in code, so the drawing parameters are checked here too.
  const double half_width = deployment.follower_half_width;
  const double link_range = model.leader_flocking.follower_range;
  if (!(half_width > 0.0))
    deployment_error("swarm.deployment.follower_half_width", fmt::format("must be > 0 (got {})", half_width));
  if (deployment.max_redraws < 1)
    deployment_error("swarm.deployment.max_redraws", fmt::format("must be >= 1 (got {})", deployment.max_redraws));

  Rng rng(derive_seed(seed, kStreamDeployment));
  const Vec3& leader = deployment.leader_position;
  std::vector<Vec3> positions(n, leader);
  int collided = 0;
  int disconnected = 0;
  for (int attempt = 0; attempt < deployment.max_redraws; ++attempt) {
    // Followers 0..N-2, each drawn x, then y, then z (separate statements: the
    // evaluation order of constructor arguments is unspecified, and the stream
    // order is part of the reproducibility contract). The leader stays at N-1.
    for (std::size_t i = 0; i + 1 < n; ++i) {
      const double x = rng.uniform(-half_width, half_width);
      const double y = rng.uniform(-half_width, half_width);
      const double z = rng.uniform(-half_width, half_width);
      positions[i] = leader + Vec3(x, y, z);
    }
    positions[n - 1] = leader;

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
                               "follower_range {} m): {} touched an obstacle, {} were not connected",
                               deployment.max_redraws, half_width, link_range, collided, disconnected));
}

std::vector<Vec3> draw_deployment(const Scenario& scenario, std::uint64_t seed) {
  try {
    return draw_deployment(scenario.model, seed);
  } catch (const ScenarioError& e) {
    // Same issues, located in the scenario's file.
    std::vector<ScenarioIssue> located;
    for (const ScenarioIssue& issue : e.issues()) located.push_back(scenario.issue_at(issue.key_path, issue.message));
    throw ScenarioError(std::move(located));
  }
}

}  // namespace flocksim
