// Method A's registration: what it needs from the engine, its parameters'
// derived defaults and cross-checks, its controller and its figures.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "flocksim/batch.hpp"
#include "flocksim/registry.hpp"
#include "flocksim/simulation.hpp"
#include "flocksim/unicycle.hpp"
#include "methods/sa_flocking/flock_figures.hpp"
#include "methods/sa_flocking/sa_flocking_controller.hpp"

namespace flocksim {

namespace {

// The paper's network reaches every robot (docs/method-a.md §A.2): a range no world spans, m.
constexpr double kUnlimitedComm = 1e9;

std::unique_ptr<Controller> create(const Model& model, int robot, std::uint64_t seed) {
  return std::make_unique<SaFlockingController>(model.params<SaFlockingParams>(),
                                                model.robots.at(static_cast<std::size_t>(robot)), model.dt, seed);
}

void resolve(Model& model, const std::vector<std::string>& keys) {
  auto& p = model.params<SaFlockingParams>();
  // Flocksim forgets a neighbour after three missed shares, whatever T_share is.
  if (p.mode == SaMode::Flocksim && std::find(keys.begin(), keys.end(), "neighbour_expiry") == keys.end())
    p.neighbour_expiry = 3.0 * p.share_period;
  p.search.obstacle_surface_offset =
      p.obstacle_distance_surface && !model.robots.empty() ? model.robots.front().body_radius : 0.0;
  // The default stop distance (0.45 m) is two AmigoBot bodies (0.165 m) plus 0.12 m:
  // for larger bodies it would let them touch (centres 0.6 m apart for 0.3 m bodies)
  // before the safety layer stops them. Unwritten, it keeps that margin beyond the
  // largest body (docs/method-a.md §10); AmigoBot scenarios are unchanged.
  if (std::find(keys.begin(), keys.end(), "safety_distance") == keys.end()) {
    double body = 0.0;
    for (const RobotSpec& r : model.robots) body = std::max(body, r.body_radius);
    constexpr double kSafetyMargin = 0.12;  // m beyond contact, as the default's
    if (2.0 * body + kSafetyMargin > p.safety_distance + 1e-9) p.safety_distance = 2.0 * body + kSafetyMargin;
  }
  // The paper's network is unlimited (comm_range kUnlimitedComm), which would make the
  // swarm metrics' graph complete and the deviation energy's d ≈ 8·10⁸ m. Unwritten,
  // their link range is the flock's own scale instead: 1.2·d_r, so d = d_r (eq. 5;
  // Olfati-Saber's r = 1.2 d, docs/metrics.md §M).
  double link = kInfinity;
  for (const RobotSpec& r : model.robots) link = std::min(link, r.comm_range);
  if (model.metrics.link_range == 0.0 && link >= kUnlimitedComm)
    model.metrics.link_range = kMetricsRangeToSpacing * p.search.desired_spacing;
}

void check(const Model& model, const IssueSink& issue) {
  const auto& p = model.params<SaFlockingParams>();
  if (p.share_period < model.dt)
    issue("sa_flocking.share_period", fmt::format("must be >= time.dt = {} (got {})", model.dt, p.share_period));
}

// Cheng & Wang's end-of-run figures (docs/method-a.md §A.6), measured on the true state
// (not on what the robots believe).
class FlockProbe final : public RunProbe {
 public:
  explicit FlockProbe(const Model& model) : d_r_(model.params<SaFlockingParams>().search.desired_spacing) {
    for (const RobotSpec& r : model.robots) ranges_.push_back(r.comm_range);
  }
  void start(const Simulation& sim) override { initial_ = flock_v_alpha(sim.positions(), d_r_, ranges_); }
  void finish(const Simulation& sim, RunSummary& s) override {
    const auto& pos = sim.positions();
    s.add_figure("initial_V_alpha", FigureValue::list(initial_));
    s.add_figure("final_V_alpha", FigureValue::list(flock_v_alpha(pos, d_r_, ranges_)));
    const auto& headings = sim.headings();
    const double spread = largest_heading_difference(headings);
    const std::vector<double> nearest = nearest_neighbour_distances(pos);
    double vmin = kInfinity, vmax = -kInfinity, vsum = 0.0, spacing = 0.0;
    for (std::size_t i = 0; i < pos.size(); ++i) {
      const double v = sim.velocities()[i].norm();
      vmin = std::min(vmin, v);
      vmax = std::max(vmax, v);
      vsum += v;
      if (std::isfinite(nearest[i])) spacing += std::abs(nearest[i] - d_r_);
    }
    const double n = static_cast<double>(std::max<std::size_t>(1, pos.size()));
    Eigen::Vector2d sum = Eigen::Vector2d::Zero();
    for (double h : headings) sum += Eigen::Vector2d(std::cos(h), std::sin(h));
    s.add_figure("heading_spread_deg_final", FigureValue::number(spread * 180.0 / std::numbers::pi));
    s.add_figure("speed_spread_final_mps", FigureValue::number(pos.empty() ? 0.0 : vmax - vmin));
    s.add_figure("mean_speed_final_mps", FigureValue::number(vsum / n));
    s.add_figure("spacing_error_final_m", FigureValue::number(spacing / n));
    s.add_figure("polarisation_final",
                 FigureValue::number(headings.empty() ? 0.0 : sum.norm() / static_cast<double>(headings.size())));
  }

 private:
  double d_r_;
  std::vector<double> ranges_;  // each robot's radio range: its A_i on the true state, m
  std::vector<double> initial_;
};

}  // namespace

MethodInfo sa_flocking_method() {
  MethodInfo m;
  m.name = "sa_flocking";
  m.description = "Method A (Cheng & Wang 2020): 2D SA flocking of differential-drive robots with sonar-sensed obstacles";
  // Cheng & Wang's flock is collision-free among robots as well (docs/method-a.md §A.6).
  m.success_rule = "all periods run with no robot-obstacle and no robot-robot contact (a goal, if given, must be reached)";
  m.example = "cheng2020/mobilesim.yaml";
  m.robot_contact_fails = true;
  const UnicycleParams amigobot;
  m.needs.kinematics = Kinematics::Unicycle;
  m.needs.kinematics_allowed = {Kinematics::Holonomic};
  m.needs.planar = true;
  m.needs.localisation = Localisation::All;
  m.needs.positions_required = true;
  m.needs.sonar_ring = true;
  // Method A shares its state over a network that walls do not stop (docs/method-a.md §A.2).
  m.needs.line_of_sight = false;
  m.needs.dt = 0.5;
  m.needs.max_steps = 350;
  m.needs.max_speed = amigobot.wheel_max_speed;
  m.needs.body_radius = amigobot.body_radius;
  m.needs.process_noise_sigma = 0.0;
  // "With full information of all the other robots" (docs/method-a.md §A.2): unlimited by default.
  m.needs.comm_range = kUnlimitedComm;
  m.needs.information = "every robot localises; no goal (an optional shared c-agent); own sonar ring; "
                        "periodic broadcast of own position, heading and speed";
  m.status_columns = {"V_alpha", "V_beta", "target_x", "target_y", "neighbours"};
  m.modes = {"flocksim", "paper"};
  m.defaults = [](int mode) { return AnyParams::of(sa_flocking_defaults(mode == 1 ? SaMode::Paper : SaMode::Flocksim)); };
  m.resolve = resolve;
  m.check = check;
  m.create = create;
  m.probe = [](const Model& model) { return std::make_unique<FlockProbe>(model); };
  m.figures = {
      {.name = "initial_V_alpha", .unit = "", .doc = "V_α^i of eq. (6) per robot on the initial state, all others as neighbours", .series = true},
      {.name = "final_V_alpha", .unit = "", .doc = "the same on the final state", .series = true},
      {.name = "heading_spread_deg_final", .unit = "deg", .doc = "largest pairwise heading difference at the end",
       .batch = "heading_spread_deg_mean"},
      {.name = "speed_spread_final_mps", .unit = "m/s", .doc = "max − min forward speed at the end"},
      {.name = "mean_speed_final_mps", .unit = "m/s", .doc = "mean forward speed at the end"},
      {.name = "spacing_error_final_m", .unit = "m", .doc = "mean |‖r_ij‖ − d_r| to the nearest neighbour at the end",
       .batch = "spacing_error_mean"},
      {.name = "polarisation_final", .unit = "", .doc = "φ = ‖Σ v_i‖ / Σ ‖v_i‖ of the heading unit vectors at the end, in [0, 1]",
       .batch = "polarisation_mean"},
  };
  m.plots = {"trajectories", "graph_snapshots", "v_alpha", "v_beta", "headings", "speeds"};
  return m;
}

}  // namespace flocksim
