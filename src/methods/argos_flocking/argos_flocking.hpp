// ARGoS's foot-bot flocking controller (argos3-examples footbot_flocking),
// restated in SI units (docs/baseline-models.md §C.5): Lennard-Jones flocking over camera
// blobs plus a pull towards one light, turned into wheel speeds by a hysteretic
// turning rule.
#pragma once

#include <Eigen/Core>

#include "flocksim/controller.hpp"
#include "flocksim/model.hpp"
#include "methods/argos_flocking/params.hpp"

namespace flocksim {

/// The turning state of the wheel-speed rule (docs/baseline-models.md §C.5), kept between steps.
enum class TurningMechanism { NoTurn = 0, SoftTurn = 1, HardTurn = 2 };

/// Generalised Lennard-Jones magnitude f(r) = −(G/r)((D/r)^{2E} − (D/r)^E), m/s for r, D
/// in m and G in m²/s: > 0 (towards) beyond D, < 0 (away) inside, 0 at r = D.
double lennard_jones(double r, double target_distance, double gain, double exponent);

/// The hysteretic rule's next state for a heading angle of magnitude abs_angle (rad):
/// HARD → SOFT at or below soft_turn_angle; SOFT → HARD above hard_turn_angle, → NO at
/// or below no_turn_angle; NO → HARD above hard_turn_angle, → SOFT above no_turn_angle
/// (evaluated in that order within one call, as ARGoS does).
TurningMechanism next_turning(TurningMechanism state, double abs_angle, const ArgosFlockingParams& p);

/// Wheel speeds (m/s) for the heading vector h (robot frame, m/s) in turning state `state`.
struct WheelSpeeds {
  double left = 0.0, right = 0.0;
};
WheelSpeeds wheel_speeds(const Eigen::Vector2d& h, TurningMechanism state, double max_speed,
                         const ArgosFlockingParams& p);

/// One foot-bot. It uses only its Observation: the neighbours' relative positions
/// (the camera's blobs: distance and bearing, rotated into the robot frame by its
/// heading), its heading, and the light sensor's reading (Observation::light: the
/// light's direction when the light is in range and not hidden by a body).
class ArgosFlockingController final : public Controller {
 public:
  ArgosFlockingController(const ArgosFlockingParams& params, const RobotSpec& self);
  Decision decide(const Observation& obs) override;
  /// turning (0 NO_TURN, 1 SOFT_TURN, 2 HARD_TURN), blobs (neighbours used), light (1 if the light sensor reads the light).
  void status(std::span<double> out) const override;
  /// Fills blobs and light for the step-0 log row.
  void observe_initial(const Observation& obs) override;

  /// The flocking vector in the robot frame, m/s (mean of f·unit bearing over blobs
  /// closer than factor·D, clamped to max_speed; zero without blobs).
  Eigen::Vector2d flocking_vector(const Observation& obs, int* used = nullptr) const;
  /// The light vector in the robot frame, m/s (unit bearing × light_factor·max_speed; zero without a light reading).
  Eigen::Vector2d light_vector(const Observation& obs) const;
  TurningMechanism turning() const { return turning_; }

 private:
  ArgosFlockingParams p_;
  double max_speed_;
  double wheel_base_;
  TurningMechanism turning_ = TurningMechanism::NoTurn;  // ARGoS's Init()
  int blobs_ = 0;
  bool light_seen_ = false;
};

}  // namespace flocksim
