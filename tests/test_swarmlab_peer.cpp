// flocksim against SwarmLab's own recordings (lis-epfl/swarmlab run in GNU Octave,
// tests/data/peers/swarmlab/, written by scripts/swarmlab_peer_data.py): the
// shipped scenarios scenarios/baselines/swarmlab/*.yaml start from SwarmLab's
// exact state and must stay on its trajectory to rounding for 2 s, then match
// its order parameter and its obstacle-field entry and exit times.
//
// SwarmLab's conventions: its frame is NED (z down), the scenarios' z is up
// (z = −z_NED); row k of a recording is the state after step k, t = k·dt, and
// SwarmLab's plots put it at t_swarmlab = (k − 1)·dt, the time its order
// figures are quoted at.
#include <gtest/gtest.h>
#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "flocksim/scenario.hpp"
#include "flocksim/simulation.hpp"
#include "peer_csv.hpp"

namespace {

using namespace flocksim;
using nlohmann::json;

const std::string kSource = FLOCKSIM_SOURCE_DIR;
const std::string kData = std::string(FLOCKSIM_TEST_DATA) + "/peers/swarmlab/";

// A gzipped CSV with a header line, as columns by name.
std::map<std::string, std::vector<double>> read_csv_gz(const std::string& path) {
  gzFile f = gzopen(path.c_str(), "rb");
  if (!f) throw std::runtime_error("cannot open " + path);
  std::string text;
  char buf[1 << 16];
  int n;
  while ((n = gzread(f, buf, sizeof buf)) > 0) text.append(buf, static_cast<std::size_t>(n));
  gzclose(f);
  return test_util::csv_columns(text);
}

json read_json(const std::string& path) {
  std::ifstream f(path);
  return json::parse(f);
}

// SwarmLab's order (compute_swarm_performance.m): per agent the mean cosine to its
// neighbours (distance <= r, the max_neig nearest), 1 for none; averaged over agents.
double swarmlab_order(const std::vector<Vec3>& q, const std::vector<Vec3>& v, double r, std::size_t max_neig) {
  const std::size_t n = q.size();
  double sum = 0.0;
  for (std::size_t j = 0; j < n; ++j) {
    std::vector<std::pair<double, std::size_t>> near;
    for (std::size_t i = 0; i < n; ++i)
      if (i != j && !((q[i] - q[j]).norm() > r)) near.push_back({(q[i] - q[j]).norm(), i});
    std::stable_sort(near.begin(), near.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    if (near.size() > max_neig) near.resize(max_neig);
    if (near.empty()) {
      sum += 1.0;
      continue;
    }
    double c = 0.0;
    for (const auto& [d, i] : near) c += v[j].dot(v[i]) / (v[j].norm() * v[i].norm());
    sum += c / static_cast<double>(near.size());
  }
  return sum / static_cast<double>(n);
}

// What one run of flocksim gives to compare with a recording.
struct PeerRun {
  double max_distance_1s = 0.0;           // m, over the recorded rows with step − first + 1 <= 100
  double max_distance_2s = 0.0;           // m, over the recorded rows with step − first + 1 <= 200
  std::map<long, double> order;           // SwarmLab step k -> SwarmLab's order of flocksim's state
  double first_enters = -1, centroid_enters = -1, centroid_exits = -1, all_exit = -1;  // s (t = k dt)
};

// Runs `scenario` (which starts at SwarmLab's step `first` − 1) to SwarmLab's last step.
PeerRun run_against(const std::string& scenario, const std::string& run,
                    const std::vector<ScenarioOverride>& overrides = {}) {
  const json init = read_json(kData + run + "/initial_state.json");
  const long first = init["first_step_of_this_run"].get<long>();
  const long last = init["n_steps"].get<long>();
  const double dt = init["dt"].get<double>();
  const double r = init["p_swarm"]["r"].get<double>();
  const auto max_neig = init["p_swarm"]["max_neig"].get<std::size_t>();
  double field_lo = 1e300, field_hi = -1e300;
  for (const auto& c : init["obstacles"]["cylinders"]) {
    field_lo = std::min(field_lo, c[0].get<double>() - c[2].get<double>());
    field_hi = std::max(field_hi, c[0].get<double>() + c[2].get<double>());
  }
  const auto traj = read_csv_gz(kData + run + "/traj.csv.gz");
  std::map<long, std::vector<Vec3>> recorded;  // step -> NED positions by agent
  for (std::size_t i = 0; i < traj.at("step").size(); ++i) {
    auto& row = recorded[static_cast<long>(traj.at("step")[i])];
    row.resize(static_cast<std::size_t>(init["nb_agents"].get<int>()));
    row[static_cast<std::size_t>(traj.at("agent")[i]) - 1] = Vec3(traj.at("x")[i], traj.at("y")[i], traj.at("z")[i]);
  }
  const Scenario s = load_scenario_file(kSource + "/scenarios/baselines/swarmlab/" + scenario, overrides);
  EXPECT_EQ(s.model.max_steps, last - first + 1);
  Simulation sim(s.model, s.seed);
  PeerRun out;
  auto check = [&](long k) {
    const auto& q = sim.positions();
    if (auto it = recorded.find(k); it != recorded.end() && k - first + 1 <= 200)
      for (std::size_t a = 0; a < q.size(); ++a) {
        const Vec3 ned(q[a].x(), q[a].y(), -q[a].z());
        const double d = (ned - it->second[a]).norm();
        out.max_distance_2s = std::max(out.max_distance_2s, d);
        if (k - first + 1 <= 100) out.max_distance_1s = std::max(out.max_distance_1s, d);
      }
    if ((k - 1) % 100 == 0 && k >= first) out.order[k] = swarmlab_order(q, sim.velocities(), r, max_neig);
    double lo = 1e300, hi = -1e300, cx = 0.0;
    for (const Vec3& p : q) {
      lo = std::min(lo, p.x());
      hi = std::max(hi, p.x());
      cx += p.x() / static_cast<double>(q.size());
    }
    const double t = static_cast<double>(k) * dt;
    if (k < first) return;
    if (out.first_enters < 0 && hi > field_lo) out.first_enters = t;
    if (out.centroid_enters < 0 && cx > field_lo) out.centroid_enters = t;
    if (out.centroid_exits < 0 && cx > field_hi) out.centroid_exits = t;
    if (out.all_exit < 0 && lo > field_hi) out.all_exit = t;
  };
  check(first - 1);
  for (long k = first; k <= last && !sim.finished(); ++k) {
    sim.step();
    check(k);
  }
  EXPECT_EQ(sim.step_index(), last - first + 1) << "the run ended early: " << scenario;
  return out;
}

// SwarmLab's figures at whole seconds t_swarmlab = (k − 1) dt.
void expect_order_matches(const PeerRun& ours, const std::string& run, std::initializer_list<double> seconds,
                          double tolerance) {
  const auto metrics = read_csv_gz(kData + run + "/metrics.csv.gz");
  for (double t : seconds) {
    const long k = std::lround(t / 0.01) + 1;
    const auto& steps = metrics.at("step");
    const auto it = std::find(steps.begin(), steps.end(), static_cast<double>(k));
    ASSERT_NE(it, steps.end()) << "no SwarmLab metrics row at step " << k;
    const double theirs = metrics.at("order")[static_cast<std::size_t>(it - steps.begin())];
    ASSERT_TRUE(ours.order.count(k)) << k;
    EXPECT_NEAR(ours.order.at(k), theirs, tolerance) << run << " order at t_swarmlab = " << t << " s";
  }
}

void expect_field_times_match(const PeerRun& ours, const std::string& run, double tolerance) {
  const json sum = read_json(kData + run + "/summary.json");
  const std::pair<const char*, double> times[] = {{"t_first_agent_enters_field", ours.first_enters},
                                                  {"t_centroid_enters_field", ours.centroid_enters},
                                                  {"t_centroid_exits_field", ours.centroid_exits},
                                                  {"t_all_agents_exit_field", ours.all_exit}};
  for (const auto& [key, value] : times) {
    const double theirs = sum[key].get<double>();
    if (theirs < 0)  // SwarmLab's -1: it never happened in the run
      EXPECT_LT(value, 0.0) << run << " " << key << " happened at " << value << " s; SwarmLab: never";
    else
      EXPECT_NEAR(value, theirs, tolerance) << run << " " << key;
  }
}

TEST(SwarmLabPeer, VasarhelyiFromSwarmLabsStateStaysOnItsTrajectoryAndMatchesItsFigures) {
  const PeerRun ours = run_against("vasarhelyi_n5.yaml", "vasarhelyi_n5");
  EXPECT_LE(ours.max_distance_2s, 1e-6) << "max distance to SwarmLab's trajectory over the first 200 steps";
  expect_order_matches(ours, "vasarhelyi_n5", {10.0, 30.0, 60.0, 120.0}, 0.05);
  expect_field_times_match(ours, "vasarhelyi_n5", 1.0);
}

// The bounds above tell the methods apart: flocksim's own rules from the same
// start (swarmlab_compat off) are 0.6 m away after 2 s and order 0.49 against
// SwarmLab's 0.665 at 60 s (docs/baselines.md).
TEST(SwarmLabPeer, VasarhelyiWithoutCompatLeavesSwarmLabsTrajectory) {
  const PeerRun ours = run_against("vasarhelyi_n5.yaml", "vasarhelyi_n5", {parse_override("vasarhelyi.swarmlab_compat=off")});
  EXPECT_GT(ours.max_distance_2s, 0.1);
  const auto metrics = read_csv_gz(kData + "vasarhelyi_n5/metrics.csv.gz");
  const auto& steps = metrics.at("step");
  const auto at = std::find(steps.begin(), steps.end(), 6001.0);
  ASSERT_NE(at, steps.end());
  EXPECT_GT(std::abs(ours.order.at(6001) - metrics.at("order")[static_cast<std::size_t>(at - steps.begin())]), 0.1);
}

// The 180 s recording continues the 120 s one bit-exactly: flocksim starts from
// SwarmLab's state at step 12001, positions and velocities (swarm.deployment).
// There the agents brush the cylinders and a rounding difference grows tenfold
// every 0.1 s (measured: identical for 20 steps, 3e-11 m at 1 s, 2e-5 m at 2 s),
// so the trajectory is checked over the first second.
TEST(SwarmLabPeer, VasarhelyiContinuedFromSwarmLabsStateAt120sLeavesTheFieldWhenSwarmLabDoes) {
  const PeerRun ours = run_against("vasarhelyi_n5_cont_to_180s.yaml", "vasarhelyi_n5_cont_to_180s");
  EXPECT_LE(ours.max_distance_1s, 1e-9);
  expect_order_matches(ours, "vasarhelyi_n5_cont_to_180s", {130.0, 150.0, 180.0}, 0.05);
  expect_field_times_match(ours, "vasarhelyi_n5_cont_to_180s", 1.0);
}

TEST(SwarmLabPeer, OlfatiSaberSwarmLabVariantStaysOnSwarmLabsTrajectoryAndMatchesItsFigures) {
  const PeerRun ours = run_against("olfati_saber_n5.yaml", "olfati_saber_n5");
  // Measured: bit-identical to SwarmLab's trajectory for the first 30 s.
  EXPECT_LE(ours.max_distance_2s, 1e-6);
  expect_order_matches(ours, "olfati_saber_n5", {10.0, 30.0, 60.0, 120.0}, 0.05);
  expect_field_times_match(ours, "olfati_saber_n5", 1.0);
}

// SwarmLab's Olfati-Saber knows vertical cylinders only (its map); the paper's
// variant is unchanged and takes any obstacle.
TEST(SwarmLabPeer, OlfatiSaberSwarmLabVariantRefusesObstaclesSwarmLabCannotHave) {
  const std::string text =
      "controller: olfati_saber\nworld:\n  obstacles:\n    - sphere: {center: [50, 0, 0], radius: 5}\n"
      "swarm:\n  count: 3\n  comm_range: 150\nolfati_saber: {variant: swarmlab, r: 150, d: 25}\n";
  try {
    load_scenario_text(text, "test.yaml");
    ADD_FAILURE() << "a sphere was accepted by variant swarmlab";
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("vertical cylinders only"), std::string::npos) << e.what();
  }
  std::string paper = text;
  paper.replace(paper.find("variant: swarmlab"), 17, "variant: paper");
  EXPECT_NO_THROW(load_scenario_text(paper, "test.yaml"));
}

}  // namespace
