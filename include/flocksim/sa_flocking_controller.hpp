// Method A — the SA-flocking controller of one AmigoBot (Cheng & Wang 2020, SPEC A.2–A.5).
#pragma once

#include <map>
#include <vector>

#include "flocksim/controller.hpp"
#include "flocksim/model.hpp"
#include "flocksim/sa_flocking.hpp"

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

  /// Groups sensed obstacle points (world frame) into obstacles: single linkage
  /// with gap `gap` (m), since a sonar reports points, not obstacle identities.
  static std::vector<std::vector<Eigen::Vector2d>> cluster_points(const std::vector<Eigen::Vector2d>& points,
                                                                  double gap);

 private:
  SaFlockingParams p_;
  RobotSpec self_;
  int share_every_steps_;
  Rng rng_;
  std::map<int, StateShareMsg> heard_;  // latest shared state of every other robot
  PotentialValue potential_{};
  Eigen::Vector2d target_{0, 0};
  int status_neighbours_ = 0;  // robots V_α of the status was taken over
};

/// Position of the virtual c-agent at time t (s), m: v_r along the waypoints, or along
/// the heading when there are none (SPEC A.5 group objective).
Eigen::Vector2d c_agent_position(const SaFlockingParams& p, double t);

}  // namespace flocksim
