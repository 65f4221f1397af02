// Method B keeps the robots' bodies apart in flocksim mode (issue 21,
// docs/method-b.md §11): a fixed-seed subset of the 200-run benchmark of
// scripts/method_b_contacts.sh, every shipped Kim scenario and both 3D
// compare worlds (0.5 m bodies). Deterministic, so the counts are exact.
#include <gtest/gtest.h>

#include <string>

#include "flocksim/batch.hpp"
#include "flocksim/scenario.hpp"
#include "test_helpers.hpp"

namespace flocksim {
namespace {

struct Outcome {
  int runs = 0, successes = 0, contact_runs = 0, collision_runs = 0;
  long long contacts = 0;
  double closest = 0.0;  // m, closest two centres over the runs
};

Outcome fly(const std::string& scenario, int runs, bool separation, std::vector<ScenarioOverride> sets = {},
            double* time_to_goal = nullptr) {
  if (!separation) {
    sets.push_back({"leader_flocking.separation.enabled", "off"});
    sets.push_back({"leader_flocking.separation.leader_lockstep", "off"});
  }
  const Scenario s = load_scenario_file(test_util::source_path("scenarios/" + scenario + ".yaml"), sets);
  const McSummary mc = run_batch(s, runs, 21, 2);
  if (time_to_goal) *time_to_goal = mc.ttg_mean.value_or(0.0);
  return {mc.runs, mc.successes, mc.runs_with_robot_contact, mc.runs_with_collision, mc.robot_contacts_total,
          mc.interrobot_min};
}

class MethodBSeparationClaims : public ::testing::TestWithParam<const char*> {};

TEST_P(MethodBSeparationClaims, NoRobotTouchesAnotherAndEveryRunReachesTheGoal) {
  const Outcome on = fly(GetParam(), 25, true);
  ASSERT_EQ(on.runs, 25);
  EXPECT_EQ(on.successes, 25);
  EXPECT_EQ(on.collision_runs, 0);
  EXPECT_EQ(on.contacts, 0) << "robot-robot contact onsets";
  EXPECT_EQ(on.contact_runs, 0);
  EXPECT_GT(on.closest, 1.0) << "two 0.5 m bodies";  // centres farther than r_i + r_j
}

INSTANTIATE_TEST_SUITE_P(Shipped, MethodBSeparationClaims,
                         ::testing::Values("kim2023/scenario1", "kim2023/scenario2", "kim2023/scenario3",
                                           "kim2023/scenario4", "baselines/compare/kim3d",
                                           "baselines/compare/open_migration"),
                         [](const auto& info) {
                           std::string n = info.param;
                           return n.substr(n.rfind('/') + 1);
                         });

// The same seeds without the separation (flocksim mode before issue 21): the
// followers pass through each other's bodies, so the test above can fail.
TEST(MethodBSeparationClaims, WithoutItTheFollowersTouch) {
  const Outcome off = fly("kim2023/scenario1", 25, false);
  EXPECT_EQ(off.successes, 25);
  EXPECT_GT(off.contact_runs, 0);
}

// separation.parent_hold (off by default, docs/method-b.md §11): standing
// robots that do not back away from a far parent take back most of open
// migration's gathering time. Same seeds: 161.4 s with it, 153.0 s without
// the separation, 0 contacts (without parent_hold these runs take 180.8 s).
TEST(MethodBSeparationClaims, ParentHoldKeepsOpenMigrationWithinTenPercent) {
  double with_hold = 0.0, without = 0.0;
  const Outcome on = fly("baselines/compare/open_migration", 25, true,
                         {{"leader_flocking.separation.parent_hold", "8"}}, &with_hold);
  const Outcome off = fly("baselines/compare/open_migration", 25, false, {}, &without);
  EXPECT_EQ(on.successes, 25);
  EXPECT_EQ(on.contacts, 0);
  EXPECT_EQ(off.successes, 25);
  ASSERT_GT(without, 0.0);
  EXPECT_LT(with_hold, 1.10 * without) << with_hold << " s against " << without << " s";
}

}  // namespace
}  // namespace flocksim
