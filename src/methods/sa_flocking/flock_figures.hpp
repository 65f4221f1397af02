// Cheng & Wang's end-of-run figures of the whole flock (docs/method-a.md §7),
// on the true state, at a cost that grows with the neighbours, not with N².
#pragma once

#include <vector>

#include "flocksim/core.hpp"

namespace flocksim {

/// V_α^i of eq. (6) for every robot: the eq. (5) terms over the robots within
/// `ranges[i]` (m) of robot i, in index order; every other robot for the paper's
/// unlimited network (docs/method-a.md §A.3).
std::vector<double> flock_v_alpha(const std::vector<Vec3>& positions, double desired_spacing,
                                  const std::vector<double>& ranges);

/// Largest |wrap_angle(h_i − h_j)| over all pairs, rad (0 for fewer than two).
double largest_heading_difference(const std::vector<double>& headings);

/// Each robot's distance to its nearest other robot, m (+inf when alone).
std::vector<double> nearest_neighbour_distances(const std::vector<Vec3>& positions);

}  // namespace flocksim
