// Method A (Cheng & Wang 2020) through the whole stack: scenario keys, the
// engine's unicycle robots and sonar ring, the controller, the summaries.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "flocksim/batch.hpp"
#include "flocksim/output.hpp"
#include "flocksim/sa_flocking_controller.hpp"
#include "test_helpers.hpp"

using namespace flocksim;

namespace {

const std::string kMobilesim = test_util::source_path("scenarios/cheng2020/mobilesim.yaml");
const std::string kMigration = test_util::source_path("scenarios/cheng2020/migration.yaml");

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
  EXPECT_EQ(m.world.circles().size(), 1u);
  EXPECT_EQ(m.world.polygons().size(), 3u);
  EXPECT_EQ(m.sa_flocking.search.t0, 100.0);
  EXPECT_EQ(m.sa_flocking.search.iterations, 20);
  EXPECT_EQ(m.sa_flocking.search.proposal, SaParams::Proposal::Symmetric);
  EXPECT_EQ(m.sa_flocking.search.best, SaParams::Best::TrueBest);
  EXPECT_DOUBLE_EQ(m.sa_flocking.search.obstacle_surface_offset, 0.0);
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
  SaFlockingController c(s.model.sa_flocking, s.model.robots[0], s.model.dt, 7);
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
    for (const Message& m : d.outbox) shares += std::holds_alternative<StateShareMsg>(m.payload);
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
  ASSERT_TRUE(r.has_flock_metrics);
  // SPEC A.3 worked check, on the initial state before any motion.
  const std::vector<double> expected = {8169.18, 65.26, 12.71, 65.26, 8169.18};
  ASSERT_EQ(r.initial_v_alpha.size(), 5u);
  for (int i = 0; i < 5; ++i) EXPECT_NEAR(r.initial_v_alpha[i], expected[i], 0.01) << i;
  // After the obstacles the flock has contracted (paper: 12–21 at the end).
  for (double v : r.final_v_alpha) EXPECT_LE(v, 30.0);
  EXPECT_LE(r.speed_spread_final, 0.1 * r.mean_speed_final);
  EXPECT_LE(r.heading_spread_deg_final, 15.0);
  EXPECT_GT(r.mean_speed_final, 0.02);  // eq. (17) raised the speeds from 20 mm/s
  EXPECT_LT(r.spacing_error_final, 0.5);
  EXPECT_GT(r.polarisation_final, 0.9);  // headings broadly aligned (φ = 1: identical)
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
    aligned += r.heading_spread_deg_final <= 15.0;
    for (double v : r.final_v_alpha) EXPECT_LE(v, 30.0) << "seed " << r.seed;
    EXPECT_LE(r.speed_spread_final, 0.1 * r.mean_speed_final) << "seed " << r.seed;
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
  const Eigen::Vector2d c = c_agent_position(s.model.sa_flocking, sim.time());
  EXPECT_LT((centroid.head<2>() - c).norm(), 1.5);
  EXPECT_GT(centroid.x(), 5.0);  // past the first two obstacle rows
}

TEST(MethodAEndToEnd, SameSeedSameTrajectoryAndNoNonFiniteValues) {
  const Scenario s = load_scenario_file(kMigration);
  std::string files[2];
  for (int k = 0; k < 2; ++k) {
    const auto dir = test_util::fresh_dir("method_a_det" + std::to_string(k));
    TrajectoryWriter log((dir / "trajectory.csv").string());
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
