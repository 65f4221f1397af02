// Test-only synchronous harness for the Method B controllers: free space, no
// obstacles, an ideal radio. It runs the controllers exactly as the contract
// says (Observation in, Decision out) without the real simulator, so protocol
// tests do not depend on the world/sensing/medium code.
#pragma once

#include <algorithm>
#include <memory>
#include <utility>
#include <vector>

#include "methods/leader_flocking/leader_flocking.hpp"

namespace flocksim::test {

class KimHarness {
 public:
  /// Robots 0..N−2 are followers at positions[0..N−2], robot N−1 the leader.
  KimHarness(const LeaderFlockingParams& params, std::vector<Vec3> positions, const Vec3& goal, double dt = 1.0,
             double max_speed = 3.0)
      : positions_(std::move(positions)), dt_(dt) {
    const int n = static_cast<int>(positions_.size());
    for (int i = 0; i < n; ++i) {
      RobotSpec spec;
      spec.id = i;
      spec.max_speed = max_speed;
      spec.leader = i == n - 1;
      spec.localised = spec.leader;
      spec.sensing_range = spec.leader ? params.leader_range : params.follower_range;
      spec.comm_range = spec.sensing_range;
      spec.sonar_range = spec.leader ? params.sonar_range : 0.0;
      specs_.push_back(spec);
      if (spec.leader) {
        auto c = std::make_unique<KimLeader>(params, spec, n, goal, dt);
        leader_ = c.get();
        controllers_.push_back(std::move(c));
      } else {
        auto c = std::make_unique<KimFollower>(params, spec, n - 1, dt);
        followers_.push_back(c.get());
        controllers_.push_back(std::move(c));
      }
    }
    inboxes_.resize(static_cast<std::size_t>(n));
    commands_.assign(static_cast<std::size_t>(n), Vec3::Zero());
  }

  /// Move robots with their commanded velocity after each round.
  bool integrate = false;
  /// σ of the N(0, σ²I) position noise added when integrating, m.
  double noise_sigma = 0.0;
  /// Independent drop probability of every delivery.
  double loss_probability = 0.0;
  /// Robots whose outgoing messages are all dropped (a "silenced" radio).
  std::vector<int> muted;

  int size() const { return static_cast<int>(positions_.size()); }
  int leader_id() const { return size() - 1; }
  int step() const { return step_; }
  double dt() const { return dt_; }
  KimLeader& leader() { return *leader_; }
  KimFollower& follower(int i) { return *followers_.at(static_cast<std::size_t>(i)); }
  std::vector<Vec3>& positions() { return positions_; }
  /// Commands of the last round (before saturation), m/s.
  const std::vector<Vec3>& commands() const { return commands_; }
  /// Messages each robot will read in the next round.
  const std::vector<std::vector<Message>>& inboxes() const { return inboxes_; }

  /// The observation robot i gets from the current snapshot.
  Observation observe(int i) const {
    Observation obs;
    obs.self = i;
    obs.step = step_;
    obs.time = step_ * dt_;
    obs.dt = dt_;
    const RobotSpec& s = specs_[static_cast<std::size_t>(i)];
    if (s.localised) obs.position = positions_[static_cast<std::size_t>(i)];
    for (int j = 0; j < size(); ++j) {
      if (j == i) continue;
      const Vec3 rel = positions_[static_cast<std::size_t>(j)] - positions_[static_cast<std::size_t>(i)];
      if (rel.norm() < s.sensing_range) obs.neighbours.push_back({j, rel, rel.norm()});
    }
    obs.inbox = inboxes_[static_cast<std::size_t>(i)];
    return obs;
  }

  /// One synchronous round: everyone decides from the same snapshot, messages
  /// are delivered for the next round, then (optionally) everyone moves.
  void round() {
    const int n = size();
    std::vector<Decision> decisions(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i) decisions[static_cast<std::size_t>(i)] = controllers_[static_cast<std::size_t>(i)]->decide(observe(i));

    std::vector<std::vector<Message>> next(static_cast<std::size_t>(n));
    for (int s = 0; s < n; ++s) {
      if (std::find(muted.begin(), muted.end(), s) != muted.end()) continue;
      const double range = specs_[static_cast<std::size_t>(s)].comm_range;
      for (Message m : decisions[static_cast<std::size_t>(s)].outbox) {
        m.sender = s;
        for (int r = 0; r < n; ++r) {
          if (r == s || (m.receiver != kBroadcast && m.receiver != r)) continue;
          if ((positions_[static_cast<std::size_t>(r)] - positions_[static_cast<std::size_t>(s)]).norm() >= range) continue;
          if (loss_probability > 0.0 && rng_.uniform() < loss_probability) continue;
          next[static_cast<std::size_t>(r)].push_back(m);
        }
      }
    }
    inboxes_ = std::move(next);

    for (int i = 0; i < n; ++i) {
      Vec3 v = decisions[static_cast<std::size_t>(i)].command.velocity;
      commands_[static_cast<std::size_t>(i)] = v;
      if (!integrate) continue;
      const double smax = specs_[static_cast<std::size_t>(i)].max_speed;
      if (v.norm() > smax) v *= smax / v.norm();
      positions_[static_cast<std::size_t>(i)] += dt_ * v;
      if (noise_sigma > 0.0) positions_[static_cast<std::size_t>(i)] += noise_sigma * Vec3(rng_.normal(), rng_.normal(), rng_.normal());
    }
    ++step_;
  }

  void seed(std::uint64_t s) { rng_ = Rng(s); }

 private:
  std::vector<Vec3> positions_;
  double dt_;
  std::vector<RobotSpec> specs_;
  std::vector<std::unique_ptr<Controller>> controllers_;
  std::vector<KimFollower*> followers_;
  KimLeader* leader_ = nullptr;
  std::vector<std::vector<Message>> inboxes_;
  std::vector<Vec3> commands_;
  int step_ = 0;
  Rng rng_{12345};
};

}  // namespace flocksim::test
