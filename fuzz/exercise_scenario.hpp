// The body of the scenario fuzzer (fuzz/fuzz_scenario.cpp), shared with its
// regression test (tests/test_fuzz_regressions.cpp) so that a saved input is
// replayed there exactly as the fuzzer ran it, under the normal g++ build.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "flocksim/batch.hpp"
#include "flocksim/output.hpp"
#include "flocksim/scenario.hpp"
#include "methods/sa_flocking/params.hpp"
#include "flocksim/simulation.hpp"

namespace flocksim::fuzz {

/// Largest swarm the engine is run on; larger models exercise only the loader.
inline constexpr std::size_t kMaxSimulatedRobots = 64;
/// Largest number of obstacles the engine is run on.
inline constexpr int kMaxSimulatedObstacles = 20;
/// Steps run on a model that loads and is small enough (its time.max_steps is lowered to this).
inline constexpr int kSimulatedSteps = 20;
/// Deployment redraws allowed, at most (the model's max_redraws is lowered to this).
inline constexpr int kMaxSimulatedRedraws = 50;
/// Rough cost of one step (sensing rays and annealing proposals times the
/// robots and obstacles each one looks at) above which the engine is not run.
inline constexpr double kMaxStepWork = 2e5;

/// What one input did.
struct Outcome {
  bool loaded = false;                ///< load_scenario_text accepted it
  std::vector<ScenarioIssue> issues;  ///< why it was rejected, by the loader or by draw_deployment
  bool simulated = false;             ///< the engine ran on it (loaded, small, deployment drawn)
  bool diverged = false;              ///< the engine stopped it: end_reason diverged (loud, so not a violation)
  std::string violation;              ///< a broken invariant, i.e. a bug; empty if none
};

/// Rough cost of one engine step of `model`, in potential or ray evaluations.
inline double step_work(const Model& model) {
  const double n = static_cast<double>(model.robots.size());
  const double per_target = n + model.world.obstacle_count();
  double rays = 1.0;
  for (const RobotSpec& r : model.robots)
    if (r.use_sonar_ring)
      rays = std::max(rays, static_cast<double>(r.sonar_ring.bearings_rad.size()) * r.sonar_ring.rays_per_sonar);
  double work = n * per_target * rays;
  if (model.controller == "sa_flocking") {
    // Algorithm 1 runs while T > T_min, T ← α·T: that many levels of `iterations` proposals.
    const SaParams& sa = model.params<SaFlockingParams>().search;
    const double levels =
        sa.t0 > sa.t_min ? std::ceil(std::log(sa.t_min / sa.t0) / std::log(sa.alpha)) : 0.0;
    work += n * levels * sa.iterations * per_target;
  }
  return work;
}

/// A trajectory writer that writes nothing and checks that every value a writer
/// would write (state, status, metrics row) is finite: the first that is not is
/// the violation. A non-finite status may be written as an empty cell, so only
/// the state and the metrics count.
class FiniteRows final : public TrajectoryWriter {
 public:
  std::string violation;
  void commit() override {}

 protected:
  void write_step(const Simulation& sim) override {
    for (std::size_t i = 0; i < sim.positions().size() && violation.empty(); ++i) {
      const int robot = static_cast<int>(i);
      if (!is_finite(sim.positions()[i]) || !is_finite(sim.velocities()[i]) || !std::isfinite(sim.headings()[i]))
        violation = "robot " + std::to_string(robot) + " writes a non-finite state row at step " +
                    std::to_string(sim.step_index());
    }
  }
  // A scheduled column (sparse) may be absent (kSeriesAbsent) at a step; the writers leave it out.
  void write_metrics(const Simulation& sim, const std::vector<std::string>& columns,
                     const std::vector<double>& values, const std::vector<char>& sparse) override {
    for (std::size_t c = 0; c < values.size() && violation.empty(); ++c)
      if (!std::isfinite(values[c]) && !(c < sparse.size() && sparse[c] && std::isnan(values[c])))
        violation = "metrics column " + (c < columns.size() ? columns[c] : std::to_string(c)) +
                    " is non-finite at step " + std::to_string(sim.step_index());
  }
};

/// Why a run summary is not sound, or "": NaN anywhere, or inf where
/// summary.json has no null for it (clearance and inter-robot distance may be
/// +inf: nothing was ever in range).
inline std::string summary_problem(const RunSummary& s) {
  const auto finite = [](double v) { return std::isfinite(v); };
  const auto not_nan = [](double v) { return !std::isnan(v); };
  const std::pair<const char*, bool> checks[] = {
      {"min_clearance", not_nan(s.min_clearance)},
      {"mean_clearance", not_nan(s.mean_clearance)},
      {"min_interrobot", not_nan(s.min_interrobot)},
      {"disconnected_fraction", finite(s.disconnected_fraction)},
      {"follower_spread_final", finite(s.follower_spread_final)},
      {"time_to_goal", !s.time_to_goal || finite(*s.time_to_goal)},
      {"first_collision_time", !s.first_collision_time || finite(*s.first_collision_time)},
      {"first_robot_contact_time", !s.first_robot_contact_time || finite(*s.first_robot_contact_time)},
      {"leader_lost_time", !s.leader_lost_time || finite(*s.leader_lost_time)},
  };
  for (const auto& [name, ok] : checks)
    if (!ok) return std::string("summary ") + name + " is not finite";
  for (const auto& [name, f] : s.method_figures) {
    if (std::isnan(f.value)) return "summary figure " + name + " is NaN";
    for (double x : f.series)
      if (std::isnan(x)) return "summary figure " + name + " has a NaN in its series";
  }
  if (s.end_reason == "diverged" && !s.diverged) return "a diverged summary without the robot, quantity and step";
  return {};
}

inline Outcome exercise_loaded(const Scenario& scenario, Outcome out);

/// Loads `text` as scenario "fuzz.yaml" and, when it loads and is small, runs it
/// (run_once's loop, with the method's and metrics' probes) for at most
/// kSimulatedSteps steps, checking every row it would write and its summary. A ScenarioError is the expected rejection;
/// any other exception propagates (a bug), and broken invariants are returned in
/// Outcome::violation rather than thrown, so the fuzzer can trap on them.
inline Outcome exercise_scenario(std::string_view text) {
  Outcome out;
  Scenario scenario;
  try {
    scenario = load_scenario_text(text, "fuzz.yaml");
  } catch (const ScenarioError& e) {
    out.issues = e.issues();
    if (out.issues.empty()) out.violation = "ScenarioError without issues";
    return out;
  }
  out.loaded = true;
  return exercise_loaded(scenario, std::move(out));
}

/// Runs a scenario that loaded as exercise_scenario() does (fuzz_overrides.cpp
/// too): `out` is its outcome so far.
inline Outcome exercise_loaded(const Scenario& scenario, Outcome out) {
  // Sized before the copy: a model the engine does not run may hold 10^6
  // robots (swarm.count's bound), about 200 MB to copy for nothing.
  if (scenario.model.robots.size() > kMaxSimulatedRobots ||
      scenario.model.world.obstacle_count() > kMaxSimulatedObstacles || !(step_work(scenario.model) <= kMaxStepWork))
    return out;
  Model model = scenario.model;
  // The default of 1000 redraws of 64 robots would dominate the run time; fewer
  // still exercise both outcomes of the draw.
  model.deployment.max_redraws = std::min(model.deployment.max_redraws, kMaxSimulatedRedraws);

  // At most kSimulatedSteps steps, as a run of its own: the run ends at its
  // time limit there and gets a summary, which is checked like the rows.
  model.max_steps = std::min(model.max_steps, kSimulatedSteps);
  Scenario run_scenario = scenario;
  run_scenario.model = model;

  // An impossible deployment is the one expected failure of a loaded scenario:
  // the constructor's draw_deployment reports it as a ScenarioError.
  std::optional<SteppedRun> run;
  try {
    run.emplace(run_scenario, scenario.seed);
  } catch (const ScenarioError& e) {
    out.issues = e.issues();
    if (out.issues.empty()) out.violation = "ScenarioError without issues from the deployment";
    return out;
  }
  const Simulation& sim = run->simulation();
  FiniteRows rows;
  run->log(rows);
  while (!sim.finished() && rows.violation.empty()) {
    run->step();
    run->log(rows);
  }
  out.simulated = true;
  out.diverged = sim.metrics().end == EndReason::Diverged;
  if (!rows.violation.empty()) {
    out.violation = rows.violation;
    return out;
  }
  for (std::size_t i = 0; i < sim.positions().size(); ++i) {
    if (!is_finite(sim.positions()[i])) {
      out.violation = "robot " + std::to_string(i) + " has a non-finite position after step " +
                      std::to_string(sim.step_index());
      return out;
    }
  }
  out.violation = summary_problem(run->summary());
  return out;
}

}  // namespace flocksim::fuzz
