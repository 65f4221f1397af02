#include <gtest/gtest.h>

#include <fmt/format.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>

#include "test_helpers.hpp"

namespace fs = std::filesystem;
using flocksim::test_util::run_cli;

namespace {

const std::string kScenario2 = flocksim::test_util::source_path("scenarios/kim2023/scenario2.yaml");

// The key a bad file's error message must name, from its "# expect: KEY" line.
std::string expected_key(const fs::path& file) {
  const std::string text = flocksim::test_util::read_file(file.string());
  std::smatch m;
  if (std::regex_search(text, m, std::regex("# expect: *([^\\n]+)"))) return m[1];
  return {};
}

std::vector<fs::path> bad_files() {
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(flocksim::test_util::data_path("bad")))
    if (e.path().extension() == ".yaml") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  return files;
}

}  // namespace

TEST(Cli, HelpOnEverySubcommand) {
  // Every subcommand the CLI's source defines (hidden ones too), so a new one is
  // covered without editing this list.
  const std::string main_cpp = flocksim::test_util::read_file(flocksim::test_util::source_path("apps/flocksim/main.cpp"));
  const std::regex defined(R"re(add_subcommand\(\s*"([a-z-]+)")re");
  std::vector<std::string> subs;
  for (auto it = std::sregex_iterator(main_cpp.begin(), main_cpp.end(), defined); it != std::sregex_iterator(); ++it)
    subs.push_back((*it)[1]);
  for (const char* known : {"run", "mc", "compare", "sweep", "tune", "plot", "view", "validate", "list", "docs-tables"})
    EXPECT_NE(std::find(subs.begin(), subs.end(), known), subs.end()) << known << " not found in main.cpp";
  subs.insert(subs.begin(), "");
  for (const std::string& sub : subs) {
    const auto r = run_cli(sub + " --help");
    EXPECT_EQ(r.exit_code, 0) << sub;
    EXPECT_NE(r.output.find("Usage"), std::string::npos) << sub << ": " << r.output;
    if (!sub.empty()) {
      EXPECT_NE(r.output.find(sub), std::string::npos) << "the help of '" << sub << "' is its own: " << r.output;
    }
  }
}

TEST(Cli, ListShowsControllersAndShippedScenarios) {
  const auto r = run_cli("list");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.output.find("leader_flocking"), std::string::npos);
  for (int i = 1; i <= 4; ++i)
    EXPECT_NE(r.output.find("kim2023/scenario" + std::to_string(i)), std::string::npos) << r.output;
}

TEST(Cli, ListPathsNamesEachDataPathAndHowItWasFound) {
  for (const char* env : {"FLOCKSIM_SCENARIO_DIR", "FLOCKSIM_PYTHON_DIR", "FLOCKSIM_VIEWER_JS"})
    if (std::getenv(env)) GTEST_SKIP() << env << " is set";
  // A build tree has no ../share/flocksim beside its executable: the source tree is used.
  const auto r = run_cli("list --paths");
  EXPECT_EQ(r.exit_code, 0);
  const std::string src = FLOCKSIM_SOURCE_DIR;
  EXPECT_NE(r.output.find("scenarios   " + src + "/scenarios  (build tree)"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("python      " + src + "/python  (build tree)"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("viewer      " + src + "/viewer/dist/viewer.js  (build tree)"), std::string::npos)
      << r.output;
  // An environment variable wins, even over an installed path.
  ::setenv("FLOCKSIM_PYTHON_DIR", "/elsewhere/python", 1);
  const auto e = run_cli("list --paths");
  ::unsetenv("FLOCKSIM_PYTHON_DIR");
  EXPECT_NE(e.output.find("python      /elsewhere/python  (env FLOCKSIM_PYTHON_DIR)"), std::string::npos) << e.output;
}

TEST(Cli, ListParamsPrintsOneDefaultColumnPerModeOrSuggestsAMethod) {
  auto r = run_cli("list --params sa_flocking");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("flocksim   paper"), std::string::npos) << r.output;  // the default columns
  EXPECT_TRUE(std::regex_search(r.output, std::regex("\\nk_w +number +1/s +0\\.5 +1 +> 0 +heading gain"))) << r.output;
  r = run_cli("list --params leader_flocking --markdown");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(r.output.rfind("| key | type | unit | default (`flocksim`) | default (`paper`) | range | doc |", 0), 0u) << r.output;
  r = run_cli("list --params");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("sa_flocking"), std::string::npos) << r.output;
  r = run_cli("list --params leader_flockng");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("did you mean 'leader_flocking'?"), std::string::npos) << r.output;
}

TEST(Cli, ValidateAcceptsEveryShippedScenario) {
  std::vector<fs::path> files;
  for (const auto& e : fs::recursive_directory_iterator(flocksim::test_util::source_path("scenarios")))
    if (e.path().extension() == ".yaml") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  // 28 shipped today: a moved or emptied scenarios/ must fail, not pass empty.
  ASSERT_GE(files.size(), 28u);
  for (const fs::path& file : files) {
    const auto r = run_cli("validate " + file.string());
    EXPECT_EQ(r.exit_code, 0) << file << "\n" << r.output;
    EXPECT_NE(r.output.find("OK"), std::string::npos) << file << "\n" << r.output;
  }
}

TEST(Cli, UnknownSubcommandOrOptionIsExitTwo) {
  EXPECT_EQ(run_cli("frobnicate").exit_code, 2);
  EXPECT_EQ(run_cli("run " + kScenario2 + " --no-such-option").exit_code, 2);
  EXPECT_EQ(run_cli("mc " + kScenario2).exit_code, 2);  // --runs is required
  EXPECT_EQ(run_cli("run /no/such/file.yaml").exit_code, 2);
}

TEST(Cli, EveryBadInputGivesExitTwoNamingTheKeyAndLeavesNoResult) {
  const auto files = bad_files();
  ASSERT_GE(files.size(), 23u);  // tests/data/bad/*.yaml today: a lost fixture fails
  for (const auto& file : files) {
    const std::string key = expected_key(file);
    ASSERT_FALSE(key.empty()) << file << " has no '# expect:' line";
    const auto v = run_cli("validate " + file.string());
    EXPECT_EQ(v.exit_code, 2) << file << "\n" << v.output;
    EXPECT_NE(v.output.find(key), std::string::npos) << file << ": expected '" << key << "' in:\n" << v.output;
    EXPECT_NE(v.output.find(file.filename().string() + ":"), std::string::npos) << v.output;

    const auto out = flocksim::test_util::fresh_dir("bad_" + file.stem().string());
    const auto r = run_cli("run " + file.string() + " --out " + out.string());
    EXPECT_EQ(r.exit_code, 2) << file << "\n" << r.output;
    EXPECT_NE(r.output.find(key), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(out / "summary.json")) << file;
    EXPECT_FALSE(fs::exists(out / "trajectory.csv")) << file;
  }
}

TEST(Cli, RunWritesTrajectoryAndSummaryWithTheDocumentedFields) {
  const auto out = flocksim::test_util::fresh_dir("cli_run");
  const auto r = run_cli("run " + kScenario2 + " --seed 4 --out " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  ASSERT_TRUE(fs::exists(out / "trajectory.csv"));
  ASSERT_TRUE(fs::exists(out / "summary.json"));
  ASSERT_TRUE(fs::exists(out / "scenario.yaml"));
  ASSERT_TRUE(fs::exists(out / "model.json"));
  ASSERT_TRUE(fs::exists(out / "metrics.csv"));  // the swarm metrics of every run (docs/metrics.md#in-runs)
  EXPECT_EQ(flocksim::test_util::read_file((out / "scenario.yaml").string()),
            flocksim::test_util::read_file(kScenario2));  // a verbatim copy of the input
  for (const auto& e : fs::directory_iterator(out)) {
    const auto name = e.path().filename();
    EXPECT_TRUE(name == "trajectory.csv" || name == "summary.json" || name == "scenario.yaml" ||
                name == "model.json" || name == "metrics.csv" || name == "figures")
        << e.path();
  }
  const auto j = nlohmann::json::parse(flocksim::test_util::read_file((out / "summary.json").string()));
  for (const char* key : {"scenario", "seed", "success", "collisions", "steps", "time_to_goal_s", "min_clearance_m",
                          "gathered_fraction", "wall_time_s"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["seed"].get<std::uint64_t>(), 4u);
  EXPECT_TRUE(j["success"].get<bool>());
  EXPECT_EQ(j["collisions"].get<int>(), 0);
  const std::string csv = flocksim::test_util::read_file((out / "trajectory.csv").string());
  EXPECT_EQ(csv.rfind("step,time,robot,leader,x,y,z,", 0), 0u);
  EXPECT_NE(csv.find(",gathering,"), std::string::npos);
}

TEST(Cli, McSummaryRecordsTheSetOverrides) {
  const auto out = flocksim::test_util::fresh_dir("cli_mc_set");
  const auto r = run_cli("mc " + kScenario2 + " --set time.max_steps=200 --set swarm.count=6 --runs 2 --out " +
                         out.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto j = nlohmann::json::parse(flocksim::test_util::read_file((out / "mc_summary.json").string()));
  EXPECT_EQ(j["overrides"], nlohmann::json::array({"time.max_steps=200", "swarm.count=6"}));
}

TEST(Cli, McSummaryIsIndependentOfThreadsAndRunSeedsReproduce) {
  const auto out1 = flocksim::test_util::fresh_dir("cli_mc1");
  const auto out2 = flocksim::test_util::fresh_dir("cli_mc2");
  ASSERT_EQ(run_cli("mc " + kScenario2 + " --runs 6 --seed 9 --threads 1 --out " + out1.string()).exit_code, 0);
  ASSERT_EQ(run_cli("mc " + kScenario2 + " --runs 6 --seed 9 --threads 2 --out " + out2.string()).exit_code, 0);
  auto a = nlohmann::json::parse(flocksim::test_util::read_file((out1 / "mc_summary.json").string()));
  auto b = nlohmann::json::parse(flocksim::test_util::read_file((out2 / "mc_summary.json").string()));
  for (const char* key : {"runs", "successes", "success_rate", "success_ci95", "time_to_goal_s", "min_clearance_m",
                          "wall_time_s", "per_run"})
    EXPECT_TRUE(a.contains(key)) << key;
  ASSERT_EQ(a["per_run"].size(), 6u);
  for (auto* j : {&a, &b}) {
    (*j).erase("wall_time_s");
    (*j).erase("threads");
    for (auto& run : (*j)["per_run"]) run.erase("wall_time_s");
  }
  EXPECT_EQ(a, b);

  // A per-run seed given to `run` reproduces that run exactly.
  const auto seed = a["per_run"][2]["seed"].get<std::uint64_t>();
  const auto out3 = flocksim::test_util::fresh_dir("cli_mc_rerun");
  ASSERT_EQ(run_cli("run " + kScenario2 + " --seed " + std::to_string(seed) + " --out " + out3.string()).exit_code, 0);
  auto single = nlohmann::json::parse(flocksim::test_util::read_file((out3 / "summary.json").string()));
  single.erase("wall_time_s");
  EXPECT_EQ(single, a["per_run"][2]);
}

TEST(Cli, StalledRunsAreNamedOnTheRunLineAndCountedByMc) {
  // Scenario 1 with D in a sphere's vertical shadow: the paper's circling rule
  // livelocks, and the stall test ends the run (docs/method-b.md).
  const std::string shadow = flocksim::test_util::source_path("scenarios/kim2023/scenario1.yaml") +
                             " --set 'world.obstacles[0].sphere.center=[200,200,150]'"
                             " --set leader_flocking.circling_plane=paper --set mission.stall_timeout=300";
  const auto out = flocksim::test_util::fresh_dir("cli_stalled");
  const auto r = run_cli("run " + shadow + " --seed 1 --out " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("FAILURE  end=stalled"), std::string::npos) << r.output;
  const auto summary = nlohmann::json::parse(flocksim::test_util::read_file((out / "summary.json").string()));
  EXPECT_EQ(summary["end_reason"], "stalled");
  EXPECT_LT(summary["steps"].get<int>(), 1500);

  const auto mc_out = flocksim::test_util::fresh_dir("cli_stalled_mc");
  const auto m = run_cli("mc " + shadow + " --runs 3 --out " + mc_out.string());
  ASSERT_EQ(m.exit_code, 0) << m.output;
  EXPECT_NE(m.output.find("end reasons: stalled 3"), std::string::npos) << m.output;
  const auto mc = nlohmann::json::parse(flocksim::test_util::read_file((mc_out / "mc_summary.json").string()));
  EXPECT_EQ(mc["end_reasons"], nlohmann::json({{"stalled", 3}}));
}

TEST(Cli, ViewWritesASelfContainedReplayOrExitsTwo) {
  const auto out = flocksim::test_util::fresh_dir("cli_view");
  ASSERT_EQ(run_cli("run " + kScenario2 + " --out " + out.string()).exit_code, 0);
  const auto r = run_cli("view " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string html = flocksim::test_util::read_file((out / "replay.html").string());
  EXPECT_GT(html.size(), 100000u);  // the viewer bundle is inlined
  EXPECT_NE(html.find("FLOCKSIM_DATA"), std::string::npos);
  EXPECT_EQ(html.find("<script src="), std::string::npos);  // nothing fetched
  const auto empty = flocksim::test_util::fresh_dir("cli_view_empty");
  const auto bad = run_cli("view " + empty.string());
  EXPECT_EQ(bad.exit_code, 2) << bad.output;
  EXPECT_NE(bad.output.find(empty.string()), std::string::npos) << bad.output;
}

TEST(Cli, SetOverridesAKeyAndTheRunDirKeepsTheEffectiveScenario) {
  const auto out = flocksim::test_util::fresh_dir("cli_set_run");
  const auto r = run_cli("run " + kScenario2 + " --set swarm.count=7 --set 'mission.goal=[150, 150, 100]' --seed 4 --out " +
                         out.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string copy = flocksim::test_util::read_file((out / "scenario.yaml").string());
  EXPECT_EQ(copy.rfind("# The scenario " + kScenario2 + " with these overrides applied, in order:\n"
                       "#   --set swarm.count=7\n"
                       "#   --set mission.goal=[150, 150, 100]\n",
                       0),
            0u)
      << copy;
  const auto summary = nlohmann::json::parse(flocksim::test_util::read_file((out / "summary.json").string()));
  const std::string csv = flocksim::test_util::read_file((out / "trajectory.csv").string());
  EXPECT_NE(csv.find("\n0,0.000,6,1,"), std::string::npos) << "robot 6 is the leader of 7";

  // The copy alone repeats the run exactly.
  const auto again = flocksim::test_util::fresh_dir("cli_set_rerun");
  ASSERT_EQ(run_cli("run " + (out / "scenario.yaml").string() + " --seed 4 --out " + again.string()).exit_code, 0);
  auto a = summary, b = nlohmann::json::parse(flocksim::test_util::read_file((again / "summary.json").string()));
  a.erase("wall_time_s");
  b.erase("wall_time_s");
  EXPECT_EQ(a, b);
  EXPECT_EQ(flocksim::test_util::read_file((again / "trajectory.csv").string()), csv);
}

TEST(Cli, SetErrorsNameTheOverrideAndAreExitTwo) {
  const auto bad = run_cli("validate " + kScenario2 + " --set swarm.count=abc");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.output.find("error: --set swarm.count: expected an integer, got 'abc'"), std::string::npos)
      << bad.output;
  const auto unknown = run_cli("validate " + kScenario2 + " --set leader_flocking.etta=0.5");
  EXPECT_EQ(unknown.exit_code, 2);
  EXPECT_NE(unknown.output.find("--set leader_flocking.etta: unknown key 'etta' (did you mean 'eta'?)"),
            std::string::npos)
      << unknown.output;
  for (const char* malformed : {"nokey", "=5"}) {
    const auto r = run_cli("validate " + kScenario2 + " --set " + malformed);
    EXPECT_EQ(r.exit_code, 2) << malformed;
    EXPECT_NE(r.output.find("expected KEY=VALUE"), std::string::npos) << r.output;
  }
  const auto out = flocksim::test_util::fresh_dir("cli_set_bad_run");
  const auto run = run_cli("run " + kScenario2 + " --set comms.loss_probability=2 --out " + out.string());
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_FALSE(fs::exists(out / "summary.json"));
  const auto ok = run_cli("validate " + kScenario2 + " --set swarm.count=7");
  EXPECT_EQ(ok.exit_code, 0) << ok.output;
  EXPECT_NE(ok.output.find("7 robots"), std::string::npos) << ok.output;
}

TEST(Cli, McAppliesSet) {
  // Five steps cannot reach a goal 346 m away: every run fails with the override.
  const auto plain = flocksim::test_util::fresh_dir("cli_set_mc_plain");
  const auto capped = flocksim::test_util::fresh_dir("cli_set_mc_capped");
  ASSERT_EQ(run_cli("mc " + kScenario2 + " --runs 3 --out " + plain.string()).exit_code, 0);
  ASSERT_EQ(run_cli("mc " + kScenario2 + " --runs 3 --set time.max_steps=5 --out " + capped.string()).exit_code, 0);
  const auto a = nlohmann::json::parse(flocksim::test_util::read_file((plain / "mc_summary.json").string()));
  const auto b = nlohmann::json::parse(flocksim::test_util::read_file((capped / "mc_summary.json").string()));
  EXPECT_GT(a["successes"].get<int>(), 0);
  EXPECT_EQ(b["successes"].get<int>(), 0);
  for (const auto& r : b["per_run"]) EXPECT_EQ(r["steps"].get<int>(), 5);
}

// --- outcomes: the one-line outputs, contacts, step 0 ------------------------

namespace {

const std::string kMobilesim = flocksim::test_util::source_path("scenarios/cheng2020/mobilesim.yaml");
// Robots 3 and 4 start 0.2 m apart (bodies of 0.165 m overlap): a contact at
// step 0, whatever the controller then does.
const std::string kMobilesimTouching = "--set 'swarm.deployment.positions=[[0,2],[0,1],[0,0],[0,-1],[0,-1.2]]'";
const std::string kScenario2Touching =
    "--set 'swarm.deployment={positions: [[0,0,0],[0.1,0,0],[3,0,0],[0,3,0],[3,3,0]]}'";

std::string first_line(const std::string& text) { return text.substr(0, text.find('\n')); }

}  // namespace

TEST(CliOutcomes, MethodAFailsByRobotContactAndSaysSo) {
  const auto out = flocksim::test_util::fresh_dir("cli_a_contact");
  const auto r = run_cli("run " + kMobilesim + " " + kMobilesimTouching + " --out " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string line = first_line(r.output);
  EXPECT_NE(line.find("FAILURE"), std::string::npos) << line;
  EXPECT_NE(line.find("end=robot_contact"), std::string::npos) << line;
  EXPECT_NE(line.find("robot_contacts=1"), std::string::npos) << line;
  EXPECT_NE(line.find("min_interrobot=0.200 m"), std::string::npos) << line;
  // Only Method A's figures: no goal, no gathering (eq. (2) is Method B's).
  EXPECT_EQ(line.find("gathered"), std::string::npos) << line;
  EXPECT_EQ(line.find("time_to_goal"), std::string::npos) << line;
  const auto j = nlohmann::json::parse(flocksim::test_util::read_file((out / "summary.json").string()));
  EXPECT_FALSE(j["success"].get<bool>());
  EXPECT_EQ(j["end_reason"], "robot_contact");
  EXPECT_EQ(j["robot_contacts"].get<int>(), 1);
  EXPECT_EQ(j["first_robot_contact_time_s"].get<double>(), 0.0);
  EXPECT_NEAR(j["min_interrobot_m"].get<double>(), 0.2, 1e-12);
}

TEST(CliOutcomes, MethodBCountsRobotContactsWithoutFailing) {
  const auto out = flocksim::test_util::fresh_dir("cli_b_contact");
  const auto r = run_cli("run " + kScenario2 + " " + kScenario2Touching + " --out " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string line = first_line(r.output);
  EXPECT_NE(line.find("SUCCESS"), std::string::npos) << line;  // Kim's rule has no robot contact
  EXPECT_NE(line.find("end=goal"), std::string::npos) << line;
  EXPECT_NE(line.find("time_to_goal="), std::string::npos) << line;
  EXPECT_NE(line.find("gathered="), std::string::npos) << line;
  EXPECT_NE(line.find("min_interrobot=0.100 m"), std::string::npos) << line;
  const auto j = nlohmann::json::parse(flocksim::test_util::read_file((out / "summary.json").string()));
  EXPECT_TRUE(j["success"].get<bool>());
  EXPECT_GE(j["robot_contacts"].get<int>(), 1);
  EXPECT_NE(line.find(fmt::format("robot_contacts={}", j["robot_contacts"].get<int>())), std::string::npos) << line;
  EXPECT_EQ(j["first_robot_contact_time_s"].get<double>(), 0.0);
}

TEST(CliOutcomes, UnboundedFiguresPrintNoneNotInf) {
  const auto out = flocksim::test_util::fresh_dir("cli_none");
  const auto r = run_cli("run " + kMobilesim + " --set 'world.obstacles=[]' --set time.max_steps=4 --out " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string line = first_line(r.output);
  EXPECT_NE(line.find("min_clearance=none"), std::string::npos) << line;
  EXPECT_EQ(line.find("inf"), std::string::npos) << line;
  const auto m = run_cli("mc " + kMobilesim + " --set 'world.obstacles=[]' --set time.max_steps=4 --runs 2 --out " +
                         out.string());
  ASSERT_EQ(m.exit_code, 0) << m.output;
  EXPECT_EQ(m.output.find("inf"), std::string::npos) << m.output;
  EXPECT_EQ(m.output.find("gathered"), std::string::npos) << m.output;
  EXPECT_NE(m.output.find("none"), std::string::npos) << m.output;
}

TEST(CliOutcomes, McSummaryAggregatesContactsAndEndReasons) {
  const auto out = flocksim::test_util::fresh_dir("cli_mc_contacts");
  const auto r = run_cli("mc " + kScenario2 + " " + kScenario2Touching + " --runs 3 --threads 2 --out " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("3/3 runs"), std::string::npos) << r.output;  // every run starts touching
  const auto j = nlohmann::json::parse(flocksim::test_util::read_file((out / "mc_summary.json").string()));
  int total = 0, with_contact = 0, reasons = 0;
  double closest = 1e300;
  for (const auto& run : j["per_run"]) {
    total += run["robot_contacts"].get<int>();
    with_contact += run["robot_contacts"].get<int>() > 0;
    closest = std::min(closest, run["min_interrobot_m"].get<double>());
  }
  EXPECT_EQ(j["robot_contacts"]["total"].get<int>(), total);
  EXPECT_DOUBLE_EQ(j["robot_contacts"]["mean"].get<double>(), total / 3.0);
  EXPECT_EQ(j["robot_contacts"]["runs_with_contact"].get<int>(), with_contact);
  EXPECT_EQ(with_contact, 3);
  EXPECT_DOUBLE_EQ(j["min_interrobot_m"]["min"].get<double>(), closest);
  EXPECT_EQ(j["runs_with_collision"].get<int>(), 0);
  for (const auto& [reason, count] : j["end_reasons"].items()) reasons += count.get<int>();
  EXPECT_EQ(reasons, 3);
  EXPECT_EQ(j["end_reasons"]["goal"].get<int>(), j["successes"].get<int>());
}

TEST(CliOutcomes, ListSaysWhatSuccessMeansForEachController) {
  const auto r = run_cli("list");
  ASSERT_EQ(r.exit_code, 0);
  const auto b = r.output.find("leader_flocking"), a = r.output.find("sa_flocking");
  ASSERT_NE(b, std::string::npos);
  ASSERT_NE(a, std::string::npos);
  EXPECT_NE(r.output.find("success:", b), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("success:", a), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("no robot-robot contact", a), std::string::npos) << r.output;
}

TEST(CliOutcomes, TrajectoryStepZeroLogsTheInitialPotentials) {
  const auto out = flocksim::test_util::fresh_dir("cli_step0");
  ASSERT_EQ(run_cli("run " + kMobilesim + " --set time.max_steps=2 --out " + out.string()).exit_code, 0);
  const auto j = nlohmann::json::parse(flocksim::test_util::read_file((out / "summary.json").string()));
  std::istringstream csv(flocksim::test_util::read_file((out / "trajectory.csv").string()));
  std::string header;
  std::getline(csv, header);
  ASSERT_EQ(header.substr(header.rfind(",V_alpha,")), ",V_alpha,V_beta,target_x,target_y,neighbours");
  for (int i = 0; i < 5; ++i) {
    std::string row;
    ASSERT_TRUE(std::getline(csv, row));
    std::vector<std::string> cells;
    std::istringstream fields(row);
    for (std::string c; std::getline(fields, c, ',');) cells.push_back(c);
    ASSERT_EQ(cells.size(), 18u) << row;
    EXPECT_EQ(cells[0], "0") << row;
    const double logged = std::stod(cells[13]), expected = j["initial_V_alpha"][i].get<double>();
    EXPECT_NEAR(logged, expected, 1e-5 * expected) << row;  // %g: six significant digits
    EXPECT_EQ(cells[17], "4") << row;  // every other robot sensed
  }
}

// --- bad input that used to get through -----------------------------------

TEST(CliBadInput, OutNamingARegularFileIsExitTwoAndLeavesTheFileUntouched) {
  const auto dir = flocksim::test_util::fresh_dir("cli_out_file");
  const fs::path file = dir / "taken";
  const std::string content = "do not touch\n";
  {
    std::ofstream(file) << content;
  }
  const std::vector<std::string> commands = {
      "run " + kScenario2, "mc " + kScenario2 + " --runs 2", "sweep " + kScenario2 + " --param swarm.count=3,4 --runs 1"};
  for (const std::string& target : {file.string(), (file / "sub").string()}) {
    for (const auto& c : commands) {
      const auto r = run_cli(c + " --out " + target);
      EXPECT_EQ(r.exit_code, 2) << c << "\n" << r.output;
      EXPECT_NE(r.output.find("error: --out " + target + ": "), std::string::npos) << r.output;
      EXPECT_NE(r.output.find("is not a directory"), std::string::npos) << r.output;
      EXPECT_EQ(r.output.find("filesystem error"), std::string::npos) << r.output;
      EXPECT_EQ(flocksim::test_util::read_file(file.string()), content) << c;
    }
  }
  for (const auto& e : fs::directory_iterator(dir)) EXPECT_EQ(e.path(), file) << "left behind: " << e.path();

  // plot writes into RUN_DIR/figures; view's --out is a file, not a directory.
  const auto run_dir = flocksim::test_util::fresh_dir("cli_out_plot");
  ASSERT_EQ(run_cli("run " + kScenario2 + " --out " + run_dir.string()).exit_code, 0);
  {
    std::ofstream(run_dir / "figures") << content;
  }
  const auto p = run_cli("plot " + run_dir.string());
  EXPECT_EQ(p.exit_code, 2) << p.output;
  EXPECT_NE(p.output.find("is not a directory"), std::string::npos) << p.output;
  EXPECT_EQ(flocksim::test_util::read_file((run_dir / "figures").string()), content);
  const auto v = run_cli("view " + run_dir.string() + " --out " + dir.string());
  EXPECT_EQ(v.exit_code, 2) << v.output;
  EXPECT_NE(v.output.find("is a directory"), std::string::npos) << v.output;
  const auto f = run_cli("view " + file.string());
  EXPECT_EQ(f.exit_code, 2) << f.output;
  EXPECT_EQ(flocksim::test_util::read_file(file.string()), content);
}

TEST(CliBadInput, DirectoryEmptyAndBinaryScenariosAreNamedAndEscaped) {
  const auto dir = flocksim::test_util::fresh_dir("cli_bad_files");
  const auto d = run_cli("validate " + dir.string());
  EXPECT_EQ(d.exit_code, 2);
  EXPECT_NE(d.output.find(dir.string() + ": is a directory"), std::string::npos) << d.output;

  const fs::path empty = dir / "empty.yaml";
  std::ofstream(empty).close();
  const auto e = run_cli("run " + empty.string() + " --out " + (dir / "out").string());
  EXPECT_EQ(e.exit_code, 2);
  EXPECT_NE(e.output.find("empty.yaml: the file is empty"), std::string::npos) << e.output;
  EXPECT_FALSE(fs::exists(dir / "out"));

  const fs::path nul = dir / "nul.yaml";
  std::ofstream(nul, std::ios::binary) << std::string("name: x\nseed: 1\x00\x01", 17);
  const auto n = run_cli("validate " + nul.string());
  EXPECT_EQ(n.exit_code, 2);
  EXPECT_NE(n.output.find("nul.yaml:2:8: not a text file"), std::string::npos) << n.output;

  // No NUL, but control bytes and bytes that are not UTF-8, in a value the
  // loader quotes back: they come out as \xNN; valid UTF-8 stays as it is.
  const fs::path raw = dir / "raw.yaml";
  std::ofstream(raw, std::ios::binary) << "controller: \"a\x01\x1b\"\n\xff\xfe: 1\ndescription: caf\xc3\xa9\n";
  const auto b = run_cli("validate " + raw.string());
  EXPECT_EQ(b.exit_code, 2);
  EXPECT_NE(b.output.find("\\xff\\xfe"), std::string::npos) << b.output;
  EXPECT_NE(b.output.find("a\\x01\\x1b"), std::string::npos) << b.output;
  for (const unsigned char c : b.output) {
    EXPECT_TRUE(c == '\n' || (c >= 0x20 && c != 0x7f)) << "raw byte " << int(c) << " in:\n" << b.output;
    EXPECT_TRUE(c != 0xff && c != 0xfe) << b.output;
  }
}
