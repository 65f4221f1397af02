// Method A (Cheng & Wang 2020) through the whole stack: scenario keys, the
// engine's unicycle robots and sonar ring, the controller, the summaries.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <numbers>

#include "flocksim/batch.hpp"
#include "flocksim/output.hpp"
#include "methods/sa_flocking/flock_figures.hpp"
#include "methods/sa_flocking/sa_flocking_controller.hpp"
#include "test_helpers.hpp"

using namespace flocksim;

namespace {

const std::string kMobilesim = test_util::source_path("scenarios/cheng2020/mobilesim.yaml");
const std::string kMigration = test_util::source_path("scenarios/cheng2020/migration.yaml");
// summary.json of the shipped mobilesim run before sa_flocking.mode existed (commit a7e64d8).
constexpr double kOldMobilesimMinInterrobot = 0.3507453482980033;  // m
constexpr double kOldMobilesimHeadingSpread = 9.614279436975256;   // deg

constexpr const char* kMinimal = R"(
controller: sa_flocking
swarm:
  count: 3
  deployment:
    positions: [[0, 1], [0, 0], [0, -1]]
world:
  obstacles:
    - circle: {center: [5, 0], radius: 0.5}
    - polygon: {vertices: [[8, 0], [9, 0], [9, 1]]}
    - regular_polygon: {center: [12, 0], circumradius: 0.5, sides: 6}
    - rectangle: {center: [15, 0], width: 1, height: 2, rotation_deg: 30}
)";

std::string issues_of(const std::string& text) {
  try {
    load_scenario_text(text, "bad.yaml");
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(MethodAScenario, DefaultsAreTheAmigoBotAndTable1) {
  const Scenario s = load_scenario_text(kMinimal);
  const Model& m = s.model;
  EXPECT_DOUBLE_EQ(m.dt, 0.5);
  EXPECT_EQ(m.max_steps, 350);
  EXPECT_DOUBLE_EQ(m.process_noise_sigma, 0.0);
  ASSERT_EQ(m.robots.size(), 3u);
  for (const RobotSpec& r : m.robots) {
    EXPECT_EQ(r.kinematics, Kinematics::Unicycle);
    EXPECT_TRUE(r.localised);
    EXPECT_FALSE(r.leader);
    EXPECT_DOUBLE_EQ(r.body_radius, 0.165);
    EXPECT_DOUBLE_EQ(r.wheel_base, 0.28);
    EXPECT_DOUBLE_EQ(r.wheel_max_speed, 0.75);
    EXPECT_TRUE(r.use_sonar_ring);
    EXPECT_EQ(r.sonar_ring.bearings_rad.size(), 8u);
  }
  EXPECT_EQ(m.world.shapes_of<Circle>().size(), 1u);
  EXPECT_EQ(m.world.shapes_of<ConvexPolygon>().size(), 3u);
  EXPECT_EQ(m.params<SaFlockingParams>().search.t0, 100.0);
  EXPECT_EQ(m.params<SaFlockingParams>().search.iterations, 20);
  EXPECT_EQ(m.params<SaFlockingParams>().search.proposal, SaParams::Proposal::Symmetric);
  EXPECT_EQ(m.params<SaFlockingParams>().search.best, SaParams::Best::TrueBest);
  EXPECT_DOUBLE_EQ(m.params<SaFlockingParams>().search.obstacle_surface_offset, 0.165);  // mode flocksim: obstacle_distance surface
  EXPECT_FALSE(m.mission.goal.has_value());
  EXPECT_EQ(m.deployment.positions[2], Vec3(0, -1, 0));
}

TEST(MethodAScenario, BadValuesNameTheirKeys) {
  const std::string base = kMinimal;
  const std::string proposal = issues_of(base + "sa_flocking: {proposal: uniform}\n");
  EXPECT_NE(proposal.find("sa_flocking.proposal"), std::string::npos);
  EXPECT_NE(proposal.find("(got uniform)"), std::string::npos) << proposal;
  EXPECT_NE(issues_of(base + "sa_flocking: {alpha: 1.5}\n").find("sa_flocking.alpha"), std::string::npos);
  EXPECT_NE(issues_of(base + "sa_flocking: {share_period: 0.25}\n").find("sa_flocking.share_period"),
            std::string::npos);
  EXPECT_NE(issues_of(base + "sa_flocking: {c_agent: {speed: 0.1}}\n").find("sa_flocking.c_agent.gain"),
            std::string::npos);
  const std::string nonconvex = R"(
controller: sa_flocking
swarm: {count: 2, deployment: {positions: [[0, 0], [0, 1]]}}
world:
  obstacles:
    - polygon: {vertices: [[5, 0], [7, 0], [6, 0.2], [7, 2], [5, 2]]}
)";
  EXPECT_NE(issues_of(nonconvex).find("world.obstacles[0].polygon.vertices"), std::string::npos);
  const std::string no_positions = "controller: sa_flocking\nswarm: {count: 2}\n";
  EXPECT_NE(issues_of(no_positions).find("swarm.deployment.positions"), std::string::npos);
  const std::string inside = R"(
controller: sa_flocking
swarm: {count: 2, deployment: {positions: [[5, 0], [0, 1]]}}
world: {obstacles: [{circle: {center: [5, 0], radius: 1}}]}
)";
  EXPECT_NE(issues_of(inside).find("swarm.deployment.positions[0]"), std::string::npos);
}

TEST(MethodAController, ClustersSonarPointsIntoObstacles) {
  const std::vector<Eigen::Vector2d> points = {{0, 0}, {0.2, 0}, {0.4, 0.1}, {3, 3}, {3.1, 3}};
  const auto groups = SaFlockingController::cluster_points(points, 0.3);
  ASSERT_EQ(groups.size(), 2u);
  EXPECT_EQ(groups[0].size(), 3u);
  EXPECT_EQ(groups[1].size(), 2u);
}

TEST(MethodAController, SharesItsStateEveryTShareAndUsesOnlyWhatArrived) {
  const Scenario s = load_scenario_file(kMobilesim);
  SaFlockingController c(s.model.params<SaFlockingParams>(), s.model.robots[0], s.model.dt, 7);
  std::vector<Message> inbox;
  int shares = 0;
  for (int k = 0; k < 8; ++k) {
    Observation obs;
    obs.self = 0;
    obs.step = k;
    obs.time = k * s.model.dt;
    obs.dt = s.model.dt;
    obs.position = Vec3(0, 2, 0);
    obs.heading = 0.0;
    obs.speed = 0.02;
    obs.inbox = inbox;
    const Decision d = c.decide(obs);
    for (const Message& m : d.outbox) shares += m.payload.holds<StateShareMsg>();
    std::vector<double> status(5);
    c.status(status);
    // Nothing arrived: no neighbours, V_alpha = 0.
    EXPECT_EQ(status[4], 0.0);
    EXPECT_EQ(status[0], 0.0);
    ASSERT_TRUE(std::isfinite(d.command.forward_speed) && std::isfinite(d.command.turn_rate));
  }
  // T_share = 1 s with dt = 0.5 s: a share every second step.
  EXPECT_EQ(shares, 4);
  Observation obs;
  obs.self = 0;
  obs.step = 8;
  obs.position = Vec3(0, 2, 0);
  obs.heading = 0.0;
  inbox = {Message{1, kBroadcast, StateShareMsg{Vec3(0, 1, 0), 0.0, 0.02, 3.5}}};
  obs.inbox = inbox;
  c.decide(obs);
  std::vector<double> status(5);
  c.status(status);
  EXPECT_EQ(status[4], 1.0);
  EXPECT_NEAR(status[0], inter_robot_potential(1.0, 1.0), 1e-12);  // V_ij at d_r: 2 + ln 1
}

namespace {
Observation observation_at(int step, double dt, const Vec3& position, double heading, double speed) {
  Observation obs;
  obs.self = 0;
  obs.step = step;
  obs.time = step * dt;
  obs.dt = dt;
  obs.position = position;
  obs.heading = heading;
  obs.speed = speed;
  return obs;
}
RobotSpec amigobot() {
  RobotSpec r;
  r.body_radius = 0.165;
  r.kinematics = Kinematics::Unicycle;
  r.localised = true;
  return r;
}
}  // namespace

TEST(MethodAController, NeighboursExpireAfterTheConfiguredAge) {
  for (const double expiry : {0.0, 3.0}) {
    SaFlockingParams p;
    p.neighbour_expiry = expiry;
    SaFlockingController c(p, amigobot(), 0.5, 1);
    std::vector<Message> inbox = {Message{1, kBroadcast, StateShareMsg{Vec3(0, 1, 0), 0.0, 0.0, 0.0}}};
    Observation first = observation_at(0, 0.5, Vec3::Zero(), 0.0, 0.0);
    first.inbox = inbox;
    c.decide(first);
    EXPECT_EQ(c.neighbour_count(), 1);
    // Robot 1 goes silent: at 3 s it is still in A_i, at 3.5 s only the paper keeps it.
    c.decide(observation_at(6, 0.5, Vec3::Zero(), 0.0, 0.0));
    EXPECT_EQ(c.neighbour_count(), 1) << expiry;
    c.decide(observation_at(7, 0.5, Vec3::Zero(), 0.0, 0.0));
    EXPECT_EQ(c.neighbour_count(), expiry > 0.0 ? 0 : 1) << expiry;
  }
}

TEST(MethodAController, RobotEchoesAreToldFromObstacleEchoes) {
  SaFlockingParams p;
  p.robot_echo_filter = true;
  SaFlockingController c(p, amigobot(), 0.5, 1);
  // Robot 1 shared (1, 0) at t = 0 moving +x at 0.05 m/s; at t = 1 s it is near (1.05, 0).
  const std::vector<Message> inbox = {Message{1, kBroadcast, StateShareMsg{Vec3(1, 0, 0), 0.0, 0.05, 0.0}}};
  Observation obs = observation_at(2, 0.5, Vec3::Zero(), 0.0, 0.0);
  obs.inbox = inbox;
  // An echo on robot 1's near surface, one on an obstacle to the left.
  obs.obstacle_echoes = {Vec3(1.05 - 0.165, 0.0, 0.0), Vec3(0.0, 1.0, 0.0)};
  c.decide(obs);
  EXPECT_EQ(c.robot_echoes(), 1);
  std::vector<double> status(5);
  c.status(status);
  EXPECT_NEAR(status[1], obstacle_potential(1.0, 1.0), 1e-12);  // only the obstacle is in V_β (= 0 at d_s)
  // Without the filter (the paper) both echoes are obstacles.
  SaFlockingController paper(SaFlockingParams{}, amigobot(), 0.5, 1);
  paper.decide(obs);
  EXPECT_EQ(paper.robot_echoes(), 0);
  paper.status(status);
  EXPECT_GT(status[1], 0.0);
}

TEST(MethodAController, SafetyLayerStopsForwardMotionTowardACloseNeighbour) {
  SaFlockingParams p;
  p.safety = true;
  p.v_max = 0.05;
  auto speed_with_neighbour_at = [&](const Vec3& at, bool safety) {
    SaFlockingParams q = p;
    q.safety = safety;
    SaFlockingController c(q, amigobot(), 0.5, 3);
    Observation obs = observation_at(0, 0.5, Vec3::Zero(), 0.0, 0.05);
    const std::vector<Message> inbox = {Message{1, kBroadcast, StateShareMsg{at, 0.0, 0.05, 0.0}}};
    obs.inbox = inbox;
    return c.decide(obs).command.forward_speed;
  };
  // Closer than safety_distance straight ahead: no forward motion at all.
  EXPECT_EQ(speed_with_neighbour_at(Vec3(0.4, 0, 0), true), 0.0);
  // 0.5 m ahead: the gap to 0.45 m closes no faster than 0.05 m / 2 s.
  EXPECT_LE(speed_with_neighbour_at(Vec3(0.5, 0, 0), true), 0.025 + 1e-12);
  // Behind, the robot may drive away; without the layer eq. (17) keeps >= the mean speed.
  EXPECT_GT(speed_with_neighbour_at(Vec3(-0.4, 0, 0), true), 0.04);
  EXPECT_GE(speed_with_neighbour_at(Vec3(0.4, 0, 0), false), 0.05 - 1e-12);
  // A sonar echo ahead (e.g. a silent robot not in A_i) stops it too.
  SaFlockingController c(p, amigobot(), 0.5, 3);
  Observation obs = observation_at(0, 0.5, Vec3::Zero(), 0.0, 0.05);
  obs.obstacle_echoes = {Vec3(0.2, 0.0, 0.0)};
  EXPECT_EQ(c.decide(obs).command.forward_speed, 0.0);
}

TEST(MethodAController, AlignmentTurnsASettledRobotToTheSharedHeading) {
  // Four neighbours at d_r around the robot (mean V_ij = 2: settled), all heading
  // +y; no obstacle. The SA target is near the robot (the flock is at rest), so
  // eq. (15) alone keeps the heading 0; the law turns it toward +y.
  auto turn = [](bool alignment, double spacing, std::optional<double> c_agent_heading = std::nullopt,
                 bool gate_symmetric = true) {
    SaFlockingParams p = sa_flocking_defaults(SaMode::Flocksim);
    p.alignment = alignment;
    p.alignment_gate_symmetric = gate_symmetric;  // the search here is the symmetric one
    if (c_agent_heading) {
      p.c_agent = true;
      p.c_agent_speed = 0.03;
      p.c_agent_heading = *c_agent_heading;
      p.alignment_c_agent = 10.0;  // the c-agent's direction outweighs the neighbours'
    }
    SaFlockingController c(p, amigobot(), 0.5, 3);
    Observation obs = observation_at(0, 0.5, Vec3::Zero(), 0.0, 0.03);
    std::vector<Message> inbox;
    const double h = std::numbers::pi / 2;
    int id = 1;
    for (const Vec3& at : {Vec3(spacing, 0, 0), Vec3(-spacing, 0, 0), Vec3(0, spacing, 0), Vec3(0, -spacing, 0)})
      inbox.push_back(Message{id++, kBroadcast, StateShareMsg{at, h, 0.03, 0.0}});
    obs.inbox = inbox;
    const double w = c.decide(obs).command.turn_rate;
    return std::pair{w, c.aligned()};
  };
  const auto [off, off_aligned] = turn(false, 1.0);
  const auto [on, on_aligned] = turn(true, 1.0);
  EXPECT_FALSE(off_aligned);
  EXPECT_TRUE(on_aligned);
  EXPECT_GT(on, 0.3);  // k_w = 0.5 s⁻¹ toward a heading ~90° to the left
  EXPECT_GT(on, off + 0.3);
  // Neighbours 2.5 m away: mean V_ij ≈ 11.5 > alignment_gate, not settled, eq. (15) as published.
  const auto [far, far_aligned] = turn(true, 2.5);
  EXPECT_FALSE(far_aligned);
  // Flocksim's default: with the symmetric proposal the gate does not hold.
  EXPECT_TRUE(turn(true, 2.5, std::nullopt, false).second);
  // The c-agent's direction (−y here) enters the reference heading: the turn flips.
  const auto [led, led_aligned] = turn(true, 1.0, -std::numbers::pi / 2);
  EXPECT_TRUE(led_aligned);
  EXPECT_LT(led, -0.3);
}

TEST(MethodAScenario, ModeSetsEveryDefaultAndKeysOverrideIt) {
  const Scenario flocksim = load_scenario_text(kMinimal);
  const SaFlockingParams& f = flocksim.model.params<SaFlockingParams>();
  EXPECT_EQ(f.mode, SaMode::Flocksim);
  EXPECT_DOUBLE_EQ(f.k_w, 0.5);
  EXPECT_DOUBLE_EQ(f.rho_min, 0.25);
  EXPECT_DOUBLE_EQ(f.v_max, 0.05);
  EXPECT_DOUBLE_EQ(f.obstacle_cluster_gap, 0.3);
  EXPECT_DOUBLE_EQ(f.neighbour_expiry, 3.0);
  EXPECT_TRUE(f.robot_echo_filter);
  EXPECT_TRUE(f.safety);
  EXPECT_TRUE(f.alignment);
  EXPECT_DOUBLE_EQ(f.alignment_jitter, 8.0);
  EXPECT_DOUBLE_EQ(f.alignment_reach, 16.0);
  EXPECT_DOUBLE_EQ(f.speed_headroom, 0.8);
  EXPECT_FALSE(f.alignment_gate_symmetric);
  EXPECT_DOUBLE_EQ(f.safety_distance, 0.45);  // two AmigoBots + 0.12 m
  EXPECT_DOUBLE_EQ(f.search.obstacle_surface_offset, 0.165);
  EXPECT_FALSE(flocksim.model.comms.line_of_sight);  // Method A's network
  EXPECT_TRUE(flocksim.model.robots[0].sonar_ring.see_robots);

  const Scenario paper = load_scenario_text(std::string(kMinimal) + "sa_flocking: {mode: paper}\n");
  const SaFlockingParams& q = paper.model.params<SaFlockingParams>();
  EXPECT_EQ(q.mode, SaMode::Paper);
  EXPECT_DOUBLE_EQ(q.k_w, 1.0);
  EXPECT_DOUBLE_EQ(q.rho_min, 0.05);
  EXPECT_DOUBLE_EQ(q.v_max, 0.05);
  EXPECT_DOUBLE_EQ(q.obstacle_cluster_gap, 0.0);
  EXPECT_DOUBLE_EQ(q.neighbour_expiry, 0.0);
  EXPECT_FALSE(q.robot_echo_filter);
  EXPECT_FALSE(q.safety);
  EXPECT_FALSE(q.alignment);
  EXPECT_DOUBLE_EQ(q.alignment_jitter, 0.0);
  EXPECT_DOUBLE_EQ(q.alignment_reach, 0.0);
  EXPECT_DOUBLE_EQ(q.speed_headroom, 1.0);
  EXPECT_TRUE(q.alignment_gate_symmetric);
  EXPECT_DOUBLE_EQ(q.search.obstacle_surface_offset, 0.0);
  EXPECT_FALSE(paper.model.comms.line_of_sight);

  // Single keys on top of either mode; the flocksim expiry follows T_share.
  const Scenario mixed = load_scenario_text(std::string(kMinimal) +
                                            "sa_flocking: {mode: paper, safety: on, k_w: 0.7}\n"
                                            "comms: {line_of_sight: true}\n");
  EXPECT_TRUE(mixed.model.params<SaFlockingParams>().safety);
  EXPECT_FALSE(mixed.model.params<SaFlockingParams>().robot_echo_filter);
  EXPECT_DOUBLE_EQ(mixed.model.params<SaFlockingParams>().k_w, 0.7);
  EXPECT_TRUE(mixed.model.comms.line_of_sight);
  // Larger bodies: the unwritten stop distance keeps 0.12 m beyond contact; a written one stays.
  std::string big = kMinimal;
  big.insert(big.find("  deployment:"), "  body_radius: 0.3\n");
  EXPECT_DOUBLE_EQ(load_scenario_text(big).model.params<SaFlockingParams>().safety_distance, 0.72);
  EXPECT_DOUBLE_EQ(load_scenario_text(big + "sa_flocking: {safety_distance: 0.5}\n").model.params<SaFlockingParams>().safety_distance, 0.5);
  const Scenario slow = load_scenario_text(std::string(kMinimal) + "sa_flocking: {share_period: 2.0}\n");
  EXPECT_DOUBLE_EQ(slow.model.params<SaFlockingParams>().neighbour_expiry, 6.0);
  EXPECT_THAT(issues_of(std::string(kMinimal) + "sa_flocking: {mode: fast}\n"), ::testing::HasSubstr("sa_flocking.mode"));
  EXPECT_THAT(issues_of(std::string(kMinimal) + "sa_flocking: {neighbour_expiry: -1}\n"),
              ::testing::HasSubstr("sa_flocking.neighbour_expiry"));
  EXPECT_THAT(issues_of(std::string(kMinimal) + "comms: {line_of_sight: maybe}\n"),
              ::testing::HasSubstr("comms.line_of_sight"));
}

TEST(MethodAScenario, MethodBKeepsLineOfSightAndTheOldResultsStayReachable) {
  const Scenario kim = load_scenario_file(test_util::source_path("scenarios/kim2023/scenario1.yaml"));
  EXPECT_TRUE(kim.model.comms.line_of_sight);  // docs/method-b.md §B.2: links need line of sight
  // Mode paper, clusters of 0.3 m and a sonar blind to robots is the Method A of
  // before sa_flocking.mode: the shipped mobilesim run then keeps its old numbers.
  const Scenario old = load_scenario_file(kMobilesim, {parse_override("sa_flocking.mode=paper"),
                                                       parse_override("sa_flocking.obstacle_cluster_gap=0.3"),
                                                       parse_override("swarm.sonar_ring.see_robots=false")});
  const RunSummary r = run_once(old, old.seed);
  EXPECT_EQ(r.robot_contacts, 0);
  EXPECT_NEAR(r.min_interrobot, kOldMobilesimMinInterrobot, 1e-12);
  EXPECT_NEAR(r.value_of("heading_spread_deg_final"), kOldMobilesimHeadingSpread, 1e-9);
}

TEST(MethodAEndToEnd, StatesCrossWallsUnlessTheScenarioAsksForLineOfSight) {
  // Two robots with a wall between them: the network carries their states
  // (Method A's default), unless comms.line_of_sight is set.
  const std::string text = R"(
controller: sa_flocking
swarm:
  count: 2
  deployment:
    positions: [[0, 0], [0, 3]]
world:
  obstacles:
    - rectangle: {center: [0, 1.5], width: 4, height: 0.4}
)";
  for (const bool los : {false, true}) {
    const Scenario s = load_scenario_text(text + (los ? "comms: {line_of_sight: true}\n" : ""));
    Simulation sim(s.model, 1, draw_deployment(s, 1));
    for (int k = 0; k < 3; ++k) sim.step();
    EXPECT_EQ(sim.status(0)[4], los ? 0.0 : 1.0) << los;  // |A_0|
  }
}

TEST(MethodAEndToEnd, TheSonarSeesRobotsUnlessTurnedOff) {
  // Robot 1 straight ahead of robot 0, nothing else: its body is the only echo,
  // so in paper mode (no filter) V_β of robot 0 is > 0 only when robots echo.
  const std::string text = R"(
controller: sa_flocking
time: {max_steps: 2}
sa_flocking: {mode: paper}
swarm:
  count: 2
  deployment:
    positions: [[0, 0], [0.8, 0]]
)";
  for (const bool see : {true, false}) {
    const Scenario s = load_scenario_text(text + (see ? "" : "  sonar_ring: {see_robots: false}\n"));
    Simulation sim(s.model, 1, draw_deployment(s, 1));
    sim.step();
    EXPECT_EQ(sim.status(0)[1] > 0.0, see) << see;  // V_beta
  }
}

TEST(MethodAController, CAgentMovesAlongWaypointsAtVr) {
  SaFlockingParams p;
  p.c_agent = true;
  p.c_agent_speed = 0.5;
  p.c_agent_start = {0, 0};
  p.c_agent_waypoints = {{1, 0}, {1, 1}};
  EXPECT_TRUE(c_agent_position(p, 1.0).isApprox(Eigen::Vector2d(0.5, 0)));
  EXPECT_TRUE(c_agent_position(p, 3.0).isApprox(Eigen::Vector2d(1, 0.5)));
  EXPECT_TRUE(c_agent_position(p, 100.0).isApprox(Eigen::Vector2d(1, 1)));
  p.c_agent_waypoints.clear();
  p.c_agent_heading = std::numbers::pi / 2;
  EXPECT_TRUE(c_agent_position(p, 2.0).isApprox(Eigen::Vector2d(0, 1)));
}

TEST(MethodAEndToEnd, MobilesimReproducesThePaperWithoutContact) {
  const Scenario s = load_scenario_file(kMobilesim);
  const RunSummary r = run_once(s, s.seed);
  EXPECT_TRUE(r.success) << r.end_reason;  // all 350 periods without any contact
  EXPECT_EQ(r.end_reason, "time_limit");
  EXPECT_EQ(r.collisions, 0);
  EXPECT_EQ(r.robot_contacts, 0);
  EXPECT_GT(r.min_clearance, 0.0);
  EXPECT_GT(r.min_interrobot, 2 * 0.165);
  ASSERT_NE(r.figure("initial_V_alpha"), nullptr);
  // docs/method-a.md §A.3 worked check, on the initial state before any motion.
  const std::vector<double> expected = {8169.18, 65.26, 12.71, 65.26, 8169.18};
  ASSERT_EQ(r.series_of("initial_V_alpha").size(), 5u);
  for (int i = 0; i < 5; ++i) EXPECT_NEAR(r.series_of("initial_V_alpha")[i], expected[i], 0.01) << i;
  // After the obstacles the flock has contracted (paper: 12–21 at the end).
  for (double v : r.series_of("final_V_alpha")) EXPECT_LE(v, 30.0);
  EXPECT_LE(r.value_of("speed_spread_final_mps"), 0.1 * r.value_of("mean_speed_final_mps"));
  EXPECT_LE(r.value_of("heading_spread_deg_final"), 15.0);
  EXPECT_GT(r.value_of("mean_speed_final_mps"), 0.02);  // eq. (17) raised the speeds from 20 mm/s
  EXPECT_LT(r.value_of("spacing_error_final_m"), 0.5);
  EXPECT_GT(r.value_of("polarisation_final"), 0.9);  // headings broadly aligned (φ = 1: identical)
  // The flock passed the gap: it moved along the paper's +x,+y drift beyond the obstacles.
  Simulation sim(s.model, s.seed, draw_deployment(s, s.seed));
  sim.run();
  Vec3 centroid = Vec3::Zero();
  for (const Vec3& p : sim.positions()) centroid += p / 5.0;
  EXPECT_GT(centroid.x(), 4.0);
  EXPECT_GT(centroid.y(), 4.0);
}

TEST(MethodAEndToEnd, MobilesimMonteCarloHasNoObstacleContact) {
  const Scenario s = load_scenario_file(kMobilesim);
  const McSummary mc = run_batch(s, 20, 3, 2);
  int robot_contacts = 0, aligned = 0;
  for (const auto& r : mc.per_run) {
    EXPECT_EQ(r.collisions, 0) << "seed " << r.seed;
    robot_contacts += r.robot_contacts > 0;
    if (r.end_reason == "robot_contact") continue;  // ended at the graze: no final flock to judge
    aligned += r.value_of("heading_spread_deg_final") <= 15.0;
    for (double v : r.series_of("final_V_alpha")) EXPECT_LE(v, 30.0) << "seed " << r.seed;
    EXPECT_LE(r.value_of("speed_spread_final_mps"), 0.1 * r.value_of("mean_speed_final_mps")) << "seed " << r.seed;
  }
  // Robot–robot grazes are rare with the paper's one-sided proposal, and the
  // final heading spread is within 15° in most runs, not all (SA targets jump
  // within the +x,+y quadrant every period; docs/method-a.md §9). These bounds
  // catch a regression without pretending to more than the method gives.
  EXPECT_LE(robot_contacts, 1);
  EXPECT_GE(aligned, 12);
}

TEST(MethodAEndToEnd, MigrationFollowsTheCAgentThroughTheField) {
  const Scenario s = load_scenario_file(kMigration);
  Simulation sim(s.model, s.seed, draw_deployment(s, s.seed));
  sim.run();
  EXPECT_EQ(sim.metrics().collisions, 0);
  EXPECT_EQ(sim.metrics().robot_contacts, 0);
  Vec3 centroid = Vec3::Zero();
  for (const Vec3& p : sim.positions()) centroid += p / 5.0;
  const Eigen::Vector2d c = c_agent_position(s.model.params<SaFlockingParams>(), sim.time());
  EXPECT_LT((centroid.head<2>() - c).norm(), 1.5);
  EXPECT_GT(centroid.x(), 5.0);  // past the first two obstacle rows
}

TEST(MethodAEndToEnd, SameSeedSameTrajectoryAndNoNonFiniteValues) {
  const Scenario s = load_scenario_file(kMigration);
  std::string files[2];
  for (int k = 0; k < 2; ++k) {
    const auto dir = test_util::fresh_dir("method_a_det" + std::to_string(k));
    CsvTrajectoryWriter log((dir / "trajectory.csv").string());
    const RunSummary r = run_once(s, 5, &log);
    log.commit();
    files[k] = test_util::read_file((dir / "trajectory.csv").string());
    const std::string json = run_summary_json(r);
    EXPECT_EQ(json.find("inf"), std::string::npos);
    EXPECT_EQ(json.find("nan"), std::string::npos);
  }
  EXPECT_EQ(files[0], files[1]);
  EXPECT_NE(files[0].find(",heading,"), std::string::npos);
  EXPECT_NE(files[0].find(",V_alpha,V_beta,"), std::string::npos);
  EXPECT_EQ(files[0].find("nan"), std::string::npos);
}

// --- the generated family (docs/method-a.md §10) ------------------------------

#include "method_a_family.hpp"

namespace {
// 64 formations × 3 seeds, 100 periods each: about 190 runs.
constexpr int kFamilyCases = 64, kFamilySeeds = 3, kFamilySteps = 100;
}  // namespace

TEST(MethodAFamily, FlocksimModeKeepsRobotsApartOverGeneratedFormations) {
  const auto cases = method_a_family::generate(kFamilyCases, 2026, kFamilySteps);
  const auto t = method_a_family::run(cases, kFamilySeeds, 2, {"sa_flocking.mode=flocksim"});
  std::string failures;
  for (const auto& f : t.failures) failures += "\n  " + f;
  std::printf("[family] flocksim: %d runs, robot contact in %d, obstacle contact in %d, min centre distance %.3f m\n",
              t.runs, t.robot_contact_runs, t.obstacle_contact_runs, t.min_interrobot);
  EXPECT_EQ(t.runs, kFamilyCases * kFamilySeeds);
  EXPECT_LE(t.robot_contact_runs * 100, t.runs) << "more than 1 % of runs with robot contact:" << failures;
}

// The family has teeth: without the safety layer (the paper's mechanics, and
// flocksim with only the safety layer off) robots touch in a few of its first cases.
TEST(MethodAFamily, PaperModeTouchesOnTheSameFamily) {
  const auto cases = method_a_family::generate(16, 2026, kFamilySteps);
  const auto paper = method_a_family::run(cases, 2, 2, {"sa_flocking.mode=paper"});
  std::printf("[family] paper, first 16 cases: %d runs, robot contact in %d (min %.3f m)\n", paper.runs,
              paper.robot_contact_runs, paper.min_interrobot);
  EXPECT_GE(paper.robot_contact_runs, 3);
}

// The measurement of docs/method-a.md §10 (slow; run by hand with
// --gtest_also_run_disabled_tests): every variant on the whole family.
TEST(MethodAFamily, DISABLED_MeasureVariants) {
  const auto cases = method_a_family::generate(kFamilyCases, 2026, kFamilySteps);
  const std::vector<std::pair<const char*, std::vector<std::string>>> variants = {
      {"paper", {"sa_flocking.mode=paper"}},
      {"flocksim", {"sa_flocking.mode=flocksim"}},
      {"flocksim, safety off", {"sa_flocking.mode=flocksim", "sa_flocking.safety=off"}},
      {"paper + safety on", {"sa_flocking.mode=paper", "sa_flocking.safety=on"}},
      {"flocksim, echo filter off", {"sa_flocking.mode=flocksim", "sa_flocking.robot_echo_filter=off"}},
      {"flocksim, sonar blind to robots", {"sa_flocking.mode=flocksim", "swarm.sonar_ring.see_robots=false"}},
      {"flocksim, k_w 1", {"sa_flocking.mode=flocksim", "sa_flocking.k_w=1"}},
      {"flocksim, rho_min 0.05", {"sa_flocking.mode=flocksim", "sa_flocking.rho_min=0.05"}},
      {"flocksim, centre distance", {"sa_flocking.mode=flocksim", "sa_flocking.obstacle_distance=centre"}},
      {"flocksim, no clustering", {"sa_flocking.mode=flocksim", "sa_flocking.obstacle_cluster_gap=0"}},
      {"flocksim, no expiry", {"sa_flocking.mode=flocksim", "sa_flocking.neighbour_expiry=0"}},
      {"flocksim, safety, sonar blind", {"sa_flocking.mode=flocksim", "sa_flocking.safety=off", "swarm.sonar_ring.see_robots=false"}},
  };
  for (const auto& [name, overrides] : variants) {
    const auto t = method_a_family::run(cases, kFamilySeeds, 2, overrides);
    std::printf("[family] %-22s %d runs, robot contact in %d, obstacle contact in %d, min centre distance %.3f m\n",
                name, t.runs, t.robot_contact_runs, t.obstacle_contact_runs, t.min_interrobot);
  }
}

// The flock figures' neighbour searches against the plain pair loops they
// replace, on flocks below and above the sizes where the searches start, with
// an unlimited and a finite radio range, clustered headings and a lone robot.
TEST(FlockFigures, NeighbourSearchesGiveThePairLoopsResults) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (const std::size_t n : {std::size_t{40}, std::size_t{600}, std::size_t{3000}}) {
    const double side = std::sqrt(static_cast<double>(n));  // about 1 m spacing
    std::vector<Vec3> pos;
    std::vector<double> headings;
    for (std::size_t i = 0; i < n; ++i) {
      pos.emplace_back(side * unit(rng), side * unit(rng), 0.0);
      // Two opposite clusters, 0.3 rad wide, and unwrapped turns: the largest
      // difference is near π and found across the seam.
      headings.push_back((i % 2 == 0 ? 0.4 : 0.4 + std::numbers::pi) + 0.3 * unit(rng) + 2.0 * std::numbers::pi * (i % 3));
    }
    pos.back() = Vec3(10.0 * side, 10.0 * side, 0.0);  // far from the rest
    for (const double range : {1e9, 2.5}) {
      const std::vector<double> ranges(n, range);
      std::vector<double> v(n, 0.0), nearest(n, kInfinity);
      for (std::size_t i = 0; i < n; ++i)
        for (std::size_t j = 0; j < n; ++j) {
          if (j == i) continue;
          const double r = (pos[i] - pos[j]).norm();
          if (r < range) v[i] += inter_robot_potential(r, 1.0);
          nearest[i] = std::min(nearest[i], r);
        }
      const std::vector<double> fast = flock_v_alpha(pos, 1.0, ranges);
      ASSERT_EQ(fast.size(), n);
      for (std::size_t i = 0; i < n; ++i) ASSERT_EQ(fast[i], v[i]) << "n " << n << " range " << range << " robot " << i;
      const std::vector<double> fast_nearest = nearest_neighbour_distances(pos);
      for (std::size_t i = 0; i < n; ++i) ASSERT_EQ(fast_nearest[i], nearest[i]) << "n " << n << " robot " << i;
    }
    double spread = 0.0;
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = i + 1; j < n; ++j) spread = std::max(spread, std::abs(wrap_angle(headings[i] - headings[j])));
    EXPECT_NEAR(largest_heading_difference(headings), spread, 1e-12) << "n " << n;
    EXPECT_GT(spread, 2.5);
  }
  EXPECT_EQ(largest_heading_difference({}), 0.0);
  EXPECT_EQ(nearest_neighbour_distances({Vec3(1, 2, 0)}).front(), kInfinity);
}
