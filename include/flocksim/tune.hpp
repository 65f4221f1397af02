// `flocksim tune`: CMA-ES (pagmo2) over scenario keys, each trial a Monte-Carlo
// batch with fixed seeds, every evaluation kept in DIR/evals so a tune resumes
// (docs/tune.md). This header needs no pagmo: the parts flocksim-mpi's ranks
// use (tune_scenario) are always built; run_tune only when pagmo was found
// (FLOCKSIM_WITH_TUNE).
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "flocksim/batch.hpp"
#include "flocksim/scenario.hpp"
#include "flocksim/sweep.hpp"

namespace flocksim {

/// Bad tune input (arguments, ranges, a DIR holding another tune): exit code 2.
class TuneError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// One tuned key (`--param KEY=LO:HI[:log|:int]`).
struct TuneParam {
  enum class Scale { Linear, Log, Integer };
  std::string key_path;  ///< a `--set` key path, e.g. "vasarhelyi.p_rep"
  double lo = 0.0, hi = 1.0;
  Scale scale = Scale::Linear;
  std::string text;  ///< as written, for messages
};

/// Parses "KEY=LO:HI[:log|:int]"; throws TuneError (LO >= HI, log with LO <= 0, non-integer bounds of :int, ...).
TuneParam parse_tune_param(std::string_view text);

/// The scenario a trial runs: `yaml` with `overrides`, or, with `method`, that
/// method put on the world as `flocksim compare --methods METHOD` does (its
/// compare: entry, then `overrides`). Throws ScenarioError, or TuneError when
/// the method cannot run on the world.
Scenario tune_scenario(std::string_view yaml, const std::string& path, const std::string& method,
                       const std::vector<ScenarioOverride>& overrides);

/// Everything a tune's result depends on.
struct TuneSpec {
  std::string scenario_path;                ///< as given, for messages and tune.json
  std::string scenario_text;                ///< the file's content
  std::string method;                       ///< empty: the scenario's own controller as written
  std::vector<ScenarioOverride> overrides;  ///< --set, before every trial's parameters
  std::vector<TuneParam> params;
  std::string objective = "default";  ///< an expression over tune_variables(), or "default"
  int budget = 50;                    ///< trials (optimiser evaluations), including the start point
  int runs = 10;                      ///< Monte-Carlo runs per trial
  int holdout = 0;                    ///< runs of the held-out check of the start and the best (0: none)
  int population = 0;                 ///< CMA-ES λ (0: 4 + 3 ln d, at least 5)
  std::uint64_t seed = 1;             ///< batch seed of every trial; also seeds CMA-ES
};

/// The objective's variable names: the columns of sweep.csv (sweep_figure_names) and horizon_s (s),
/// max_speed (m/s), body_radius (m, the largest robot's).
std::vector<std::string> tune_variables();
/// The default objective's expression for a world with or without a goal (docs/tune.md).
std::string default_objective(bool has_goal);

/// Computes the Monte-Carlo batches of `cells` (the overrides of each: spec
/// overrides then the trial's), `runs` runs seeded batch_run_seed(seed, i), and
/// calls `done(i, batch)` as each finishes (in any order, one call at a time).
using TuneEvaluator = std::function<void(const std::vector<std::vector<ScenarioOverride>>& cells, int runs,
                                         std::uint64_t seed, const std::function<void(std::size_t, McSummary&&)>& done)>;

/// The evaluator of one machine: the runs of all the cells on one pool of `threads` threads.
TuneEvaluator local_tune_evaluator(const TuneSpec& spec, int threads);

/// One trial: a point the optimiser asked for and its batch's figures.
struct TuneTrial {
  int index = 0;       ///< 0-based; trial 0 is the start point
  int generation = 0;  ///< 0: the initial population (the start point and random points), then CMA-ES generations
  std::vector<std::string> values;  ///< one per parameter, as set (what the batch ran with)
  SweepCell cell;                   ///< the batch's figures (the columns of sweep.csv; wall_time_s unused)
  std::optional<double> objective;  ///< none when undefined
};

/// A held-out re-evaluation (spec.holdout runs on seeds disjoint from the tuning runs).
struct TuneHoldout {
  int runs = 0;
  std::uint64_t seed = 0;  ///< its batch seed
  SweepCell start, best;
  std::optional<double> start_objective, best_objective;
};

struct TuneResult {
  std::string scenario_name;
  std::string method;     ///< the method tuned
  std::string objective;  ///< the expression used
  std::vector<TuneTrial> trials;
  std::size_t best = 0;  ///< index of the best trial (highest objective, the first of equals)
  std::vector<std::string> start_values;
  std::optional<TuneHoldout> holdout;
  int evaluated = 0;  ///< batches computed by this invocation (the rest came from DIR/evals)
};

struct TuneOptions {
  std::string out_dir;
  bool force = false;  ///< remove another tune's evaluations in DIR instead of refusing
  TuneEvaluator evaluate;
  /// After each trial: the trial, the best so far, and whether it came from DIR/evals.
  std::function<void(const TuneTrial&, const TuneTrial&, bool)> progress;
  std::function<void(const std::string&)> notice;
  std::string command;  ///< the command line, written into best.yaml and tune.json
};

/// True when this flocksim was built with pagmo (run_tune exists).
bool tune_available();

/// Runs the tune into options.out_dir: DIR/evals/*.json (one per batch, written
/// as each finishes), DIR/trials.csv (after each generation), and at the end
/// DIR/best.yaml, DIR/best_set.txt and DIR/tune.json. Throws TuneError or
/// ScenarioError for bad input before anything runs.
TuneResult run_tune(const TuneSpec& spec, const TuneOptions& options);

}  // namespace flocksim
