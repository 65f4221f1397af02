// The immutable model of a run: world, robots, communication, method parameters.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "flocksim/core.hpp"
#include "flocksim/params.hpp"
#include "flocksim/world.hpp"

namespace flocksim {

/// How a robot moves under its Command.
enum class Kinematics {
  Holonomic,  ///< Command::velocity applied directly (Method B's spherical UUVs)
  Unicycle,   ///< differential drive: Command::forward_speed/turn_rate, exact arcs (docs/method-a.md §A.1)
  /// Point mass under Command::acceleration (docs/baseline-models.md §C.1, §C.2): ‖a‖ ≤ max_acceleration,
  /// then v += a·dt, ‖v‖ ≤ max_speed, then p += v·dt (semi-implicit Euler, docs/architecture.md)
  DoubleIntegrator,
  /// Self-driven particle (Vicsek 1995, docs/baseline-models.md §C.3): moves at max_speed = v₀ along the
  /// unit Command::direction, applied at once: p += v₀·dt·direction
  ConstantSpeed,
};

/// Sonar ring geometry in the robot frame (docs/method-a.md §A.2; AmigoBot by default).
struct SonarRingSpec {
  std::vector<double> bearings_rad;  ///< sonar axes relative to the heading, rad
  double cone_rad = 0.5235987755982988;  ///< full cone width of each sonar, rad (30°)
  int rays_per_sonar = 7;            ///< rays fanned over each cone, >= 1
  double min_range = 0.1;            ///< closer returns are discarded, m
  double max_range = 5.0;            ///< farther returns are discarded, m
  bool see_robots = true;            ///< other robots' bodies (discs of body_radius) echo too, as in MobileSim and on the real robots
};

/// Physical and sensing parameters of one robot.
struct RobotSpec {
  int id = 0;                  ///< index in Model::robots, 0..N-1
  bool leader = false;         ///< the (single) leader of a leader-based method
  bool localised = false;      ///< can measure its own world position
  double max_speed = 3.0;      ///< speed limit S_i, m/s, > 0 (the constant speed v₀ of a ConstantSpeed robot)
  double max_acceleration = kInfinity;  ///< DoubleIntegrator acceleration limit, m/s², > 0 (kInfinity: none)
  bool planar = false;         ///< motion, process noise and drift stay in the robot's xy-plane (a unicycle always does)
  double sensing_range = 10.0; ///< neighbour sensing range, m, > 0 (needs line of sight)
  double comm_range = 10.0;    ///< radio range, m, > 0 (needs line of sight)
  double sonar_range = 0.0;    ///< obstacle sonar range, m, 0 = no sonar
  double body_radius = 0.5;    ///< collision radius, m, >= 0
  Kinematics kinematics = Kinematics::Holonomic;
  double wheel_base = 0.28;        ///< unicycle wheel separation L, m, > 0
  double wheel_max_speed = 0.75;   ///< unicycle wheel speed limit, m/s, > 0
  bool use_sonar_ring = false;     ///< obstacle sensing by the sonar ring instead of closest points
  SonarRingSpec sonar_ring;        ///< ring geometry when use_sonar_ring
  /// Neighbour sensing drops a robot whose line of sight is crossed by another
  /// robot's body (a disc of its body_radius in the xy-plane; swarm.occlusion: robots),
  /// as ARGoS's omnidirectional camera does (docs/baseline-models.md §C.5)
  bool occluded_by_robots = false;
  /// Obstacles hide neighbours from neighbour sensing (swarm.line_of_sight; false: SwarmLab's sensing)
  bool line_of_sight = true;
  /// Height of the body above the ground, m, > 0: a ray to the light passes over a
  /// body where it is higher than this (swarm.body_height; the foot-bot's 0.1469 m)
  double body_height = kInfinity;
  /// The light sensor reads nothing when the light (Model::light) is farther than this
  /// from the robot's ground point (3D distance), m, > 0 (swarm.light_sensor.range)
  double light_range = kInfinity;
  /// The light sensor reads nothing when the ray from the robot's ground point to the
  /// light enters another robot's body (a disc of body_radius up to body_height) on the
  /// way (swarm.light_sensor.occlusion: robots; ARGoS's foot-bot light sensor)
  bool light_occluded_by_robots = false;
};

/// Loss and delay of one class of radio links.
struct LinkQuality {
  int delay_steps = 0;            ///< extra delay, steps, >= 0 (0: sent at k, read at k+1)
  double loss_probability = 0.0;  ///< independent drop probability per delivery, [0, 1]
};

/// Message medium settings (docs/method-b.md §B.2): delivery after 1 + delay_steps steps.
/// Links with the leader at one end and links between two other robots may
/// differ (faults.message_loss / faults.message_delay_steps).
struct CommsConfig {
  int delay_steps = 0;            ///< extra delay, steps, >= 0 (0: sent at k, read at k+1)
  double loss_probability = 0.0;  ///< independent drop probability per delivery, [0, 1]
  std::optional<LinkQuality> leader_links;  ///< overrides the above on links touching the leader
  std::optional<LinkQuality> peer_links;    ///< overrides the above on links between two non-leaders
  bool line_of_sight = true;      ///< an obstacle on the segment sender–receiver blocks the message (comms.line_of_sight)

  /// Quality of a link, by whether one of its ends is the leader.
  LinkQuality link(bool leader_end) const {
    const std::optional<LinkQuality>& o = leader_end ? leader_links : peer_links;
    return o ? *o : LinkQuality{delay_steps, loss_probability};
  }
};

/// A robot that powers off at `time`: from then on it neither moves under its
/// own power, senses, computes nor relays (docs/method-b.md §B.5 last bullet). It stays a
/// physical body that others can sense and that the drift field carries.
struct DisableFault {
  int robot = 0;      ///< robot id
  double time = 0.0;  ///< s, >= 0
};

/// The link between two robots is blocked during [from, until): no messages
/// and no sensing either way, as with an occluder placed between them.
struct LinkCutFault {
  int a = 0, b = 1;          ///< robot ids, a != b
  double from = 0.0;         ///< s
  double until = kInfinity;  ///< s, > from
};

/// Faults and disturbances injected into a run (scenario section `faults:`).
struct Faults {
  std::vector<DisableFault> disable;
  std::vector<LinkCutFault> cuts;
  double neighbour_noise_sigma = 0.0;  ///< σ of N(0, σ²I) added to every relative-position reading, m, >= 0
  double sonar_noise_sigma = 0.0;      ///< σ of N(0, σ²) added to every sonar range, m, >= 0
  Vec3 drift_velocity{0, 0, 0};        ///< current at the origin, m/s
  Eigen::Matrix3d drift_gradient = Eigen::Matrix3d::Zero();  ///< ∂v/∂p: drift(p) = velocity + G·p, 1/s
  double leader_loss_grace = 60.0;     ///< after the leader is disabled the run goes on this long, then ends, s, >= 0

  /// Drift velocity at `p`, m/s.
  Vec3 drift(const Vec3& p) const { return drift_velocity + drift_gradient * p; }
  /// True if any drift is set.
  bool has_drift() const { return !drift_velocity.isZero(0.0) || !drift_gradient.isZero(0.0); }
};

/// What happens when a robot touches an obstacle.
enum class ContactPolicy {
  EndRun,   ///< the run ends as a collision failure (the papers)
  Resolve,  ///< the contact is counted, the robot is pushed back to the surface and the run goes on
};

/// A per-axis uniform box of initial velocities (swarm.deployment.initial_velocity).
struct VelocityBox {
  Vec3 min{0, 0, 0};  ///< lower corner, m/s
  Vec3 max{0, 0, 0};  ///< upper corner, m/s, >= min on every axis
};

/// Where drawn (not explicit) start positions come from (`swarm.deployment.region`).
enum class DeploymentRegion {
  AroundLeader,  ///< uniform in the cube leader ± follower_half_width, redrawn until connected (docs/method-b.md §B.7)
  PeriodicBox,   ///< uniform in the periodic box, the leader's coordinate on open axes, no connectivity (Vicsek 1995)
};

/// How initial positions and headings are drawn (docs/method-b.md §B.7).
struct Deployment {
  Vec3 leader_position{0, 0, 0};      ///< leader start, m
  double follower_half_width = 5.0;   ///< followers uniform in leader ± this cube, m, > 0
  int max_redraws = 1000;             ///< attempts to find a connected, collision-free draw, >= 1
  std::vector<Vec3> positions;        ///< explicit positions for every robot (overrides drawing) if non-empty
  /// Drawn positions (square_side, the follower cube, the periodic box) are redrawn robot
  /// by robot while they overlap an earlier robot's body (swarm.deployment.no_overlap; ARGoS's
  /// distribute placement), up to max_redraws draws per robot. Also set by a method whose
  /// robots keep their bodies apart (Method B's separation, docs/method-b.md §11)
  bool no_overlap = false;
  /// With no_overlap, drawn centres are also kept this much farther apart than r_i + r_j, m, >= 0.
  /// Not a scenario key: Method B's separation sets it to 5σ of the process noise, less in a crowded cube (docs/method-b.md §11)
  double no_overlap_gap = 0.0;
  /// Explicit positions each moved by uniform [−j, j) per axis, drawn per run from its own
  /// stream (so every method of a comparison starts alike for a seed), m, >= 0; 0 = as written
  Vec3 position_jitter{0, 0, 0};
  /// > 0: robots uniform in the square [c ± side/2]² at z = c.z (c = square_center),
  /// bodies may overlap unless no_overlap (docs/baseline-models.md §C.5's deployment); 0: the follower cube, m, >= 0
  double square_side = 0.0;
  Vec3 square_center{0, 0, 0};        ///< centre of the deployment square, m
  std::vector<double> headings;       ///< initial headings θ, rad (unicycle, constant-speed and double-integrator robots), empty = all 0
  double initial_speed = 0.0;         ///< initial forward speed of unicycle and double-integrator robots (along the heading), m/s, >= 0
  /// If set: every double-integrator and holonomic robot starts with a velocity drawn
  /// uniform in this box (per axis, from its own seed stream), replacing initial_speed along the heading
  std::optional<VelocityBox> initial_velocity;
  /// Explicit start velocities, one per robot (double-integrator and holonomic robots), m/s;
  /// with explicit positions a peer's exact state. Empty: initial_speed / initial_velocity
  std::vector<Vec3> velocities;
  DeploymentRegion region = DeploymentRegion::AroundLeader;  ///< how drawn positions are drawn
  bool random_headings = false;       ///< headings uniform in [−π, π), drawn per run (draw_headings); overrides `headings`
};

/// Mission given to the robot(s) that know it (the leader in Method B).
struct Mission {
  std::optional<Vec3> goal;      ///< goal D, m
  double goal_tolerance = 3.0;   ///< run succeeds when the leader (leaderless: the enabled robots' centroid) is within this of D, m, > 0
  double stall_timeout = 600.0;  ///< run ends "stalled" when the leader's best distance to D has not shrunk by goal_tolerance for this long, s, >= 0 (0 = off)
};

/// Olfati-Saber's (2006) ratio κ = r/d of interaction range to lattice spacing: the
/// default d of the deviation energy is link_range / κ (docs/metrics.md §M).
inline constexpr double kMetricsRangeToSpacing = 1.2;

/// The swarm metrics measured on every run (docs/metrics.md §M; scenario section `metrics:`,
/// docs/metrics.md#in-runs): metrics.csv / trajectory.h5 `metrics/` and the `swarm_*` figures.
struct MetricsConfig {
  bool enabled = true;              ///< false: no time series, no swarm_* figures (and no cost)
  double link_range = 0.0;          ///< r_link of the neighbour graph G, m, >= 0; 0: the robots' shortest comm range
  double deviation_distance = 0.0;  ///< d of the deviation energy, m, >= 0; 0: link range / 1.2 (Olfati-Saber's ratio)
  /// k of λ₂'s schedule: computed at steps 0, k, 2k, ... and the last, absent from the rows in
  /// between; >= 0, 0: auto (metrics_every(); docs/metrics.md#schedules)
  int every = 0;
  /// When λ₂ is computed: on the `every` schedule, at the last step only, or never (on demand only).
  enum class Connectivity { kScheduled, kEnd, kOff } connectivity = Connectivity::kScheduled;
};

/// From this many robots a run's λ₂ is warm-started from the last eigenvector (FiedlerTracker).
inline constexpr int kMetricsWarmStartFrom = 1000;
/// `metrics.every: 0` (auto) computes λ₂ at least every this many steps (docs/metrics.md#schedules).
inline constexpr int kMetricsMinEvery = 20;
/// ... and every ⌈N / this⌉ steps when that is longer.
inline constexpr int kMetricsRobotsPerStep = 25;
/// The auto schedule's k for `n_robots` robots: max(kMetricsMinEvery, ⌈N / kMetricsRobotsPerStep⌉).
int auto_metrics_every(std::size_t n_robots);
/// How robot bodies move and touch (world.physics).
enum class Physics {
  Kinematic,  ///< each robot's own kinematics, contacts as position corrections (world.robot_collisions, world.contact)
  Rigid,      ///< differential-drive robots as rigid discs in a 2D physics engine (Chipmunk), as ARGoS's dynamics2d
};

/// world.rigid: the rigid-body engine's settings; the defaults are ARGoS's
/// dynamics2d foot-bot (docs/architecture.md "Rigid-body physics").
struct RigidPhysics {
  int iterations = 10;      ///< physics sub-steps per control step, and solver iterations per sub-step (ARGoS's `iterations`), >= 1
  double mass = 1.6;        ///< robot base mass, kg, > 0 (the folded gripper adds 1/20 of it)
  double max_force = 15.0;  ///< force limit of the drive's velocity constraint, N, > 0
  double max_torque = 150.0;  ///< torque limit of the drive's angular constraint, N·m, > 0
};

/// The compiled, immutable description of a run (MuJoCo's mjModel in spirit).
struct Model {
  std::string name;                    ///< scenario name
  std::string controller;              ///< registered method name (`controller:`)
  double dt = 1.0;                     ///< step, s, > 0
  int max_steps = 1000;                ///< time limit, steps, >= 1
  double process_noise_sigma = 0.5;    ///< σ of the N(0, σ²I) position noise per step, m, >= 0
  ContactPolicy contact = ContactPolicy::EndRun;  ///< robot–obstacle contact handling (world.contact)
  /// Robots are solid discs (world.robot_collisions: resolve): after every step
  /// overlapping pairs are pushed apart by robot_collision_iterations passes of
  /// pairwise positional projection (docs/baseline-models.md §C.5); false keeps bodies interpenetrable
  bool resolve_robot_collisions = false;
  int robot_collision_iterations = 10;  ///< projection passes per step, >= 1
  Physics physics = Physics::Kinematic;  ///< world.physics
  RigidPhysics rigid;                    ///< world.rigid (used when physics is Rigid)
  World world;
  std::vector<RobotSpec> robots;       ///< N >= 2 robots
  CommsConfig comms;
  Deployment deployment;
  Mission mission;
  AnyParams method_params;             ///< the method's parameter struct (its `<controller>:` section)
  Faults faults;
  MetricsConfig metrics;               ///< the swarm metrics of every run (`metrics:`)
  /// The one point light (world.light), m; robots' light sensors read its direction
  /// (Observation::light); none: every light sensor reads nothing
  std::optional<Vec3> light;

  /// Index of the leader robot, or -1.
  int leader_id() const;
  /// The method's parameters as `P` (throws std::logic_error for another method's type).
  template <class P>
  const P& params() const { return method_params.get<P>(); }
  template <class P>
  P& params() { return method_params.get<P>(); }
};

/// MetricsConfig::link_range resolved: as given (> 0), else the robots' shortest comm range, m.
double metrics_link_range(const Model& model);
/// MetricsConfig::deviation_distance resolved: as given (> 0), else metrics_link_range / 1.2, m.
double metrics_deviation_distance(const Model& model);
/// MetricsConfig::every resolved: as given (>= 1), else auto_metrics_every(robots), steps.
int metrics_every(const Model& model);

}  // namespace flocksim
