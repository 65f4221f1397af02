#include <gtest/gtest.h>

#include "flocksim/batch.hpp"
#include "methods/sa_flocking/flock_figures.hpp"
#include "methods/sa_flocking/sa_flocking_controller.hpp"
#include "flocksim/output.hpp"
#include "flocksim/registry.hpp"
#include "test_helpers.hpp"

using namespace flocksim;

TEST(Statistics, WilsonIntervalMatchesHandComputedValues) {
  // 20/20: lower bound 20/(20 + z²) = 0.8389 (closed form when p = 1).
  auto [lo, hi] = wilson_interval(20, 20);
  EXPECT_NEAR(lo, 20.0 / (20.0 + 1.959963984540054 * 1.959963984540054), 1e-12);
  EXPECT_DOUBLE_EQ(hi, 1.0);
  // 10/20 is symmetric about 0.5: [0.2993, 0.7007].
  std::tie(lo, hi) = wilson_interval(10, 20);
  EXPECT_NEAR(lo, 0.2993, 1e-4);
  EXPECT_NEAR(hi, 0.7007, 1e-4);
  std::tie(lo, hi) = wilson_interval(0, 20);
  EXPECT_DOUBLE_EQ(lo, 0.0);
  EXPECT_NEAR(hi, 0.1611, 1e-4);
  EXPECT_THROW(wilson_interval(3, 2), std::invalid_argument);
}

TEST(Statistics, QuantileInterpolatesLinearly) {
  EXPECT_DOUBLE_EQ(quantile({3, 1, 2}, 0.5), 2.0);
  EXPECT_DOUBLE_EQ(quantile({1, 2, 3, 4}, 0.5), 2.5);
  EXPECT_DOUBLE_EQ(quantile({0, 10}, 0.95), 9.5);
  EXPECT_DOUBLE_EQ(quantile({7}, 0.95), 7.0);
  EXPECT_THROW(quantile({}, 0.5), std::invalid_argument);
}

TEST(Batch, RunSeedsAreDistinctAndStable) {
  EXPECT_NE(batch_run_seed(1, 0), batch_run_seed(1, 1));
  EXPECT_NE(batch_run_seed(1, 0), batch_run_seed(2, 0));
  EXPECT_EQ(batch_run_seed(5, 3), batch_run_seed(5, 3));
}

TEST(Batch, ResultsDoNotDependOnThreadCount) {
  const Scenario scenario = load_scenario_file(test_util::source_path("scenarios/kim2023/scenario2.yaml"));
  const McSummary one = run_batch(scenario, 8, 42, 1);
  const McSummary two = run_batch(scenario, 8, 42, 2);
  ASSERT_EQ(one.per_run.size(), two.per_run.size());
  for (std::size_t i = 0; i < one.per_run.size(); ++i) {
    RunSummary a = one.per_run[i], b = two.per_run[i];
    a.wall_time = b.wall_time = 0.0;  // the only field allowed to differ
    EXPECT_EQ(run_summary_json(a), run_summary_json(b)) << "run " << i;
  }
  EXPECT_EQ(one.successes, two.successes);
}

TEST(Batch, SummaryJsonHasTheDocumentedFields) {
  const Scenario scenario = load_scenario_file(test_util::source_path("scenarios/kim2023/scenario4.yaml"));
  const McSummary mc = run_batch(scenario, 3, 7, 2);
  const std::string json = mc_summary_json(mc);
  for (const char* key : {"\"runs\"", "\"successes\"", "\"success_rate\"", "\"success_ci95\"", "\"time_to_goal_s\"",
                          "\"mean\"", "\"median\"", "\"p95\"", "\"min_clearance_m\"", "\"wall_time_s\"", "\"total\"",
                          "\"per_run_mean\"", "\"per_run\""})
    EXPECT_NE(json.find(key), std::string::npos) << key;
  EXPECT_EQ(json.find("inf"), std::string::npos);
  EXPECT_EQ(json.find("nan"), std::string::npos);
}

// --- robot contacts and the success rule of each method ----------------------

namespace {

const std::string kMobilesimPath = test_util::source_path("scenarios/cheng2020/mobilesim.yaml");
const std::string kScenario2Path = test_util::source_path("scenarios/kim2023/scenario2.yaml");

// The scenario's own deployment, with robot 1 moved to 0.2·r from robot 0's
// centre: bodies overlapping from step 0, whatever the controllers do.
std::vector<Vec3> touching(const Scenario& s) {
  std::vector<Vec3> p = draw_deployment(s, s.seed);
  p[1] = p[0] + Vec3(0.2 * s.model.robots[0].body_radius, 0, 0);
  return p;
}

}  // namespace

TEST(Outcomes, MethodAEndsOnARobotContactUnlessContactsAreResolved) {
  Scenario s = load_scenario_file(kMobilesimPath);
  Simulation sim(s.model, s.seed, touching(s));
  EXPECT_TRUE(sim.finished());
  EXPECT_EQ(sim.metrics().end, EndReason::RobotContact);
  EXPECT_STREQ(to_string(sim.metrics().end), "robot_contact");
  EXPECT_EQ(sim.metrics().robot_contacts, 1);
  EXPECT_EQ(sim.metrics().first_robot_contact_time, 0.0);
  EXPECT_NEAR(sim.metrics().min_interrobot, 0.2 * 0.165, 1e-12);

  s.model.contact = ContactPolicy::Resolve;
  Simulation resolved(s.model, s.seed, touching(s));
  EXPECT_FALSE(resolved.finished());  // counted, pushed apart, the run goes on
  EXPECT_EQ(resolved.metrics().robot_contacts, 1);
}

TEST(Outcomes, MethodBCountsRobotContactsButTheyDoNotFail) {
  const Scenario s = load_scenario_file(kScenario2Path);
  Simulation sim(s.model, s.seed, touching(s));
  EXPECT_FALSE(sim.finished());
  EXPECT_EQ(sim.metrics().robot_contacts, 1);
  sim.run();
  EXPECT_EQ(sim.metrics().end, EndReason::Goal);
  EXPECT_GE(sim.metrics().robot_contacts, 1);
  EXPECT_GE(sim.metrics().first_robot_contact_time, 0.0);
}

TEST(Outcomes, SuccessRulesAreTheRegistrysAndUnchangedForShippedRuns) {
  ASSERT_TRUE(find_method("sa_flocking")->robot_contact_fails);
  ASSERT_FALSE(find_method("leader_flocking")->robot_contact_fails);
  for (const auto& c : method_registry()) EXPECT_FALSE(c.success_rule.empty()) << c.name;
  // A shipped Method B run with robot–robot contacts still succeeds: Kim's
  // point agents (paper mode; flocksim mode keeps the bodies apart, docs/method-b.md §11).
  const Scenario b = load_scenario_file(kScenario2Path, {{"leader_flocking.mode", "paper"}});
  const RunSummary rb = run_once(b, b.seed);
  EXPECT_TRUE(rb.success);
  EXPECT_EQ(rb.end_reason, "goal");
  EXPECT_GT(rb.robot_contacts, 0);
  ASSERT_TRUE(rb.first_robot_contact_time);
  EXPECT_FALSE(rb.first_collision_time);
  const std::string json = run_summary_json(rb);
  for (const char* key : {"\"robot_contacts\"", "\"min_interrobot_m\"", "\"first_robot_contact_time_s\"",
                          "\"first_collision_time_s\""})
    EXPECT_NE(json.find(key), std::string::npos) << key;
}

TEST(Outcomes, McSummaryCountsContactsAndEndReasons) {
  const Scenario s = load_scenario_file(kScenario2Path);
  const McSummary mc = run_batch(s, 4, 5, 2);
  long long total = 0;
  int with = 0, reasons = 0;
  double closest = kInfinity;
  for (const auto& r : mc.per_run) {
    total += r.robot_contacts;
    with += r.robot_contacts > 0;
    closest = std::min(closest, r.min_interrobot);
  }
  EXPECT_EQ(mc.robot_contacts_total, total);
  EXPECT_DOUBLE_EQ(mc.robot_contacts_mean, total / 4.0);
  EXPECT_EQ(mc.runs_with_robot_contact, with);
  EXPECT_EQ(mc.interrobot_min, closest);
  for (const auto& [reason, count] : mc.end_reasons) reasons += count;
  EXPECT_EQ(reasons, 4);
}

TEST(Outcomes, MethodAStatusAtStepZeroIsTheInitialPotential) {
  const Scenario s = load_scenario_file(kMobilesimPath);
  Simulation sim(s.model, s.seed, draw_deployment(s, s.seed));
  std::vector<double> ranges;
  for (const RobotSpec& r : s.model.robots) ranges.push_back(r.comm_range);
  const std::vector<double> expected =
      flock_v_alpha(sim.positions(), s.model.params<SaFlockingParams>().search.desired_spacing, ranges);
  ASSERT_EQ(sim.status_columns().at(0), "V_alpha");
  ASSERT_EQ(sim.status_columns().at(4), "neighbours");
  for (int i = 0; i < 5; ++i) {
    EXPECT_NEAR(sim.status(i)[0], expected[static_cast<std::size_t>(i)], 1e-9 * expected[static_cast<std::size_t>(i)]) << i;
    EXPECT_EQ(sim.status(i)[4], 4.0) << i;
    // No target yet: r* is the robot's own position.
    EXPECT_EQ(sim.status(i)[2], sim.positions()[static_cast<std::size_t>(i)].x()) << i;
    EXPECT_EQ(sim.status(i)[3], sim.positions()[static_cast<std::size_t>(i)].y()) << i;
  }
  // The first decision is taken before any shared state arrived: its logged
  // V_α is still over the sensed robots, not 0.
  sim.step();
  for (int i = 0; i < 5; ++i) EXPECT_GT(sim.status(i)[0], 10.0) << i;
}
