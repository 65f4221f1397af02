// Method B controllers (docs/method-b.md §B.3–B.6): circling geometry, leader guidance,
// velocity matching, Algorithm 1 by messages, Algorithm 2 invariants, rebuild.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <deque>
#include <map>
#include <numbers>
#include <string>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Geometry>  // Vec3::cross (core.hpp brings only Eigen/Core)

#include "flocksim/batch.hpp"
#include "methods/leader_flocking/leader_flocking.hpp"
#include "flocksim/sensing.hpp"
#include "flocksim/world.hpp"
#include "flocksim/scenario.hpp"
#include "kim_harness.hpp"

namespace flocksim {
namespace {

using test::KimHarness;

LeaderFlockingParams paper_params() {
  LeaderFlockingParams p;  // docs/method-b.md §B.7: F_R = 10, L_R = 20, η = 1, ε = 1, sonar 40
  // Kim's point agents: these cases check Algorithms 1–2 and eq. (26) exactly
  // (a follower applies the leader's previous command, a waiting one stands
  // still). The body separation of flocksim mode (docs/method-b.md §11) adds
  // its correction on top; its cases use separation_params().
  p.separation = false;
  p.leader_lockstep = false;
  return p;
}

LeaderFlockingParams separation_params() {
  LeaderFlockingParams p = paper_params();
  p.separation = true;
  p.leader_lockstep = true;
  return p;
}

Vec3 random_vec(Rng& rng, double half) { return {rng.uniform(-half, half), rng.uniform(-half, half), rng.uniform(-half, half)}; }

// ---------------------------------------------------------------------------
// circling_direction (docs/method-b.md §B.6 item 2)

void expect_unit_finite(const Vec3& v) {
  ASSERT_TRUE(is_finite(v));
  EXPECT_NEAR(v.norm(), 1.0, 1e-12);
}

TEST(CirclingDirection, RandomInputsSatisfyThePlaneAndOrientationConditions) {
  Rng rng(7);
  for (int trial = 0; trial < 5000; ++trial) {
    const Vec3 r_n = random_vec(rng, 40.0);
    const Vec3 d = random_vec(rng, 300.0);
    const Vec3 n(d.y(), -d.x(), 0.0);
    const Vec3 rc = circling_direction(r_n, d);
    expect_unit_finite(rc);
    EXPECT_NEAR(rc.dot(n) / n.norm(), 0.0, 1e-9) << "r_C must lie in the vertical plane through u_N and D";
    EXPECT_NEAR(rc.dot(r_n) / r_n.norm(), 0.0, 1e-9) << "r_C must be perpendicular to r_N";
    EXPECT_LT(n.dot(rc.cross(r_n)), 0.0) << "counter-clockwise choice N·(r_C × r_N) < 0";
    // The division-free form of docs/method-b.md §B.6 (r_N[3]d₁, r_N[3]d₂, −(d₁r_N[1] + d₂r_N[2])).
    const Vec3 spec(r_n.z() * d.x(), r_n.z() * d.y(), -(d.x() * r_n.x() + d.y() * r_n.y()));
    EXPECT_NEAR(std::abs(rc.dot(spec.normalized())), 1.0, 1e-9);
  }
}

TEST(CirclingDirection, HeadOnObstacleTurnsWithinThePlane) {
  // Goal along +x, obstacle dead ahead: r_N = −x. N = (0, −1, 0) and
  // N × r_N = (0, 0, −1): the leader dives under the obstacle.
  const Vec3 rc = circling_direction(Vec3(-20, 0, 0), Vec3(100, 0, 0));
  EXPECT_NEAR((rc - Vec3(0, 0, -1)).norm(), 0.0, 1e-12);
}

TEST(CirclingDirection, DegenerateCasesAreFiniteAndUnit) {
  Rng rng(11);
  // (a) goal straight above / below / at the leader: the plane through r_N's
  // horizontal part is used, so r_C is still ⟂ r_N and in that plane.
  for (const Vec3& d : {Vec3(0, 0, 150), Vec3(0, 0, -80), Vec3(0, 0, 0), Vec3(1e-14, -1e-14, 50)}) {
    for (int t = 0; t < 200; ++t) {
      const Vec3 r_n = random_vec(rng, 30.0);
      const Vec3 rc = circling_direction(r_n, d);
      expect_unit_finite(rc);
      EXPECT_NEAR(rc.dot(r_n) / r_n.norm(), 0.0, 1e-9);
      const Vec3 n(r_n.y(), -r_n.x(), 0.0);
      EXPECT_NEAR(rc.dot(n) / n.norm(), 0.0, 1e-9);
    }
    // r_N vertical as well: x–z plane.
    const Vec3 rc = circling_direction(Vec3(0, 0, 12), d);
    expect_unit_finite(rc);
    EXPECT_NEAR(rc.z(), 0.0, 1e-12);
  }
  // (b) r_N ∥ N: the obstacle is beside the plane; continue toward the goal.
  {
    const Vec3 d(100, 0, 30);
    const Vec3 rc = circling_direction(Vec3(0, 15, 0), d);
    expect_unit_finite(rc);
    EXPECT_NEAR((rc - d.normalized()).norm(), 0.0, 1e-12);
    expect_unit_finite(circling_direction(Vec3(0, -15, 0), Vec3(50, 0, 0)));
  }
  // (c) r_N = 0: toward the goal, or straight up when the goal is reached too.
  EXPECT_NEAR((circling_direction(Vec3::Zero(), Vec3(0, 30, 40)) - Vec3(0, 0.6, 0.8)).norm(), 0.0, 1e-12);
  expect_unit_finite(circling_direction(Vec3::Zero(), Vec3::Zero()));
  // The paper's special case r_N[3] = 0 (its eq. (15) divides by it): r_C is
  // vertical, and still ⟂ r_N with the counter-clockwise orientation.
  for (int t = 0; t < 500; ++t) {
    Vec3 r_n = random_vec(rng, 30.0);
    r_n.z() = 0.0;
    const Vec3 d = random_vec(rng, 200.0);
    const Vec3 rc = circling_direction(r_n, d);
    expect_unit_finite(rc);
    EXPECT_NEAR(std::abs(rc.z()), 1.0, 1e-9);
    EXPECT_LT(Vec3(d.y(), -d.x(), 0).dot(rc.cross(r_n)), 0.0);
  }
}

// ---------------------------------------------------------------------------
// LeaderGuidance (docs/method-b.md §B.6)

LeaderGuidance::Params guidance_params() {
  LeaderGuidance::Params g;  // S_N = 3, SM = L_R + ε = 21, R_c = 24, η·F_R = 10, sonar 40
  return g;
}

struct Sphere {
  Vec3 centre;
  double radius;
};

// Ideal sonar: the closest boundary point of each sphere within range,
// relative to the robot, nearest first.
std::vector<Vec3> sonar(const Vec3& p, const std::vector<Sphere>& spheres, double range) {
  std::vector<Vec3> echoes;
  for (const Sphere& s : spheres) {
    const Vec3 to_robot = p - s.centre;
    if (to_robot.norm() - s.radius > range) continue;
    echoes.push_back(s.centre + s.radius * to_robot.normalized() - p);
  }
  std::sort(echoes.begin(), echoes.end(), [](const Vec3& a, const Vec3& b) { return a.norm() < b.norm(); });
  return echoes;
}

TEST(LeaderGuidance, SeeksTheGoalAtFullSpeedWithoutObstacles) {
  LeaderGuidance g(guidance_params());
  const Vec3 v = g.update(Vec3(0, 0, 0), Vec3(200, 200, 200), {});
  EXPECT_EQ(g.mode(), LeaderMotion::Seek);
  EXPECT_NEAR((v - 3.0 * Vec3(1, 1, 1).normalized()).norm(), 0.0, 1e-12);
  // Close to the goal the speed is capped at ‖d‖/dt so the leader stops on D.
  const Vec3 v2 = g.update(Vec3(199, 200, 200), Vec3(200, 200, 200), {});
  EXPECT_NEAR((v2 - Vec3(1, 0, 0)).norm(), 0.0, 1e-12);
  EXPECT_NEAR(g.update(Vec3(200, 200, 200), Vec3(200, 200, 200), {}).norm(), 0.0, 1e-15);
}

TEST(LeaderGuidance, EscapesAlongRnWhenTooClose) {
  LeaderGuidance g(guidance_params());
  // Obstacle point 5 m away (< η·F_R = 10) along +y: flee along −y at S_N.
  const Vec3 v = g.update(Vec3(0, 0, 0), Vec3(100, 0, 0), {Vec3(0, 5, 0), Vec3(30, 0, 0)});
  EXPECT_EQ(g.mode(), LeaderMotion::Escape);
  EXPECT_NEAR((v - Vec3(0, -3, 0)).norm(), 0.0, 1e-12);
}

// Drives the guidance in closed loop around spheres and checks the mode
// sequence, the circling geometry, the clearance and arrival.
void fly_around(const std::vector<Sphere>& spheres, const Vec3& goal) {
  const LeaderGuidance::Params gp = guidance_params();
  LeaderGuidance g(gp);
  const double rc = g.circling_threshold();
  ASSERT_DOUBLE_EQ(rc, 24.0);
  Vec3 p(0, 0, 0);
  double previous = kInfinity;
  double min_clearance = kInfinity;
  std::vector<LeaderMotion> sequence;
  bool reached = false;
  for (int k = 0; k < 600 && !reached; ++k) {
    const std::vector<Vec3> echoes = sonar(p, spheres, gp.sonar_range);
    const double dist = echoes.empty() ? kInfinity : echoes.front().norm();
    const LeaderMotion before = g.mode();
    const Vec3 v = g.update(p, goal, echoes);
    ASSERT_TRUE(is_finite(v));
    EXPECT_LE(v.norm(), gp.max_speed + 1e-12);
    if (sequence.empty() || sequence.back() != g.mode()) sequence.push_back(g.mode());
    EXPECT_NE(g.mode(), LeaderMotion::Escape) << "a sphere must be circled, not escaped from";
    if (g.mode() == LeaderMotion::Circle) {
      if (before == LeaderMotion::Seek) {
        EXPECT_LT(dist, rc);
        EXPECT_GE(previous, rc) << "circling starts at the step k_o of the first drop below R_c";
      }
      const Vec3 r_n = -echoes.front();
      const Vec3 d = goal - p;
      const Vec3 n(d.y(), -d.x(), 0.0);
      EXPECT_NEAR(v.norm(), gp.circling_speed, 1e-9);
      EXPECT_NEAR(v.dot(r_n) / (v.norm() * r_n.norm()), 0.0, 1e-9) << "circling is perpendicular to r_N";
      EXPECT_NEAR(v.dot(n) / (v.norm() * n.norm()), 0.0, 1e-9) << "circling stays in the vertical plane";
    }
    if (g.mode() == LeaderMotion::Seek && dist >= rc) {
      EXPECT_NEAR((v - std::min(gp.max_speed, (goal - p).norm()) * (goal - p).normalized()).norm(), 0.0, 1e-9);
    }
    previous = dist;
    p += gp.dt * v;
    for (const Sphere& s : spheres) min_clearance = std::min(min_clearance, (p - s.centre).norm() - s.radius);
    reached = (goal - p).norm() <= gp.max_speed * gp.dt;
  }
  EXPECT_TRUE(reached) << "leader ended at " << p.transpose();
  EXPECT_GE(min_clearance, gp.escape_radius) << "the leader keeps at least η·F_R from the obstacle";
  ASSERT_GE(sequence.size(), 3u);
  EXPECT_EQ(sequence[0], LeaderMotion::Seek);
  EXPECT_EQ(sequence[1], LeaderMotion::Circle);
  EXPECT_EQ(sequence.back(), LeaderMotion::Seek);
}

TEST(LeaderGuidance, CirclesASphereStraightAheadAndReachesTheGoal) {
  fly_around({{Vec3(100, 100, 100), 30.0}}, Vec3(200, 200, 200));
}

TEST(LeaderGuidance, CirclesAnOffCentreSphere) {
  // Closest point off the vertical plane: r_N has a component along N.
  fly_around({{Vec3(95, 105, 98), 25.0}}, Vec3(200, 200, 200));
}

TEST(LeaderGuidance, CirclesOnAHorizontalRoute) {
  fly_around({{Vec3(120, 0, 4), 35.0}}, Vec3(250, 0, 0));
}

// ---------------------------------------------------------------------------
// Circling plane (CirclingPlane, docs/method-b.md): goals in an obstacle's
// vertical shadow. A generated family of layouts flown by the guidance alone
// in closed loop against the real World and sonar (sense_sonar).

struct Layout {
  std::string kind;  // "above", "below", "beside", "start-above", "start-below"
  ::flocksim::World world;
  Vec3 start, goal;
  double sigma;
};

std::vector<Layout> shadow_family() {
  std::vector<Layout> family;
  Rng rng(2023);
  const double radii[] = {15.0, 25.0, 40.0};
  const char* kinds[] = {"above", "below", "beside", "start-above", "start-below"};
  for (const char* kind_c : kinds) {
    const std::string kind = kind_c;
    for (double r : radii)
      for (int box = 0; box < 2; ++box)
        for (double sigma : {0.0, 0.5}) {
          const Vec3 centre(rng.uniform(60, 140), rng.uniform(60, 140), rng.uniform(-40, 40));
          Vec3 u = Vec3::UnitZ();  // from the obstacle centre to the goal
          if (kind == "below" || kind == "start-below") u = -Vec3::UnitZ();
          if (kind == "beside") {
            const double a = rng.uniform(0, 2 * std::numbers::pi);
            u = Vec3(std::cos(a), std::sin(a), 0.0);
          }
          const Vec3 goal = centre + (r + rng.uniform(30, 50)) * u;
          Vec3 start;
          if (kind.starts_with("start")) {
            // Goal straight above/below the start (d₁ = d₂ = 0), the obstacle
            // on the line, exactly centred or a few metres off it.
            const Vec3 off = box ? Vec3::Zero() : Vec3(rng.uniform(-3, 3), rng.uniform(-3, 3), 0.0);
            start = centre - (r + rng.uniform(40, 80)) * u + off;
          } else {
            // The start on the far side, the line to the goal through the
            // obstacle, tilted up to 40° from the axis centre–goal.
            const double tilt = rng.uniform(0.0, 40.0) * std::numbers::pi / 180.0, az = rng.uniform(0, 2 * std::numbers::pi);
            Vec3 side = u.cross(Vec3::UnitX());
            if (side.norm() < 0.5) side = u.cross(Vec3::UnitY());
            side.normalize();
            const Vec3 side2 = u.cross(side);
            const Vec3 w = std::cos(tilt) * u + std::sin(tilt) * (std::cos(az) * side + std::sin(az) * side2);
            start = centre - (r + rng.uniform(40, 80)) * w;
          }
          std::vector<::flocksim::Sphere> spheres;
          std::vector<::flocksim::Box> boxes;
          if (box) boxes.push_back({centre - Vec3::Constant(r), centre + Vec3::Constant(r)});
          else spheres.push_back({centre, r});
          family.push_back({kind, ::flocksim::World(spheres, boxes), start, goal, sigma});
        }
  }
  return family;
}

struct FlightResult {
  bool reached = false;
  bool collided = false;
  int steps = 0;
};

FlightResult fly(const Layout& l, LeaderGuidance::Params gp, std::uint64_t seed, int max_steps = 800) {
  LeaderGuidance g(gp);
  Rng rng(seed);
  Vec3 p = l.start;
  std::vector<Vec3> echoes;
  FlightResult out;
  for (int k = 0; k < max_steps; ++k) {
    sense_sonar(p, gp.sonar_range, l.world, echoes);
    const Vec3 v = g.update(p, l.goal, echoes);
    EXPECT_TRUE(is_finite(v));
    p += gp.dt * v;
    if (l.sigma > 0.0) p += l.sigma * Vec3(rng.normal(), rng.normal(), rng.normal());
    out.steps = k + 1;
    if (l.world.clearance(p) <= 0.5) out.collided = true;
    if ((p - l.goal).norm() <= gp.max_speed * gp.dt) {
      out.reached = true;
      break;
    }
  }
  return out;
}

struct FamilyRates {
  int runs = 0, reached = 0, collided = 0;
  std::map<std::string, std::pair<int, int>> by_kind;  // reached, runs
};

FamilyRates fly_family(CirclingPlane plane, ClearLineTest line) {
  LeaderGuidance::Params gp = guidance_params();
  gp.circling_plane = plane;
  gp.clear_line = line;
  FamilyRates rates;
  std::uint64_t seed = 1;
  for (const Layout& l : shadow_family()) {
    const FlightResult r = fly(l, gp, seed++);
    ++rates.runs;
    rates.reached += r.reached && !r.collided;
    rates.collided += r.collided;
    auto& [ok, n] = rates.by_kind[l.kind];
    ok += r.reached && !r.collided;
    ++n;
  }
  return rates;
}

std::string describe(const FamilyRates& r) {
  std::string s = std::to_string(r.reached) + "/" + std::to_string(r.runs) + " reached (";
  for (const auto& [kind, c] : r.by_kind) s += kind + " " + std::to_string(c.first) + "/" + std::to_string(c.second) + ", ";
  return s + std::to_string(r.collided) + " collided)";
}

TEST(CirclingPlane, FixedPlaneReachesGoalsInAndOutOfAnObstaclesShadow) {
  ASSERT_EQ(shadow_family().size(), 60u);
  for (ClearLineTest line : {ClearLineTest::EchoPoints, ClearLineTest::TangentPlanes}) {
    const FamilyRates fixed = fly_family(CirclingPlane::Fixed, line);
    std::printf("[ family   ] fixed plane, %s clear line: %s\n",
                line == ClearLineTest::EchoPoints ? "echo-point" : "tangent-plane", describe(fixed).c_str());
    // Deterministic (fixed layouts and seeds): 60/60, as docs/method-b.md reports.
    EXPECT_EQ(fixed.runs, 60);
    EXPECT_EQ(fixed.reached, fixed.runs) << describe(fixed);
    EXPECT_EQ(fixed.collided, 0);
  }
}

TEST(CirclingPlane, PaperPlaneLivelocksInTheShadow) {
  const FamilyRates paper = fly_family(CirclingPlane::Paper, ClearLineTest::EchoPoints);
  std::printf("[ family   ] paper plane: %s\n", describe(paper).c_str());
  // Kim's rule as printed: with D straight above or below the obstacle the
  // normal of eq. (11) flips at every crossing of the vertical through D.
  const auto [above_ok, above_n] = paper.by_kind.at("above");
  const auto [below_ok, below_n] = paper.by_kind.at("below");
  EXPECT_LE(above_ok + below_ok, (above_n + below_n) / 2) << describe(paper);
  EXPECT_EQ(paper.by_kind.at("beside").first, paper.by_kind.at("beside").second) << "off the shadow the paper's rule works";
  // Deterministic: exactly the rates of docs/method-b.md (36/60, every failure a livelock layout).
  EXPECT_EQ(paper.reached, 36) << describe(paper);
  EXPECT_EQ(paper.runs, 60);
  EXPECT_EQ(above_ok, 0);
  EXPECT_EQ(below_ok, 12);
  EXPECT_EQ(paper.by_kind.at("start-above").first, 0);
  EXPECT_EQ(paper.by_kind.at("start-below").first, 12);
  EXPECT_EQ(paper.collided, 0);
}

TEST(CirclingPlane, FixedNormalFallsBackForAVerticalGoal) {
  // Ordinary goal: eq. (11)'s normal.
  EXPECT_NEAR((fixed_circling_normal(Vec3(-20, 0, 0), Vec3(100, 0, 30), Vec3::Zero()) - Vec3(0, -1, 0)).norm(), 0.0, 1e-12);
  // Goal 1° off vertical: the plane through r_N's horizontal part instead.
  const Vec3 d(0.0, 100.0 * std::tan(std::numbers::pi / 180.0), 100.0);
  EXPECT_NEAR((fixed_circling_normal(Vec3(0, 0, -5) + Vec3(10, 0, 0), d, Vec3::Zero()) - Vec3(0, -1, 0)).norm(), 0.0, 1e-12);
  // r_N vertical too: the last horizontal motion, then the x–z plane.
  EXPECT_NEAR((fixed_circling_normal(Vec3(0, 0, -20), Vec3(0, 0, 100), Vec3(0, 3, 0)) - Vec3(1, 0, 0)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((fixed_circling_normal(Vec3(0, 0, -20), Vec3(0, 0, 100), Vec3(0, 0, 3)) - Vec3(0, -1, 0)).norm(), 0.0, 1e-12);
  // The paper's circling_direction is the in-plane rule with eq. (11)'s normal.
  Rng rng(7);
  for (int i = 0; i < 100; ++i) {
    const Vec3 r_n = random_vec(rng, 30), d = random_vec(rng, 200);
    EXPECT_EQ(circling_direction(r_n, d), circling_direction_in_plane(r_n, Vec3(d.y(), -d.x(), 0.0), d));
  }
}

TEST(CirclingPlane, HeldPlaneKeepsTheSenseOfCirclingUnderTheGoal) {
  // Leader under a sphere whose top shadows D: with the plane held, r_C does
  // not reverse when the leader crosses the vertical through D.
  LeaderGuidance::Params gp = guidance_params();
  gp.circling_plane = CirclingPlane::Fixed;
  LeaderGuidance g(gp);
  const Vec3 centre(0, 0, 0), goal(0, 0, 80);
  const double radius = 30;
  auto echo = [&](const Vec3& p) { return std::vector<Vec3>{centre + radius * (p - centre).normalized() - p}; };
  const Vec3 v1 = g.update(Vec3(-2, 0, -52), goal, echo(Vec3(-2, 0, -52)));  // first step below R_c: circling starts
  ASSERT_EQ(g.mode(), LeaderMotion::Circle);
  const Vec3 v2 = g.update(Vec3(2, 0, -52), goal, echo(Vec3(2, 0, -52)));  // across the vertical through D
  ASSERT_EQ(g.mode(), LeaderMotion::Circle);
  EXPECT_GT(v1.dot(v2), 0.0) << "the held plane keeps the direction";
  LeaderGuidance paper(guidance_params());
  const Vec3 w1 = paper.update(Vec3(-2, 0, -52), goal, echo(Vec3(-2, 0, -52)));
  const Vec3 w2 = paper.update(Vec3(2, 0, -52), goal, echo(Vec3(2, 0, -52)));
  EXPECT_LT(w1.dot(w2), 0.0) << "eq. (11)'s plane flips: the paper's rule reverses";
}

// ---------------------------------------------------------------------------
// Clear-line test (docs/method-b.md §B.6 item 3, ClearLineTest)

TEST(ClearLine, TangentPlanesSeeTheFaceTheEchoPointMisses) {
  // Leader 25 m above a wide flat box top (closest point straight below); the
  // goal lies beyond, 75° off the downward normal. Within the 40 m sonar clip
  // the segment comes to 25 − 40·cos 75° ≈ 14.6 m of the face (< R_c = 24),
  // but the echo point is 25·sin 75° ≈ 24.1 m from it.
  const ::flocksim::World world({}, {{Vec3(-500, -500, -100), Vec3(500, 500, 0)}});
  const Vec3 p(0, 0, 25);
  const double a = 75.0 * std::numbers::pi / 180.0;
  const Vec3 goal = p + 200.0 * Vec3(std::sin(a), 0.0, -std::cos(a));
  std::vector<Vec3> echoes;
  sense_sonar(p, 40.0, world, echoes);
  ASSERT_EQ(echoes.size(), 1u);
  // Ground truth along the clipped segment.
  double closest = kInfinity;
  for (double t = 0; t <= 40.0; t += 0.1) closest = std::min(closest, world.clearance(p + t * (goal - p).normalized()));
  EXPECT_LT(closest, 24.0);

  LeaderGuidance::Params gp = guidance_params();
  EXPECT_TRUE(LeaderGuidance(gp).line_to_goal_clear(p, goal, echoes)) << "echo points: the paper as implemented";
  gp.clear_line = ClearLineTest::TangentPlanes;
  EXPECT_FALSE(LeaderGuidance(gp).line_to_goal_clear(p, goal, echoes));
  // Heading away from (or along) the face is clear for both, and anything
  // within R_c is never clear.
  const Vec3 away = p + 200.0 * Vec3(1, 0, 0.01);
  EXPECT_TRUE(LeaderGuidance(gp).line_to_goal_clear(p, away, echoes));
  EXPECT_FALSE(LeaderGuidance(gp).line_to_goal_clear(Vec3(0, 0, 20), away, {Vec3(0, 0, -20)}));
}

TEST(ClearLine, TangentPlanesAreConservativeOnAFamilyOfSpheresAndBoxes) {
  // Whenever the tangent-plane test says clear, the true obstacles are
  // farther than R_c from the clipped segment (obstacles are convex).
  LeaderGuidance::Params gp = guidance_params();
  gp.clear_line = ClearLineTest::TangentPlanes;
  const LeaderGuidance g(gp);
  Rng rng(99);
  int clear = 0;
  for (int i = 0; i < 400; ++i) {
    const Vec3 c = random_vec(rng, 30);
    const double r = rng.uniform(5, 30);
    const ::flocksim::World world = i % 2 ? ::flocksim::World({{c, r}}, {})
                                          : ::flocksim::World({}, {{c - Vec3::Constant(r), c + Vec3::Constant(r)}});
    const Vec3 p = c + (r + rng.uniform(20, 39)) * random_vec(rng, 1).normalized();  // within sonar range
    const Vec3 goal = p + rng.uniform(10, 200) * random_vec(rng, 1).normalized();
    std::vector<Vec3> echoes;
    sense_sonar(p, gp.sonar_range, world, echoes);
    if (!g.line_to_goal_clear(p, goal, echoes)) continue;
    ++clear;
    const double len = std::min((goal - p).norm(), gp.sonar_range);
    for (double t = 0; t <= len; t += 0.25)
      ASSERT_GT(world.clearance(p + t * (goal - p).normalized()), g.circling_threshold() - 1e-9) << "case " << i;
  }
  EXPECT_GT(clear, 40);  // the test is not vacuous
}

// ---------------------------------------------------------------------------
// Velocity matching (eq. (26))

TEST(VelocityMatching, FollowerAppliesTheLeadersPreviousCommand) {
  const LeaderFlockingParams p = paper_params();
  // Everyone within η·F_R of the leader: no gathering, pure flocking.
  KimHarness h(p, {Vec3(3, 0, 0), Vec3(0, -4, 1), Vec3(-2, 2, -3), Vec3(0, 0, 0)}, Vec3(300, 0, 0));
  h.integrate = true;
  std::vector<std::vector<Vec3>> history;
  for (int k = 0; k < 30; ++k) {
    h.round();
    history.push_back(h.commands());
    ASSERT_FALSE(h.leader().gathering());
  }
  const int leader = h.leader_id();
  EXPECT_NEAR(history[0][0].norm(), 0.0, 1e-15) << "nothing received before the first command";
  for (int k = 1; k < 30; ++k) {
    for (int i = 0; i < leader; ++i) {
      EXPECT_EQ(h.follower(i).mode(), FollowerMode::Flocking);
      EXPECT_NEAR((history[static_cast<std::size_t>(k)][static_cast<std::size_t>(i)] -
                   history[static_cast<std::size_t>(k - 1)][static_cast<std::size_t>(leader)])
                      .norm(),
                  0.0, 1e-15)
          << "step " << k << " follower " << i;
    }
  }
  EXPECT_GT(history.back()[static_cast<std::size_t>(leader)].norm(), 2.9);
}

TEST(VelocityMatching, FollowerStopsAfterTheCommandTimeout) {
  LeaderFlockingParams p = paper_params();
  p.command_timeout_steps = 3;
  RobotSpec spec;
  spec.id = 0;
  KimFollower f(p, spec, 1, 1.0);
  const Vec3 leader_velocity(1.0, -2.0, 0.5);
  std::vector<Message> inbox(1);
  inbox[0].sender = 1;
  auto observe = [&](int step, bool with_command) {
    Observation obs;
    obs.self = 0;
    obs.step = step;
    obs.time = step;
    obs.neighbours.push_back({1, Vec3(2, 0, 0), 2.0});
    inbox[0].payload = LeaderCommandMsg{step - 1, leader_velocity, false, 0};
    if (with_command) obs.inbox = inbox;
    return obs;
  };
  for (int k = 1; k <= 5; ++k) EXPECT_EQ(f.decide(observe(k, true)).command.velocity, leader_velocity);
  // Last command issued at step 4. It is kept while k − 4 ≤ timeout + 1.
  for (int k = 6; k <= 8; ++k) EXPECT_EQ(f.decide(observe(k, false)).command.velocity, leader_velocity) << k;
  for (int k = 9; k <= 12; ++k) EXPECT_EQ(f.decide(observe(k, false)).command.velocity, Vec3::Zero()) << k;
  // A fresh command revives it.
  EXPECT_EQ(f.decide(observe(13, true)).command.velocity, leader_velocity);
}

TEST(VelocityMatching, EveryNewCommandIsRelayedOnce) {
  RobotSpec spec;
  spec.id = 0;
  KimFollower f(paper_params(), spec, 2, 1.0);
  std::vector<Message> inbox(3);
  inbox[0].sender = 2;
  inbox[0].payload = LeaderCommandMsg{7, Vec3(1, 0, 0), false, 0};
  inbox[1].sender = 1;
  inbox[1].payload = LeaderCommandMsg{6, Vec3(0, 1, 0), false, 0};  // older relayed copy: ignored
  inbox[2].sender = 1;
  inbox[2].payload = LeaderCommandMsg{7, Vec3(1, 0, 0), false, 0};  // duplicate: ignored
  Observation obs;
  obs.self = 0;
  obs.step = 8;
  obs.inbox = inbox;
  const Decision d = f.decide(obs);
  EXPECT_EQ(d.command.velocity, Vec3(1, 0, 0));
  ASSERT_EQ(d.outbox.size(), 1u);
  const auto* relayed = d.outbox[0].payload.get_if<LeaderCommandMsg>();
  ASSERT_NE(relayed, nullptr);
  EXPECT_EQ(relayed->seq, 7);
  EXPECT_EQ(d.outbox[0].receiver, kBroadcast);
}

// ---------------------------------------------------------------------------
// Algorithm 1 by messages == BFS

using Adjacency = std::vector<std::vector<int>>;

Adjacency neighbour_graph(const std::vector<Vec3>& pos, double range) {
  Adjacency adj(pos.size());
  for (std::size_t i = 0; i < pos.size(); ++i)
    for (std::size_t j = 0; j < pos.size(); ++j)
      if (i != j && (pos[i] - pos[j]).norm() < range) adj[i].push_back(static_cast<int>(j));
  return adj;
}

std::vector<int> bfs_hops(const Adjacency& adj, int root) {
  std::vector<int> hops(adj.size(), -1);
  std::deque<int> queue{root};
  hops[static_cast<std::size_t>(root)] = 0;
  while (!queue.empty()) {
    const int u = queue.front();
    queue.pop_front();
    for (int v : adj[static_cast<std::size_t>(u)])
      if (hops[static_cast<std::size_t>(v)] < 0) {
        hops[static_cast<std::size_t>(v)] = hops[static_cast<std::size_t>(u)] + 1;
        queue.push_back(v);
      }
  }
  return hops;
}

// True descendant sets from parent pointers (parent[leader] = −1).
std::vector<std::set<int>> descendants_from_parents(const std::vector<int>& parent) {
  std::vector<std::set<int>> out(parent.size());
  for (std::size_t v = 0; v < parent.size(); ++v)
    for (int a = parent[v], guard = 0; a >= 0 && guard <= static_cast<int>(parent.size());
         a = parent[static_cast<std::size_t>(a)], ++guard)
      out[static_cast<std::size_t>(a)].insert(static_cast<int>(v));
  return out;
}

TEST(DistributedBfs, MessagesReproduceBfsHopsParentsAndDescendants) {
  const LeaderFlockingParams p = paper_params();
  Rng rng(2023);
  int accepted = 0;
  int max_depth = 0;
  for (int attempt = 0; accepted < 320 && attempt < 100000; ++attempt) {
    const int n = 3 + static_cast<int>(rng.uniform() * 28.0);  // 3..30
    const double half = rng.uniform(6.0, 6.0 + 2.0 * std::cbrt(static_cast<double>(n)) * 4.0);
    std::vector<Vec3> pos;
    for (int i = 0; i < n; ++i) pos.push_back(random_vec(rng, half));
    const Adjacency adj = neighbour_graph(pos, p.follower_range);
    const int leader = n - 1;
    const std::vector<int> hops = bfs_hops(adj, leader);
    if (std::count(hops.begin(), hops.end(), -1) > 0) continue;  // initialNetworkAssumption
    if (*std::max_element(hops.begin(), hops.end()) < 2) continue;  // eq. (3) must trigger
    ++accepted;
    max_depth = std::max(max_depth, *std::max_element(hops.begin(), hops.end()));

    KimHarness h(p, pos, Vec3(500, 500, 500));  // positions frozen: integrate = false
    int rounds = 0;
    while (!h.leader().tree_ready() && rounds < 4 * n + 20) {
      h.round();
      ++rounds;
      ASSERT_TRUE(h.leader().gathering());
      ASSERT_EQ(h.leader().epoch(), 1);
    }
    ASSERT_TRUE(h.leader().tree_ready()) << "n = " << n;
    ASSERT_EQ(static_cast<int>(h.leader().descendants().size()), n - 1)
        << "the tree must be complete, not released by the timeout";

    std::vector<int> parent(static_cast<std::size_t>(n), -1);
    for (int i = 0; i < leader; ++i) {
      const KimFollower& f = h.follower(i);
      EXPECT_EQ(f.epoch(), 1);
      ASSERT_EQ(f.hops(), hops[static_cast<std::size_t>(i)]) << "follower " << i << " of " << n;
      const int par = f.parent();
      ASSERT_GE(par, 0);
      EXPECT_LT((pos[static_cast<std::size_t>(par)] - pos[static_cast<std::size_t>(i)]).norm(), p.follower_range)
          << "the parent is a G-neighbour";
      EXPECT_EQ(hops[static_cast<std::size_t>(par)], f.hops() - 1);
      parent[static_cast<std::size_t>(i)] = par;
    }
    const std::vector<std::set<int>> truth = descendants_from_parents(parent);
    for (int i = 0; i < leader; ++i) {
      const std::vector<int> got = h.follower(i).descendants();
      EXPECT_EQ(std::set<int>(got.begin(), got.end()), truth[static_cast<std::size_t>(i)]) << "follower " << i;
      std::set<int> kids;
      for (int j = 0; j < leader; ++j)
        if (parent[static_cast<std::size_t>(j)] == i) kids.insert(j);
      const std::vector<int> children = h.follower(i).children();
      EXPECT_EQ(std::set<int>(children.begin(), children.end()), kids);
    }
    EXPECT_EQ(h.leader().descendants(), truth[static_cast<std::size_t>(leader)]);
  }
  EXPECT_GE(accepted, 300);
  EXPECT_GE(max_depth, 4) << "the sample must contain deep trees";
}

// ---------------------------------------------------------------------------
// Algorithm 2 (gathering) invariants

struct GatheringOutcome {
  bool ended = false;
  int rounds = 0;
  int end_epoch = 0;  ///< leader epoch when eq. (2) ended the gathering (1 = no rebuild)
};

// Runs until the leader ends a gathering, checking at every round that no
// non-leaf follower moves before all its descendants have met it; then checks
// eq. (2) on the snapshot the leader ended it on, and that everyone is back to
// velocity matching a round later.
//
// With separation (flocksim mode, docs/method-b.md §11) a waiting follower may
// still make room: its command is then only the separation correction, which
// acts on a robot closer than d_s + max_change·dt and moves away from it. It
// never travels: the descendants heading for it track its sensed position, so
// Algorithm 2's meetings still happen. The harness senses no velocities, so
// "closer" is the snapshot's distance, and a command with no such robot near,
// or one that approaches every robot near, is a move Algorithm 2 forbids.
GatheringOutcome run_gathering(KimHarness& h, const LeaderFlockingParams& p, int max_rounds,
                               bool lossless = true) {
  GatheringOutcome out;
  const int leader = h.leader_id();
  const double reach = (p.separation_distance > 0.0 ? p.separation_distance : 0.5 * p.follower_range) +
                       p.separation_max_change * h.dt();
  bool was_gathering = false;
  for (int k = 0; k < max_rounds; ++k) {
    const std::vector<Vec3> snapshot = h.positions();
    h.round();
    ++out.rounds;
    for (int i = 0; i < leader; ++i) {
      const KimFollower& f = h.follower(i);
      if (f.mode() == FollowerMode::Flocking) continue;
      const std::vector<int> desc = f.descendants();
      const bool all_met = std::includes(f.met().begin(), f.met().end(), desc.begin(), desc.end());
      if (!all_met) {
        const Vec3& command = h.commands()[static_cast<std::size_t>(i)];
        if (!p.separation) {
          EXPECT_EQ(command, Vec3::Zero())
              << "round " << k << ": follower " << i << " moves before all its descendants met it";
          continue;
        }
        bool making_room = command == Vec3::Zero();
        for (int j = 0; j < h.size() && !making_room; ++j) {
          const Vec3 rel = snapshot[static_cast<std::size_t>(j)] - snapshot[static_cast<std::size_t>(i)];
          making_room = j != i && rel.norm() < reach && command.dot(rel) < 0.0;
        }
        EXPECT_TRUE(making_room) << "round " << k << ": follower " << i
                                 << " moves before all its descendants met it, and not to make room: " << command.transpose();
      }
    }
    if (h.leader().gathering()) was_gathering = true;
    if (was_gathering && !h.leader().gathering()) {
      const Vec3& lp = snapshot[static_cast<std::size_t>(leader)];
      for (int i = 0; i < leader; ++i)
        EXPECT_LT((snapshot[static_cast<std::size_t>(i)] - lp).norm(), p.eta * p.follower_range) << "eq. (2), " << i;
      out.end_epoch = h.leader().epoch();
      h.round();
      if (lossless) {
        for (int i = 0; i < leader; ++i) EXPECT_EQ(h.follower(i).mode(), FollowerMode::Flocking) << i;
      }
      out.ended = true;
      return out;
    }
  }
  return out;
}

std::vector<Vec3> chain_deployment() {
  // Leader (id 5) at the origin; a chain along x and two side branches.
  //   L — 0 — 1 — 2 — 3,  0 — 4 (off axis)
  return {Vec3(7, 0, 0), Vec3(14, 1, 0), Vec3(21, 0, 1), Vec3(28, -1, 0), Vec3(9, 7, 0), Vec3(0, 0, 0)};
}

// The chain's gathering toward a goal 300 m along x, integrated; σ > 0 adds
// position noise from `seed`.
GatheringOutcome gather_chain(const LeaderFlockingParams& p, int max_rounds, double noise_sigma = 0.0,
                              std::uint64_t seed = 0) {
  KimHarness h(p, chain_deployment(), Vec3(300, 0, 0));
  h.integrate = true;
  if (noise_sigma > 0.0) {
    h.noise_sigma = noise_sigma;
    h.seed(seed);
  }
  return run_gathering(h, p, max_rounds);
}

TEST(Gathering, ChainGathersWithoutMovingNonLeavesEarly) {
  const GatheringOutcome g = gather_chain(paper_params(), 300);
  EXPECT_TRUE(g.ended);
  EXPECT_EQ(g.end_epoch, 1) << "no rebuild in a static, noise-free world";
}

// With the bodies kept apart (flocksim mode): a waiting follower only makes room (run_gathering).
TEST(Gathering, ChainGathersWithSeparationWaitingFollowersOnlyMakeRoom) {
  const LeaderFlockingParams p = separation_params();
  const GatheringOutcome g = gather_chain(p, 300);
  EXPECT_TRUE(g.ended);
  EXPECT_EQ(g.end_epoch, 1);
  for (std::uint64_t seed = 1; seed <= 10; ++seed)
    EXPECT_TRUE(gather_chain(p, 400, 0.1, seed).ended) << "seed " << seed;
}

TEST(Gathering, ChainGathersUnderSmallNoise) {
  for (std::uint64_t seed = 1; seed <= 10; ++seed)
    EXPECT_TRUE(gather_chain(paper_params(), 400, 0.1, seed).ended) << "seed " << seed;
}

TEST(Gathering, RandomDeploymentsGather) {
  const LeaderFlockingParams p = paper_params();
  Rng rng(99);
  int runs = 0;
  for (int attempt = 0; runs < 60 && attempt < 20000; ++attempt) {
    const int n = 3 + static_cast<int>(rng.uniform() * 13.0);
    std::vector<Vec3> pos;
    for (int i = 0; i < n; ++i) pos.push_back(random_vec(rng, 14.0));
    const std::vector<int> hops = bfs_hops(neighbour_graph(pos, p.follower_range), n - 1);
    if (std::count(hops.begin(), hops.end(), -1) > 0) continue;
    if (*std::max_element(hops.begin(), hops.end()) < 2) continue;
    ++runs;
    KimHarness h(p, pos, Vec3(400, 0, 0));
    h.integrate = true;
    const GatheringOutcome g = run_gathering(h, p, 400);
    EXPECT_TRUE(g.ended) << "run " << runs << ", n = " << n;
    EXPECT_EQ(g.end_epoch, 1) << "no rebuild in a static, noise-free world";
  }
  EXPECT_EQ(runs, 60);
}

TEST(Gathering, TighterEndRadiusIsHonoured) {
  LeaderFlockingParams p = paper_params();
  p.gather_end_factor = 0.5;
  KimHarness h(p, chain_deployment(), Vec3(300, 0, 0));
  h.integrate = true;
  bool was_gathering = false;
  for (int k = 0; k < 300; ++k) {
    const std::vector<Vec3> snapshot = h.positions();
    h.round();
    if (h.leader().gathering()) was_gathering = true;
    if (was_gathering && !h.leader().gathering()) {
      for (int i = 0; i < h.leader_id(); ++i)
        EXPECT_LT((snapshot[static_cast<std::size_t>(i)] - snapshot.back()).norm(), 5.0 + 1e-9);
      return;
    }
  }
  FAIL() << "gathering did not end";
}

TEST(Gathering, LeaderStopsWhileGatheringAndReportsStatus) {
  const LeaderFlockingParams p = paper_params();
  KimHarness h(p, chain_deployment(), Vec3(300, 0, 0));
  h.round();
  ASSERT_TRUE(h.leader().gathering());
  EXPECT_EQ(h.commands().back(), Vec3::Zero());
  double st[5];
  h.leader().status(st);
  EXPECT_EQ(st[0], 1.0);
  EXPECT_EQ(st[1], 3.0);
  EXPECT_EQ(st[2], 0.0);
  EXPECT_EQ(st[3], -1.0);
  EXPECT_EQ(st[4], 1.0);
  for (int k = 0; k < 5; ++k) h.round();
  h.follower(3).status(st);  // depth 4 on the chain
  EXPECT_EQ(st[0], 1.0);
  EXPECT_EQ(st[2], 4.0);
  EXPECT_EQ(st[3], 2.0);
  EXPECT_EQ(st[4], 1.0);
}

TEST(Gathering, CompletesUnderMessageLoss) {
  const LeaderFlockingParams p = paper_params();
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    KimHarness h(p, chain_deployment(), Vec3(300, 0, 0));
    h.integrate = true;
    h.loss_probability = 0.2;
    h.seed(seed);
    EXPECT_TRUE(run_gathering(h, p, 1500, /*lossless=*/false).ended) << "seed " << seed;
  }
}

// ---------------------------------------------------------------------------
// Tree rebuild (Algorithm 2 line 10)

TEST(TreeRebuild, BrokenParentLinkTriggersANewEpochWithCorrectHops) {
  const LeaderFlockingParams p = paper_params();
  // L (3) at the origin, relays A (0) and C (1), B (2) two hops away via either.
  KimHarness h(p, {Vec3(8, 0, 0), Vec3(0, 8, 0), Vec3(8, 8, 0), Vec3(0, 0, 0)}, Vec3(300, 0, 0));
  for (int k = 0; k < 30 && !(h.leader().tree_ready() && h.follower(2).mode() == FollowerMode::Travelling); ++k)
    h.round();
  ASSERT_TRUE(h.leader().tree_ready());
  ASSERT_EQ(h.leader().epoch(), 1);
  ASSERT_EQ(h.follower(2).mode(), FollowerMode::Travelling) << "the leaf B travels toward its parent";
  ASSERT_EQ(h.follower(2).hops(), 2);
  const int relay = h.follower(2).parent();
  ASSERT_TRUE(relay == 0 || relay == 1);
  const int other = 1 - relay;
  EXPECT_EQ(h.follower(relay).mode(), FollowerMode::Waiting) << "the relay waits for its descendant B";

  // The relay is pushed away: still the leader's neighbour, no longer B's.
  h.positions()[static_cast<std::size_t>(relay)] = relay == 0 ? Vec3(-8, 0, 0) : Vec3(0, -8, 0);
  bool request_reached_leader = false;
  for (int k = 0; k < 20 && h.leader().epoch() == 1; ++k) {
    for (const Message& m : h.inboxes()[3])
      if (const auto* r = m.payload.get_if<RebuildRequestMsg>())
        request_reached_leader |= r->epoch == 1 && r->origin == 2;
    h.round();
  }
  EXPECT_TRUE(request_reached_leader) << "B's request is relayed to the leader by the remaining relay";
  ASSERT_EQ(h.leader().epoch(), 2);
  EXPECT_TRUE(h.leader().gathering());

  for (int k = 0; k < 30 && !h.leader().tree_ready(); ++k) h.round();
  ASSERT_TRUE(h.leader().tree_ready());
  EXPECT_EQ(h.leader().descendants(), (std::set<int>{0, 1, 2}));
  EXPECT_EQ(h.follower(2).epoch(), 2);
  EXPECT_EQ(h.follower(2).hops(), 2);
  EXPECT_EQ(h.follower(2).parent(), other);
  EXPECT_EQ(h.follower(relay).hops(), 1);
  EXPECT_EQ(h.follower(relay).parent(), 3);
  EXPECT_EQ(h.follower(other).hops(), 1);
  EXPECT_EQ(h.follower(other).parent(), 3);
  EXPECT_EQ(h.follower(other).descendants(), (std::vector<int>{2}));
  EXPECT_TRUE(h.follower(relay).descendants().empty());
}

TEST(TreeRebuild, LeaderRebuildsWhenGatheringTimesOut) {
  LeaderFlockingParams p = paper_params();
  p.gather_timeout_steps = 15;
  // Follower 1 is silenced: it never announces, so the tree is released by the
  // tree timeout without it, and gathering can never end (it stays away).
  KimHarness h(p, {Vec3(8, 0, 0), Vec3(16, 0, 0), Vec3(0, 0, 0)}, Vec3(300, 0, 0));
  h.muted = {1};
  for (int k = 0; k < 17; ++k) h.round();
  EXPECT_EQ(h.leader().epoch(), 2);
  EXPECT_TRUE(h.leader().gathering());
}

// ---------------------------------------------------------------------------
// Robustness to a changing graph (docs/method-b.md, "Additions")

TEST(Robustness, ParentLostWhileBuildingIsReplacedWithoutLoops) {
  const LeaderFlockingParams p = paper_params();
  // L (3), relays A (0) and C (1), B (2) two hops away via either; A leaves
  // B's range after B adopted it but before the tree is complete.
  KimHarness h(p, {Vec3(8, 0, 0), Vec3(0, 8, 0), Vec3(8, 8, 0), Vec3(0, 0, 0)}, Vec3(300, 0, 0));
  for (int k = 0; k < 3; ++k) h.round();
  ASSERT_FALSE(h.leader().tree_ready());
  ASSERT_EQ(h.follower(2).hops(), 2);
  const int relay = h.follower(2).parent();
  const int other = 1 - relay;
  h.positions()[static_cast<std::size_t>(relay)] = relay == 0 ? Vec3(-8, 0, 0) : Vec3(0, -8, 0);
  for (int k = 0; k < 20 && !h.leader().tree_ready(); ++k) h.round();
  ASSERT_TRUE(h.leader().tree_ready());
  EXPECT_EQ(h.leader().descendants(), (std::set<int>{0, 1, 2})) << "complete, not released by the timeout";
  EXPECT_EQ(h.leader().epoch(), 1) << "repaired inside Algorithm 1, no rebuild needed";
  EXPECT_EQ(h.follower(2).parent(), other);
  EXPECT_EQ(h.follower(2).hops(), 2);
  EXPECT_EQ(h.follower(other).descendants(), (std::vector<int>{2}));
  // The old relay cannot hear B any more; B drops out of its set once B's last
  // heartbeat naming it expires, and nobody asks for a rebuild.
  for (int k = 0; k <= p.announce_expiry_steps; ++k) h.round();
  EXPECT_TRUE(h.follower(relay).descendants().empty());
  EXPECT_NE(h.follower(relay).mode(), FollowerMode::Waiting);
  for (int k = 0; k < 10; ++k) h.round();
  EXPECT_EQ(h.leader().epoch(), 1);
}

TEST(Robustness, CutOffFollowerHeadsBackToWhereItLastSawTheSwarm) {
  const LeaderFlockingParams p = paper_params();
  KimHarness h(p, {Vec3(6, 0, 0), Vec3(-3, 2, 0), Vec3(0, 0, 0)}, Vec3(0, 0, 300));
  h.integrate = true;
  for (int k = 0; k < 5; ++k) h.round();
  ASSERT_FALSE(h.leader().gathering());
  // Follower 0 is swept 6 m away (out of everyone's F_R): eq. (3) fires and
  // it finds itself in Building with nobody in sight.
  const Vec3 before = h.positions()[0] - h.positions()[2];
  h.positions()[0] += Vec3(6, 0, 0);
  bool moved_back = false;
  for (int k = 0; k < 30; ++k) {
    h.round();
    if (h.follower(0).mode() == FollowerMode::Building && h.commands()[0].norm() > 0.0) {
      EXPECT_LT(h.commands()[0].dot(before), 0.0) << "it moves back toward the leader";
      moved_back = true;
    }
    if (moved_back && !h.leader().gathering()) break;
  }
  EXPECT_TRUE(moved_back);
  EXPECT_LT((h.positions()[0] - h.positions()[2]).norm(), p.follower_range);
}

TEST(Robustness, TravellerKeepsGoingWhenItsTargetDisappears) {
  const LeaderFlockingParams p = paper_params();
  // Chain L (2) — A (0) — B (1): B travels to A.
  KimHarness h(p, {Vec3(8, 0, 0), Vec3(16, 0, 0), Vec3(0, 0, 0)}, Vec3(300, 0, 0));
  for (int k = 0; k < 30 && h.follower(1).mode() != FollowerMode::Travelling; ++k) h.round();
  ASSERT_EQ(h.follower(1).mode(), FollowerMode::Travelling);
  h.muted = {0};
  h.positions()[0] = Vec3(8, 40, 0);  // A vanishes from B's sensors
  h.round();
  const Vec3 v = h.commands()[1];
  EXPECT_NEAR((v - Vec3(-3, 0, 0)).norm(), 0.0, 1e-9) << "dead-reckoned toward A's last sensed position";
}

TEST(Robustness, PaperNoiseMonteCarloInFreeSpaceReachesTheGoal) {
  // docs/method-b.md §B.7 settings (σ = 0.5 m per step, followers uniform in ±F_R/2,
  // redrawn until G is connected), no obstacles: every run must bring the
  // whole swarm to D.
  const LeaderFlockingParams p = paper_params();
  const Vec3 goal(200, 200, 200);
  Rng rng(2024);
  for (int n : {3, 5, 10}) {
    for (int run = 0; run < 20; ++run) {
      std::vector<Vec3> pos;
      do {
        pos.clear();
        for (int i = 0; i < n - 1; ++i) pos.push_back(random_vec(rng, p.follower_range / 2));
        pos.push_back(Vec3::Zero());
        const std::vector<int> hops = bfs_hops(neighbour_graph(pos, p.follower_range), n - 1);
        if (std::count(hops.begin(), hops.end(), -1) == 0) break;
      } while (true);
      KimHarness h(p, pos, goal);
      h.integrate = true;
      h.noise_sigma = 0.5;
      h.seed(1000 + static_cast<std::uint64_t>(run));
      int k = 0;
      for (; k < 2000 && (h.positions().back() - goal).norm() > 3.0; ++k) h.round();
      EXPECT_LT(k, 2000) << "n = " << n << ", run " << run;
      // The leader only moves while eq. (3) is quiet, so arriving under way
      // means every follower was a one-hop neighbour on the last step.
      EXPECT_FALSE(h.leader().gathering()) << "n = " << n << ", run " << run;
    }
  }
}

}  // namespace
}  // namespace flocksim

namespace flocksim {
namespace {

// ---------------------------------------------------------------------------
// leader_flocking.mode: paper (Kim as published) vs flocksim (every addition)

LeaderFlockingParams with_mode(LeaderFlockingMode mode) {
  LeaderFlockingParams p;
  apply_leader_flocking_mode(p, mode);
  return p;
}

TEST(Modes, PaperTurnsEveryAdditionOffAndFlocksimTurnsThemOn) {
  const LeaderFlockingParams paper = with_mode(LeaderFlockingMode::Paper);
  EXPECT_EQ(paper.mode, LeaderFlockingMode::Paper);
  EXPECT_FALSE(paper.parent_repair);
  EXPECT_FALSE(paper.dead_reckoning);
  EXPECT_FALSE(paper.leader_from_heartbeats);
  EXPECT_FALSE(paper.adopt_leader);
  EXPECT_FALSE(paper.command_relay);
  EXPECT_FALSE(paper.circle_exit_behind);
  EXPECT_EQ(paper.rebuild_grace_steps, 1);
  EXPECT_FALSE(paper.scaled_timeouts);
  EXPECT_FALSE(paper.cohere_when_leader_silent);
  EXPECT_EQ(paper.circling_plane, CirclingPlane::Paper);
  EXPECT_EQ(paper.clear_line, ClearLineTest::EchoPoints);
  const LeaderFlockingParams fs = with_mode(LeaderFlockingMode::Flocksim);
  EXPECT_EQ(fs.mode, LeaderFlockingMode::Flocksim);
  EXPECT_TRUE(fs.parent_repair && fs.dead_reckoning && fs.leader_from_heartbeats && fs.adopt_leader &&
              fs.command_relay && fs.circle_exit_behind && fs.scaled_timeouts && fs.cohere_when_leader_silent);
  EXPECT_EQ(fs.rebuild_grace_steps, 0);  // max(1, announce_expiry_steps)
  EXPECT_EQ(fs.circling_plane, CirclingPlane::Fixed);
  EXPECT_EQ(fs.clear_line, ClearLineTest::TangentPlanes);
  // The struct's defaults are the flocksim mode.
  const LeaderFlockingParams d;
  EXPECT_EQ(d.mode, LeaderFlockingMode::Flocksim);
  EXPECT_EQ(d.parent_repair, fs.parent_repair);
  EXPECT_EQ(d.scaled_timeouts, fs.scaled_timeouts);
  EXPECT_EQ(d.cohere_when_leader_silent, fs.cohere_when_leader_silent);
  EXPECT_EQ(d.circling_plane, fs.circling_plane);
  EXPECT_EQ(d.clear_line, fs.clear_line);
}

Observation follower_obs(int step, std::vector<NeighbourReading> neighbours, std::vector<Message> inbox) {
  Observation obs;
  obs.self = 0;
  obs.step = step;
  obs.time = step;
  obs.neighbours = std::move(neighbours);
  obs.inbox = std::move(inbox);
  return obs;
}

Message from(int sender, Payload payload) {
  Message m;
  m.sender = sender;
  m.payload = std::move(payload);
  return m;
}

TEST(Modes, CommandRelayIsOffInPaperMode) {
  RobotSpec spec;
  spec.id = 0;
  for (const auto mode : {LeaderFlockingMode::Paper, LeaderFlockingMode::Flocksim}) {
    KimFollower f(with_mode(mode), spec, 2, 1.0);
    const Decision d = f.decide(follower_obs(8, {}, {from(2, LeaderCommandMsg{7, Vec3(1, 0, 0), false, 0})}));
    EXPECT_EQ(d.command.velocity, Vec3(1, 0, 0));  // eq. (26) either way
    EXPECT_EQ(d.outbox.size(), mode == LeaderFlockingMode::Paper ? 0u : 1u);
  }
}

TEST(Modes, AdoptingTheSensedLeaderIsOffInPaperMode) {
  // Gathering announced, leader (id 2) sensed, but no HopsMsg: only the
  // flocksim rule makes it the parent.
  RobotSpec spec;
  spec.id = 0;
  for (const auto mode : {LeaderFlockingMode::Paper, LeaderFlockingMode::Flocksim}) {
    KimFollower f(with_mode(mode), spec, 2, 1.0);
    f.decide(follower_obs(1, {{2, Vec3(4, 0, 0), 4.0}}, {from(2, LeaderCommandMsg{0, Vec3::Zero(), true, 1})}));
    EXPECT_EQ(f.parent(), mode == LeaderFlockingMode::Paper ? -1 : 2);
  }
}

TEST(Modes, ParentRepairIsOffInPaperMode) {
  // Parent 1 (hops 1) is no longer sensed while building; neighbour 3, a
  // child of the leader (hops 1), is: flocksim re-parents to 3, paper keeps 1.
  RobotSpec spec;
  spec.id = 0;
  for (const auto mode : {LeaderFlockingMode::Paper, LeaderFlockingMode::Flocksim}) {
    KimFollower f(with_mode(mode), spec, 4, 1.0);
    f.decide(follower_obs(1, {{1, Vec3(5, 0, 0), 5.0}, {3, Vec3(-5, 0, 0), 5.0}},
                          {from(4, LeaderCommandMsg{0, Vec3::Zero(), true, 1}), from(1, HopsMsg{1, 1})}));
    ASSERT_EQ(f.parent(), 1);
    TreeAnnounceMsg beat3;
    beat3.epoch = 1;
    beat3.hops = 1;
    beat3.parent = 4;
    f.decide(follower_obs(2, {{3, Vec3(-5, 0, 0), 5.0}}, {from(3, beat3)}));
    EXPECT_EQ(f.parent(), mode == LeaderFlockingMode::Paper ? 1 : 3);
  }
}

TEST(Modes, DeadReckoningIsOffInPaperMode) {
  // A follower that saw the leader, then is alone while building: flocksim
  // heads for the leader estimate, the paper stops (Algorithm 2 line 1).
  RobotSpec spec;
  spec.id = 0;
  spec.max_speed = 3.0;
  for (const auto mode : {LeaderFlockingMode::Paper, LeaderFlockingMode::Flocksim}) {
    LeaderFlockingParams p = with_mode(mode);
    p.adopt_leader = false;  // keep it parentless
    KimFollower f(p, spec, 2, 1.0);
    f.decide(follower_obs(1, {{2, Vec3(15, 0, 0), 15.0}}, {from(2, LeaderCommandMsg{0, Vec3::Zero(), true, 1})}));
    const Decision d = f.decide(follower_obs(2, {}, {from(2, LeaderCommandMsg{1, Vec3::Zero(), true, 1})}));
    if (mode == LeaderFlockingMode::Paper) {
      EXPECT_EQ(d.command.velocity, Vec3::Zero());
    } else {
      // flocksim's separation lets a follower's own velocity grow by at most max_change per step.
      EXPECT_NEAR(d.command.velocity.x(), std::min(3.0, p.separation_max_change), 1e-12);
      EXPECT_GT(p.separation_max_change, 0.0);
    }
  }
}

TEST(Modes, CircleExitWhenTheObstacleIsBehindIsOffInPaperMode) {
  LeaderGuidance::Params gp;  // R_c = 24 m, escape radius 10 m
  for (const bool behind_exit : {false, true}) {
    gp.exit_behind_and_far = behind_exit;
    LeaderGuidance g(gp);
    const Vec3 goal(100, 0, 0);
    // k_o: an obstacle point 20 m ahead (first drop below R_c).
    g.update(Vec3(0, 0, 0), goal, {Vec3(20, 0, 0)});
    ASSERT_EQ(g.mode(), LeaderMotion::Circle);
    // Now farther from the goal than at k_o, the nearest point 25 m behind
    // (≥ R_c) and another 30 m ahead on the line to the goal (not clear).
    g.update(Vec3(-2, 0, 0), goal, {Vec3(-25, 0, 0), Vec3(30, 0, 0)});
    EXPECT_EQ(g.mode(), behind_exit ? LeaderMotion::Seek : LeaderMotion::Circle);
  }
}

TEST(Modes, RebuildGraceIsOneStepInPaperMode) {
  // rebuild_grace_steps = 1: the request goes out at the first lost step.
  const LeaderFlockingParams paper = with_mode(LeaderFlockingMode::Paper);
  LeaderFlockingParams fs = with_mode(LeaderFlockingMode::Flocksim);
  EXPECT_EQ(paper.rebuild_grace_steps, 1);
  fs.rebuild_grace_steps = 5;  // a single key overrides the mode
  EXPECT_EQ(fs.rebuild_grace_steps, 5);
  EXPECT_TRUE(fs.parent_repair);
}

TEST(Modes, CohesionStartsOnlyOnceTheLeaderHasBeenSilentLong) {
  RobotSpec spec;
  spec.id = 0;
  spec.max_speed = 3.0;
  for (const auto mode : {LeaderFlockingMode::Paper, LeaderFlockingMode::Flocksim}) {
    const LeaderFlockingParams p = with_mode(mode);  // command timeout 3, leader_lost_steps 10
    KimFollower f(p, spec, 2, 1.0);
    const std::vector<NeighbourReading> nb = {{1, Vec3(9, 0, 0), 9.0}};  // beyond the F_R/2 rest length
    f.decide(follower_obs(1, nb, {from(2, LeaderCommandMsg{0, Vec3(1, 0, 0), false, 0})}));
    for (int k = 2; k <= 11; ++k) {
      const Vec3 v = f.decide(follower_obs(k, nb, {})).command.velocity;
      if (k <= 4) EXPECT_EQ(v, Vec3(1, 0, 0)) << k;   // the last command, through the timeout
      else EXPECT_EQ(v, Vec3::Zero()) << k;            // an outage: stop
    }
    const Vec3 v = f.decide(follower_obs(12, nb, {})).command.velocity;  // silent 11 steps: lost
    if (mode == LeaderFlockingMode::Paper) EXPECT_EQ(v, Vec3::Zero());
    else EXPECT_GT(v.x(), 0.0);  // toward the neighbour
  }
}

TEST(Modes, ScaledTimeoutsStartAlgorithm2WhenTheTreeStopsGrowing) {
  // 19 followers in a chain-free cluster by the leader, one far away that no
  // tree can reach: with scaled timeouts Algorithm 2 starts once the
  // convergecast stalls (2·3 + 4 = 10 steps), else after 2N + 5 = 45 steps.
  std::vector<Vec3> pos;
  Rng rng(3);
  for (int i = 0; i < 18; ++i) pos.push_back(random_vec(rng, 3.0));
  pos.push_back(Vec3(500, 0, 0));
  pos.push_back(Vec3::Zero());  // leader
  for (const bool scaled : {false, true}) {
    LeaderFlockingParams p;
    p.scaled_timeouts = scaled;
    KimHarness h(p, pos, Vec3(200, 0, 0));
    int ready_at = -1;
    for (int k = 0; k < 60 && ready_at < 0; ++k) {
      h.round();
      if (h.leader().tree_ready()) ready_at = h.step();
    }
    ASSERT_GT(ready_at, 0);
    if (scaled) EXPECT_LE(ready_at, 20);
    else EXPECT_GE(ready_at, 40);
  }
}

TEST(Modes, ScaledTimeoutsRestartAStuckGatheringLongBefore20NPlus60) {
  // Follower 4 is held 500 m away (a robot that can never arrive): the
  // leader gathers forever. The depth-scaled gathering timeout starts a new
  // epoch within about 70 steps; the N-scaled one only after 20N + 60 = 180.
  std::vector<Vec3> pos = {Vec3(3, 0, 0), Vec3(0, 3, 0), Vec3(-3, 0, 0), Vec3(0, -3, 0), Vec3(500, 0, 0), Vec3::Zero()};
  for (const bool scaled : {false, true}) {
    LeaderFlockingParams p;
    p.scaled_timeouts = scaled;
    KimHarness h(p, pos, Vec3(200, 0, 0));
    h.integrate = true;
    int second_epoch_at = -1;
    for (int k = 0; k < 150 && second_epoch_at < 0; ++k) {
      h.round();
      h.positions()[4] = Vec3(500, 0, 0);
      if (h.leader().epoch() >= 2) second_epoch_at = h.step();
    }
    if (scaled) {
      ASSERT_GT(second_epoch_at, 0);
      EXPECT_LE(second_epoch_at, 80);
    } else {
      EXPECT_EQ(second_epoch_at, -1);
    }
  }
}

// ---------------------------------------------------------------------------
// Big swarms: scenario 1's world at N = 30 and 100, deployment cube grown at
// constant density (docs/method-b.md "Big swarms"); N = 300 in
// scripts/method_b_scale.sh.

TEST(BigSwarm, ScenarioOneWorldAt30And100RobotsReachesTheGoal) {
  for (const auto& [n, runs] : {std::pair{30, 40}, std::pair{100, 20}}) {
    const double half_width = 5.0 * std::cbrt((n - 1) / 9.0);
    // Without the body separation: §10's numbers were measured so, and with
    // d_s = 5 m thirty bodies cannot all gather within η·F_R of the leader
    // (docs/method-b.md §11, "Known limit").
    const Scenario s = load_scenario_file(std::string(FLOCKSIM_SOURCE_DIR) + "/scenarios/kim2023/scenario1.yaml",
                                          {parse_override("swarm.count=" + std::to_string(n)),
                                           parse_override("swarm.deployment.follower_half_width=" +
                                                          std::to_string(half_width)),
                                           parse_override("leader_flocking.scaled_timeouts=on"),
                                           parse_override("leader_flocking.separation.enabled=off"),
                                           parse_override("leader_flocking.separation.leader_lockstep=off")});
    const McSummary mc = run_batch(s, runs, 2026, 2);
    std::printf("[ big swarm] N = %d: %d/%d reached\n", n, mc.successes, mc.runs);
    // Fixed seeds, so deterministic: every run reaches the goal (docs/method-b.md,
    // "Big swarms": 100/100 at N = 30 and at N = 100 over 100 runs).
    EXPECT_EQ(mc.runs, runs);
    EXPECT_EQ(mc.successes, runs) << "N = " << n;
  }
}

}  // namespace
}  // namespace flocksim
