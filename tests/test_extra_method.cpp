// A method defined entirely inside the test sources (tests/extra_method/) and
// registered at run time: it loads from YAML, validates, is listed, runs and
// reports its own figure, with no edit to src/ (issue 10's plug-in promise).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <cmath>
#include <fstream>
#include <sstream>
#include <nlohmann/json.hpp>

#include "extra_method/peak_speed.hpp"
#include "extra_method/runaway.hpp"
#include "extra_method/straight_line.hpp"
#include "flocksim/batch.hpp"
#include "flocksim/output.hpp"
#include "flocksim/scenario.hpp"
#include "flocksim/simulation.hpp"
#include "methods/leader_flocking/params.hpp"
#include "test_helpers.hpp"

namespace {

using namespace flocksim;
using ::testing::HasSubstr;

const std::string kScenario = std::string(FLOCKSIM_SOURCE_DIR) + "/tests/extra_method/straight_line.yaml";

class ExtraMethod : public ::testing::Test {
 protected:
  void SetUp() override { flocksim_test::register_straight_line(); }
};

TEST_F(ExtraMethod, IsRegisteredAfterTheBuiltInOnes) {
  ASSERT_NE(find_method("straight_line"), nullptr);
  EXPECT_EQ(method_registry().back().name, "straight_line");
  EXPECT_THROW(register_method(flocksim_test::straight_line_method()), std::invalid_argument);
}

// trajectory.csv's columns are taken by name: no method's status column may
// repeat a column every row has, or another of its own (Vicsek's "heading" did).
TEST_F(ExtraMethod, StatusColumnsNeverRepeatATrajectoryColumn) {
  for (const MethodInfo& m : method_registry()) EXPECT_EQ(status_column_clash(m), "") << m.name;
  MethodInfo clash = flocksim_test::straight_line_method();
  clash.name = "straight_line_clash";
  clash.status_columns = {"speed"};
  EXPECT_THAT(status_column_clash(clash), HasSubstr("'speed' is a trajectory.csv column"));
  EXPECT_THROW(register_method(clash), std::invalid_argument);
  clash.status_columns = {"turns", "turns"};
  EXPECT_THAT(status_column_clash(clash), HasSubstr("'turns' is named twice"));
  EXPECT_THROW(register_method(clash), std::invalid_argument);
  EXPECT_EQ(find_method("straight_line_clash"), nullptr);
}

TEST_F(ExtraMethod, LoadsItsSectionFromYaml) {
  const Scenario s = load_scenario_file(kScenario);
  EXPECT_EQ(s.model.controller, "straight_line");
  ASSERT_EQ(s.model.robots.size(), 3u);
  EXPECT_FALSE(s.model.robots.back().leader);  // the method has no leader
}

TEST_F(ExtraMethod, BadValuesAreReportedAtTheirKeys) {
  const std::string base = "controller: straight_line\nswarm: {count: 2, deployment: {positions: [[0,0,0],[1,0,0]]}}\n";
  try {
    load_scenario_text(base + "straight_line: {speed: -1}\n", "x.yaml");
    FAIL() << "a negative speed must be rejected";
  } catch (const ScenarioError& e) {
    ASSERT_EQ(e.issues().size(), 1u);
    EXPECT_EQ(e.issues()[0].key_path, "straight_line.speed");
    EXPECT_EQ(e.issues()[0].line, 3);
    EXPECT_THAT(e.issues()[0].message, HasSubstr("must be > 0 (got -1)"));
  }
  try {
    load_scenario_text(base + "straight_line: {sped: 1}\n", "x.yaml");
    FAIL() << "an unknown key must be rejected";
  } catch (const ScenarioError& e) {
    ASSERT_EQ(e.issues().size(), 1u);
    EXPECT_THAT(e.issues()[0].message, HasSubstr("did you mean 'speed'?"));
  }
}

TEST(MethodParams, RangesAreCheckedForAModelBuiltInCode) {
  // The same description that checks a file checks a Model edited in code.
  Scenario s = load_scenario_file(std::string(FLOCKSIM_SOURCE_DIR) + "/scenarios/kim2023/scenario1.yaml");
  EXPECT_TRUE(check_method_params(s.model).empty());
  s.model.params<LeaderFlockingParams>().eta = 2.0;
  const auto errors = check_method_params(s.model);
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_EQ(errors[0].first, "leader_flocking.eta");
  EXPECT_EQ(errors[0].second, "must be in (0, 1] (got 2)");
  EXPECT_THROW(Simulation(s.model, 1), ScenarioError);
}

TEST_F(ExtraMethod, RunsAndReportsItsOwnFigure) {
  const Scenario s = load_scenario_file(kScenario);
  const RunSummary r = run_once(s, 1);
  EXPECT_EQ(r.end_reason, "time_limit");
  EXPECT_TRUE(r.success);
  // Its own figure first, then every registered metric's (the built-in swarm metrics).
  std::size_t metric_figures = 0;
  for (const MetricInfo& m : metric_registry()) metric_figures += m.figures.size();
  ASSERT_EQ(r.method_figures.size(), 1u + metric_figures);
  EXPECT_EQ(r.method_figures[0].first, "distance_travelled_m");
  EXPECT_NEAR(r.method_figures[0].second.value, 0.5 * 20, 1e-9);  // speed × 20 steps of 1 s
  const auto j = nlohmann::json::parse(run_summary_json(r));
  EXPECT_NEAR(j.at("distance_travelled_m").get<double>(), 10.0, 1e-9);
  const McSummary mc = run_batch(s, 4, 7, 2);
  ASSERT_EQ(mc.method_figures.size(), 1u + metric_figures);
  EXPECT_EQ(mc.method_figures[0].first, "distance_travelled_m");
  EXPECT_NEAR(mc.method_figures[0].second.mean, 10.0, 1e-9);
  EXPECT_EQ(mc.method_figures[0].second.runs, 4);
}

// A metric from the test sources is measured on a built-in method's runs and
// reaches summary.json, mc_summary.json and the sweep columns.
TEST(ExtraMetric, AppearsInEveryRunsSummary) {
  flocksim_test::register_peak_speed();
  const Scenario s = load_scenario_file(std::string(FLOCKSIM_SOURCE_DIR) + "/scenarios/kim2023/scenario1.yaml");
  const RunSummary r = run_once(s, 1);
  const double peak = r.value_of("peak_speed_mps");
  EXPECT_GT(peak, 0.0);
  EXPECT_LE(peak, s.model.robots.back().max_speed + 1e-9);  // the leader is the fastest robot
  const auto j = nlohmann::json::parse(run_summary_json(r));
  EXPECT_DOUBLE_EQ(j.at("peak_speed_mps").get<double>(), peak);
  const McSummary mc = run_batch(s, 2, 3, 1);
  const auto m = nlohmann::json::parse(mc_summary_json(mc));
  EXPECT_TRUE(m.at("peak_speed_mean").is_number());
  EXPECT_THROW(flocksim::register_metric(MetricInfo{"peak_speed", "again", {}, [](const Model&) {
                 return std::unique_ptr<RunProbe>();
               }}),
               std::invalid_argument);
}

// The CLI built with the method linked in (flocksim-extra = apps/flocksim + tests/extra_method).
TEST(ExtraMethodCli, IsListedAndRunsFromTheCommandLine) {
  const std::string cli = FLOCKSIM_EXTRA_CLI;
  const auto list = test_util::run_command(cli + " list");
  EXPECT_EQ(list.exit_code, 0);
  EXPECT_THAT(list.output, HasSubstr("straight_line"));
  const std::filesystem::path out = std::filesystem::temp_directory_path() / "flocksim_extra_run";
  std::filesystem::remove_all(out);
  const auto run = test_util::run_command(cli + " run " + kScenario + " --out " + out.string());
  ASSERT_EQ(run.exit_code, 0) << run.output;
  std::ifstream f(out / "summary.json");
  const auto j = nlohmann::json::parse(f);
  EXPECT_NEAR(j.at("distance_travelled_m").get<double>(), 10.0, 1e-9);
  std::filesystem::remove_all(out);
}

// --- the engine's divergence guard (issue 26), with a controller that breaks on purpose ----

const std::string kRunaway = std::string(FLOCKSIM_SOURCE_DIR) + "/tests/extra_method/runaway.yaml";

class Divergence : public ::testing::Test {
 protected:
  void SetUp() override { flocksim_test::register_runaway(); }
  /// runaway.yaml's robots flying along +x at 0.5 m/s, never commanding NaN.
  static Scenario sound() { return load_scenario_file(kRunaway, {parse_override("runaway.nan_step=0")}); }
};

/// Every cell of a CSV after its header parses as a finite number or is empty.
void expect_finite_csv(const std::filesystem::path& file) {
  std::ifstream in(file);
  ASSERT_TRUE(in) << file;
  std::string line;
  std::getline(in, line);  // header
  int rows = 0;
  while (std::getline(in, line)) {
    std::stringstream cells(line);
    std::string cell;
    while (std::getline(cells, cell, ',')) {
      if (cell.empty()) continue;
      const double v = std::stod(cell);
      EXPECT_TRUE(std::isfinite(v)) << file << " row " << rows + 2 << ": " << cell;
    }
    ++rows;
  }
  EXPECT_GT(rows, 0) << file;
}

TEST_F(Divergence, NanCommandStopsTheRunAtThatStepKeepingTheLastState) {
  const Scenario s = load_scenario_file(kRunaway);
  Simulation sim(s.model, s.seed);
  sim.run();
  EXPECT_EQ(sim.metrics().end, EndReason::Diverged);
  EXPECT_EQ(sim.step_index(), 4);  // the 4th decision is NaN: the run stops at step 4, not at its time limit
  EXPECT_EQ(sim.metrics().diverged_robot, 0);  // all three break at once: the lowest id is named
  EXPECT_STREQ(sim.metrics().diverged_quantity, "command");
  EXPECT_TRUE(std::isnan(sim.metrics().diverged_value));
  // Three sound steps of 0.5 m along +x; in the fourth the robots keep their state.
  for (int i = 0; i < 3; ++i) {
    EXPECT_DOUBLE_EQ(sim.positions()[i].x(), 3.0 * i + 1.5);
    EXPECT_TRUE(is_finite(sim.velocities()[i]));
  }
}

TEST_F(Divergence, SummaryNamesRobotQuantityAndStepAndNothingWrittenIsNonFinite) {
  const Scenario s = load_scenario_file(kRunaway);
  const std::filesystem::path out = std::filesystem::temp_directory_path() / "flocksim_divergence_run";
  std::filesystem::remove_all(out);
  std::filesystem::create_directories(out);
  CsvTrajectoryWriter log((out / "trajectory.csv").string());
  const RunSummary r = run_once(s, s.seed, &log);
  log.commit();
  EXPECT_EQ(r.end_reason, "diverged");
  EXPECT_FALSE(r.success);
  ASSERT_TRUE(r.diverged.has_value());
  EXPECT_EQ(r.diverged->robot, 0);
  EXPECT_EQ(r.diverged->quantity, "command");
  EXPECT_EQ(r.diverged->step, 4);
  EXPECT_EQ(r.steps, 4);
  const auto j = nlohmann::json::parse(run_summary_json(r));
  EXPECT_EQ(j.at("end_reason"), "diverged");
  EXPECT_EQ(j.at("diverged").at("robot"), 0);
  EXPECT_EQ(j.at("diverged").at("quantity"), "command");
  EXPECT_EQ(j.at("diverged").at("step"), 4);
  EXPECT_EQ(j.at("diverged").at("value"), "nan");
  for (const auto& [key, value] : j.items()) {
    if (value.is_number_float()) {
      EXPECT_TRUE(std::isfinite(value.get<double>())) << key;
    }
  }
  expect_finite_csv(out / "trajectory.csv");
  std::filesystem::remove_all(out);
}

TEST_F(Divergence, AnExplodingDriftFieldStopsTheRunBeforeAnyOverflow) {
  // Built in code, past the loader (which refuses this gradient): with G = 2·I
  // at dt = 1 s each step maps x to x + (0.5 + 2x), from metres to 1e9 m in ~20 steps.
  Scenario s = sound();
  s.model.max_steps = 1000;
  s.model.faults.drift_gradient = 2.0 * Eigen::Matrix3d::Identity();
  // The same arithmetic by hand: the first step at which some robot passes
  // the bound, and the lowest id that does then.
  std::vector<double> x = {0.0, 3.0, 6.0};
  int step = 0, robot = -1;
  while (robot < 0) {
    ++step;
    for (double& xi : x) xi += 1.0 * 0.5 + 1.0 * (2.0 * xi);
    for (int i = 2; i >= 0; --i)
      if (std::abs(x[static_cast<std::size_t>(i)]) > kMaxPlausiblePosition) robot = i;
  }
  Simulation sim(s.model, s.seed);
  sim.run();
  EXPECT_EQ(sim.metrics().end, EndReason::Diverged);
  EXPECT_EQ(sim.step_index(), step);
  EXPECT_EQ(sim.metrics().diverged_robot, robot);
  EXPECT_STREQ(sim.metrics().diverged_quantity, "position");
  EXPECT_DOUBLE_EQ(sim.metrics().diverged_value, x[static_cast<std::size_t>(robot)]);
  for (const Vec3& p : sim.positions()) EXPECT_LE(p.cwiseAbs().maxCoeff(), kMaxPlausiblePosition);
}

TEST_F(Divergence, AHugeCoordinateEndsTheRunAtTheStepThatPassesTheBound) {
  const Scenario s = sound();
  Simulation sim(s.model, s.seed, {Vec3(0, 0, 0), Vec3(kMaxPlausiblePosition - 0.25, 0, 0), Vec3(6, 0, 0)});
  sim.step();
  EXPECT_EQ(sim.metrics().end, EndReason::Diverged);
  EXPECT_EQ(sim.step_index(), 1);
  EXPECT_EQ(sim.metrics().diverged_robot, 1);
  EXPECT_STREQ(sim.metrics().diverged_quantity, "position");
  EXPECT_DOUBLE_EQ(sim.metrics().diverged_value, kMaxPlausiblePosition + 0.25);
  EXPECT_DOUBLE_EQ(sim.positions()[1].x(), kMaxPlausiblePosition - 0.25);  // kept where it was
  EXPECT_DOUBLE_EQ(sim.positions()[0].x(), 0.5);                          // the others moved
}

TEST_F(Divergence, TheGuardChangesNothingInASoundRun) {
  const Scenario s = sound();
  Simulation sim(s.model, s.seed);
  sim.run();
  EXPECT_EQ(sim.metrics().end, EndReason::TimeLimit);
  EXPECT_EQ(sim.metrics().diverged_robot, -1);
  EXPECT_DOUBLE_EQ(sim.positions()[2].x(), 6.0 + 20 * 0.5);
}

TEST(DivergenceCli, RunExitsThreeNamingTheStepAndMcCountsTheRuns) {
  const std::string cli = FLOCKSIM_EXTRA_CLI;
  const std::filesystem::path out = std::filesystem::temp_directory_path() / "flocksim_extra_diverged";
  std::filesystem::remove_all(out);
  const auto run = test_util::run_command(cli + " run " + kRunaway + " --out " + out.string() + " 2>&1");
  EXPECT_EQ(run.exit_code, 3) << run.output;
  EXPECT_THAT(run.output, HasSubstr("end=diverged  steps=4"));
  EXPECT_THAT(run.output, HasSubstr("the run diverged at step 4: robot 0's command reached nan"));
  {
    std::ifstream f(out / "summary.json");
    const auto j = nlohmann::json::parse(f);
    EXPECT_EQ(j.at("diverged").at("step"), 4);
  }
  expect_finite_csv(out / "trajectory.csv");
  std::filesystem::remove_all(out);
  const auto mc = test_util::run_command(cli + " mc " + kRunaway + " --runs 3 --out " + out.string() + " 2>&1");
  EXPECT_EQ(mc.exit_code, 0) << mc.output;
  std::ifstream f(out / "mc_summary.json");
  const auto j = nlohmann::json::parse(f);
  EXPECT_EQ(j.at("end_reasons").at("diverged"), 3);
  std::filesystem::remove_all(out);
}

}  // namespace
