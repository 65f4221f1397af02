#include "methods/vicsek/vicsek_controller.hpp"

#include <cmath>

#include "flocksim/unicycle.hpp"

namespace flocksim {

std::optional<double> vicsek_mean_heading(const Vec3& own, const std::vector<NeighbourReading>& neighbours,
                                          double radius) {
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  auto add = [&sum](const Vec3& v) {
    const double speed = v.head<2>().norm();
    if (speed > 1e-12) sum += v.head<2>() / speed;
  };
  add(own);
  // ‖x_j − x_i‖ ≤ r (C.3). The engine senses distance < range, so a neighbour
  // at exactly r is never handed over: a measure-zero difference.
  for (const NeighbourReading& n : neighbours)
    if (n.distance <= radius) add(n.velocity);
  if (sum.norm() < 1e-12) return std::nullopt;
  return std::atan2(sum.y(), sum.x());
}

VicsekController::VicsekController(const VicsekParams& params, double radius, std::uint64_t seed)
    : eta_(params.eta), radius_(radius), rng_(seed) {}

Decision VicsekController::decide(const Observation& obs) {
  neighbours_ = 0.0;
  for (const NeighbourReading& n : obs.neighbours)
    if (n.distance <= radius_) neighbours_ += 1.0;
  // Constant-speed robots report their velocity; without it (other kinematics)
  // the own heading is the last one commanded.
  const Vec3 own = obs.velocity.value_or(Vec3(std::cos(heading_), std::sin(heading_), 0.0));
  // No mean heading (cancelling neighbours): keep the own one, then add the noise.
  const double mean = vicsek_mean_heading(own, obs.neighbours, radius_).value_or(std::atan2(own.y(), own.x()));
  // θ_i(t+Δt) = arg(Σ …) + Δθ_i, Δθ_i ~ U[−η/2, η/2]: one draw per robot per step.
  heading_ = wrap_angle(mean + rng_.uniform(-0.5 * eta_, 0.5 * eta_));
  Decision d;
  d.command.direction = Vec3(std::cos(heading_), std::sin(heading_), 0.0);
  return d;
}

void VicsekController::status(std::span<double> out) const {
  out[0] = neighbours_;
  out[1] = heading_;
}

}  // namespace flocksim
