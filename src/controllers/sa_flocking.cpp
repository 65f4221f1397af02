#include "flocksim/sa_flocking_controller.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace flocksim {

Eigen::Vector2d c_agent_position(const SaFlockingParams& p, double t) {
  double travelled = std::max(0.0, p.c_agent_speed * t);
  Eigen::Vector2d at = p.c_agent_start;
  for (const Eigen::Vector2d& w : p.c_agent_waypoints) {
    const double leg = (w - at).norm();
    if (travelled <= leg) return leg > 0.0 ? Eigen::Vector2d(at + (w - at) * (travelled / leg)) : at;
    travelled -= leg;
    at = w;
  }
  if (!p.c_agent_waypoints.empty()) return at;  // parked on the last waypoint
  return at + travelled * Eigen::Vector2d(std::cos(p.c_agent_heading), std::sin(p.c_agent_heading));
}

SaFlockingController::SaFlockingController(const SaFlockingParams& params, const RobotSpec& self, double dt,
                                           std::uint64_t seed)
    : p_(params),
      self_(self),
      // Clamped before the conversion: a share period of more than INT_MAX steps
      // (e.g. 1e10 s) would wrap to a negative int and so share every step.
      share_every_steps_(static_cast<int>(std::clamp(std::round(params.share_period / dt), 1.0,
                                                     static_cast<double>(std::numeric_limits<int>::max())))),
      rng_(seed) {}

std::vector<std::vector<Eigen::Vector2d>> SaFlockingController::cluster_points(
    const std::vector<Eigen::Vector2d>& points, double gap) {
  const std::size_t n = points.size();
  std::vector<int> label(n, -1);
  int next = 0;
  for (std::size_t s = 0; s < n; ++s) {
    if (label[s] >= 0) continue;
    label[s] = next;
    std::vector<std::size_t> stack{s};
    while (!stack.empty()) {
      const std::size_t u = stack.back();
      stack.pop_back();
      for (std::size_t v = 0; v < n; ++v)
        if (label[v] < 0 && (points[u] - points[v]).norm() <= gap) {
          label[v] = next;
          stack.push_back(v);
        }
    }
    ++next;
  }
  std::vector<std::vector<Eigen::Vector2d>> groups(static_cast<std::size_t>(next));
  for (std::size_t i = 0; i < n; ++i) groups[static_cast<std::size_t>(label[i])].push_back(points[i]);
  return groups;
}

Decision SaFlockingController::decide(const Observation& obs) {
  Decision out;
  // Robots of Method A localise themselves (they share their positions, SPEC A.2).
  const Vec3 self3 = obs.position.value_or(Vec3::Zero());
  const Eigen::Vector2d self(self3.x(), self3.y());
  const double theta = obs.heading.value_or(0.0);

  for (const Message& m : obs.inbox)
    if (const auto* s = std::get_if<StateShareMsg>(&m.payload)) {
      auto it = heard_.find(m.sender);
      if (it == heard_.end() || it->second.time <= s->time) heard_[m.sender] = *s;
    }
  if (obs.step % share_every_steps_ == 0)
    out.outbox.push_back({-1, kBroadcast, StateShareMsg{self3, theta, obs.speed, obs.time}});

  // The neighbour set A_i: every robot whose shared state has arrived (stale by up to T_share).
  PotentialInputs inputs;
  double speed_sum = 0.0;
  for (const auto& [id, s] : heard_) {
    inputs.neighbours.emplace_back(s.position.x(), s.position.y());
    speed_sum += s.speed;
  }
  std::vector<Eigen::Vector2d> points;
  points.reserve(obs.obstacle_echoes.size());
  for (const Vec3& e : obs.obstacle_echoes) points.emplace_back(self.x() + e.x(), self.y() + e.y());
  inputs.obstacle_point_groups = cluster_points(points, p_.obstacle_cluster_gap);
  if (p_.c_agent) inputs.c_agent = c_agent_position(p_, obs.time);

  target_ = anneal(self, inputs, p_.search, rng_);  // Algorithm 1
  // The logged V_α (status only): over A_i, or, before any shared state has
  // arrived (the decision at step 0), over the sensed neighbours, so that the
  // log does not drop to 0 between the initial state and the first shares.
  status_neighbours_ = static_cast<int>(heard_.size());
  if (heard_.empty() && !obs.neighbours.empty()) {
    PotentialInputs sensed = inputs;
    for (const NeighbourReading& r : obs.neighbours)
      sensed.neighbours.emplace_back(self.x() + r.relative_position.x(), self.y() + r.relative_position.y());
    status_neighbours_ = static_cast<int>(obs.neighbours.size());
    potential_ = evaluate_potential(self, sensed, p_.search);
  } else {
    potential_ = evaluate_potential(self, inputs, p_.search);
  }

  const UnicyclePose pose{self.x(), self.y(), theta};
  const double mean_speed = heard_.empty() ? obs.speed : speed_sum / static_cast<double>(heard_.size());
  const double heading_error = wrap_angle(theta - std::atan2(target_.y() - self.y(), target_.x() - self.x()));
  out.command.turn_rate = heading_law(pose, obs.speed, target_, p_.k_w, p_.rho_min);            // eq. (15)
  if (p_.idle_heading_consensus && (self - target_).norm() < p_.rho_min && !heard_.empty()) {
    // No better point was found, so eq. (15) has no direction to follow; rather
    // than keep a stale heading, align with the shared headings of the flock.
    double c = 0.0, s = 0.0;
    for (const auto& [id, h] : heard_) {
      c += std::cos(h.heading);
      s += std::sin(h.heading);
    }
    if (std::hypot(c, s) > 1e-9) out.command.turn_rate = -p_.k_w * wrap_angle(theta - std::atan2(s, c));
  }
  if (p_.speed_regulate) {
    // eq. (17) can only raise speeds; this variant tracks a reference and slows
    // down when r* lies behind, so the flock can settle around a moving c-agent.
    const double v_ref = p_.c_agent ? p_.c_agent_speed : mean_speed;
    out.command.forward_speed =
        std::clamp(v_ref + p_.k_regulate * (self - target_).norm() * std::cos(heading_error), 0.0, p_.v_max);
  } else {
    out.command.forward_speed = speed_law(mean_speed, (self - target_).norm(), p_.k_v, p_.v_max,  // eq. (17)
                                          heading_error, p_.speed_cos_scaled);
  }
  return out;
}

void SaFlockingController::observe_initial(const Observation& obs) {
  // Eqs. (6), (9) on the initial state, as the robot sees it: its sensed
  // neighbours stand in for A_i (empty until the first shares arrive); no
  // target is chosen yet, so r* is the robot's own position.
  const Vec3 self3 = obs.position.value_or(Vec3::Zero());
  const Eigen::Vector2d self(self3.x(), self3.y());
  PotentialInputs inputs;
  for (const NeighbourReading& r : obs.neighbours)
    inputs.neighbours.emplace_back(self.x() + r.relative_position.x(), self.y() + r.relative_position.y());
  std::vector<Eigen::Vector2d> points;
  for (const Vec3& e : obs.obstacle_echoes) points.emplace_back(self.x() + e.x(), self.y() + e.y());
  inputs.obstacle_point_groups = cluster_points(points, p_.obstacle_cluster_gap);
  if (p_.c_agent) inputs.c_agent = c_agent_position(p_, obs.time);
  potential_ = evaluate_potential(self, inputs, p_.search);
  target_ = self;
  status_neighbours_ = static_cast<int>(obs.neighbours.size());
}

void SaFlockingController::status(std::span<double> out) const {
  out[0] = potential_.alpha;
  out[1] = potential_.beta;
  out[2] = target_.x();
  out[3] = target_.y();
  out[4] = static_cast<double>(status_neighbours_);
}

}  // namespace flocksim
