// Initial positions of a run, drawn from its model and seed.
#pragma once

#include <cstdint>
#include <vector>

#include "flocksim/model.hpp"

namespace flocksim {

/// Draws the initial positions for `seed`. With `region: periodic_box` every
/// robot is uniform in the world's periodic box (the leader's coordinate on an
/// open axis; redrawn only on an obstacle overlap, never for connectivity:
/// Vicsek et al. 1995's initial condition). Otherwise (docs/method-b.md §B.7): the leader (if any) at its
/// start, the other robots uniform in the cube around it, redrawn until the
/// neighbour graph (the shortest radio range, line of sight) is connected and no
/// robot overlaps an obstacle; explicit positions are returned as they are.
/// With deployment.no_overlap every drawn robot is drawn again, in id order, while its
/// body overlaps one placed before it (the leader first), up to max_redraws draws each,
/// and written positions must not overlap.
/// Throws ScenarioError (errors.hpp) at `swarm.deployment` when max_redraws draws all fail.
std::vector<Vec3> draw_deployment(const Model& model, std::uint64_t seed);

/// The initial headings θ_i, rad, one per robot: uniform in [−π, π) from the
/// seed's own stream (kStreamHeadings) when deployment.random_headings, else
/// deployment.headings as written (missing entries 0).
std::vector<double> draw_headings(const Model& model, std::uint64_t seed);

}  // namespace flocksim
