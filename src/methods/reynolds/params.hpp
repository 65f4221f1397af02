// Boids' parameters (the `reynolds:` section, BASELINES.md C.2), described once by visit().
#pragma once

#include <numbers>

#include "flocksim/params.hpp"

namespace flocksim {

/// Where the optional migration term w_mig·a_mig steers (BASELINES.md C.2, "optional migration").
enum class ReynoldsMigration {
  Velocity = 0,  ///< a_mig = v_mig − p_i, v_mig a parameter vector (no localisation needed)
  Goal = 1,      ///< desired = max_speed·unit(goal − q_i): every robot localises and knows mission.goal
};

/// Parameters of boids in the steering form (Reynolds 1987, 1999; BASELINES.md C.2).
/// Radii written 0 are derived from `scale` by resolve(): r_sep = 1·scale, r_ali = r_coh = 3·scale.
struct ReynoldsParams {
  double scale = 1.0;         ///< body scale L, m, > 0 (ours)
  double r_sep = 0.0;         ///< separation radius, m; 0 = 1·scale
  double r_ali = 0.0;         ///< alignment radius, m; 0 = 3·scale
  double r_coh = 0.0;         ///< cohesion radius, m; 0 = 3·scale
  double fov = 270.0 * std::numbers::pi / 180.0;  ///< field of view (full angle), rad, in (0, 2π] (270°, ours)
  double w_sep = 1.5;         ///< separation weight (ours)
  double w_ali = 1.0;         ///< alignment weight (ours)
  double w_coh = 1.0;         ///< cohesion weight (ours)
  double w_obs = 2.0;         ///< obstacle-avoidance weight (ours)
  double w_mig = 0.0;         ///< migration weight; 0 = no migration
  double look_ahead = 2.0;    ///< avoidance cylinder length / speed, s (ours)
  double avoid_margin = 0.5;  ///< avoidance cylinder radius minus the body radius, m (ours)
  double v_mig_x = 0.0;       ///< migration velocity v_mig, x, m/s
  double v_mig_y = 0.0;       ///< migration velocity v_mig, y, m/s
  double v_mig_z = 0.0;       ///< migration velocity v_mig, z, m/s
  ReynoldsMigration migration = ReynoldsMigration::Velocity;  ///< what the migration term steers toward

  /// Every key of the `reynolds:` section.
  void visit(ParamVisitor& v);
};

}  // namespace flocksim
