// `flocksim compare`: several methods on one world, the same deployment and the
// same seeds, one row per method (docs/comparison.md "How compare works").
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "flocksim/batch.hpp"
#include "flocksim/scenario.hpp"

namespace flocksim {

/// One method put on a scenario's world.
struct MethodOnWorld {
  std::string method;
  std::optional<Scenario> scenario;  ///< what it runs; empty when it cannot run on this world
  std::string reason;                ///< why not ("planar method in a 3D world"); empty when it runs
};

/// Puts each of `methods` on the world of the scenario text `yaml` (`name` in
/// messages): the world keeps its geometry, robots, deployment, goal and time
/// horizon, the method brings its kinematics, dt and parameters, then the
/// file's `compare.<method>` overrides and `overrides` (--set) apply.
/// Throws ScenarioError for a bad scenario or a bad override (located at its
/// file position or "--set"), std::invalid_argument for an unknown method name.
std::vector<MethodOnWorld> put_methods_on_world(std::string_view yaml, const std::string& name,
                                                const std::vector<ScenarioOverride>& overrides,
                                                const std::vector<std::string>& methods);

/// One row of a comparison: a method's batch, or the reason it did not run.
struct ComparisonRow {
  std::string method;
  std::string information;       ///< its MethodNeeds::information
  std::string reason;            ///< empty when it ran
  std::optional<McSummary> batch;
};

/// The result of `flocksim compare` (comparison.csv, comparison.json).
struct Comparison {
  std::string scenario;  ///< the world's scenario name
  std::string path;      ///< its file
  std::uint64_t seed = 0;
  int runs = 0;
  int threads = 1;
  std::vector<std::string> overrides;  ///< --set, as KEY=VALUE
  std::vector<ComparisonRow> rows;     ///< in the order the methods were asked for
};

/// Runs `runs` seeds (batch_run_seed(seed, i), as `flocksim mc`) of every runnable
/// entry; a batch that fails to deploy becomes a reason row. `progress(method, done, total)` is optional.
Comparison run_comparison(const std::vector<MethodOnWorld>& entries, int runs, std::uint64_t seed, int threads,
                          const std::function<void(const std::string&, int, int)>& progress = {});

/// A column of comparison.csv / a key of comparison.json's rows.
struct ComparisonColumn {
  std::string name;
  std::string unit;  ///< "s", "m", "fraction", "" (a count or text)
  std::string doc;   ///< one line
};
/// The columns, the fixed ones first, then the mean of every registered figure
/// with a batch column (FigureInfo::batch): the metrics', then each method's.
std::vector<ComparisonColumn> comparison_columns();
/// One line per method under a header; empty cells where a figure does not apply.
std::string comparison_csv(const Comparison& c);
/// The same rows as objects (null where the CSV is empty), with the columns described.
std::string comparison_json(const Comparison& c);

}  // namespace flocksim
