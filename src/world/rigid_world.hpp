// world.physics: rigid — differential-drive robots as rigid discs in Chipmunk,
// the 2D engine of ARGoS's dynamics2d (docs/architecture.md "Rigid-body physics").
//
// Each robot is a dynamic circle body dragged by a kinematic control body
// through a pivot joint (max force) and a gear joint (max torque), both with
// their position correction off, so the body follows the control body's
// velocity only as far as those limits and the contacts allow. Obstacles are
// static shapes: their cut by the plane z = 0. The engine is stepped on one
// thread, in one place (Simulation::end_step), so a run is the same at any
// thread count.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "flocksim/core.hpp"
#include "flocksim/model.hpp"

namespace flocksim {

/// Why `model` cannot run with world.physics: rigid ("" if it can): every robot
/// differential drive, an open world, and every obstacle with a proper cut by z = 0.
std::string rigid_physics_problem(const Model& model);

/// One run's Chipmunk space: the robots' bodies, their drives and the static obstacles.
class RigidWorld {
 public:
  /// Bodies at `positions` (x, y; m) facing `headings` (rad), at rest. Throws
  /// std::invalid_argument with rigid_physics_problem's reason.
  RigidWorld(const Model& model, const std::vector<Vec3>& positions, const std::vector<double>& headings);
  ~RigidWorld();
  RigidWorld(const RigidWorld&) = delete;
  RigidWorld& operator=(const RigidWorld&) = delete;

  /// Robot i's drive for the next control step, as ARGoS's differential steering
  /// sets it at the start of a tick: forward speed v (m/s) along the body's
  /// current heading plus `extra` (m/s, world frame: drift, process noise), and
  /// turn rate omega (rad/s), held for all the sub-steps.
  void drive(int i, double v, double omega, const Eigen::Vector2d& extra);
  /// Advances the space by dt (s) in model.rigid.iterations equal sub-steps.
  void step(double dt);

  /// Robot i's centre (x, y), m.
  Eigen::Vector2d position(int i) const;
  /// Robot i's body angle, rad (not wrapped).
  double angle(int i) const;
  /// Robot i's linear velocity (x, y), m/s.
  Eigen::Vector2d velocity(int i) const;
  /// Puts robot i back at (x, y) and angle (rad) at rest, for the divergence guard.
  void reset_body(int i, const Eigen::Vector2d& p, double angle);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace flocksim
