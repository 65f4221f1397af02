// Single runs and Monte-Carlo batches, with their summaries.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "flocksim/figures.hpp"
#include "flocksim/scenario.hpp"
#include "flocksim/simulation.hpp"

namespace flocksim {

class TrajectoryWriter;
class RunProbe;

/// Where a run diverged (end_reason "diverged"): the first robot whose command,
/// position or velocity was non-finite or beyond its bound (simulation.hpp).
struct RunDivergence {
  int robot = -1;
  std::string quantity;  ///< "command", "position" or "velocity"
  int step = 0;          ///< the step that produced it (1 = the first); the run stopped there
  double value = 0.0;    ///< the offending component: NaN, ±inf or beyond the bound
};

/// Per-run result (the content of summary.json).
struct RunSummary {
  std::string scenario;
  std::uint64_t seed = 0;
  bool success = false;
  std::string end_reason;               ///< "goal", "collision", "robot_contact", "time_limit", "leader_lost", "stalled" or "diverged"
  std::optional<RunDivergence> diverged;  ///< set when end_reason is "diverged"
  int collisions = 0;
  int steps = 0;
  std::optional<double> time_to_goal;   ///< s
  double min_clearance = 0.0;           ///< m (+inf when no obstacle was ever in range: null in JSON)
  double mean_clearance = 0.0;          ///< m
  double min_interrobot = 0.0;          ///< min centre distance of two robots, m (+inf if never within a sensing range: null in JSON)
  double disconnected_fraction = 0.0;   ///< fraction of steps with G disconnected
  long long messages = 0;               ///< messages delivered
  int robot_contacts = 0;               ///< robot–robot contact onsets (centres closer than r_i + r_j), both methods
  std::optional<double> first_robot_contact_time;  ///< s of the first robot–robot contact onset
  std::optional<double> first_collision_time;      ///< s of the first robot–obstacle contact onset
  // Faults (filled when the scenario has a faults section, zero otherwise):
  int disabled_robots = 0;              ///< robots disabled by faults during the run
  std::optional<double> leader_lost_time;  ///< s at which the leader was disabled
  bool followers_connected_final = true;   ///< active followers' neighbour graph connected at the end
  double follower_spread_final = 0.0;      ///< largest distance of an active follower from their centroid at the end, m
  /// Figures the method's probe added (MethodInfo::figures), in the order it added
  /// them; summary.json places them as their FigureInfo says; non-finite values become null.
  std::vector<std::pair<std::string, FigureValue>> method_figures;
  double wall_time = 0.0;               ///< s

  /// Adds (or replaces) a method figure.
  void add_figure(const std::string& name, FigureValue value);
  /// The method figure called `name`, or nullptr if the run has none.
  const FigureValue* figure(std::string_view name) const;
  /// The number / the series of method figure `name`; throws std::out_of_range if the run has none.
  double value_of(std::string_view name) const;
  const std::vector<double>& series_of(std::string_view name) const;
};

/// One run stepped by its caller (the Python bindings): the simulation of
/// run_once() with the method's and the metrics' probes, so summary() gives
/// the numbers run_once() gives for the same scenario and seed.
class SteppedRun {
 public:
  /// Draws the deployment of `seed` and starts the probes; `scenario` must outlive the run.
  /// `threads` share each step (Simulation::set_threads); the result does not depend on it.
  SteppedRun(const Scenario& scenario, std::uint64_t seed, int threads = 1);
  ~SteppedRun();
  SteppedRun(const SteppedRun&) = delete;
  SteppedRun& operator=(const SteppedRun&) = delete;
  /// One step of the simulation, then the probes (a no-op once finished).
  void step();
  /// The split step of Simulation::begin_step()/end_step(), with the probes after end_step().
  void end_step();
  Simulation& simulation() { return *sim_; }
  const Simulation& simulation() const { return *sim_; }
  /// The run summary of the state so far (the probes' figures as if the run
  /// ended now; call it once, at the end: a probe may finish only once).
  /// wall_time: seconds from construction to this call.
  RunSummary summary();
  /// Same, with the wall time given, s.
  RunSummary summary(double wall_time);
  /// Seconds since construction (steady clock).
  double elapsed() const;
  /// Hands the current state, and the probes' time-series row on kept steps, to `writer`.
  void log(TrajectoryWriter& writer);

 private:
  const Scenario& scenario_;
  std::uint64_t seed_;
  double t0_;  // steady-clock seconds at construction
  std::unique_ptr<Simulation> sim_;
  std::vector<std::unique_ptr<RunProbe>> probes_;
  std::vector<std::string> columns_;  // the probes' series columns (metrics.csv)
  std::vector<char> sparse_;          // per column: may be absent from a row (RunProbe::series_sparse_columns)
  std::vector<double> row_;
};

/// Runs one simulation of `scenario` with `seed`; logs every step to `log` if
/// given and calls `on_step` (if set) on the initial state and after every step.
/// `threads` share each step (Simulation::set_threads); the result does not depend on it.
RunSummary run_once(const Scenario& scenario, std::uint64_t seed, TrajectoryWriter* log = nullptr,
                    const std::function<void(const Simulation&)>& on_step = {}, int threads = 1);

/// Seed of run `index` of a batch seeded `seed` (what per_run reports).
std::uint64_t batch_run_seed(std::uint64_t seed, int index);

/// Monte-Carlo batch summary (mc_summary.json).
struct McSummary {
  std::string scenario;
  std::uint64_t seed = 0;
  int runs = 0;
  int threads = 1;
  std::vector<std::string> overrides;  ///< the `--set` overrides the batch ran with, as KEY=VALUE
  int successes = 0;
  double success_rate = 0.0;
  double success_ci95[2] = {0.0, 0.0};  ///< Wilson score interval
  std::optional<double> ttg_mean, ttg_median, ttg_p95;  ///< time to goal over successful runs, s
  double clearance_min = 0.0, clearance_mean = 0.0;     ///< of per-run min clearance, m
  long long robot_contacts_total = 0;   ///< Σ of per-run robot–robot contact onsets
  double robot_contacts_mean = 0.0;     ///< per run
  int runs_with_robot_contact = 0;      ///< runs with at least one robot–robot contact
  int runs_with_collision = 0;          ///< runs with at least one robot–obstacle contact
  double interrobot_min = 0.0, interrobot_mean = 0.0;  ///< of per-run min centre distance, m (+inf if none finite)
  double wall_total = 0.0;         ///< s, whole batch
  double wall_per_run_mean = 0.0;  ///< s
  std::map<std::string, int> end_reasons;  ///< runs per RunSummary::end_reason ("goal", "stalled", ...)
  /// Per method figure with a batch column (FigureInfo::batch): mean, min and max over the runs with a finite value.
  struct FigureStats {
    double mean = 0.0, min = 0.0, max = 0.0;
    int runs = 0;
  };
  std::vector<std::pair<std::string, FigureStats>> method_figures;  ///< by figure name, in first-reported order
  /// The stats of method figure `name`, or nullptr.
  const FigureStats* figure(std::string_view name) const;
  std::vector<RunSummary> per_run;
};

/// Runs `runs` independent runs on `threads` threads; results do not depend on
/// `threads`. `progress(done, total)` is called from worker threads if set.
McSummary run_batch(const Scenario& scenario, int runs, std::uint64_t seed, int threads,
                    const std::function<void(int, int)>& progress = {});
/// The batch summary of `per_run` (run i seeded batch_run_seed(seed, i)): what
/// run_batch returns, whoever computed the runs. Its figures depend only on
/// per_run, in order, so a batch computed elsewhere (MPI ranks) gives the same numbers.
McSummary summarise_batch(std::string scenario, std::uint64_t seed, int threads, std::vector<RunSummary> per_run,
                          double wall_total);

/// Wilson score interval for `successes` of `n` at 95 % (z = 1.96).
std::pair<double, double> wilson_interval(int successes, int n, double z = 1.959963984540054);
/// Linear-interpolated quantile q ∈ [0, 1] of `values` (copied and sorted).
double quantile(std::vector<double> values, double q);

}  // namespace flocksim
