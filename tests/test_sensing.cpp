#include <gtest/gtest.h>

#include <algorithm>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "flocksim/sensing.hpp"
#include "flocksim/spatial_grid.hpp"
#include "methods/leader_flocking/messages.hpp"

namespace flocksim {
namespace {

std::vector<int> brute_force(const std::vector<Vec3>& pts, const Vec3& p, double radius) {
  std::vector<int> out;
  for (int j = 0; j < static_cast<int>(pts.size()); ++j) {
    if ((pts[j] - p).norm() < radius) out.push_back(j);
  }
  return out;
}

std::vector<Vec3> random_points(std::uint64_t seed, int n, double half_width) {
  Rng rng(seed);
  std::vector<Vec3> pts(static_cast<std::size_t>(n));
  for (auto& p : pts) {
    p = Vec3(rng.uniform(-half_width, half_width), rng.uniform(-half_width, half_width),
             rng.uniform(-half_width, half_width));
  }
  return pts;
}

std::vector<RobotSpec> robots_with_range(int n, double comm_range) {
  std::vector<RobotSpec> robots(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    robots[i].id = i;
    robots[i].comm_range = comm_range;
  }
  return robots;
}

Message hops(int value, int receiver = kBroadcast) {
  Message m;
  m.receiver = receiver;
  m.payload = HopsMsg{0, value};
  return m;
}

int hops_of(const Message& m) { return m.payload.get<HopsMsg>().hops; }

// ---------------------------------------------------------------- SpatialGrid

TEST(SpatialGrid, MatchesBruteForce) {
  const std::vector<Vec3> pts = random_points(1, 3000, 50.0);
  Rng rng(2);
  for (double cell : {0.5, 2.0, 7.0, 30.0}) {
    SpatialGrid grid;
    grid.build(pts, cell);
    for (double radius : {0.3, 1.0, 5.0, 12.0, 40.0}) {
      for (int q = 0; q < 40; ++q) {
        // Half the queries sit exactly on data points, half anywhere (also outside the cloud).
        const Vec3 p = q % 2 == 0 ? pts[static_cast<std::size_t>(q * 37 % pts.size())]
                                  : Vec3(rng.uniform(-60, 60), rng.uniform(-60, 60), rng.uniform(-60, 60));
        std::vector<int> got;
        grid.query(p, radius, got);
        ASSERT_EQ(got, brute_force(pts, p, radius)) << "cell " << cell << " radius " << radius;
        ASSERT_TRUE(std::is_sorted(got.begin(), got.end()));
      }
    }
  }
}

// A dense swarm whose indices carry no spatial order (every robot's index is
// random against its place): a query's hits spread over many 4096-index blocks
// of the ascending-order bitmap's second level, and each query follows others
// on the same thread, so a bit left set by one would show in the next.
TEST(SpatialGrid, ScatteredIndicesOfADenseSwarmComeOutAscendingWithTheirOffsets) {
  const std::vector<Vec3> pts = random_points(7, 20000, 25.0);
  SpatialGrid grid;
  grid.build(pts, 2.0);
  Rng rng(8);
  std::size_t hits = 0;
  for (double radius : {1.5, 3.0, 4.5}) {
    for (int q = 0; q < 300; ++q) {
      const Vec3 p = q % 2 == 0 ? pts[static_cast<std::size_t>(q * 61 % pts.size())]
                                : Vec3(rng.uniform(-26, 26), rng.uniform(-26, 26), rng.uniform(-26, 26));
      std::vector<int> got;
      std::vector<Vec3> offsets;
      grid.query(p, radius, got, &offsets);
      ASSERT_EQ(got, brute_force(pts, p, radius)) << "radius " << radius << " query " << q;
      ASSERT_EQ(offsets.size(), got.size());
      for (std::size_t k = 0; k < got.size(); ++k)
        ASSERT_EQ(offsets[k], Vec3(pts[static_cast<std::size_t>(got[k])] - p)) << "radius " << radius;
      hits += got.size();
    }
  }
  EXPECT_GT(hits, 900u * 10u);  // dozens of hits a query at the larger radii: the bitmap's case, not a trivial one
}

TEST(SpatialGrid, ClusteredPointsOnCellBoundaries) {
  // Points on exact multiples of the cell size, including negative ones.
  std::vector<Vec3> pts;
  for (int x = -3; x <= 3; ++x)
    for (int y = -3; y <= 3; ++y)
      for (int z = -3; z <= 3; ++z) pts.emplace_back(x * 1.0, y * 1.0, z * 1.0);
  SpatialGrid grid;
  grid.build(pts, 1.0);
  for (double radius : {0.5, 1.0, 1.0001, 1.5, 2.5, 100.0}) {
    for (const Vec3& p : {Vec3(0, 0, 0), Vec3(-1, -1, -1), Vec3(-0.5, 0.5, -2.5), Vec3(3, 3, 3)}) {
      std::vector<int> got;
      grid.query(p, radius, got);
      EXPECT_EQ(got, brute_force(pts, p, radius));
    }
  }
}

TEST(SpatialGrid, AppendsAfterExistingContent) {
  const std::vector<Vec3> pts = {Vec3(0, 0, 0), Vec3(0.5, 0, 0), Vec3(5, 0, 0)};
  SpatialGrid grid;
  grid.build(pts, 1.0);
  std::vector<int> out = {99, -4};
  grid.query(Vec3(0.1, 0, 0), 1.0, out);
  EXPECT_EQ(out, (std::vector<int>{99, -4, 0, 1}));
}

TEST(SpatialGrid, EmptyAndDegenerateInputs) {
  const std::vector<Vec3> none;
  SpatialGrid grid;
  std::vector<int> out;
  grid.query(Vec3(0, 0, 0), 10.0, out);  // never built
  EXPECT_TRUE(out.empty());
  grid.build(none, 1.0);
  grid.query(Vec3(0, 0, 0), 10.0, out);
  EXPECT_TRUE(out.empty());

  const std::vector<Vec3> pts = {Vec3(0, 0, 0), Vec3(1, 0, 0)};
  grid.build(pts, 1.0);
  grid.query(Vec3(0, 0, 0), 0.0, out);  // strict <: radius 0 finds nothing
  EXPECT_TRUE(out.empty());
  grid.query(Vec3(0, 0, 0), kInfinity, out);
  EXPECT_EQ(out, (std::vector<int>{0, 1}));
  EXPECT_THROW(grid.build(pts, 0.0), std::invalid_argument);
}

TEST(SpatialGrid, HugeRadiusRelativeToCell) {
  const std::vector<Vec3> pts = random_points(5, 500, 1000.0);
  SpatialGrid grid;
  grid.build(pts, 0.01);
  std::vector<int> got;
  grid.query(Vec3(10, -20, 30), 900.0, got);
  EXPECT_EQ(got, brute_force(pts, Vec3(10, -20, 30), 900.0));
}

// ----------------------------------------------------------------- Sensing

TEST(Sensing, NeighboursRespectRangeAndLineOfSight) {
  // 3 is hidden from 0 by the sphere; 2 is out of range; 4 and 1 are visible.
  const std::vector<Vec3> pos = {Vec3(0, 0, 0), Vec3(3, 0, 0), Vec3(20, 0, 0), Vec3(0, 5, 0), Vec3(-4, 0, 0)};
  const World world({Sphere{Vec3(0, 2.5, 0), 1.0}}, {});
  SpatialGrid grid;
  grid.build(pos, 2.0);
  std::vector<int> scratch;
  std::vector<NeighbourReading> out = {NeighbourReading{}};  // stale content must go

  sense_neighbours(0, 10.0, pos, world, grid, scratch, out);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[0].id, 1);
  EXPECT_EQ(out[0].relative_position, Vec3(3, 0, 0));
  EXPECT_DOUBLE_EQ(out[0].distance, 3.0);
  EXPECT_EQ(out[1].id, 4);
  EXPECT_EQ(out[1].relative_position, Vec3(-4, 0, 0));
  EXPECT_DOUBLE_EQ(out[1].distance, 4.0);

  // Without the sphere, 3 becomes visible; strictly-less range excludes distance == range.
  const World open;
  sense_neighbours(0, 10.0, pos, open, grid, scratch, out);
  ASSERT_EQ(out.size(), 3u);
  EXPECT_EQ(out[0].id, 1);
  EXPECT_EQ(out[1].id, 3);
  EXPECT_EQ(out[2].id, 4);
  sense_neighbours(0, 4.0, pos, open, grid, scratch, out);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].id, 1);

  // Occlusion is symmetric: 3 does not see 0, but the diagonals to 1 and 4 pass
  // 7.5/sqrt(34) ≈ 1.29 m from the sphere centre, clear of its 1 m radius.
  sense_neighbours(3, 10.0, pos, world, grid, scratch, out);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[0].id, 1);
  EXPECT_EQ(out[1].id, 4);
}

TEST(Sensing, SonarNearestFirstAndRelative) {
  const World world({Sphere{Vec3(11, 1, 1), 2.0}}, {Box{Vec3(1, 6, 0), Vec3(2, 7, 2)}});
  const Vec3 self(1, 1, 1);
  std::vector<Vec3> out = {Vec3(9, 9, 9)};
  sense_sonar(self, 20.0, world, out);
  ASSERT_EQ(out.size(), 2u);
  // Box face y = 6 at distance 5, sphere surface at distance 8.
  EXPECT_TRUE(out[0].isApprox(Vec3(0, 5, 0)));
  EXPECT_TRUE(out[1].isApprox(Vec3(8, 0, 0)));

  sense_sonar(self, 6.0, world, out);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_TRUE(out[0].isApprox(Vec3(0, 5, 0)));

  sense_sonar(self, 0.0, world, out);  // no sonar
  EXPECT_TRUE(out.empty());
}

TEST(Sensing, SonarTiesBrokenByObstacleIndex) {
  const World world({Sphere{Vec3(5, 0, 0), 1.0}, Sphere{Vec3(-5, 0, 0), 1.0}}, {});
  std::vector<Vec3> out;
  sense_sonar(Vec3(0, 0, 0), 10.0, world, out);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_TRUE(out[0].isApprox(Vec3(4, 0, 0)));
  EXPECT_TRUE(out[1].isApprox(Vec3(-4, 0, 0)));
}

TEST(Sensing, IdealObstacleSensorIsSonarAndSees2dObstacles) {
  // A circle and a unit square (both prisms) and a sphere: exact closest points, nearest first.
  const World world({Sphere{Vec3(0, 0, 9), 1.0}}, {},
                    {Circle{Eigen::Vector2d(-4, 0), 1.0}},
                    {rectangle(Eigen::Vector2d(0, 2.5), 1.0, 1.0, 0.0)});
  const Vec3 self(0, 0, 0.5);
  std::vector<Vec3> ideal = {Vec3(9, 9, 9)};
  std::vector<Vec3> sonar;
  sense_ideal_obstacles(self, 10.0, world, ideal);
  sense_sonar(self, 10.0, world, sonar);
  ASSERT_EQ(ideal.size(), 3u);
  EXPECT_EQ(ideal, sonar);
  EXPECT_TRUE(ideal[0].isApprox(Vec3(0, 2, 0)));   // square face y = 2, at the robot's height
  EXPECT_TRUE(ideal[1].isApprox(Vec3(-3, 0, 0)));  // circle
  EXPECT_TRUE(ideal[2].isApprox(Vec3(0, 0, 7.5)));  // sphere
  sense_ideal_obstacles(self, 2.5, world, ideal);
  ASSERT_EQ(ideal.size(), 1u);
}

TEST(Sensing, GraphConnectedChain) {
  std::vector<Vec3> chain;
  for (int i = 0; i < 6; ++i) chain.emplace_back(4.0 * i, 0, 0);
  // Robot 0 in the middle of the chain, not at an end.
  std::swap(chain[0], chain[3]);
  const World open;
  EXPECT_TRUE(neighbour_graph_connected(chain, 5.0, open));
  EXPECT_FALSE(neighbour_graph_connected(chain, 4.0, open));  // links need distance < range

  std::vector<Vec3> gap = chain;
  gap[5] = Vec3(22, 0, 0);  // 6 m from the robot at x = 16
  EXPECT_FALSE(neighbour_graph_connected(gap, 5.0, open));
  EXPECT_TRUE(neighbour_graph_connected(gap, 6.5, open));
}

TEST(Sensing, GraphBrokenByOccluder) {
  std::vector<Vec3> chain;
  for (int i = 0; i < 5; ++i) chain.emplace_back(4.0 * i, 0, 0);
  const World wall({Sphere{Vec3(10, 0, 0), 0.5}}, {});
  EXPECT_FALSE(neighbour_graph_connected(chain, 5.0, wall));
  // A relay above the sphere restores connectivity around it.
  chain.emplace_back(10, 2.5, 0);
  EXPECT_TRUE(neighbour_graph_connected(chain, 5.0, wall));
}

TEST(Sensing, GraphTrivialSizes) {
  const World open;
  EXPECT_TRUE(neighbour_graph_connected({}, 1.0, open));
  EXPECT_TRUE(neighbour_graph_connected({Vec3(0, 0, 0)}, 1.0, open));
  EXPECT_FALSE(neighbour_graph_connected({Vec3(0, 0, 0), Vec3(3, 0, 0)}, 1.0, open));
}

// ------------------------------------------------------------------ Medium

struct MediumScene {
  // 1 and 4 in range of 0; 2 out of range; 3 hidden behind the sphere.
  std::vector<Vec3> pos = {Vec3(0, 0, 0), Vec3(5, 0, 0), Vec3(15, 0, 0), Vec3(0, 5, 0), Vec3(-3, 0, 0)};
  std::vector<RobotSpec> robots = robots_with_range(5, 10.0);
  World world{{Sphere{Vec3(0, 2.5, 0), 1.0}}, {}};
  SpatialGrid grid;
  MediumScene() { grid.build(pos, 3.0); }
};

TEST(Medium, BroadcastReachesOnlyInRangeWithLineOfSight) {
  MediumScene s;
  Medium medium(CommsConfig{}, 5, 1);
  std::vector<Message> outbox = {hops(7)};
  medium.send(0, outbox, 0, s.pos, s.robots, s.world, s.grid);
  EXPECT_TRUE(outbox.empty());

  medium.deliver(0);
  for (int i = 0; i < 5; ++i) EXPECT_TRUE(medium.inbox(i).empty());
  medium.deliver(1);
  for (int i : {0, 2, 3}) EXPECT_TRUE(medium.inbox(i).empty()) << i;
  for (int i : {1, 4}) {
    ASSERT_EQ(medium.inbox(i).size(), 1u) << i;
    EXPECT_EQ(medium.inbox(i)[0].sender, 0);
    EXPECT_EQ(hops_of(medium.inbox(i)[0]), 7);
  }
  EXPECT_EQ(medium.delivered(), 2);
  medium.deliver(2);  // inboxes hold only the current step's messages
  EXPECT_TRUE(medium.inbox(1).empty());
  EXPECT_EQ(medium.delivered(), 2);
}

TEST(Medium, LineOfSightOffLetsMessagesThroughObstacles) {
  // comms.line_of_sight: false (Method A's network): robot 3 behind the sphere hears 0.
  MediumScene s;
  CommsConfig config;
  config.line_of_sight = false;
  Medium medium(config, 5, 1);
  std::vector<Message> outbox = {hops(7)};
  medium.send(0, outbox, 0, s.pos, s.robots, s.world, s.grid);
  medium.deliver(1);
  for (int i : {1, 3, 4}) EXPECT_EQ(medium.inbox(i).size(), 1u) << i;
  EXPECT_TRUE(medium.inbox(2).empty());  // range still applies
  std::vector<Message> unicast = {hops(3, 3)};
  medium.send(0, unicast, 1, s.pos, s.robots, s.world, s.grid);
  medium.deliver(2);
  EXPECT_EQ(medium.inbox(3).size(), 1u);
}

TEST(Medium, RangeIsTheSendersCommRange) {
  MediumScene s;
  s.robots[1].comm_range = 10.5;  // 1 reaches 2 (10 m away), 2 cannot reach 1 back
  Medium medium(CommsConfig{}, 5, 1);
  std::vector<Message> from1 = {hops(1)};
  std::vector<Message> from2 = {hops(2)};
  medium.send(1, from1, 0, s.pos, s.robots, s.world, s.grid);
  medium.send(2, from2, 0, s.pos, s.robots, s.world, s.grid);
  medium.deliver(1);
  ASSERT_EQ(medium.inbox(2).size(), 1u);
  EXPECT_EQ(medium.inbox(2)[0].sender, 1);
  // 1's only inbound would have been from 2, which is out of 2's range.
  EXPECT_TRUE(medium.inbox(1).empty());
}

TEST(Medium, Unicast) {
  MediumScene s;
  Medium medium(CommsConfig{}, 5, 1);
  std::vector<Message> outbox = {hops(1, 1), hops(2, 2), hops(3, 3), hops(4, 0), hops(5, 17), hops(6, 4)};
  medium.send(0, outbox, 0, s.pos, s.robots, s.world, s.grid);
  medium.deliver(1);
  ASSERT_EQ(medium.inbox(1).size(), 1u);
  EXPECT_EQ(hops_of(medium.inbox(1)[0]), 1);
  EXPECT_EQ(medium.inbox(1)[0].receiver, 1);
  ASSERT_EQ(medium.inbox(4).size(), 1u);
  EXPECT_EQ(hops_of(medium.inbox(4)[0]), 6);
  EXPECT_TRUE(medium.inbox(0).empty());  // no self-delivery
  EXPECT_TRUE(medium.inbox(2).empty());  // out of range
  EXPECT_TRUE(medium.inbox(3).empty());  // occluded
  EXPECT_EQ(medium.delivered(), 2);
}

TEST(Medium, PreservesSendOrder) {
  MediumScene s;
  Medium medium(CommsConfig{}, 5, 1);
  std::vector<Message> a = {hops(1), hops(2)};
  std::vector<Message> b = {hops(3)};
  medium.send(0, a, 4, s.pos, s.robots, s.world, s.grid);
  medium.send(4, b, 4, s.pos, s.robots, s.world, s.grid);
  medium.deliver(5);
  ASSERT_EQ(medium.inbox(1).size(), 3u);
  EXPECT_EQ(hops_of(medium.inbox(1)[0]), 1);
  EXPECT_EQ(hops_of(medium.inbox(1)[1]), 2);
  EXPECT_EQ(hops_of(medium.inbox(1)[2]), 3);
  EXPECT_EQ(medium.inbox(1)[2].sender, 4);
}

void check_delay(int delay) {
  MediumScene s;
  CommsConfig cfg;
  cfg.delay_steps = delay;
  Medium medium(cfg, 5, 1);
  const int k = 5;
  for (int step = 0; step <= k + delay + 3; ++step) {
    if (step == k) {
      std::vector<Message> outbox = {hops(42)};
      medium.send(0, outbox, step, s.pos, s.robots, s.world, s.grid);
    }
    medium.deliver(step);
    const bool expected = step == k + 1 + delay;
    EXPECT_EQ(medium.inbox(1).size(), expected ? 1u : 0u) << "delay " << delay << " step " << step;
  }
  EXPECT_EQ(medium.delivered(), 2);
}

TEST(Medium, DeliveryStepIsSendPlusOnePlusDelay) {
  check_delay(0);
  check_delay(2);
}

long long run_lossy(double loss, std::uint64_t seed, int messages, std::vector<int>* pattern = nullptr) {
  MediumScene s;
  CommsConfig cfg;
  cfg.loss_probability = loss;
  Medium medium(cfg, 5, seed);
  for (int step = 0; step < messages; ++step) {
    std::vector<Message> outbox = {hops(step)};
    medium.send(0, outbox, step, s.pos, s.robots, s.world, s.grid);
    medium.deliver(step);
    if (pattern) {
      for (int i : {1, 4}) {
        for (const Message& m : medium.inbox(i)) pattern->push_back(i * 1000000 + hops_of(m));
      }
    }
  }
  medium.deliver(messages);
  return medium.delivered();
}

TEST(Medium, LossProbability) {
  constexpr int kMessages = 5000;  // two receivers each
  EXPECT_EQ(run_lossy(1.0, 3, kMessages), 0);
  EXPECT_EQ(run_lossy(0.0, 3, kMessages), 2 * kMessages);
  const double kept = static_cast<double>(run_lossy(0.3, 3, kMessages)) / (2 * kMessages);
  EXPECT_NEAR(kept, 0.7, 0.03);
}

TEST(Medium, SameSeedSamePattern) {
  std::vector<int> a, b, c;
  run_lossy(0.5, 11, 500, &a);
  run_lossy(0.5, 11, 500, &b);
  run_lossy(0.5, 12, 500, &c);
  EXPECT_FALSE(a.empty());
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
}

TEST(Medium, RejectsBadConfig) {
  CommsConfig bad_loss;
  bad_loss.loss_probability = 1.5;
  EXPECT_THROW(Medium(bad_loss, 3, 0), std::invalid_argument);
  CommsConfig bad_delay;
  bad_delay.delay_steps = -1;
  EXPECT_THROW(Medium(bad_delay, 3, 0), std::invalid_argument);
  Medium ok(CommsConfig{}, 3, 0);
  EXPECT_THROW(ok.inbox(3), std::out_of_range);
}

}  // namespace
// ------------------------------------------------------ robots as sonar targets

TEST(SonarRobots, RayEntersDisc) {
  const Vec3 o(0, 0, 0), x(1, 0, 0);
  EXPECT_NEAR(ray_enter_disc(o, x, Vec3(2, 0, 0), 0.5), 1.5, 1e-12);
  EXPECT_NEAR(ray_enter_disc(o, x, Vec3(2, 0.3, 0), 0.5), 2.0 - 0.4, 1e-12);
  EXPECT_EQ(ray_enter_disc(o, x, Vec3(2, 0.6, 0), 0.5), kInfinity);   // passes by
  EXPECT_EQ(ray_enter_disc(o, x, Vec3(-2, 0, 0), 0.5), kInfinity);    // behind
  EXPECT_EQ(ray_enter_disc(o, x, Vec3(0.2, 0, 0), 0.5), 0.0);         // inside
  EXPECT_NEAR(ray_enter_disc(o, x, Vec3(2, 0, 7), 0.5), 1.5, 1e-12);  // z ignored (planar robots)
}

TEST(SonarRobots, RingSeesOtherRobotsButNotItself) {
  // Robot 0 at the origin facing +x; robot 1 2 m ahead, robot 2 3 m to the left,
  // robot 3 9 m away (beyond the 5 m sonar). No obstacles at all.
  const std::vector<Vec3> pos = {Vec3(0, 0, 0), Vec3(2, 0, 0), Vec3(0, 3, 0), Vec3(9, 0, 0)};
  const std::vector<double> radii(4, 0.165);
  SpatialGrid grid;
  grid.build(pos, 5.33);
  const World empty;
  const SonarRing ring = amigobot_sonar_ring();
  std::vector<Vec3> out;
  sense_sonar_ring(pos[0], 0.0, ring, empty, out);
  EXPECT_TRUE(out.empty());  // the old overload: robots are not targets
  sense_sonar_ring(pos[0], 0.0, ring, empty, SonarRobotTargets{&pos, &radii, &grid, 0, 0.165}, out);
  // ±15° sonars (their cone edges at 0°) hit robot 1's near surface at 2 − 0.165 m;
  // the +90° sonar hits robot 2 at 3 − 0.165 m; nothing else answers.
  ASSERT_EQ(out.size(), 3u);
  EXPECT_NEAR(out[0].norm(), 3.0 - 0.165, 1e-12);  // sonar order: 90° first
  EXPECT_NEAR(out[0].y(), 3.0 - 0.165, 1e-12);
  EXPECT_NEAR(out[1].x(), 2.0 - 0.165, 1e-12);
  EXPECT_NEAR(out[2].x(), 2.0 - 0.165, 1e-12);
  // An obstacle in front of robot 1 is nearer and wins the ray.
  const World wall({}, {}, {Circle{Eigen::Vector2d(1.0, 0.0), 0.2}}, {});
  sense_sonar_ring(pos[0], 0.0, ring, wall, SonarRobotTargets{&pos, &radii, &grid, 0, 0.165}, out);
  ASSERT_EQ(out.size(), 3u);
  EXPECT_NEAR(out[1].x(), 0.8, 1e-12);
}


// The ring as a scan of every body the grid returns, in its order, each ray
// taking the first nearest (the definition the library's pruned search must keep).
void scanned_ring(const Vec3& position, double heading, const SonarRing& ring, const World& world,
                  const SonarRobotTargets& robots, std::vector<Vec3>& out, std::vector<Vec3>& normals) {
  out.clear();
  normals.clear();
  std::vector<int> near;
  robots.grid->query(position, ring.max_range + robots.max_radius + 1e-9, near);
  std::erase(near, robots.self);
  const auto& pos = *robots.positions;
  for (const double bearing : ring.bearings_rad) {
    double nearest = kInfinity;
    Vec3 nearest_dir = Vec3::Zero();
    int nearest_obstacle = -1, nearest_robot = -1;
    for (int k = 0; k < ring.rays_per_sonar; ++k) {
      const double offset = ring.cone_rad * (static_cast<double>(k) / (ring.rays_per_sonar - 1) - 0.5);
      const double angle = heading + bearing + offset;
      const Vec3 dir(std::cos(angle), std::sin(angle), 0.0);
      const RayHit hit = world.ray_hit(position, dir, std::min(nearest, ring.max_range));
      double t = hit.distance;
      int robot = -1;
      for (const int j : near) {
        const double tj = ray_enter_disc(position, dir, pos[j], (*robots.radii)[j]);
        if (tj < t) t = tj, robot = j;
      }
      if (t < nearest) {
        nearest = t;
        nearest_dir = dir;
        nearest_robot = robot;
        nearest_obstacle = robot < 0 ? hit.obstacle : -1;
      }
    }
    if (nearest >= ring.min_range && nearest <= ring.max_range) {
      out.push_back(nearest * nearest_dir);
      const Vec3 at = position + nearest * nearest_dir;
      Vec3 n = -nearest_dir;
      if (nearest_obstacle >= 0) {
        n = world.closest_on(nearest_obstacle, at).normal;
      } else if (nearest_robot >= 0) {
        Vec3 r = at - pos[nearest_robot];
        r.z() = 0.0;
        n = safe_normalized(r, -nearest_dir);
      }
      normals.push_back(n);
    }
  }
}

TEST(SonarRobots, RingInACrowdIsTheScanOfEveryBody) {
  // 300 bodies of mixed radii in 12 m × 12 m (tens within every ring's 5 m), some
  // overlapping, some stacked exactly (ties), among round obstacles: each ring's
  // echoes and normals must be the full scan's, bit for bit.
  Rng rng(44);
  std::vector<Vec3> pos;
  std::vector<double> radii;
  for (int i = 0; i < 300; ++i) {
    if (i % 37 == 36) {  // a copy of another body: every ray ties between the two
      pos.push_back(pos[static_cast<std::size_t>(i - 5)]);
      radii.push_back(radii[static_cast<std::size_t>(i - 5)]);
    } else {
      pos.emplace_back(rng.uniform(-6, 6), rng.uniform(-6, 6), 0.0);
      radii.push_back(rng.uniform(0.1, 0.3));
    }
  }
  const double max_radius = *std::max_element(radii.begin(), radii.end());
  const World world({}, {}, {Circle{Eigen::Vector2d(2.0, 1.0), 0.5}, Circle{Eigen::Vector2d(-3.0, -2.0), 1.0}}, {});
  const SonarRing ring = amigobot_sonar_ring();
  SpatialGrid grid;
  grid.build(pos, ring.max_range + max_radius + 1e-9);
  std::size_t echoes = 0;
  for (int self = 0; self < 300; self += 3) {
    const double heading = rng.uniform(-std::numbers::pi, std::numbers::pi);
    const SonarRobotTargets targets{&pos, &radii, &grid, self, max_radius};
    std::vector<Vec3> got, got_normals, want, want_normals;
    sense_sonar_ring(pos[static_cast<std::size_t>(self)], heading, ring, world, targets, got, &got_normals);
    scanned_ring(pos[static_cast<std::size_t>(self)], heading, ring, world, targets, want, want_normals);
    ASSERT_EQ(got, want) << "robot " << self;
    ASSERT_EQ(got_normals, want_normals) << "robot " << self;
    echoes += got.size();
  }
  EXPECT_GT(echoes, 400u);  // most sonars hear a body or an obstacle (or are blind: within min_range)
}


// ---- Obstacle normals next to the echoes -------------------------------------

void expect_unit_near(const Vec3& actual, const Vec3& expected, double tol = 1e-9) {
  EXPECT_NEAR((actual - expected).norm(), 0.0, tol) << actual.transpose() << " vs " << expected.transpose();
}

TEST(SensingNormals, ClosestPointSensorGivesTheAnalyticNormals) {
  // Sphere centre (10, 0, 0) r 2; box [−3, −1] × [−1, 1] × [−1, 1]; floor z = −4 facing up.
  const World w(std::vector<Obstacle>{Sphere{Vec3(10, 0, 0), 2.0}, Box{Vec3(-3, -1, -1), Vec3(-1, 1, 1)},
                                      Plane{Vec3(0, 0, -4), Vec3(0, 0, 1)}});
  std::vector<Vec3> echoes, normals;
  const Vec3 self(0, 3, 0);
  sense_sonar(self, 100.0, w, echoes, &normals);
  ASSERT_EQ(echoes.size(), 3u);
  ASSERT_EQ(normals.size(), 3u);
  // Nearest first: box (corner edge at (−1, 1, 0): √(1 + 4)), floor (4), sphere (√109 − 2).
  expect_unit_near(echoes[0], Vec3(-1, 1, 0) - self);
  expect_unit_near(normals[0], Vec3(1, 2, 0).normalized());
  expect_unit_near(normals[1], Vec3(0, 0, 1));
  expect_unit_near(echoes[1], Vec3(0, 0, -4));
  expect_unit_near(normals[2], Vec3(-10, 3, 0).normalized());
  // Same order as the echoes: each normal is the direction from its echo point back
  // to the robot here (the robot is outside every obstacle).
  for (std::size_t k = 0; k < echoes.size(); ++k) expect_unit_near(normals[k], (-echoes[k]).normalized());

  // A face-on box: the face normal.
  sense_sonar(Vec3(-2, 0, 5), 4.5, w, echoes, &normals);
  ASSERT_EQ(normals.size(), 1u);
  expect_unit_near(normals[0], Vec3(0, 0, 1));
  // The ideal sensor is the same sensor; without a normals vector nothing changes.
  sense_sonar(self, 100.0, w, echoes, &normals);
  std::vector<Vec3> ideal, ideal_normals;
  sense_ideal_obstacles(self, 100.0, w, ideal, &ideal_normals);
  EXPECT_EQ(ideal, echoes);
  EXPECT_EQ(ideal_normals, normals);
  std::vector<Vec3> plain;
  sense_sonar(self, 100.0, w, plain);
  EXPECT_EQ(plain, echoes);
}

TEST(SensingNormals, SonarRingNormalsAreThoseOfTheSurfaceStruck) {
  // Robot at the origin facing +x: a wall x = 2 facing −x ahead, a box whose −y
  // face y = 1.5 is to the left, a circle at (−3, 0) behind.
  const World w(std::vector<Obstacle>{Plane{Vec3(2, 0, 0), Vec3(-1, 0, 0)},
                                      Box{Vec3(-1, 1.5, -1), Vec3(1, 3, 1)},
                                      Circle{Eigen::Vector2d(-3, 0), 0.5}});
  SonarRing ring = amigobot_sonar_ring();
  ring.bearings_rad = {0.0, std::numbers::pi / 2, std::numbers::pi};
  ring.rays_per_sonar = 1;
  std::vector<Vec3> echoes, normals;
  sense_sonar_ring(Vec3(0, 0, 0), 0.0, ring, w, echoes, &normals);
  ASSERT_EQ(echoes.size(), 3u);
  ASSERT_EQ(normals.size(), 3u);
  expect_unit_near(echoes[0], Vec3(2, 0, 0));
  expect_unit_near(normals[0], Vec3(-1, 0, 0));
  expect_unit_near(echoes[1], Vec3(0, 1.5, 0));
  expect_unit_near(normals[1], Vec3(0, -1, 0));
  expect_unit_near(echoes[2], Vec3(-2.5, 0, 0));
  expect_unit_near(normals[2], Vec3(1, 0, 0));
  // An oblique ray onto the wall still reports the wall's normal, not the ray's.
  ring.bearings_rad = {0.5};
  sense_sonar_ring(Vec3(0, 0, 0), 0.0, ring, w, echoes, &normals);
  ASSERT_EQ(normals.size(), 1u);
  expect_unit_near(normals[0], Vec3(-1, 0, 0));
  // A robot body's echo carries its radial normal.
  const std::vector<Vec3> pos = {Vec3(0, 0, 0), Vec3(1, 0, 0)};
  const std::vector<double> radii(2, 0.25);
  SpatialGrid grid;
  grid.build(pos, 5.0);
  ring.bearings_rad = {0.0};
  sense_sonar_ring(pos[0], 0.0, ring, w, SonarRobotTargets{&pos, &radii, &grid, 0, 0.25}, echoes, &normals);
  ASSERT_EQ(normals.size(), 1u);
  expect_unit_near(echoes[0], Vec3(0.75, 0, 0));
  expect_unit_near(normals[0], Vec3(-1, 0, 0));
}


// ---- Periodic boundaries: the grid and the sensors see across the seam --------

std::vector<int> brute_force_periodic(const std::vector<Vec3>& pts, const Vec3& p, double radius, const PeriodicBox& box) {
  std::vector<int> out;
  for (int j = 0; j < static_cast<int>(pts.size()); ++j)
    if (box.offset(p, pts[j]).norm() < radius) out.push_back(j);
  return out;
}

TEST(PeriodicGrid, MatchesMinimumImageBruteForce) {
  for (const Vec3& size : {Vec3(10, 10, 0), Vec3(10, 7, 13)}) {
    const PeriodicBox box{size};
    Rng rng(3);
    std::vector<Vec3> pts(400);
    for (Vec3& p : pts)
      p = Vec3(rng.uniform(0, size.x()), rng.uniform(0, size.y()), size.z() > 0 ? rng.uniform(0, size.z()) : rng.uniform(-2, 2));
    // Cells smaller than, equal to and larger than half the box; radii up to beyond L/2.
    for (const double cell : {0.7, 3.0, 6.0, 25.0}) {
      SpatialGrid grid;
      grid.build(pts, cell, &box);
      for (const double radius : {0.5, 2.0, 4.9, 8.0}) {
        for (int q = 0; q < 40; ++q) {
          const Vec3& p = pts[static_cast<std::size_t>(q)];
          std::vector<int> got;
          grid.query(p, radius, got);
          EXPECT_EQ(got, brute_force_periodic(pts, p, radius, box)) << "cell " << cell << " radius " << radius;
        }
      }
    }
  }
}

// The offsets the query hands out (update_metrics keeps them for sensing) are
// PeriodicBox::offset's bits, also for points moved after the build (across the
// seam, as Simulation::resolve_contacts moves them) and for a query point far
// outside the box; the indices are those of the query without offsets.
TEST(PeriodicGrid, QueryOffsetsAreMinimumImageBitForBit) {
  for (const Vec3& size : {Vec3(10, 10, 0), Vec3(10, 7, 13), Vec3(3, 3, 0)}) {
    const PeriodicBox box{size};
    Rng rng(5);
    std::vector<Vec3> start(300);
    for (Vec3& p : start)
      p = Vec3(rng.uniform(0, size.x()), rng.uniform(0, size.y()), size.z() > 0 ? rng.uniform(0, size.z()) : 0.0);
    for (const double cell : {0.5, 1.0, 2.5}) {
      std::vector<Vec3> pts = start;
      SpatialGrid grid;
      grid.build(pts, cell, &box);
      for (int pass = 0; pass < 2; ++pass) {
        if (pass == 1) {  // every point nudged by up to half a cell, some across the seam, no rebuild
          for (Vec3& p : pts) p += Vec3(rng.uniform(-0.5, 0.5), rng.uniform(-0.5, 0.5), 0.0) * cell;
        }
        for (const double radius : {0.3, 1.0, 2.0}) {
          for (int q = 0; q < 60; ++q) {
            const Vec3 p = q < 50 ? pts[static_cast<std::size_t>(q)] : Vec3(rng.uniform(-40, 40), 1e3 * q, 0.0);
            std::vector<int> plain, got{-7};
            std::vector<Vec3> offsets;
            grid.query(p, radius, plain);
            grid.query(p, radius, got, &offsets);
            ASSERT_EQ(got.size(), offsets.size());
            EXPECT_EQ(got[0], -7);
            got.erase(got.begin());
            offsets.erase(offsets.begin());
            EXPECT_EQ(got, plain);
            // (Moved points are looked for in their old cells: only the unmoved pass is exhaustive.)
            if (pass == 0) {
              EXPECT_EQ(got, brute_force_periodic(pts, p, radius, box)) << "cell " << cell << " radius " << radius;
            }
            for (std::size_t c = 0; c < got.size(); ++c) {
              const Vec3 want = box.offset(p, pts[static_cast<std::size_t>(got[c])]);
              for (int k = 0; k < 3; ++k) {
                EXPECT_EQ(std::signbit(offsets[c][k]), std::signbit(want[k]));
                EXPECT_EQ(offsets[c][k], want[k]);
              }
            }
          }
        }
      }
    }
  }
}

TEST(PeriodicSensing, NeighbourAcrossTheSeamAtTheShortOffset) {
  const std::vector<Vec3> pos = {Vec3(9.5, 5, 0), Vec3(0.5, 5.5, 0), Vec3(5, 5, 0)};
  World w;
  SpatialGrid grid;
  std::vector<int> scratch;
  std::vector<NeighbourReading> out;
  grid.build(pos, 2.0);
  sense_neighbours(0, 2.0, pos, w, grid, scratch, out);
  EXPECT_TRUE(out.empty());  // open world: 9 m apart
  w.set_periodic(PeriodicBox{Vec3(10, 10, 0)});
  grid.build(pos, 2.0, w.periodic());
  sense_neighbours(0, 2.0, pos, w, grid, scratch, out);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].id, 1);
  EXPECT_NEAR((out[0].relative_position - Vec3(1, 0.5, 0)).norm(), 0.0, 1e-12);
  EXPECT_NEAR(out[0].distance, std::sqrt(1.25), 1e-12);
  sense_neighbours(1, 2.0, pos, w, grid, scratch, out);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_NEAR((out[0].relative_position - Vec3(-1, -0.5, 0)).norm(), 0.0, 1e-12);
  // An obstacle on the short segment, just past the seam, hides it.
  World blocked(std::vector<Obstacle>{Circle{Eigen::Vector2d(0.1, 5.3), 0.1}});
  blocked.set_periodic(PeriodicBox{Vec3(10, 10, 0)});
  sense_neighbours(0, 2.0, pos, blocked, grid, scratch, out);
  EXPECT_TRUE(out.empty());
  // Graph connectivity and the radio use the same minimum image.
  EXPECT_FALSE(neighbour_graph_connected({Vec3(9.5, 5, 0), Vec3(0.5, 5, 0)}, 2.0, World()));
  EXPECT_TRUE(neighbour_graph_connected({Vec3(9.5, 5, 0), Vec3(0.5, 5, 0)}, 2.0, w));
  CommsConfig config;
  Medium medium(config, 3, 1);
  std::vector<Message> outbox{hops(1)};
  medium.send(0, outbox, 0, pos, robots_with_range(3, 2.0), w, grid);
  medium.deliver(1);
  EXPECT_EQ(medium.inbox(1).size(), 1u);
  EXPECT_EQ(medium.inbox(2).size(), 0u);
}

TEST(PeriodicSensing, SonarRingHearsARobotAcrossTheSeam) {
  const std::vector<Vec3> pos = {Vec3(9.8, 5, 0), Vec3(0.5, 5, 0)};
  const std::vector<double> radii(2, 0.2);
  World w;
  w.set_periodic(PeriodicBox{Vec3(10, 10, 0)});
  SpatialGrid grid;
  grid.build(pos, 5.0, w.periodic());
  SonarRing ring = amigobot_sonar_ring();
  ring.bearings_rad = {0.0};
  ring.rays_per_sonar = 1;
  std::vector<Vec3> echoes, normals;
  sense_sonar_ring(pos[0], 0.0, ring, w, SonarRobotTargets{&pos, &radii, &grid, 0, 0.2}, echoes, &normals);
  ASSERT_EQ(echoes.size(), 1u);
  EXPECT_NEAR((echoes[0] - Vec3(0.5, 0, 0)).norm(), 0.0, 1e-12);  // 0.7 m to the centre, minus its radius
  EXPECT_NEAR((normals[0] - Vec3(-1, 0, 0)).norm(), 0.0, 1e-12);
}

// ------------------------------------------------------- occluded sensing

namespace {


// The rule of sense_neighbours_occluded written the plain O(k²) way: the
// optimized version (distance order, azimuth bins) must agree exactly.
std::vector<NeighbourReading> occluded_reference(int i, double range, const std::vector<Vec3>& pos,
                                                 const World& world, const SpatialGrid& grid,
                                                 const std::vector<double>& radii, double max_radius) {
  std::vector<int> scratch;
  grid.query(pos[static_cast<std::size_t>(i)], range + max_radius, scratch);
  std::vector<NeighbourReading> out;
  for (int b : scratch) {
    if (b == i) continue;
    const Vec3 tb = world.offset(pos[static_cast<std::size_t>(i)], pos[static_cast<std::size_t>(b)]);
    const double db = tb.norm();
    if (!(db < range)) continue;
    bool hidden = false;
    for (int o : scratch) {
      if (o == i || o == b) continue;
      const Vec3 to = world.offset(pos[static_cast<std::size_t>(i)], pos[static_cast<std::size_t>(o)]);
      const double d = to.norm(), ro = radii[static_cast<std::size_t>(o)];
      if (d - ro >= db || d < ro) continue;
      if (segment_hits_ball(tb, to, ro)) hidden = true;
    }
    if (hidden || world.sight_blocked(pos[static_cast<std::size_t>(i)], pos[static_cast<std::size_t>(b)])) continue;
    NeighbourReading r;
    r.id = b;
    r.relative_position = tb;
    r.distance = db;
    out.push_back(r);
  }
  return out;
}

void expect_occluded_matches_reference(std::uint64_t seed, bool planar, double density_half_width, int n,
                                       double min_radius, double max_radius_draw) {
  Rng rng(seed);
  std::vector<Vec3> pos(static_cast<std::size_t>(n));
  std::vector<double> radii(static_cast<std::size_t>(n));
  double max_radius = 0.0;
  for (int j = 0; j < n; ++j) {
    const double h = density_half_width;
    const double x = rng.uniform(-h, h), y = rng.uniform(-h, h), z = rng.uniform(-h, h);
    pos[static_cast<std::size_t>(j)] = Vec3(x, y, planar ? 0.0 : z);
    radii[static_cast<std::size_t>(j)] = rng.uniform(min_radius, max_radius_draw);
    max_radius = std::max(max_radius, radii[static_cast<std::size_t>(j)]);
  }
  // Degenerate placements the bins must survive: a body exactly on the ±π seam,
  // one straight above (no bearing) and a coincident pair.
  pos[1] = pos[0] + Vec3(-0.5, 0.0, 0.0);
  pos[2] = pos[0] + Vec3(-0.9, 0.0, 0.0);
  if (!planar) pos[3] = pos[0] + Vec3(0.0, 0.0, 0.4);
  pos[4] = pos[5];
  const double range = 1.35;
  const World world;
  SpatialGrid grid;
  grid.build(pos, range);
  std::vector<int> scratch;
  std::vector<NeighbourReading> out;
  long long seen = 0, tested = 0;
  for (int i = 0; i < n; ++i) {
    sense_neighbours_occluded(i, range, pos, world, grid, scratch, out, nullptr, radii, max_radius);
    const std::vector<NeighbourReading> want = occluded_reference(i, range, pos, world, grid, radii, max_radius);
    ASSERT_EQ(out.size(), want.size()) << "robot " << i << " seed " << seed;
    for (std::size_t k = 0; k < out.size(); ++k) {
      ASSERT_EQ(out[k].id, want[k].id) << "robot " << i << " reading " << k;
      // Bitwise: the readings are the same offsets.
      ASSERT_EQ(out[k].relative_position, want[k].relative_position);
      ASSERT_EQ(out[k].distance, want[k].distance);
    }
    seen += static_cast<long long>(out.size());
    std::vector<int> all;
    grid.query(pos[static_cast<std::size_t>(i)], range, all);
    tested += static_cast<long long>(all.size()) - 1;
  }
  // The configurations are dense enough that occlusion actually hides robots.
  EXPECT_LT(seen, tested);
  EXPECT_GT(seen, 0);
}

}  // namespace

TEST(OccludedSensing, MatchesBruteForcePlanar) {
  // ~10 robots/m² (docs/baseline-models.md §C.5), foot-bot radii and varied ones.
  for (std::uint64_t seed = 1; seed <= 6; ++seed) expect_occluded_matches_reference(seed, true, 5.0, 1000, 0.085, 0.085);
  for (std::uint64_t seed = 7; seed <= 12; ++seed) expect_occluded_matches_reference(seed, true, 4.0, 800, 0.01, 0.3);
}

TEST(OccludedSensing, MatchesBruteForce3d) {
  for (std::uint64_t seed = 21; seed <= 26; ++seed) expect_occluded_matches_reference(seed, false, 2.0, 1200, 0.02, 0.25);
}

TEST(OccludedSensing, MatchesBruteForceOverlappingBodies) {
  // Radii far larger than the spacing: cameras inside bodies, discs around the camera.
  for (std::uint64_t seed = 31; seed <= 33; ++seed) expect_occluded_matches_reference(seed, true, 2.0, 400, 0.05, 0.6);
  for (std::uint64_t seed = 34; seed <= 36; ++seed) expect_occluded_matches_reference(seed, false, 1.5, 400, 0.05, 0.6);
}

}  // namespace flocksim
