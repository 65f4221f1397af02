#include "flocksim/simulation.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>

#include "flocksim/point_kinematics.hpp"
#include "flocksim/registry.hpp"
#include "flocksim/deployment.hpp"
#include "flocksim/errors.hpp"
#include "flocksim/sensing.hpp"
#include "flocksim/unicycle.hpp"
#include "world/parallel_for.hpp"
#include "world/rigid_world.hpp"

namespace flocksim {

namespace {
// Which quantity of a robot broke its plausibility bound (Simulation::diverged_).
constexpr char kDivergedCommand = 1, kDivergedPosition = 2, kDivergedVelocity = 3;

/// The first component of `v` that is NaN or beyond ±bound, or nullopt. One
/// comparison per component (NaN fails it): the guard's cost in the hot path.
std::optional<double> outside(const Vec3& v, double bound) {
  for (int k = 0; k < 3; ++k)
    if (!(std::abs(v[k]) <= bound)) return v[k];
  return std::nullopt;
}
}  // namespace

const char* to_string(EndReason r) {
  switch (r) {
    case EndReason::Running: return "running";
    case EndReason::Goal: return "goal";
    case EndReason::Collision: return "collision";
    case EndReason::TimeLimit: return "time_limit";
    case EndReason::LeaderLost: return "leader_lost";
    case EndReason::RobotContact: return "robot_contact";
    case EndReason::Stalled: return "stalled";
    case EndReason::Diverged: return "diverged";
  }
  return "unknown";
}

Simulation::Simulation(const Model& model, std::uint64_t seed) : model_(model), seed_(seed) {
  init(draw_deployment(model, seed));
}

Simulation::Simulation(const Model& model, std::uint64_t seed, std::vector<Vec3> initial_positions)
    : model_(model), seed_(seed) {
  init(std::move(initial_positions));
}

Simulation::~Simulation() = default;

// Its own stream, drawn for every robot by id (x, then y, then z, separate
// statements), so that the other draws of a run do not move when it is set.
void Simulation::apply_initial_velocity(const VelocityBox& box) {
  Rng rng(derive_seed(seed_, kStreamInitialVelocity));
  for (std::size_t i = 0; i < positions_.size(); ++i) {
    const double x = rng.uniform(box.min.x(), box.max.x());
    const double y = rng.uniform(box.min.y(), box.max.y());
    const double z = rng.uniform(box.min.z(), box.max.z());
    const RobotSpec& spec = model_.robots[i];
    if (spec.kinematics != Kinematics::DoubleIntegrator && spec.kinematics != Kinematics::Holonomic) continue;
    Vec3 v(x, y, spec.planar ? 0.0 : z);
    // The engine saturates |p| at max_speed every step; the start obeys it too.
    if (v.norm() > spec.max_speed) v *= spec.max_speed / v.norm();
    velocities_[i] = v;
    speeds_[i] = v.norm();
    if (v.head<2>().norm() > 1e-12) headings_[i] = std::atan2(v.y(), v.x());
  }
}

void Simulation::init(std::vector<Vec3> initial_positions) {
  const int n = static_cast<int>(model_.robots.size());
  if (n < 1) throw std::invalid_argument("Simulation: the model has no robots");
  if (static_cast<int>(initial_positions.size()) != n)
    throw std::invalid_argument("Simulation: " + std::to_string(initial_positions.size()) +
                                " initial positions for " + std::to_string(n) + " robots");
  for (const Vec3& p : initial_positions)
    if (!is_finite(p)) throw std::invalid_argument("Simulation: non-finite initial position");
  const MethodInfo* info = find_method(model_.controller);
  if (!info) throw std::invalid_argument("Simulation: unknown controller '" + model_.controller + "'");
  // A Model built in code gets the same range checks as one read from a file.
  if (const auto errors = check_method_params(model_); !errors.empty()) {
    std::vector<ScenarioIssue> issues;
    for (const auto& [key, message] : errors) issues.push_back(ScenarioIssue{"", 0, 0, key, message});
    throw ScenarioError(std::move(issues));
  }

  positions_ = std::move(initial_positions);
  velocities_.assign(n, Vec3::Zero());
  headings_ = draw_headings(model_, seed_);
  speeds_.assign(n, 0.0);
  for (int i = 0; i < n; ++i) {
    const Kinematics kin = model_.robots[i].kinematics;
    if (kin == Kinematics::Unicycle || kin == Kinematics::DoubleIntegrator || kin == Kinematics::ConstantSpeed) {
      // A constant-speed particle always moves at v₀; the others start at initial_speed.
      speeds_[i] = kin == Kinematics::ConstantSpeed ? model_.robots[i].max_speed : model_.deployment.initial_speed;
      if (kin == Kinematics::DoubleIntegrator) speeds_[i] = std::min(speeds_[i], model_.robots[i].max_speed);
      velocities_[i] = speeds_[i] * Vec3(std::cos(headings_[i]), std::sin(headings_[i]), 0.0);
    }
  }
  if (model_.deployment.initial_velocity) apply_initial_velocity(*model_.deployment.initial_velocity);
  // Written start velocities (the loader checked count, kinematics and speed).
  for (std::size_t i = 0; i < model_.deployment.velocities.size() && i < velocities_.size(); ++i) {
    const Vec3& v = model_.deployment.velocities[i];
    velocities_[i] = model_.robots[i].planar ? Vec3(v.x(), v.y(), 0.0) : v;
    speeds_[i] = velocities_[i].norm();
    if (velocities_[i].head<2>().norm() > 1e-12) headings_[i] = std::atan2(velocities_[i].y(), velocities_[i].x());
  }
  status_columns_ = info->status_columns;
  robot_contact_fails_ = info->robot_contact_fails;
  concurrent_decide_ = info->concurrent_decide;
  status_.assign(static_cast<std::size_t>(n) * status_columns_.size(), 0.0);
  in_contact_.assign(n, false);
  pair_contacts_.clear();
  observations_.resize(n);
  decisions_.resize(n);
  controllers_.clear();
  noise_rngs_.clear();
  sensor_rngs_.clear();
  disabled_.assign(n, 0);
  diverged_.assign(n, 0);
  diverged_value_.assign(n, 0.0);
  active_cuts_.clear();
  for (const DisableFault& f : model_.faults.disable)
    if (f.robot < 0 || f.robot >= n) throw std::invalid_argument("Simulation: faults.disable names robot " + std::to_string(f.robot));
  for (const LinkCutFault& c : model_.faults.cuts)
    if (c.a < 0 || c.a >= n || c.b < 0 || c.b >= n || c.a == c.b)
      throw std::invalid_argument("Simulation: faults.cuts names a bad robot pair");
  for (int i = 0; i < n; ++i) {
    controllers_.push_back(info->create(model_, i, derive_seed(seed_, kStreamController + i)));
    noise_rngs_.emplace_back(derive_seed(seed_, static_cast<std::uint64_t>(i)));
    sensor_rngs_.emplace_back(derive_seed(seed_, kStreamSensor + static_cast<std::uint64_t>(i)));
    controllers_.back()->status(std::span<double>(status_).subspan(i * status_columns_.size(), status_columns_.size()));
  }
  medium_ = std::make_unique<Medium>(model_.comms, n, derive_seed(seed_, kStreamMedium));
  medium_->set_faults(&disabled_, &active_cuts_);

  // Cells as large as the shortest sensing range: a follower's query then
  // touches 27 cells; the leader's longer range touches a few more.
  grid_cell_ = kInfinity;
  for (const auto& r : model_.robots) grid_cell_ = std::min(grid_cell_, r.sensing_range);
  if (!(grid_cell_ > 0.0) || !std::isfinite(grid_cell_)) grid_cell_ = 1.0;
  body_radii_.clear();
  max_body_radius_ = 0.0;
  max_body_height_ = 0.0;
  for (const auto& r : model_.robots) {
    body_radii_.push_back(r.body_radius);
    max_body_radius_ = std::max(max_body_radius_, r.body_radius);
    max_body_height_ = std::max(max_body_height_, r.body_height);
  }
  // A sonar ring that sees robots queries the grid to its range: cells of that size
  // keep a step O(N·k) even with Method A's unlimited radio range (queries are exact,
  // so the cell size changes no result).
  for (const auto& r : model_.robots)
    if (r.use_sonar_ring && r.sonar_ring.see_robots && r.sonar_ring.max_range > 0.0)
      grid_cell_ = std::min(grid_cell_, r.sonar_ring.max_range + 2.0 * max_body_radius_);
  if (model_.world.periodic())
    for (Vec3& p : positions_) p = model_.world.wrap(p);
  grid_.build(positions_, grid_cell_, model_.world.periodic());
  near_reach_ = 0.0;
  rigid_.reset();
  if (model_.physics == Physics::Rigid) {
    rigid_ = std::make_unique<RigidWorld>(model_, positions_, headings_);
    rigid_drives_.assign(n, RigidDrive{});
  }
  step_ = 0;
  metrics_ = RunMetrics{};
  apply_faults();
  // The step-0 log row: each controller's status from its observation of the
  // initial state. Noise-free, so the sensor RNG streams (and the run) are
  // exactly as without it; observations_ is refilled by the first step().
  for (int i = 0; i < n; ++i) {
    if (disabled_[static_cast<std::size_t>(i)]) continue;
    sense(i, observations_[i]);
    controllers_[i]->observe_initial(observations_[i]);
    controllers_[i]->status(std::span<double>(status_).subspan(i * status_columns_.size(), status_columns_.size()));
  }
  update_metrics();
}

std::span<const double> Simulation::status(int i) const {
  return std::span<const double>(status_).subspan(static_cast<std::size_t>(i) * status_columns_.size(),
                                                  status_columns_.size());
}

long long Simulation::messages_delivered() const { return medium_->delivered(); }

void Simulation::sense(int i, Observation& obs) const {
  const RobotSpec& spec = model_.robots[i];
  obs.self = i;
  obs.step = step_;
  obs.time = time();
  obs.dt = model_.dt;
  obs.position = spec.localised ? std::optional<Vec3>(positions_[i]) : std::nullopt;
  obs.heading = spec.kinematics == Kinematics::Unicycle ? std::optional<double>(headings_[i]) : std::nullopt;
  obs.speed = speeds_[i];
  obs.velocity = spec.kinematics == Kinematics::DoubleIntegrator || spec.kinematics == Kinematics::ConstantSpeed
                     ? std::optional<Vec3>(velocities_[i])
                     : std::nullopt;
  thread_local std::vector<int> scratch;  // sense() runs on several threads at once
  if (!spec.occluded_by_robots && near_reach_ >= spec.sensing_range) {
    // The grid query update_metrics made on this same snapshot, filtered with the
    // grid's own test: exactly the query to sensing_range (SpatialGrid::within).
    // Its offsets are world.offset's bits, and their norms the grid's test.
    const std::vector<int>& near = near_of_[static_cast<std::size_t>(i)];
    const std::vector<signed char>& sight = sight_of_[static_cast<std::size_t>(i)];
    const std::vector<Vec3>& offsets = near_offsets_of_[static_cast<std::size_t>(i)];
    if (near_reach_ == spec.sensing_range) {
      read_neighbours(i, near, positions_, model_.world, obs.neighbours, &velocities_, spec.line_of_sight, sight.data(),
                      offsets.data());
    } else {
      thread_local std::vector<signed char> known;
      thread_local std::vector<Vec3> known_offsets;
      scratch.clear();
      known.clear();
      known_offsets.clear();
      for (std::size_t c = 0; c < near.size(); ++c)
        if (offsets[c].norm() < spec.sensing_range) {
          scratch.push_back(near[c]);
          known.push_back(sight[c]);
          known_offsets.push_back(offsets[c]);
        }
      read_neighbours(i, scratch, positions_, model_.world, obs.neighbours, &velocities_, spec.line_of_sight,
                      known.data(), known_offsets.data());
    }
  } else {
    sense_neighbours(i, spec.sensing_range, positions_, model_.world, grid_, scratch, obs.neighbours, &velocities_,
                     spec.occluded_by_robots ? &body_radii_ : nullptr, max_body_radius_, spec.line_of_sight);
  }
  if (!active_cuts_.empty())
    std::erase_if(obs.neighbours, [&](const NeighbourReading& r) { return cut(i, r.id); });
  if (spec.use_sonar_ring && spec.sonar_ring.see_robots)
    sense_sonar_ring(positions_[i], headings_[i], spec.sonar_ring, model_.world,
                     SonarRobotTargets{&positions_, &body_radii_, &grid_, i, max_body_radius_}, obs.obstacle_echoes,
                     &obs.obstacle_normals);
  else if (spec.use_sonar_ring)
    sense_sonar_ring(positions_[i], headings_[i], spec.sonar_ring, model_.world, obs.obstacle_echoes,
                     &obs.obstacle_normals);
  else if (spec.sonar_range > 0.0)
    sense_sonar(positions_[i], spec.sonar_range, model_.world, obs.obstacle_echoes, &obs.obstacle_normals);
  else {
    obs.obstacle_echoes.clear();
    obs.obstacle_normals.clear();
  }
  obs.inbox = medium_->inbox(i);
  obs.light = model_.light ? sense_light(i, *model_.light, spec.light_range, positions_, grid_, scratch,
                                         spec.light_occluded_by_robots ? &body_radii_ : nullptr, max_body_radius_,
                                         max_body_height_)
                           : std::nullopt;
}

bool Simulation::cut(int a, int b) const {
  // Most runs cut no link: no search per candidate pair then.
  if (active_cuts_.empty()) return false;
  return std::binary_search(active_cuts_.begin(), active_cuts_.end(), std::pair<int, int>(std::min(a, b), std::max(a, b)));
}

void Simulation::apply_faults() {
  const double t = time();
  const int leader = model_.leader_id();
  for (const DisableFault& f : model_.faults.disable) {
    if (t < f.time || disabled_[static_cast<std::size_t>(f.robot)]) continue;
    disabled_[static_cast<std::size_t>(f.robot)] = 1;
    ++metrics_.disabled_robots;
    velocities_[static_cast<std::size_t>(f.robot)] = Vec3::Zero();
    speeds_[static_cast<std::size_t>(f.robot)] = 0.0;
    if (f.robot == leader) metrics_.leader_lost_time = t;
  }
  active_cuts_.clear();
  for (const LinkCutFault& c : model_.faults.cuts)
    if (t >= c.from && t < c.until) active_cuts_.emplace_back(std::min(c.a, c.b), std::max(c.a, c.b));
  std::sort(active_cuts_.begin(), active_cuts_.end());
  active_cuts_.erase(std::unique(active_cuts_.begin(), active_cuts_.end()), active_cuts_.end());
}

void Simulation::add_sensor_noise(int i, Observation& obs) {
  const Faults& f = model_.faults;
  if (f.neighbour_noise_sigma <= 0.0 && f.sonar_noise_sigma <= 0.0) return;
  const RobotSpec& spec = model_.robots[static_cast<std::size_t>(i)];
  perturb_readings(f.neighbour_noise_sigma, f.sonar_noise_sigma, spec.kinematics == Kinematics::Unicycle || spec.planar,
                   sensor_rngs_[static_cast<std::size_t>(i)], obs.neighbours, obs.obstacle_echoes);
}

namespace {
// G's links: the shortest radio range (Method B's F_R, docs/method-b.md §B.2).
double link_range(const Model& model) {
  double link = kInfinity;
  for (const RobotSpec& r : model.robots) link = std::min(link, r.comm_range);
  return link;
}
}  // namespace

void Simulation::step() {
  if (finished()) return;
  if (!begun_) begin_step();
  end_step();
}

void Simulation::begin_step() {
  if (finished() || begun_) return;
  const int n = static_cast<int>(positions_.size());
  begun_ = true;

  // 1. Deliver what is due now, then sense: every observation is taken from
  //    the same snapshot of positions (grid_ indexes positions_). A disabled
  //    robot senses, decides and sends nothing.
  //    Each robot's sensing reads the snapshot and writes only its own
  //    observation (and its own sensor RNG), so threads change nothing.
  medium_->deliver(step_);
  parallel_for(n, threads_, [&](int i) {
    if (disabled_[static_cast<std::size_t>(i)]) return;
    sense(i, observations_[i]);
    add_sensor_noise(i, observations_[i]);
  });
}

const Observation* Simulation::observation(int i) const {
  if (!begun_ || disabled_[static_cast<std::size_t>(i)]) return nullptr;
  return &observations_[static_cast<std::size_t>(i)];
}

void Simulation::end_step() {
  if (finished()) return;
  if (!begun_) begin_step();
  begun_ = false;
  near_reach_ = 0.0;  // the robots move below; update_metrics queries the new snapshot
  radio_spans_all_ = false;
  const int n = static_cast<int>(positions_.size());

  // 2. Decide: all controllers from the same snapshot. A controller holds only
  //    its own memory, so they may run concurrently unless the method says not
  //    (MethodInfo::concurrent_decide).
  parallel_for(n, concurrent_decide_ ? threads_ : 1, [&](int i) {
    decisions_[i] = disabled_[static_cast<std::size_t>(i)] ? Decision{} : controllers_[i]->decide(observations_[i]);
  });

  // 3. Messages enter the medium now (range and line of sight at send time)
  //    and are read at step k + 1 + delay.
  const double link = link_range(model_);
  const bool known = links_current_ && medium_->config().line_of_sight;
  for (int i = 0; i < n; ++i)
    medium_->send(i, decisions_[i].outbox, step_, positions_, model_.robots, model_.world, grid_,
                  known && model_.robots[static_cast<std::size_t>(i)].comm_range == link
                      ? &links_of_[static_cast<std::size_t>(i)]
                      : nullptr);
  links_current_ = false;  // the robots move below

  // 4. Integrate u(k+1) = u(k) + dt·s·c + n, n ~ N(0, σ²I) (eqs. 1, 25), plus
  //    dt times the drift field at u(k). A disabled robot only drifts.
  //    Per robot (its own noise RNG), so this too may be spread over threads.
  const double sigma = model_.process_noise_sigma;
  const bool drift = model_.faults.has_drift();
  //    The guard: a robot whose command, new position or new velocity is
  //    non-finite or beyond its plausibility bound keeps its last state and
  //    ends the run `diverged` (marked per robot here, reported serially below).
  parallel_for(n, concurrent_decide_ ? threads_ : 1, [&](int i) {
    const RobotSpec& spec = model_.robots[i];
    const Command& cmd = decisions_[i].command;
    const bool planar = spec.kinematics == Kinematics::Unicycle || spec.planar;
    const Vec3 last_position = positions_[i], last_velocity = velocities_[i];
    const double last_heading = headings_[i], last_speed = speeds_[i];
    const auto diverge = [&](char what, double value) {
      positions_[i] = last_position;
      velocities_[i] = last_velocity;
      headings_[i] = last_heading;
      speeds_[i] = last_speed;
      diverged_[static_cast<std::size_t>(i)] = what;
      diverged_value_[static_cast<std::size_t>(i)] = value;
    };
    const auto check_state = [&] {
      if (const auto bad = outside(positions_[i], kMaxPlausiblePosition))
        diverge(kDivergedPosition, *bad);
      else if (const auto bad_v = outside(velocities_[i], kMaxPlausibleVelocity))
        diverge(kDivergedVelocity, *bad_v);
    };
    Vec3 carried = drift ? Vec3(model_.dt * model_.faults.drift(positions_[i])) : Vec3::Zero();
    if (planar) carried.z() = 0.0;
    if (rigid_) {
      // The engine moves the robot after this loop; here only its drive is
      // set: the wheels (saturated as below) and, as a velocity held over the
      // step, what the drift and the process noise would have moved it by.
      RigidDrive& d = rigid_drives_[static_cast<std::size_t>(i)];
      Vec3 moved = carried;
      if (!disabled_[static_cast<std::size_t>(i)] && sigma > 0.0) {
        Rng& rng = noise_rngs_[i];
        const double nx = rng.normal(), ny = rng.normal(), nz = rng.normal();
        moved += sigma * Vec3(nx, ny, nz);
      }
      d = RigidDrive{0.0, 0.0, moved.head<2>() / model_.dt};
      if (disabled_[static_cast<std::size_t>(i)]) return;
      if (const auto bad = outside(Vec3(cmd.forward_speed, cmd.turn_rate, 0.0), kMaxPlausibleCommand))
        return diverge(kDivergedCommand, *bad);
      const UnicycleParams wheels{spec.wheel_base, spec.wheel_max_speed, spec.body_radius};
      const WheelCommand w = saturate_wheels(std::clamp(cmd.forward_speed, -spec.max_speed, spec.max_speed),
                                             cmd.turn_rate, wheels);
      d.v = w.v;
      d.omega = w.omega;
      controllers_[i]->status(std::span<double>(status_).subspan(i * status_columns_.size(), status_columns_.size()));
      return;
    }
    if (disabled_[static_cast<std::size_t>(i)]) {
      positions_[i] += carried;
      velocities_[i] = Vec3::Zero();
      speeds_[i] = 0.0;
      check_state();
      return;
    }
    Vec3 noise = carried;
    if (sigma > 0.0) {
      Rng& rng = noise_rngs_[i];
      const double nx = rng.normal(), ny = rng.normal(), nz = rng.normal();
      noise += sigma * Vec3(nx, ny, planar ? 0.0 : nz);
    }
    if (spec.kinematics == Kinematics::Unicycle) {
      if (const auto bad = outside(Vec3(cmd.forward_speed, cmd.turn_rate, 0.0), kMaxPlausibleCommand))
        return diverge(kDivergedCommand, *bad);
      // Saturate the wheels, recompute (v, ω) from them, then move along the exact arc (docs/method-a.md §A.1).
      const UnicycleParams wheels{spec.wheel_base, spec.wheel_max_speed, spec.body_radius};
      WheelCommand w = saturate_wheels(std::clamp(cmd.forward_speed, -spec.max_speed, spec.max_speed),
                                       cmd.turn_rate, wheels);
      const UnicyclePose pose =
          integrate_arc({positions_[i].x(), positions_[i].y(), headings_[i]}, w.v, w.omega, model_.dt);
      velocities_[i] = w.v * Vec3(std::cos(pose.theta), std::sin(pose.theta), 0.0);
      speeds_[i] = w.v;
      headings_[i] = pose.theta;
      positions_[i] = Vec3(pose.x, pose.y, positions_[i].z()) + noise;
    } else if (spec.kinematics == Kinematics::DoubleIntegrator) {
      // Semi-implicit Euler with both limits (point_kinematics.hpp, docs/baseline-models.md §C.1).
      if (const auto bad = outside(cmd.acceleration, kMaxPlausibleCommand)) return diverge(kDivergedCommand, *bad);
      const PointState next = step_double_integrator({positions_[i], velocities_[i]}, cmd.acceleration,
                                                     spec.max_acceleration, spec.max_speed, model_.dt, planar);
      velocities_[i] = next.velocity;
      speeds_[i] = next.velocity.norm();
      if (speeds_[i] > 1e-12) headings_[i] = std::atan2(next.velocity.y(), next.velocity.x());
      positions_[i] = next.position + noise;
    } else if (spec.kinematics == Kinematics::ConstantSpeed) {
      // Vicsek et al. 1995: the new direction is applied at once (docs/baseline-models.md §C.3).
      if (const auto bad = outside(cmd.direction, kMaxPlausibleCommand)) return diverge(kDivergedCommand, *bad);
      const Vec3 facing(std::cos(headings_[i]), std::sin(headings_[i]), 0.0);
      const PointState next = step_constant_speed({positions_[i], velocities_[i]}, cmd.direction, facing,
                                                  spec.max_speed, model_.dt, planar);
      velocities_[i] = next.velocity;
      speeds_[i] = spec.max_speed;
      if (next.velocity.head<2>().norm() > 1e-12) headings_[i] = std::atan2(next.velocity.y(), next.velocity.x());
      positions_[i] = next.position + noise;
    } else {
      Vec3 v = cmd.velocity;
      if (const auto bad = outside(v, kMaxPlausibleCommand)) return diverge(kDivergedCommand, *bad);
      if (spec.planar) v.z() = 0.0;
      const double speed = v.norm();
      if (speed > spec.max_speed) v *= spec.max_speed / speed;  // actuator saturation
      velocities_[i] = v;
      speeds_[i] = v.norm();
      if (speeds_[i] > 1e-12) headings_[i] = std::atan2(v.y(), v.x());
      positions_[i] += model_.dt * v + noise;
    }
    check_state();
    controllers_[i]->status(std::span<double>(status_).subspan(i * status_columns_.size(), status_columns_.size()));
  });
  if (rigid_) step_rigid();
  // Serial, in id order, so the robot reported does not depend on the threads.
  int diverged = -1;
  for (int i = 0; i < n && diverged < 0; ++i)
    if (diverged_[static_cast<std::size_t>(i)]) diverged = i;

  // 5. Contacts, faults due at the new time, metrics on the new state.
  ++step_;
  // Periodic boundaries: positions wrap after integration (Vicsek et al. 1995).
  if (model_.world.periodic())
    for (Vec3& p : positions_) p = model_.world.wrap(p);
  grid_.build(positions_, grid_cell_, model_.world.periodic());
  if (model_.resolve_robot_collisions && !rigid_) resolve_robot_collisions();
  if (model_.contact == ContactPolicy::Resolve && !rigid_) resolve_contacts();
  apply_faults();
  update_metrics();
  if (diverged >= 0) {
    const auto k = static_cast<std::size_t>(diverged);
    metrics_.end = EndReason::Diverged;
    metrics_.diverged_robot = diverged;
    metrics_.diverged_quantity = diverged_[k] == kDivergedCommand    ? "command"
                                 : diverged_[k] == kDivergedPosition ? "position"
                                                                     : "velocity";
    metrics_.diverged_value = diverged_value_[k];
  }
}

namespace {
// Bodies within this of touching count as in contact: Resolve leaves them
// exactly touching, and rounding must not hide that contact.
constexpr double kContactSlop = 1e-9;  // m

// Outward unit normal of the obstacle surface nearest p (gradient of the
// signed distance by central differences: defined inside, outside and on the
// surface alike, where the closest point alone gives no direction).
Vec3 surface_normal(const World& world, const Vec3& p, bool planar) {
  const double h = 1e-6 * std::max(1.0, p.cwiseAbs().maxCoeff());
  Vec3 g = Vec3::Zero();
  for (int k = 0; k < (planar ? 2 : 3); ++k) {
    Vec3 e = Vec3::Zero();
    e[k] = h;
    g[k] = world.clearance(p + e) - world.clearance(p - e);
  }
  const double norm = g.norm();
  if (norm > 1e-300 && std::isfinite(norm)) return g / norm;
  return planar ? Vec3(1, 0, 0) : Vec3(0, 0, 1);
}
}  // namespace

void Simulation::resolve_contacts() {
  // Position-level contact resolution (a projection, as in position-based
  // dynamics): robots pressed together are pushed apart symmetrically, then
  // every robot is pushed out of the obstacles to touch their surface. A few
  // passes settle robots wedged between obstacles and neighbours.
  const int n = static_cast<int>(positions_.size());
  double max_body = 0.0;
  for (const RobotSpec& r : model_.robots) max_body = std::max(max_body, r.body_radius);
  for (int pass = 0; pass < 4; ++pass) {
    bool moved = false;
    if (max_body > 0.0) {
      for (int i = 0; i < n; ++i) {
        scratch_.clear();
        grid_.query(positions_[i], 2.0 * max_body, scratch_);
        for (int j : scratch_) {
          if (j <= i) continue;
          const double touch = model_.robots[i].body_radius + model_.robots[j].body_radius;
          Vec3 d = model_.world.offset(positions_[i], positions_[j]);
          if (model_.robots[i].kinematics == Kinematics::Unicycle || model_.robots[i].planar) d.z() = 0.0;
          const double dist = d.norm();
          if (dist >= touch) continue;
          // Coincident robots have no separating direction: a fixed one from
          // the ids keeps the result deterministic and finite.
          const Vec3 u = dist > 1e-12 ? Vec3(d / dist) : Vec3(std::cos(i + 0.5 * j), std::sin(i + 0.5 * j), 0.0);
          const Vec3 push = 0.5 * (touch - dist) * u;
          positions_[i] -= push;
          positions_[j] += push;
          moved = true;
        }
      }
    }
    for (int i = 0; i < n; ++i) {
      const double r = model_.robots[i].body_radius;
      const bool planar = model_.robots[i].kinematics == Kinematics::Unicycle || model_.robots[i].planar;
      for (int k = 0; k < 3; ++k) {
        const double c = model_.world.clearance(positions_[i]);
        if (!(c < r)) break;
        positions_[i] += (r - c + kContactSlop * 0.5) * surface_normal(model_.world, positions_[i], planar);
        moved = true;
      }
    }
    if (!moved) break;
    if (model_.world.periodic())
      for (Vec3& p : positions_) p = model_.world.wrap(p);
    grid_.build(positions_, grid_cell_, model_.world.periodic());
  }
}

void Simulation::resolve_robot_collisions() {
  // Robots as solid discs (docs/baseline-models.md §C.5): ARGoS's 2D rigid-body engine
  // resolves contacts with impulses over 10 sub-steps; here each pass projects
  // every overlapping pair apart along the line of centres, half each
  // (momentum-free: positions only, as in position-based dynamics). Pairs are
  // found once per step through the grid with a margin of one body radius, so
  // the passes cost O(contacts) each; a pair pushed into contact from farther
  // than that margin in one step is resolved on the next step.
  const int n = static_cast<int>(positions_.size());
  if (!(max_body_radius_ > 0.0)) return;
  pairs_.clear();
  for (int i = 0; i < n; ++i) {
    scratch_.clear();
    grid_.query(positions_[i], 3.0 * max_body_radius_, scratch_);
    for (int j : scratch_)
      if (j > i) pairs_.emplace_back(i, j);
  }
  bool moved = false;
  for (int pass = 0; pass < model_.robot_collision_iterations; ++pass) {
    bool any = false;
    for (const auto& [i, j] : pairs_) {
      const double touch = body_radii_[i] + body_radii_[j];
      Vec3 d = model_.world.offset(positions_[i], positions_[j]);
      const bool planar = model_.robots[i].kinematics == Kinematics::Unicycle || model_.robots[i].planar;
      if (planar) d.z() = 0.0;
      const double dist = d.norm();
      if (dist >= touch) continue;
      // Coincident robots: a fixed direction from the ids keeps it deterministic.
      const Vec3 u = dist > 1e-12 ? Vec3(d / dist) : Vec3(std::cos(i + 0.5 * j), std::sin(i + 0.5 * j), 0.0);
      const Vec3 push = 0.5 * (touch - dist) * u;
      positions_[i] -= push;
      positions_[j] += push;
      any = true;
    }
    if (!any) break;
    moved = true;
  }
  if (!moved) return;
  if (model_.world.periodic())
    for (Vec3& p : positions_) p = model_.world.wrap(p);
  grid_.build(positions_, grid_cell_, model_.world.periodic());
}

void Simulation::step_rigid() {
  // One thread, in id order: Chipmunk's space is not shared, and the same
  // sequence of calls gives the same result at any thread count.
  const int n = static_cast<int>(positions_.size());
  for (int i = 0; i < n; ++i) {
    const RigidDrive& d = rigid_drives_[static_cast<std::size_t>(i)];
    if (diverged_[static_cast<std::size_t>(i)]) {
      rigid_->drive(i, 0.0, 0.0, Eigen::Vector2d::Zero());
      continue;
    }
    rigid_->drive(i, d.v, d.omega, d.extra);
  }
  rigid_->step(model_.dt);
  for (int i = 0; i < n; ++i) {
    const std::size_t k = static_cast<std::size_t>(i);
    if (diverged_[k]) continue;
    const Eigen::Vector2d p = rigid_->position(i), v = rigid_->velocity(i);
    const double a = rigid_->angle(i);
    const Vec3 position(p.x(), p.y(), positions_[k].z()), velocity(v.x(), v.y(), 0.0);
    // The guard of the kinematic path: an implausible new state is not taken,
    // and the body is put back where it was.
    const auto bad_p = outside(position, kMaxPlausiblePosition);
    const auto bad_v = bad_p ? std::nullopt : outside(velocity, kMaxPlausibleVelocity);
    if (bad_p || bad_v || !std::isfinite(a)) {
      diverged_[k] = bad_p ? kDivergedPosition : kDivergedVelocity;
      diverged_value_[k] = bad_p ? *bad_p : bad_v ? *bad_v : a;
      rigid_->reset_body(i, positions_[k].head<2>(), headings_[k]);
      continue;
    }
    positions_[k] = position;
    velocities_[k] = velocity;
    headings_[k] = wrap_angle(a);
    // Odometry: the body's speed along its heading (a pushed robot may move sideways).
    speeds_[k] = disabled_[k] ? 0.0 : velocity.x() * std::cos(a) + velocity.y() * std::sin(a);
  }
}

void Simulation::run() {
  while (!finished()) step();
}

int Simulation::bookkeeping_threads(int n) const {
  // A small swarm's bookkeeping costs less than waking the threads twice more
  // per step (on a busy machine, far less); the result is the same either way.
  return n >= 2048 ? threads_ : 1;
}


double Simulation::radio_link_range() const { return link_range(model_); }

bool Simulation::graph_connected(bool links_listed) const {
  const int n = static_cast<int>(positions_.size());
  const double link = link_range(model_);
  // Disabled robots are not part of G: they relay nothing.
  std::vector<char>& seen = bfs_seen_;
  seen.assign(disabled_.begin(), disabled_.end());
  const int active = n - static_cast<int>(std::count(seen.begin(), seen.end(), 1));
  if (active <= 1) return true;
  // Every robot's links are found first, each on its own slot and spread over
  // the threads (the grid queries and line-of-sight tests are the cost); the
  // search below then walks the same lists in the same order on one thread, so
  // the answer cannot depend on the thread count. With an unlimited radio range
  // the lists would be N² long, so that case keeps the search's own queries.
  const bool listed = std::isfinite(link);
  auto linked = [&](int u, int v) {
    return !cut(u, v) && !model_.world.sight_blocked(positions_[u], positions_[v]);
  };
  if (listed && !links_listed) {
    links_of_.resize(static_cast<std::size_t>(n));
    parallel_for(n, bookkeeping_threads(n), [&](int u) {
      std::vector<int>& links = links_of_[static_cast<std::size_t>(u)];
      links.clear();
      if (disabled_[static_cast<std::size_t>(u)]) return;
      grid_.query(positions_[u], link, links);
      std::erase_if(links, [&](int v) {
        return v == u || disabled_[static_cast<std::size_t>(v)] || !linked(u, v);
      });
    });
    links_current_ = true;
  }
  const int start = static_cast<int>(std::find(seen.begin(), seen.end(), 0) - seen.begin());
  // Raw pointers, the queue sized once: through the vectors every mark made
  // the compiler reload their storage (a char store may alias anything).
  bfs_queue_.resize(static_cast<std::size_t>(n));
  int* __restrict__ queue = bfs_queue_.data();
  char* __restrict__ mark = seen.data();
  queue[0] = start;
  mark[start] = 1;
  int reached = 1;
  for (int head = 0; head < reached; ++head) {
    const int u = queue[head];
    if (!listed) {
      scratch_.clear();
      grid_.query(positions_[u], link, scratch_);
    }
    const std::vector<int>& row = listed ? links_of_[static_cast<std::size_t>(u)] : scratch_;
    for (const int* v = row.data(), *end = v + row.size(); v != end; ++v) {
      if (mark[*v] || (!listed && !linked(u, *v))) continue;
      mark[*v] = 1;
      queue[reached++] = *v;
    }
  }
  return reached == active;
}

void Simulation::update_metrics() {
  const int n = static_cast<int>(positions_.size());
  RunMetrics& m = metrics_;
  m.steps = step_;

  // The per-robot parts (a clearance, a grid query for the closest pair and
  // body contacts) run on the simulation's threads into per-robot slots; the
  // counts and minima below are then taken serially in index order, exactly
  // as a single thread would.
  clearance_.resize(static_cast<std::size_t>(n));
  nearest_higher_.resize(static_cast<std::size_t>(n));
  contacts_of_.resize(static_cast<std::size_t>(n));
  // graph_connected's links come from the same grid query when the radio range
  // is finite and not much longer than a cell (a query to the longer of the two
  // radii, filtered by each with the grid's own test, is exact for both): one
  // query per robot instead of two. A longer radio range keeps its own queries.
  const double link = link_range(model_);
  const bool share_links = step_ > 0 && std::isfinite(link) && link <= 2.0 * grid_cell_;
  const double reach = share_links ? std::max(grid_cell_, link) : grid_cell_;
  links_current_ = share_links;
  if (share_links) links_of_.resize(static_cast<std::size_t>(n));
  near_of_.resize(static_cast<std::size_t>(n));
  sight_of_.resize(static_cast<std::size_t>(n));
  near_offsets_of_.resize(static_cast<std::size_t>(n));
  parallel_for(n, bookkeeping_threads(n), [&](int i) {
    const std::size_t si = static_cast<std::size_t>(i);
    if (!disabled_[si]) clearance_[si] = model_.world.clearance(positions_[i]) - model_.robots[i].body_radius;
    // Closest pair and body contacts, via the grid (pairs farther than a cell
    // are never the minimum of interest, nor in contact).
    // The query's offsets (world.offset's bits) give every distance below
    // and sensing's readings: grid_.within(p_i, j, r) is offsets[c].norm() < r.
    std::vector<int>& near = near_of_[si];
    std::vector<Vec3>& offsets = near_offsets_of_[si];
    near.clear();
    grid_.query(positions_[i], reach, near, &offsets);
    std::vector<signed char>& sight = sight_of_[si];
    sight.assign(near.size(), -1);
    if (share_links) {
      // graph_connected's list: linked robots in range, as its own query would find them.
      std::vector<int>& links = links_of_[si];
      links.clear();
      if (!disabled_[si])
        for (std::size_t c = 0; c < near.size(); ++c) {
          const int v = near[c];
          if (v == i || disabled_[static_cast<std::size_t>(v)] || !(reach == link || offsets[c].norm() < link) ||
              cut(i, v))
            continue;
          const bool blocked = model_.world.sight_blocked(positions_[i], positions_[v]);
          sight[c] = blocked ? 1 : 0;
          if (!blocked) links.push_back(v);
        }
    }
    double nearest = kInfinity;
    std::vector<int>& touching = contacts_of_[si];
    touching.clear();
    for (std::size_t c = 0; c < near.size(); ++c) {
      const int j = near[c];
      if (j <= i) continue;
      // world.offset(p_j, p_i) is −offsets[c] component for component: the same norm.
      const double d = offsets[c].norm();
      if (reach != grid_cell_ && !(d < grid_cell_)) continue;
      nearest = std::min(nearest, d);
      if (d < model_.robots[i].body_radius + model_.robots[j].body_radius + kContactSlop) touching.push_back(j);
    }
    nearest_higher_[si] = nearest;
  });
  near_reach_ = reach;

  // Clearance: robot surface to obstacle surface; a contact onset is a collision.
  double step_min = kInfinity;
  bool collided = false;
  for (int i = 0; i < n; ++i) {
    // A disabled robot is debris: the drift may press it against a rock, which
    // says nothing about the controllers, so it is left out of the clearance.
    if (disabled_[static_cast<std::size_t>(i)]) {
      in_contact_[i] = false;
      continue;
    }
    const double c = clearance_[static_cast<std::size_t>(i)];
    step_min = std::min(step_min, c);
    const bool contact = c <= kContactSlop;
    if (contact && !in_contact_[i]) {
      ++m.collisions;
      if (m.first_collision_time < 0.0) m.first_collision_time = time();
      collided = true;
    }
    in_contact_[i] = contact;
  }
  m.min_clearance = std::min(m.min_clearance, step_min);
  if (std::isfinite(step_min)) m.clearance_sum += step_min;

  std::vector<std::pair<int, int>> contacts;
  for (int i = 0; i < n; ++i) {
    m.min_interrobot = std::min(m.min_interrobot, nearest_higher_[static_cast<std::size_t>(i)]);
    for (int j : contacts_of_[static_cast<std::size_t>(i)]) contacts.emplace_back(i, j);
  }
  std::sort(contacts.begin(), contacts.end());
  bool robots_touched = false;
  for (const auto& c : contacts)
    if (!std::binary_search(pair_contacts_.begin(), pair_contacts_.end(), c)) {
      ++m.robot_contacts;
      if (m.first_robot_contact_time < 0.0) m.first_robot_contact_time = time();
      robots_touched = true;
    }
  pair_contacts_ = std::move(contacts);

  radio_spans_all_ = false;
  if (step_ > 0) {
    const bool connected = graph_connected(share_links);
    if (!connected) ++m.disconnected_steps;
    radio_spans_all_ = connected && std::find(disabled_.begin(), disabled_.end(), 1) == disabled_.end();
  }

  // End conditions, in order of precedence: a collision ends the run as a
  // failure (the paper) unless contacts are resolved; a lost leader ends it
  // after the grace period, with its own reason, whatever else happens first.
  if (collided && model_.contact == ContactPolicy::EndRun) {
    m.end = EndReason::Collision;
    return;
  }
  // Method A's flock must not touch itself either (docs/method-a.md §A.6), so there a robot
  // contact is a failure like an obstacle contact; Kim's rule (Method B) has
  // none, so its contacts are only counted (MethodInfo::robot_contact_fails).
  if (robots_touched && robot_contact_fails_ && model_.contact == ContactPolicy::EndRun) {
    m.end = EndReason::RobotContact;
    return;
  }
  const int leader = model_.leader_id();
  if (m.leader_lost_time >= 0.0) {
    if (time() >= m.leader_lost_time + model_.faults.leader_loss_grace - 1e-9 || step_ >= model_.max_steps)
      m.end = EndReason::LeaderLost;
    return;
  }
  // With a leader the goal is the leader's; without one it is the swarm's, and
  // the enabled robots' centroid is what reaches it (docs/scenario-format.md
  // "mission"). Disabled robots are debris, as in the clearance above.
  std::optional<Vec3> goal_point;
  if (model_.mission.goal && leader >= 0) {
    goal_point = positions_[leader];
  } else if (model_.mission.goal) {
    Vec3 sum = Vec3::Zero();
    int enabled = 0;
    for (int i = 0; i < n; ++i)
      if (!disabled_[static_cast<std::size_t>(i)]) {
        sum += positions_[i];
        ++enabled;
      }
    if (enabled > 0) goal_point = sum / static_cast<double>(enabled);
  }
  if (goal_point) {
    const double goal_distance = (*goal_point - *model_.mission.goal).norm();
    if (goal_distance <= model_.mission.goal_tolerance) {
      m.end = EndReason::Goal;
      m.time_to_goal = time();
      return;
    }
    // Progress = the best distance so far shrinks by a goal tolerance; a
    // livelocked or trapped leader (or swarm) then ends the run long before max_steps.
    if (goal_distance <= m.best_goal_distance - model_.mission.goal_tolerance) {
      m.best_goal_distance = goal_distance;
      m.last_progress_time = time();
    } else if (model_.mission.stall_timeout > 0.0 &&
               time() - m.last_progress_time >= model_.mission.stall_timeout - 1e-9) {
      m.end = EndReason::Stalled;
      return;
    }
  }
  if (step_ >= model_.max_steps) m.end = EndReason::TimeLimit;
}

}  // namespace flocksim
