// flocksim compare: methods put on one world (docs/comparison.md), the compare:
// section, and the leaderless goal test of the engine. Uses the test plug-in
// method straight_line (tests/extra_method/) and its CLI, flocksim-extra.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "extra_method/straight_line.hpp"
#include "flocksim/batch.hpp"
#include "flocksim/compare.hpp"
#include "flocksim/registry.hpp"
#include "flocksim/scenario.hpp"
#include "test_helpers.hpp"

namespace {

using namespace flocksim;
using ::testing::HasSubstr;

const bool kRegistered = (flocksim_test::register_straight_line(), true);

// Three robots 3 m apart flying +y at 0.5 m/s: their centroid starts at (3, 0, 0).
std::string straight_world(const std::string& mission, const std::string& extra = "") {
  return "name: straight-world\n"
         "controller: straight_line\n"
         "time: {dt: 1.0, max_steps: 40}\n"
         "swarm:\n"
         "  count: 3\n"
         "  process_noise_sigma: 0.0\n"
         "  deployment:\n"
         "    positions: [[0, 0, 1], [3, 0, 1], [6, 0, 1]]\n"
         "straight_line: {speed: 0.5, heading_deg: 90}\n" +
         mission + extra;
}

TEST(LeaderlessGoal, TheCentroidOfTheEnabledRobotsReachesTheGoal) {
  ASSERT_TRUE(kRegistered);
  const Scenario s = load_scenario_text(straight_world("mission: {goal: [3, 5, 1], goal_tolerance: 0.6}\n"));
  const RunSummary r = run_once(s, 1);
  EXPECT_EQ(r.end_reason, "goal");
  EXPECT_TRUE(r.success);
  // The centroid moves 0.5 m per step from (3, 0, 1): within 0.6 m of (3, 5, 1) first at t = 9 s (4.5 m).
  ASSERT_TRUE(r.time_to_goal.has_value());
  EXPECT_DOUBLE_EQ(*r.time_to_goal, 9.0);
}

TEST(LeaderlessGoal, ACentroidThatMakesNoProgressStalls) {
  // Flying away from the goal: the best distance never shrinks, so the stall timeout ends the run.
  const Scenario s =
      load_scenario_text(straight_world("mission: {goal: [3, -5, 1], goal_tolerance: 0.6, stall_timeout: 5}\n"));
  const RunSummary r = run_once(s, 1);
  EXPECT_EQ(r.end_reason, "stalled");
  EXPECT_FALSE(r.success);
  EXPECT_EQ(r.steps, 5);
}

TEST(LeaderlessGoal, WithoutAGoalTheRunEndsAtTheTimeLimit) {
  const RunSummary r = run_once(load_scenario_text(straight_world("")), 1);
  EXPECT_EQ(r.end_reason, "time_limit");
  EXPECT_TRUE(r.success);
}

const std::string kGoal = "mission: {goal: [3, 30, 1], goal_tolerance: 1.0}\n";

TEST(PutOnWorld, TheWorldKeepsItsRobotsGoalAndHorizonTheMethodItsStep) {
  const std::vector<MethodOnWorld> put =
      put_methods_on_world(straight_world(kGoal), "w.yaml", {}, {"straight_line", "leader_flocking", "sa_flocking"});
  ASSERT_EQ(put.size(), 3u);
  ASSERT_TRUE(put[0].scenario && put[1].scenario);
  const Model& a = put[0].scenario->model;
  const Model& b = put[1].scenario->model;
  EXPECT_EQ(b.controller, "leader_flocking");
  EXPECT_EQ(b.robots.size(), 3u);
  EXPECT_TRUE(b.robots.back().leader);
  EXPECT_EQ(b.deployment.positions, a.deployment.positions);
  EXPECT_EQ(b.mission.goal, a.mission.goal);
  EXPECT_DOUBLE_EQ(b.mission.goal_tolerance, 1.0);
  EXPECT_DOUBLE_EQ(b.robots[0].body_radius, a.robots[0].body_radius);
  // The horizon is the world's 40 s at the method's own dt.
  EXPECT_DOUBLE_EQ(b.dt * b.max_steps, 40.0);
  // The method's parameters are its defaults, not the file's section (which was straight_line's).
  EXPECT_FALSE(put[2].scenario);
  EXPECT_EQ(put[2].reason, "planar method in a 3D world");
}

TEST(PutOnWorld, ReasonsForMethodsThatCannotRun) {
  // No goal: Kim's leader needs one.
  const auto no_goal = put_methods_on_world(straight_world(""), "w.yaml", {}, {"leader_flocking"});
  EXPECT_THAT(no_goal[0].reason, HasSubstr("needs a goal"));
  // A kinematics its controller cannot drive, asked for in the compare: section.
  const auto kin = put_methods_on_world(
      straight_world(kGoal, "compare: {leader_flocking: {swarm.kinematics: unicycle}}\n"), "w.yaml", {},
      {"leader_flocking"});
  EXPECT_THAT(kin[0].reason, HasSubstr("kinematics unicycle not allowed"));
  EXPECT_THROW(put_methods_on_world(straight_world(kGoal), "w.yaml", {}, {"leader_flocing"}), std::invalid_argument);
}

TEST(PutOnWorld, CompareOverridesApplyToTheirMethodOnly) {
  const std::string world = straight_world(kGoal, "compare:\n  straight_line: {straight_line.speed: 2.0, time.dt: 0.5}\n");
  // `flocksim run` ignores the section.
  EXPECT_EQ(load_scenario_text(world).model.dt, 1.0);
  const auto put = put_methods_on_world(world, "w.yaml", {}, {"straight_line", "leader_flocking"});
  ASSERT_TRUE(put[0].scenario && put[1].scenario);
  EXPECT_DOUBLE_EQ(put[0].scenario->model.dt, 0.5);
  EXPECT_EQ(put[0].scenario->model.max_steps, 80);  // 40 s at the overridden dt
  EXPECT_DOUBLE_EQ(put[1].scenario->model.dt, 1.0);
}

// --set time.max_steps counts the world's steps: every method gets the same
// horizon in seconds at its own dt (it used to be applied a second time, to
// each method's step count). --set time.dt sets every method's step, and the
// horizon stays the world's.
TEST(PutOnWorld, SetTimeOverridesKeepOneHorizonForEveryMethod) {
  const std::string world = straight_world(kGoal, "compare:\n  straight_line: {time.dt: 0.5}\n");
  const auto steps = put_methods_on_world(world, "w.yaml", {{"time.max_steps", "20"}}, {"straight_line", "leader_flocking"});
  ASSERT_TRUE(steps[0].scenario && steps[1].scenario);
  EXPECT_EQ(steps[0].scenario->model.max_steps, 40);  // 20 s at dt 0.5
  EXPECT_EQ(steps[1].scenario->model.max_steps, 20);  // 20 s at dt 1
  const auto dt = put_methods_on_world(world, "w.yaml", {{"time.dt", "0.25"}}, {"straight_line", "leader_flocking"});
  ASSERT_TRUE(dt[0].scenario && dt[1].scenario);
  for (const auto& m : dt) {
    EXPECT_DOUBLE_EQ(m.scenario->model.dt, 0.25) << m.method;
    EXPECT_EQ(m.scenario->model.max_steps, 160) << m.method;  // the world's 40 s
  }
}

TEST(CompareSection, BadKeysAreReportedWhereTheyAreWritten) {
  const auto message = [](const std::string& yaml) {
    try {
      load_scenario_text(yaml, "w.yaml");
    } catch (const ScenarioError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_THAT(message(straight_world(kGoal, "compare:\n  straight_line: {swarm.cont: 3}\n")),
              HasSubstr("w.yaml:12:19: compare.straight_line.swarm.cont: unknown key 'cont' in swarm (did you mean "
                        "'count'?)"));
  EXPECT_THAT(message(straight_world(kGoal, "compare:\n  straight_lin: {}\n")),
              HasSubstr("w.yaml:12:3: compare.straight_lin: unknown method 'straight_lin' (did you mean "
                        "'straight_line'?)"));
  EXPECT_THAT(message(straight_world(kGoal, "compare:\n  straight_line: {controller: vicsek}\n")),
              HasSubstr("cannot be overridden per method"));
  EXPECT_THAT(message(straight_world(kGoal, "compare:\n  straight_line: {leader_flocking.eta: 2}\n")),
              HasSubstr("another method's section"));
}

std::string write(const std::filesystem::path& dir, const std::string& name, const std::string& text) {
  const std::filesystem::path p = dir / name;
  std::ofstream(p) << text;
  return p.string();
}

// Drops the wall-time column: the one figure that depends on the machine.
std::string without_wall(const std::string& csv) {
  std::istringstream in(csv);
  std::string line, out;
  int wall = -1;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::string cell;
    bool quoted = false;
    for (char c : line) {
      if (c == '"') quoted = !quoted;
      if (c == ',' && !quoted) {
        cells.push_back(cell);
        cell.clear();
      } else {
        cell += c;
      }
    }
    cells.push_back(cell);
    if (wall < 0)
      for (std::size_t i = 0; i < cells.size(); ++i)
        if (cells[i] == "wall_per_run_s") wall = static_cast<int>(i);
    if (wall >= 0 && static_cast<std::size_t>(wall) < cells.size()) cells.erase(cells.begin() + wall);
    for (const auto& c : cells) out += c + ",";
    out += "\n";
  }
  return out;
}

TEST(CompareCli, OneRowPerMethodSameSeedsAndIndependentOfThreads) {
  const std::string cli = FLOCKSIM_EXTRA_CLI;
  const auto dir = test_util::fresh_dir("compare_cli");
  const std::string world = write(dir, "w.yaml", straight_world(kGoal));
  const std::string base = cli + " compare " + world + " --methods straight_line,leader_flocking,sa_flocking --runs 3 --seed 7 --no-plot";
  const auto one = test_util::run_command(base + " --threads 1 --out " + (dir / "t1").string());
  ASSERT_EQ(one.exit_code, 0) << one.output;
  const auto two = test_util::run_command(base + " --threads 2 --out " + (dir / "t2").string());
  ASSERT_EQ(two.exit_code, 0) << two.output;
  const std::string csv1 = test_util::read_file((dir / "t1" / "comparison.csv").string());
  const std::string csv2 = test_util::read_file((dir / "t2" / "comparison.csv").string());
  EXPECT_EQ(without_wall(csv1), without_wall(csv2));

  const auto j = nlohmann::json::parse(test_util::read_file((dir / "t1" / "comparison.json").string()));
  ASSERT_EQ(j.at("rows").size(), 3u);
  EXPECT_EQ(j["rows"][0]["method"], "straight_line");
  EXPECT_EQ(j["rows"][0]["runs"], 3.0);
  EXPECT_TRUE(j["rows"][0]["reason"].is_null());
  EXPECT_EQ(j["rows"][2]["reason"], "planar method in a 3D world");
  EXPECT_TRUE(j["rows"][2]["runs"].is_null());
  // The test method's figure is a column (from its FigureInfo batch column), empty for the others.
  EXPECT_TRUE(j["rows"][0]["distance_travelled_mean"].is_number());
  EXPECT_TRUE(j["rows"][1]["distance_travelled_mean"].is_null());
  // The same seeds for every method.
  const auto seeds = [&](const std::string& m) {
    const auto mc = nlohmann::json::parse(test_util::read_file((dir / "t1" / m / "mc_summary.json").string()));
    std::vector<std::uint64_t> s;
    for (const auto& r : mc.at("per_run")) s.push_back(r.at("seed").get<std::uint64_t>());
    return s;
  };
  EXPECT_EQ(seeds("straight_line"), seeds("leader_flocking"));
  EXPECT_EQ(seeds("straight_line").size(), 3u);
  EXPECT_FALSE(std::filesystem::exists(dir / "t1" / "sa_flocking"));
  std::filesystem::remove_all(dir);
}

TEST(CompareCli, ABadCompareKeyIsExit2AtItsPositionAndWritesNothing) {
  const std::string cli = FLOCKSIM_EXTRA_CLI;
  const auto dir = test_util::fresh_dir("compare_bad");
  const std::string world =
      write(dir, "w.yaml", straight_world(kGoal, "compare:\n  straight_line: {swarm.cont: 3}\n"));
  const auto r = test_util::run_command(cli + " compare " + world + " --runs 2 --no-plot --out " + (dir / "out").string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.output, HasSubstr("w.yaml:12:19: compare.straight_line.swarm.cont: unknown key 'cont'"));
  EXPECT_FALSE(std::filesystem::exists(dir / "out"));
  // `flocksim run` checks the section as well.
  const auto run = test_util::run_command(cli + " run " + world + " --out " + (dir / "run").string());
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_FALSE(std::filesystem::exists(dir / "run"));
  // A bad value is found when compare loads the method, at the value in the file.
  const std::string bad_value =
      write(dir, "v.yaml", straight_world(kGoal, "compare:\n  leader_flocking: {time.dt: -1}\n"));
  const auto v = test_util::run_command(cli + " compare " + bad_value + " --runs 2 --no-plot --out " + (dir / "v").string());
  EXPECT_EQ(v.exit_code, 2);
  EXPECT_THAT(v.output, HasSubstr("v.yaml:12:30: compare.leader_flocking.time.dt: must be > 0"));
  EXPECT_FALSE(std::filesystem::exists(dir / "v"));
  const auto m = test_util::run_command(cli + " compare " + world + " --methods straight_lin --runs 1 --no-plot");
  EXPECT_EQ(m.exit_code, 2);
  EXPECT_THAT(m.output, HasSubstr("did you mean 'straight_line'?"));
  std::filesystem::remove_all(dir);
}

}  // namespace

// The four shared worlds of docs/comparison.md: every shipped method that can
// run on a world has a tuned compare: entry there (scripts/tune_worlds.sh), the
// entry loads, and a short run of each is a real run. (Their 100-run tables
// are docs/comparison.md; their goldens tests/data/golden/baselines__compare__*.)
TEST(SharedWorlds, EveryMethodThatRunsHasAnEntryThatLoadsAndRuns) {
  for (const std::string w : {"kim3d", "cheng2d", "open_migration", "dense2d"}) {
    const std::string path = test_util::source_path("scenarios/baselines/compare/" + w + ".yaml");
    const std::string text = test_util::read_file(path);
    const std::string section = text.substr(text.find("\ncompare:\n"));
    std::vector<std::string> methods;
    for (const MethodInfo& m : method_registry())
      if (m.name != "straight_line") methods.push_back(m.name);  // the test plug-in, not shipped
    const std::vector<MethodOnWorld> put = put_methods_on_world(text, path, {}, methods);
    const bool planar_world = w == "cheng2d" || w == "dense2d";
    int ran = 0;
    for (const MethodOnWorld& m : put) {
      if (!m.scenario) {
        // Only a planar method in a 3D world may stay out.
        EXPECT_FALSE(planar_world) << w << ": " << m.method << ": " << m.reason;
        EXPECT_EQ(m.reason, "planar method in a 3D world") << w << ": " << m.method;
        continue;
      }
      EXPECT_NE(section.find("\n  " + m.method + ": {"), std::string::npos) << w << ": no compare entry for " << m.method;
      Scenario s = *m.scenario;
      s.model.max_steps = std::min(s.model.max_steps, 20);
      const RunSummary r = run_once(s, batch_run_seed(s.seed, 0));
      EXPECT_EQ(r.steps, 20) << w << ": " << m.method << " ended early: " << r.end_reason;
      EXPECT_NE(r.end_reason, "diverged") << w << ": " << m.method;
      ++ran;
    }
    EXPECT_EQ(ran, planar_world ? 7 : 4) << w;
  }
}

// Issue 21: every method whose model avoids (the three baselines' separation
// and obstacle terms; Kim's method in 3D, where its leader's sonar sees every
// obstacle) is collision-free at its tuned entry on every shared world it runs
// on: the same 100 runs as docs/comparison.md's tables (the world's batch seed,
// as `flocksim compare --runs 100`), every one at the goal with no robot–robot
// and no robot–obstacle contact. Deterministic, so the counts are exact; the
// entries tuned with 5-run trials and no margin terms failed it (1–2 runs with
// a robot contact for Reynolds, Vásárhelyi or Olfati-Saber on three worlds).
TEST(SharedWorldsClaims, EveryAvoidingMethodIsCollisionFreeAtItsTunedEntry) {
  for (const std::string w : {"kim3d", "open_migration", "cheng2d", "dense2d"}) {
    const std::string path = test_util::source_path("scenarios/baselines/compare/" + w + ".yaml");
    std::vector<std::string> methods = {"olfati_saber", "reynolds", "vasarhelyi"};
    if (w == "kim3d" || w == "open_migration") methods.push_back("leader_flocking");
    for (const MethodOnWorld& m : put_methods_on_world(test_util::read_file(path), path, {}, methods)) {
      ASSERT_TRUE(m.scenario) << w << ": " << m.method << ": " << m.reason;
      const McSummary mc = run_batch(*m.scenario, 100, m.scenario->seed, 2);
      EXPECT_EQ(mc.successes, 100) << w << ": " << m.method;
      EXPECT_EQ(mc.runs_with_robot_contact, 0) << w << ": " << m.method;
      EXPECT_EQ(mc.runs_with_collision, 0) << w << ": " << m.method;
      EXPECT_GT(mc.interrobot_min, 2.0 * m.scenario->model.robots.front().body_radius) << w << ": " << m.method;
    }
  }
}
