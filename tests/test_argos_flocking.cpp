// ARGoS foot-bot flocking (docs/baseline-models.md §C.5): the Lennard-Jones magnitude, the
// hysteretic turning rule, the controller's frames, and the engine options the
// workload needs (a light sensor that bodies block, solid-disc robots, a square
// deployment without overlaps).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "flocksim/deployment.hpp"
#include "flocksim/errors.hpp"
#include "flocksim/scenario.hpp"
#include "flocksim/sensing.hpp"
#include "flocksim/simulation.hpp"
#include "flocksim/spatial_grid.hpp"
#include "methods/argos_flocking/argos_flocking.hpp"

namespace flocksim {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// ARGoS's own formula in its centimetre units: f in cm/s for r in cm.
double lj_cm(double r_cm) {
  const double x = std::pow(75.0 / r_cm, 2.0);
  return -1000.0 / r_cm * (x * x - x);
}

TEST(ArgosLennardJones, ValuesByHand) {
  const ArgosFlockingParams p;
  // f(1 m): (0.75)² = 0.5625, (0.75)⁴ = 0.31640625, f = −0.1·(0.31640625 − 0.5625) = 0.024609375 m/s.
  EXPECT_NEAR(lennard_jones(1.0, p.target_distance, p.gain, p.exponent), 0.024609375, 1e-15);
  // f(0.5 m): 1.5² = 2.25, 1.5⁴ = 5.0625, f = −0.2·2.8125 = −0.5625 m/s (strong repulsion).
  EXPECT_NEAR(lennard_jones(0.5, p.target_distance, p.gain, p.exponent), -0.5625, 1e-15);
  // Zero at D, attraction just beyond and repulsion just inside.
  EXPECT_NEAR(lennard_jones(0.75, p.target_distance, p.gain, p.exponent), 0.0, 1e-15);
  EXPECT_GT(lennard_jones(0.80, p.target_distance, p.gain, p.exponent), 0.0);
  EXPECT_LT(lennard_jones(0.70, p.target_distance, p.gain, p.exponent), 0.0);
  // At the blob cutoff 1.8·D = 1.35 m: (0.75/1.35)² = 0.308642, f = 0.0158061 m/s.
  EXPECT_NEAR(lennard_jones(1.35, p.target_distance, p.gain, p.exponent), 0.0158061, 1e-6);
  // The metre units are ARGoS's centimetre numbers scaled: f_m(r) = 0.01·f_cm(100 r).
  for (double r : {0.2, 0.5, 0.75, 1.0, 1.3})
    EXPECT_NEAR(lennard_jones(r, p.target_distance, p.gain, p.exponent), 0.01 * lj_cm(100.0 * r), 1e-12) << r;
}

TEST(ArgosTurning, HysteresisTransitions) {
  const ArgosFlockingParams p;  // 90°, 70°, 10°
  using T = TurningMechanism;
  EXPECT_EQ(next_turning(T::NoTurn, 5 * kDeg, p), T::NoTurn);
  EXPECT_EQ(next_turning(T::NoTurn, 10 * kDeg, p), T::NoTurn);  // "at or below" keeps NO
  EXPECT_EQ(next_turning(T::NoTurn, 20 * kDeg, p), T::SoftTurn);
  EXPECT_EQ(next_turning(T::NoTurn, 100 * kDeg, p), T::HardTurn);
  EXPECT_EQ(next_turning(T::SoftTurn, 50 * kDeg, p), T::SoftTurn);
  EXPECT_EQ(next_turning(T::SoftTurn, 90 * kDeg, p), T::SoftTurn);  // only above 90° is HARD
  EXPECT_EQ(next_turning(T::SoftTurn, 95 * kDeg, p), T::HardTurn);
  EXPECT_EQ(next_turning(T::SoftTurn, 10 * kDeg, p), T::NoTurn);
  // The hysteresis: once HARD, it stays HARD down to 70°.
  EXPECT_EQ(next_turning(T::HardTurn, 80 * kDeg, p), T::HardTurn);
  EXPECT_EQ(next_turning(T::HardTurn, 70 * kDeg, p), T::SoftTurn);
  // HARD → SOFT → NO within one step, in ARGoS's order of tests.
  EXPECT_EQ(next_turning(T::HardTurn, 5 * kDeg, p), T::NoTurn);
}

TEST(ArgosTurning, WheelSpeeds) {
  const ArgosFlockingParams p;
  using T = TurningMechanism;
  const double vmax = 0.1;
  WheelSpeeds w = wheel_speeds({0.05, 0.0}, T::NoTurn, vmax, p);
  EXPECT_DOUBLE_EQ(w.left, 0.05);
  EXPECT_DOUBLE_EQ(w.right, 0.05);
  w = wheel_speeds({0.5, 0.0}, T::NoTurn, vmax, p);  // |h| clamped to max_speed
  EXPECT_DOUBLE_EQ(w.left, 0.1);
  // SOFT at +45°, |h| = 0.2 → base 0.1, f = 0.5: inner (left) 0.05, outer (right) 0.15.
  const Eigen::Vector2d h45(0.2 * std::cos(45 * kDeg), 0.2 * std::sin(45 * kDeg));
  w = wheel_speeds(h45, T::SoftTurn, vmax, p);
  EXPECT_NEAR(w.left, 0.05, 1e-12);
  EXPECT_NEAR(w.right, 0.15, 1e-12);
  w = wheel_speeds({h45.x(), -h45.y()}, T::SoftTurn, vmax, p);  // turning right: mirrored
  EXPECT_NEAR(w.left, 0.15, 1e-12);
  EXPECT_NEAR(w.right, 0.05, 1e-12);
  w = wheel_speeds({-0.01, 0.01}, T::HardTurn, vmax, p);  // on the spot, to the left
  EXPECT_DOUBLE_EQ(w.left, -0.1);
  EXPECT_DOUBLE_EQ(w.right, 0.1);
}

RobotSpec footbot() {
  RobotSpec r;
  r.kinematics = Kinematics::Unicycle;
  r.max_speed = 0.1;
  r.wheel_base = 0.14;
  r.localised = true;
  return r;
}

TEST(ArgosController, BlobsAreReadInTheRobotFrame) {
  ArgosFlockingParams p;
  p.light_factor = 0.0;
  ArgosFlockingController c(p, footbot());
  // Facing +y, a blob 1 m along world +y is straight ahead: f(1) = 0.0246 m/s forward, no turn.
  Observation obs;
  obs.position = Vec3(0, 0, 0);
  obs.heading = 90 * kDeg;
  obs.neighbours.push_back({.id = 1, .relative_position = Vec3(0, 1.0, 0), .distance = 1.0});
  Decision d = c.decide(obs);
  EXPECT_NEAR(d.command.forward_speed, 0.024609375, 1e-12);
  EXPECT_NEAR(d.command.turn_rate, 0.0, 1e-12);
  EXPECT_EQ(c.turning(), TurningMechanism::NoTurn);
  // A blob beyond 1.8·D is ignored; an empty view gives a zero command.
  obs.neighbours[0].relative_position = Vec3(0, 1.4, 0);
  obs.neighbours[0].distance = 1.4;
  d = c.decide(obs);
  EXPECT_DOUBLE_EQ(d.command.forward_speed, 0.0);
  std::vector<double> status(3);
  c.status(status);
  EXPECT_EQ(status[1], 0.0);
  EXPECT_EQ(status[2], 0.0);  // no light reading
}

TEST(ArgosController, LightBehindTurnsHardOnTheSpot) {
  ArgosFlockingParams p;
  ArgosFlockingController c(p, footbot());
  Observation obs;
  obs.heading = 0.0;
  obs.light = Vec3(-5.0, -0.001, 0.5);  // the light slightly to the right of straight behind: turn right
  const Decision d = c.decide(obs);
  EXPECT_EQ(c.turning(), TurningMechanism::HardTurn);
  EXPECT_NEAR(d.command.forward_speed, 0.0, 1e-12);
  EXPECT_NEAR(d.command.turn_rate, -2.0 * 0.1 / 0.14, 1e-12);  // ω = (r − l)/L with wheels ±max_speed
  // The light vector has length 0.25·max_speed, whatever the distance.
  EXPECT_NEAR(c.light_vector(obs).norm(), 0.025, 1e-12);
  std::vector<double> status(3);
  c.status(status);
  EXPECT_EQ(status[2], 1.0);
}

TEST(ArgosController, NoLightReadingMeansNoLightVector) {
  // ARGoS's VectorToLight: all ring readings zero leave the vector zero, so a robot
  // that does not see the light only flocks; alone, it stands still.
  ArgosFlockingController c(ArgosFlockingParams{}, footbot());
  Observation obs;
  obs.heading = 0.3;
  EXPECT_EQ(c.light_vector(obs), Eigen::Vector2d::Zero());
  const Decision d = c.decide(obs);
  EXPECT_EQ(d.command.forward_speed, 0.0);
  EXPECT_EQ(d.command.turn_rate, 0.0);
}

TEST(ArgosLightSensor, RangeAndBodiesOnTheRay) {
  // The light 0.5 m up, 6 m along +x from robot 0; the foot-bot is 0.1469 m tall, so the
  // ray is below a body's top for the first 0.1469/0.5 = 29.4 % of the way (1.76 m).
  const Vec3 light(6.0, 0.0, 0.5);
  const double h = 0.146899733, r = 0.085;
  std::vector<Vec3> pos{{0, 0, 0}, {1.0, 0.05, 0}, {3.0, 0, 0}, {0, 3, 0}, {-2.0, 1.0, 0}};
  std::vector<double> radii(pos.size(), r);
  SpatialGrid grid;
  std::vector<int> scratch;
  grid.build(pos, 1.35);
  // Robot 1 stands on the low part of robot 0's ray (0.05 m off the axis < r): hidden.
  EXPECT_FALSE(sense_light(0, light, 7.5, pos, grid, scratch, &radii, r, h));
  // Without occlusion, or with robot 1 moved 0.1 m off the axis (> r), it is read:
  // the light's position relative to the ground point.
  const auto seen = sense_light(0, light, 7.5, pos, grid, scratch, nullptr, r, h);
  ASSERT_TRUE(seen);
  EXPECT_EQ(*seen, Vec3(6.0, 0.0, 0.5));
  pos[1] = Vec3(1.0, 0.1, 0);
  grid.build(pos, 1.35);
  EXPECT_TRUE(sense_light(0, light, 7.5, pos, grid, scratch, &radii, r, h));
  // Robot 2 stands on the ray where it is already 0.25 m up, above its top: not hidden.
  EXPECT_TRUE(sense_light(0, light, 7.5, pos, grid, scratch, &radii, r, h));
  // Robot 3 sees the light at √(36 + 9 + 0.25) = 6.73 m; robot 4 at √(64 + 1 + 0.25) = 8.08 m > 7.5: nothing.
  EXPECT_TRUE(sense_light(3, light, 7.5, pos, grid, scratch, &radii, r, h));
  EXPECT_FALSE(sense_light(4, light, 7.5, pos, grid, scratch, &radii, r, h));
  EXPECT_TRUE(sense_light(4, light, 8.1, pos, grid, scratch, &radii, r, h));
  // The geometry itself: the entry point's height decides; a ray from inside a disc
  // (overlapping bodies) does not enter it, as ARGoS's 2D segment query.
  EXPECT_TRUE(light_ray_blocked(Vec3(0, 0, 0), light, Vec3(1.76, 0, 0), r, h));   // enters at 1.675 m: z 0.140
  EXPECT_FALSE(light_ray_blocked(Vec3(0, 0, 0), light, Vec3(1.85, 0, 0), r, h));  // enters at 1.765 m: z 0.147
  EXPECT_FALSE(light_ray_blocked(Vec3(0, 0, 0), light, Vec3(0.05, 0, 0), r, h));
  EXPECT_FALSE(light_ray_blocked(Vec3(0, 0, 0), light, Vec3(7.0, 0, 0), r, h));   // beyond the light
}

TEST(ArgosOcclusion, ARobotBehindAnotherIsNotSeen) {
  const std::vector<Vec3> pos{{0, 0, 0}, {0.5, 0, 0}, {1.0, 0, 0}, {1.0, 0.3, 0}};
  const std::vector<double> radii(pos.size(), 0.085);
  const World world;
  SpatialGrid grid;
  grid.build(pos, 1.35);
  std::vector<int> scratch;
  std::vector<NeighbourReading> out;
  sense_neighbours(0, 1.35, pos, world, grid, scratch, out);
  EXPECT_EQ(out.size(), 3u);  // without occlusion: everyone in range
  sense_neighbours(0, 1.35, pos, world, grid, scratch, out, nullptr, &radii, 0.085);
  std::vector<int> ids;
  for (const auto& r : out) ids.push_back(r.id);
  // Robot 2 is straight behind robot 1; robot 3's line passes 0.15 m from robot 1 (> 0.085): seen.
  EXPECT_EQ(ids, (std::vector<int>{1, 3}));
  // A segment grazing a disc at 0.08 m from its centre is blocked, at 0.09 m it is not.
  EXPECT_TRUE(segment_hits_ball(Vec3(1, 0, 0), Vec3(0.5, 0.08, 0), 0.085));
  EXPECT_FALSE(segment_hits_ball(Vec3(1, 0, 0), Vec3(0.5, 0.09, 0), 0.085));
  // An occluder beyond the target hides nothing.
  EXPECT_FALSE(segment_hits_ball(Vec3(1, 0, 0), Vec3(1.2, 0.0, 0), 0.085));
}

// Two foot-bots driven head on at a light between them (Lennard-Jones made negligible).
std::string head_on(const char* collisions) {
  return std::string(R"(
name: head-on
controller: argos_flocking
time: {dt: 0.1, max_steps: 100}
world: {robot_collisions: )") + collisions + R"(, light: [0, 0, 0.5]}
swarm:
  count: 2
  deployment:
    positions: [[-0.4, 0], [0.4, 0]]
    headings_deg: [0, 180]
argos_flocking:
  gain: 1.0e-12
  light_factor: 1.0
)";
}

double min_gap_over_run(const std::string& yaml) {
  const Scenario s = load_scenario_text(yaml);
  Simulation sim(s.model, 1);
  double min_d = kInfinity;
  while (!sim.finished()) {
    sim.step();
    min_d = std::min(min_d, (sim.positions()[0] - sim.positions()[1]).norm());
  }
  return min_d;
}

TEST(ArgosCollisions, SolidDiscsNeverOverlap) {
  // With resolution the bodies (2 × 0.085 m) never interpenetrate by more than rounding.
  EXPECT_GE(min_gap_over_run(head_on("resolve")), 0.17 - 1e-9);
  // Off (the default): they drive through each other.
  EXPECT_LT(min_gap_over_run(head_on("off")), 0.05);
}

TEST(ArgosScenario, DefaultsAndOptions) {
  const Scenario s = load_scenario_file(std::string(FLOCKSIM_SOURCE_DIR) + "/scenarios/baselines/argos_flocking.yaml");
  const Model& m = s.model;
  EXPECT_TRUE(m.resolve_robot_collisions);
  EXPECT_DOUBLE_EQ(m.dt, 0.1);
  ASSERT_EQ(m.robots.size(), 100u);
  // ARGoS's workload: the camera sees through bodies, the light sensor does not.
  EXPECT_FALSE(m.robots[0].occluded_by_robots);
  EXPECT_TRUE(m.robots[0].light_occluded_by_robots);
  EXPECT_DOUBLE_EQ(m.robots[0].light_range, 7.5);
  EXPECT_DOUBLE_EQ(m.robots[0].body_height, 0.146899733);
  EXPECT_FALSE(m.robots[0].localised);
  const double side = std::sqrt(10.0);
  ASSERT_TRUE(m.light);
  EXPECT_NEAR((*m.light - Vec3(side + 3.9, -1.3, 0.5)).norm(), 0.0, 1e-12);
  EXPECT_TRUE(m.deployment.no_overlap);
  EXPECT_DOUBLE_EQ(m.robots[0].wheel_base, 0.14);
  EXPECT_DOUBLE_EQ(m.robots[0].body_radius, 0.085036758);
  EXPECT_DOUBLE_EQ(m.robots[0].max_speed, 0.1);
  EXPECT_GE(m.robots[0].sensing_range, 1.35);
  // The square deployment [0, L]²: inside it, in the plane, no two bodies overlapping,
  // reproducible; headings random in [−π, π).
  Simulation a(m, 7), b(m, 7), c(m, 8);
  for (std::size_t i = 0; i < a.positions().size(); ++i) {
    const Vec3& p = a.positions()[i];
    EXPECT_GE(p.x(), 0.0);
    EXPECT_LE(p.x(), side);
    EXPECT_GE(p.y(), 0.0);
    EXPECT_LE(p.y(), side);
    EXPECT_EQ(p.z(), 0.0);
    for (std::size_t j = 0; j < i; ++j) EXPECT_GE((p - a.positions()[j]).norm(), 0.17) << i << " " << j;
  }
  EXPECT_EQ(a.metrics().robot_contacts, 0);
  EXPECT_EQ(a.positions(), b.positions());
  EXPECT_EQ(a.headings(), b.headings());
  EXPECT_NE(a.headings(), c.headings());
  double spread = 0.0;
  for (double t : a.headings()) {
    EXPECT_GE(t, -std::numbers::pi);
    EXPECT_LE(t, std::numbers::pi);
    spread = std::max(spread, std::abs(t));
  }
  EXPECT_GT(spread, 2.5);
  // Defaults of the engine options leave other scenarios as they were.
  const Scenario plain = load_scenario_text(head_on("off"));
  EXPECT_FALSE(plain.model.resolve_robot_collisions);
  EXPECT_FALSE(plain.model.robots[0].occluded_by_robots);
  EXPECT_FALSE(plain.model.deployment.random_headings);
  EXPECT_FALSE(plain.model.deployment.no_overlap);
  EXPECT_EQ(plain.model.deployment.square_side, 0.0);
}

TEST(ArgosScenario, TheLightSensorInARun) {
  // Three foot-bots in a row towards the light, 6 m away and 0.5 m up: the first and
  // the last see it, the middle one's ray is blocked by the first (0.3 m ahead of it,
  // where its ray is 0.025 m up); a fourth 8 m away is out of range.
  const std::string yaml = R"(
name: light-row
controller: argos_flocking
time: {dt: 0.1, max_steps: 1}
world: {light: [6, 0, 0.5]}
swarm:
  count: 4
  deployment:
    positions: [[0, 0], [-0.3, 0], [0, 2], [-2, 0]]
)";
  const Scenario s = load_scenario_text(yaml);
  Simulation sim(s.model, 1);
  sim.begin_step();
  ASSERT_TRUE(sim.observation(0)->light);
  EXPECT_EQ(*sim.observation(0)->light, Vec3(6, 0, 0.5));
  EXPECT_FALSE(sim.observation(1)->light);
  EXPECT_TRUE(sim.observation(2)->light);
  EXPECT_FALSE(sim.observation(3)->light);
  // The controller's status column `light` says which robots read it.
  sim.end_step();
  EXPECT_EQ(sim.status(0)[2], 1.0);
  EXPECT_EQ(sim.status(1)[2], 0.0);
  // swarm.light_sensor.occlusion: none lets the middle one see through.
  const std::string open = std::string(yaml).replace(yaml.find("  count: 4"), 10,
                                                     "  count: 4\n  light_sensor: {occlusion: none}");
  const Scenario see_through_scenario = load_scenario_text(open);  // the Simulation keeps a reference to the model
  Simulation see_through(see_through_scenario.model, 1);
  see_through.begin_step();
  EXPECT_TRUE(see_through.observation(1)->light);
  EXPECT_FALSE(see_through.observation(3)->light);
}

TEST(ArgosScenario, BadOptionsAreRejected) {
  EXPECT_THROW(load_scenario_text(head_on("sometimes")), ScenarioError);
  std::string bad = head_on("resolve");
  bad.replace(bad.find("count: 2"), 8, "count: 2\n  occlusion: walls");
  EXPECT_THROW(load_scenario_text(bad), ScenarioError);
  for (const char* option : {"light_sensor: {range: 0}", "light_sensor: {occlusion: walls}", "body_height: -1",
                             "light_sensor: {radius: 3}"}) {
    std::string b = head_on("resolve");
    b.replace(b.find("count: 2"), 8, std::string("count: 2\n  ") + option);
    EXPECT_THROW(load_scenario_text(b), ScenarioError) << option;
  }
  // The old method key is gone: the light is the world's.
  std::string old = head_on("resolve");
  old += "  light_position: [0, 0]\n";
  EXPECT_THROW(load_scenario_text(old), ScenarioError);
}

}  // namespace
}  // namespace flocksim

namespace flocksim {
namespace {

// swarm.deployment.no_overlap, for every kind of drawn deployment (ARGoS's placement
// is its first user): no two bodies overlap at the start, the draw is the seed's, and a
// region too small for the bodies is a clear error.
double closest_pair(const std::vector<Vec3>& p, const World& world) {
  double best = kInfinity;
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::size_t j = 0; j < i; ++j) best = std::min(best, world.offset(p[i], p[j]).norm());
  return best;
}

std::string drawn(const std::string& controller, const std::string& world, const std::string& deployment, int count,
                  double radius, const std::string& extra = "") {
  return "name: t\ncontroller: " + controller + "\nworld: {" + world + "}\nswarm:\n  count: " + std::to_string(count) +
         "\n  body_radius: " + std::to_string(radius) + "\n  deployment: {" + deployment + "}\n" + extra;
}

TEST(NoOverlapDeployment, EveryDrawnRegionPlacesBodiesApart) {
  struct Case {
    std::string controller, world, deployment;
    int count;
    double radius;
    std::string extra;
  };
  const std::vector<Case> cases = {
      // The square (ARGoS), 100 foot-bots at 10 robots/m².
      {"argos_flocking", "", "square_side: 3.1622776601683795, square_center: [1.58, 1.58]", 100, 0.085, ""},
      // The periodic box (Vicsek), 200 discs of 0.2 m in 10 × 10 m: bodies across the seam count.
      {"vicsek", "periodic: [10, 10]", "region: periodic_box", 200, 0.2, ""},
      // The follower cube about the leader (Method B), redrawn until connected as before. Kim's
      // point agents (separation off): with the separation on, the option is implied (below).
      {"leader_flocking", "", "follower_half_width: 3", 30, 0.5,
       "mission: {goal: [100, 0, 0]}\nleader_flocking: {separation: {enabled: \"off\"}}\n"},
  };
  for (const Case& c : cases) {
    const std::string yaml = drawn(c.controller, c.world, c.deployment, c.count, c.radius, c.extra);
    const double touch = 2.0 * c.radius;
    Scenario s = load_scenario_text(yaml);
    const double before = closest_pair(draw_deployment(s.model, 3), s.model.world);
    Scenario on = load_scenario_text(
        drawn(c.controller, c.world, c.deployment + ", no_overlap: true", c.count, c.radius, c.extra));
    ASSERT_TRUE(on.model.deployment.no_overlap);
    const std::vector<Vec3> a = draw_deployment(on.model, 3);
    EXPECT_LT(before, touch) << yaml << "  (without the option these draws overlap)";
    EXPECT_GE(closest_pair(a, on.model.world), touch) << yaml;
    EXPECT_EQ(a, draw_deployment(on.model, 3)) << "deterministic from the seed";
    EXPECT_NE(a, draw_deployment(on.model, 4));
  }
}

// Method B's separation (flocksim mode, docs/method-b.md §11) draws its cube
// with no_overlap and a gap of 5σ of the process noise (2σ let the noise close
// pairs in the first steps, before the swarm spread to d_s); paper mode's draws stay Kim's.
TEST(NoOverlapDeployment, MethodBSeparationImpliesItWithANoiseGap) {
  // Kim's scenario-1 cube: ten robots within ±5 m of the leader.
  const std::string base = drawn("leader_flocking", "", "follower_half_width: 5", 10, 0.5, "mission: {goal: [100, 0, 0]}\n");
  const Scenario on = load_scenario_text(base);
  ASSERT_TRUE(on.model.deployment.no_overlap);
  const double apart = 1.0 + 5.0 * on.model.process_noise_sigma;  // r_i + r_j + 5σ
  EXPECT_EQ(on.model.deployment.no_overlap_gap, 5.0 * on.model.process_noise_sigma);
  const Scenario paper = load_scenario_text(base + "leader_flocking: {mode: paper}\n");
  const Scenario points = load_scenario_text(base + "leader_flocking: {separation: {enabled: \"off\"}}\n");
  EXPECT_FALSE(paper.model.deployment.no_overlap);
  int paper_closer = 0;
  for (std::uint64_t seed = 1; seed <= 30; ++seed) {
    EXPECT_GE(closest_pair(draw_deployment(on.model, seed), on.model.world), apart) << "seed " << seed;
    const std::vector<Vec3> kim = draw_deployment(paper.model, seed);
    EXPECT_EQ(kim, draw_deployment(points.model, seed)) << "paper mode draws Kim's cube as before";
    paper_closer += closest_pair(kim, paper.model.world) < apart;
  }
  EXPECT_GT(paper_closer, 0) << "the test is not vacuous: Kim's cube does place bodies closer";
}

TEST(NoOverlapDeployment, TooSmallARegionIsAClearError) {
  // 100 foot-bots cannot fit in a 0.5 m square.
  Scenario s = load_scenario_text(
      drawn("argos_flocking", "", "square_side: 0.5, no_overlap: true, max_redraws: 50", 100, 0.085));
  try {
    (void)draw_deployment(s.model, 1);
    FAIL() << "expected a ScenarioError";
  } catch (const ScenarioError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("swarm.deployment.no_overlap"), std::string::npos) << what;
    EXPECT_NE(what.find("in 50 draws"), std::string::npos) << what;
  }
  // Written positions are not redrawn: an overlap among them is an error at its index.
  const std::string written =
      "name: t\ncontroller: argos_flocking\nswarm:\n  count: 3\n  deployment:\n    no_overlap: true\n"
      "    positions: [[0, 0], [1, 0], [1.1, 0]]\n";
  try {
    (void)draw_deployment(load_scenario_text(written).model, 1);
    FAIL() << "expected a ScenarioError";
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("swarm.deployment.positions[2]"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace flocksim
