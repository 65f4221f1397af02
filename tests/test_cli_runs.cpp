// The CLI as a newcomer meets it (issue 23): shipped scenario names as
// arguments, run directories that never mix two runs' outputs, one-line
// outputs whose keys each mean one thing, and `run --view`.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <set>

#include "test_helpers.hpp"

namespace fs = std::filesystem;
using flocksim::test_util::fresh_dir;
using flocksim::test_util::run_cli;
using flocksim::test_util::run_command;

namespace {

const std::string kQuick = " --set time.max_steps=5";

void touch(const fs::path& p, const std::string& text = "old") {
  fs::create_directories(p.parent_path());
  std::ofstream(p) << text;
}

std::string first_line(const std::string& text) { return text.substr(0, text.find('\n')); }

// The keys of a one-line output ("k=v  k=v"), in order.
std::vector<std::string> line_keys(const std::string& line) {
  std::vector<std::string> keys;
  const std::regex key(R"((?:^|\s)([A-Za-z_][A-Za-z0-9_./]*)=)");
  for (std::sregex_iterator it(line.begin(), line.end(), key), end; it != end; ++it) keys.push_back((*it)[1]);
  return keys;
}

}  // namespace

TEST(CliScenarioNames, AShippedNameWorksOnEverySubcommandThatTakesAScenario) {
  const fs::path out = fresh_dir("cli_names");
  auto r = run_cli("list");
  EXPECT_NE(r.output.find("a name works wherever a scenario file does"), std::string::npos) << r.output;
  r = run_cli("validate kim2023/scenario1");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("OK: " + flocksim::test_util::source_path("scenarios/kim2023/scenario1.yaml")),
            std::string::npos)
      << r.output;
  r = run_cli("run kim2023/scenario1.yaml --out " + (out / "run").string() + kQuick);  // ".yaml" too, as shipped()
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(fs::exists(out / "run" / "summary.json"));
  r = run_cli("mc cheng2020/mobilesim --runs 2 --out " + (out / "mc").string() + kQuick);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(fs::exists(out / "mc" / "mc_summary.json"));
  r = run_cli("sweep kim2023/scenario2 --param swarm.count=4,5 --runs 1 --out " + (out / "sweep").string() + kQuick);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(fs::exists(out / "sweep" / "sweep.csv"));
  r = run_cli("compare baselines/compare/kim3d --methods leader_flocking --runs 1 --no-plot --out " +
              (out / "cmp").string() + kQuick);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(fs::exists(out / "cmp" / "comparison.csv"));
}

TEST(CliScenarioNames, AFileWinsOverAShippedNameAndAMissingOneGetsAHint) {
  const fs::path dir = fresh_dir("cli_names_hint");
  // A local file named like a shipped scenario is the one run.
  fs::create_directories(dir / "kim2023");
  fs::copy_file(flocksim::test_util::source_path("scenarios/cheng2020/mobilesim.yaml"), dir / "kim2023/scenario1");
  auto r = run_command("cd " + dir.string() + " && \"" + FLOCKSIM_CLI + "\" validate kim2023/scenario1 2>&1");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("OK: kim2023/scenario1 (sa_flocking"), std::string::npos) << r.output;

  r = run_cli("run kim2023/scenari1 --out " + (dir / "out").string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("cannot open file"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("hint: a scenario is a YAML file or a shipped scenario's name as `flocksim list` prints it "
                          "(did you mean 'kim2023/scenario1'?)"),
            std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(dir / "out"));
  // A path into a tree that is not there (a README line run from elsewhere) names the shipped scenario too.
  r = run_cli("mc /nowhere/scenarios/kim2023/scenario3.yaml --runs 1");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("(did you mean 'kim2023/scenario3'?)"), std::string::npos) << r.output;
}

TEST(CliRunDirs, ARerunRemovesTheEarlierRunsOutputsAndNothingElse) {
  const fs::path out = fresh_dir("cli_rerun");
  // What an earlier run, mc, plot and view left there, and a file of the user's.
  for (const char* f : {"figures/paths3d.png", "figures/paths3d.svg", "replay.html", "trajectory.h5",
                        "trajectory.h5.sum", "metrics.csv", "mc_summary.json", "comparison.json"})
    touch(out / f);
  touch(out / "figures" / "notes.txt", "mine");
  touch(out / "mine.txt", "mine");
  auto r = run_cli("run kim2023/scenario1 --format csv --out " + out.string() + kQuick);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* f : {"figures/paths3d.png", "figures/paths3d.svg", "replay.html", "trajectory.h5",
                        "trajectory.h5.sum", "mc_summary.json", "comparison.json"})
    EXPECT_FALSE(fs::exists(out / f)) << f;
  for (const char* f : {"figures/notes.txt", "mine.txt", "trajectory.csv", "summary.json", "model.json"})
    EXPECT_TRUE(fs::exists(out / f)) << f;

  // mc into a run directory: the run's trajectory and summary are not left beside mc_summary.json.
  r = run_cli("mc kim2023/scenario1 --runs 2 --out " + out.string() + kQuick);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* f : {"trajectory.csv", "summary.json", "model.json", "scenario.yaml"})
    EXPECT_FALSE(fs::exists(out / f)) << f;
  EXPECT_TRUE(fs::exists(out / "mc_summary.json"));
  EXPECT_TRUE(fs::exists(out / "mine.txt"));

  // Bad input leaves the earlier results alone (nothing is removed before the scenario is checked).
  r = run_cli("mc kim2023/scenario1 --runs 2 --out " + out.string() + " --set swarm.count=-1");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_TRUE(fs::exists(out / "mc_summary.json"));
}

TEST(CliRunDirs, TheDefaultOutNamesTheSetOverrides) {
  const fs::path cwd = fresh_dir("cli_default_out");
  const auto run_here = [&](const std::string& args) {
    return run_command("cd " + cwd.string() + " && \"" + FLOCKSIM_CLI + "\" " + args + " 2>&1");
  };
  const std::regex wrote(R"(wrote (\S+)/trajectory\.csv)");
  std::set<std::string> dirs;
  for (const std::string& set : {std::string(""), std::string(" --set time.max_steps=4"),
                                 std::string(" --set time.max_steps=5"),
                                 std::string(" --set time.max_steps=5 --set mission.goal=[60,0,-50]")}) {
    const auto r = run_here("run kim2023/scenario1 --seed 3" + (set.empty() ? std::string(" --set time.max_steps=3") : set));
    ASSERT_EQ(r.exit_code, 0) << r.output;
    std::smatch m;
    ASSERT_TRUE(std::regex_search(r.output, m, wrote)) << r.output;
    dirs.insert(m[1]);
  }
  EXPECT_EQ(dirs.size(), 4u);  // no two share a directory
  EXPECT_TRUE(dirs.count("runs/kim2023-scenario1-seed3-time.max_steps=4")) << *dirs.begin();
  // Brackets are not spelled out in a file name: a hash of the overrides instead.
  EXPECT_TRUE(std::any_of(dirs.begin(), dirs.end(), [](const std::string& d) {
    return std::regex_match(d, std::regex(R"(runs/kim2023-scenario1-seed3-set[0-9a-f]{8})"));
  }));
  // The same overrides give the same directory (a rerun replaces it).
  const auto again = run_here("run kim2023/scenario1 --seed 3 --set time.max_steps=4");
  EXPECT_NE(again.output.find("wrote runs/kim2023-scenario1-seed3-time.max_steps=4/trajectory.csv"), std::string::npos)
      << again.output;
  const auto mc = run_here("mc kim2023/scenario1 --runs 1 --set time.max_steps=4");
  EXPECT_NE(mc.output.find("wrote runs/kim2023-scenario1-mc-time.max_steps=4/mc_summary.json"), std::string::npos)
      << mc.output;
}

TEST(CliOneLine, EveryKeyOfARunLineAndEveryMcColumnAppearsOnce) {
  // One shipped scenario per method, the rest of the shipped set too (5 steps each).
  const auto list = run_cli("list");
  std::vector<std::string> names;
  const std::regex entry(R"(\n  ((?:baselines|cheng2020|kim2023|faults)/\S+))");
  for (std::sregex_iterator it(list.output.begin(), list.output.end(), entry), end; it != end; ++it)
    names.push_back((*it)[1]);
  ASSERT_GE(names.size(), 15u) << list.output;
  const fs::path out = fresh_dir("cli_one_line");
  for (const std::string& name : names) {
    const auto r = run_cli("run " + name + " --out " + (out / "run").string() + kQuick);
    ASSERT_EQ(r.exit_code, 0) << name << ": " << r.output;
    const std::string line = first_line(r.output);
    std::set<std::string> seen;
    for (const std::string& k : line_keys(line)) EXPECT_TRUE(seen.insert(k).second) << name << ": " << k << " twice in " << line;
    EXPECT_FALSE(std::regex_search(line, std::regex(R"(\b1 [a-z]+s\b)"))) << line;
    const auto mc = run_cli("mc " + name + " --runs 1 --out " + (out / "mc").string() + kQuick);
    ASSERT_EQ(mc.exit_code, 0) << name << ": " << mc.output;
    // Column names are separated by 2+ spaces in the header ("95% CI" is one column).
    const std::string header = first_line(mc.output);
    std::set<std::string> columns;
    const std::regex column(R"(\S+(?: \S+)*)");
    for (std::sregex_iterator it(header.begin(), header.end(), column), end; it != end; ++it)
      EXPECT_TRUE(columns.insert(it->str()).second) << name << ": column " << it->str() << " twice in " << header;
  }
}

TEST(CliOneLine, KimsGatheredAndLeaderGatheringSharesAreNamedApart) {
  const fs::path out = fresh_dir("cli_gathered");
  const auto r = run_cli("run kim2023/scenario1 --out " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::smatch g, l;
  const std::string line = first_line(r.output);
  ASSERT_TRUE(std::regex_search(line, g, std::regex(R"(  gathered=(\d+)%)"))) << line;
  ASSERT_TRUE(std::regex_search(line, l, std::regex(R"(  leader_gathering=(\d+)%)"))) << line;
  // eq. (2) holds, or the leader runs Algorithm 2: nearly complements, and neither is 0 here.
  EXPECT_GT(std::stoi(l[1]), 0) << line;
  EXPECT_LE(std::abs(std::stoi(g[1]) + std::stoi(l[1]) - 100), 5) << line;
}

TEST(CliOneLine, CountsAreSingularForOne) {
  auto r = run_cli("validate kim2023/scenario1 --set 'world.obstacles=[{sphere: {center: [75, 75, 75], radius: 25}}]'");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find(", 1 obstacle,"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("1 obstacles"), std::string::npos) << r.output;
  r = run_cli("validate kim2023/scenario1 --set time.max_steps=1");
  EXPECT_NE(r.output.find(" robots, 3 obstacles, dt "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("max 1 step)"), std::string::npos) << r.output;
}

TEST(CliRunView, RunViewWritesTheReplayAfterTheRun) {
  const fs::path out = fresh_dir("cli_run_view");
  const auto r = run_cli("run kim2023/scenario2 --out " + out.string() + " --view" + kQuick);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  ASSERT_TRUE(fs::exists(out / "replay.html")) << r.output;
  const std::string html = flocksim::test_util::read_file((out / "replay.html").string());
  EXPECT_NE(html.find("<html"), std::string::npos);
  EXPECT_NE(html.find("kim2023-scenario2"), std::string::npos);  // this run's, not another's
}

// The progress line (apps/flocksim/progress.hpp): on a terminal (script(1) gives
// the run one) it shows the steps done; into a pipe, or with --quiet, nothing.
// FLOCKSIM_PROGRESS_AFTER=0 draws it from the first step, so no run has to last.
TEST(CliProgress, OnATerminalOnlyAndNeverWithQuiet) {
  if (run_command("command -v script >/dev/null").exit_code != 0) GTEST_SKIP() << "needs script(1) (util-linux)";
  const fs::path out = fresh_dir("cli_progress");
  const std::string run = std::string("FLOCKSIM_PROGRESS_AFTER=0 \"") + FLOCKSIM_CLI + "\" run " + FLOCKSIM_SOURCE_DIR +
                          "/scenarios/kim2023/scenario1.yaml --set time.max_steps=40 --out " + out.string();
  const auto on_tty = run_command("script -qec '" + run + "' /dev/null");
  ASSERT_EQ(on_tty.exit_code, 0) << on_tty.output;
  EXPECT_NE(on_tty.output.find("\r\033[Krun "), std::string::npos) << on_tty.output;
  EXPECT_NE(on_tty.output.find("/40 steps"), std::string::npos) << on_tty.output;
  EXPECT_NE(on_tty.output.find("steps/s"), std::string::npos) << on_tty.output;
  const auto quiet = run_command("script -qec '" + run + " --quiet' /dev/null");
  ASSERT_EQ(quiet.exit_code, 0) << quiet.output;
  EXPECT_EQ(quiet.output.find("steps/s"), std::string::npos) << quiet.output;
  const auto piped = run_command(run);
  ASSERT_EQ(piped.exit_code, 0) << piped.output;
  EXPECT_EQ(piped.output.find('\r'), std::string::npos) << piped.output;
  EXPECT_NE(piped.output.find("wrote "), std::string::npos) << piped.output;  // the results themselves
}
