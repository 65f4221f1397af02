// flocksim-mpi under mpirun (label `mpi`; registered only when MPI was found):
// sweep and mc over 1, 2 and 3 ranks give the threaded command's files exactly
// (timing fields aside), and a sweep whose rank is killed fails without a table
// and resumes to the same table; tune over 2 ranks gives the threaded trials, and resumes likewise.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>

#include "test_helpers.hpp"

namespace flocksim {
namespace {

namespace fs = std::filesystem;
using test_util::cell_files;
using test_util::read_file;
using test_util::run_cli;
using ::testing::HasSubstr;

const std::string kScenario2 = test_util::source_path("scenarios/kim2023/scenario2.yaml");

/// Runs `mpirun -n ranks flocksim-mpi ARGS` (extra environment `env`, shell words) and captures its output.
test_util::CommandResult run_mpi(int ranks, const std::string& args, const std::string& env = "") {
  // Open MPI refuses root unless told (CI containers run as root); the
  // machines are small, hence --oversubscribe.
  const std::string cmd = "OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 " + env + " \"" +
                          FLOCKSIM_MPIEXEC + "\" --oversubscribe -n " + std::to_string(ranks) + " \"" +
                          FLOCKSIM_MPI_CLI + "\" " + args + " 2>&1";
  test_util::CommandResult r;
  FILE* pipe = ::popen(cmd.c_str(), "r");
  if (!pipe) return r;
  char buf[4096];
  std::size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, pipe)) > 0) r.output.append(buf, n);
  const int status = ::pclose(pipe);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

/// The CSV without its last column (wall_time_s).
std::string without_last_column(const std::string& csv) {
  std::string out;
  std::istringstream in(csv);
  for (std::string line; std::getline(in, line);) out += line.substr(0, line.rfind(',')) + "\n";
  return out;
}

/// `j` with every "wall_time_s" key removed, at any depth: the only fields timing changes.
nlohmann::json without_wall_times(nlohmann::json j) {
  if (j.is_object()) {
    j.erase("wall_time_s");
    for (auto& [key, value] : j.items()) value = without_wall_times(value);
  } else if (j.is_array()) {
    for (auto& value : j) value = without_wall_times(value);
  }
  return j;
}

nlohmann::json json_of(const fs::path& path) { return nlohmann::json::parse(read_file(path.string())); }

// Six cells of 10 to 40 robots (costs differ severalfold), three runs each.
std::string sweep_args(const fs::path& out, int threads) {
  return "sweep " + kScenario2 +
         " --set time.max_steps=300 --param swarm.count=10,20,40 --param swarm.process_noise_sigma=0.1,0.5"
         " --runs 3 --seed 9 --threads " +
         std::to_string(threads) + " --out " + out.string();
}

TEST(MpiSweep, OneTwoAndThreeRanksGiveTheThreadedSweepExactly) {
  const fs::path ref = test_util::fresh_dir("mpi_sweep_ref");
  const auto local = run_cli(sweep_args(ref, 2));
  ASSERT_EQ(local.exit_code, 0) << local.output;
  const std::string csv = without_last_column(read_file((ref / "sweep.csv").string()));
  const nlohmann::json json = without_wall_times(json_of(ref / "sweep.json"));

  for (const int ranks : {1, 2, 3}) {
    SCOPED_TRACE(ranks);
    const fs::path out = test_util::fresh_dir("mpi_sweep_" + std::to_string(ranks));
    const auto r = run_mpi(ranks, sweep_args(out, ranks == 1 ? 2 : 1));
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_EQ(without_last_column(read_file((out / "sweep.csv").string())), csv);
    EXPECT_EQ(without_wall_times(json_of(out / "sweep.json")), json);
    // The same cell files: a threaded sweep can resume an MPI one and back.
    ASSERT_EQ(cell_files(out), 6u);
    for (const auto& e : fs::directory_iterator(ref / "cells"))
      EXPECT_EQ(without_wall_times(json_of(out / "cells" / e.path().filename())), without_wall_times(json_of(e.path())))
          << e.path().filename();
    // Every rank's share is reported, and together they did every run once.
    const nlohmann::json stats = json_of(out / "mpi_ranks.json");
    ASSERT_EQ(stats["per_rank"].size(), static_cast<std::size_t>(ranks));
    int runs = 0;
    for (const auto& rank : stats["per_rank"]) runs += rank["runs"].get<int>();
    EXPECT_EQ(runs, 18);
    EXPECT_THAT(r.output, HasSubstr("rank 0: "));
  }
}

TEST(MpiMc, OneTwoAndThreeRanksGiveTheThreadedBatchExactly) {
  const std::string args = "mc " + kScenario2 + " --set time.max_steps=300 --set swarm.count=12 --runs 7 --seed 3";
  const fs::path ref = test_util::fresh_dir("mpi_mc_ref");
  const auto local = run_cli(args + " --threads 2 --out " + ref.string());
  ASSERT_EQ(local.exit_code, 0) << local.output;
  const nlohmann::json expected = without_wall_times(json_of(ref / "mc_summary.json"));
  EXPECT_EQ(expected["overrides"], nlohmann::json::array({"time.max_steps=300", "swarm.count=12"}));
  ASSERT_EQ(expected["per_run"].size(), 7u);

  for (const int ranks : {1, 2, 3}) {
    SCOPED_TRACE(ranks);
    const fs::path out = test_util::fresh_dir("mpi_mc_" + std::to_string(ranks));
    // --threads 2 on every rank: mc_summary.json reports a rank's threads, as the threaded batch does.
    const auto r = run_mpi(ranks, args + " --threads 2 --out " + out.string());
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_EQ(without_wall_times(json_of(out / "mc_summary.json")), expected);
  }
}

TEST(MpiSweep, ARankThatDiesFailsTheJobWithoutATableAndTheSweepResumes) {
  const fs::path ref = test_util::fresh_dir("mpi_kill_ref");
  ASSERT_EQ(run_cli(sweep_args(ref, 2)).exit_code, 0);
  const std::string csv = without_last_column(read_file((ref / "sweep.csv").string()));

  struct Case {
    int ranks;
    std::string env;  // which rank dies, and when
  };
  // Rank 1 of 2 dies at its first chunk (rank 0 is planning while it waits,
  // so it always gets one); a lone rank 0 dies at its second.
  for (const Case& c : {Case{2, "FLOCKSIM_MPI_TEST_DIE_AFTER=0"}, Case{1, "FLOCKSIM_MPI_TEST_DIE_AFTER=1"}}) {
    SCOPED_TRACE(c.env + " ranks " + std::to_string(c.ranks));
    const fs::path out = test_util::fresh_dir("mpi_kill_" + std::to_string(c.ranks));
    const auto killed = run_mpi(c.ranks, sweep_args(out, 1), c.env);
    EXPECT_NE(killed.exit_code, 0) << killed.output;
    EXPECT_THAT(killed.output, HasSubstr("signal 9"));
    // No table, not even a partial one; the cells finished before are whole.
    EXPECT_FALSE(fs::exists(out / "sweep.csv"));
    EXPECT_FALSE(fs::exists(out / "sweep.json"));
    std::size_t kept = cell_files(out);
    EXPECT_LT(kept, 6u);
    fs::create_directories(out / "cells");
    for (const auto& e : fs::directory_iterator(out / "cells")) {
      if (e.path().extension() == ".json") {
        EXPECT_NO_THROW(json_of(e.path())) << e.path();
      }
    }
    // mpirun may kill the job before the first finished cell is saved; then the
    // resume starts from one cell of the threaded sweep (the same files), so
    // reading a kept cell is always exercised.
    if (kept == 0) {
      fs::directory_iterator first(ref / "cells");
      ASSERT_NE(first, fs::directory_iterator());
      fs::copy_file(first->path(), out / "cells" / first->path().filename());
      kept = 1;
    }

    // The same command again, on another number of ranks: only the missing cells run.
    const auto resumed = run_mpi(3, sweep_args(out, 1));
    ASSERT_EQ(resumed.exit_code, 0) << resumed.output;
    std::size_t read_back = 0;
    for (std::size_t at = resumed.output.find("(read from its cell file)"); at != std::string::npos;
         at = resumed.output.find("(read from its cell file)", at + 1))
      ++read_back;
    EXPECT_EQ(read_back, kept) << resumed.output;
    EXPECT_EQ(without_last_column(read_file((out / "sweep.csv").string())), csv);
    EXPECT_EQ(cell_files(out), 6u);
  }
}

TEST(MpiSweep, BadInputIsExitTwoBeforeAnyRankWorks) {
  const fs::path out = test_util::fresh_dir("mpi_bad") / "out";
  const auto r = run_mpi(2, "sweep " + kScenario2 + " --param swarm.count=5,abc --runs 2 --out " + out.string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("--param swarm.count: expected an integer, got 'abc'"));
  EXPECT_FALSE(fs::exists(out));
}

// `flocksim-mpi tune`: each generation's batches spread over the ranks; the
// trials are the threaded tune's, and a tune whose rank dies resumes to them.
std::string tune_args(const fs::path& out, int threads) {
  return "tune " + test_util::source_path("tests/data/tune/open_migration_untuned.yaml") +
         " --method vasarhelyi --set mission.goal=[60,0,0] --param vasarhelyi.p_rep=0.005:2:log"
         " --param vasarhelyi.r0_rep=0.5:6 --budget 12 --runs 3 --seed 5 --holdout 2 --threads " +
         std::to_string(threads) + " --out " + out.string();
}

TEST(MpiTune, TwoRanksGiveTheThreadedTuneAndALostRankResumesToIt) {
  const fs::path ref = test_util::fresh_dir("mpi_tune_ref");
  const auto local = run_cli(tune_args(ref, 2));
  if (local.exit_code == 2 && local.output.find("without pagmo2") != std::string::npos)
    GTEST_SKIP() << "built without pagmo2 (libpagmo-dev)";
  ASSERT_EQ(local.exit_code, 0) << local.output;
  const std::string trials = read_file((ref / "trials.csv").string());
  const auto best = [](const fs::path& dir) {
    const std::string text = read_file((dir / "best.yaml").string());
    return text.substr(text.find("compare:"));  // the comment lines above name the command
  };

  const fs::path out = test_util::fresh_dir("mpi_tune_2");
  const auto r = run_mpi(2, tune_args(out, 1));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(read_file((out / "trials.csv").string()), trials);
  EXPECT_EQ(best(out), best(ref));
  EXPECT_TRUE(fs::exists(out / "mpi_ranks.json"));

  const fs::path lost = test_util::fresh_dir("mpi_tune_lost");
  const auto killed = run_mpi(2, tune_args(lost, 1), "FLOCKSIM_MPI_TEST_DIE_AFTER=2");
  EXPECT_NE(killed.exit_code, 0) << killed.output;
  EXPECT_FALSE(fs::exists(lost / "best.yaml"));
  const auto resumed = run_mpi(2, tune_args(lost, 1));
  ASSERT_EQ(resumed.exit_code, 0) << resumed.output;
  EXPECT_EQ(read_file((lost / "trials.csv").string()), trials);
  EXPECT_EQ(best(lost), best(ref));
}

}  // namespace
}  // namespace flocksim
