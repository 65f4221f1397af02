// Hostile scenario input replayed through the fuzzer's own body
// (fuzz/exercise_scenario.hpp): every file of tests/data/fuzz/ must load or be
// rejected with a located reason, never crash, hang or throw anything else;
// and each file's specific expected rejection is asserted below. A hang is
// caught by the suite's ctest TIMEOUT (tests/CMakeLists.txt), not by a clock
// here: the suite runs under ASan next to others.
#include <gtest/gtest.h>
#include <gmock/gmock.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "exercise_overrides.hpp"
#include "exercise_scenario.hpp"

namespace flocksim {
namespace {

using ::testing::HasSubstr;

std::filesystem::path fuzz_dir() { return std::filesystem::path(FLOCKSIM_TEST_DATA) / "fuzz"; }

std::string read(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

std::string all(const std::vector<ScenarioIssue>& issues) {
  std::string out;
  for (const auto& i : issues) out += i.str() + "\n";
  return out;
}

const ScenarioIssue* find_issue(const std::vector<ScenarioIssue>& issues, const std::string& key_path) {
  for (const auto& issue : issues)
    if (issue.key_path == key_path) return &issue;
  return nullptr;
}

/// Runs `text` as the fuzzer does and expects a rejection; returns its issues.
std::vector<ScenarioIssue> rejected(const std::string& text) {
  const fuzz::Outcome outcome = fuzz::exercise_scenario(text);
  EXPECT_EQ(outcome.violation, "");
  EXPECT_FALSE(outcome.loaded) << "loaded but should have been rejected";
  EXPECT_FALSE(outcome.issues.empty());
  return outcome.issues;
}

/// Expects an issue at `key_path` whose message contains `text`.
void expect_issue(const std::vector<ScenarioIssue>& issues, const std::string& key_path, const std::string& text) {
  const ScenarioIssue* issue = find_issue(issues, key_path);
  ASSERT_NE(issue, nullptr) << "no issue at '" << key_path << "' in:\n" << all(issues);
  EXPECT_THAT(issue->message, HasSubstr(text)) << all(issues);
}

TEST(FuzzRegressions, EveryFileLoadsOrIsRejectedWithIssues) {
  int checked = 0;
  for (const auto& entry : std::filesystem::directory_iterator(fuzz_dir())) {
    if (entry.path().extension() != ".yaml") continue;
    SCOPED_TRACE(entry.path().string());
    const fuzz::Outcome outcome = fuzz::exercise_scenario(read(entry.path()));
    EXPECT_EQ(outcome.violation, "");
    EXPECT_TRUE(outcome.loaded || !outcome.issues.empty()) << "rejected without an issue";
    for (const ScenarioIssue& issue : outcome.issues) EXPECT_FALSE(issue.message.empty());
    ++checked;
  }
  EXPECT_GE(checked, 10);  // a lost or misplaced directory must fail, not pass empty
}

// stray_comma.yaml: the fuzzer's first find, a timeout with memory growing
// without bound: yaml-cpp 0.7 never consumes a ',' at document level, so
// YAML::LoadAll collected empty documents forever.
TEST(FuzzRegressions, StrayCommaIsMalformedYamlAtTheComma) {
  const auto issues = rejected(read(fuzz_dir() / "stray_comma.yaml"));
  ASSERT_EQ(issues.size(), 1u) << all(issues);
  EXPECT_EQ(issues[0].file, "fuzz.yaml");
  EXPECT_EQ(issues[0].line, 3);
  EXPECT_EQ(issues[0].column, 1);
  EXPECT_EQ(issues[0].key_path, "");
  EXPECT_THAT(issues[0].message, HasSubstr("malformed YAML: unexpected ','"));
}

// Same parser state reached after a complete flow list and after an explicit
// end of document: each must stop at its comma instead of looping.
TEST(FuzzRegressions, CommaAfterAFlowListOrADocumentEndIsMalformedYaml) {
  const auto after_list = rejected("[1], [2]\n");
  ASSERT_EQ(after_list.size(), 1u) << all(after_list);
  EXPECT_EQ(after_list[0].line, 1);
  EXPECT_EQ(after_list[0].column, 4);
  EXPECT_THAT(after_list[0].message, HasSubstr("unexpected ','"));

  const auto after_end = rejected("swarm: {count: 4}\n...\n,\n");
  ASSERT_EQ(after_end.size(), 1u) << all(after_end);
  EXPECT_EQ(after_end[0].line, 3);
  EXPECT_THAT(after_end[0].message, HasSubstr("unexpected ','"));
}

// Counting documents without LoadAll must still count them all.
TEST(FuzzRegressions, SecondDocumentIsStillReportedWhereItStarts) {
  const auto issues = rejected("swarm: {count: 4}\n---\nname: two\n---\n");
  ASSERT_EQ(issues.size(), 1u) << all(issues);
  EXPECT_EQ(issues[0].line, 2);
  EXPECT_THAT(issues[0].message, HasSubstr("expected one YAML document, found 3"));
}

// degenerate_polygons.yaml: found by the fuzzer as an escaping
// std::invalid_argument; each shape is now an issue at its own key.
TEST(FuzzRegressions, DegeneratePolygonsAreRejectedAtTheirShape) {
  const auto issues = rejected(read(fuzz_dir() / "degenerate_polygons.yaml"));
  ASSERT_EQ(issues.size(), 3u) << all(issues);
  const std::string reason = "has no distinct, finite vertices in double precision";
  expect_issue(issues, "world.obstacles[0].regular_polygon", reason);
  // Since issue 26 the declared ranges refuse the far centre and the huge
  // rotation at their keys first; a tiny size still needs the vertex check.
  expect_issue(issues, "world.obstacles[1].rectangle.center[0]", "must be in [-1000000, 1000000]");
  expect_issue(issues, "world.obstacles[2].regular_polygon.rotation_deg", "must be in [-360, 360]");
  EXPECT_EQ(find_issue(issues, "world.obstacles[0].regular_polygon")->line, 8);
}

// obstacle_at_origin.yaml: defaults that are never used are not checked
// against the obstacles.
TEST(FuzzRegressions, UnusedDefaultPointsAreNotCheckedAgainstObstacles) {
  const fuzz::Outcome planar = fuzz::exercise_scenario(read(fuzz_dir() / "obstacle_at_origin.yaml"));
  EXPECT_EQ(planar.violation, "");
  EXPECT_TRUE(planar.loaded) << all(planar.issues);
  EXPECT_TRUE(planar.simulated) << all(planar.issues);

  // Method B with explicit positions: the leader starts at the last one.
  const Scenario s = load_scenario_text(
      "world: {obstacles: [{sphere: {center: [0, 0, 0], radius: 1}}]}\n"
      "swarm: {count: 2, deployment: {positions: [[5, 0, 0], [6, 0, 0]]}}\n"
      "mission: {goal: [200, 200, 200]}\n");
  EXPECT_TRUE(s.model.deployment.leader_position.isApprox(Vec3(6, 0, 0)));
  // Still checked where they are used: no positions, or a goal written.
  const auto drawn = rejected(
      "world: {obstacles: [{sphere: {center: [0, 0, 0], radius: 1}}]}\n"
      "swarm: {count: 2}\nmission: {goal: [0, 0, 0.5]}\n");
  expect_issue(drawn, "swarm.deployment.leader", "is inside obstacle world.obstacles[0] (got [0, 0, 0] by default)");
  expect_issue(drawn, "mission.goal", "is inside obstacle world.obstacles[0]");
}

// max_delay_steps.yaml: step + 1 + delay_steps overflowed int in Medium::send
// (UBSan in the fuzzer); wrapped, it made every message due at once. The
// loader now refuses the value (issue 26: a million steps at most); a model
// built in code may still hold it, and must still deliver nothing.
TEST(FuzzRegressions, LargestDelayStepsIsRefusedAndDeliversNothingInCode) {
  const std::string text = read(fuzz_dir() / "max_delay_steps.yaml");
  const auto issues = rejected(text);
  expect_issue(issues, "comms.delay_steps", "must be in [0, 1000000]");

  const auto delivered_in_five_steps = [](int delay) {
    Scenario s = load_scenario_text("swarm:\n  count: 4\nmission:\n  goal: [200, 200, 200]\n");
    s.model.comms.delay_steps = delay;
    Simulation sim(s.model, s.seed);
    for (int k = 0; k < 5; ++k) sim.step();
    return sim.messages_delivered();
  };
  EXPECT_EQ(delivered_in_five_steps(2147483647), 0);
  // The same swarm without the delay does talk, so the zero above means something.
  EXPECT_GT(delivered_in_five_steps(0), 0);
}

// drift_overflow.yaml (issue 26): found by a 25-minute run of scripts/fuzz.sh
// after 330,000 executions; a drift gradient entry of -1e20 1/s validated and
// the run wrote inf and NaN. It is now refused at the entry, with the bound.
TEST(FuzzRegressions, DriftOverflowIsRefusedAtTheGradientEntry) {
  const auto issues = rejected(read(fuzz_dir() / "drift_overflow.yaml"));
  ASSERT_EQ(issues.size(), 1u) << all(issues);
  EXPECT_EQ(issues[0].key_path, "faults.drift.gradient[0]");
  EXPECT_EQ(issues[0].line, 6);
  EXPECT_EQ(issues[0].column, 45);
  EXPECT_THAT(issues[0].message, HasSubstr("must be in [-1, 1] (1/s; real currents shear at about 1e-3 1/s) (got -1e+20)"));
  // In range entry by entry, but a run-away Euler map: refused as a whole.
  const auto growth = rejected(
      "swarm: {count: 4, deployment: {leader: [-40, 0, 0], follower_half_width: 4.0}}\n"
      "mission: {goal: [150, 0, 0]}\ntime: {dt: 1.0, max_steps: 100}\n"
      "faults: {drift: {gradient: [0.5, 0, 0, 0, 0.5, 0, 0, 0, 0.5]}}\n");
  expect_issue(growth, "faults.drift.gradient", "stretches a position by up to 1.5 per step (dt = 1 s), a 1e17-fold growth");
  // The soak's contracting field, and a real current's shear, load and run.
  for (const char* g : {"[-0.1, 0, 0, 0, -0.1, 0, 0, 0, -0.1]", "[0.001, 0, 0, 0, 0.001, 0, 0, 0, 0]"}) {
    const fuzz::Outcome ok = fuzz::exercise_scenario(
        std::string("swarm: {count: 4, deployment: {leader: [-40, 0, 0], follower_half_width: 4.0}}\n"
                    "mission: {goal: [150, 0, 0]}\ntime: {dt: 1.0, max_steps: 1000}\nfaults: {drift: {gradient: ") +
        g + "}}\n");
    EXPECT_EQ(ok.violation, "");
    EXPECT_TRUE(ok.simulated) << g << "\n" << all(ok.issues);
    EXPECT_FALSE(ok.diverged) << g;
  }
}

// The --set fuzzer's seeds and saved inputs: each loads or is refused, and a
// loaded one's effective scenario (scenario.yaml) loads to the same model.
TEST(FuzzRegressions, OverrideInputsLoadOrAreRefusedAndRoundTrip) {
  int checked = 0;
  for (const char* dir : {"fuzz/seeds/overrides", "tests/data/fuzz_overrides"}) {
    const std::filesystem::path d = std::filesystem::path(FLOCKSIM_SOURCE_DIR) / dir;
    if (!std::filesystem::is_directory(d)) continue;
    for (const auto& entry : std::filesystem::directory_iterator(d)) {
      SCOPED_TRACE(entry.path().string());
      const fuzz::Outcome outcome = fuzz::exercise_overrides(read(entry.path()));
      EXPECT_EQ(outcome.violation, "");
      EXPECT_TRUE(outcome.loaded || !outcome.issues.empty());
      ++checked;
    }
  }
  EXPECT_GE(checked, 5);
  // A bad override is refused as --set, at its key.
  const fuzz::Outcome bad = fuzz::exercise_overrides("kim2023/scenario1\ntime.dt=20\n");
  EXPECT_EQ(bad.violation, "");
  ASSERT_FALSE(bad.loaded);
  expect_issue(bad.issues, "time.dt", "must be in (0, 10]");
  EXPECT_EQ(find_issue(bad.issues, "time.dt")->option, "--set");
}

// max_command_timeout.yaml: command_timeout_steps + 1 overflowed int in the
// followers' test of whether the leader's last command is recent (UBSan in the
// fuzzer). The largest timeout must act as "keep the command": exactly like a
// short one while commands arrive every step.
TEST(FuzzRegressions, LargestCommandTimeoutActsLikeAnyTimeoutWhileCommandsArrive) {
  const std::string text = read(fuzz_dir() / "max_command_timeout.yaml");
  const fuzz::Outcome outcome = fuzz::exercise_scenario(text);
  EXPECT_EQ(outcome.violation, "");
  EXPECT_TRUE(outcome.simulated) << all(outcome.issues);

  const auto positions_after_five_steps = [](const std::string& yaml) {
    const Scenario s = load_scenario_text(yaml);
    Simulation sim(s.model, s.seed);
    for (int k = 0; k < 5; ++k) sim.step();
    return sim.positions();
  };
  std::string short_timeout = text;
  const std::string key = "command_timeout_steps: 2147483647";
  short_timeout.replace(short_timeout.find(key), key.size(), "command_timeout_steps: 3");
  const std::vector<Vec3> largest = positions_after_five_steps(text);
  const std::vector<Vec3> short_one = positions_after_five_steps(short_timeout);
  ASSERT_EQ(largest.size(), short_one.size());
  for (std::size_t i = 0; i < largest.size(); ++i) EXPECT_LT((largest[i] - short_one[i]).norm(), 1e-9) << "robot " << i;
}

// huge_announce_expiry.yaml (found by fuzz_scenario): 2 * 2147483447 + 4
// overflowed int in the convergecast's stall time and a parentless
// follower's patience, which this input reaches within its 20 steps. The
// suite's build traps on signed overflow (UBSan, -fno-sanitize-recover), so
// the run completing is the assertion. (Not compared with a smaller expiry:
// measured with `flocksim run --set`, expiries of 10^5, 536870911 and
// 2147483647 each move robot 2 differently from 2147483447 within these 20
// steps (10^9 and 2·10^9 do not), so no value is simply "never expires".)
TEST(FuzzRegressions, HugeAnnounceExpiryRunsWithoutOverflow) {
  const fuzz::Outcome outcome = fuzz::exercise_scenario(read(fuzz_dir() / "huge_announce_expiry.yaml"));
  EXPECT_EQ(outcome.violation, "");
  EXPECT_TRUE(outcome.loaded) << all(outcome.issues);
  EXPECT_TRUE(outcome.simulated) << all(outcome.issues);
  EXPECT_FALSE(outcome.diverged);
}

// huge_share_period.yaml: 2e10 steps between state shares wrapped when
// converted to int, and the robots shared every step.
TEST(FuzzRegressions, HugeSharePeriodSharesOnlyAtTheStart) {
  const std::string text = read(fuzz_dir() / "huge_share_period.yaml");
  const fuzz::Outcome outcome = fuzz::exercise_scenario(text);
  EXPECT_EQ(outcome.violation, "");
  EXPECT_TRUE(outcome.simulated) << all(outcome.issues);

  const Scenario s = load_scenario_text(text);
  Simulation sim(s.model, s.seed);
  for (int k = 0; k < 2; ++k) sim.step();
  const long long after_first_share = sim.messages_delivered();
  EXPECT_EQ(after_first_share, 6);  // step 0: each of 3 robots to the 2 others
  for (int k = 0; k < 4; ++k) sim.step();
  EXPECT_EQ(sim.messages_delivered(), after_first_share);
}

// deep_nesting.yaml: yaml-cpp's depth guard stops the recursion; its own
// message ("bad file") is replaced by one that says what is wrong.
TEST(FuzzRegressions, DeepNestingIsRejectedAsTooDeep) {
  const auto issues = rejected(read(fuzz_dir() / "deep_nesting.yaml"));
  ASSERT_EQ(issues.size(), 1u) << all(issues);
  EXPECT_EQ(issues[0].key_path, "");
  EXPECT_GT(issues[0].line, 0);
  EXPECT_THAT(issues[0].message, HasSubstr("malformed YAML: lists and maps nested more than 500 deep"));
  // Block nesting reaches the same guard.
  std::string block = "world:\n";
  for (int depth = 1; depth <= 600; ++depth) block += std::string(static_cast<std::size_t>(depth), ' ') + "-\n";
  const auto block_issues = rejected(block);
  ASSERT_EQ(block_issues.size(), 1u) << all(block_issues);
  EXPECT_THAT(block_issues[0].message, HasSubstr("nested more than 500 deep"));
}

// Nesting below the guard is an ordinary wrong type at the key.
TEST(FuzzRegressions, NestingBelowTheGuardIsAWrongTypeAtTheKey) {
  const auto issues = rejected("swarm:\n  count: " + std::string(400, '[') + std::string(400, ']') + "\n");
  expect_issue(issues, "swarm.count", "expected an integer, got a list of 1 item");
}

// huge_numbers.yaml: out-of-range numbers are named at their keys.
TEST(FuzzRegressions, HugeNumbersAreRejectedAtTheirKeys) {
  const auto issues = rejected(read(fuzz_dir() / "huge_numbers.yaml"));
  expect_issue(issues, "time.dt", "expected a finite number, got '1e400'");
  expect_issue(issues, "time.max_steps", "must be <= 2147483647");
  expect_issue(issues, "swarm.count", "must be <= 1000000");
  expect_issue(issues, "swarm.max_speed", "expected a finite number, got '-1e400'");
  expect_issue(issues, "mission.goal[0]", "expected a finite number, got '1e309'");
}

// nan_inf.yaml: no spelling of NaN or infinity gets through as a number.
TEST(FuzzRegressions, NanAndInfinityAreRejectedAtTheirKeys) {
  const auto issues = rejected(read(fuzz_dir() / "nan_inf.yaml"));
  expect_issue(issues, "swarm.max_speed", "got '.nan'");
  expect_issue(issues, "swarm.body_radius", "expected a finite number, got 'nan'");
  expect_issue(issues, "swarm.process_noise_sigma", "got '.inf'");
  expect_issue(issues, "mission.goal[0]", "expected a finite number, got '-inf'");
  expect_issue(issues, "leader_flocking.follower_range", "got '-.inf'");
}

// anchors_aliases.yaml: a self-containing list and an alias chain are each
// judged one level deep, as a type error, and not expanded (expanding the
// self-containing list would never end: the suite's ctest TIMEOUT stops that).
TEST(FuzzRegressions, AliasesAreNotExpanded) {
  const auto issues = rejected(read(fuzz_dir() / "anchors_aliases.yaml"));
  expect_issue(issues, "lol1", "unknown key 'lol1'");
  expect_issue(issues, "world.obstacles[0]", "expected a map with exactly one key");
  expect_issue(issues, "swarm.deployment.positions[0]", "got a list of 9 items");
  expect_issue(issues, "mission.goal[0]", "expected a number, got a list of 4 items");
}

// The largest swarm the loader accepts loads, but is too big to simulate here.
TEST(FuzzRegressions, LargestCountLoadsWithoutBeingSimulated) {
  const fuzz::Outcome outcome =
      fuzz::exercise_scenario("swarm: {count: 1000000}\nmission: {goal: [200, 200, 200]}\n");
  EXPECT_EQ(outcome.violation, "");
  EXPECT_TRUE(outcome.loaded) << all(outcome.issues);
  EXPECT_FALSE(outcome.simulated);
}

// Bytes that are not text at all: one document-level parse error.
TEST(FuzzRegressions, BinaryGarbageIsMalformedYaml) {
  const std::string garbage("\x00\xff\x01{[\x7f\x80\xfe\n\t:\x00-", 14);
  const auto issues = rejected(garbage);
  ASSERT_FALSE(issues.empty());
  EXPECT_EQ(issues[0].key_path, "") << all(issues);
}

// The harness must really run the engine on a small valid scenario, or the
// fuzzer would never reach it.
TEST(FuzzRegressions, SmallValidScenarioIsSimulated) {
  const fuzz::Outcome leader =
      fuzz::exercise_scenario(read(std::filesystem::path(FLOCKSIM_TEST_DATA) / "minimal.yaml"));
  EXPECT_EQ(leader.violation, "");
  EXPECT_TRUE(leader.loaded) << all(leader.issues);
  EXPECT_TRUE(leader.simulated) << all(leader.issues);

  const fuzz::Outcome planar = fuzz::exercise_scenario(
      read(std::filesystem::path(FLOCKSIM_SOURCE_DIR) / "scenarios/cheng2020/mobilesim.yaml"));
  EXPECT_EQ(planar.violation, "");
  EXPECT_TRUE(planar.simulated) << all(planar.issues);
}

// A deployment that can never be drawn is the engine's one expected rejection.
TEST(FuzzRegressions, ImpossibleDeploymentIsRejectedAtSwarmDeployment) {
  const fuzz::Outcome outcome =
      fuzz::exercise_scenario(read(std::filesystem::path(FLOCKSIM_TEST_DATA) / "bad/no_deployment.yaml"));
  EXPECT_EQ(outcome.violation, "");
  EXPECT_TRUE(outcome.loaded);
  EXPECT_FALSE(outcome.simulated);
  ASSERT_EQ(outcome.issues.size(), 1u) << all(outcome.issues);
  EXPECT_EQ(outcome.issues[0].key_path, "swarm.deployment");
  EXPECT_THAT(outcome.issues[0].message, HasSubstr("no connected, collision-free deployment found in 5 draws"));
}

}  // namespace
}  // namespace flocksim
