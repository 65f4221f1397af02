// Run outputs: trajectory writers (CSV; HDF5 in trajectory_hdf5.hpp) and JSON summaries, written atomically.
#pragma once

#include <cstddef>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "flocksim/batch.hpp"
#include "flocksim/simulation.hpp"

namespace flocksim {

/// Where a run's trajectory goes: run_once() hands it every step, and it keeps
/// step 0, every log_every-th step and the final step (docs/architecture.md#run-directory).
class TrajectoryWriter {
 public:
  /// `log_every` >= 1: the decimation K.
  explicit TrajectoryWriter(int log_every = 1);
  virtual ~TrajectoryWriter() = default;
  TrajectoryWriter(const TrajectoryWriter&) = delete;
  TrajectoryWriter& operator=(const TrajectoryWriter&) = delete;
  /// Logs the simulation's current step if the decimation rule keeps it.
  void write(const Simulation& sim);
  /// Same, with the run's metrics row: `values` (one per column of `columns`, the
  /// same columns every step) goes to metrics.csv or trajectory.h5's metrics/.
  /// Values are finite, except kSeriesAbsent in a column flagged in `sparse` (one
  /// flag per column, or empty: none): not computed at this step, so written as
  /// an empty cell, or left out of that column's rows in trajectory.h5.
  /// Empty columns: no metrics.
  void write(const Simulation& sim, const std::vector<std::string>& columns, const std::vector<double>& values,
             const std::vector<char>& sparse = {});
  /// Finishes the file and renames it to its final path.
  virtual void commit() = 0;
  /// Whether step `step` is kept, `last` saying it is the run's final step.
  bool keeps(int step, bool last) const { return last || step % log_every_ == 0; }
  int log_every() const { return log_every_; }

 protected:
  /// Appends the simulation's current step.
  virtual void write_step(const Simulation& sim) = 0;
  /// Appends the metrics row of the step about to be written by write_step (before it);
  /// `sparse` has one flag per column.
  virtual void write_metrics(const Simulation& sim, const std::vector<std::string>& columns,
                             const std::vector<double>& values, const std::vector<char>& sparse) {
    (void)sim, (void)columns, (void)values, (void)sparse;
  }

 private:
  int log_every_;
};

/// The columns every trajectory.csv row starts with; the method's status
/// columns (MethodInfo::status_columns, none of these names) follow.
const std::vector<std::string>& trajectory_csv_columns();

/// trajectory.csv: one row per robot per logged step, to `path.partial`, renamed to `path` by commit();
/// the metrics rows, if any, likewise to metrics.csv in the same directory (docs/metrics.md#in-runs).
class CsvTrajectoryWriter final : public TrajectoryWriter {
 public:
  explicit CsvTrajectoryWriter(std::string path, int log_every = 1);
  ~CsvTrajectoryWriter() override;  ///< removes the partial files if commit() was not called
  void commit() override;

 private:
  void write_step(const Simulation& sim) override;
  void write_metrics(const Simulation& sim, const std::vector<std::string>& columns,
                     const std::vector<double>& values, const std::vector<char>& sparse) override;
  std::string path_;
  std::string partial_;
  std::FILE* file_ = nullptr;
  bool header_written_ = false;
  std::string buffer_;
  std::string prefix_;  // write_step: "step,time," of the rows being written
  std::string rows_;    // write_step: the step's rows, written through a cursor (its size is room, not content)
  std::string metrics_path_, metrics_partial_;
  std::FILE* metrics_file_ = nullptr;
};

/// metrics.csv: the name of the metrics time series beside trajectory.csv.
inline constexpr const char* kMetricsCsv = "metrics.csv";

/// The trajectory file formats of `flocksim run --format`.
enum class TrajectoryFormat { Csv, Hdf5, Auto };

/// Above this many robot rows (robots × logged steps) `--format auto` writes HDF5.
inline constexpr long long kAutoHdf5Rows = 1'000'000;

/// From this many robots on a run's defaults are those of a large run: float32
/// storage in trajectory.h5 and every ⌈N / kLargeRunRobots⌉-th step logged
/// (docs/architecture.md#run-directory, "Large runs").
inline constexpr int kLargeRunRobots = 1000;
/// `--log-every auto`: 1 below kLargeRunRobots robots, else ⌈N / kLargeRunRobots⌉.
int auto_log_every(std::size_t n_robots);

/// How trajectory.h5 stores its per-robot numbers (positions, velocities, headings, clearance, status).
enum class TrajectoryPrecision { Float32, Float64, Auto };
/// "float32", "float64" or "auto"; throws std::invalid_argument on anything else.
TrajectoryPrecision parse_trajectory_precision(const std::string& name);
/// Float32 or Float64: `auto` is float32 from kLargeRunRobots robots on, else float64 (lossless).
TrajectoryPrecision resolve_trajectory_precision(TrajectoryPrecision p, std::size_t n_robots);

/// "csv", "hdf5" or "auto"; throws std::invalid_argument on anything else.
TrajectoryFormat parse_trajectory_format(const std::string& name);
/// Csv or Hdf5: `auto` is Hdf5 from kLargeRunRobots robots on, or when a run of `n_robots` ×
/// `max_steps` at `log_every` logs more than kAutoHdf5Rows robot rows, else Csv.
TrajectoryFormat resolve_trajectory_format(TrajectoryFormat f, std::size_t n_robots, int max_steps, int log_every);
/// File name of a format in the run directory: trajectory.csv or trajectory.h5.
std::string trajectory_file_name(TrajectoryFormat f);
/// The writer of a resolved format (Csv or Hdf5) for `dir`/trajectory_file_name(f);
/// `gzip_level` 0..9 compresses trajectory.h5 and `precision` (resolved) sets its
/// number type (the CSV, text with 6 decimals, ignores both).
std::unique_ptr<TrajectoryWriter> make_trajectory_writer(TrajectoryFormat f, const std::string& dir, int log_every,
                                                         int max_steps, int gzip_level = 0,
                                                         TrajectoryPrecision precision = TrajectoryPrecision::Float64);

/// summary.json text of a run.
std::string run_summary_json(const RunSummary& s);
/// mc_summary.json text of a batch.
std::string mc_summary_json(const McSummary& s);
/// Writes `text` to `path` via a temporary file and an atomic rename.
void write_file_atomic(const std::string& path, const std::string& text);

}  // namespace flocksim
