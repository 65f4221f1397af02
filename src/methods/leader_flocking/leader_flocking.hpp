// Method B — leader-based 3D flocking (Kim 2023, docs/method-b.md §B.1–B.6).
#pragma once

#include <map>
#include <memory>
#include <set>
#include <utility>
#include <vector>

#include "flocksim/controller.hpp"
#include "flocksim/model.hpp"
#include "methods/leader_flocking/messages.hpp"
#include "methods/leader_flocking/params.hpp"

namespace flocksim {

/// Circling direction r_C of docs/method-b.md §B.6: unit, in the vertical plane through the
/// leader and the goal (normal N = (d₂, −d₁, 0)), perpendicular to r_N, with
/// N·(r_C × r_N) < 0. Finite in every degenerate case (see docs/method-b.md).
/// r_N = leader − closest obstacle point, d = goal − leader, both in metres.
Vec3 circling_direction(const Vec3& r_n, const Vec3& d);

/// r_C of docs/method-b.md §B.6 in the vertical plane of the given (horizontal, non-zero)
/// normal n instead of eq. (11)'s: (n × r_N)/‖n × r_N‖, same degenerate cases.
Vec3 circling_direction_in_plane(const Vec3& r_n, const Vec3& n, const Vec3& d);

/// Unit normal of the circling plane chosen at onset by CirclingPlane::Fixed:
/// eq. (11)'s (d₂, −d₁, 0) unless d is within ~3° of vertical; then the plane
/// through r_N's horizontal part, else through `heading` (the leader's last
/// horizontal motion), else the x–z plane. Inputs in m (heading any scale).
Vec3 fixed_circling_normal(const Vec3& r_n, const Vec3& d, const Vec3& heading);

/// Leader motion modes of docs/method-b.md §B.6.
enum class LeaderMotion { Seek = 0, Circle = 1, Escape = 2 };

/// Reactive leader guidance of docs/method-b.md §B.6 (goal seeking, circling in the vertical
/// plane, exit conditions eqs. 22–23 and the clear-line test, emergency escape).
class LeaderGuidance {
 public:
  struct Params {
    double max_speed = 3.0;       ///< S_N, m/s
    double circling_speed = 3.0;  ///< speed while circling, m/s
    double dt = 1.0;              ///< s
    double safety_margin = 21.0;  ///< SM = L_R + ε, m
    double escape_radius = 10.0;  ///< η·F_R, m
    double sonar_range = 40.0;    ///< m
    CirclingPlane circling_plane = CirclingPlane::Paper;   ///< plane rule of circling (model.hpp)
    ClearLineTest clear_line = ClearLineTest::EchoPoints;  ///< clear-line exit test (model.hpp)
    bool exit_behind_and_far = true;  ///< flocksim: also leave Circle when the obstacle is behind and beyond R_c
  };
  explicit LeaderGuidance(Params p) : p_(p) {}

  /// Velocity command (m/s) for this step from the leader's position, the goal
  /// and the sonar echoes (obstacle points relative to the leader, m).
  Vec3 update(const Vec3& position, const Vec3& goal, const std::vector<Vec3>& echoes);
  LeaderMotion mode() const { return mode_; }
  /// R_c = SM + S_N·dt, m.
  double circling_threshold() const { return p_.safety_margin + p_.max_speed * p_.dt; }
  /// The clear-line test of docs/method-b.md §B.6 item 3 (public for tests): is the segment
  /// position→goal, clipped to the sonar range, farther than R_c from every
  /// sensed obstacle? Echoes relative to position, m.
  bool line_to_goal_clear(const Vec3& position, const Vec3& goal, const std::vector<Vec3>& echoes) const;

 private:
  Params p_;
  LeaderMotion mode_ = LeaderMotion::Seek;
  double circle_start_goal_distance_ = kInfinity;  // ‖u_N(k_o) − D‖
  double previous_obstacle_distance_ = kInfinity;  // ‖r_N(k−1)‖
  bool plane_fixed_ = false;        // CirclingPlane::Fixed: a plane is held
  Vec3 plane_normal_ = Vec3::Zero();
  Vec3 last_command_ = Vec3::Zero();  // m/s, for the plane of a vertical d
};

/// Follower modes of Algorithm 2.
enum class FollowerMode { Flocking = 0, Building = 1, Waiting = 2, Travelling = 3, Holding = 4 };

/// The leader u_N: guidance, the gathering trigger (eqs. 2–3), root of Algorithm 1.
class KimLeader final : public Controller {
 public:
  KimLeader(const LeaderFlockingParams& params, const RobotSpec& self, int robot_count, const Vec3& goal, double dt);
  Decision decide(const Observation& obs) override;
  void status(std::span<double> out) const override;

  bool gathering() const { return gathering_; }
  int epoch() const { return epoch_; }
  bool tree_ready() const { return tree_ready_; }
  const LeaderGuidance& guidance() const { return guidance_; }
  /// Descendants reported to the leader in the current epoch (all reachable followers once built).
  const std::set<int>& descendants() const { return descendants_; }

 private:
  void start_gathering(Decision& out, int step);

  LeaderFlockingParams p_;
  RobotSpec self_;
  int robot_count_;
  Vec3 goal_;
  double dt_;
  LeaderGuidance guidance_;
  bool gathering_ = false;
  bool tree_ready_ = false;
  int epoch_ = 0;
  int gather_start_step_ = 0;
  int tree_ready_step_ = 0;       // step at which Algorithm 2 started in this epoch
  int tree_height_ = 0;           // height of T as convergecast when it became ready, hops
  int best_count_ = 0;            // most descendants seen this epoch
  int last_growth_step_ = 0;      // step at which best_count_ last grew
  struct Heard {
    int step = 0;
    TreeAnnounceMsg msg;
  };
  std::map<int, Heard> announces_;  // latest tree heartbeat per follower, this epoch
  std::set<int> descendants_;
  std::vector<int> unheard_steps_;  // per robot: consecutive gathering steps without news of it
  Vec3 planned_ = Vec3::Zero();     // leader_lockstep: the command broadcast last step, applied now

  /// True unless roster_timeout_steps is set and robot i has been silent that long while gathering.
  bool in_roster(int i) const;
  /// Gathering steps after which the leader starts over (docs/method-b.md §B.5 rebuild).
  int gather_timeout() const;
  // The broadcast velocity lowered so that a follower within d_s ahead can open the gap (separation.leader_room).
  Vec3 make_room(const Observation& obs, const Vec3& velocity) const;
};

/// A follower u_i: velocity matching (eq. 26) and Algorithms 1–2 by messages.
class KimFollower final : public Controller {
 public:
  KimFollower(const LeaderFlockingParams& params, const RobotSpec& self, int leader_id, double dt);
  Decision decide(const Observation& obs) override;
  void status(std::span<double> out) const override;

  FollowerMode mode() const { return mode_; }
  int epoch() const { return epoch_; }
  /// Hop count to the leader in the current tree, -1 if unknown (∞).
  int hops() const { return hops_; }
  /// Parent in the current tree, -1 if none.
  int parent() const { return parent_; }
  /// Children: followers whose current heartbeat names this robot as parent.
  std::vector<int> children() const;
  /// All descendants known from the convergecast, ascending.
  std::vector<int> descendants() const;
  /// Descendants that have met this robot in the current epoch.
  const std::set<int>& met() const { return met_; }
  /// Robot currently travelled to (Algorithm 2), -1 if none.
  int target() const { return target_; }
  /// True once the tree of the current epoch is complete (Algorithm 2 may run).
  bool tree_ready() const { return tree_ready_; }

 private:
  void reset_tree(int epoch);

  LeaderFlockingParams p_;
  RobotSpec self_;
  int leader_id_;
  double dt_;
  double separation_distance_;  // d_s resolved (0 = F_R/2), m
  double meeting_distance_;
  FollowerMode mode_ = FollowerMode::Flocking;
  int epoch_ = 0;
  int hops_ = -1;
  int parent_ = -1;
  bool tree_ready_ = false;
  bool rebuild_requested_ = false;
  int target_ = -1;
  Vec3 last_leader_velocity_{0, 0, 0};
  int last_command_step_ = -1000000;
  int last_relayed_command_ = -1;
  struct Heard {
    int step = 0;
    TreeAnnounceMsg msg;
  };
  std::map<int, Heard> announces_;  // latest tree heartbeat per robot, this epoch
  std::set<int> met_;
  bool hops_changed_ = false;
  std::set<int> children_;     // senders of fresh heartbeats naming this robot as parent
  std::set<int> descendants_;  // from fresh heartbeats (convergecast); see update_tree_knowledge
  int via_ = -1;               // robot met last on the path; its heartbeat gives the next hop's offset
  Vec3 aim_{0, 0, 0};          // where the current target is (last sensed, dead-reckoned), relative, m
  bool aim_valid_ = false;
  Vec3 leader_estimate_{0, 0, 0};  // leader − self: sensed, else dead-reckoned, m
  bool leader_estimate_valid_ = false;
  Vec3 last_velocity_{0, 0, 0};    // own command of the previous step, m/s
  int current_step_ = 0;
  int min_hops_ = -1;          // lowest hop count held this epoch (-1: none yet)
  int epoch_start_step_ = 0;   // step at which this robot joined the current epoch
  int lost_steps_ = 0;         // consecutive steps a needed tree link was not sensed
  int last_relayed_rebuild_epoch_ = -1;
  int first_step_ = -1;        // first step this robot ran (leader silence is counted from it)
  int height_ = 0;             // height of our subtree from the children's heartbeats, hops
  std::shared_ptr<const std::vector<int>> beat_descendants_;  // list last sent in a heartbeat

  void process_inbox(const Observation& obs, Decision& out);
  void adopt_hops(int sender, int sender_hops, const Observation& obs);
  void update_tree_knowledge(const Observation& obs);
  void repair_parent(const Observation& obs);
  void update_leader_estimate(const Observation& obs);
  bool in_tree(int id, const Observation& obs) const;
  bool detached(const Observation& obs) const;
  Vec3 gathering_velocity(const Observation& obs, Decision& out);
  Vec3 travel_velocity(const Observation& obs, bool& link_lost);
  /// Toward `relative` (m) at up to S_i, m/s; with separation, stopping d_s short of it if it is a sensed robot.
  Vec3 approach(const Vec3& relative, bool sensed) const;
  bool parent_silent(const Observation& obs) const;
  Vec3 cohesion_velocity(const Observation& obs) const;
  /// separation: `task` moved so that no sensed robot is predicted within d_s after the step, m/s;
  /// `shared` is the part of this step's command every robot applies (the leader's, in flocking).
  Vec3 separate(const Observation& obs, const Vec3& task, const Vec3& shared) const;
  Vec3 last_shared_{0, 0, 0};  // separation: the shared part of last step's command, m/s
};

}  // namespace flocksim
