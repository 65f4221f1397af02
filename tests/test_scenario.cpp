// Scenario loading: documented defaults, full round trip, and — most of all —
// that every kind of bad input is reported at the right key path and line.
#include <gtest/gtest.h>
#include <gmock/gmock.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <queue>
#include <set>
#include <string>
#include <variant>
#include <vector>

#include <unistd.h>

#include "flocksim/scenario.hpp"
#include "flocksim/simulation.hpp"
#include "methods/leader_flocking/params.hpp"
#include "methods/sa_flocking/params.hpp"
#include "flocksim/sensing.hpp"

namespace flocksim {
namespace {

using ::testing::HasSubstr;

// Two numbers equal up to rounding of a few operations on them.
constexpr double kTol = 1e-12;

// The smallest valid scenario: only the required keys.
constexpr const char* kMinimal = R"(swarm:
  count: 4
mission:
  goal: [200, 200, 200]
)";

/// The issues `text` is rejected with (fails the test if it loads).
std::vector<ScenarioIssue> issues_of(const std::string& text, const std::string& name = "test.yaml") {
  try {
    load_scenario_text(text, name);
  } catch (const ScenarioError& e) {
    EXPECT_FALSE(e.issues().empty());
    return e.issues();
  }
  ADD_FAILURE() << "scenario loaded but should have been rejected:\n" << text;
  return {};
}

/// The issue at `key_path`, or nullptr.
const ScenarioIssue* find_issue(const std::vector<ScenarioIssue>& issues, const std::string& key_path) {
  for (const auto& issue : issues)
    if (issue.key_path == key_path) return &issue;
  return nullptr;
}

std::string all(const std::vector<ScenarioIssue>& issues) {
  std::string out;
  for (const auto& i : issues) out += i.str() + "\n";
  return out;
}

/// Expects exactly one issue, at `key_path` on `line`, whose message contains `text`.
void expect_single(const std::string& yaml, const std::string& key_path, int line, const std::string& text) {
  const auto issues = issues_of(yaml);
  ASSERT_EQ(issues.size(), 1u) << all(issues);
  EXPECT_EQ(issues[0].key_path, key_path) << all(issues);
  EXPECT_EQ(issues[0].line, line) << all(issues);
  EXPECT_THAT(issues[0].message, HasSubstr(text)) << all(issues);
  EXPECT_EQ(issues[0].file, "test.yaml");
}

// --- defaults ----------------------------------------------------------------

TEST(ScenarioDefaults, MinimalTextTakesEveryDocumentedDefault) {
  const Scenario s = load_scenario_text(kMinimal, "scen/minimal.yaml");
  const Model& m = s.model;
  EXPECT_EQ(s.path, "scen/minimal.yaml");
  EXPECT_EQ(m.name, "minimal");  // file stem
  EXPECT_EQ(m.controller, "leader_flocking");
  EXPECT_EQ(s.seed, 1u);
  EXPECT_DOUBLE_EQ(m.dt, 1.0);
  EXPECT_EQ(m.max_steps, 1000);
  EXPECT_DOUBLE_EQ(m.process_noise_sigma, 0.5);
  EXPECT_EQ(m.world.obstacle_count(), 0);
  EXPECT_EQ(m.comms.delay_steps, 0);
  EXPECT_DOUBLE_EQ(m.comms.loss_probability, 0.0);

  ASSERT_TRUE(m.mission.goal.has_value());
  EXPECT_TRUE(m.mission.goal->isApprox(Vec3(200, 200, 200)));
  EXPECT_DOUBLE_EQ(m.mission.goal_tolerance, 3.0);  // S_N * dt

  const LeaderFlockingParams& p = m.params<LeaderFlockingParams>();
  EXPECT_DOUBLE_EQ(p.follower_range, 10.0);
  EXPECT_DOUBLE_EQ(p.leader_range, 20.0);
  EXPECT_DOUBLE_EQ(p.eta, 1.0);
  EXPECT_DOUBLE_EQ(p.epsilon, 1.0);
  EXPECT_DOUBLE_EQ(p.sonar_range, 40.0);
  EXPECT_DOUBLE_EQ(p.meeting_distance, 3.0);  // resolved: max_speed * dt
  EXPECT_DOUBLE_EQ(p.circling_speed, 3.0);    // resolved: leader_max_speed
  EXPECT_DOUBLE_EQ(p.gather_end_factor, 1.0);
  EXPECT_EQ(p.command_timeout_steps, 3);
  EXPECT_EQ(p.announce_expiry_steps, 3);
  EXPECT_EQ(p.tree_timeout_steps, 0);
  EXPECT_EQ(p.gather_timeout_steps, 0);
  EXPECT_EQ(p.circling_plane, CirclingPlane::Fixed);  // flocksim mode
  EXPECT_EQ(p.clear_line, ClearLineTest::TangentPlanes);
  EXPECT_DOUBLE_EQ(m.mission.stall_timeout, 600.0);

  EXPECT_TRUE(m.deployment.leader_position.isZero());
  EXPECT_DOUBLE_EQ(m.deployment.follower_half_width, 5.0);  // F_R / 2
  EXPECT_EQ(m.deployment.max_redraws, 1000);
  EXPECT_TRUE(m.deployment.positions.empty());

  ASSERT_EQ(m.robots.size(), 4u);
  for (int i = 0; i < 3; ++i) {
    const RobotSpec& f = m.robots[static_cast<std::size_t>(i)];
    EXPECT_EQ(f.id, i);
    EXPECT_FALSE(f.leader);
    EXPECT_FALSE(f.localised);
    EXPECT_DOUBLE_EQ(f.max_speed, 3.0);
    EXPECT_DOUBLE_EQ(f.sensing_range, 10.0);
    EXPECT_DOUBLE_EQ(f.comm_range, 10.0);
    EXPECT_DOUBLE_EQ(f.sonar_range, 0.0);
    EXPECT_DOUBLE_EQ(f.body_radius, 0.5);
  }
  const RobotSpec& leader = m.robots[3];
  EXPECT_EQ(leader.id, 3);
  EXPECT_TRUE(leader.leader);
  EXPECT_TRUE(leader.localised);
  EXPECT_DOUBLE_EQ(leader.max_speed, 3.0);
  EXPECT_DOUBLE_EQ(leader.sensing_range, 20.0);
  EXPECT_DOUBLE_EQ(leader.comm_range, 20.0);
  EXPECT_DOUBLE_EQ(leader.sonar_range, 40.0);
  EXPECT_DOUBLE_EQ(leader.body_radius, 0.5);
  EXPECT_EQ(m.leader_id(), 3);
}

TEST(ScenarioDefaults, DerivedDefaultsFollowTheirBases) {
  const Scenario s = load_scenario_text(R"(time: {dt: 0.5}
swarm:
  count: 3
  max_speed: 2
  leader_max_speed: 4
mission: {goal: [10, 0, 0]}
leader_flocking: {follower_range: 8}
)");
  EXPECT_DOUBLE_EQ(s.model.params<LeaderFlockingParams>().meeting_distance, 1.0);  // max_speed * dt
  EXPECT_DOUBLE_EQ(s.model.params<LeaderFlockingParams>().circling_speed, 4.0);    // leader_max_speed
  EXPECT_DOUBLE_EQ(s.model.mission.goal_tolerance, 2.0);            // S_N * dt
  EXPECT_DOUBLE_EQ(s.model.deployment.follower_half_width, 4.0);    // F_R / 2
  EXPECT_DOUBLE_EQ(s.model.robots[2].max_speed, 4.0);
  EXPECT_DOUBLE_EQ(s.model.robots[0].max_speed, 2.0);
  EXPECT_EQ(s.model.name, "<string>");
}

TEST(ScenarioDefaults, FileStemIsTheDefaultName) {
  const Scenario s = load_scenario_file(std::string(FLOCKSIM_TEST_DATA) + "/minimal.yaml");
  EXPECT_EQ(s.model.name, "minimal");
  EXPECT_EQ(s.model.robots.size(), 4u);
  EXPECT_EQ(s.marks.at("swarm.count"), std::make_pair(3, 3));
}

// --- full round trip ---------------------------------------------------------

TEST(ScenarioRoundTrip, EveryKeyIsStored) {
  const Scenario s = load_scenario_text(R"(name: everything
description: "all keys set"
controller: leader_flocking
seed: 18446744073709551615
time:
  dt: 0.5
  max_steps: 777
world:
  obstacles:
    - sphere: {center: [100, 100, 100], radius: 25}
    - box: {min: [50, -10, 0], max: [60, 10, 5.5]}
    - sphere:
        center: [-100, 0, 0]
        radius: 2.5
swarm:
  count: 3
  max_speed: 2.5
  leader_max_speed: 3.5
  body_radius: 0.25
  process_noise_sigma: 0.125
  deployment:
    leader: [1, 2, 3]
    follower_half_width: 4
    max_redraws: 50
    positions:
      - [4, 2, 3]
      - [1, 5, 3]
      - [1, 2, 3]
comms:
  delay_steps: 2
  loss_probability: 0.25
mission:
  goal: [300, 200, 100]
  goal_tolerance: 1.5
leader_flocking:
  follower_range: 12
  leader_range: 24
  eta: 0.75
  epsilon: 2
  sonar_range: 50
  meeting_distance: 1.25
  circling_speed: 2
  gather_end_factor: 0.5
  command_timeout_steps: 4
  announce_expiry_steps: 5
  tree_timeout_steps: 30
  gather_timeout_steps: 300
)",
                                        "full.yaml");
  const Model& m = s.model;
  EXPECT_EQ(m.name, "everything");
  EXPECT_EQ(m.controller, "leader_flocking");
  EXPECT_EQ(s.seed, 18446744073709551615ULL);
  EXPECT_DOUBLE_EQ(m.dt, 0.5);
  EXPECT_EQ(m.max_steps, 777);

  ASSERT_EQ(m.world.shapes_of<Sphere>().size(), 2u);
  ASSERT_EQ(m.world.shapes_of<Box>().size(), 1u);
  EXPECT_TRUE(m.world.shapes_of<Sphere>()[0].center.isApprox(Vec3(100, 100, 100)));
  EXPECT_DOUBLE_EQ(m.world.shapes_of<Sphere>()[0].radius, 25);
  EXPECT_TRUE(m.world.shapes_of<Sphere>()[1].center.isApprox(Vec3(-100, 0, 0)));
  EXPECT_DOUBLE_EQ(m.world.shapes_of<Sphere>()[1].radius, 2.5);
  EXPECT_TRUE(m.world.shapes_of<Box>()[0].min_corner.isApprox(Vec3(50, -10, 0)));
  EXPECT_TRUE(m.world.shapes_of<Box>()[0].max_corner.isApprox(Vec3(60, 10, 5.5)));

  ASSERT_EQ(m.robots.size(), 3u);
  EXPECT_DOUBLE_EQ(m.robots[0].max_speed, 2.5);
  EXPECT_DOUBLE_EQ(m.robots[0].sensing_range, 12);
  EXPECT_DOUBLE_EQ(m.robots[0].comm_range, 12);
  EXPECT_DOUBLE_EQ(m.robots[0].body_radius, 0.25);
  EXPECT_DOUBLE_EQ(m.robots[2].max_speed, 3.5);
  EXPECT_DOUBLE_EQ(m.robots[2].sensing_range, 24);
  EXPECT_DOUBLE_EQ(m.robots[2].comm_range, 24);
  EXPECT_DOUBLE_EQ(m.robots[2].sonar_range, 50);
  EXPECT_DOUBLE_EQ(m.process_noise_sigma, 0.125);

  EXPECT_TRUE(m.deployment.leader_position.isApprox(Vec3(1, 2, 3)));
  EXPECT_DOUBLE_EQ(m.deployment.follower_half_width, 4);
  EXPECT_EQ(m.deployment.max_redraws, 50);
  ASSERT_EQ(m.deployment.positions.size(), 3u);
  EXPECT_TRUE(m.deployment.positions[0].isApprox(Vec3(4, 2, 3)));
  EXPECT_TRUE(m.deployment.positions[2].isApprox(Vec3(1, 2, 3)));

  EXPECT_EQ(m.comms.delay_steps, 2);
  EXPECT_DOUBLE_EQ(m.comms.loss_probability, 0.25);
  ASSERT_TRUE(m.mission.goal);
  EXPECT_TRUE(m.mission.goal->isApprox(Vec3(300, 200, 100)));
  EXPECT_DOUBLE_EQ(m.mission.goal_tolerance, 1.5);

  const LeaderFlockingParams& p = m.params<LeaderFlockingParams>();
  EXPECT_DOUBLE_EQ(p.follower_range, 12);
  EXPECT_DOUBLE_EQ(p.leader_range, 24);
  EXPECT_DOUBLE_EQ(p.eta, 0.75);
  EXPECT_DOUBLE_EQ(p.epsilon, 2);
  EXPECT_DOUBLE_EQ(p.sonar_range, 50);
  EXPECT_DOUBLE_EQ(p.meeting_distance, 1.25);
  EXPECT_DOUBLE_EQ(p.circling_speed, 2);
  EXPECT_DOUBLE_EQ(p.gather_end_factor, 0.5);
  EXPECT_EQ(p.command_timeout_steps, 4);
  EXPECT_EQ(p.announce_expiry_steps, 5);
  EXPECT_EQ(p.tree_timeout_steps, 30);
  EXPECT_EQ(p.gather_timeout_steps, 300);

  // Marks are 1-based and point at the key.
  EXPECT_EQ(s.marks.at("leader_flocking.eta"), std::make_pair(38, 3));
  EXPECT_EQ(s.marks.at("world.obstacles[2].sphere.radius"), std::make_pair(14, 9));
  EXPECT_EQ(s.marks.at("swarm.deployment.positions[1]").first, 27);

  // Explicit positions are what draw_deployment returns.
  EXPECT_EQ(draw_deployment(s, 99), m.deployment.positions);
}

TEST(ScenarioRoundTrip, ExplicitPositionsSetTheLeaderStart) {
  const Scenario s = load_scenario_text(R"(swarm:
  count: 2
  deployment: {positions: [[1, 0, 0], [5, 6, 7]]}
mission: {goal: [200, 200, 200]}
)");
  EXPECT_TRUE(s.model.deployment.leader_position.isApprox(Vec3(5, 6, 7)));
}

// --- malformed input ----------------------------------------------------------

TEST(ScenarioErrors, MalformedYamlReportsParserPosition) {
  const auto issues = issues_of("swarm:\n  count: 4\n  max_speed: [3, 2\nmission:\n  goal: [1, 2, 3]\n");
  ASSERT_EQ(issues.size(), 1u) << all(issues);
  EXPECT_EQ(issues[0].file, "test.yaml");
  EXPECT_EQ(issues[0].key_path, "");
  EXPECT_GE(issues[0].line, 3);
  EXPECT_LE(issues[0].line, 4);
  EXPECT_GT(issues[0].column, 0);
  EXPECT_THAT(issues[0].message, HasSubstr("malformed YAML"));
  EXPECT_THAT(issues[0].str(), HasSubstr("test.yaml:" + std::to_string(issues[0].line) + ":"));
}

TEST(ScenarioErrors, MalformedYamlExactPosition) {
  const auto issues = issues_of("swarm:\n  count: 4\n  max_speed: 3: 2\n");
  ASSERT_EQ(issues.size(), 1u) << all(issues);
  EXPECT_EQ(issues[0].line, 3);
  EXPECT_EQ(issues[0].column, 15);
  EXPECT_EQ(issues[0].str(), "test.yaml:3:15: malformed YAML: illegal map value");
}

TEST(ScenarioErrors, BadIndentationIsMalformed) {
  const auto issues = issues_of("swarm:\n  count: 4\n bad: 1\n");
  ASSERT_EQ(issues.size(), 1u) << all(issues);
  EXPECT_EQ(issues[0].line, 3);
}

TEST(ScenarioErrors, DocumentMustBeAMap) {
  const auto issues = issues_of("- swarm\n- mission\n");
  ASSERT_EQ(issues.size(), 1u) << all(issues);
  EXPECT_THAT(issues[0].message, HasSubstr("must be a map"));
  EXPECT_EQ(issues[0].line, 1);
  EXPECT_EQ(issues_of("")[0].message.find("must be a map") != std::string::npos, true);
}

TEST(ScenarioErrors, SeveralDocumentsAreRejected) {
  const auto issues = issues_of(std::string(kMinimal) + "---\nname: two\n");
  ASSERT_EQ(issues.size(), 1u) << all(issues);
  EXPECT_THAT(issues[0].message, HasSubstr("one YAML document"));
}

TEST(ScenarioErrors, MissingFile) {
  try {
    load_scenario_file("/nonexistent/dir/scenario.yaml");
    FAIL() << "expected ScenarioError";
  } catch (const ScenarioError& e) {
    ASSERT_EQ(e.issues().size(), 1u);
    EXPECT_EQ(e.issues()[0].file, "/nonexistent/dir/scenario.yaml");
    EXPECT_THAT(e.issues()[0].message, HasSubstr("cannot open file"));
    EXPECT_THAT(e.what(), HasSubstr("/nonexistent/dir/scenario.yaml: cannot open file"));
  }
}

// --- keys ----------------------------------------------------------------------

TEST(ScenarioErrors, UnknownKeySuggestsTheClosest) {
  expect_single(std::string(kMinimal) + "leader_flocking:\n  etta: 0.5\n", "leader_flocking.etta", 6,
                "unknown key 'etta' (did you mean 'eta'?)");
  expect_single(std::string(kMinimal) + "tiem:\n  dt: 1\n", "tiem", 5, "did you mean 'time'?");
  expect_single(std::string(kMinimal) + "leader_flocking:\n  folower_rnage: 3\n", "leader_flocking.folower_rnage", 6,
                "did you mean 'follower_range'?");
}

TEST(ScenarioErrors, KeyInTheWrongSectionNamesItsHome) {
  expect_single("swarm:\n  count: 4\n  follower_range: 8\nmission: {goal: [1, 2, 3]}\n", "swarm.follower_range", 3,
                "unknown key 'follower_range' (it belongs in another section: leader_flocking.follower_range)");
}

TEST(ScenarioErrors, UnknownKeyWithoutCloseMatchListsValidKeys) {
  expect_single(std::string(kMinimal) + "comms:\n  bandwidth: 5\n", "comms.bandwidth", 6,
                "unknown key 'bandwidth' (expected one of: delay_steps, loss_probability, line_of_sight)");
}

TEST(ScenarioErrors, DuplicateKey) {
  expect_single("swarm:\n  count: 4\n  count: 5\nmission: {goal: [1, 2, 3]}\n", "swarm.count", 3, "duplicate key");
}

TEST(ScenarioErrors, UnknownController) {
  expect_single(std::string("controller: leader_flock\n") + kMinimal, "controller", 1,
                "unknown controller 'leader_flock' (did you mean 'leader_flocking'?)");
}

TEST(ScenarioErrors, MissingRequiredKeys) {
  const auto issues = issues_of("name: empty\n");
  ASSERT_EQ(issues.size(), 2u) << all(issues);
  EXPECT_NE(find_issue(issues, "swarm.count"), nullptr) << all(issues);
  const ScenarioIssue* goal = find_issue(issues, "mission.goal");
  ASSERT_NE(goal, nullptr) << all(issues);
  EXPECT_THAT(goal->message, HasSubstr("required when controller is leader_flocking"));
  // Missing from a section that is present: reported at the section.
  expect_single("swarm:\n  max_speed: 2\nmission: {goal: [1, 2, 3]}\n", "swarm.count", 1, "required");
}

// --- types -----------------------------------------------------------------------

TEST(ScenarioErrors, StringWhereNumberExpected) {
  expect_single("time:\n  dt: abc\n" + std::string(kMinimal), "time.dt", 2, "expected a number, got 'abc'");
  expect_single("time:\n  dt: \"1\"\n" + std::string(kMinimal), "time.dt", 2, "expected a number");
  expect_single("time:\n  max_steps: 2.5\n" + std::string(kMinimal), "time.max_steps", 2,
                "expected an integer, got '2.5'");
  expect_single("time:\n  dt:\n" + std::string(kMinimal), "time.dt", 2, "expected a number, got nothing");
  expect_single("time:\n  dt: .inf\n" + std::string(kMinimal), "time.dt", 2, "expected a number");
  expect_single("time:\n  dt: 1e400\n" + std::string(kMinimal), "time.dt", 2, "expected a finite number, got '1e400'");
  expect_single("seed: []\n" + std::string(kMinimal), "seed", 1, "got an empty list");
}

TEST(ScenarioGuidanceKeys, CirclingPlaneClearLineAndStallTimeout) {
  const Scenario s = load_scenario_text(std::string(kMinimal) + "  stall_timeout: 0\n" +
                                        "leader_flocking:\n  circling_plane: fixed\n  clear_line: tangent_planes\n");
  EXPECT_EQ(s.model.params<LeaderFlockingParams>().circling_plane, CirclingPlane::Fixed);
  EXPECT_EQ(s.model.params<LeaderFlockingParams>().clear_line, ClearLineTest::TangentPlanes);
  EXPECT_DOUBLE_EQ(s.model.mission.stall_timeout, 0.0);
  const std::string base = kMinimal;
  expect_single(base + "leader_flocking:\n  circling_plane: sideways\n", "leader_flocking.circling_plane", 6,
                "must be one of 'paper', 'fixed'");
  expect_single(base + "leader_flocking:\n  clear_line: exact\n", "leader_flocking.clear_line", 6,
                "must be one of 'echo_points', 'tangent_planes'");
  expect_single(base + "  stall_timeout: -1\n", "mission.stall_timeout", 5, "must be >= 0");
}

TEST(ScenarioErrors, WrongShapes) {
  expect_single("swarm:\n  count: 4\nmission:\n  goal: 200\n", "mission.goal", 4,
                "expected a list of 3 numbers [x, y, z], got '200'");
  expect_single("swarm:\n  count: 4\nmission:\n  goal: [1, 2]\n", "mission.goal", 4,
                "expected a list of 3 numbers [x, y, z], got a list of 2 items");
  expect_single("swarm:\n  count: 4\nmission:\n  goal: [1, x, 3]\n", "mission.goal[1]", 4,
                "expected a number, got 'x'");
  expect_single("time: 5\n" + std::string(kMinimal), "time", 1, "expected a map with keys dt, max_steps, got '5'");
  expect_single("world:\n  obstacles: {sphere: 1}\n" + std::string(kMinimal), "world.obstacles", 2,
                "expected a list of obstacles");
  expect_single("name: [a, b]\n" + std::string(kMinimal), "name", 1, "expected a string, got a list of 2 items");
}

TEST(ScenarioErrors, SeedMustBeNonNegativeInteger) {
  expect_single("seed: -1\n" + std::string(kMinimal), "seed", 1, "must be >= 0 (got -1)");
  expect_single("seed: lucky\n" + std::string(kMinimal), "seed", 1, "expected an integer >= 0");
  expect_single("seed: 18446744073709551616\n" + std::string(kMinimal), "seed", 1, "must be < 2^64");
}

// --- ranges ----------------------------------------------------------------------

TEST(ScenarioErrors, FollowerRangeZero) {
  expect_single(std::string(kMinimal) + "leader_flocking:\n  follower_range: 0\n", "leader_flocking.follower_range", 6,
                "must be > 0 (got 0)");
}

TEST(ScenarioErrors, EtaOutsideZeroOne) {
  expect_single(std::string(kMinimal) + "leader_flocking:\n  eta: 0\n", "leader_flocking.eta", 6,
                "must be in (0, 1] (got 0)");
  expect_single(std::string(kMinimal) + "leader_flocking:\n  eta: 1.5\n", "leader_flocking.eta", 6,
                "must be in (0, 1] (got 1.5)");
}

TEST(ScenarioErrors, DtNotPositive) {
  expect_single("time:\n  dt: 0\n" + std::string(kMinimal), "time.dt", 2, "must be > 0 (got 0)");
  expect_single("time:\n  dt: -1\n" + std::string(kMinimal), "time.dt", 2, "must be > 0 (got -1)");
}

TEST(ScenarioErrors, CountBelowTwo) {
  expect_single("swarm:\n  count: 1\nmission: {goal: [1, 2, 3]}\n", "swarm.count", 2, "must be >= 2 (got 1)");
  expect_single("swarm:\n  count: 99999999999999999999\nmission: {goal: [1, 2, 3]}\n", "swarm.count", 2,
                "must be <= ");
}

TEST(ScenarioErrors, SigmaNegative) {
  expect_single("swarm:\n  count: 4\n  process_noise_sigma: -0.5\nmission: {goal: [1, 2, 3]}\n",
                "swarm.process_noise_sigma", 3, "must be >= 0 (got -0.5)");
}

TEST(ScenarioErrors, OtherRanges) {
  const std::string swarm = "swarm:\n  count: 4\n";
  const std::string goal = "mission: {goal: [1, 2, 3]}\n";
  expect_single(swarm + "  max_speed: 0\n" + goal, "swarm.max_speed", 3, "must be > 0");
  expect_single(swarm + "  body_radius: -1\n" + goal, "swarm.body_radius", 3, "must be >= 0");
  expect_single(swarm + "  deployment: {max_redraws: 0}\n" + goal, "swarm.deployment.max_redraws", 3, "must be >= 1");
  expect_single(swarm + "  deployment: {follower_half_width: 0}\n" + goal, "swarm.deployment.follower_half_width", 3,
                "must be > 0");
  expect_single(swarm + goal + "comms: {loss_probability: 1.5}\n", "comms.loss_probability", 4, "must be in [0, 1]");
  expect_single(swarm + goal + "comms: {delay_steps: -1}\n", "comms.delay_steps", 4, "must be >= 0");
  expect_single(swarm + "mission: {goal: [1, 2, 3], goal_tolerance: 0}\n", "mission.goal_tolerance", 3,
                "must be > 0");
  expect_single(swarm + goal + "leader_flocking: {epsilon: 0}\n", "leader_flocking.epsilon", 4, "must be > 0");
  expect_single(swarm + goal + "leader_flocking: {circling_speed: 4}\n", "leader_flocking.circling_speed", 4,
                "must be <= leader_max_speed = 3 (got 4)");
  expect_single(swarm + goal + "leader_flocking: {meeting_distance: 0}\n", "leader_flocking.meeting_distance", 4,
                "must be > 0");
  expect_single(swarm + goal + "leader_flocking: {gather_end_factor: 0}\n", "leader_flocking.gather_end_factor", 4,
                "must be in (0, 1]");
  expect_single(swarm + goal + "leader_flocking: {announce_expiry_steps: 0}\n",
                "leader_flocking.announce_expiry_steps", 4, "must be >= 1");
  expect_single(swarm + goal + "leader_flocking: {tree_timeout_steps: -1}\n", "leader_flocking.tree_timeout_steps", 4,
                "must be >= 0");
}

TEST(Scenario, LeaderFlockingModeSetsEveryRuleAndSingleKeysOverrideIt) {
  const std::string base = "swarm:\n  count: 4\nmission: {goal: [1, 2, 3]}\n";
  const LeaderFlockingParams fs = load_scenario_text(base).model.params<LeaderFlockingParams>();  // default: flocksim
  EXPECT_EQ(fs.mode, LeaderFlockingMode::Flocksim);
  EXPECT_TRUE(fs.parent_repair && fs.dead_reckoning && fs.leader_from_heartbeats && fs.adopt_leader &&
              fs.command_relay && fs.circle_exit_behind && fs.scaled_timeouts && fs.cohere_when_leader_silent);
  EXPECT_EQ(fs.rebuild_grace_steps, 0);
  EXPECT_EQ(fs.leader_lost_steps, 10);
  const LeaderFlockingParams paper =
      load_scenario_text(base + "leader_flocking: {mode: paper}\n").model.params<LeaderFlockingParams>();
  EXPECT_EQ(paper.mode, LeaderFlockingMode::Paper);
  EXPECT_FALSE(paper.parent_repair || paper.dead_reckoning || paper.leader_from_heartbeats || paper.adopt_leader ||
               paper.command_relay || paper.circle_exit_behind || paper.scaled_timeouts ||
               paper.cohere_when_leader_silent);
  EXPECT_EQ(paper.rebuild_grace_steps, 1);
  const LeaderFlockingParams mixed =
      load_scenario_text(base +
                         "leader_flocking: {mode: paper, parent_repair: 'on', leader_silent: cohere, "
                         "rebuild_grace_steps: 4, leader_lost_steps: 25}\n")
          .model.params<LeaderFlockingParams>();
  EXPECT_TRUE(mixed.parent_repair);
  EXPECT_TRUE(mixed.cohere_when_leader_silent);
  EXPECT_EQ(mixed.rebuild_grace_steps, 4);
  EXPECT_EQ(mixed.leader_lost_steps, 25);
  EXPECT_FALSE(mixed.dead_reckoning);  // the rest stays as the mode set it
  const LeaderFlockingParams off =
      load_scenario_text(base + "leader_flocking: {scaled_timeouts: 'off', command_relay: 'off'}\n").model.params<LeaderFlockingParams>();
  EXPECT_FALSE(off.scaled_timeouts);
  EXPECT_FALSE(off.command_relay);
  EXPECT_TRUE(off.parent_repair);
  expect_single(base + "leader_flocking: {mode: kim}\n", "leader_flocking.mode", 4, "must be one of 'flocksim', 'paper'");
  expect_single(base + "leader_flocking: {dead_reckoning: yes}\n", "leader_flocking.dead_reckoning", 4,
                "must be one of 'off', 'on'");
  expect_single(base + "leader_flocking: {leader_lost_steps: -1}\n", "leader_flocking.leader_lost_steps", 4,
                "must be >= 0");
}

TEST(ScenarioErrors, LeaderRangeMustExceedFollowerRange) {
  expect_single(std::string(kMinimal) + "leader_flocking:\n  follower_range: 10\n  leader_range: 10\n",
                "leader_flocking.leader_range", 7, "must be > follower_range = 10 (got 10)");
  // A defaulted leader_range is reported at its section.
  expect_single(std::string(kMinimal) + "leader_flocking:\n  follower_range: 30\n  sonar_range: 100\n",
                "leader_flocking.leader_range", 5, "(got 20 by default)");
}

TEST(ScenarioErrors, SonarRangeTooSmall) {
  // SM + S_N*dt = 20 + 1 + 3*1 = 24 must be exceeded strictly.
  expect_single(std::string(kMinimal) + "leader_flocking:\n  sonar_range: 24\n", "leader_flocking.sonar_range", 6,
                "must be > leader_range + epsilon + leader_max_speed*dt = 24 (got 24)");
  // A longer step makes the default 40 m too short.
  expect_single("time: {dt: 10}\n" + std::string(kMinimal), "leader_flocking.sonar_range", 0,
                "= 51 (got 40 by default)");
}

TEST(ScenarioErrors, ObstacleShapes) {
  const std::string rest = kMinimal;
  expect_single("world:\n  obstacles:\n    - sphere: {center: [0, 50, 0], radius: 1}\n"
                "    - sphere: {center: [0, 90, 0], radius: -2}\n" + rest,
                "world.obstacles[1].sphere.radius", 4, "must be > 0 (got -2)");
  expect_single("world:\n  obstacles:\n    - box: {min: [0, 50, 0], max: [1, 49, 1]}\n" + rest,
                "world.obstacles[0].box.max", 3, "must be > min [0, 50, 0] on every axis (got [1, 49, 1])");
  expect_single("world:\n  obstacles:\n    - sphre: {center: [0, 50, 0], radius: 1}\n" + rest,
                "world.obstacles[0].sphre", 3, "did you mean 'sphere'?");
  expect_single("world:\n  obstacles:\n    - sphere: {radius: 1}\n" + rest, "world.obstacles[0].sphere.center", 3,
                "required key missing");
  expect_single("world:\n  obstacles:\n    - sphere: {center: [0, 50, 0], radius: 1}\n      box: {min: [0, 0, 0]}\n" +
                    rest,
                "world.obstacles[0]", 3, "exactly one key");
  expect_single("world:\n  obstacles:\n    - [1, 2, 3]\n" + rest, "world.obstacles[0]", 3, "exactly one key");
  // A shape that is not a map is one error, not also "required key missing".
  expect_single("world:\n  obstacles:\n    - box: 3\n" + rest, "world.obstacles[0].box", 3,
                "expected a map with keys min, max, got '3'");
}

// --- geometry ----------------------------------------------------------------------

TEST(ScenarioErrors, GoalInsideObstacle) {
  expect_single("world:\n  obstacles:\n    - sphere: {center: [100, 100, 100], radius: 25}\n"
                "swarm:\n  count: 4\nmission:\n  goal: [110, 100, 100]\n",
                "mission.goal", 7, "is inside obstacle world.obstacles[0] (got [110, 100, 100])");
  // Within the body radius of a box counts too: the leader could not reach it.
  expect_single("world:\n  obstacles:\n    - box: {min: [100, 100, 100], max: [120, 120, 120]}\n"
                "swarm:\n  count: 4\n  body_radius: 1\nmission:\n  goal: [99.5, 110, 110]\n",
                "mission.goal", 8, "within body_radius 1 m of obstacle world.obstacles[0]");
}

TEST(ScenarioErrors, StartInsideObstacle) {
  expect_single("world:\n  obstacles:\n    - box: {min: [-5, -5, -5], max: [5, 5, 5]}\n"
                "swarm:\n  count: 4\nmission: {goal: [200, 200, 200]}\n",
                "swarm.deployment.leader", 4, "is inside obstacle world.obstacles[0] (got [0, 0, 0] by default)");
  expect_single("world:\n  obstacles:\n    - sphere: {center: [50, 0, 0], radius: 5}\n"
                "swarm:\n  count: 4\n  deployment:\n    leader: [46, 0, 0]\nmission: {goal: [200, 200, 200]}\n",
                "swarm.deployment.leader", 7, "inside obstacle");
}

TEST(ScenarioErrors, ExplicitPositions) {
  const std::string world = "world:\n  obstacles:\n    - sphere: {center: [0, 10, 0], radius: 3}\n";
  expect_single(world + "swarm:\n  count: 3\n  deployment:\n    positions:\n      - [0, -4, 0]\n      - [0, 9, 0]\n"
                        "      - [0, 0, 0]\nmission: {goal: [200, 200, 200]}\n",
                "swarm.deployment.positions[1]", 9, "is inside obstacle world.obstacles[0] (got [0, 9, 0])");
  expect_single("swarm:\n  count: 4\n  deployment:\n    positions: [[1, 0, 0], [0, 0, 0]]\n"
                "mission: {goal: [200, 200, 200]}\n",
                "swarm.deployment.positions", 4, "expected exactly swarm.count = 4 positions");
  expect_single("swarm:\n  count: 2\n  deployment:\n    positions: [[1, 0, 0], [0, 0]]\n"
                "mission: {goal: [200, 200, 200]}\n",
                "swarm.deployment.positions[1]", 4, "expected a list of 3 numbers");
  expect_single("swarm:\n  count: 2\n  deployment:\n    leader: [0, 0, 1]\n    positions: [[1, 0, 0], [0, 0, 0]]\n"
                "mission: {goal: [200, 200, 200]}\n",
                "swarm.deployment.leader", 4, "differs from the leader's explicit position");
}

// --- many at once ------------------------------------------------------------------

TEST(ScenarioErrors, EveryIssueIsReported) {
  const std::string text = R"(time:
  dt: -1
swarm:
  count: 1
  max_speed: fast
mission:
  goal: [200, 200]
leader_flocking:
  eta: 2
  epsilon: 0
  etta: 1
)";
  const auto issues = issues_of(text);
  const std::vector<std::pair<std::string, int>> expected = {
      {"time.dt", 2},         {"swarm.count", 4},         {"swarm.max_speed", 5},     {"mission.goal", 7},
      {"leader_flocking.eta", 9}, {"leader_flocking.epsilon", 10}, {"leader_flocking.etta", 11}};
  ASSERT_EQ(issues.size(), expected.size()) << all(issues);
  for (std::size_t i = 0; i < expected.size(); ++i) {
    // Sorted in file order.
    EXPECT_EQ(issues[i].key_path, expected[i].first) << all(issues);
    EXPECT_EQ(issues[i].line, expected[i].second) << all(issues);
  }
  // what() lists them all, one per line.
  try {
    load_scenario_text(text, "multi.yaml");
  } catch (const ScenarioError& e) {
    const std::string what = e.what();
    EXPECT_EQ(static_cast<std::size_t>(std::count(what.begin(), what.end(), '\n')), expected.size() - 1);
    EXPECT_THAT(what, HasSubstr("multi.yaml:2:7: time.dt: must be > 0 (got -1)"));
    EXPECT_THAT(what, HasSubstr("multi.yaml:5:14: swarm.max_speed: expected a number, got 'fast'"));
    EXPECT_THAT(what, HasSubstr("multi.yaml:11:3: leader_flocking.etta: unknown key 'etta' (did you mean 'eta'?)"));
  }
}

TEST(ScenarioErrors, BadBaseValuesDoNotCascade) {
  // max_speed is bad, so the derived meeting_distance/circling_speed defaults
  // and the sonar check that depends on it are not reported a second time.
  const auto issues = issues_of("swarm:\n  count: 4\n  max_speed: -3\nmission: {goal: [1, 2, 3]}\n");
  ASSERT_EQ(issues.size(), 1u) << all(issues);
  EXPECT_EQ(issues[0].key_path, "swarm.max_speed");
}

// --- issue formatting and locations ------------------------------------------------

TEST(ScenarioIssueFormat, StrOmitsUnknownParts) {
  EXPECT_EQ((ScenarioIssue{"a.yaml", 3, 7, "time.dt", "must be > 0 (got 0)"}.str()),
            "a.yaml:3:7: time.dt: must be > 0 (got 0)");
  EXPECT_EQ((ScenarioIssue{"a.yaml", 0, 0, "swarm.count", "required"}.str()), "a.yaml: swarm.count: required");
  EXPECT_EQ((ScenarioIssue{"a.yaml", 2, 1, "", "malformed YAML: x"}.str()), "a.yaml:2:1: malformed YAML: x");
  EXPECT_EQ((ScenarioIssue{"", 0, 0, "swarm.deployment", "no draw"}.str()), "swarm.deployment: no draw");
}

TEST(ScenarioIssueFormat, IssueAtFallsBackToNearestParent) {
  const Scenario s = load_scenario_text("name: x\nswarm:\n  count: 4\n  deployment:\n    leader: [0, 0, 0]\n"
                                        "mission: {goal: [1, 2, 3]}\n",
                                        "f.yaml");
  const ScenarioIssue direct = s.issue_at("swarm.deployment.leader", "m");
  EXPECT_EQ(direct.line, 5);
  EXPECT_EQ(direct.column, 5);
  EXPECT_EQ(direct.file, "f.yaml");
  const ScenarioIssue defaulted = s.issue_at("swarm.deployment.max_redraws", "m");
  EXPECT_EQ(defaulted.key_path, "swarm.deployment.max_redraws");
  EXPECT_EQ(defaulted.line, 4);
  EXPECT_EQ(s.issue_at("mission.goal[2]", "m").line, 6);
  EXPECT_EQ(s.issue_at("comms.delay_steps", "m").line, 0);
}

// --- the shipped bad-input fixtures ---------------------------------------------------

/// The `# expect: ...` text on a fixture's first line.
std::string expected_text(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::string first;
  std::getline(in, first);
  const std::string tag = "# expect: ";
  return first.rfind(tag, 0) == 0 ? first.substr(tag.size()) : std::string();
}

TEST(ScenarioFixtures, EveryBadFileFailsNamingItsKey) {
  const std::filesystem::path dir = std::filesystem::path(FLOCKSIM_TEST_DATA) / "bad";
  int checked = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.path().extension() != ".yaml") continue;
    SCOPED_TRACE(entry.path().string());
    const std::string expect = expected_text(entry.path());
    ASSERT_FALSE(expect.empty()) << "first line must be '# expect: <key path>'";
    std::string message;
    try {
      // Loading may succeed (no_deployment.yaml); then drawing must fail.
      const Scenario s = load_scenario_file(entry.path().string());
      draw_deployment(s, s.seed);
    } catch (const ScenarioError& e) {
      message = e.what();
    }
    ASSERT_FALSE(message.empty()) << "loaded and deployed without error";
    EXPECT_THAT(message, HasSubstr(expect));
    ++checked;
  }
  EXPECT_GE(checked, 23);  // tests/data/bad/*.yaml today: a lost fixture fails
}

TEST(ScenarioFixtures, NoDeploymentLoadsButCannotBeDrawn) {
  const std::string path = std::string(FLOCKSIM_TEST_DATA) + "/bad/no_deployment.yaml";
  const Scenario s = load_scenario_file(path);
  EXPECT_EQ(s.seed, 7u);
  try {
    draw_deployment(s, s.seed);
    FAIL() << "expected ScenarioError";
  } catch (const ScenarioError& e) {
    ASSERT_EQ(e.issues().size(), 1u);
    EXPECT_EQ(e.issues()[0].key_path, "swarm.deployment");
    EXPECT_EQ(e.issues()[0].file, path);
    EXPECT_EQ(e.issues()[0].line, 7);
    EXPECT_THAT(e.issues()[0].message, HasSubstr("in 5 draws (follower_half_width 50 m, link range 0.001 m)"));
  }
}

// --- deployment ----------------------------------------------------------------------

Scenario deployment_scenario(int count = 10, const std::string& extra = "") {
  return load_scenario_text("swarm:\n  count: " + std::to_string(count) +
                            "\n  deployment: {leader: [10, -20, 30]}\nmission: {goal: [200, 200, 200]}\n" + extra);
}

/// Connectivity of the F_R disc graph computed here independently (no obstacles).
bool connected(const std::vector<Vec3>& p, double range) {
  std::vector<bool> seen(p.size(), false);
  std::queue<std::size_t> frontier;
  frontier.push(0);
  seen[0] = true;
  std::size_t reached = 1;
  while (!frontier.empty()) {
    const std::size_t u = frontier.front();
    frontier.pop();
    for (std::size_t v = 0; v < p.size(); ++v)
      if (!seen[v] && (p[u] - p[v]).norm() < range) {
        seen[v] = true;
        ++reached;
        frontier.push(v);
      }
  }
  return reached == p.size();
}

TEST(Deployment, DeterministicForASeed) {
  const Scenario s = deployment_scenario();
  const auto a = draw_deployment(s, 42);
  const auto b = draw_deployment(s, 42);
  const auto c = draw_deployment(s.model, 42);
  ASSERT_EQ(a.size(), 10u);
  EXPECT_EQ(a, b);
  EXPECT_EQ(a, c);
}

TEST(Deployment, DifferentSeedsDifferentDraws) {
  const Scenario s = deployment_scenario();
  EXPECT_NE(draw_deployment(s, 1), draw_deployment(s, 2));
}

TEST(Deployment, EveryDrawIsConnectedAndInsideTheCube) {
  const Scenario s = deployment_scenario();
  const Vec3 leader(10, -20, 30);
  std::set<double> first_x;
  for (std::uint64_t seed = 0; seed < 200; ++seed) {
    const auto p = draw_deployment(s, seed);
    ASSERT_EQ(p.size(), 10u);
    EXPECT_TRUE(p.back().isApprox(leader));
    for (std::size_t i = 0; i + 1 < p.size(); ++i) {
      const Vec3 offset = p[i] - leader;
      EXPECT_LE(offset.cwiseAbs().maxCoeff(), 5.0 + kTol) << "seed " << seed << " robot " << i;
    }
    EXPECT_TRUE(connected(p, 10.0)) << "seed " << seed;
    first_x.insert(p[0].x());
  }
  EXPECT_GT(first_x.size(), 150u);  // draws really vary with the seed
}

TEST(Deployment, DrawsAvoidObstacles) {
  // A sphere filling part of the cube: accepted draws keep every robot clear of it.
  const Scenario s = load_scenario_text(R"(world:
  obstacles:
    - sphere: {center: [4, 4, 4], radius: 3}
swarm:
  count: 6
mission: {goal: [200, 200, 200]}
)");
  for (std::uint64_t seed = 0; seed < 50; ++seed) {
    const auto p = draw_deployment(s, seed);
    for (const Vec3& q : p) EXPECT_GT(s.model.world.clearance(q), 0.5) << "seed " << seed;
    EXPECT_TRUE(neighbour_graph_connected(p, 10.0, s.model.world)) << "seed " << seed;
  }
}

TEST(Deployment, ImpossibleDeploymentThrowsAtSwarmDeployment) {
  const Scenario s = load_scenario_text(R"(swarm:
  count: 5
  deployment:
    follower_half_width: 50
    max_redraws: 5
mission: {goal: [200, 200, 200]}
leader_flocking: {follower_range: 0.001}
)",
                                        "impossible.yaml");
  try {
    draw_deployment(s, 1);
    FAIL() << "expected ScenarioError";
  } catch (const ScenarioError& e) {
    ASSERT_EQ(e.issues().size(), 1u);
    EXPECT_EQ(e.issues()[0].key_path, "swarm.deployment");
    EXPECT_EQ(e.issues()[0].line, 3);
    EXPECT_THAT(e.what(), HasSubstr("impossible.yaml:3:3: swarm.deployment: no connected, collision-free deployment "
                                    "found in 5 draws"));
  }
  // Without file context only the key path is named.
  try {
    draw_deployment(s.model, 1);
    FAIL() << "expected ScenarioError";
  } catch (const ScenarioError& e) {
    EXPECT_EQ(e.issues()[0].line, 0);
    EXPECT_THAT(e.what(), HasSubstr("swarm.deployment: no connected"));
  }
}

// position_jitter: the written start moved per run, within ±j per axis, clear of
// the obstacles and of each other, the same for a seed whatever the method.
TEST(Deployment, JitterMovesWrittenPositionsPerSeedWithinTheBox) {
  const std::string text = R"(world:
  obstacles:
    - sphere: {center: [0, 0, 3], radius: 1.2}
swarm:
  count: 3
  body_radius: 0.3
  max_acceleration: 1.0
  deployment:
    positions: [[0, 0, 0], [1, 0, 0], [2, 0, 0]]
    position_jitter: [0.4, 0.4, 1.5]
mission: {goal: [200, 200, 200]}
)";
  const Scenario s = load_scenario_text(text);
  const Scenario other = load_scenario_text("controller: reynolds\n" + text);  // another method, the same start
  std::set<double> xs;
  for (std::uint64_t seed = 0; seed < 100; ++seed) {
    const auto p = draw_deployment(s, seed);
    ASSERT_EQ(p.size(), 3u);
    EXPECT_EQ(p, draw_deployment(other, seed));
    for (std::size_t i = 0; i < p.size(); ++i) {
      const Vec3 d = p[i] - s.model.deployment.positions[i];
      EXPECT_LE(std::abs(d.x()), 0.4);
      EXPECT_LE(std::abs(d.y()), 0.4);
      EXPECT_LE(std::abs(d.z()), 1.5);
      EXPECT_GT(s.model.world.clearance(p[i]), 0.3) << "seed " << seed;
      for (std::size_t j = 0; j < i; ++j) EXPECT_GT((p[i] - p[j]).norm(), 0.6) << "seed " << seed;
    }
    xs.insert(p[0].x());
  }
  EXPECT_GT(xs.size(), 90u);
  // [jx, jy] keeps z as written; without jitter the positions are returned as written.
  const Scenario planar = load_scenario_text(R"(swarm:
  count: 2
  deployment: {positions: [[0, 0, 1], [3, 0, 1]], position_jitter: [0.5, 0.5]}
mission: {goal: [200, 200, 200]}
)");
  for (const Vec3& q : draw_deployment(planar, 7)) EXPECT_EQ(q.z(), 1.0);
  EXPECT_NE(draw_deployment(planar, 7), planar.model.deployment.positions);
}

TEST(Deployment, JitterNeedsPositionsAndNonNegativeValues) {
  const auto none = issues_of(R"(swarm:
  count: 2
  deployment: {position_jitter: [0.5, 0.5]}
mission: {goal: [200, 200, 200]}
)");
  const ScenarioIssue* a = find_issue(none, "swarm.deployment.position_jitter");
  ASSERT_NE(a, nullptr) << all(none);
  EXPECT_THAT(a->message, HasSubstr("needs swarm.deployment.positions"));
  EXPECT_EQ(a->line, 3);
  const auto negative = issues_of(R"(swarm:
  count: 2
  deployment: {positions: [[0, 0, 0], [3, 0, 0]], position_jitter: [0.5, -1, 0]}
mission: {goal: [200, 200, 200]}
)");
  // The declared range (issue 26) names the offending axis.
  const ScenarioIssue* b = find_issue(negative, "swarm.deployment.position_jitter[1]");
  ASSERT_NE(b, nullptr) << all(negative);
  EXPECT_THAT(b->message, HasSubstr("must be >= 0 (got -1)"));
}

TEST(Deployment, InvalidHandBuiltModelThrows) {
  Model model = deployment_scenario().model;
  model.deployment.max_redraws = 0;
  EXPECT_THROW(draw_deployment(model, 1), ScenarioError);
  model.deployment.max_redraws = 10;
  model.deployment.positions = {Vec3::Zero()};
  EXPECT_THROW(draw_deployment(model, 1), ScenarioError);
}

// --- shipped scenarios -------------------------------------------------------------------

class ScenarioDirEnv {
 public:
  explicit ScenarioDirEnv(const std::string& dir) {
    if (const char* old = std::getenv("FLOCKSIM_SCENARIO_DIR")) old_ = old;
    ::setenv("FLOCKSIM_SCENARIO_DIR", dir.c_str(), 1);
  }
  ~ScenarioDirEnv() {
    if (old_)
      ::setenv("FLOCKSIM_SCENARIO_DIR", old_->c_str(), 1);
    else
      ::unsetenv("FLOCKSIM_SCENARIO_DIR");
  }

 private:
  std::optional<std::string> old_;
};

TEST(ShippedScenarios, ListsYamlFilesRecursivelySortedByName) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("flocksim_scen_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir / "paper");
  std::ofstream(dir / "zeta.yaml") << "description: last one\n" << kMinimal;
  std::ofstream(dir / "paper" / "b.yaml") << "description: \"second\"\n" << kMinimal;
  std::ofstream(dir / "paper" / "a.yaml") << "name: a\n" << kMinimal;
  std::ofstream(dir / "notes.txt") << "not a scenario\n";
  {
    const ScenarioDirEnv env(dir.string());
    EXPECT_EQ(shipped_scenario_dir(), dir.string());
    const auto found = shipped_scenarios();
    ASSERT_EQ(found.size(), 3u);
    EXPECT_EQ(found[0].name, "paper/a");
    EXPECT_EQ(found[0].description, "");
    EXPECT_EQ(found[1].name, "paper/b");
    EXPECT_EQ(found[1].description, "second");
    EXPECT_EQ(found[2].name, "zeta");
    EXPECT_EQ(found[2].description, "last one");
    EXPECT_TRUE(fs::path(found[2].path).is_absolute());
    EXPECT_TRUE(fs::equivalent(found[2].path, dir / "zeta.yaml"));
  }
  fs::remove_all(dir);
}

TEST(ShippedScenarios, DefaultDirectoryIsTheSourceTree) {
  if (std::getenv("FLOCKSIM_SCENARIO_DIR")) GTEST_SKIP() << "FLOCKSIM_SCENARIO_DIR is set";
  EXPECT_TRUE(std::filesystem::equivalent(shipped_scenario_dir(), std::string(FLOCKSIM_SOURCE_DIR) + "/scenarios"));
}

TEST(ShippedScenarios, EveryShippedScenarioLoadsAndDeploys) {
  const ScenarioDirEnv env(std::string(FLOCKSIM_SOURCE_DIR) + "/scenarios");
  // Every *.yaml under scenarios/ is listed (28 today), so the loop cannot pass empty.
  std::size_t on_disk = 0;
  for (const auto& e : std::filesystem::recursive_directory_iterator(std::string(FLOCKSIM_SOURCE_DIR) + "/scenarios"))
    on_disk += e.path().extension() == ".yaml";
  ASSERT_GE(on_disk, 28u);
  ASSERT_EQ(shipped_scenarios().size(), on_disk);
  for (const auto& shipped : shipped_scenarios()) {
    SCOPED_TRACE(shipped.path);
    try {
      const Scenario s = load_scenario_file(shipped.path);
      EXPECT_EQ(draw_deployment(s, s.seed).size(), s.model.robots.size());
    } catch (const ScenarioError& e) {
      ADD_FAILURE() << e.what();
    }
  }
}


// --- walls and posts (plane, cylinder) ------------------------------------------

TEST(ScenarioObstacles, PlaneAndCylinderLoadAfterTheOtherKinds) {
  const Scenario s = load_scenario_text(R"(world:
  obstacles:
    - cylinder: {center: [50, 60], radius: 4, z_min: 0, z_max: 30}
    - plane: {point: [0, 0, -10], normal: [0, 0, 2]}
    - sphere: {center: [100, 100, 100], radius: 5}
    - cylinder: {center: [-50, 0], radius: 2}
)" + std::string(kMinimal));
  const World& w = s.model.world;
  ASSERT_EQ(w.obstacle_count(), 4);
  // World order: spheres, boxes, circles, polygons, planes, cylinders.
  EXPECT_TRUE(std::holds_alternative<Sphere>(w.obstacles()[0]));
  const auto planes = w.shapes_of<Plane>();
  ASSERT_EQ(planes.size(), 1u);
  EXPECT_EQ(planes[0].normal, Vec3(0, 0, 1));
  const auto cylinders = w.shapes_of<Cylinder>();
  ASSERT_EQ(cylinders.size(), 2u);
  EXPECT_EQ(cylinders[0].center, Eigen::Vector2d(50, 60));
  EXPECT_EQ(cylinders[0].z_max, 30.0);
  EXPECT_EQ(cylinders[1].z_min, -kInfinity);
  EXPECT_EQ(cylinders[1].z_max, kInfinity);
  EXPECT_TRUE(std::holds_alternative<Cylinder>(w.obstacles()[3]));
  // The goal check names the item in the file.
  const auto issues = issues_of(R"(world:
  obstacles:
    - cylinder: {center: [200, 200], radius: 4}
swarm:
  count: 4
mission:
  goal: [200, 200, 200]
)");
  ASSERT_EQ(issues.size(), 1u) << all(issues);
  EXPECT_THAT(issues[0].message, HasSubstr("world.obstacles[0]"));
}

TEST(ScenarioObstacles, PlaneAndCylinderErrors) {
  const std::string tail = kMinimal;
  expect_single("world:\n  obstacles:\n    - plane: {point: [0, 0, 0], normal: [0, 0, 0]}\n" + tail,
                "world.obstacles[0].plane.normal", 3, "must be non-zero");
  expect_single("world:\n  obstacles:\n    - plane: {point: [0, 0, 0]}\n" + tail, "world.obstacles[0].plane.normal",
                3, "required key missing");
  expect_single("world:\n  obstacles:\n    - cylinder: {center: [0, 0], radius: 1, z_min: 5, z_max: 5}\n" + tail,
                "world.obstacles[0].cylinder.z_max", 3, "must be > z_min = 5 (got 5)");
  expect_single("world:\n  obstacles:\n    - cylinder: {center: [0, 0], radius: 0}\n" + tail,
                "world.obstacles[0].cylinder.radius", 3, "must be > 0");
  expect_single("world:\n  obstacles:\n    - cylinder: {center: [0, 0, 1], radius: 1}\n" + tail,
                "world.obstacles[0].cylinder.center", 3, "expected a list of 2 numbers [x, y]");
  expect_single("world:\n  obstacles:\n    - wall: {point: [0, 0, 0]}\n" + tail, "world.obstacles[0].wall", 3,
                "unknown key 'wall'");
}

// swarm.deployment.velocities: a peer's exact state, one velocity per robot, checked (never saturated).
TEST(ScenarioDeployment, ExplicitVelocitiesStartTheRunExactly) {
  const std::string head =
      "controller: vasarhelyi\nswarm:\n  count: 2\n  max_speed: 7\n  deployment:\n"
      "    positions: [[0, 0, 40], [30, 0, 40]]\n";
  const Scenario ok = load_scenario_text(head + "    velocities: [[1.5, -2, 0.25], [0, 3, -1]]\n", "test.yaml");
  ASSERT_EQ(ok.model.deployment.velocities.size(), 2u);
  EXPECT_EQ(ok.model.deployment.velocities[0], Vec3(1.5, -2, 0.25));
  // The simulation starts in exactly that state (speed and heading follow).
  Simulation sim(ok.model, ok.seed);
  EXPECT_EQ(sim.velocities()[0], Vec3(1.5, -2, 0.25));
  EXPECT_EQ(sim.velocities()[1], Vec3(0, 3, -1));
  EXPECT_FALSE(load_scenario_text(head, "test.yaml").model.deployment.velocities.size());

  // Wrong list length, wrong vector length, too fast: file:line:col and key path.
  auto issues = issues_of(head + "    velocities: [[1, 0, 0]]\n");
  ASSERT_EQ(issues.size(), 1u) << all(issues);
  EXPECT_EQ(issues[0].key_path, "swarm.deployment.velocities");
  EXPECT_THAT(issues[0].str(), HasSubstr("test.yaml:7:17: "));
  EXPECT_THAT(issues[0].message, HasSubstr("expected exactly swarm.count = 2 velocities"));
  issues = issues_of(head + "    velocities:\n      - [1, 0, 0]\n      - [1, 0]\n");
  ASSERT_EQ(issues.size(), 1u) << all(issues);
  EXPECT_EQ(issues[0].key_path, "swarm.deployment.velocities[1]");
  EXPECT_THAT(issues[0].str(), HasSubstr("test.yaml:9:9: "));
  EXPECT_THAT(issues[0].message, HasSubstr("expected a list of 3 numbers"));
  issues = issues_of(head + "    velocities: [[1, 0, 0], [8, 0, 0]]\n");
  ASSERT_EQ(issues.size(), 1u) << all(issues);
  EXPECT_EQ(issues[0].key_path, "swarm.deployment.velocities[1]");
  EXPECT_THAT(issues[0].str(), HasSubstr("test.yaml:7:29: "));
  EXPECT_THAT(issues[0].message, HasSubstr("exceeds swarm.max_speed = 7"));
  // One velocity source at a time.
  issues = issues_of(head + "    velocities: [[1, 0, 0], [1, 0, 0]]\n    initial_velocity: {min: [0, 0, 0], max: [1, 1, 1]}\n");
  ASSERT_EQ(issues.size(), 1u) << all(issues);
  EXPECT_THAT(issues[0].message, HasSubstr("either velocities or initial_velocity"));
  // Unicycles have no velocity state to set.
  issues = issues_of("swarm:\n  count: 2\n  deployment:\n    positions: [[0, 0, 0], [3, 0, 0]]\n"
                     "    velocities: [[0, 0, 0], [0, 0, 0]]\nmission:\n  goal: [200, 200, 200]\ncontroller: sa_flocking\n");
  ASSERT_FALSE(issues.empty());
  EXPECT_THAT(all(issues), HasSubstr("only double_integrator and holonomic robots take start velocities"));
}

// swarm.line_of_sight: obstacles hide neighbours unless it is false (SwarmLab's sensing).
TEST(ScenarioSwarm, LineOfSightSwitchReachesTheRobots) {
  const std::string head = "controller: vasarhelyi\nswarm:\n  count: 2\n";
  EXPECT_TRUE(load_scenario_text(head, "test.yaml").model.robots[0].line_of_sight);
  EXPECT_FALSE(load_scenario_text(head + "  line_of_sight: false\n", "test.yaml").model.robots[1].line_of_sight);
  // swarmlab_compat senses as SwarmLab does, whatever the swarm section says.
  EXPECT_FALSE(load_scenario_text(head + "vasarhelyi: {swarmlab_compat: on}\n", "test.yaml").model.robots[0].line_of_sight);
  expect_single(head + "  line_of_sight: maybe\n", "swarm.line_of_sight", 4, "must be one of");
}

// swarm.deployment.initial_velocity: a per-axis box, double integrators and holonomic robots only.
TEST(ScenarioDeployment, InitialVelocityBox) {
  const std::string head = "controller: olfati_saber\nswarm:\n  count: 4\n  planar: true\n  deployment:\n";
  const Scenario ok = load_scenario_text(head + "    initial_velocity: {min: [-2, -2], max: [-1, -1]}\n", "test.yaml");
  ASSERT_TRUE(ok.model.deployment.initial_velocity.has_value());
  EXPECT_EQ(ok.model.deployment.initial_velocity->min, Vec3(-2, -2, 0));
  EXPECT_EQ(ok.model.deployment.initial_velocity->max, Vec3(-1, -1, 0));
  const Scenario three = load_scenario_text(head + "    initial_velocity: {min: [0, 0, -1], max: [1, 1, 1]}\n", "test.yaml");
  EXPECT_EQ(three.model.deployment.initial_velocity->min, Vec3(0, 0, -1));
  EXPECT_FALSE(load_scenario_text(head, "test.yaml").model.deployment.initial_velocity.has_value());

  // A bad value names file:line:col.
  auto issues = issues_of(head + "    initial_velocity: {min: [-2, -2], max: [-3, -1]}\n");
  ASSERT_EQ(issues.size(), 1u) << all(issues);
  EXPECT_EQ(issues[0].key_path, "swarm.deployment.initial_velocity.max");
  EXPECT_THAT(issues[0].str(), HasSubstr("test.yaml:6:44: "));
  EXPECT_THAT(issues[0].message, HasSubstr("must be >= min = "));
  issues = issues_of(head + "    initial_velocity: {min: [-2, x], max: [-1, -1]}\n");
  ASSERT_EQ(issues.size(), 1u) << all(issues);
  EXPECT_EQ(issues[0].key_path, "swarm.deployment.initial_velocity.min[1]");
  EXPECT_THAT(issues[0].str(), HasSubstr("test.yaml:6:34: "));
  expect_single(head + "    initial_velocity: {max: [1, 1]}\n", "swarm.deployment.initial_velocity.min", 6,
                "required key missing");
  expect_single(head + "    initial_velocity: {min: [0, 0], max: [1, 1], mid: 2}\n",
                "swarm.deployment.initial_velocity.mid", 6, "unknown key 'mid'");
  // Unicycles take an initial_speed along their heading instead.
  issues = issues_of("swarm:\n  count: 4\n  deployment:\n    initial_velocity: {min: [0, 0, 0], max: [1, 1, 1]}\n" +
                     std::string("mission:\n  goal: [200, 200, 200]\ncontroller: sa_flocking\n"));
  ASSERT_FALSE(issues.empty());
  EXPECT_THAT(all(issues), HasSubstr("only double_integrator and holonomic robots"));
}

}  // namespace
}  // namespace flocksim
