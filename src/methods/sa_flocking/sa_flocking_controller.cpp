#include "methods/sa_flocking/sa_flocking_controller.hpp"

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

SaFlockingParams sa_flocking_defaults(SaMode mode) {
  SaFlockingParams p;  // the struct's defaults are the paper's mechanics
  p.mode = mode;
  if (mode == SaMode::Paper) {
    // A sonar gives points, not obstacle identities: every echo is its own obstacle k of eq. (9).
    p.obstacle_cluster_gap = 0.0;
    return p;
  }
  // Every addition beyond the paper, measured in docs/method-a.md §10.
  p.k_w = 0.5;
  p.rho_min = 0.25;
  p.obstacle_cluster_gap = 0.3;
  p.neighbour_expiry = 3.0 * p.share_period;
  p.robot_echo_filter = true;
  p.safety = true;
  p.obstacle_distance_surface = true;  // the offset itself is the body radius, set by resolve()
  p.alignment = true;
  p.alignment_jitter = 8.0;
  p.alignment_gate_symmetric = false;
  p.alignment_blocked = true;
  p.alignment_stalled = true;
  p.alignment_reach = 16.0;
  p.speed_headroom = 0.8;
  return p;
}

std::vector<Eigen::Vector2d> SaFlockingController::predicted_neighbours(double now) const {
  std::vector<Eigen::Vector2d> out;
  out.reserve(heard_.size());
  for (const auto& [id, s] : heard_) {
    // Dead reckoning from the shared pose: the state is up to T_share (plus delay) old.
    const double age = std::max(0.0, now - s.time);
    out.emplace_back(s.position.x() + s.speed * age * std::cos(s.heading),
                     s.position.y() + s.speed * age * std::sin(s.heading));
  }
  return out;
}

Decision SaFlockingController::decide(const Observation& obs) {
  Decision out;
  // Robots of Method A localise themselves (they share their positions, docs/method-a.md §A.2).
  const Vec3 self3 = obs.position.value_or(Vec3::Zero());
  const Eigen::Vector2d self(self3.x(), self3.y());
  const double theta = obs.heading.value_or(0.0);

  for (const Message& m : obs.inbox)
    if (const auto* s = m.payload.get_if<StateShareMsg>()) {
      auto it = heard_.find(m.sender);
      if (it == heard_.end() || it->second.time <= s->time) heard_[m.sender] = *s;
    }
  // A robot that stopped sharing (out of range, powered off) must not stay in A_i
  // at its last position for ever: past the expiry it leaves the neighbour set.
  if (p_.neighbour_expiry > 0.0)
    std::erase_if(heard_, [&](const auto& kv) { return obs.time - kv.second.time > p_.neighbour_expiry; });
  // A finite range keeps A_i local, so a step costs O(k), not O(N), per robot.
  if (p_.neighbour_range > 0.0)
    std::erase_if(heard_, [&](const auto& kv) {
      return (Eigen::Vector2d(kv.second.position.x(), kv.second.position.y()) - self).squaredNorm() > p_.neighbour_range * p_.neighbour_range;
    });
  if (obs.step % share_every_steps_ == 0)
    out.outbox.push_back({-1, kBroadcast, StateShareMsg{self3, theta, obs.speed, obs.time}});

  // The neighbour set A_i: every robot whose shared state has arrived (stale by up to T_share).
  PotentialInputs inputs;
  double speed_sum = 0.0;
  for (const auto& [id, s] : heard_) {
    inputs.neighbours.emplace_back(s.position.x(), s.position.y());
    speed_sum += s.speed;
  }
  const bool need_prediction = p_.robot_echo_filter || p_.safety;
  const std::vector<Eigen::Vector2d> predicted =
      need_prediction ? predicted_neighbours(obs.time) : std::vector<Eigen::Vector2d>{};
  std::vector<Eigen::Vector2d> points;
  points.reserve(obs.obstacle_echoes.size());
  robot_echoes_ = 0;
  for (const Vec3& e : obs.obstacle_echoes) {
    const Eigen::Vector2d q(self.x() + e.x(), self.y() + e.y());
    if (p_.robot_echo_filter) {
      // An echo on the body of a robot whose position was shared is that robot:
      // it is already in V_α, and as an obstacle it would repel twice.
      const double reach = self_.body_radius + p_.robot_echo_margin;
      bool robot = false;
      for (const Eigen::Vector2d& n : predicted) robot = robot || (q - n).squaredNorm() < reach * reach;
      if (robot) {
        ++robot_echoes_;
        continue;
      }
    }
    points.push_back(q);
  }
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
  const double sa_reach = (target_ - self).norm();  // before the safety layer pulls r* back
  if (p_.safety) target_ = safe_target(self, target_, predicted);

  const UnicyclePose pose{self.x(), self.y(), theta};
  const double mean_speed = heard_.empty() ? obs.speed : speed_sum / static_cast<double>(heard_.size());
  const double heading_error = wrap_angle(theta - std::atan2(target_.y() - self.y(), target_.x() - self.x()));
  out.command.turn_rate = heading_law(pose, obs.speed, target_, p_.k_w, p_.rho_min);            // eq. (15)
  if (p_.alignment && p_.alignment_jitter > 0.0 && p_.search.proposal == SaParams::Proposal::Symmetric) {
    // A symmetric search's target that churns from one decision to the next (in a
    // dense blob) says nothing about where to go; its jitter lengthens the lever.
    // The paper's proposal is left alone: its jumps (the last downhill move, 2–3 m)
    // are the flock's drift, and lengthening the lever there costs mobilesim runs.
    constexpr double kJitterWeight = 0.1;  // per decision: a mean over about ten periods
    const Eigen::Vector2d delta = target_ - self;
    if (last_delta_) target_jitter_ += kJitterWeight * ((delta - *last_delta_).norm() - target_jitter_);
    last_delta_ = delta;
  }
  aligned_ = p_.alignment && settled(self) && !(potential_.beta > p_.alignment_obstacle_hold);
  if (aligned_) {
    // Eq. (15) alone has no term that makes headings agree: a target inside the
    // dead band keeps a stale heading, and the search's jitter turns robots at
    // random. A settled robot clear of obstacles aims instead at r* pushed
    // alignment_lever along the flock's heading (docs/method-a.md §11).
    const Eigen::Vector2d ref = alignment_heading(obs.time);
    if (ref.squaredNorm() > 0.0) {
      const Eigen::Vector2d delta = target_ - self;
      const Eigen::Vector2d e = delta.norm() < p_.rho_min ? Eigen::Vector2d::Zero() : delta;
      double lever = std::max(p_.alignment_lever, p_.alignment_jitter * target_jitter_);
      if (p_.alignment_reach > 0.0 && !p_.c_agent && p_.search.proposal == SaParams::Proposal::Symmetric &&
          gate_potential(self) <= p_.alignment_gate)
        // Without a group objective a symmetric search re-forms the lattice for ever, and
        // its 0.4–1.6 m targets would swing the headings with it; the flock's heading is
        // the only direction such a flock has, so for a robot already among its neighbours
        // (the gate's test) the target only bends the aim. A straggler still steers at r*.
        lever = std::max(lever, p_.alignment_reach * e.norm());
      out.command.turn_rate = heading_law(pose, obs.speed, self + e + lever * ref, p_.k_w, p_.rho_min);
    }
  }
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
    // Eq. (17) only ever adds to the neighbours' mean, so a flock without a group objective
    // ratchets up to v_max, where a robot that fell behind its target can no longer catch
    // up except by turning; the headroom leaves it the speed to do so.
    // A c-agent sets the pace itself (k_c pulls every target toward it), so it is left alone.
    const double consensus = p_.c_agent ? mean_speed : std::min(mean_speed, p_.speed_headroom * p_.v_max);
    out.command.forward_speed = speed_law(consensus, (self - target_).norm(), p_.k_v, p_.v_max,  // eq. (17)
                                          heading_error, p_.speed_cos_scaled);
  }
  if (p_.safety) {
    const double cap = safe_speed(self, theta, predicted, obs.obstacle_echoes);
    out.command.forward_speed = std::min(out.command.forward_speed, cap);
  }
  if (p_.alignment_blocked) {
    // A robot the safety layer holds short of its SA target (as the search chose it,
    // before safe_target pulled it back) cannot reach it; facing it only fans the
    // jammed flock's headings out. A unicycle can still turn in place.
    // Stopped beside an obstacle with nothing better to go to (r* within the dead band),
    // eq. (15) keeps whatever heading the obstacle stopped it with, and the alignment
    // law holds off there (alignment_obstacle_hold): with alignment_stalled it is held too.
    const bool stopped = out.command.forward_speed < p_.alignment_blocked_speed;
    const bool held = stopped && (sa_reach >= p_.rho_min ||
                                  (p_.alignment_stalled && potential_.beta > p_.alignment_obstacle_hold));
    held_decisions_ = held ? held_decisions_ + 1 : 0;
    if (held_decisions_ >= p_.alignment_blocked_periods && !heard_.empty()) {
      double c = 0.0, s = 0.0;
      for (const auto& [id, h] : heard_) {
        c += std::cos(h.heading);
        s += std::sin(h.heading);
      }
      if (std::hypot(c, s) > 1e-9) out.command.turn_rate = -p_.k_w * wrap_angle(theta - std::atan2(s, c));
    }
  }
  return out;
}

bool SaFlockingController::settled(const Eigen::Vector2d& self) const {
  if (heard_.empty()) return false;
  if (p_.alignment_gate <= 0.0) return true;
  if (!p_.alignment_gate_symmetric && p_.search.proposal == SaParams::Proposal::Symmetric) return true;
  // A robot still far from its neighbours is mid-contraction: its kept heading is
  // what lets the flock close up (the paper's proposal cannot step back), so it
  // does not align yet.
  return gate_potential(self) <= p_.alignment_gate;
}

double SaFlockingController::gate_potential(const Eigen::Vector2d& self) const {
  // Only the nearest neighbours count, so that the gate means the same in a flock of 5 and of 30.
  if (heard_.empty()) return kInfinity;
  std::vector<double> v;
  v.reserve(heard_.size());
  for (const auto& [id, s] : heard_)
    v.push_back(inter_robot_potential((Eigen::Vector2d(s.position.x(), s.position.y()) - self).norm(),
                                      p_.search.desired_spacing));
  const std::size_t k = std::min(v.size(), static_cast<std::size_t>(p_.alignment_neighbours));
  std::partial_sort(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return std::accumulate(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), 0.0) / static_cast<double>(k);
}

Eigen::Vector2d SaFlockingController::alignment_heading(double now) const {
  Eigen::Vector2d h = Eigen::Vector2d::Zero();
  for (const auto& [id, s] : heard_) h += Eigen::Vector2d(std::cos(s.heading), std::sin(s.heading));
  if (!heard_.empty()) h /= static_cast<double>(heard_.size());
  if (p_.c_agent && p_.alignment_c_agent > 0.0) {
    // The group objective is known to every robot: its direction of travel now.
    const Eigen::Vector2d d = c_agent_position(p_, now + 1.0) - c_agent_position(p_, now);
    if (d.norm() > 1e-12) h += p_.alignment_c_agent * d.normalized();
  }
  const double n = h.norm();
  return n > 1e-9 ? Eigen::Vector2d(h / n) : Eigen::Vector2d::Zero();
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

Eigen::Vector2d SaFlockingController::safe_target(const Eigen::Vector2d& self, const Eigen::Vector2d& target,
                                                  const std::vector<Eigen::Vector2d>& neighbours) const {
  // A target is safe if it brings no neighbour closer than safety_distance, or,
  // for a neighbour already closer, no closer than now (so moving away stays allowed).
  auto safe = [&](const Eigen::Vector2d& p) {
    for (const Eigen::Vector2d& n : neighbours) {
      const double limit = std::min(p_.safety_distance, (self - n).norm());
      if ((p - n).norm() < limit) return false;
    }
    return true;
  };
  // Pulled back along self → r* to the farthest safe point (ten samples), else
  // self, where eq. (15) keeps the heading and the speed cap holds the robot.
  constexpr int kSamples = 10;
  for (int k = kSamples; k >= 1; --k) {
    const Eigen::Vector2d p = self + (target - self) * (static_cast<double>(k) / kSamples);
    if (safe(p)) return p;
  }
  return self;
}

double SaFlockingController::safe_speed(const Eigen::Vector2d& self, double theta,
                                        const std::vector<Eigen::Vector2d>& neighbours,
                                        const std::vector<Vec3>& echoes) const {
  // A unicycle closes on a body only through its forward speed: with the component
  // v·cos φ toward each close neighbour limited to (gap)/safety_time, two robots
  // together close the gap at most exponentially and never reach safety_distance.
  const Eigen::Vector2d h(std::cos(theta), std::sin(theta));
  double cap = kInfinity;
  auto limit = [&](const Eigen::Vector2d& rel, double stop) {
    const double r = rel.norm();
    if (!(r > 1e-12)) return;
    const double c = rel.dot(h) / r;  // cos φ
    if (c <= 0.0) return;             // behind: driving forward opens the gap
    cap = std::min(cap, std::max(0.0, r - stop) / (p_.safety_time * c));
  };
  for (const Eigen::Vector2d& n : neighbours) limit(n - self, p_.safety_distance);
  // The sonar is fresh where shared states are stale, and it also sees robots
  // missing from A_i (silent, expired) and obstacles: an echo is a body surface.
  for (const Vec3& e : echoes) limit(Eigen::Vector2d(e.x(), e.y()), p_.safety_distance - self_.body_radius);
  return cap;
}

void SaFlockingController::status(std::span<double> out) const {
  out[0] = potential_.alpha;
  out[1] = potential_.beta;
  out[2] = target_.x();
  out[3] = target_.y();
  out[4] = static_cast<double>(status_neighbours_);
}

}  // namespace flocksim
