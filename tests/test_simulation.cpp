#include <gtest/gtest.h>

#include <map>

#include <cmath>
#include <filesystem>

#include "flocksim/batch.hpp"
#include "flocksim/output.hpp"
#include "flocksim/registry.hpp"
#include "flocksim/simulation.hpp"
#include "flocksim/swarm_metrics.hpp"
#include "methods/leader_flocking/messages.hpp"
#include "methods/sa_flocking/messages.hpp"
#include "test_helpers.hpp"

using namespace flocksim;

namespace {

// Small inline scenario: no obstacle, three robots close together, goal 60 m away.
constexpr const char* kOpenWater = R"(
name: open-water
controller: leader_flocking
time: {dt: 1.0, max_steps: 200}
swarm:
  count: 3
  max_speed: 3.0
  process_noise_sigma: 0.0
  deployment:
    positions: [[-2, 0, 0], [0, 2, 0], [0, 0, 0]]
mission: {goal: [60, 0, 0]}
)";

std::string trajectory_of(const Scenario& s, std::uint64_t seed, const std::string& name) {
  const auto dir = test_util::fresh_dir(name);
  const std::string path = (dir / "trajectory.csv").string();
  CsvTrajectoryWriter log(path);
  run_once(s, seed, &log);
  log.commit();
  return test_util::read_file(path);
}

}  // namespace

TEST(Simulation, OpenWaterReachesGoalAndFollowersMatchLeaderWithOneStepDelay) {
  // Kim's point agents: eq. (26) exactly. flocksim mode's separation moves the
  // leader in lockstep and adds its correction (docs/method-b.md §11).
  const Scenario s = load_scenario_text(kOpenWater, "open-water",
                                        {{"leader_flocking.separation.enabled", "off"},
                                         {"leader_flocking.separation.leader_lockstep", "off"}});
  Simulation sim(s.model, 1, draw_deployment(s, 1));
  const int leader = s.model.leader_id();
  ASSERT_EQ(leader, 2);
  Vec3 leader_prev = Vec3::Zero();
  int checked = 0;
  while (!sim.finished()) {
    sim.step();
    if (sim.step_index() >= 2 && sim.status(leader)[0] == 0.0 && sim.status(0)[0] == 0.0) {
      // eq. (26): u_j(k+1) = u_j(k) + dt·s_N(k−1)·c_N(k−1).
      EXPECT_NEAR((sim.velocities()[0] - leader_prev).norm(), 0.0, 1e-12) << "step " << sim.step_index();
      ++checked;
    }
    leader_prev = sim.velocities()[leader];
  }
  EXPECT_GT(checked, 10);
  EXPECT_EQ(sim.metrics().end, EndReason::Goal);
  // 60 m at 3 m/s, within the 3 m tolerance: 19 or 20 steps plus the one-step start.
  EXPECT_GE(sim.metrics().time_to_goal, 19.0);
  EXPECT_LE(sim.metrics().time_to_goal, 21.0);
  EXPECT_EQ(sim.metrics().collisions, 0);
}

// Scenario 1 with its first sphere moved under the goal: D in the sphere's
// vertical shadow (docs/method-b.md, circling_plane).
Scenario shadow_scenario(const std::string& plane, const std::string& stall_timeout) {
  return load_scenario_file(test_util::source_path("scenarios/kim2023/scenario1.yaml"),
                            {parse_override("world.obstacles[0].sphere.center=[200,200,150]"),
                             parse_override("leader_flocking.circling_plane=" + plane),
                             parse_override("leader_flocking.clear_line=echo_points"),
                             parse_override("mission.stall_timeout=" + stall_timeout)});
}

TEST(Simulation, ShadowLivelockOfThePaperRuleEndsStalledWellBeforeTheTimeLimit) {
  const Scenario paper = shadow_scenario("paper", "300");
  ASSERT_EQ(paper.model.max_steps, 1500);
  const McSummary mc = run_batch(paper, 4, 1, 1);
  for (const RunSummary& r : mc.per_run) {
    EXPECT_EQ(r.end_reason, "stalled") << "seed " << r.seed;
    EXPECT_FALSE(r.success);
    EXPECT_LT(r.steps, 700) << "seed " << r.seed;  // best distance reached by ~t = 200 s, then 300 s without progress
  }
  EXPECT_EQ(mc.end_reasons.at("stalled"), 4);
  const std::string json = mc_summary_json(mc);
  EXPECT_NE(json.find("\"end_reasons\": {\n    \"stalled\": 4\n  }"), std::string::npos) << json;

  // The same layout with the plane held from onset reaches the goal.
  const McSummary fixed = run_batch(shadow_scenario("fixed", "300"), 4, 1, 1);
  EXPECT_EQ(fixed.successes, 4);
  EXPECT_EQ(fixed.end_reasons.at("goal"), 4);

  // stall_timeout 0 switches the test off: the livelock runs to the time limit.
  const RunSummary off = run_once(shadow_scenario("paper", "0"), 1);
  EXPECT_EQ(off.end_reason, "time_limit");
  EXPECT_EQ(off.steps, 1500);
}

TEST(Simulation, SameSeedGivesIdenticalTrajectoryFile) {
  const Scenario s = load_scenario_file(test_util::source_path("scenarios/kim2023/scenario1.yaml"));
  const std::string a = trajectory_of(s, 11, "det_a");
  const std::string b = trajectory_of(s, 11, "det_b");
  const std::string c = trajectory_of(s, 12, "det_c");
  ASSERT_GT(a.size(), 1000u);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
  EXPECT_EQ(a.find("nan"), std::string::npos);
  EXPECT_EQ(a.find("inf"), std::string::npos);
}

TEST(Simulation, TrajectoryHasDocumentedColumnsAndOneRowPerRobotPerStep) {
  const Scenario s = load_scenario_text(kOpenWater);
  const std::string csv = trajectory_of(s, 3, "columns");
  const std::string header = csv.substr(0, csv.find('\n'));
  EXPECT_EQ(header, "step,time,robot,leader,x,y,z,heading,vx,vy,vz,speed,clearance,gathering,mode,hops,parent,epoch");
  const RunSummary r = run_once(s, 3);
  const auto rows = std::count(csv.begin(), csv.end(), '\n') - 1;
  EXPECT_EQ(rows, static_cast<long>(3 * (r.steps + 1)));
}

TEST(Simulation, StartingInsideAnObstacleIsACollisionThatEndsTheRun) {
  Scenario s = load_scenario_text(kOpenWater);
  s.model.world = World({Sphere{Vec3(-2, 0, 0), 1.0}}, {});
  Simulation sim(s.model, 1, {Vec3(-2, 0, 0), Vec3(0, 2, 0), Vec3(0, 0, 0)});
  EXPECT_TRUE(sim.finished());
  EXPECT_EQ(sim.metrics().end, EndReason::Collision);
  EXPECT_EQ(sim.metrics().collisions, 1);
  EXPECT_LT(sim.metrics().min_clearance, 0.0);
}

TEST(Simulation, RejectsBadInitialPositions) {
  const Scenario s = load_scenario_text(kOpenWater);
  EXPECT_THROW(Simulation(s.model, 1, {Vec3(0, 0, 0)}), std::invalid_argument);
  EXPECT_THROW(Simulation(s.model, 1, {Vec3(0, 0, 0), Vec3(NAN, 0, 0), Vec3(1, 0, 0)}), std::invalid_argument);
}

// radio_graph_spans_all() is what the swarm metrics take G's components from
// (run_metrics.cpp): false at step 0 and with a robot disabled; in open water
// (nothing blocks a link) exactly "G at the radio range is connected"; with
// faults (cut links, disabled robots) it may only be false more often.
TEST(Simulation, RadioGraphSpansAllIsTheConnectedGraphAtTheRadioRange) {
  const auto g_connected = [](const Simulation& sim) {
    return connected_components(build_link_graph(sim.positions(), {sim.radio_link_range(), 0, {}})).count == 1;
  };
  {
    const Scenario s = load_scenario_text(kOpenWater);
    Simulation sim(s.model, 1, draw_deployment(s, 1));
    EXPECT_FALSE(sim.radio_graph_spans_all());  // step 0: not searched
    for (int k = 0; k < 50 && !sim.finished(); ++k) {
      sim.step();
      ASSERT_EQ(sim.radio_graph_spans_all(), g_connected(sim)) << "step " << sim.step_index();
    }
    EXPECT_TRUE(sim.radio_graph_spans_all());
  }
  const Scenario s = load_scenario_file(test_util::source_path("scenarios/stress/soak-method-b.yaml"),
                                        {parse_override("swarm.count=24")});
  Simulation sim(s.model, 3, draw_deployment(s, 3));
  int spanning = 0, disabled_steps = 0;
  for (int k = 0; k < 700 && !sim.finished(); ++k) {  // robot 3 is disabled at t = 500 s
    sim.step();
    bool any_disabled = false;
    for (int i = 0; i < static_cast<int>(sim.positions().size()); ++i) any_disabled = any_disabled || sim.disabled(i);
    disabled_steps += any_disabled ? 1 : 0;
    if (!sim.radio_graph_spans_all()) continue;
    ++spanning;
    ASSERT_FALSE(any_disabled) << "step " << sim.step_index();
    ASSERT_TRUE(g_connected(sim)) << "step " << sim.step_index();
  }
  EXPECT_GT(spanning, 0);
  EXPECT_GT(disabled_steps, 0);
}

TEST(Simulation, SpeedIsSaturatedAtMaxSpeed) {
  const Scenario s = load_scenario_file(test_util::source_path("scenarios/kim2023/scenario1.yaml"));
  Simulation sim(s.model, 5, draw_deployment(s, 5));
  for (int k = 0; k < 150 && !sim.finished(); ++k) {
    sim.step();
    for (std::size_t i = 0; i < sim.velocities().size(); ++i)
      ASSERT_LE(sim.velocities()[i].norm(), s.model.robots[i].max_speed + 1e-9);
  }
}

// STYLE 11: one contract suite over every registered method. A controller
// is constructed from the registry and fed observations only; its commands must
// be finite, within its robot's limits, and a function of the observation
// sequence alone; and the method runs on its own example scenario.
class ControllerContract : public ::testing::TestWithParam<std::string> {};

// The limits a command must respect: speed for holonomic robots, wheel speeds
// (v ± ω·L/2 within ±wheel_max_speed, forward speed within max_speed) for unicycles.
void expect_within_limits(const Command& c, const RobotSpec& r, int step) {
  constexpr double kTol = 1e-9;
  if (r.kinematics == Kinematics::Holonomic) {
    EXPECT_LE(c.velocity.norm(), r.max_speed + kTol) << "step " << step;
  } else {
    EXPECT_LE(std::abs(c.forward_speed), r.max_speed + kTol) << "step " << step;
    EXPECT_LE(std::abs(c.turn_rate) * r.wheel_base / 2.0, r.wheel_max_speed + kTol) << "step " << step;
  }
}

const Scenario& example_of(const MethodInfo& info) {
  static std::map<std::string, Scenario> loaded;
  auto it = loaded.find(info.name);
  if (it == loaded.end())
    it = loaded.emplace(info.name, load_scenario_file(test_util::source_path("scenarios/" + info.example))).first;
  return it->second;
}

TEST_P(ControllerContract, RunsOnItsExampleScenario) {
  const MethodInfo* info = find_method(GetParam());
  ASSERT_NE(info, nullptr);
  ASSERT_FALSE(info->example.empty()) << "every method names its example scenario";
  const Scenario& s = example_of(*info);
  EXPECT_EQ(s.model.controller, info->name);
  Simulation sim(s.model, 1);
  for (int k = 0; k < 200 && !sim.finished(); ++k) {
    sim.step();
    for (std::size_t i = 0; i < sim.positions().size(); ++i) ASSERT_TRUE(is_finite(sim.positions()[i]));
  }
  EXPECT_GT(sim.step_index(), 0);
}

// Two messages are the same: receiver and body, field by field, for every
// message type a built-in method sends (a new type must be added here).
bool same_message(const Message& a, const Message& b) {
  if (a.sender != b.sender || a.receiver != b.receiver) return false;
  const Payload &x = a.payload, &y = b.payload;
  if (const auto* p = x.get_if<LeaderCommandMsg>()) {
    const auto* q = y.get_if<LeaderCommandMsg>();
    return q && p->seq == q->seq && p->velocity == q->velocity && p->gathering == q->gathering && p->epoch == q->epoch;
  }
  if (const auto* p = x.get_if<HopsMsg>()) {
    const auto* q = y.get_if<HopsMsg>();
    return q && p->epoch == q->epoch && p->hops == q->hops;
  }
  if (const auto* p = x.get_if<TreeAnnounceMsg>()) {
    const auto* q = y.get_if<TreeAnnounceMsg>();
    const auto ids = [](const TreeAnnounceMsg& t) { return t.descendants ? *t.descendants : std::vector<int>{}; };
    return q && p->epoch == q->epoch && p->hops == q->hops && p->parent == q->parent &&
           p->parent_offset == q->parent_offset && p->parent_offset_valid == q->parent_offset_valid &&
           ids(*p) == ids(*q) && p->height == q->height;
  }
  if (const auto* p = x.get_if<TreeReadyMsg>()) {
    const auto* q = y.get_if<TreeReadyMsg>();
    return q && p->epoch == q->epoch;
  }
  if (const auto* p = x.get_if<RebuildRequestMsg>()) {
    const auto* q = y.get_if<RebuildRequestMsg>();
    return q && p->epoch == q->epoch && p->origin == q->origin;
  }
  if (const auto* p = x.get_if<StateShareMsg>()) {
    const auto* q = y.get_if<StateShareMsg>();
    return q && p->position == q->position && p->heading == q->heading && p->speed == q->speed && p->time == q->time;
  }
  ADD_FAILURE() << "a message of a type same_message() does not know: add it";
  return false;
}

TEST_P(ControllerContract, FiniteAndDeterministicFromObservationsAlone) {
  // Each controller is driven with the robots of its method's example scenario.
  const MethodInfo* info = find_method(GetParam());
  ASSERT_NE(info, nullptr);
  const Scenario& s = example_of(*info);
  const int n = static_cast<int>(s.model.robots.size());
  for (int robot : {0, n - 1}) {
    auto a = info->create(s.model, robot, 99);
    auto b = info->create(s.model, robot, 99);
    Rng rng(robot + 1);
    std::vector<double> sa(info->status_columns.size()), sb(sa.size());
    for (int k = 0; k < 300; ++k) {
      Observation obs;
      obs.self = robot;
      obs.step = k;
      obs.time = k;
      obs.dt = 1.0;
      if (s.model.robots[robot].localised) obs.position = Vec3(rng.uniform(-50, 250), rng.uniform(-50, 250), 0);
      if (s.model.robots[robot].kinematics == Kinematics::Unicycle) {
        obs.heading = rng.uniform(-3.14, 3.14);
        obs.speed = rng.uniform(0.0, 0.05);
      }
      const int m = static_cast<int>(rng.uniform() * 4);
      for (int j = 0; j < m; ++j) {
        const int id = (robot + 1 + j) % n;
        Vec3 rel(rng.uniform(-12, 12), rng.uniform(-12, 12), rng.uniform(-12, 12));
        obs.neighbours.push_back({id, rel, rel.norm()});
      }
      std::sort(obs.neighbours.begin(), obs.neighbours.end(), [](auto& x, auto& y) { return x.id < y.id; });
      if (rng.uniform() < 0.3) obs.obstacle_echoes.push_back(Vec3(rng.uniform(-30, 30), rng.uniform(-30, 30), 0.0));
      const Decision da = a->decide(obs);
      const Decision db = b->decide(obs);
      ASSERT_TRUE(is_finite(da.command.velocity)) << "step " << k;
      ASSERT_TRUE(std::isfinite(da.command.forward_speed) && std::isfinite(da.command.turn_rate)) << "step " << k;
      expect_within_limits(da.command, s.model.robots[robot], k);
      EXPECT_EQ(da.command.velocity, db.command.velocity);
      EXPECT_EQ(da.command.forward_speed, db.command.forward_speed);
      EXPECT_EQ(da.command.turn_rate, db.command.turn_rate);
      ASSERT_EQ(da.outbox.size(), db.outbox.size()) << "step " << k;
      for (std::size_t m = 0; m < da.outbox.size(); ++m)
        EXPECT_TRUE(same_message(da.outbox[m], db.outbox[m])) << "step " << k << ", message " << m;
      a->status(sa);
      b->status(sb);
      EXPECT_EQ(sa, sb);
      for (double v : sa) EXPECT_TRUE(std::isfinite(v));
    }
  }
}

std::vector<std::string> registered_names() {
  std::vector<std::string> names;
  for (const auto& c : method_registry()) names.push_back(c.name);
  return names;
}

INSTANTIATE_TEST_SUITE_P(AllRegistered, ControllerContract, ::testing::ValuesIn(registered_names()));

TEST(Registry, EveryControllerHasDescriptionAndStatusColumns) {
  ASSERT_FALSE(method_registry().empty());
  for (const auto& c : method_registry()) {
    EXPECT_FALSE(c.description.empty()) << c.name;
    EXPECT_FALSE(c.status_columns.empty()) << c.name;
    EXPECT_EQ(find_method(c.name), &c);
  }
  EXPECT_EQ(find_method("no_such_controller"), nullptr);
}

// Threads inside one simulation (Simulation::set_threads) must not change a
// single bit: every robot's sensing, decision and integration depends only on
// the step's snapshot and on its own RNG streams. Checked on every method's
// example and on the two soaks (every fault at once) with more robots.
void expect_thread_count_invariant(const Scenario& s, int steps) {
  std::vector<std::vector<Vec3>> reference;
  RunMetrics reference_metrics;
  for (int threads : {1, 2, 3}) {
    Simulation sim(s.model, 5);
    sim.set_threads(threads);
    std::vector<std::vector<Vec3>> seen;
    for (int k = 0; k < steps && !sim.finished(); ++k) {
      sim.step();
      seen.push_back(sim.positions());
    }
    if (threads == 1) {
      reference = seen;
      reference_metrics = sim.metrics();
      continue;
    }
    ASSERT_EQ(seen.size(), reference.size()) << threads << " threads";
    for (std::size_t k = 0; k < seen.size(); ++k)
      for (std::size_t i = 0; i < seen[k].size(); ++i)
        ASSERT_EQ(seen[k][i], reference[k][i]) << threads << " threads, step " << k + 1 << ", robot " << i;
    EXPECT_EQ(sim.metrics().robot_contacts, reference_metrics.robot_contacts);
    EXPECT_EQ(sim.metrics().min_clearance, reference_metrics.min_clearance);
    EXPECT_EQ(sim.metrics().min_interrobot, reference_metrics.min_interrobot);
  }
}

TEST_P(ControllerContract, ThreadCountDoesNotChangeTheRun) {
  const MethodInfo* info = find_method(GetParam());
  ASSERT_NE(info, nullptr);
  expect_thread_count_invariant(example_of(*info), 120);
}

TEST(Simulation, ThreadCountDoesNotChangeSoaksWithEveryFault) {
  // Method A's soak lists its positions: 24 on a 6 × 4 lattice, 1 m apart, left of the obstacles.
  std::string lattice = "swarm.deployment.positions=[";
  for (int k = 0; k < 24; ++k) lattice += (k ? ",[" : "[") + std::to_string(k % 6 - 9) + "," + std::to_string(k / 6) + "]";
  lattice += "]";
  const std::vector<std::pair<const char*, std::vector<ScenarioOverride>>> soaks = {
      {"scenarios/stress/soak-method-b.yaml", {parse_override("swarm.count=24")}},
      {"scenarios/stress/soak-method-a.yaml", {parse_override("swarm.count=24"), parse_override(lattice)}}};
  for (const auto& [soak, overrides] : soaks) {
    SCOPED_TRACE(soak);
    const Scenario s = load_scenario_file(test_util::source_path(soak), overrides);
    ASSERT_EQ(s.model.robots.size(), 24u);
    expect_thread_count_invariant(s, 150);
  }
}

// The split step (begin_step: sense; end_step: decide and integrate) is step():
// same trajectory, and the observations it exposes are the ones decided on.
TEST(Simulation, SplitStepEqualsStepAndExposesTheObservations) {
  Scenario s = load_scenario_text(kOpenWater);
  s.model.faults.neighbour_noise_sigma = 0.1;  // the exposed observation includes the sensor noise draw
  SteppedRun whole(s, 3), split(s, 3);
  Simulation& a = whole.simulation();
  Simulation& b = split.simulation();
  EXPECT_EQ(b.observation(0), nullptr);  // no step begun
  for (int k = 0; k < 30 && !a.finished(); ++k) {
    whole.step();
    b.begin_step();
    ASSERT_NE(b.observation(0), nullptr);
    EXPECT_EQ(b.observation(0)->step, k);
    split.end_step();
    EXPECT_EQ(b.observation(0), nullptr);
    ASSERT_EQ(a.positions(), b.positions()) << "step " << k;
  }
  EXPECT_EQ(run_summary_json(whole.summary(1.0)), run_summary_json(split.summary(1.0)));
}
