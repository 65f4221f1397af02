// flocksim-mpi: `flocksim sweep`, `mc` and `tune` over the ranks of an MPI job
// (docs/cluster.md). Rank 0 plans the work exactly as the local commands do
// (plan_sweep), hands out chunks of runs on request, computes chunks itself
// on its own threads meanwhile, and assembles and writes every file
// (complete_sweep_cell, finish_sweep, mc_summary.json); the other ranks only
// compute runs. Results are the local command's, bit for bit, for any number
// of ranks and threads.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "flocksim/batch.hpp"
#include "flocksim/scenario.hpp"
#include "flocksim/sweep.hpp"

namespace flocksim::mpi {

/// MPI for the life of the process: initialised by the constructor, finalised by
/// the destructor (on rank 0 after telling the other ranks to stop).
class Session {
 public:
  Session(int& argc, char**& argv);
  ~Session();
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;
  int rank() const { return rank_; }
  int size() const { return size_; }
  /// Ranks other than 0: compute the chunks rank 0 hands out, job after job,
  /// until it says stop; returns the exit code (0). A failure aborts the MPI job.
  int serve();

 private:
  int rank_ = 0;
  int size_ = 1;
};

/// Threads of this rank when --threads is not given: SLURM_CPUS_PER_TASK if
/// set, else this node's cores shared out among its ranks (at least 1).
int default_threads();

/// `flocksim sweep` over the MPI job (rank 0 only): the same cell files, sweep.csv
/// and sweep.json as run_sweep, plus DIR/mpi_ranks.json (each rank's busy time).
/// `threads` 0 means default_threads() on every rank.
std::vector<SweepCell> run_sweep(const SweepSpec& spec, const SweepOptions& options, int threads);

/// `flocksim mc` over the MPI job (rank 0 only): what run_batch returns for the
/// scenario `scenario_text` with `overrides`; writes OUT_DIR/mpi_ranks.json.
McSummary run_batch(const std::string& scenario_text, const std::string& scenario_path,
                    const std::vector<ScenarioOverride>& overrides, int runs, std::uint64_t seed, int threads,
                    const std::string& out_dir, const std::function<void(int, int)>& progress = {});

/// `flocksim tune`'s batches over the MPI job (rank 0 only): the Monte-Carlo
/// batch of each cell (tune_scenario of `method` with the cell's overrides),
/// as local_tune_evaluator computes it; `done(cell, batch)` as each is in.
void run_cells(const std::string& scenario_text, const std::string& scenario_path, const std::string& method,
               const std::vector<std::vector<ScenarioOverride>>& cells, int runs, std::uint64_t seed, int threads,
               const std::string& out_dir, const std::function<void(std::size_t, McSummary&&)>& done);

}  // namespace flocksim::mpi
