// The engine: one synchronous step over a Model and its mutable State.
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "flocksim/controller.hpp"
#include "flocksim/model.hpp"
#include "flocksim/spatial_grid.hpp"

namespace flocksim {

class Medium;
class RigidWorld;

/// Why a run ended. Diverged: a robot's state or command became non-finite or
/// implausible (kMaxPlausible*), and the run stopped at that step (docs/architecture.md#divergence).
enum class EndReason { Running, Goal, Collision, TimeLimit, LeaderLost, RobotContact, Stalled, Diverged };
/// Lower-case name of an EndReason ("running", "goal", "collision", "time_limit", "leader_lost", "robot_contact",
/// "stalled", "diverged").
const char* to_string(EndReason r);

/// A run stops `diverged` when a coordinate of a robot leaves ±this, m: a
/// thousand times the largest coordinate a scenario may write
/// (kMaxScenarioCoordinate), far from where a double loses the metre.
inline constexpr double kMaxPlausiblePosition = 1e9;
/// ... when a velocity component leaves ±this, m/s (a thousand times the largest writable speed).
inline constexpr double kMaxPlausibleVelocity = 1e6;
/// ... when a command component leaves ±this (m/s, m/s², rad/s or a unit
/// direction): saturation would still tame it, but no sound controller asks
/// for it, and the squares of larger values head for overflow in a norm.
inline constexpr double kMaxPlausibleCommand = 1e12;

/// Running per-run metrics (docs/metrics.md §M.3), updated after every step.
struct RunMetrics {
  int steps = 0;                       ///< steps executed
  EndReason end = EndReason::Running;
  int collisions = 0;                  ///< robot–obstacle contact onsets
  double first_collision_time = -1.0;  ///< s, -1 if none
  double min_clearance = kInfinity;    ///< min over robots and steps of surface-to-surface distance, m
  double clearance_sum = 0.0;          ///< Σ over steps of the per-step min clearance (for the mean)
  double min_interrobot = kInfinity;   ///< min centre distance between two robots, m
  int robot_contacts = 0;              ///< robot–robot contact onsets (bodies overlapping)
  double first_robot_contact_time = -1.0;  ///< s, -1 if none
  double time_to_goal = -1.0;          ///< s, -1 if the goal was not reached
  int disconnected_steps = 0;          ///< steps where the neighbour graph G was disconnected (active robots)
  double leader_lost_time = -1.0;      ///< s at which the leader was disabled, -1 if never
  int disabled_robots = 0;             ///< robots disabled by faults so far
  double best_goal_distance = kInfinity;  ///< smallest leader–goal (leaderless: centroid–goal) distance that counted as progress, m
  double last_progress_time = 0.0;     ///< s at which best_goal_distance was last lowered (Mission::stall_timeout)
  // EndReason::Diverged: the first robot (lowest id) whose state or command broke the bounds.
  int diverged_robot = -1;              ///< its id, -1 if the run did not diverge
  const char* diverged_quantity = "";   ///< "command", "position" or "velocity"
  double diverged_value = 0.0;          ///< the offending component (NaN, ±inf or beyond the bound)
};

/// Mutable state of a run: poses, controller memory, message queues, RNGs.
class Simulation {
 public:
  /// Draws the deployment from `seed` (a ScenarioError at swarm.deployment if none is found) and builds controllers.
  Simulation(const Model& model, std::uint64_t seed);
  /// Starts from explicit initial positions (one per robot).
  Simulation(const Model& model, std::uint64_t seed, std::vector<Vec3> initial_positions);
  ~Simulation();
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  /// One step: sense → decide (all robots, same snapshot) → deliver messages →
  /// integrate with process noise → metrics. No-op once finished().
  void step();
  /// The first half of step(): delivers the messages due and senses, so that
  /// observation() holds what every robot will decide from (a no-op if begun or finished).
  void begin_step();
  /// The second half of step(): decide, send, integrate, metrics (begins the step first if needed).
  void end_step();
  /// Robot i's observation of the step begun by begin_step() (sensor noise
  /// included); nullptr when no step is begun or the robot is disabled.
  /// Valid until end_step(). For a driver that acts for the robots (flocksim.ParallelEnv).
  const Observation* observation(int i) const;
  /// Runs until the goal, a collision or the time limit.
  void run();
  /// True once the run has ended.
  bool finished() const { return metrics_.end != EndReason::Running; }

  const Model& model() const { return model_; }
  std::uint64_t seed() const { return seed_; }
  int step_index() const { return step_; }
  double time() const { return step_ * model_.dt; }
  const std::vector<Vec3>& positions() const { return positions_; }
  /// Velocities applied in the last step (command after saturation), m/s.
  const std::vector<Vec3>& velocities() const { return velocities_; }
  /// The engine's neighbour lists of the current state: for each robot i, every j
  /// (i included) with ‖p_j − p_i‖ < neighbour_reach() m, ascending (the grid query
  /// of its end-of-step bookkeeping, which the next step's sensing also reads).
  const std::vector<std::vector<int>>& neighbour_candidates() const { return near_of_; }
  /// Parallel to neighbour_candidates(): each j's displacement from p_i, m, bit for
  /// bit world.offset(p_i, p_j) (the grid query's offsets).
  const std::vector<std::vector<Vec3>>& neighbour_offsets() const { return near_offsets_of_; }
  /// Reach of neighbour_candidates(), m; 0 while none are current (inside a step).
  double neighbour_reach() const { return near_reach_; }
  /// Whether the radio graph of the current state (robots closer than the shortest comm
  /// range, in sight, link not cut) joins every robot, none disabled: the end-of-step
  /// bookkeeping's search (RunMetrics::disconnected_steps) found it so. False at step 0.
  /// Any graph of all robots holding these links (e.g. G at a range >= radio_link_range()) is connected.
  bool radio_graph_spans_all() const { return radio_spans_all_; }
  /// The radio graph's link range, m: the shortest comm range (infinite when unlimited).
  double radio_link_range() const;
  /// Headings θ, rad: the pose angle of unicycle robots, the direction of motion otherwise.
  const std::vector<double>& headings() const { return headings_; }
  const RunMetrics& metrics() const { return metrics_; }
  /// Names of the controller status columns (same for every robot).
  const std::vector<std::string>& status_columns() const { return status_columns_; }
  /// Controller status of robot i after the last step.
  std::span<const double> status(int i) const;
  /// True if robot i has been disabled by a fault.
  bool disabled(int i) const { return disabled_[static_cast<std::size_t>(i)] != 0; }
  /// Number of messages delivered so far.
  long long messages_delivered() const;
  /// Threads that share the work of one step (sensing, deciding, integrating);
  /// results are bit-identical for any count. Default 1 (batches run whole runs in parallel instead).
  void set_threads(int threads) { threads_ = threads < 1 ? 1 : threads; }
  int threads() const { return threads_; }

 private:
  void init(std::vector<Vec3> initial_positions);
  /// swarm.deployment.initial_velocity: double-integrator and holonomic robots' start velocities.
  void apply_initial_velocity(const VelocityBox& box);
  void sense(int i, Observation& obs) const;
  void update_metrics();
  bool graph_connected(bool links_listed = false) const;
  void apply_faults();
  void add_sensor_noise(int i, Observation& obs);
  void resolve_contacts();
  void resolve_robot_collisions();  // world.robot_collisions: resolve (Model::resolve_robot_collisions)
  void step_rigid();                // world.physics: rigid — one control step of the physics engine
  bool cut(int a, int b) const;

  const Model& model_;
  std::uint64_t seed_;
  int step_ = 0;
  bool begun_ = false;  // begin_step() ran, end_step() not yet
  std::vector<Vec3> positions_;
  std::vector<Vec3> velocities_;
  std::vector<double> headings_;
  std::vector<double> speeds_;  // forward speed of the last step (odometry), m/s
  std::vector<std::unique_ptr<Controller>> controllers_;
  std::vector<Rng> noise_rngs_;
  std::vector<Rng> sensor_rngs_;
  std::vector<char> disabled_;
  std::vector<char> diverged_;  // per robot: 0, or which quantity broke its bound in the last step (end_step)
  std::vector<double> diverged_value_;
  std::vector<std::pair<int, int>> active_cuts_;  // sorted (a < b)
  std::unique_ptr<Medium> medium_;
  std::unique_ptr<RigidWorld> rigid_;  // world.physics: rigid, else null
  struct RigidDrive {
    double v = 0.0, omega = 0.0;                    // wheel-derived forward speed, m/s, and turn rate, rad/s
    Eigen::Vector2d extra = Eigen::Vector2d::Zero();  // drift and process noise as a velocity, m/s
  };
  std::vector<RigidDrive> rigid_drives_;  // this step's drives, set per robot on the threads, applied serially
  SpatialGrid grid_;
  double grid_cell_ = 1.0;
  std::vector<double> body_radii_;  // per robot, for robots as sonar targets
  double max_body_radius_ = 0.0;
  double max_body_height_ = 0.0;  // the tallest body, m: the light ray passes over it above this
  std::vector<std::string> status_columns_;
  std::vector<double> status_;  // N × columns
  std::vector<bool> in_contact_;
  std::vector<std::pair<int, int>> pairs_;  // candidate pairs of resolve_robot_collisions, reused
  std::vector<std::pair<int, int>> pair_contacts_;  // robot pairs in contact after the last step, sorted
  bool robot_contact_fails_ = false;  // the controller's success rule counts robot–robot contacts
  bool concurrent_decide_ = true;     // MethodInfo::concurrent_decide
  int threads_ = 1;
  RunMetrics metrics_;
  // Scratch buffers reused every step to keep the hot path allocation-free.
  std::vector<Observation> observations_;
  std::vector<Decision> decisions_;
  mutable std::vector<int> scratch_;
  int bookkeeping_threads(int n) const;  // threads for update_metrics' per-robot parts
  // Per-robot slots of update_metrics, filled on the simulation's threads and
  // reduced serially in index order, so the metrics are bit-identical for any
  // thread count (scratch_ is shared and serves only serial code).
  std::vector<double> clearance_;                     // obstacle clearance of each robot's surface, m
  std::vector<double> nearest_higher_;                // distance to the closest robot j > i in the grid cell, m
  std::vector<std::vector<int>> contacts_of_;         // robots j > i touching robot i, ascending
  mutable std::vector<std::vector<int>> links_of_;    // graph_connected: robots linked to robot i, ascending
  // links_of_ holds the current snapshot's links (update_metrics found them): the
  // next step's broadcasts from a robot whose comm range is G's link range reach
  // exactly these robots (Medium::send's audience), so the medium need not search.
  mutable bool links_current_ = false;
  bool radio_spans_all_ = false;        // radio_graph_spans_all() of the current state
  mutable std::vector<char> bfs_seen_;  // graph_connected's search, kept between steps (no allocation per step)
  mutable std::vector<int> bfs_queue_;
  // update_metrics' grid query of each robot (all j with ‖p_j − p_i‖ < near_reach_,
  // ascending), kept for the next step's sensing: positions and grid do not change
  // between the two, so sensing filters it instead of querying again. 0: none kept.
  std::vector<std::vector<int>> near_of_;
  // Parallel to near_of_: world.sight_blocked(p_i, p_j) where update_metrics
  // tested it (1 blocked, 0 clear), −1 where it did not; sensing reuses it.
  std::vector<std::vector<signed char>> sight_of_;
  // Parallel to near_of_: world.offset(p_i, p_j), m, from the same query.
  std::vector<std::vector<Vec3>> near_offsets_of_;
  double near_reach_ = 0.0;
};

}  // namespace flocksim
