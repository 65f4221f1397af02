// Fault injection (scenario section `faults:`): loading, the medium under
// per-class loss and cuts, disabled robots, leader loss, sensor noise, drift
// and contact resolution.
#include <gtest/gtest.h>

#include <cmath>
#include <numeric>
#include <string>
#include <vector>

#include "flocksim/batch.hpp"
#include "flocksim/output.hpp"
#include "methods/leader_flocking/leader_flocking.hpp"
#include "flocksim/scenario.hpp"
#include "flocksim/sensing.hpp"
#include "flocksim/simulation.hpp"

using namespace flocksim;

namespace {

std::vector<ScenarioIssue> issues_of(const std::string& yaml) {
  try {
    load_scenario_text(yaml, "test.yaml");
  } catch (const ScenarioError& e) {
    return e.issues();
  }
  return {};
}

// Four robots in a square of side 8 m (F_R = 10): the leader (3) at the origin,
// relays 0 at +x and 1 at +y, and follower 2 in the far corner, 11.3 m from
// the leader, so it is reached through a relay. The goal lies away from the
// relays, so a robot left behind falls out of range once the leader moves.
constexpr const char* kRelay = R"(
name: relay
controller: leader_flocking
time: {dt: 1.0, max_steps: 300}
swarm:
  count: 4
  process_noise_sigma: 0.1
  deployment:
    positions: [[8, 0, 0], [0, 8, 0], [8, 8, 0], [0, 0, 0]]
mission: {goal: [-80, -40, 0]}
leader_flocking:
  follower_range: 10
  leader_range: 20
  sonar_range: 40
)";

std::string with(const std::string& base, const std::string& extra) { return base + extra; }

}  // namespace

// --- loading -----------------------------------------------------------------

TEST(FaultsLoading, EveryKeyReachesTheModel) {
  const Scenario s = load_scenario_text(with(kRelay, R"(
faults:
  disable:
    - {robot: 0, time: 2}
    - {robot: leader, time: 50}
  cuts:
    - {between: [1, 2], from: 5, until: 9}
    - {between: [0, 3]}
  message_loss: {leader: 0.25, peer: 1.0}
  message_delay_steps: {peer: 2}
  sensor_noise: {neighbour_sigma: 0.3, sonar_sigma: 0.1}
  drift: {velocity: [0.1, 0, 0], gradient: [0, 0.01, 0, 0, 0, 0, 0, 0, 0]}
  leader_loss_grace: 15
)"));
  const Faults& f = s.model.faults;
  ASSERT_EQ(f.disable.size(), 2u);
  EXPECT_EQ(f.disable[0].robot, 0);
  EXPECT_DOUBLE_EQ(f.disable[0].time, 2.0);
  EXPECT_EQ(f.disable[1].robot, 3);  // "leader" is robot N − 1
  ASSERT_EQ(f.cuts.size(), 2u);
  EXPECT_EQ(f.cuts[0].a, 1);
  EXPECT_EQ(f.cuts[0].b, 2);
  EXPECT_DOUBLE_EQ(f.cuts[0].until, 9.0);
  EXPECT_TRUE(std::isinf(f.cuts[1].until));
  ASSERT_TRUE(s.model.comms.leader_links && s.model.comms.peer_links);
  EXPECT_DOUBLE_EQ(s.model.comms.leader_links->loss_probability, 0.25);
  EXPECT_EQ(s.model.comms.leader_links->delay_steps, 0);  // comms' value where not given
  EXPECT_DOUBLE_EQ(s.model.comms.peer_links->loss_probability, 1.0);
  EXPECT_EQ(s.model.comms.peer_links->delay_steps, 2);
  EXPECT_DOUBLE_EQ(f.neighbour_noise_sigma, 0.3);
  EXPECT_DOUBLE_EQ(f.sonar_noise_sigma, 0.1);
  EXPECT_TRUE(f.has_drift());
  EXPECT_NEAR((f.drift(Vec3(0, 10, 0)) - Vec3(0.2, 0, 0)).norm(), 0.0, 1e-12);
  EXPECT_DOUBLE_EQ(f.leader_loss_grace, 15.0);
}

TEST(FaultsLoading, NoSectionMeansNoFaults) {
  const Scenario s = load_scenario_text(kRelay);
  EXPECT_TRUE(s.model.faults.disable.empty());
  EXPECT_TRUE(s.model.faults.cuts.empty());
  EXPECT_FALSE(s.model.comms.leader_links || s.model.comms.peer_links);
  EXPECT_FALSE(s.model.faults.has_drift());
  EXPECT_EQ(s.model.contact, ContactPolicy::EndRun);
}

TEST(FaultsLoading, BadValuesAreReportedAtTheirKeyAndLine) {
  const auto issues = issues_of(with(kRelay, R"(
faults:
  disable:
    - {robot: 4, time: 2}
    - {time: -1, robot: 1}
  cuts:
    - {between: [2, 2]}
    - {between: [0, 1], from: 5, until: 3}
  message_loss: {peer: 1.5, lead: 0.1}
  drift: {gradient: [0.1, 0.2, 0.3]}
)"));
  auto has = [&](const std::string& path, const std::string& text, int line) {
    for (const auto& i : issues)
      if (i.key_path == path && i.message.find(text) != std::string::npos && i.line == line) return true;
    return false;
  };
  for (const auto& i : issues) SCOPED_TRACE(i.str());
  EXPECT_TRUE(has("faults.disable[0].robot", "must be < swarm.count = 4", 18));
  EXPECT_TRUE(has("faults.disable[1].time", "must be >= 0", 19));
  EXPECT_TRUE(has("faults.cuts[0].between", "two different robots", 21));
  EXPECT_TRUE(has("faults.cuts[1].until", "must be > from = 5", 22));
  EXPECT_TRUE(has("faults.message_loss.peer", "must be in [0, 1]", 23));
  EXPECT_TRUE(has("faults.message_loss.lead", "did you mean 'leader'", 23));
  EXPECT_TRUE(has("faults.drift.gradient", "expected 9 numbers", 24));
  EXPECT_EQ(issues.size(), 7u);
}

TEST(FaultsLoading, MethodAHasNoLeaderToName) {
  std::string yaml = R"(
name: a
controller: sa_flocking
swarm:
  count: 2
  deployment: {positions: [[0, 0], [0, 1]]}
faults:
  disable: [{robot: leader, time: 1}]
  message_loss: {leader: 0.5}
)";
  const auto issues = issues_of(yaml);
  ASSERT_EQ(issues.size(), 2u);
  EXPECT_EQ(issues[0].key_path, "faults.disable[0].robot");
  EXPECT_NE(issues[0].message.find("sa_flocking has none"), std::string::npos);
  EXPECT_EQ(issues[1].key_path, "faults.message_loss.leader");
}

// --- the medium ----------------------------------------------------------------

namespace {

// Three robots in a row 5 m apart, robot 2 the leader; every robot broadcasts
// once per step for `steps` steps. Returns deliveries per (sender, receiver).
std::array<std::array<int, 3>, 3> deliveries(const CommsConfig& config, const std::vector<std::pair<int, int>>* cut,
                                             int steps) {
  std::vector<RobotSpec> robots(3);
  for (int i = 0; i < 3; ++i) {
    robots[static_cast<std::size_t>(i)].id = i;
    robots[static_cast<std::size_t>(i)].comm_range = 20.0;
  }
  robots[2].leader = true;
  const std::vector<Vec3> positions{{0, 0, 0}, {5, 0, 0}, {10, 0, 0}};
  SpatialGrid grid;
  grid.build(positions, 20.0);
  const World world;
  Medium medium(config, 3, 7);
  medium.set_faults(nullptr, cut);
  std::array<std::array<int, 3>, 3> count{};
  for (int k = 0; k <= steps + 10; ++k) {
    medium.deliver(k);
    for (int r = 0; r < 3; ++r)
      for (const Message& m : medium.inbox(r)) ++count[static_cast<std::size_t>(m.sender)][static_cast<std::size_t>(r)];
    if (k >= steps) continue;
    for (int s = 0; s < 3; ++s) {
      std::vector<Message> out{Message{-1, kBroadcast, HopsMsg{1, s}}};
      medium.send(s, out, k, positions, robots, world, grid);
    }
  }
  return count;
}

}  // namespace

TEST(FaultsMedium, LossOneOnALinkClassBehavesAsACut) {
  CommsConfig lossy;
  lossy.peer_links = LinkQuality{0, 1.0};
  const std::vector<std::pair<int, int>> peer_cut{{0, 1}};
  const auto by_loss = deliveries(lossy, nullptr, 50);
  const auto by_cut = deliveries(CommsConfig{}, &peer_cut, 50);
  EXPECT_EQ(by_loss, by_cut);
  EXPECT_EQ(by_loss[0][1], 0);   // the follower–follower link carries nothing
  EXPECT_EQ(by_loss[1][0], 0);
  EXPECT_EQ(by_loss[2][0], 50);  // leader links are untouched
  EXPECT_EQ(by_loss[1][2], 50);
}

TEST(FaultsMedium, EachLinkClassHasItsOwnLossAndDelay) {
  CommsConfig config;
  config.leader_links = LinkQuality{3, 0.5};
  const auto count = deliveries(config, nullptr, 2000);
  EXPECT_EQ(count[0][1], 2000);  // peers: lossless
  const double leader_rate = (count[2][0] + count[0][2]) / 4000.0;
  EXPECT_NEAR(leader_rate, 0.5, 0.04);

  // Delay: a leader message sent at step 0 is read at step 1 + 3 = 4, a peer one at 1.
  std::vector<RobotSpec> robots(2);
  robots[1].leader = true;
  robots[0].comm_range = robots[1].comm_range = 20.0;
  robots[1].id = 1;
  CommsConfig slow;
  slow.leader_links = LinkQuality{3, 0.0};
  Medium medium(slow, 2, 1);
  const std::vector<Vec3> positions{{0, 0, 0}, {1, 0, 0}};
  SpatialGrid grid;
  grid.build(positions, 20.0);
  std::vector<Message> out{Message{-1, kBroadcast, HopsMsg{1, 0}}};
  medium.send(1, out, 0, positions, robots, World{}, grid);
  for (int k = 1; k <= 3; ++k) {
    medium.deliver(k);
    EXPECT_TRUE(medium.inbox(0).empty()) << "step " << k;
  }
  medium.deliver(4);
  EXPECT_EQ(medium.inbox(0).size(), 1u);
}

// --- disabled robots -----------------------------------------------------------

TEST(FaultsDisable, ADisabledRelayLeadsToARebuiltTreeAndEveryoneReachableGathers) {
  const Scenario s = load_scenario_text(with(kRelay, R"(
  roster_timeout_steps: 30
  parent_heartbeat: "on"
faults:
  disable: [{robot: 0, time: 2}]
)"));
  Simulation sim(s.model, 1);
  int max_epoch = 0;
  bool rebuilt_through_other_relay = false, dead_parent_later = false;
  Vec3 where_disabled = Vec3::Zero();
  while (!sim.finished()) {
    sim.step();
    if (sim.time() == 2.0) where_disabled = sim.positions()[0];
    const auto st = sim.status(2);  // gathering, mode, hops, parent, epoch
    max_epoch = std::max(max_epoch, static_cast<int>(st[4]));
    if (sim.time() > 2.0 && st[3] == 1.0) rebuilt_through_other_relay = true;
    if (st[4] >= 2 && st[3] == 0.0) dead_parent_later = true;
  }
  EXPECT_FALSE(dead_parent_later) << "a rebuilt tree still hangs follower 2 on the disabled relay";
  EXPECT_TRUE(sim.disabled(0));
  EXPECT_FALSE(sim.disabled(2));
  EXPECT_TRUE(rebuilt_through_other_relay) << "follower 2 never took relay 1 as parent";
  EXPECT_GE(max_epoch, 2);
  EXPECT_EQ(sim.metrics().end, EndReason::Goal);
  // Everyone still reachable arrived with the leader; the disabled relay stayed put.
  const Vec3 leader = sim.positions()[3];
  for (int i : {1, 2}) EXPECT_LT((sim.positions()[static_cast<std::size_t>(i)] - leader).norm(), 10.0) << i;
  EXPECT_EQ(sim.positions()[0], where_disabled);
  EXPECT_EQ(sim.metrics().disabled_robots, 1);
}

TEST(FaultsDisable, PaperRosterWaitsForTheDisabledFollowerForever) {
  // Without roster_timeout_steps the leader's eq. (3) keeps counting the dead
  // relay, which never comes: the swarm gathers again and again and never
  // reaches the goal. This is where the paper's method breaks (docs/robustness.md).
  const Scenario s = load_scenario_text(with(kRelay, R"(
faults:
  disable: [{robot: 0, time: 2}]
)"));
  const RunSummary r = run_once(s, 1);
  EXPECT_EQ(r.end_reason, "time_limit");
  EXPECT_FALSE(r.success);
}

TEST(FaultsDisable, ADisabledRobotOnlyDrifts) {
  const Scenario s = load_scenario_text(with(kRelay, R"(
faults:
  disable: [{robot: 1, time: 0}]
  drift: {velocity: [0.5, 0, 0]}
)"));
  Simulation sim(s.model, 3);
  for (int k = 0; k < 10; ++k) sim.step();
  // Carried by the current only: 10 steps × 0.5 m/s × 1 s, no process noise, no command.
  EXPECT_NEAR((sim.positions()[1] - Vec3(5, 8, 0)).norm(), 0.0, 1e-12);
  EXPECT_EQ(sim.velocities()[1], Vec3::Zero());
}

TEST(FaultsDisable, LeaderLossEndsTheRunWithItsOwnStatusAndFollowersStayTogether) {
  const std::string scenario = R"(
name: leader-loss
controller: leader_flocking
time: {dt: 1.0, max_steps: 1000}
swarm:
  count: 6
  process_noise_sigma: 0.5
  deployment: {leader: [0, 0, 0], follower_half_width: 5}
mission: {goal: [300, 0, 0]}
leader_flocking:
  leader_silent: cohere
  leader_lost_steps: 0  # cohere right after the command timeout (the results this test pins)
  separation: {enabled: "off", leader_lockstep: "off"}  # as measured in docs/robustness.md (before issue 21's separation)
faults:
  disable: [{robot: leader, time: 20}]
  leader_loss_grace: 100
)";
  const Scenario s = load_scenario_text(scenario);
  int connected = 0;
  for (int seed = 1; seed <= 10; ++seed) {
    const RunSummary r = run_once(s, static_cast<std::uint64_t>(seed));
    EXPECT_EQ(r.end_reason, "leader_lost");
    EXPECT_FALSE(r.success);
    ASSERT_TRUE(r.leader_lost_time);
    EXPECT_DOUBLE_EQ(*r.leader_lost_time, 20.0);
    EXPECT_EQ(r.steps, 120);
    EXPECT_LT(r.follower_spread_final, 15.0);  // after 100 s of σ = 0.5 m noise with no leader
    connected += r.followers_connected_final;
  }
  EXPECT_EQ(connected, 10);
}

// --- cuts ------------------------------------------------------------------------

TEST(FaultsCut, ACutLinkIsNeitherSensedNorCarriesMessages) {
  // Cut every link of follower 2: it cannot hear the tree, so after the cut it
  // is never given a parent; once the cut ends it joins.
  const Scenario s = load_scenario_text(with(kRelay, R"(
faults:
  cuts:
    - {between: [2, 0], until: 40}
    - {between: [2, 1], until: 40}
    - {between: [2, 3], until: 40}
)"));
  Simulation sim(s.model, 1);
  bool parent_during_cut = false, parent_after_cut = false;
  while (!sim.finished() && sim.time() < 150) {
    sim.step();
    const double parent = sim.status(2)[3];
    if (sim.time() < 40 && parent >= 0) parent_during_cut = true;
    if (sim.time() >= 40 && parent >= 0) parent_after_cut = true;
  }
  EXPECT_FALSE(parent_during_cut);
  EXPECT_TRUE(parent_after_cut);
}

// --- sensor noise -------------------------------------------------------------------

TEST(FaultsNoise, ReadingNoiseHasTheGivenSpreadAndNeverFlipsARange) {
  Rng rng(5);
  double sum = 0.0, sum2 = 0.0, range_sum = 0.0, range_sum2 = 0.0;
  int zeros = 0;
  const int n = 20000;
  for (int k = 0; k < n; ++k) {
    std::vector<NeighbourReading> nb{{1, Vec3(3, 4, 0), 5.0}};
    std::vector<Vec3> echoes{Vec3(0, 2, 0), Vec3(0.05, 0, 0)};
    perturb_readings(0.2, 0.1, true, rng, nb, echoes);
    const double dx = nb[0].relative_position.x() - 3.0;
    sum += dx;
    sum2 += dx * dx;
    EXPECT_EQ(nb[0].relative_position.z(), 0.0);
    EXPECT_DOUBLE_EQ(nb[0].distance, nb[0].relative_position.norm());
    const double r = echoes[0].norm();
    range_sum += r - 2.0;
    range_sum2 += (r - 2.0) * (r - 2.0);
    EXPECT_NEAR(echoes[0].x(), 0.0, 1e-12);  // the bearing is kept
    EXPECT_GE(echoes[1].x(), 0.0);           // a short range clamps at 0, never flips
    zeros += echoes[1].x() == 0.0;
  }
  EXPECT_NEAR(sum / n, 0.0, 0.01);
  EXPECT_NEAR(std::sqrt(sum2 / n), 0.2, 0.01);
  EXPECT_NEAR(range_sum / n, 0.0, 0.005);
  EXPECT_NEAR(std::sqrt(range_sum2 / n), 0.1, 0.005);
  EXPECT_GT(zeros, n / 4);  // P(0.05 + N(0, 0.1²) < 0) ≈ 0.31
}

TEST(FaultsNoise, NoisyRunsAreReproducibleAndDifferFromClean) {
  const Scenario clean = load_scenario_text(kRelay);
  const Scenario noisy = load_scenario_text(with(kRelay, "faults: {sensor_noise: {neighbour_sigma: 1.0}}\n"));
  // The whole summary (every figure and metric, the wall clock aside) and every state.
  std::vector<std::vector<Vec3>> pa, pb;
  const auto record = [](std::vector<std::vector<Vec3>>& into) {
    return [&into](const Simulation& sim) { into.push_back(sim.positions()); };
  };
  RunSummary a = run_once(noisy, 4, nullptr, record(pa)), b = run_once(noisy, 4, nullptr, record(pb));
  RunSummary c = run_once(clean, 4);
  a.wall_time = b.wall_time = c.wall_time = 0.0;
  EXPECT_EQ(run_summary_json(a), run_summary_json(b));
  ASSERT_GT(pa.size(), 1u);
  EXPECT_EQ(pa, pb);
  EXPECT_NE(run_summary_json(a), run_summary_json(c));
  EXPECT_NE(a.min_interrobot, c.min_interrobot);
}

// --- drift and contacts --------------------------------------------------------------

TEST(FaultsContact, DriftPressesRobotsOnAnObstacleWithoutPenetrationWhenResolved) {
  const Scenario s = load_scenario_text(R"(
name: wall
controller: leader_flocking
time: {dt: 1.0, max_steps: 200}
world:
  contact: resolve
  obstacles: [{box: {min: [20, -50, -50], max: [30, 50, 50]}}]
swarm:
  count: 4
  process_noise_sigma: 0.3
  deployment: {positions: [[0, 0, 0], [0, 1, 0], [0, 0.5, 0.5], [-3, 0, 0]]}
mission: {goal: [-500, 0, 0]}
leader_flocking: {follower_range: 10, leader_range: 20, sonar_range: 40}
faults:
  drift: {velocity: [4, 0, 0]}   # faster than the robots: nobody can escape the wall
)");
  Simulation sim(s.model, 2);
  while (!sim.finished()) {
    sim.step();
    for (std::size_t i = 0; i < sim.positions().size(); ++i) {
      const Vec3& p = sim.positions()[i];
      ASSERT_TRUE(is_finite(p));
      ASSERT_GE(s.model.world.clearance(p) - 0.5, -1e-9) << "robot " << i << " at step " << sim.step_index();
    }
  }
  EXPECT_EQ(sim.metrics().end, EndReason::TimeLimit);  // contacts do not end a resolved run
  EXPECT_GE(sim.metrics().collisions, 1);              // but they are counted
  // The current holds everyone against the wall at x = 20 − r.
  for (const Vec3& p : sim.positions()) EXPECT_GT(p.x(), 18.0);
}

TEST(FaultsContact, CoincidentRobotsAreSeparatedDeterministically) {
  const Scenario s = load_scenario_text(R"(
name: pile
controller: leader_flocking
time: {dt: 1.0, max_steps: 5}
world: {contact: resolve}
swarm:
  count: 3
  process_noise_sigma: 0.0
  deployment: {positions: [[0, 0, 0], [0, 0, 0], [0, 0, 0]]}
mission: {goal: [100, 0, 0]}
faults: {disable: [{robot: 0, time: 0}, {robot: 1, time: 0}, {robot: 2, time: 0}]}
)");
  Simulation a(s.model, 1), b(s.model, 1);
  a.run();
  b.run();
  EXPECT_EQ(a.positions(), b.positions());
  for (std::size_t i = 0; i < 3; ++i)
    for (std::size_t j = i + 1; j < 3; ++j) EXPECT_GT((a.positions()[i] - a.positions()[j]).norm(), 0.99);
}

// --- faults from the command line ----------------------------------------------------

TEST(FaultsLoading, FaultsCanBeSetAndSweptFromTheCommandLine) {
  // What scripts/robustness.sh does: faults written by --set/--param into a
  // file that has none, and a bad one reported at the override.
  const Scenario s = load_scenario_text(kRelay, "relay.yaml",
                                        {parse_override("faults.message_loss.peer=1.0"),
                                         parse_override("faults.disable=[{robot: leader, time: 5}]")});
  ASSERT_TRUE(s.model.comms.peer_links);
  EXPECT_DOUBLE_EQ(s.model.comms.peer_links->loss_probability, 1.0);
  ASSERT_EQ(s.model.faults.disable.size(), 1u);
  EXPECT_EQ(s.model.faults.disable[0].robot, 3);
  try {
    load_scenario_text(kRelay, "relay.yaml", {parse_override("faults.sensor_noise.sonar_sigma=-1")});
    FAIL() << "a negative sigma loaded";
  } catch (const ScenarioError& e) {
    ASSERT_EQ(e.issues().size(), 1u);
    EXPECT_EQ(e.issues()[0].key_path, "faults.sensor_noise.sonar_sigma");
    EXPECT_NE(e.issues()[0].str().find("--set"), std::string::npos) << e.issues()[0].str();
  }
}
