// Method A's claim (Cheng & Wang 2020, Figs. 8–9): after the obstacles the
// flock's headings converge — without any robot or obstacle contact. Asserted
// for flocksim mode on fixed-seed subsets of the 200-run tables of
// docs/reproduction.md (scripts/reproduction_modes.py regenerates those) and of
// the generated family of tests/method_a_family.hpp; paper mode's failure to
// converge is asserted too, so the claim tests cannot pass trivially.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <string>
#include <vector>

#include "flocksim/batch.hpp"
#include "flocksim/scenario.hpp"
#include "method_a_family.hpp"
#include "test_helpers.hpp"

using namespace flocksim;

namespace {

constexpr double kAligned = 15.0;  // deg: the "headings agree" bound at the end

struct Rates {
  int runs = 0, completed = 0, aligned = 0, robot_contact = 0, obstacle_contact = 0;
  double median = 0.0;  // deg, over completed runs
  std::vector<std::string> misaligned;
};

Rates rates(const Scenario& s, int runs, std::uint64_t seed) {
  const McSummary mc = run_batch(s, runs, seed, 2);
  Rates r;
  std::vector<double> spreads;
  for (const auto& run : mc.per_run) {
    ++r.runs;
    r.robot_contact += run.robot_contacts > 0;
    r.obstacle_contact += run.collisions > 0;
    if (run.end_reason != "time_limit") continue;  // ended by a contact: no final flock
    ++r.completed;
    const double h = run.value_of("heading_spread_deg_final");
    spreads.push_back(h);
    if (h <= kAligned)
      ++r.aligned;
    else
      r.misaligned.push_back(fmt::format("seed {} {:.1f}°", run.seed, h));
  }
  if (!spreads.empty()) {
    std::sort(spreads.begin(), spreads.end());
    const std::size_t n = spreads.size();
    r.median = n % 2 ? spreads[n / 2] : 0.5 * (spreads[n / 2 - 1] + spreads[n / 2]);
  }
  return r;
}

std::string list(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += x + "; ";
  return s;
}

Scenario cheng(const std::string& name, const std::vector<std::string>& sets) {
  std::vector<ScenarioOverride> o;
  for (const auto& s : sets) o.push_back(parse_override(s));
  return load_scenario_file(test_util::source_path("scenarios/cheng2020/" + name + ".yaml"), o);
}

// The first 40 seeds of each 200-run table (same batch seed, so the same runs).
constexpr int kRuns = 40;

}  // namespace

TEST(MethodAClaims, MobilesimHeadingsConvergeInFlocksimMode) {
  const Rates r = rates(cheng("mobilesim", {"sa_flocking.mode=flocksim"}), kRuns, 1);
  EXPECT_EQ(r.robot_contact, 0);
  EXPECT_EQ(r.obstacle_contact, 0);
  EXPECT_EQ(r.completed, kRuns);
  // The 190/200 and median 5°, on 40 of those runs (measured 40/40, median 3.0°, worst 7.6°;
  // 39/40 before speed_headroom).
  EXPECT_GE(r.aligned, 39) << list(r.misaligned);
  EXPECT_LE(r.median, 5.0);
}

TEST(MethodAClaims, MigrationHeadingsConvergeInFlocksimMode) {
  const Rates r = rates(cheng("migration", {}), kRuns, 1);
  EXPECT_EQ(r.robot_contact, 0);
  EXPECT_EQ(r.obstacle_contact, 0);
  EXPECT_EQ(r.completed, kRuns);
  EXPECT_GE(r.aligned, 36) << list(r.misaligned);  // 180/200
}

TEST(MethodAClaims, PaperModeDoesNotConverge) {
  // The measured failure of the published laws (docs/method-a.md §11): the
  // claims above are the alignment law's, not the scenario's.
  const Rates r = rates(cheng("mobilesim", {"sa_flocking.mode=paper", "sa_flocking.k_w=1", "sa_flocking.rho_min=0.05",
                                            "sa_flocking.obstacle_distance=centre", "sa_flocking.obstacle_cluster_gap=0"}),
                        20, 1);
  EXPECT_LE(r.aligned, 4);
  EXPECT_GT(r.median, 15.0);
}

namespace {
// The generated family (tests/method_a_family.hpp): lines, grids, Vs and disks of
// 3–30 robots, half among obstacles, half with the paper's proposal; at least
// kFamilySteps periods, longer where the formation needs it to contract.
constexpr int kFamilyCases = 32, kFamilySteps = 300;

void print(const char* name, const method_a_family::Tally& t) {
  std::printf("[family] %-16s %d runs: <= 15° in %d, median %.1f°, robot contact in %d, obstacle contact in %d, "
              "min centre distance %.3f m\n",
              name, t.runs, t.aligned(), t.median_spread(), t.robot_contact_runs, t.obstacle_contact_runs,
              t.min_interrobot);
}
}  // namespace

TEST(MethodAClaims, FamilyHeadingsConvergeInFlocksimMode) {
  // Each case runs long enough to contract (method_a_family::contraction_horizon: the
  // measured closing speed of the flock's radius, 7 mm/s, and packed radius 0.5 m·√n;
  // 300 to 2869 periods), since a 22-robot line spanning 24 m cannot close up in the
  // paper's 350 periods.
  const auto cases = method_a_family::generate(kFamilyCases, 2026, kFamilySteps, "", true);
  const auto t = method_a_family::run(cases, 1, 2, {"sa_flocking.mode=flocksim"});
  print("flocksim", t);
  EXPECT_EQ(t.robot_contact_runs, 0) << list(t.failures);
  EXPECT_EQ(t.obstacle_contact_runs, 0);
  // Measured 31/32 within 15°, median 3.3° (before alignment_reach and speed_headroom 31/32, 2.7°;
  // alignment_stalled off: 28/32, 4.3°; alignment_blocked off as well: 26/32, 5.3°). The one
  // failure is case 28, a line of 21 the headroom leaves at 29.5° (12.1° without it); the 96-case
  // family (scripts/method_a_family.sh) is 93/96, median 3.5° (docs/method-a.md §11, "What remains").
  EXPECT_GE(t.aligned(), 31) << list(t.misaligned);
  EXPECT_LE(t.median_spread(), 5.0);
}

// One family case (its index among the first `index + 1`, checked by its label) run with a
// flocksim-mode rule on and with `off` turning it off: no contact either way, misaligned without
// the rule, within `on_limit` degrees with it.
namespace {
void expect_rule_aligns(int index, const std::string& label, const std::string& off, double on_limit) {
  const auto cases = method_a_family::generate(index + 1, 2026, kFamilySteps, "", true);
  const method_a_family::Case& c = cases.at(static_cast<std::size_t>(index));
  ASSERT_NE(c.label.find(label), std::string::npos) << c.label;
  const auto on = method_a_family::run({c}, 1, 2, {"sa_flocking.mode=flocksim"});
  const auto without = method_a_family::run({c}, 1, 2, {"sa_flocking.mode=flocksim", off});
  EXPECT_EQ(on.robot_contact_runs + on.obstacle_contact_runs, 0);
  EXPECT_EQ(without.robot_contact_runs + without.obstacle_contact_runs, 0);
  EXPECT_GT(without.spreads.at(0), kAligned);
  EXPECT_LE(on.spreads.at(0), on_limit);
}
}  // namespace

// The smallest of the grids the paper's proposal drives onto an obstacle pair (family case 1, 8
// robots, 300 periods): the robots the obstacles stop keep the headings they arrived with unless
// alignment_stalled turns them (docs/method-a.md §11, "Stalled beside an obstacle"). Measured:
// 16.0° off, 3.9° on, no contact either way.
TEST(MethodAClaims, RobotsStoppedBesideAnObstacleTurnToTheFlock) {
  expect_rule_aligns(1, "grid of 8", "sa_flocking.alignment_stalled=off", 5.0);
}

// A symmetric flock without a c-agent (family case 42 of the 96, a V of 10, 622 periods): the
// search re-forms the lattice for ever, and its 0.4–1.6 m targets swing the headings with it unless
// alignment_reach bends the aim by at most atan(1/16) (docs/method-a.md §11, "Re-forming lattice").
// Measured: 23.3° with alignment_reach=0 (17.1° before speed_headroom too), 6.2° on, no contact.
TEST(MethodAClaims, SymmetricFlockWithoutObjectiveKeepsItsHeading) {
  expect_rule_aligns(42, "V of 10 robots", "sa_flocking.alignment_reach=0", 10.0);
}

// A line of 8 with the paper's proposal (family case 88, 791 periods): eq. (17) ratchets every robot
// to v_max, and the front robot, never settled, keeps its heading ahead of a flock that cannot
// catch up; speed_headroom 0.8 leaves the others the speed to close in (docs/method-a.md §11).
// Measured: 35.5° with speed_headroom=1, 9.4° at the default, no contact either way.
TEST(MethodAClaims, SpeedHeadroomLetsALineCloseOnItsFrontRobot) {
  expect_rule_aligns(88, "line of 8 robots", "sa_flocking.speed_headroom=1", kAligned);
}

// Measures the same family without the alignment law (by hand, with
// --gtest_also_run_disabled_tests; docs/method-a.md §11).
TEST(MethodAClaims, DISABLED_FamilyWithoutAlignment) {
  const auto cases = method_a_family::generate(kFamilyCases, 2026, kFamilySteps);
  print("alignment off", method_a_family::run(cases, 1, 2, {"sa_flocking.mode=flocksim", "sa_flocking.alignment=off"}));
  print("paper", method_a_family::run(cases, 1, 2, {"sa_flocking.mode=paper"}));
}

// Per-case measurement of the family (by hand, with --gtest_also_run_disabled_tests):
// FAMILY_SETS holds ';'-separated --set overrides added to flocksim mode, FAMILY_STEPS
// the horizon in periods (default: each case's contraction_horizon), FAMILY_MATCH a label substring, FAMILY_DUMP set
// prints each scenario, FAMILY_CASES the family's size (default 32). scripts/method_a_family.sh runs it. docs/method-a.md §11.
TEST(MethodAClaims, DISABLED_FamilyPerCase) {
  const char* sets = std::getenv("FAMILY_SETS");
  const char* steps = std::getenv("FAMILY_STEPS");
  std::vector<std::string> o{"sa_flocking.mode=flocksim"};
  for (std::string rest = sets ? sets : ""; !rest.empty();) {
    const auto cut = rest.find(';');
    if (const std::string one = rest.substr(0, cut); !one.empty()) o.push_back(one);
    rest = cut == std::string::npos ? "" : rest.substr(cut + 1);
  }
  // FAMILY_CASES: a larger family from the same seed (its first 32 cases are the claims test's).
  const char* count = std::getenv("FAMILY_CASES");
  const int n_cases = count ? std::atoi(count) : kFamilyCases;
  const auto cases = steps ? method_a_family::generate(n_cases, 2026, std::atoi(steps))
                           : method_a_family::generate(n_cases, 2026, kFamilySteps, "", true);
  method_a_family::Tally all;
  const char* match = std::getenv("FAMILY_MATCH");  // only the cases whose label contains it
  for (const auto& c : cases) {
    if (match && c.label.find(match) == std::string::npos) continue;
    if (std::getenv("FAMILY_DUMP")) std::printf("%s\n", c.yaml.c_str());  // the scenario, for flocksim run
    const auto t = method_a_family::run({c}, 1, 2, o);
    std::printf("[case] %-75s %6.1f° robot %d obstacle %d min %.3f R %.2f cluster %.2f v %.1f\n", c.label.c_str(),
                t.spreads.at(0), t.robot_contact_runs, t.obstacle_contact_runs, t.min_interrobot, t.radii.at(0),
                t.clusters.at(0), 1000.0 * t.speeds.at(0));
    all.runs += t.runs;
    all.robot_contact_runs += t.robot_contact_runs;
    all.obstacle_contact_runs += t.obstacle_contact_runs;
    all.min_interrobot = std::min(all.min_interrobot, t.min_interrobot);
    all.spreads.push_back(t.spreads.at(0));
  }
  print("per case", all);
}
