#include "methods/argos_flocking/argos_flocking.hpp"

#include <algorithm>
#include <cmath>

#include "flocksim/unicycle.hpp"

namespace flocksim {

double lennard_jones(double r, double target_distance, double gain, double exponent) {
  const double x = std::pow(target_distance / r, exponent);
  return -gain / r * (x * x - x);
}

TurningMechanism next_turning(TurningMechanism state, double abs_angle, const ArgosFlockingParams& p) {
  // The three tests follow one another within a step (ARGoS's
  // SetWheelSpeedsFromVector), so HARD can fall to SOFT and then to NO at once.
  if (state == TurningMechanism::HardTurn && abs_angle <= p.soft_turn_angle) state = TurningMechanism::SoftTurn;
  if (state == TurningMechanism::SoftTurn) {
    if (abs_angle > p.hard_turn_angle)
      state = TurningMechanism::HardTurn;
    else if (abs_angle <= p.no_turn_angle)
      state = TurningMechanism::NoTurn;
  }
  if (state == TurningMechanism::NoTurn) {
    if (abs_angle > p.hard_turn_angle)
      state = TurningMechanism::HardTurn;
    else if (abs_angle > p.no_turn_angle)
      state = TurningMechanism::SoftTurn;
  }
  return state;
}

WheelSpeeds wheel_speeds(const Eigen::Vector2d& h, TurningMechanism state, double max_speed,
                         const ArgosFlockingParams& p) {
  const double angle = std::atan2(h.y(), h.x());
  const double base = std::min(h.norm(), max_speed);
  double inner = base, outer = base;
  if (state == TurningMechanism::SoftTurn) {
    // f = (90° − |angle|)/90°: inner wheel base·f, outer base·(2 − f) (docs/baseline-models.md §C.5).
    const double f = (p.hard_turn_angle - std::abs(angle)) / p.hard_turn_angle;
    inner = base * f;
    outer = base * (2.0 - f);
  } else if (state == TurningMechanism::HardTurn) {
    inner = -max_speed;
    outer = max_speed;
  }
  // Turning left (angle > 0) slows the left wheel.
  return angle > 0.0 ? WheelSpeeds{inner, outer} : WheelSpeeds{outer, inner};
}

ArgosFlockingController::ArgosFlockingController(const ArgosFlockingParams& params, const RobotSpec& self)
    : p_(params), max_speed_(self.max_speed), wheel_base_(self.wheel_base) {}

Eigen::Vector2d ArgosFlockingController::flocking_vector(const Observation& obs, int* used) const {
  // The camera reports each blob's distance and bearing in the robot frame; the
  // engine's reading is world-aligned, so it is rotated by the robot's heading.
  const double theta = obs.heading.value_or(0.0);
  const double c = std::cos(-theta), s = std::sin(-theta);
  const double cutoff = p_.blob_range_factor * p_.target_distance;
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  int n = 0;
  for (const NeighbourReading& r : obs.neighbours) {
    if (!(r.distance < cutoff) || !(r.distance > 0.0)) continue;
    const Eigen::Vector2d d = r.relative_position.head<2>();
    const Eigen::Vector2d body(c * d.x() - s * d.y(), s * d.x() + c * d.y());
    const double norm = body.norm();
    if (!(norm > 0.0)) continue;
    sum += lennard_jones(r.distance, p_.target_distance, p_.gain, p_.exponent) * (body / norm);
    ++n;
  }
  if (used) *used = n;
  if (n == 0) return Eigen::Vector2d::Zero();
  sum /= n;
  const double len = sum.norm();
  if (len > max_speed_) sum *= max_speed_ / len;
  return sum;
}

Eigen::Vector2d ArgosFlockingController::light_vector(const Observation& obs) const {
  // No reading (out of range or hidden) leaves the light vector zero, as ARGoS's
  // VectorToLight does when every ring reading is 0. ARGoS takes the direction from
  // the 24-photodiode ring's weighted sum, which departs from the true bearing by
  // less than 0.02° (docs/baseline-models.md §C.5): the bearing itself is used.
  if (!obs.light) return Eigen::Vector2d::Zero();
  const Eigen::Vector2d to = obs.light->head<2>();
  if (!(to.norm() > 0.0)) return Eigen::Vector2d::Zero();
  const double bearing = wrap_angle(std::atan2(to.y(), to.x()) - obs.heading.value_or(0.0));
  return p_.light_factor * max_speed_ * Eigen::Vector2d(std::cos(bearing), std::sin(bearing));
}

Decision ArgosFlockingController::decide(const Observation& obs) {
  light_seen_ = obs.light.has_value();
  const Eigen::Vector2d h = light_vector(obs) + flocking_vector(obs, &blobs_);
  turning_ = next_turning(turning_, std::abs(std::atan2(h.y(), h.x())), p_);
  const WheelSpeeds w = wheel_speeds(h, turning_, max_speed_, p_);
  Decision d;
  d.command.forward_speed = 0.5 * (w.left + w.right);
  d.command.turn_rate = (w.right - w.left) / wheel_base_;
  return d;
}

void ArgosFlockingController::status(std::span<double> out) const {
  out[0] = static_cast<double>(turning_);
  out[1] = static_cast<double>(blobs_);
  out[2] = light_seen_ ? 1.0 : 0.0;
}

void ArgosFlockingController::observe_initial(const Observation& obs) {
  light_seen_ = obs.light.has_value();
  (void)flocking_vector(obs, &blobs_);
}

}  // namespace flocksim
