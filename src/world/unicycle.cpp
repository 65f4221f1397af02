#include "flocksim/unicycle.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace flocksim {

namespace {

constexpr double kPi = std::numbers::pi;

// sin(u)/u without the 0/0 at u = 0: below 1e-4 the two-term series is exact
// to ~1e-18, far below double resolution of the result.
double sinc(double u) {
  if (std::abs(u) < 1e-4) return 1.0 - u * u / 6.0;
  return std::sin(u) / u;
}

}  // namespace

double wrap_angle(double a) {
  // std::remainder is exact and lands in [−π, π]; move the closed end to +π.
  const double r = std::remainder(a, 2.0 * kPi);
  return r <= -kPi ? r + 2.0 * kPi : r;
}

WheelCommand saturate_wheels(double v, double omega, const UnicycleParams& params) {
  if (!(params.wheel_base > 0.0) || !std::isfinite(params.wheel_base))
    throw std::invalid_argument("saturate_wheels: wheel_base must be finite and > 0, got " +
                                std::to_string(params.wheel_base));
  if (!(params.wheel_max_speed > 0.0) || !std::isfinite(params.wheel_max_speed))
    throw std::invalid_argument("saturate_wheels: wheel_max_speed must be finite and > 0, got " +
                                std::to_string(params.wheel_max_speed));
  if (!std::isfinite(v) || !std::isfinite(omega))
    throw std::invalid_argument("saturate_wheels: command (v, omega) must be finite");

  // Each wheel is limited on its own, as the motor controllers do; recomputing
  // (v, ω) afterwards makes the command report what the robot will really do.
  const double half_track = 0.5 * params.wheel_base;
  const double limit = params.wheel_max_speed;
  const double right = std::clamp(v + omega * half_track, -limit, limit);
  const double left = std::clamp(v - omega * half_track, -limit, limit);
  return {0.5 * (right + left), (right - left) / params.wheel_base};
}

UnicyclePose integrate_arc(const UnicyclePose& pose, double v, double omega, double dt) {
  if (!(dt >= 0.0) || !std::isfinite(dt))
    throw std::invalid_argument("integrate_arc: dt must be finite and >= 0, got " + std::to_string(dt));

  // Exact solution of eq. (4) for constant (v, ω): the robot moves along the
  // chord of its arc, of length v·dt·sinc(ω·dt/2), in the direction of the mean
  // heading θ + ω·dt/2. This equals x + v/ω (sin(θ+ωdt) − sin θ), y − v/ω
  // (cos(θ+ωdt) − cos θ), and tends to the straight line smoothly as ω → 0.
  const double turn = omega * dt;
  const double half = 0.5 * turn;
  const double chord = v * dt * sinc(half);
  const double mid_heading = pose.theta + half;
  return {pose.x + chord * std::cos(mid_heading), pose.y + chord * std::sin(mid_heading),
          wrap_angle(pose.theta + turn)};
}

}  // namespace flocksim
