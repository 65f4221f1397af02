#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <regex>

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
  for (const char* sub : {"", "run", "mc", "sweep", "plot", "view", "validate", "list"}) {
    const auto r = run_cli(std::string(sub) + " --help");
    EXPECT_EQ(r.exit_code, 0) << sub;
    EXPECT_NE(r.output.find("Usage"), std::string::npos) << sub << ": " << r.output;
  }
}

TEST(Cli, ListShowsControllersAndShippedScenarios) {
  const auto r = run_cli("list");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.output.find("leader_flocking"), std::string::npos);
  for (int i = 1; i <= 4; ++i)
    EXPECT_NE(r.output.find("kim2023/scenario" + std::to_string(i)), std::string::npos) << r.output;
}

TEST(Cli, ValidateAcceptsEveryShippedScenario) {
  for (int i = 1; i <= 4; ++i) {
    const auto r = run_cli("validate " + flocksim::test_util::source_path("scenarios/kim2023/scenario" +
                                                                        std::to_string(i) + ".yaml"));
    EXPECT_EQ(r.exit_code, 0) << r.output;
    EXPECT_NE(r.output.find("OK"), std::string::npos);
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
  ASSERT_GE(files.size(), 10u);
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
  EXPECT_EQ(flocksim::test_util::read_file((out / "scenario.yaml").string()),
            flocksim::test_util::read_file(kScenario2));  // a verbatim copy of the input
  for (const auto& e : fs::directory_iterator(out)) {
    const auto name = e.path().filename();
    EXPECT_TRUE(name == "trajectory.csv" || name == "summary.json" || name == "scenario.yaml" || name == "figures")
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
