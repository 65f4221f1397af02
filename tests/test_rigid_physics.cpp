// world.physics: rigid (docs/architecture.md "Rigid-body physics"): differential-drive
// robots as rigid discs in Chipmunk, driven as ARGoS's dynamics2d drives a foot-bot.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "flocksim/errors.hpp"
#include "flocksim/scenario.hpp"
#include "flocksim/simulation.hpp"

namespace flocksim {
namespace {

constexpr double kFootBot = 0.085;  // argos_flocking's body radius, m
// Chipmunk leaves touching bodies a little interpenetrated (its contacts act on
// velocities; only overlaps beyond its 0.1 m slop are pushed out), so "no
// overlap" means: no more than this, m, which is 1 % of a foot-bot's diameter.
constexpr double kOverlapTolerance = 0.002;

// Foot-bots attracted by a light at `light` (the flocking term made negligible).
std::string footbots(const std::string& positions, const std::string& headings, const std::string& light,
                     const std::string& world_extra = "", int steps = 100) {
  return R"(
name: rigid
controller: argos_flocking
time: {dt: 0.1, max_steps: )" +
         std::to_string(steps) + R"(}
world:
  physics: rigid
  light: )" + light + R"(
)" + world_extra + R"(
swarm:
  light_sensor: {range: 1000, occlusion: none}
  count: )" + std::to_string(std::count(positions.begin(), positions.end(), '[') - 1) +
         R"(
  deployment:
    positions: )" + positions + R"(
    headings_deg: )" + headings + R"(
argos_flocking:
  gain: 1.0e-12
  light_factor: 1.0
)";
}

double min_pair_distance(const std::vector<Vec3>& p) {
  double d = kInfinity;
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::size_t j = i + 1; j < p.size(); ++j) d = std::min(d, (p[i] - p[j]).norm());
  return d;
}

TEST(RigidPhysics, HeadOnRobotsStopAtContactWithoutOverlap) {
  const Scenario s = load_scenario_text(footbots("[[-0.4, 0], [0.4, 0]]", "[0, 180]", "[0, 0]"));
  ASSERT_EQ(s.model.physics, Physics::Rigid);
  Simulation sim(s.model, 1);
  double closest = kInfinity;
  while (!sim.finished()) {
    sim.step();
    closest = std::min(closest, min_pair_distance(sim.positions()));
  }
  // They meet (each drove 0.4 − 0.085 m at 0.1 m/s in ≈ 3 s of the 10) and push
  // each other with equal force: they stay touching, centred, not through.
  EXPECT_GE(closest, 2 * kFootBot - kOverlapTolerance);
  EXPECT_LT((sim.positions()[0] - sim.positions()[1]).norm(), 2 * kFootBot + 0.01);
  EXPECT_NEAR(sim.positions()[0].x(), -kFootBot, 0.01);
  EXPECT_NEAR(sim.positions()[1].x(), kFootBot, 0.01);
  EXPECT_NEAR(sim.positions()[0].y(), 0.0, 1e-9);
  EXPECT_GE(sim.metrics().robot_contacts, 1);
}

TEST(RigidPhysics, TwoRobotsPushAThirdThatHoldsStill) {
  // Robots 0 and 1 drive in a line at a light far along +x; robot 2 ahead of
  // them is disabled (its drive holds it at rest with at most max_force, as an
  // ARGoS foot-bot with its wheels at zero). Two drives beat one: robot 2 is pushed.
  const std::string yaml = footbots("[[-0.6, 0], [-0.4, 0], [0, 0]]", "[0, 0, 0]", "[20, 0]",
                                    "  contact: resolve\n", 100) +
                           "faults:\n  disable: [{robot: 2, time: 0}]\n";
  const Scenario s = load_scenario_text(yaml);
  Simulation sim(s.model, 1);
  double closest = kInfinity;
  while (!sim.finished()) {
    sim.step();
    closest = std::min(closest, min_pair_distance(sim.positions()));
  }
  EXPECT_GE(closest, 2 * kFootBot - kOverlapTolerance);
  EXPECT_GT(sim.positions()[2].x(), 0.1);                          // pushed along +x
  EXPECT_LT(sim.positions()[2].x(), 0.1 * sim.time());             // but slower than free driving
  EXPECT_LT(sim.positions()[1].x(), sim.positions()[2].x());       // still behind it
  EXPECT_EQ(sim.step_index(), 100);
}

TEST(RigidPhysics, RobotDrivenIntoAWallStopsThere) {
  // A wall (a half-plane: solid beyond x = 1) and a polygon wall; the robot drives at +x.
  for (const std::string obstacle : {"    - plane: {point: [1, 0, 0], normal: [-1, 0, 0]}\n",
                                     "    - rectangle: {center: [1.5, 0], width: 1, height: 4}\n"}) {
    const Scenario s = load_scenario_text(footbots("[[0, 0], [0, 3]]", "[0, 0]", "[5, 0]",
                                                   "  contact: resolve\n  obstacles:\n" + obstacle, 200));
    Simulation sim(s.model, 1);
    double furthest = -kInfinity;
    while (!sim.finished()) {
      sim.step();
      furthest = std::max(furthest, sim.positions()[0].x());
    }
    SCOPED_TRACE(obstacle);
    // Its surface stops at the wall's face x = 1 (within the overlap tolerance) and stays there.
    EXPECT_LE(furthest, 1.0 - kFootBot + kOverlapTolerance);
    EXPECT_NEAR(sim.positions()[0].x(), 1.0 - kFootBot, 0.01);
    EXPECT_NEAR(sim.velocities()[0].x(), 0.0, 1e-3);
    EXPECT_LE(sim.metrics().min_clearance, 1e-9);  // it touched the wall
    EXPECT_GE(sim.metrics().min_clearance, -kOverlapTolerance);
  }
}

std::vector<Vec3> run_workload(int threads, int steps) {
  Scenario s = load_scenario_file(std::string(FLOCKSIM_SOURCE_DIR) + "/scenarios/stress/argos_100.yaml");
  s.model.resolve_robot_collisions = false;
  s.model.physics = Physics::Rigid;
  s.model.max_steps = steps;
  Simulation sim(s.model, 3);
  sim.set_threads(threads);
  std::vector<Vec3> trace;
  while (!sim.finished()) {
    sim.step();
    for (std::size_t i = 0; i < sim.positions().size(); ++i)
      trace.push_back(Vec3(sim.positions()[i].x(), sim.positions()[i].y(), sim.headings()[i]));
  }
  return trace;
}

TEST(RigidPhysics, SameSeedSameTrajectoryAtAnyThreadCount) {
  // The N = 100 ARGoS workload, 10 s, every pose of every step, bit for bit.
  const std::vector<Vec3> one = run_workload(1, 100);
  EXPECT_EQ(one, run_workload(1, 100));
  EXPECT_EQ(one, run_workload(2, 100));
  ASSERT_EQ(one.size(), 100u * 100u);
  for (const Vec3& v : one) ASSERT_TRUE(std::isfinite(v.x()) && std::isfinite(v.y()) && std::isfinite(v.z()));
}

TEST(RigidPhysics, DifferentialDriveMethodsRunWithoutPenetration) {
  // argos_flocking's own workload and Method A (sa_flocking, AmigoBots), rigid.
  struct Case {
    std::string file;
    int steps;
  };
  for (const Case& c : {Case{"scenarios/stress/argos_100.yaml", 150}, Case{"scenarios/cheng2020/migration.yaml", 200}}) {
    SCOPED_TRACE(c.file);
    Scenario s = load_scenario_file(std::string(FLOCKSIM_SOURCE_DIR) + "/" + c.file);
    s.model.resolve_robot_collisions = false;
    s.model.physics = Physics::Rigid;
    s.model.contact = ContactPolicy::Resolve;  // count contacts, run on
    s.model.max_steps = c.steps;
    const double r = s.model.robots[0].body_radius;
    Simulation sim(s.model, 1);
    // The ARGoS workload may start with overlapping placements (Chipmunk, like
    // ARGoS, only pushes apart overlaps beyond 0.1 m): penetration must not grow.
    const double start = min_pair_distance(sim.positions());
    double worst = std::max(0.0, 2 * r - start);
    while (!sim.finished()) {
      sim.step();
      double deepest = 0.0;
      const auto& p = sim.positions();
      for (std::size_t i = 0; i < p.size(); ++i)
        for (std::size_t j = i + 1; j < p.size(); ++j) deepest = std::max(deepest, 2 * r - (p[i] - p[j]).norm());
      EXPECT_LE(deepest, worst + kOverlapTolerance) << "step " << sim.step_index();
      worst = std::max(worst, deepest);  // a start overlap may shrink, never deepen beyond tolerance
      worst = std::min(worst, std::max(0.0, 2 * r - start));
      if (HasFailure()) break;
    }
    EXPECT_EQ(sim.metrics().end, EndReason::TimeLimit);
    EXPECT_GE(sim.metrics().min_clearance, -kOverlapTolerance);
  }
}

TEST(RigidPhysics, OnlyDifferentialDriveInAnOpenWorld) {
  const std::string kRigid = "  physics: rigid";
  const std::string ok = footbots("[[-0.4, 0], [0.4, 0]]", "[0, 180]", "[0, 0]");
  EXPECT_NO_THROW(load_scenario_text(ok));
  // Not with the kinematic mode's own contact handling.
  std::string both = ok;
  both.replace(both.find(kRigid), kRigid.size(), "  physics: rigid\n  robot_collisions: resolve");
  EXPECT_THROW(load_scenario_text(both), ScenarioError);
  // Not with point robots.
  const std::string vicsek = R"(
name: v
controller: vicsek
world: {physics: rigid, periodic: [5, 5]}
swarm: {count: 3, deployment: {region: periodic_box}}
)";
  try {
    load_scenario_text(vicsek);
    ADD_FAILURE() << "vicsek with rigid physics was accepted";
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("world.physics"), std::string::npos) << e.what();
  }
  // world.rigid needs rigid physics; its numbers have ranges.
  std::string stray = ok;
  stray.replace(stray.find(kRigid), kRigid.size(), "  rigid: {iterations: 5}");
  EXPECT_THROW(load_scenario_text(stray), ScenarioError);
  std::string zero = ok;
  zero.replace(zero.find(kRigid), kRigid.size(), "  physics: rigid\n  rigid: {max_force: 0}");
  EXPECT_THROW(load_scenario_text(zero), ScenarioError);
  const Scenario set = load_scenario_text(ok.substr(0, ok.find(kRigid)) +
                                          "  physics: rigid\n  rigid: {iterations: 20, mass: 2, max_force: 5, max_torque: 1}" +
                                          ok.substr(ok.find(kRigid) + kRigid.size()));
  EXPECT_EQ(set.model.rigid.iterations, 20);
  EXPECT_DOUBLE_EQ(set.model.rigid.mass, 2.0);
  EXPECT_DOUBLE_EQ(set.model.rigid.max_force, 5.0);
  EXPECT_DOUBLE_EQ(set.model.rigid.max_torque, 1.0);
  // The default stays kinematic.
  std::string plain = ok;
  plain.replace(plain.find(kRigid), kRigid.size(), "  contact: end_run");
  EXPECT_EQ(load_scenario_text(plain).model.physics, Physics::Kinematic);
}

}  // namespace
}  // namespace flocksim
