// flocksim against ARGoS's own recording of its foot-bot flocking example at N = 100
// (tests/data/peers/argos/, seed 124): the shipped workload scenarios/stress/argos_100.yaml
// must match ARGoS's flock at 50 s and at 300 s — mean nearest-neighbour distance,
// polarisation, the fraction of robots that read the light and how far the robots
// have closed on it. Labelled `peers` (tests/CMakeLists.txt).
//
// The physics is one line, kPhysics below (a `--set` override of the scenario). ARGoS's
// figures are one run of a chaotic system: its seeds 1–3 spread by 0.04 in polarisation
// and 0.11 in light_seen at 50 s (seed_spread_50s.csv). Each metric is computed per run,
// as ARGoS's are, then averaged over kSeeds flocksim seeds, so that the comparison is
// between the expectation of flocksim's flock and one draw of ARGoS's, within the bands.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "flocksim/scenario.hpp"
#include "flocksim/simulation.hpp"
#include "peer_csv.hpp"

namespace flocksim {
namespace {

const std::string kScenario = std::string(FLOCKSIM_SOURCE_DIR) + "/scenarios/stress/argos_100.yaml";
const std::string kPeer = std::string(FLOCKSIM_TEST_DATA) + "/peers/argos/footbot_flocking_n100_seed124.csv";
// The contact physics the comparison runs with: flocksim's positional solid discs
// (world.robot_collisions: resolve, the shipped scenario's setting).
const char* const kPhysics = "world.robot_collisions=resolve";
constexpr int kSeeds = 4;

// One row of the peer CSV, or of flocksim's run at the same time.
struct Sample {
  double t = 0, mean_nn = 0, polarisation = 0, light_seen = 0, dist_light = 0;
};

std::map<double, Sample> read_peer() {
  std::ifstream in(kPeer);
  if (!in) throw std::runtime_error("cannot open " + kPeer);
  std::ostringstream text;
  text << in.rdbuf();
  auto cols = test_util::csv_columns(text.str());
  std::map<double, Sample> rows;
  for (std::size_t i = 0; i < cols["t_s"].size(); ++i) {
    const auto at = [&](const char* name) { return i < cols[name].size() ? cols[name][i] : std::nan(""); };
    const Sample s{at("t_s"), at("mean_nn_m"), at("polarisation"), at("light_seen"), at("mean_dist_light_m")};
    rows[s.t] = s;
  }
  return rows;
}

// ARGoS's definitions (README there): centre-to-centre nearest neighbour, ‖Σ unit
// headings‖/N, the fraction whose light sensor reads the light (the controllers'
// `light` status column: the reading each robot decided on at that step), and the
// mean ground distance to the light's (x, y).
Sample measure(const Simulation& sim, const Vec3& light) {
  const auto& p = sim.positions();
  const auto& th = sim.headings();
  const std::size_t n = p.size();
  Sample s;
  s.t = sim.time();
  double cx = 0, sy = 0;
  for (std::size_t i = 0; i < n; ++i) {
    double best = kInfinity;
    for (std::size_t j = 0; j < n; ++j)
      if (j != i) best = std::min(best, (p[i] - p[j]).head<2>().norm());
    s.mean_nn += best / static_cast<double>(n);
    cx += std::cos(th[i]);
    sy += std::sin(th[i]);
    s.light_seen += sim.status(static_cast<int>(i))[2] / static_cast<double>(n);
    s.dist_light += (p[i] - light).head<2>().norm() / static_cast<double>(n);
  }
  s.polarisation = std::hypot(cx, sy) / static_cast<double>(n);
  return s;
}

// flocksim's samples at the peer's times up to t_end, averaged over kSeeds seeds
// (each metric per run first); dist_light is the change since t = 0.
std::map<double, Sample> flocksim_curve(double t_end, const std::map<double, Sample>& peer) {
  Scenario s = load_scenario_file(kScenario, {parse_override(kPhysics)});
  s.model.max_steps = static_cast<int>(std::lround(t_end / s.model.dt));
  const Vec3 light = *s.model.light;
  std::map<double, Sample> mean;
  for (int seed = 1; seed <= kSeeds; ++seed) {
    Simulation sim(s.model, static_cast<std::uint64_t>(seed));
    double d0 = 0;
    auto take = [&] {
      const double t = std::round(sim.time() * 10.0) / 10.0;
      if (!peer.count(t)) return;
      Sample m = measure(sim, light);
      if (t == 0.0) d0 = m.dist_light;
      Sample& acc = mean[t];
      acc.t = t;
      acc.mean_nn += m.mean_nn / kSeeds;
      acc.polarisation += m.polarisation / kSeeds;
      acc.light_seen += m.light_seen / kSeeds;
      acc.dist_light += (m.dist_light - d0) / kSeeds;
    };
    take();
    while (!sim.finished()) {
      sim.step();
      take();
    }
  }
  return mean;
}

void compare_at(double t, double scale) {
  const auto peer = read_peer();
  ASSERT_TRUE(peer.count(t) && peer.count(0.0)) << "no peer row at " << t << " s";
  const auto ours = flocksim_curve(t, peer);
  for (const auto& [time, a] : ours) {
    const Sample& b = peer.at(time);
    std::printf("t %5.0f s  mean NN %.3f / %.3f  polarisation %.3f / %.3f  light seen %.2f / %.2f  "
                "light distance change %+.3f / %+.3f m (flocksim / ARGoS)\n",
                time, a.mean_nn, b.mean_nn, a.polarisation, b.polarisation, a.light_seen, b.light_seen, a.dist_light,
                b.dist_light - peer.at(0.0).dist_light);
  }
  const Sample& a = ours.at(t);
  const Sample& b = peer.at(t);
  EXPECT_NEAR(a.mean_nn, b.mean_nn, 0.02 * scale);
  EXPECT_NEAR(a.polarisation, b.polarisation, 0.10 * scale);
  EXPECT_NEAR(a.light_seen, b.light_seen, 0.10 * scale);
  EXPECT_NEAR(a.dist_light, b.dist_light - peer.at(0.0).dist_light, 0.15 * scale);
}

TEST(ArgosPeer, MatchesARGoSAt50s) { compare_at(50.0, 1.0); }

TEST(ArgosPeer, MatchesARGoSAt300s) { compare_at(300.0, 2.0); }

}  // namespace
}  // namespace flocksim
