// The MPI engine of flocksim-mpi. The work of a job is a list of cells (a
// scenario each) times `runs` runs, flattened to global run numbers
// g = cell * runs + run; a chunk is a range [begin, end) of them. Rank 0 hands
// chunks out on request (guided self-scheduling: a share of what is left, so
// early chunks are big and the last ones small, and a rank that drew costly
// cells simply asks less often), and every run is a pure function of its
// cell's scenario and batch_run_seed(seed, run): whichever rank computes it,
// the numbers are the same. Rank 0 alone writes files, so two ranks never
// write the same cell, and it writes the tables only once every run is in: a
// rank that dies takes the job down (mpirun kills the others) before any table.
#include "mpi_driver.hpp"

#include "../io/bytes.hpp"

#include <fmt/format.h>
#include <mpi.h>
#include <signal.h>
#include <sys/resource.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <exception>
#include <filesystem>
#include <iostream>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <thread>

#include "flocksim/output.hpp"
#include "flocksim/run_codec.hpp"
#include "flocksim/tune.hpp"

namespace flocksim::mpi {

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

enum Tag : int { kTagJob = 1, kTagStop = 2, kTagRequest = 3, kTagWork = 4 };

int g_node_ranks = 1;  // ranks on this node (set by Session)

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

/// CPU time of this process so far, s (all its threads): unlike wall time, not
/// inflated when other programs share the cores.
double cpu_seconds() {
  rusage u{};
  ::getrusage(RUSAGE_SELF, &u);
  const auto s = [](const timeval& t) { return static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_usec); };
  return s(u.ru_utime) + s(u.ru_stime);
}

// --- bytes ---------------------------------------------------------------------

using bytes::put;
using bytes::put_string;

// A message reader: a truncated message is a broken job, not bad input.
struct Reader : bytes::Reader {
  explicit Reader(const std::string& in) : bytes::Reader{in, 0, "flocksim-mpi message"} {}
};

// --- messages --------------------------------------------------------------------

/// Waits for a message without spinning a core (Open MPI's blocking calls
/// busy-poll, which would take the core a rank's threads compute on).
MPI_Status wait_for(int source, int tag, double max_sleep_s) {
  double sleep_s = 2e-5;
  while (true) {
    int flag = 0;
    MPI_Status status;
    MPI_Iprobe(source, tag, MPI_COMM_WORLD, &flag, &status);
    if (flag) return status;
    std::this_thread::sleep_for(std::chrono::duration<double>(sleep_s));
    sleep_s = std::min(max_sleep_s, 2 * sleep_s);
  }
}

std::string receive(const MPI_Status& status) {
  int count = 0;
  MPI_Get_count(&status, MPI_BYTE, &count);
  std::string bytes(static_cast<std::size_t>(count), '\0');
  MPI_Recv(bytes.data(), count, MPI_BYTE, status.MPI_SOURCE, status.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  return bytes;
}

void send(const std::string& bytes, int dest, int tag) {
  MPI_Send(bytes.data(), static_cast<int>(bytes.size()), MPI_BYTE, dest, tag, MPI_COMM_WORLD);
}

[[noreturn]] void abort_job(const std::string& what) {
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  std::cerr << fmt::format("error: flocksim-mpi rank {}: {}; aborting the MPI job\n", rank, what) << std::flush;
  MPI_Abort(MPI_COMM_WORLD, 1);
  std::abort();
}

// --- a job -------------------------------------------------------------------

struct Job {
  std::string scenario_text, scenario_path;
  std::string method;  ///< `tune --method`: put on the world as compare does (tune_scenario); empty: as written
  std::vector<std::vector<ScenarioOverride>> cells;  ///< the overrides of each cell
  std::uint64_t runs = 1;                            ///< per cell
  std::uint64_t seed = 1;
  int threads = 0;  ///< per rank; 0: default_threads() of each rank

  std::uint64_t total() const { return cells.size() * runs; }

  std::string encode() const {
    std::string out;
    put_string(out, scenario_text);
    put_string(out, scenario_path);
    put_string(out, method);
    put(out, runs);
    put(out, seed);
    put(out, threads);
    put<std::uint64_t>(out, cells.size());
    for (const auto& overrides : cells) {
      put<std::uint64_t>(out, overrides.size());
      for (const ScenarioOverride& o : overrides) {
        put_string(out, o.key_path);
        put_string(out, o.value);
      }
    }
    return out;
  }
  static Job decode(const std::string& bytes) {
    Reader rd{bytes};
    Job job;
    job.scenario_text = rd.get_string();
    job.scenario_path = rd.get_string();
    job.method = rd.get_string();
    job.runs = rd.get<std::uint64_t>();
    job.seed = rd.get<std::uint64_t>();
    job.threads = rd.get<int>();
    job.cells.resize(rd.get<std::uint64_t>());
    for (auto& overrides : job.cells) {
      overrides.resize(rd.get<std::uint64_t>());
      for (ScenarioOverride& o : overrides) {
        o.key_path = rd.get_string();
        o.value = rd.get_string();
      }
    }
    return job;
  }
};

/// Test hook (tests/test_mpi.cpp): FLOCKSIM_MPI_TEST_DIE_AFTER=n kills rank
/// FLOCKSIM_MPI_TEST_DIE_RANK (default: the last) with SIGKILL when it is about
/// to compute its (n+1)-th chunk, as a node failure would.
struct DieHook {
  long after = -1;
  DieHook() {
    const char* n = std::getenv("FLOCKSIM_MPI_TEST_DIE_AFTER");
    if (!n || !*n) return;
    int rank = 0, size = 1;
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    MPI_Comm_size(MPI_COMM_WORLD, &size);
    const char* r = std::getenv("FLOCKSIM_MPI_TEST_DIE_RANK");
    if ((r && *r ? std::atoi(r) : size - 1) == rank) after = std::atol(n);
  }
  void before_chunk(long chunks_done) const {
    if (after >= 0 && chunks_done >= after) ::raise(SIGKILL);
  }
};

/// Computes chunks of a job on `threads` threads of this rank.
class ChunkRunner {
 public:
  ChunkRunner(const Job& job, int threads) : job_(job), threads_(std::max(1, threads)) {}

  std::vector<RunSummary> run(std::uint64_t begin, std::uint64_t end) {
    die_.before_chunk(chunks_);
    const auto t0 = Clock::now();
    // The chunk's scenarios, loaded once per rank; chunks come in increasing
    // order, so the cells before this one are not needed again.
    const std::size_t first = begin / job_.runs, last = (end - 1) / job_.runs;
    scenarios_.erase(scenarios_.begin(), scenarios_.lower_bound(first));
    for (std::size_t c = first; c <= last; ++c)
      if (!scenarios_.count(c))
        scenarios_.emplace(c, tune_scenario(job_.scenario_text, job_.scenario_path, job_.method, job_.cells.at(c)));

    std::vector<RunSummary> out(end - begin);
    std::atomic<std::uint64_t> next{begin};
    std::exception_ptr failure;
    std::mutex failure_mutex;
    auto worker = [&] {
      for (std::uint64_t g = next++; g < end; g = next++) {
        try {
          const int run = static_cast<int>(g % job_.runs);
          out[g - begin] = run_once(scenarios_.at(g / job_.runs), batch_run_seed(job_.seed, run));
        } catch (...) {
          std::lock_guard lock(failure_mutex);
          if (!failure) failure = std::current_exception();
          next = end;
        }
      }
    };
    const int n = static_cast<int>(std::min<std::uint64_t>(static_cast<std::uint64_t>(threads_), end - begin));
    std::vector<std::thread> pool;
    for (int t = 1; t < n; ++t) pool.emplace_back(worker);
    worker();
    for (auto& t : pool) t.join();
    if (failure) std::rethrow_exception(failure);
    ++chunks_;
    runs_ += end - begin;
    busy_s_ += seconds_since(t0);
    return out;
  }

  int threads() const { return threads_; }
  long chunks() const { return chunks_; }
  std::uint64_t runs() const { return runs_; }
  double busy_s() const { return busy_s_; }

 private:
  const Job& job_;
  int threads_;
  DieHook die_;
  std::map<std::size_t, Scenario> scenarios_;
  long chunks_ = 0;
  std::uint64_t runs_ = 0;
  double busy_s_ = 0.0;
};

/// A worker's request: the chunk it computed (empty at first) with its results, and its counters.
struct Request {
  std::uint64_t begin = 0, end = 0;
  int threads = 1;
  double busy_s = 0.0;
  double cpu_s = 0.0;
  std::int64_t chunks = 0;
  std::uint64_t runs = 0;
  std::string results;  ///< encode_run_summary of runs begin..end-1

  std::string encode() const {
    std::string out;
    put(out, begin);
    put(out, end);
    put(out, threads);
    put(out, busy_s);
    put(out, cpu_s);
    put(out, chunks);
    put(out, runs);
    return out + results;
  }
  static Request decode(const std::string& bytes) {
    Reader rd{bytes};
    Request r;
    r.begin = rd.get<std::uint64_t>();
    r.end = rd.get<std::uint64_t>();
    r.threads = rd.get<int>();
    r.busy_s = rd.get<double>();
    r.cpu_s = rd.get<double>();
    r.chunks = rd.get<std::int64_t>();
    r.runs = rd.get<std::uint64_t>();
    r.results = bytes.substr(rd.pos);
    return r;
  }
};

int resolve_threads(int threads) { return threads > 0 ? threads : default_threads(); }

/// Computes one job on this (non-zero) rank, chunk after chunk, until rank 0 has no more.
void work_on(const Job& job) {
  const double cpu0 = cpu_seconds();
  ChunkRunner runner(job, resolve_threads(job.threads));
  Request request;
  request.threads = runner.threads();
  while (true) {
    send(request.encode(), 0, kTagRequest);
    const std::string reply = receive(wait_for(0, kTagWork, 1e-3));
    Reader rd{reply};
    const auto begin = rd.get<std::uint64_t>(), end = rd.get<std::uint64_t>();
    if (begin >= end) return;  // the job is done
    request.results.clear();
    for (const RunSummary& r : runner.run(begin, end)) encode_run_summary(r, request.results);
    request.begin = begin;
    request.end = end;
    request.busy_s = runner.busy_s();
    request.cpu_s = cpu_seconds() - cpu0;
    request.chunks = runner.chunks();
    request.runs = runner.runs();
  }
}

/// One rank's share of a job, for mpi_ranks.json and stderr.
struct RankStats {
  int threads = 0;
  double busy_s = 0.0;  ///< wall time spent computing chunks
  double cpu_s = 0.0;   ///< CPU time of the rank during the job, up to its last chunk
  std::int64_t chunks = 0;
  std::uint64_t runs = 0;
};

struct JobStats {
  double wall_s = 0.0;
  std::vector<RankStats> ranks;
};

/// Rank 0: runs `job` over all ranks, calling `on_cell(cell, runs, wall_s)` (on
/// this thread) as each cell's runs are all in, and `on_runs(done, total)`
/// after each chunk. Any failure after the job has started aborts the MPI job:
/// the other ranks are mid-chunk, and a table must never be written without
/// every run.
JobStats execute(const Job& job, const std::function<void(std::size_t, std::vector<RunSummary>&&, double)>& on_cell,
                 const std::function<void(std::uint64_t, std::uint64_t)>& on_runs) {
  int size = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  const auto t0 = Clock::now();
  const double cpu0 = cpu_seconds();
  const std::uint64_t total = job.total();
  JobStats stats;
  stats.ranks.resize(static_cast<std::size_t>(size));

  try {
    // To all ranks at once: the job of a big sweep is megabytes, which a rank
    // takes only when it next polls.
    const std::string job_bytes = job.encode();
    std::vector<MPI_Request> sends(static_cast<std::size_t>(size - 1));
    for (int w = 1; w < size; ++w)
      MPI_Isend(job_bytes.data(), static_cast<int>(job_bytes.size()), MPI_BYTE, w, kTagJob, MPI_COMM_WORLD,
                &sends[static_cast<std::size_t>(w - 1)]);
    MPI_Waitall(size - 1, sends.data(), MPI_STATUSES_IGNORE);

    ChunkRunner local(job, resolve_threads(job.threads));
    std::mutex mutex;  // guards next, cell_start, the local results and failure
    std::uint64_t next = 0;
    std::vector<std::optional<Clock::time_point>> cell_start(job.cells.size());
    const auto take = [&](int threads) -> std::pair<std::uint64_t, std::uint64_t> {
      std::lock_guard lock(mutex);
      if (next >= total) return {total, total};
      const std::uint64_t left = total - next;
      const auto t = static_cast<std::uint64_t>(std::max(1, threads));
      // A share of what is left (guided self-scheduling), at least a run per
      // thread, at most a cell's runs (so cells finish, and are saved, in order).
      std::uint64_t chunk = (left + 4 * size * t - 1) / (4 * size * t);
      chunk = std::min(std::max(chunk, t), std::max(t, job.runs));
      chunk = std::min(chunk, left);
      const std::uint64_t begin = next;
      next += chunk;
      for (std::uint64_t c = begin / job.runs; c <= (next - 1) / job.runs; ++c)
        if (!cell_start[c]) cell_start[c] = Clock::now();
      return {begin, next};
    };

    std::deque<std::pair<std::uint64_t, std::vector<RunSummary>>> local_results;
    std::exception_ptr local_failure;
    std::atomic<bool> local_done{false};
    std::thread local_thread([&] {
      try {
        while (true) {
          const auto [begin, end] = take(local.threads());
          if (begin >= end) break;
          std::vector<RunSummary> runs = local.run(begin, end);
          std::lock_guard lock(mutex);
          local_results.emplace_back(begin, std::move(runs));
        }
      } catch (...) {
        std::lock_guard lock(mutex);
        local_failure = std::current_exception();
      }
      local_done = true;
    });

    std::vector<std::vector<RunSummary>> slots(job.cells.size());
    std::vector<std::uint64_t> missing(job.cells.size(), job.runs);
    std::uint64_t completed = 0;
    const auto integrate = [&](std::uint64_t begin, std::vector<RunSummary>&& runs) {
      for (std::size_t k = 0; k < runs.size(); ++k) {
        const std::uint64_t g = begin + k;
        const std::size_t cell = g / job.runs;
        if (slots[cell].empty()) slots[cell].resize(job.runs);
        slots[cell][g % job.runs] = std::move(runs[k]);
        if (--missing[cell] == 0) {
          std::optional<Clock::time_point> start;
          {
            std::lock_guard lock(mutex);
            start = cell_start[cell];
          }
          on_cell(cell, std::move(slots[cell]), start ? seconds_since(*start) : 0.0);
          slots[cell] = {};
        }
      }
      completed += runs.size();
      if (on_runs) on_runs(completed, total);
    };

    // From here a failure must not unwind past local_thread (std::terminate):
    // it aborts the job where it happens.
    try {
      int retired = 0;
      double sleep_s = 2e-5;
      while (completed < total || retired < size - 1 || !local_done) {
        bool active = false;
        for (int flag = 1; flag;) {
          MPI_Status status;
          MPI_Iprobe(MPI_ANY_SOURCE, kTagRequest, MPI_COMM_WORLD, &flag, &status);
          if (!flag) break;
          const Request request = Request::decode(receive(status));
          const int source = status.MPI_SOURCE;
          if (request.end > request.begin) {
            std::vector<RunSummary> runs;
            std::size_t pos = 0;
            for (std::uint64_t g = request.begin; g < request.end; ++g)
              runs.push_back(decode_run_summary(request.results, pos));
            integrate(request.begin, std::move(runs));
          }
          stats.ranks[static_cast<std::size_t>(source)] = {request.threads, request.busy_s, request.cpu_s,
                                                           request.chunks, request.runs};
          const auto [begin, end] = take(request.threads);
          std::string reply;
          put(reply, begin);
          put(reply, end);
          send(reply, source, kTagWork);
          if (begin >= end) ++retired;
          active = true;
        }
        std::deque<std::pair<std::uint64_t, std::vector<RunSummary>>> mine;
        {
          std::lock_guard lock(mutex);
          mine.swap(local_results);
          if (local_failure) std::rethrow_exception(local_failure);
        }
        for (auto& [begin, runs] : mine) integrate(begin, std::move(runs));
        active = active || !mine.empty();
        if (active) {
          sleep_s = 2e-5;
        } else {
          std::this_thread::sleep_for(std::chrono::duration<double>(sleep_s));
          sleep_s = std::min(1e-3, 2 * sleep_s);
        }
      }
    } catch (const std::exception& e) {
      abort_job(e.what());
    } catch (...) {
      abort_job("unknown failure");
    }
    local_thread.join();
    stats.ranks[0] = {local.threads(), local.busy_s(), cpu_seconds() - cpu0, local.chunks(), local.runs()};
  } catch (const std::exception& e) {
    abort_job(e.what());
  } catch (...) {
    abort_job("unknown failure");
  }
  stats.wall_s = seconds_since(t0);
  return stats;
}

/// Each rank's share on stderr and in DIR/mpi_ranks.json: the load balance of the job.
void report(const JobStats& stats, const std::string& dir) {
  nlohmann::ordered_json j;
  j["ranks"] = stats.ranks.size();
  j["wall_time_s"] = stats.wall_s;
  nlohmann::ordered_json per_rank = nlohmann::ordered_json::array();
  for (std::size_t r = 0; r < stats.ranks.size(); ++r) {
    const RankStats& s = stats.ranks[r];
    per_rank.push_back({{"rank", r},
                        {"threads", s.threads},
                        {"busy_s", s.busy_s},
                        {"cpu_s", s.cpu_s},
                        {"chunks", s.chunks},
                        {"runs", s.runs}});
    std::cerr << fmt::format(
        "rank {}: {} thread{}, busy {:.2f} s of {:.2f} s ({:.0f}%), cpu {:.2f} s, {} chunks, {} runs\n", r, s.threads,
        s.threads == 1 ? "" : "s", s.busy_s, stats.wall_s, stats.wall_s > 0 ? 100 * s.busy_s / stats.wall_s : 0.0,
        s.cpu_s, s.chunks, s.runs);
  }
  j["per_rank"] = std::move(per_rank);
  write_file_atomic((fs::path(dir) / "mpi_ranks.json").string(), j.dump(2) + "\n");
}

}  // namespace

Session::Session(int& argc, char**& argv) {
  int provided = 0;
  // Only the main thread of a rank calls MPI; the compute threads do not.
  MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
  MPI_Comm node;
  MPI_Comm_split_type(MPI_COMM_WORLD, MPI_COMM_TYPE_SHARED, 0, MPI_INFO_NULL, &node);
  MPI_Comm_size(node, &g_node_ranks);
  MPI_Comm_free(&node);
  if (provided < MPI_THREAD_FUNNELED) {
    if (rank_ == 0) std::cerr << "error: this MPI library does not support MPI_THREAD_FUNNELED\n";
    MPI_Abort(MPI_COMM_WORLD, 1);
  }
}

Session::~Session() {
  if (rank_ == 0)
    for (int w = 1; w < size_; ++w) send(std::string(), w, kTagStop);
  MPI_Finalize();
}

int Session::serve() {
  try {
    while (true) {
      // Rank 0 may be busy a long while (planning a sweep, or another command):
      // wait without spinning.
      const MPI_Status status = wait_for(0, MPI_ANY_TAG, 5e-3);
      const std::string bytes = receive(status);
      if (status.MPI_TAG == kTagStop) return 0;
      if (status.MPI_TAG != kTagJob) throw std::runtime_error(fmt::format("unexpected message tag {}", status.MPI_TAG));
      work_on(Job::decode(bytes));
    }
  } catch (const std::exception& e) {
    abort_job(e.what());
  } catch (...) {
    abort_job("unknown failure");
  }
}

int default_threads() {
  if (const char* cpus = std::getenv("SLURM_CPUS_PER_TASK"); cpus && std::atoi(cpus) > 0) return std::atoi(cpus);
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  return std::max(1, cores / std::max(1, g_node_ranks));
}

std::vector<SweepCell> run_sweep(const SweepSpec& spec, const SweepOptions& options, int threads) {
  SweepPlan plan = plan_sweep(spec, options);  // bad input fails here, before any rank works
  std::size_t done = 0;
  for (std::size_t i = 0; i < plan.total; ++i)
    if (plan.done[i] && options.progress) options.progress(++done, plan.total, *plan.done[i], true);
  done = plan.total - plan.pending.size();

  Job job;
  job.scenario_text = spec.scenario_text;
  job.scenario_path = spec.scenario_path;
  job.runs = static_cast<std::uint64_t>(spec.runs);
  job.seed = spec.seed;
  job.threads = threads;
  for (std::size_t index : plan.pending) job.cells.push_back(sweep_cell_overrides(spec, index));
  const JobStats stats = execute(job,
                                 [&](std::size_t cell, std::vector<RunSummary>&& runs, double wall_s) {
                                   const std::size_t index = plan.pending[cell];
                                   std::string name = runs.front().scenario;
                                   const McSummary mc = summarise_batch(
                                       std::move(name), spec.seed, resolve_threads(threads), std::move(runs), wall_s);
                                   const SweepCell& c = complete_sweep_cell(spec, options, plan, index, mc);
                                   if (options.progress) options.progress(++done, plan.total, c, false);
                                 },
                                 {});
  report(stats, options.out_dir);
  return finish_sweep(spec, options, plan);
}

McSummary run_batch(const std::string& scenario_text, const std::string& scenario_path,
                    const std::vector<ScenarioOverride>& overrides, int runs, std::uint64_t seed, int threads,
                    const std::string& out_dir, const std::function<void(int, int)>& progress) {
  Job job;
  job.scenario_text = scenario_text;
  job.scenario_path = scenario_path;
  job.runs = static_cast<std::uint64_t>(std::max(1, runs));
  job.seed = seed;
  job.threads = threads;
  job.cells = {overrides};
  const std::string name = load_scenario_text(scenario_text, scenario_path, overrides).model.name;
  // As run_batch reports it: the threads of a rank, at most one per run.
  const int reported_threads = std::clamp(resolve_threads(threads), 1, std::max(1, runs));
  McSummary mc;
  const JobStats stats = execute(
      job,
      [&](std::size_t, std::vector<RunSummary>&& per_run, double wall_s) {
        mc = summarise_batch(name, seed, reported_threads, std::move(per_run), wall_s);
      },
      [&](std::uint64_t done, std::uint64_t total) {
        if (progress) progress(static_cast<int>(done), static_cast<int>(total));
      });
  report(stats, out_dir);
  return mc;
}

void run_cells(const std::string& scenario_text, const std::string& scenario_path, const std::string& method,
               const std::vector<std::vector<ScenarioOverride>>& cells, int runs, std::uint64_t seed, int threads,
               const std::string& out_dir, const std::function<void(std::size_t, McSummary&&)>& done) {
  if (cells.empty()) return;
  Job job;
  job.scenario_text = scenario_text;
  job.scenario_path = scenario_path;
  job.method = method;
  job.runs = static_cast<std::uint64_t>(std::max(1, runs));
  job.seed = seed;
  job.threads = threads;
  job.cells = cells;
  const JobStats stats = execute(
      job,
      [&](std::size_t cell, std::vector<RunSummary>&& per_run, double wall_s) {
        std::string name = per_run.front().scenario;
        done(cell, summarise_batch(std::move(name), seed, resolve_threads(threads), std::move(per_run), wall_s));
      },
      {});
  report(stats, out_dir);
}

}  // namespace flocksim::mpi
