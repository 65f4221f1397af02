#include <gtest/gtest.h>

#include "flocksim/batch.hpp"
#include "flocksim/output.hpp"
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
