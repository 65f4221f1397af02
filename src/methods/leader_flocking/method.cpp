// Method B's registration: what it needs from the engine, its parameters'
// derived defaults and cross-checks, its controllers and its figures.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "flocksim/batch.hpp"
#include "flocksim/registry.hpp"
#include "flocksim/simulation.hpp"
#include "methods/leader_flocking/leader_flocking.hpp"

namespace flocksim {

namespace {

// The factory is the one place that reads the Model on a controller's behalf:
// it hands over only the robot's own spec, its method parameters and, to the
// leader alone, the mission goal.
std::unique_ptr<Controller> create(const Model& model, int robot, std::uint64_t /*seed*/) {
  const RobotSpec& self = model.robots.at(static_cast<std::size_t>(robot));
  const auto& params = model.params<LeaderFlockingParams>();
  if (self.leader) {
    if (!model.mission.goal) throw std::invalid_argument("leader_flocking: the mission has no goal");
    return std::make_unique<KimLeader>(params, self, static_cast<int>(model.robots.size()), *model.mission.goal,
                                       model.dt);
  }
  return std::make_unique<KimFollower>(params, self, model.leader_id(), model.dt);
}

bool written(const std::vector<std::string>& keys, std::string_view key) {
  for (const auto& k : keys)
    if (k == key) return true;
  return false;
}

// Ranges and the sonar come from F_R and L_R (docs/method-b.md §B.2); unwritten speeds
// default to the robots' own (Algorithm 2's "met" radius is one step).
void resolve(Model& model, const std::vector<std::string>& keys) {
  auto& p = model.params<LeaderFlockingParams>();
  const int leader = model.leader_id();
  const double follower_speed = model.robots.empty() ? 0.0 : model.robots.front().max_speed;
  const double leader_speed = leader >= 0 ? model.robots[static_cast<std::size_t>(leader)].max_speed : follower_speed;
  if (!written(keys, "meeting_distance")) p.meeting_distance = follower_speed * model.dt;
  if (!written(keys, "circling_speed")) p.circling_speed = leader_speed;
  // d_s follows F_R when unwritten, so a file that only shrinks F_R is not
  // told about a key it never wrote (docs/method-b.md §11).
  p.separation_distance = p.standoff_distance();
  // Bodies that keep apart cannot start inside each other: the cube is then
  // drawn robot by robot clear of the bodies placed, with a gap of 5σ: the
  // swarm needs a few steps to spread to d_s, and pairs that start 2σ apart
  // were closed by the noise in those steps (2σ: 18 onsets in 14,400 runs,
  // 5σ with the floor: 7; docs/method-b.md §11). Written positions stay as written.
  if (p.separation && model.deployment.positions.empty()) {
    model.deployment.no_overlap = true;
    // The cube must still hold the bodies at that spacing (a sweep of
    // swarm.count = 30 over Kim's 10 m cube does not at 5σ): the gap shrinks
    // so that the drawn hard spheres fill at most a quarter of the cube
    // (robot-by-robot placement jams near 0.38), never below the former 2σ.
    const double sigma = model.process_noise_sigma;
    double contact = 0.0;
    bool planar = false;
    for (const RobotSpec& r : model.robots) {
      contact = std::max(contact, 2.0 * r.body_radius);
      planar = planar || r.planar;
    }
    const double side = 2.0 * model.deployment.follower_half_width;
    const double n = static_cast<double>(std::max<std::size_t>(model.robots.size(), 1));
    const double roomy = std::cbrt(0.25 * 6.0 / std::numbers::pi * side * side * side / n) - contact;
    model.deployment.no_overlap_gap = planar ? 2.0 * sigma : std::clamp(roomy, 2.0 * sigma, 5.0 * sigma);
  }
  for (RobotSpec& r : model.robots) {
    r.sensing_range = r.comm_range = r.leader ? p.leader_range : p.follower_range;
    r.sonar_range = r.leader ? p.sonar_range : 0.0;
    r.use_sonar_ring = false;
  }
}

void check(const Model& model, const IssueSink& issue) {
  const auto& p = model.params<LeaderFlockingParams>();
  const int leader = model.leader_id();
  const double leader_speed = leader >= 0 ? model.robots[static_cast<std::size_t>(leader)].max_speed : 0.0;
  if (!(p.leader_range > p.follower_range))
    issue("leader_flocking.leader_range",
          fmt::format("must be > follower_range = {} (got {})", p.follower_range, p.leader_range));
  // docs/method-b.md §B.2/§B.6: the sonar must see obstacles before the leader's safety
  // margin SM = L_R + ε is crossed within one step at full speed.
  const double threshold = p.leader_range + p.epsilon + leader_speed * model.dt;
  if (!(p.sonar_range > threshold))
    issue("leader_flocking.sonar_range",
          fmt::format("must be > leader_range + epsilon + leader_max_speed*dt = {} (got {})", threshold, p.sonar_range));
  // A robot kept d_s away must still be sensed (and be a G-neighbour) to be met.
  if (p.separation && !(p.separation_distance < p.follower_range))
    issue("leader_flocking.separation.distance",
          fmt::format("must be < follower_range = {} (got {})", p.follower_range, p.separation_distance));
  if (!(p.meeting_distance > 0.0))
    issue("leader_flocking.meeting_distance", fmt::format("must be > 0 (got {})", p.meeting_distance));
  if (!(p.circling_speed > 0.0))
    issue("leader_flocking.circling_speed", fmt::format("must be > 0 (got {})", p.circling_speed));
  else if (p.circling_speed > leader_speed)
    issue("leader_flocking.circling_speed",
          fmt::format("must be <= leader_max_speed = {} (got {})", leader_speed, p.circling_speed));
}

// Kim's figures: how long the swarm was gathered around the leader (eq. (2) on
// the true state) and how long the leader ran Algorithm 2 (its status column 0).
class GatheringProbe final : public RunProbe {
 public:
  explicit GatheringProbe(const Model& model) : model_(model) {
    const auto& p = model.params<LeaderFlockingParams>();
    radius_ = p.eta * p.follower_range;
  }
  void step(const Simulation& sim) override {
    const int leader = model_.leader_id();
    if (leader < 0) return;
    if (gathered(sim, leader)) ++gathered_;
    if (sim.status(leader)[0] != 0.0) ++gathering_;
  }
  void finish(const Simulation& sim, RunSummary& s) override {
    const double steps = std::max(1, sim.metrics().steps);
    s.add_figure("gathered_fraction", FigureValue::number(gathered_ / steps));
    s.add_figure("gathering_fraction", FigureValue::number(gathering_ / steps));
  }

 private:
  bool gathered(const Simulation& sim, int leader) const {
    const auto& pos = sim.positions();
    for (int i = 0; i < static_cast<int>(pos.size()); ++i)
      if (i != leader && !sim.disabled(i) && model_.world.offset(pos[leader], pos[i]).norm() >= radius_) return false;
    return true;
  }
  const Model& model_;
  double radius_ = 0.0;
  int gathered_ = 0;
  int gathering_ = 0;
};

}  // namespace

MethodInfo leader_flocking_method() {
  MethodInfo m;
  m.name = "leader_flocking";
  m.description = "Method B (Kim 2023): 3D leader-based flocking, velocity matching + distributed BFS-tree gathering";
  // Kim's criterion is the leader at the goal with no obstacle contact;
  // robot–robot contacts are reported (summary robot_contacts) but do not count.
  m.success_rule = "the leader reaches the goal with no robot-obstacle contact (robot-robot contacts are reported, not counted)";
  m.example = "kim2023/scenario1.yaml";
  m.needs.kinematics = Kinematics::Holonomic;
  m.needs.leader = true;
  m.needs.localisation = Localisation::Leader;
  m.needs.goal_required = true;
  m.needs.information =
      "only the leader localises and knows the goal; neighbours sensed (range + line of sight); leader commands, "
      "BFS-tree messages";
  m.status_columns = {"gathering", "mode", "hops", "parent", "epoch"};
  m.modes = {"flocksim", "paper"};
  m.defaults = [](int mode) {
    LeaderFlockingParams p;
    apply_leader_flocking_mode(p, mode == 1 ? LeaderFlockingMode::Paper : LeaderFlockingMode::Flocksim);
    return AnyParams::of(p);
  };
  m.resolve = resolve;
  m.check = check;
  m.create = create;
  m.probe = [](const Model& model) { return std::make_unique<GatheringProbe>(model); };
  m.figures = {
      {.name = "gathered_fraction", .unit = "fraction",
       .doc = "fraction of steps with eq. (2) true: every active follower within η·F_R of the leader (true state)",
       .after = "min_interrobot_m", .batch = "gathered_fraction_mean", .label = "gathered"},
      {.name = "gathering_fraction", .unit = "fraction", .doc = "fraction of steps the leader ran Algorithm 2",
       .after = "gathered_fraction", .label = "leader_gathering"},
  };
  m.plots = {"paths3d", "views", "gathering", "clearance"};
  return m;
}

}  // namespace flocksim
