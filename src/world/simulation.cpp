#include "flocksim/simulation.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "flocksim/registry.hpp"
#include "flocksim/scenario.hpp"
#include "flocksim/sensing.hpp"
#include "flocksim/unicycle.hpp"

namespace flocksim {

const char* to_string(EndReason r) {
  switch (r) {
    case EndReason::Running: return "running";
    case EndReason::Goal: return "goal";
    case EndReason::Collision: return "collision";
    case EndReason::TimeLimit: return "time_limit";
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

void Simulation::init(std::vector<Vec3> initial_positions) {
  const int n = static_cast<int>(model_.robots.size());
  if (n < 1) throw std::invalid_argument("Simulation: the model has no robots");
  if (static_cast<int>(initial_positions.size()) != n)
    throw std::invalid_argument("Simulation: " + std::to_string(initial_positions.size()) +
                                " initial positions for " + std::to_string(n) + " robots");
  for (const Vec3& p : initial_positions)
    if (!is_finite(p)) throw std::invalid_argument("Simulation: non-finite initial position");
  const ControllerInfo* info = find_controller(model_.controller);
  if (!info) throw std::invalid_argument("Simulation: unknown controller '" + model_.controller + "'");

  positions_ = std::move(initial_positions);
  velocities_.assign(n, Vec3::Zero());
  headings_.assign(n, 0.0);
  speeds_.assign(n, 0.0);
  for (int i = 0; i < n; ++i) {
    if (i < static_cast<int>(model_.deployment.headings.size())) headings_[i] = model_.deployment.headings[i];
    if (model_.robots[i].kinematics == Kinematics::Unicycle) {
      speeds_[i] = model_.deployment.initial_speed;
      velocities_[i] = speeds_[i] * Vec3(std::cos(headings_[i]), std::sin(headings_[i]), 0.0);
    }
  }
  status_columns_ = info->status_columns;
  status_.assign(static_cast<std::size_t>(n) * status_columns_.size(), 0.0);
  in_contact_.assign(n, false);
  pair_contacts_.clear();
  observations_.resize(n);
  decisions_.resize(n);
  controllers_.clear();
  noise_rngs_.clear();
  for (int i = 0; i < n; ++i) {
    controllers_.push_back(info->create(model_, i, derive_seed(seed_, kStreamController + i)));
    noise_rngs_.emplace_back(derive_seed(seed_, static_cast<std::uint64_t>(i)));
    controllers_.back()->status(std::span<double>(status_).subspan(i * status_columns_.size(), status_columns_.size()));
  }
  medium_ = std::make_unique<Medium>(model_.comms, n, derive_seed(seed_, kStreamMedium));

  // Cells as large as the shortest sensing range: a follower's query then
  // touches 27 cells; the leader's longer range touches a few more.
  grid_cell_ = kInfinity;
  for (const auto& r : model_.robots) grid_cell_ = std::min(grid_cell_, r.sensing_range);
  if (!(grid_cell_ > 0.0) || !std::isfinite(grid_cell_)) grid_cell_ = 1.0;
  grid_.build(positions_, grid_cell_);
  step_ = 0;
  metrics_ = RunMetrics{};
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
  sense_neighbours(i, spec.sensing_range, positions_, model_.world, grid_, scratch_, obs.neighbours);
  if (spec.use_sonar_ring)
    sense_sonar_ring(positions_[i], headings_[i], spec.sonar_ring, model_.world, obs.obstacle_echoes);
  else if (spec.sonar_range > 0.0)
    sense_sonar(positions_[i], spec.sonar_range, model_.world, obs.obstacle_echoes);
  else
    obs.obstacle_echoes.clear();
  obs.inbox = medium_->inbox(i);
}

void Simulation::step() {
  if (finished()) return;
  const int n = static_cast<int>(positions_.size());

  // 1. Deliver what is due now, then sense: every observation is taken from
  //    the same snapshot of positions (grid_ indexes positions_).
  medium_->deliver(step_);
  for (int i = 0; i < n; ++i) sense(i, observations_[i]);

  // 2. Decide: all controllers from the same snapshot, in id order.
  for (int i = 0; i < n; ++i) decisions_[i] = controllers_[i]->decide(observations_[i]);

  // 3. Messages enter the medium now (range and line of sight at send time)
  //    and are read at step k + 1 + delay.
  for (int i = 0; i < n; ++i)
    medium_->send(i, decisions_[i].outbox, step_, positions_, model_.robots, model_.world, grid_);

  // 4. Integrate u(k+1) = u(k) + dt·s·c + n, n ~ N(0, σ²I) (eqs. 1, 25).
  const double sigma = model_.process_noise_sigma;
  for (int i = 0; i < n; ++i) {
    const RobotSpec& spec = model_.robots[i];
    const Command& cmd = decisions_[i].command;
    Vec3 noise = Vec3::Zero();
    if (sigma > 0.0) {
      Rng& rng = noise_rngs_[i];
      const double nx = rng.normal(), ny = rng.normal(), nz = rng.normal();
      noise = sigma * Vec3(nx, ny, spec.kinematics == Kinematics::Unicycle ? 0.0 : nz);
    }
    if (spec.kinematics == Kinematics::Unicycle) {
      if (!std::isfinite(cmd.forward_speed) || !std::isfinite(cmd.turn_rate))
        throw std::logic_error("controller of robot " + std::to_string(i) + " returned a non-finite command at step " +
                               std::to_string(step_));
      // Saturate the wheels, recompute (v, ω) from them, then move along the exact arc (SPEC A.1).
      const UnicycleParams wheels{spec.wheel_base, spec.wheel_max_speed, spec.body_radius};
      WheelCommand w = saturate_wheels(std::clamp(cmd.forward_speed, -spec.max_speed, spec.max_speed),
                                       cmd.turn_rate, wheels);
      const UnicyclePose pose =
          integrate_arc({positions_[i].x(), positions_[i].y(), headings_[i]}, w.v, w.omega, model_.dt);
      velocities_[i] = w.v * Vec3(std::cos(pose.theta), std::sin(pose.theta), 0.0);
      speeds_[i] = w.v;
      headings_[i] = pose.theta;
      positions_[i] = Vec3(pose.x, pose.y, positions_[i].z()) + noise;
    } else {
      Vec3 v = cmd.velocity;
      if (!is_finite(v))
        throw std::logic_error("controller of robot " + std::to_string(i) +
                               " returned a non-finite velocity at step " + std::to_string(step_));
      const double speed = v.norm();
      if (speed > spec.max_speed) v *= spec.max_speed / speed;  // actuator saturation
      velocities_[i] = v;
      speeds_[i] = v.norm();
      if (speeds_[i] > 1e-12) headings_[i] = std::atan2(v.y(), v.x());
      positions_[i] += model_.dt * v + noise;
    }
    controllers_[i]->status(std::span<double>(status_).subspan(i * status_columns_.size(), status_columns_.size()));
  }

  // 5. Metrics on the new state.
  ++step_;
  grid_.build(positions_, grid_cell_);
  update_metrics();
}

void Simulation::run() {
  while (!finished()) step();
}

bool Simulation::gathered_now() const {
  const int leader = model_.leader_id();
  if (leader < 0) return false;
  const double radius = model_.leader_flocking.eta * model_.leader_flocking.follower_range;
  for (int i = 0; i < static_cast<int>(positions_.size()); ++i)
    if (i != leader && (positions_[i] - positions_[leader]).norm() >= radius) return false;
  return true;
}

bool Simulation::graph_connected() const {
  const int n = static_cast<int>(positions_.size());
  if (n <= 1) return true;
  const double link = model_.leader_flocking.follower_range;
  std::vector<char> seen(n, 0);
  std::vector<int> queue{0};
  seen[0] = 1;
  int reached = 1;
  for (std::size_t head = 0; head < queue.size(); ++head) {
    const int u = queue[head];
    scratch_.clear();
    grid_.query(positions_[u], link, scratch_);
    for (int v : scratch_) {
      if (seen[v] || model_.world.segment_blocked(positions_[u], positions_[v])) continue;
      seen[v] = 1;
      ++reached;
      queue.push_back(v);
    }
  }
  return reached == n;
}

void Simulation::update_metrics() {
  const int n = static_cast<int>(positions_.size());
  RunMetrics& m = metrics_;
  m.steps = step_;

  // Clearance: robot surface to obstacle surface; a contact onset is a collision.
  double step_min = kInfinity;
  bool collided = false;
  for (int i = 0; i < n; ++i) {
    const double c = model_.world.clearance(positions_[i]) - model_.robots[i].body_radius;
    step_min = std::min(step_min, c);
    const bool contact = c <= 0.0;
    if (contact && !in_contact_[i]) {
      ++m.collisions;
      if (m.first_collision_time < 0.0) m.first_collision_time = time();
      collided = true;
    }
    in_contact_[i] = contact;
  }
  m.min_clearance = std::min(m.min_clearance, step_min);
  if (std::isfinite(step_min)) m.clearance_sum += step_min;

  // Closest pair and body contacts, via the grid (pairs farther than a cell
  // are never the minimum of interest, nor in contact).
  std::vector<std::pair<int, int>> contacts;
  for (int i = 0; i < n; ++i) {
    scratch_.clear();
    grid_.query(positions_[i], grid_cell_, scratch_);
    for (int j : scratch_) {
      if (j <= i) continue;
      const double d = (positions_[i] - positions_[j]).norm();
      m.min_interrobot = std::min(m.min_interrobot, d);
      if (d < model_.robots[i].body_radius + model_.robots[j].body_radius) contacts.emplace_back(i, j);
    }
  }
  std::sort(contacts.begin(), contacts.end());
  for (const auto& c : contacts)
    if (!std::binary_search(pair_contacts_.begin(), pair_contacts_.end(), c)) ++m.robot_contacts;
  pair_contacts_ = std::move(contacts);

  if (step_ > 0) {
    if (gathered_now()) ++m.gathered_steps;
    const int leader = model_.leader_id();
    if (leader >= 0 && !status_columns_.empty() && status_columns_[0] == "gathering" && status(leader)[0] != 0.0)
      ++m.gathering_steps;
    if (!graph_connected()) ++m.disconnected_steps;
  }

  // End conditions, in order of precedence: a collision ends the run as a failure (the paper).
  if (collided) {
    m.end = EndReason::Collision;
    return;
  }
  const int leader = model_.leader_id();
  if (model_.mission.goal && leader >= 0 &&
      (positions_[leader] - *model_.mission.goal).norm() <= model_.mission.goal_tolerance) {
    m.end = EndReason::Goal;
    m.time_to_goal = time();
    return;
  }
  if (step_ >= model_.max_steps) m.end = EndReason::TimeLimit;
}

}  // namespace flocksim
