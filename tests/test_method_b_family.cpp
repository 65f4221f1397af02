// Method B on generated layouts nobody shipped: the whole swarm (N = 10, Kim's
// scenario 1 robots) to goals above, below and beside spheres and boxes, and
// straight above or below the start (issue 9 item 1). CirclingPlane.* in
// test_leader_flocking flies the guidance alone; this family runs the full
// simulator, followers, gathering and all, in both modes.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <map>
#include <string>

#include <fmt/format.h>

#include "flocksim/batch.hpp"
#include "flocksim/core.hpp"
#include "flocksim/scenario.hpp"

namespace flocksim {
namespace {

enum class Layout { GoalAbove, GoalBelow, GoalBeside, StartAbove, StartBelow };
constexpr Layout kLayouts[] = {Layout::GoalAbove, Layout::GoalBelow, Layout::GoalBeside, Layout::StartAbove,
                               Layout::StartBelow};

const char* name(Layout l) {
  switch (l) {
    case Layout::GoalAbove: return "goal above";
    case Layout::GoalBelow: return "goal below";
    case Layout::GoalBeside: return "goal beside";
    case Layout::StartAbove: return "straight above start";
    case Layout::StartBelow: return "straight below start";
  }
  return "?";
}

struct Case {
  Layout layout;
  std::string yaml;
};

// One obstacle of half-size `r` (sphere radius or box half-edge) at `c`, YAML flow.
std::string obstacle(bool box, const Vec3& c, double r) {
  if (!box) return fmt::format("sphere: {{center: [{}, {}, {}], radius: {}}}", c.x(), c.y(), c.z(), r);
  return fmt::format("box: {{min: [{}, {}, {}], max: [{}, {}, {}]}}", c.x() - r, c.y() - r, c.z() - r, c.x() + r,
                     c.y() + r, c.z() + r);
}

// A layout with the start at the origin. `gap` is the goal's distance from the
// obstacle's surface along the vertical (or horizontal, beside), m: more than
// the leader's circling threshold R_c = 24 m, so the goal is reachable.
Case make_case(Layout layout, bool box, double r, double sigma, Rng& rng) {
  const double gap = 30.0 + 10.0 * rng.uniform();
  const double heading = 2.0 * std::numbers::pi * rng.uniform();  // horizontal direction of the goal
  const Vec3 h(std::cos(heading), std::sin(heading), 0.0);
  const double reach = 150.0 + 60.0 * rng.uniform();  // horizontal distance start → goal, m
  Vec3 goal = Vec3::Zero(), centre = Vec3::Zero();
  switch (layout) {
    case Layout::GoalAbove:  // D in the obstacle's vertical shadow, above it
      goal = reach * h + Vec3(0, 0, 40.0 + 40.0 * rng.uniform());
      centre = goal - Vec3(0, 0, r + gap);
      break;
    case Layout::GoalBelow:
      goal = reach * h + Vec3(0, 0, -40.0 - 40.0 * rng.uniform());
      centre = goal + Vec3(0, 0, r + gap);
      break;
    case Layout::GoalBeside:  // the obstacle on the line, the goal past its side
      goal = reach * h + Vec3(0, 0, -30.0 + 60.0 * rng.uniform());
      centre = goal - (r + gap) * h;
      break;
    case Layout::StartAbove:  // d vertical: N = (d₂, −d₁, 0) is zero
    case Layout::StartBelow: {
      const double up = layout == Layout::StartAbove ? 1.0 : -1.0;
      const double height = 160.0 + 60.0 * rng.uniform();
      goal = Vec3(0, 0, up * height);
      const double off = 3.0 * rng.uniform();  // exactly on the line, or nearly
      centre = Vec3(off * std::cos(heading), off * std::sin(heading), up * 0.5 * height);
      break;
    }
  }
  std::string yaml = fmt::format(R"(name: family
controller: leader_flocking
time: {{dt: 1.0, max_steps: 1500}}
world:
  obstacles:
    - {}
swarm:
  count: 10
  max_speed: 3.0
  body_radius: 0.5
  process_noise_sigma: {}
  deployment: {{leader: [0, 0, 0], follower_half_width: 5.0}}
mission: {{goal: [{}, {}, {}], goal_tolerance: 3.0}}
leader_flocking: {{follower_range: 10, leader_range: 20, eta: 1.0, epsilon: 1.0, sonar_range: 40,
                  meeting_distance: 3.0, circling_speed: 3.0}}
)",
                                 obstacle(box, centre, r), sigma, goal.x(), goal.y(), goal.z());
  return {layout, std::move(yaml)};
}

std::vector<Case> family() {
  Rng rng(derive_seed(20261215, 0));
  std::vector<Case> cases;
  for (Layout layout : kLayouts)
    for (bool box : {false, true})
      for (double r : {15.0, 25.0})
        for (double sigma : {0.0, 0.5}) cases.push_back(make_case(layout, box, r, sigma, rng));
  return cases;  // 5 layouts × 2 shapes × 2 sizes × 2 noise levels = 40
}

struct Rates {
  std::map<Layout, int> reached, stalled, runs;
  int total_reached = 0, total = 0, collisions = 0;
  long long robot_contacts = 0;  // onsets, 0.5 m bodies
};

Rates fly(const std::string& mode, int runs_per_case) {
  Rates out;
  for (const Case& c : family()) {
    const Scenario s = load_scenario_text(c.yaml, "family", {{"leader_flocking.mode", mode}});
    const McSummary mc = run_batch(s, runs_per_case, 7, 2);
    out.reached[c.layout] += mc.successes;
    out.runs[c.layout] += mc.runs;
    out.total_reached += mc.successes;
    out.total += mc.runs;
    out.collisions += mc.runs_with_collision;
    out.robot_contacts += mc.robot_contacts_total;
    const auto st = mc.end_reasons.find("stalled");
    if (st != mc.end_reasons.end()) out.stalled[c.layout] += st->second;
  }
  std::printf("  %-7s %lld robot contact onsets\n", mode.c_str(), out.robot_contacts);
  for (Layout l : kLayouts)
    std::printf("  %-7s %-22s %3d/%-3d reached, %3d stalled\n", mode.c_str(), name(l), out.reached[l], out.runs[l],
                out.stalled[l]);
  return out;
}

// The family and its seeds are fixed, so the runs are deterministic: each test
// asserts the rates measured (and reported in docs/method-b.md, "The whole
// swarm on a generated family") exactly, so any regression fails.
TEST(MethodBFamily, FlocksimReachesGoalsAboveBelowAndBesideObstacles) {
  const Rates r = fly("flocksim", 5);
  ASSERT_EQ(r.total, 200);
  // 200/200 before the body separation and with today's (docs/method-b.md
  // §11); its first version stalled one goal-above run (199/200), two
  // followers backed away from the tree while it formed and were cut off.
  EXPECT_EQ(r.total_reached, 200) << "docs/method-b.md: 200/200";
  for (Layout l : kLayouts) {
    EXPECT_EQ(r.reached.at(l), 40) << name(l) << " of 40";
    EXPECT_EQ(r.stalled.count(l) ? r.stalled.at(l) : 0, 0) << name(l);
  }
  EXPECT_EQ(r.collisions, 0);
  // The bodies (0.5 m) kept apart on layouts nobody shipped (docs/method-b.md
  // §11); paper mode's point agents pass through each other (18,886 onsets in
  // its 80 runs below).
  EXPECT_EQ(r.robot_contacts, 0) << "robot-robot contact onsets";
}

TEST(MethodBFamily, PaperLivelocksInTheVerticalShadowAndSaysStalled) {
  const Rates r = fly("paper", 2);
  ASSERT_EQ(r.total, 80);
  // Kim's rule as printed: r_C reverses across the goal's vertical (docs/method-b.md):
  // 56/80 reached, goal above 11/16 (5 stalled), straight above the start 0/16 (13 stalled).
  EXPECT_EQ(r.total_reached, 56);
  EXPECT_GT(r.robot_contacts, 0) << "paper mode's agents are points";
  const std::map<Layout, std::pair<int, int>> measured = {  // reached, stalled of 16
      {Layout::GoalAbove, {11, 5}}, {Layout::GoalBelow, {16, 0}}, {Layout::GoalBeside, {14, 2}},
      {Layout::StartAbove, {0, 13}}, {Layout::StartBelow, {15, 1}}};
  for (const auto& [l, want] : measured) {
    EXPECT_EQ(r.reached.at(l), want.first) << name(l);
    EXPECT_EQ(r.stalled.count(l) ? r.stalled.at(l) : 0, want.second) << name(l) << ": a livelock must end as stalled";
  }
}

}  // namespace
}  // namespace flocksim
