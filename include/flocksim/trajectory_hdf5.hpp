// trajectory.h5: the binary, chunked trajectory of large runs (docs/architecture.md#run-directory).
#pragma once

#include <memory>
#include <string>

#include "flocksim/output.hpp"

namespace flocksim {

/// Options of the HDF5 trajectory.
struct Hdf5TrajectoryOptions {
  int log_every = 1;          ///< decimation K, >= 1
  int expected_rows = 0;      ///< logged steps the run will have at most (0: unknown); caps the chunk length
  int gzip_level = 0;         ///< 0: uncompressed; 1..9: deflate level of every chunk
  std::size_t chunk_bytes = 1 << 20;  ///< target chunk size of the largest dataset, bytes
  /// false: the per-robot datasets (position, velocity, heading, clearance, status) are
  /// float32 (attribute `precision`); step, time and metrics/ stay exact.
  bool float64 = true;
};

/// Writes trajectory.h5 to `path.partial` a block of steps at a time (datasets
/// `step`, `time`, `position`, `velocity`, `heading`, `clearance`, `status`,
/// `leader`, all extensible along T; the metrics row, if any, as group `metrics/`
/// with one dataset per column, attribute `columns`; a sparse column holds only
/// the rows it was computed at, their steps in `<column>_step`, and is listed in
/// the attribute `sparse_columns`), renamed to `path` by commit(), which then
/// writes the file's checksum record beside it (hdf5_checksum_path).
class Hdf5TrajectoryWriter final : public TrajectoryWriter {
 public:
  explicit Hdf5TrajectoryWriter(std::string path, Hdf5TrajectoryOptions options = {});
  ~Hdf5TrajectoryWriter() override;  ///< removes the partial file if commit() was not called
  void commit() override;

 private:
  void write_step(const Simulation& sim) override;
  void write_metrics(const Simulation& sim, const std::vector<std::string>& columns,
                     const std::vector<double>& values, const std::vector<char>& sparse) override;
  void start(const Simulation& sim);  ///< the file's attributes and datasets, at the first row
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// The checksum record of trajectory.h5 `h5_path` (`h5_path + ".sum"`): JSON with
/// the file's size in bytes and CRC-32, which the readers verify before opening
/// the file with libhdf5 (docs/architecture.md#run-directory).
std::string hdf5_checksum_path(const std::string& h5_path);

}  // namespace flocksim
