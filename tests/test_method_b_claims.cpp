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

// The default separation (parent_hold 8 m, max_change 1.25 m/s, floor 3 m,
// docs/method-b.md §11) keeps open migration's time to goal within issue 21's
// 10 % of flocksim mode without it. Same seeds: 162.12 s against 152.56 s
// (+6.3 %); the same runs with parent_hold 0 take 184.0 s (+20.6 %), so the
// bound can fail. (Before leader_from_heartbeats: 163.6, 153.0 and 183.24 s.)
TEST(MethodBSeparationClaims, OpenMigrationTimeToGoalWithinTenPercent) {
  double on_time = 0.0, off_time = 0.0, unheld_time = 0.0;
  const Outcome on = fly("baselines/compare/open_migration", 25, true, {}, &on_time);
  const Outcome off = fly("baselines/compare/open_migration", 25, false, {}, &off_time);
  const Outcome unheld =
      fly("baselines/compare/open_migration", 25, true, {{"leader_flocking.separation.parent_hold", "0"}}, &unheld_time);
  EXPECT_EQ(on.successes, 25);
  EXPECT_EQ(on.contacts, 0);
  EXPECT_EQ(off.successes, 25);
  EXPECT_EQ(unheld.successes, 25);
  ASSERT_GT(off_time, 0.0);
  EXPECT_NEAR(on_time, 162.12, 1e-9);
  EXPECT_NEAR(off_time, 152.56, 1e-9);
  EXPECT_LT(on_time, 1.10 * off_time) << on_time << " s against " << off_time << " s";
  // Without the hold, standing robots back away from their parents and the
  // gatherings drag on: the bound above is the hold's doing.
  EXPECT_NEAR(unheld_time, 184.0, 1e-9);
  EXPECT_GT(unheld_time, 1.10 * off_time) << unheld_time << " s against " << off_time << " s";
}

// A follower cut off from the tree heads for its estimate of the leader
// (docs/method-b.md §5 item 5). Open migration's one failure at the default
// batch seed (run 114): follower 2's estimate, dead-reckoned since it last
// sensed the leader, was about 15 m off; it arrived there at step 161 out of
// everyone's F_R and stood until the time limit while the leader waited for
// it. Re-based on a neighbour's heartbeat naming the leader as parent
// (`leader_from_heartbeats`), the same run reaches the goal.
TEST(MethodBSeparationClaims, CutOffFollowerRejoinsThroughANeighboursHeartbeat) {
  const std::uint64_t seed = batch_run_seed(1, 114);
  ASSERT_EQ(seed, 16920227410506246481ULL);
  const auto run = [&](const char* value) {
    return run_once(load_scenario_file(test_util::source_path("scenarios/baselines/compare/open_migration.yaml"),
                                       {{"leader_flocking.leader_from_heartbeats", value}}),
                    seed);
  };
  const RunSummary on = run("on");
  EXPECT_TRUE(on.success);
  EXPECT_EQ(on.end_reason, "goal");
  EXPECT_EQ(on.robot_contacts, 0);
  const RunSummary off = run("off");
  EXPECT_FALSE(off.success);
  EXPECT_EQ(off.end_reason, "time_limit");
}

}  // namespace
}  // namespace flocksim
