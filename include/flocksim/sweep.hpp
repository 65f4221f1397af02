// Parameter sweeps: one Monte-Carlo batch per cell of a Cartesian product of
// scenario overrides, each cell kept in its own file so a sweep resumes.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "flocksim/batch.hpp"
#include "flocksim/dir_lock.hpp"
#include "flocksim/scenario.hpp"

namespace flocksim {

/// One swept parameter (`--param KEY=V1,V2,...`).
struct SweepParam {
  std::string key_path;             ///< scenario key path, as ScenarioOverride::key_path
  std::vector<std::string> values;  ///< YAML scalars in the order given; none contains a comma
};

/// Parses "KEY=V1,V2,..." (values split on commas, spaces around them trimmed);
/// throws std::invalid_argument without '=', with an empty KEY, or an empty or repeated value.
SweepParam parse_sweep_param(std::string_view text);

/// Most cells a sweep may have (the product of the value counts).
inline constexpr std::size_t kMaxSweepCells = 100000;

/// Everything a sweep's results depend on (its fingerprint adds the flocksim build).
struct SweepSpec {
  std::string scenario_path;                ///< as given, for messages and sweep.json
  std::string scenario_text;                ///< the file's content, read once (its hash is in the fingerprint)
  std::vector<ScenarioOverride> overrides;  ///< `--set`, applied before each cell's parameters
  std::vector<SweepParam> params;           ///< the first varies slowest
  int runs = 1;                             ///< Monte-Carlo runs per cell, >= 1
  std::uint64_t seed = 1;                   ///< batch seed of every cell, so cells are paired comparisons
};

/// Number of cells (the product of the value counts); throws SweepError above kMaxSweepCells.
std::size_t sweep_cell_count(const std::vector<SweepParam>& params);
/// The values of cell `index`, one per parameter, in product order (the first parameter varies slowest).
std::vector<std::string> sweep_cell_values(const std::vector<SweepParam>& params, std::size_t index);
/// The overrides that make cell `index`: spec.overrides, then one per parameter.
std::vector<ScenarioOverride> sweep_cell_overrides(const SweepSpec& spec, std::size_t index);

/// One statistic of a cell: a column of sweep.csv.
struct SweepFigure {
  std::string name;             ///< column name, e.g. "success_rate"
  std::optional<double> value;  ///< none when undefined (no successful run for ttg_*): empty in CSV, null in JSON
  bool integer = false;         ///< a count, written without a fraction
};

/// One cell's result: a row of sweep.csv.
struct SweepCell {
  std::size_t index = 0;             ///< position in product order, 0-based
  std::vector<std::string> values;   ///< the swept values, one per parameter, as given
  std::vector<SweepFigure> figures;  ///< the statistics, in column order (see summarise_cell)
  double wall_time_s = 0.0;          ///< s, wall time of the cell's batch: the only field that differs between identical sweeps
  /// The figure called `name`; throws std::out_of_range if there is none.
  const SweepFigure& figure(std::string_view name) const;
};

/// The statistics of one cell's batch. This is the one definition of the
/// statistics columns: adding a column is one line here.
SweepCell summarise_cell(const McSummary& mc, std::size_t index, std::vector<std::string> values);
/// The statistics column names, in order (those summarise_cell produces).
std::vector<std::string> sweep_figure_names();

/// sweep.csv: a header (one column per parameter, the statistics, wall_time_s last), one row per cell.
std::string sweep_csv(const std::vector<SweepParam>& params, const std::vector<SweepCell>& cells);
/// sweep.json: the sweep's inputs, its column names and one object per cell.
std::string sweep_json(const SweepSpec& spec, const std::string& scenario_name, const std::vector<SweepCell>& cells);

/// The sweep's fingerprint as JSON text: scenario content hash, overrides, parameters,
/// runs, seed, the statistics columns and the flocksim build (build_fingerprint()). Cell files of another fingerprint are refused.
std::string sweep_fingerprint(const SweepSpec& spec);
/// File name of cell `index` in DIR/cells: "<index>-<hash of its parameter assignment>.json".
std::string sweep_cell_file_name(const SweepSpec& spec, std::size_t index);
/// The content of a cell file: the cell and the sweep's fingerprint.
std::string sweep_cell_file_text(const SweepSpec& spec, const SweepCell& cell);

/// Bad sweep input: malformed arguments, or a DIR that holds another sweep's cells.
class SweepError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// DIR is being written by another sweep (its DIR/sweep.lock is held): a SweepError.
class SweepDirBusy : public SweepError {
 public:
  using SweepError::SweepError;
};

/// The lock file of a sweep's DIR, held by plan_sweep's SweepPlan (docs/sweep.md, Resuming).
inline constexpr const char* kSweepLockFile = "sweep.lock";

/// Where and how run_sweep works.
struct SweepOptions {
  std::string out_dir;  ///< DIR: cells in DIR/cells/, results DIR/sweep.csv and DIR/sweep.json
  int threads = 1;      ///< worker threads of each batch, >= 1 (results do not depend on it)
  bool force = false;   ///< discard another sweep's cell files in DIR instead of refusing to run
  /// After each cell: cells done so far, total, the cell, and whether it was read from its file.
  std::function<void(std::size_t, std::size_t, const SweepCell&, bool)> progress;
  /// Files found and removed or ignored in DIR, one message each.
  std::function<void(const std::string&)> notice;
};

/// A sweep's work, as plan_sweep finds it. run_sweep is plan_sweep, a batch per
/// pending cell with complete_sweep_cell, and finish_sweep; a distributed driver
/// (flocksim-mpi, docs/cluster.md) reuses the first and the last two and only
/// computes the batches elsewhere.
struct SweepPlan {
  std::size_t total = 0;                       ///< cells in the sweep
  std::string scenario_name;                   ///< the base scenario's `name`, for sweep.json
  std::vector<std::optional<SweepCell>> done;  ///< by index: the cells read from DIR/cells, then those completed
  std::vector<std::size_t> pending;            ///< the cells to compute, ascending
  std::shared_ptr<DirLock> lock;               ///< DIR/sweep.lock, held as long as the plan (or a copy) lives
};

/// Checks the spec and every cell's scenario (as run_sweep, throwing before
/// anything is written), locks DIR (throws SweepDirBusy if another process
/// holds DIR/sweep.lock), then reads DIR/cells: the cells of this sweep are done,
/// those of another are refused (or removed with force).
SweepPlan plan_sweep(const SweepSpec& spec, const SweepOptions& options);
/// Cell `index` computed: `mc` is its batch (run i seeded batch_run_seed(spec.seed, i)).
/// Summarises it, writes its cell file atomically and marks it done in `plan`.
const SweepCell& complete_sweep_cell(const SweepSpec& spec, const SweepOptions& options, SweepPlan& plan,
                                     std::size_t index, const McSummary& mc);
/// Writes DIR/sweep.csv and DIR/sweep.json from every cell of `plan` and returns them in order;
/// throws std::logic_error if a cell is not done (so no partial table is ever written).
std::vector<SweepCell> finish_sweep(const SweepSpec& spec, const SweepOptions& options, const SweepPlan& plan);

/// Runs a sweep into options.out_dir. Every cell's scenario is loaded first, so
/// a bad key or value fails before anything runs (ScenarioError). Cells whose
/// file exists with this sweep's fingerprint are read, not recomputed; the
/// others run in order, each written atomically when done; sweep.csv and
/// sweep.json are written last from all cells. Throws SweepError when DIR holds
/// cells of another sweep (unless force) or the spec is invalid, and
/// std::runtime_error on I/O failure.
std::vector<SweepCell> run_sweep(const SweepSpec& spec, const SweepOptions& options);

}  // namespace flocksim
