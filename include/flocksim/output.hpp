// Run outputs: trajectory CSV and JSON summaries, written atomically.
#pragma once

#include <cstdio>
#include <string>

#include "flocksim/batch.hpp"
#include "flocksim/simulation.hpp"

namespace flocksim {

/// Writes one CSV row per robot per step to `path.partial`, renamed to `path` by commit().
class TrajectoryWriter {
 public:
  explicit TrajectoryWriter(std::string path);
  ~TrajectoryWriter();  ///< removes the partial file if commit() was not called
  TrajectoryWriter(const TrajectoryWriter&) = delete;
  TrajectoryWriter& operator=(const TrajectoryWriter&) = delete;
  /// Appends the rows of the simulation's current step (writes the header first time).
  void write(const Simulation& sim);
  /// Flushes, closes and renames to the final path.
  void commit();

 private:
  std::string path_;
  std::string partial_;
  std::FILE* file_ = nullptr;
  bool header_written_ = false;
  std::string buffer_;
};

/// summary.json text of a run.
std::string run_summary_json(const RunSummary& s);
/// mc_summary.json text of a batch.
std::string mc_summary_json(const McSummary& s);
/// Writes `text` to `path` via a temporary file and an atomic rename.
void write_file_atomic(const std::string& path, const std::string& text);

}  // namespace flocksim
