// Method B keeps the robots' bodies apart in flocksim mode (issue 21,
// docs/method-b.md §11): a fixed-seed subset of the 200-run benchmark of
// scripts/method_b_contacts.sh, every shipped Kim scenario and both 3D
// compare worlds (0.5 m bodies). Deterministic, so the counts are exact.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

#include "flocksim/batch.hpp"
#include "flocksim/scenario.hpp"
#include "flocksim/simulation.hpp"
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

// The default separation (docs/method-b.md §11) keeps open migration's time
// to goal within issue 21's 10 % of flocksim mode without it. Same seeds:
// 157.32 s against 152.56 s (+3.1 %). The pull toward the leader is what
// holds the formation together: from 8 m instead of 7 m the swarm spreads past
// η·F_R, gathering follows gathering and the runs take 212.16 s (+39 %), so the
// bound can fail. The parent hold's share: 166.36 s without it (+9.0 %).
// (Before the braking prediction, the leader's room, floor 4 m and pull from
// 7 m: 162.12 s, and 184.0 s without the hold.)
TEST(MethodBSeparationClaims, OpenMigrationTimeToGoalWithinTenPercent) {
  double on_time = 0.0, off_time = 0.0, spread_time = 0.0, unheld_time = 0.0;
  const char* world = "baselines/compare/open_migration";
  const Outcome on = fly(world, 25, true, {}, &on_time);
  const Outcome off = fly(world, 25, false, {}, &off_time);
  const Outcome spread = fly(world, 25, true, {{"leader_flocking.separation.leader_radius", "8"}}, &spread_time);
  const Outcome unheld = fly(world, 25, true, {{"leader_flocking.separation.parent_hold", "0"}}, &unheld_time);
  EXPECT_EQ(on.successes, 25);
  EXPECT_EQ(on.contacts, 0);
  EXPECT_EQ(off.successes, 25);
  EXPECT_EQ(spread.successes, 25);
  EXPECT_EQ(unheld.successes, 25);
  ASSERT_GT(off_time, 0.0);
  EXPECT_NEAR(on_time, 157.32, 1e-9);
  EXPECT_NEAR(off_time, 152.56, 1e-9);
  EXPECT_LT(on_time, 1.10 * off_time) << on_time << " s against " << off_time << " s";
  EXPECT_NEAR(spread_time, 212.16, 1e-9);
  EXPECT_GT(spread_time, 1.10 * off_time) << spread_time << " s against " << off_time << " s";
  EXPECT_NEAR(unheld_time, 166.36, 1e-9);
  EXPECT_GT(unheld_time, on_time);
}

// The chance that noise N(0, 2σ²I) (two robots' σ per axis) added to a
// predicted offset of length p leaves the centres closer than c: the
// noncentral chi distribution of 3 degrees of freedom below c, by the midpoint
// rule (its density vanishes at 0 and is smooth).
double contact_chance(double p, double c, double sigma) {
  const double s = std::sqrt(2.0) * sigma;
  if (p > c + 7.0 * s) return 0.0;  // beyond, below 10⁻¹⁰
  constexpr int kNodes = 64;
  double sum = 0.0;
  for (int k = 0; k < kNodes; ++k) {
    const double r = c * (k + 0.5) / kNodes;
    const double density = p > 1e-9 ? r / (p * s * std::sqrt(2.0 * std::numbers::pi)) *
                                           (std::exp(-(r - p) * (r - p) / (2 * s * s)) - std::exp(-(r + p) * (r + p) / (2 * s * s)))
                                     : std::sqrt(2.0 / std::numbers::pi) * r * r / (s * s * s) * std::exp(-r * r / (2 * s * s));
    sum += density;
  }
  return sum * c / kNodes;
}

struct Exposure {
  double expected = 0.0;  // Σ over pair-steps of contact_chance of the commanded (noise-free) offset
  long long contacts = 0;  // contact onsets counted by the engine
};

// The contact onsets the process noise is expected to cause, from where the
// commands alone would take each pair in each step: a continuous measure of
// the separation's margin, so a change of rate shows in a few hundred runs
// where counting onsets (about one per 1,500 runs before this) needs 10⁴.
Exposure expose(const std::string& scenario, int runs, std::uint64_t batch_seed,
                const std::vector<ScenarioOverride>& sets = {}) {
  const Scenario s = load_scenario_file(test_util::source_path("scenarios/" + scenario + ".yaml"), sets);
  const double dt = s.model.dt, sigma = s.model.process_noise_sigma;
  Exposure e;
  for (int run = 0; run < runs; ++run) {
    Simulation sim(s.model, batch_run_seed(batch_seed, run));
    while (!sim.finished()) {
      const std::vector<Vec3> before = sim.positions();
      sim.step();
      const std::vector<Vec3>& v = sim.velocities();
      for (std::size_t i = 0; i < before.size(); ++i)
        for (std::size_t j = i + 1; j < before.size(); ++j) {
          const double p = ((before[i] + dt * v[i]) - (before[j] + dt * v[j])).norm();
          e.expected += contact_chance(p, s.model.robots[i].body_radius + s.model.robots[j].body_radius, sigma);
        }
    }
    e.contacts += sim.metrics().robot_contacts;
  }
  return e;
}

TEST(MethodBSeparationClaims, ContactChanceIsTheNoncentralChiDistribution) {
  // At p = 0 the chance is that of a Maxwell variable below c; far away, none.
  const double s = std::sqrt(2.0) * 0.5;
  const double maxwell = std::erf(1.0 / (s * std::sqrt(2.0))) -
                         std::sqrt(2.0 / std::numbers::pi) * (1.0 / s) * std::exp(-1.0 / (2 * s * s));
  EXPECT_NEAR(contact_chance(0.0, 1.0, 0.5), maxwell, 1e-5);
  EXPECT_NEAR(contact_chance(1e-6, 1.0, 0.5), maxwell, 1e-5);
  EXPECT_EQ(contact_chance(20.0, 1.0, 0.5), 0.0);
  // Monotone in p, and 6·10⁻⁴ at 3 m: a pair held at the old 3 m floor (2·10⁻⁶ at 4 m).
  // (The 2,000-node rule gives 6.1662·10⁻⁴ and 2.3419·10⁻⁶.)
  EXPECT_NEAR(contact_chance(3.0, 1.0, 0.5), 6.1662e-4, 1e-6);
  EXPECT_NEAR(contact_chance(4.0, 1.0, 0.5), 2.3419e-6, 1e-8);
  EXPECT_GT(contact_chance(3.0, 1.0, 0.5), contact_chance(3.5, 1.0, 0.5));
  EXPECT_LT(contact_chance(5.0, 1.0, 0.5), 1e-8);
}

// Held-out batch seed 7 (the claims above use 21, the docs' table 1): 100
// runs of each of the six scenarios, 600 in all. The defaults (the braking
// prediction, the leader's room, floor 4 m, pull from 7 m; docs/method-b.md
// §11) expect 0.017 onsets in them, about 0.4 per 14,400 runs (measured 0 in
// 28,800 runs at 24 batch seeds); the previous defaults expect 0.39 (9.3 per
// 14,400; measured 10).
TEST(MethodBSeparationClaims, NoiseIsExpectedToCauseAContactInFewerThanOneIn30000Runs) {
  const char* scenarios[] = {"kim2023/scenario1", "kim2023/scenario2", "kim2023/scenario3",
                             "kim2023/scenario4", "baselines/compare/kim3d", "baselines/compare/open_migration"};
  const auto total = [&](const std::vector<ScenarioOverride>& sets) {
    Exposure sum;
    for (const char* scenario : scenarios) {
      const Exposure e = expose(scenario, 100, 7, sets);
      sum.expected += e.expected;
      sum.contacts += e.contacts;
    }
    return sum;
  };
  const Exposure now = total({});
  EXPECT_EQ(now.contacts, 0);
  EXPECT_LT(now.expected, 0.02) << "expected onsets in 600 runs";
  const Exposure before = total({{"leader_flocking.separation.predict_braking", "off"},
                                 {"leader_flocking.separation.leader_room", "off"},
                                 {"leader_flocking.separation.floor", "3"},
                                 {"leader_flocking.separation.leader_radius", "6"}});
  EXPECT_GT(before.expected, 0.2) << "expected onsets in 600 runs";
}

// A follower cut off from the tree heads for its estimate of the leader
// (docs/method-b.md §5 item 5). Dead-reckoned alone, the estimate drifts with
// both robots' noise, and a follower can arrive at an empty place out of
// everyone's F_R and stay there while the leader gathers for it: open
// migration's one failure over batch seeds 1, 5, 7, 11, 13, 17 and 21 with
// `leader_from_heartbeats` off (batch seed 7, run 94: robot 7, without a
// parent, 33 m from the leader at the stall). Re-based on a neighbour's
// heartbeat naming the leader as parent, the same run reaches the goal.
// (Before the braking prediction and the leader's room it was run 114 of
// batch seed 1.)
TEST(MethodBSeparationClaims, CutOffFollowerRejoinsThroughANeighboursHeartbeat) {
  const std::uint64_t seed = batch_run_seed(7, 94);
  ASSERT_EQ(seed, 15674337383756795460ULL);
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
  EXPECT_EQ(off.end_reason, "stalled");
}

}  // namespace
}  // namespace flocksim
