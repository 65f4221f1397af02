// Method A — the SA-flocking controller of one AmigoBot (Cheng & Wang 2020, docs/method-a.md §A.2–A.5).
#pragma once

#include <map>
#include <optional>
#include <vector>

#include "flocksim/controller.hpp"
#include "flocksim/model.hpp"
#include "methods/sa_flocking/messages.hpp"
#include "methods/sa_flocking/params.hpp"
#include "methods/sa_flocking/sa_flocking.hpp"

namespace flocksim {

/// One robot's controller: shares its state every T_share, keeps the last state
/// heard from every other robot, anneals its next position every period and
/// drives there with the heading law (15) and the speed law (17).
class SaFlockingController final : public Controller {
 public:
  SaFlockingController(const SaFlockingParams& params, const RobotSpec& self, double dt, std::uint64_t seed);
  Decision decide(const Observation& obs) override;
  /// Status columns: V_alpha, V_beta, target_x, target_y, neighbours.
  void status(std::span<double> out) const override;
  /// V_α, V_β of the initial state over the sensed neighbours (no state is shared yet).
  void observe_initial(const Observation& obs) override;
  /// Sonar echoes dropped as robots by the last decide (robot_echo_filter).
  int robot_echoes() const { return robot_echoes_; }
  /// Size of A_i after the last decide.
  int neighbour_count() const { return static_cast<int>(heard_.size()); }
  /// Whether the last decide steered by the alignment law (alignment on, settled, clear of obstacles).
  bool aligned() const { return aligned_; }

  /// Groups sensed obstacle points (world frame) into obstacles: single linkage
  /// with gap `gap` (m), since a sonar reports points, not obstacle identities.
  static std::vector<std::vector<Eigen::Vector2d>> cluster_points(const std::vector<Eigen::Vector2d>& points,
                                                                  double gap);

 private:
  SaFlockingParams p_;
  RobotSpec self_;
  int share_every_steps_;
  Rng rng_;
  // Shared positions dead-reckoned to `now` (s) along the shared heading and speed, m.
  std::vector<Eigen::Vector2d> predicted_neighbours(double now) const;
  // Safety layer (p_.safety): the SA target pulled back from neighbours, and the forward speed cap, m/s.
  Eigen::Vector2d safe_target(const Eigen::Vector2d& self, const Eigen::Vector2d& target,
                              const std::vector<Eigen::Vector2d>& neighbours) const;
  double safe_speed(const Eigen::Vector2d& self, double theta, const std::vector<Eigen::Vector2d>& neighbours,
                    const std::vector<Vec3>& echoes) const;

  // Alignment (p_.alignment): whether the robot counts as settled among its neighbours,
  // and the unit heading it aligns with (zero when there is none).
  bool settled(const Eigen::Vector2d& self) const;
  // The gate's input: the mean V_ij over the alignment_neighbours nearest members of A_i.
  double gate_potential(const Eigen::Vector2d& self) const;
  Eigen::Vector2d alignment_heading(double now) const;
  bool aligned_ = false;  // the last decide steered by the alignment law
  int held_decisions_ = 0;  // alignment_blocked: decisions in a row the robot was held short of its target
  // The SA target's jitter (alignment_jitter): running mean of ‖δr_k − δr_{k−1}‖, m, and the last δr.
  double target_jitter_ = 0.0;
  std::optional<Eigen::Vector2d> last_delta_;
  std::map<int, StateShareMsg> heard_;  // latest shared state of every other robot
  int robot_echoes_ = 0;
  PotentialValue potential_{};
  Eigen::Vector2d target_{0, 0};
  int status_neighbours_ = 0;  // robots V_α of the status was taken over
};


/// Position of the virtual c-agent at time t (s), m: v_r along the waypoints, or along
/// the heading when there are none (docs/method-a.md §A.5 group objective).
Eigen::Vector2d c_agent_position(const SaFlockingParams& p, double t);

}  // namespace flocksim
