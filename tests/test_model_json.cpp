// model.json carries the resolved Model: the values the loader computed, not the YAML's.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "flocksim/model_json.hpp"
#include "flocksim/registry.hpp"
#include "flocksim/scenario.hpp"
#include "methods/leader_flocking/params.hpp"
#include "methods/sa_flocking/params.hpp"

namespace {

using namespace flocksim;
using nlohmann::json;

const std::string kSource = FLOCKSIM_SOURCE_DIR;

json load(const Scenario& s) { return json::parse(model_json(s.model)); }

TEST(ModelJson, KimScenario1CarriesMethodParametersRobotsAndSpheres) {
  const Scenario s = load_scenario_file(kSource + "/scenarios/kim2023/scenario1.yaml");
  const Model& m = s.model;
  const json j = load(s);
  EXPECT_EQ(j["format"], kModelJsonFormat);
  EXPECT_EQ(j["name"], m.name);
  EXPECT_EQ(j["controller"], "leader_flocking");
  EXPECT_DOUBLE_EQ(j["dt"].get<double>(), m.dt);
  EXPECT_EQ(j["max_steps"].get<int>(), m.max_steps);
  EXPECT_EQ(j["contact"], "end_run");

  const auto& p = m.params<LeaderFlockingParams>();
  EXPECT_DOUBLE_EQ(j["params"]["follower_range"].get<double>(), p.follower_range);
  EXPECT_DOUBLE_EQ(j["params"]["leader_range"].get<double>(), p.leader_range);
  EXPECT_DOUBLE_EQ(j["params"]["sonar_range"].get<double>(), p.sonar_range);
  EXPECT_EQ(j["params"]["command_timeout_steps"].get<int>(), p.command_timeout_steps);

  ASSERT_EQ(j["robots"].size(), m.robots.size());
  ASSERT_EQ(j["robots"].size(), 10u);
  for (std::size_t i = 0; i < m.robots.size(); ++i) {
    EXPECT_EQ(j["robots"][i]["id"].get<int>(), static_cast<int>(i));
    EXPECT_EQ(j["robots"][i]["leader"].get<bool>(), i + 1 == m.robots.size()) << i;  // robot N-1 leads
    EXPECT_DOUBLE_EQ(j["robots"][i]["body_radius"].get<double>(), m.robots[i].body_radius);
    EXPECT_EQ(j["robots"][i]["kinematics"], "holonomic");
  }

  ASSERT_TRUE(m.mission.goal.has_value());
  const json& goal = j["mission"]["goal"];
  ASSERT_EQ(goal.size(), 3u);
  for (int d = 0; d < 3; ++d) EXPECT_DOUBLE_EQ(goal[d].get<double>(), (*m.mission.goal)[d]);

  const json& obstacles = j["world"]["obstacles"];
  ASSERT_EQ(obstacles.size(), 3u);
  const auto spheres = m.world.shapes_of<Sphere>();
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(obstacles[i]["type"], "sphere");
    EXPECT_DOUBLE_EQ(obstacles[i]["radius"].get<double>(), spheres[i].radius);
    for (int d = 0; d < 3; ++d) EXPECT_DOUBLE_EQ(obstacles[i]["center"][d].get<double>(), spheres[i].center[d]);
  }
}

// How bodies move and touch is part of what a run was: a rigid-body run's
// figures are not a kinematic run's, so model.json says which it was.
TEST(ModelJson, WorldRecordsPhysicsAndRobotCollisions) {
  const json kim = load(load_scenario_file(kSource + "/scenarios/kim2023/scenario1.yaml"));
  EXPECT_EQ(kim["world"]["physics"], "kinematic");
  EXPECT_EQ(kim["world"]["robot_collisions"], "off");
  EXPECT_FALSE(kim["world"].contains("rigid"));
  const json rigid = load(load_scenario_text(R"(
name: rigid
controller: argos_flocking
time: {dt: 0.1, max_steps: 10}
world: {physics: rigid, light: [0, 0], rigid: {iterations: 4, mass: 2.5}}
swarm: {count: 2, deployment: {positions: [[-0.4, 0], [0.4, 0]]}}
)"));
  EXPECT_EQ(rigid["world"]["physics"], "rigid");
  EXPECT_EQ(rigid["world"]["rigid"]["iterations"], 4);
  EXPECT_DOUBLE_EQ(rigid["world"]["rigid"]["mass"].get<double>(), 2.5);
  EXPECT_DOUBLE_EQ(rigid["world"]["rigid"]["max_force"].get<double>(), RigidPhysics{}.max_force);
}

TEST(ModelJson, MobileSimCarriesResolvedPolygonVerticesAndChoiceSpellings) {
  const Scenario s = load_scenario_file(kSource + "/scenarios/cheng2020/mobilesim.yaml");
  const Model& m = s.model;
  const json j = load(s);
  EXPECT_EQ(j["controller"], "sa_flocking");
  const auto& p = m.params<SaFlockingParams>();
  EXPECT_DOUBLE_EQ(j["params"]["desired_spacing"].get<double>(), p.search.desired_spacing);
  EXPECT_DOUBLE_EQ(j["params"]["k_w"].get<double>(), p.k_w);
  EXPECT_EQ(j["params"]["iterations"].get<int>(), p.search.iterations);
  EXPECT_EQ(j["params"]["proposal"], "paper");
  EXPECT_EQ(j["params"]["obstacle_distance"], "surface");
  EXPECT_EQ(j["params"]["speed_law"], "paper");
  EXPECT_TRUE(j["params"]["c_agent"].is_null());  // an absent section is null, not its defaults

  ASSERT_EQ(j["robots"].size(), 5u);
  for (const json& r : j["robots"]) {
    EXPECT_FALSE(r["leader"].get<bool>());
    EXPECT_EQ(r["kinematics"], "unicycle");
    EXPECT_DOUBLE_EQ(r["body_radius"].get<double>(), 0.165);
    ASSERT_TRUE(r["sonar_ring"].is_object());
    EXPECT_EQ(r["sonar_ring"]["bearings_deg"].size(), m.robots[0].sonar_ring.bearings_rad.size());
    EXPECT_NEAR(r["sonar_ring"]["cone_deg"].get<double>(), 30.0, 1e-12);
  }
  EXPECT_TRUE(j["mission"]["goal"].is_null());

  // regular_polygon in the YAML is a ConvexPolygon in the World: 4, 6, 3, 3 vertices, counter-clockwise.
  const json& obstacles = j["world"]["obstacles"];
  const auto polygons = m.world.shapes_of<ConvexPolygon>();
  ASSERT_EQ(obstacles.size(), 4u);
  ASSERT_EQ(polygons.size(), 4u);
  const std::size_t sides[] = {4, 6, 3, 3};
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(obstacles[i]["type"], "polygon");
    const json& v = obstacles[i]["vertices"];
    ASSERT_EQ(v.size(), sides[i]);
    double area2 = 0.0;
    for (std::size_t k = 0; k < v.size(); ++k) {
      EXPECT_DOUBLE_EQ(v[k][0].get<double>(), polygons[i].vertices[k].x());
      EXPECT_DOUBLE_EQ(v[k][1].get<double>(), polygons[i].vertices[k].y());
      const json& w = v[(k + 1) % v.size()];
      area2 += v[k][0].get<double>() * w[1].get<double>() - w[0].get<double>() * v[k][1].get<double>();
    }
    EXPECT_GT(area2, 0.0) << "polygon " << i << " is not counter-clockwise";
  }
  // The square (circumradius 0.7 about (1.4, 4.8), rotated 45°) has its first corner at (1.4 + 0.7/√2, 4.8 + 0.7/√2).
  EXPECT_NEAR(obstacles[0]["vertices"][0][0].get<double>(), 1.4 + 0.7 / std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(obstacles[0]["vertices"][0][1].get<double>(), 4.8 + 0.7 / std::sqrt(2.0), 1e-12);
}

// Tools choose figures and drawing by these fields, never by the method's name.
TEST(ModelJson, EveryMethodsExampleCarriesWhatItsRegistrationSaysAboutItsRuns) {
  for (const MethodInfo& info : method_registry()) {
    const json j = load(load_scenario_file(kSource + "/scenarios/" + info.example));
    const json& m = j["method"];
    ASSERT_TRUE(m.is_object()) << info.name;
    EXPECT_EQ(m["name"], info.name);
    EXPECT_EQ(m["plots"].get<std::vector<std::string>>(), info.plots) << info.name;
    EXPECT_EQ(m["status_columns"].get<std::vector<std::string>>(), info.status_columns) << info.name;
    EXPECT_EQ(m["planar"].get<bool>(), info.needs.planar) << info.name;
    EXPECT_EQ(m["leader"].get<bool>(), info.needs.leader) << info.name;
  }
}

// Each robot's kinematics is the swarm.kinematics spelling it runs with (it once
// said "holonomic" for double-integrator and constant-speed robots), and its
// neighbour-sensing line of sight is swarm.line_of_sight.
TEST(ModelJson, RobotsCarryTheirKinematicsAndLineOfSight) {
  const struct {
    const char* scenario;
    const char* kinematics;
    bool line_of_sight;
  } cases[] = {
      {"/scenarios/baselines/vasarhelyi_cylinders.yaml", "double_integrator", true},
      {"/scenarios/baselines/vicsek.yaml", "constant_speed", true},
      {"/scenarios/cheng2020/mobilesim.yaml", "unicycle", true},
      {"/scenarios/kim2023/scenario1.yaml", "holonomic", true},
      // swarmlab_compat senses neighbours as SwarmLab does: cylinders hide no one.
      {"/scenarios/baselines/swarmlab/vasarhelyi_n5.yaml", "double_integrator", false},
  };
  for (const auto& c : cases) {
    const json j = load(load_scenario_file(kSource + c.scenario));
    ASSERT_FALSE(j["robots"].empty()) << c.scenario;
    for (const json& r : j["robots"]) {
      EXPECT_EQ(r["kinematics"], c.kinematics) << c.scenario;
      EXPECT_EQ(r["line_of_sight"].get<bool>(), c.line_of_sight) << c.scenario;
    }
  }
}

TEST(ModelJson, NonFiniteValuesAreNull) {
  Scenario s = load_scenario_file(kSource + "/scenarios/kim2023/scenario1.yaml");
  s.model.faults.cuts.push_back(LinkCutFault{0, 1, 5.0, kInfinity});  // a cut that never ends
  const json j = load(s);
  ASSERT_EQ(j["faults"]["cuts"].size(), 1u);
  EXPECT_DOUBLE_EQ(j["faults"]["cuts"][0]["from"].get<double>(), 5.0);
  EXPECT_TRUE(j["faults"]["cuts"][0]["until"].is_null());
}

}  // namespace
