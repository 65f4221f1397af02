// The ARGoS foot-bot flocking workload flocks (docs/baseline-models.md §C.5): 100 foot-bots
// at 10 robots/m² move towards the light as one group and spread out towards
// the Lennard-Jones spacing. Labelled `claims` (tests/CMakeLists.txt).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "flocksim/scenario.hpp"
#include "flocksim/simulation.hpp"
#include "flocksim/swarm_metrics.hpp"
#include "methods/argos_flocking/params.hpp"

namespace flocksim {
namespace {

Vec3 centroid(const std::vector<Vec3>& p) {
  Vec3 c = Vec3::Zero();
  for (const Vec3& q : p) c += q;
  return c / static_cast<double>(p.size());
}

double mean_nearest_neighbour(const std::vector<Vec3>& p) {
  double sum = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    double best = kInfinity;
    for (std::size_t j = 0; j < p.size(); ++j)
      if (j != i) best = std::min(best, (p[i] - p[j]).norm());
    sum += best;
  }
  return sum / static_cast<double>(p.size());
}

TEST(ArgosFlockingClaims, HundredFootBotsFlockTowardsTheLight) {
  Scenario s = load_scenario_file(std::string(FLOCKSIM_SOURCE_DIR) + "/scenarios/baselines/argos_flocking.yaml");
  s.model.max_steps = 800;  // 80 s
  const auto& p = s.model.params<ArgosFlockingParams>();
  ASSERT_TRUE(s.model.light);
  const Vec3 light(s.model.light->x(), s.model.light->y(), 0.0);  // ground distances
  const double link = p.blob_range_factor * p.target_distance;  // 1.35 m
  for (std::uint64_t seed : {1u, 2u}) {
    Simulation sim(s.model, seed);
    const double d0 = (centroid(sim.positions()) - light).norm();
    const double nn0 = mean_nearest_neighbour(sim.positions());
    sim.run();
    const auto& pos = sim.positions();
    const double d1 = (centroid(pos) - light).norm();
    const double nn1 = mean_nearest_neighbour(pos);
    const double u = union_fraction(connected_components(build_link_graph(pos, {.range = link})));
    RecordProperty("seed" + std::to_string(seed), "d0=" + std::to_string(d0) + " d1=" + std::to_string(d1) +
                                                      " nn0=" + std::to_string(nn0) + " nn1=" + std::to_string(nn1));
    std::printf("seed %llu: light distance %.3f -> %.3f m, mean NN %.3f -> %.3f m, union %.3f\n",
                static_cast<unsigned long long>(seed), d0, d1, nn0, nn1, u);
    // Only the robots that read the light (20–50 % early on) pull: ARGoS's own flock
    // closes 0.72 m in 90 s (tests/data/peers/argos/), flocksim's 0.5–0.7 m in 80 s.
    EXPECT_LT(d1, d0 - 0.3) << "the swarm's centroid moves towards the light";
    EXPECT_EQ(u, 1.0) << "one group at link range 1.8·D";
    // f(r) = 0 at r = D for one pair, but each robot averages over every blob
    // within 1.8·D, whose second ring still attracts: the crowd settles a little
    // tighter than D (measured 0.59–0.60 m at 80 s, from 0.22 m at deployment). Band: within 30 % of D below, 10 % above.
    EXPECT_GT(nn1, 0.7 * p.target_distance);
    EXPECT_LT(nn1, 1.1 * p.target_distance);
  }
}

}  // namespace
}  // namespace flocksim
