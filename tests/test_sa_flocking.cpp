// Method A mathematics (docs/method-a.md §A.1, §A.3–A.6): unicycle kinematics, the potentials
// and their numerics, Algorithm 1, and the heading and speed laws.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "methods/sa_flocking/alpha_enclosure.hpp"
#include "methods/sa_flocking/sa_flocking.hpp"
#include "flocksim/unicycle.hpp"

namespace flocksim {
namespace {

constexpr double kPi = std::numbers::pi;
using Vec2 = Eigen::Vector2d;

// The paper's start (docs/method-a.md §A.6): five robots on the y-axis, 1 m apart.
std::vector<Vec2> paper_line() { return {{0, 2}, {0, 1}, {0, 0}, {0, -1}, {0, -2}}; }

// Inputs of robot i when every other robot is in A_i.
PotentialInputs others_of(const std::vector<Vec2>& robots, std::size_t i) {
  PotentialInputs in;
  for (std::size_t j = 0; j < robots.size(); ++j)
    if (j != i) in.neighbours.push_back(robots[j]);
  return in;
}

SaParams paper_reproduction() {
  SaParams p;  // Table 1 values are the defaults
  p.proposal = SaParams::Proposal::Paper;
  p.best = SaParams::Best::Paper;
  return p;
}

// A random robot's view: 1–6 neighbours, 0–2 obstacles of a few points, sometimes a c-agent.
struct RandomCase {
  Vec2 start;
  PotentialInputs inputs;
};
RandomCase random_case(Rng& rng) {
  RandomCase c;
  c.start = {rng.uniform(-2, 2), rng.uniform(-2, 2)};
  const int neighbours = 1 + static_cast<int>(rng.uniform() * 6);
  for (int j = 0; j < neighbours; ++j) c.inputs.neighbours.emplace_back(rng.uniform(-4, 4), rng.uniform(-4, 4));
  const int obstacles = static_cast<int>(rng.uniform() * 3);
  for (int k = 0; k < obstacles; ++k) {
    const Vec2 centre(rng.uniform(-3, 3), rng.uniform(-3, 3));
    std::vector<Vec2> points;
    for (int q = 0; q < 4; ++q) points.push_back(centre + Vec2(rng.uniform(-0.3, 0.3), rng.uniform(-0.3, 0.3)));
    c.inputs.obstacle_point_groups.push_back(points);
  }
  if (rng.uniform() < 0.3) c.inputs.c_agent = Vec2(rng.uniform(-5, 5), rng.uniform(-5, 5));
  return c;
}

// ---------------------------------------------------------------------------
// wrap_angle

TEST(WrapAngle, EdgeCasesLandInHalfOpenInterval) {
  EXPECT_EQ(wrap_angle(kPi), kPi);
  EXPECT_EQ(wrap_angle(-kPi), kPi);
  EXPECT_NEAR(wrap_angle(3 * kPi), kPi, 1e-12);
  EXPECT_GT(wrap_angle(3 * kPi), 0.0);  // the closed end is +π
  EXPECT_NEAR(wrap_angle(-3 * kPi), kPi, 1e-12);
  EXPECT_EQ(wrap_angle(0.0), 0.0);
  EXPECT_NEAR(wrap_angle(2 * kPi), 0.0, 1e-15);
  EXPECT_NEAR(wrap_angle(-0.5), -0.5, 1e-15);
  EXPECT_NEAR(wrap_angle(kPi + 0.25), -kPi + 0.25, 1e-12);
  EXPECT_NEAR(wrap_angle(-kPi - 0.25), kPi - 0.25, 1e-12);
  EXPECT_TRUE(std::isnan(wrap_angle(std::numeric_limits<double>::infinity())));
}

TEST(WrapAngle, RandomAnglesDifferByWholeTurns) {
  Rng rng(11);
  for (int i = 0; i < 10000; ++i) {
    const double a = rng.uniform(-1e4, 1e4);
    const double w = wrap_angle(a);
    ASSERT_GT(w, -kPi);
    ASSERT_LE(w, kPi);
    const double turns = (a - w) / (2 * kPi);
    ASSERT_NEAR(turns, std::round(turns), 1e-9) << a;
  }
}

// ---------------------------------------------------------------------------
// Unicycle kinematics (docs/method-a.md §A.1)

TEST(IntegrateArc, MatchesClosedForm) {
  Rng rng(3);
  for (int i = 0; i < 2000; ++i) {
    const UnicyclePose p{rng.uniform(-10, 10), rng.uniform(-10, 10), rng.uniform(-kPi, kPi)};
    const double v = rng.uniform(-0.75, 0.75);
    double omega = rng.uniform(-5, 5);
    if (std::abs(omega) < 0.05) omega = 0.05;
    const double dt = rng.uniform(0.0, 2.0);
    const UnicyclePose q = integrate_arc(p, v, omega, dt);
    const double x = p.x + v / omega * (std::sin(p.theta + omega * dt) - std::sin(p.theta));
    const double y = p.y - v / omega * (std::cos(p.theta + omega * dt) - std::cos(p.theta));
    ASSERT_NEAR(q.x, x, 1e-12);
    ASSERT_NEAR(q.y, y, 1e-12);
    ASSERT_NEAR(wrap_angle(q.theta - (p.theta + omega * dt)), 0.0, 1e-12);
    ASSERT_GT(q.theta, -kPi);
    ASSERT_LE(q.theta, kPi);
  }
}

TEST(IntegrateArc, StraightLineWhenNotTurning) {
  const UnicyclePose p{1.0, -2.0, 0.7};
  const UnicyclePose q = integrate_arc(p, 0.4, 0.0, 0.5);
  EXPECT_DOUBLE_EQ(q.x, 1.0 + 0.2 * std::cos(0.7));
  EXPECT_DOUBLE_EQ(q.y, -2.0 + 0.2 * std::sin(0.7));
  EXPECT_DOUBLE_EQ(q.theta, 0.7);
  const UnicyclePose still = integrate_arc(p, 0.4, 1.0, 0.0);
  EXPECT_DOUBLE_EQ(still.x, p.x);
  EXPECT_DOUBLE_EQ(still.y, p.y);
}

TEST(IntegrateArc, ContinuousAsTurnRateVanishes) {
  const UnicyclePose p{0.0, 0.0, 1.2};
  const UnicyclePose line = integrate_arc(p, 0.5, 0.0, 1.0);
  for (double omega : {1e-2, 1e-4, 1e-6, 1e-9, 1e-13, -1e-13, -1e-6}) {
    const UnicyclePose q = integrate_arc(p, 0.5, omega, 1.0);
    ASSERT_TRUE(std::isfinite(q.x) && std::isfinite(q.y));
    // The arc leaves the line sideways by ≈ v·ω·dt²/2.
    const double bound = 0.3 * std::abs(omega) + 1e-15;
    EXPECT_NEAR(q.x, line.x, bound) << omega;
    EXPECT_NEAR(q.y, line.y, bound) << omega;
  }
}

TEST(IntegrateArc, FullCircleReturnsHome) {
  const UnicyclePose p{2.0, 3.0, -0.4};
  const double omega = 0.8;
  const UnicyclePose q = integrate_arc(p, 0.3, omega, 2 * kPi / omega);
  EXPECT_NEAR(q.x, p.x, 1e-12);
  EXPECT_NEAR(q.y, p.y, 1e-12);
  EXPECT_NEAR(q.theta, p.theta, 1e-12);
}

TEST(IntegrateArc, RejectsBadPeriod) {
  EXPECT_THROW(integrate_arc({}, 1.0, 0.0, -0.1), std::invalid_argument);
  EXPECT_THROW(integrate_arc({}, 1.0, 0.0, std::numeric_limits<double>::quiet_NaN()), std::invalid_argument);
}

TEST(SaturateWheels, InsideLimitsUnchanged) {
  const UnicycleParams amigo;
  const WheelCommand c = saturate_wheels(0.3, 1.0, amigo);  // wheels 0.44 / 0.16 m/s
  EXPECT_DOUBLE_EQ(c.v, 0.3);
  EXPECT_NEAR(c.omega, 1.0, 1e-15);
}

TEST(SaturateWheels, RecomputesFromClampedWheels) {
  const UnicycleParams amigo;
  // v_R = 0.7 + 0.28 = 0.98 → 0.75, v_L = 0.42: v = 0.585, ω = 0.33/0.28.
  const WheelCommand c = saturate_wheels(0.7, 2.0, amigo);
  EXPECT_NEAR(c.v, 0.585, 1e-15);
  EXPECT_NEAR(c.omega, 0.33 / 0.28, 1e-14);
  // A pure spin is limited to 2·v_max/L.
  const WheelCommand spin = saturate_wheels(0.0, -10.0, amigo);
  EXPECT_NEAR(spin.v, 0.0, 1e-15);
  EXPECT_NEAR(spin.omega, -2 * 0.75 / 0.28, 1e-14);
  // Straight ahead too fast: both wheels at the limit.
  const WheelCommand fast = saturate_wheels(2.0, 0.0, amigo);
  EXPECT_DOUBLE_EQ(fast.v, 0.75);
  EXPECT_DOUBLE_EQ(fast.omega, 0.0);
}

TEST(SaturateWheels, WheelsWithinLimitsAndTurnKeepsDirection) {
  const UnicycleParams amigo;
  Rng rng(5);
  for (int i = 0; i < 20000; ++i) {
    const double v = rng.uniform(-2, 2), omega = rng.uniform(-15, 15);
    const WheelCommand c = saturate_wheels(v, omega, amigo);
    const double right = c.v + c.omega * amigo.wheel_base / 2, left = c.v - c.omega * amigo.wheel_base / 2;
    ASSERT_LE(std::abs(right), amigo.wheel_max_speed + 1e-12);
    ASSERT_LE(std::abs(left), amigo.wheel_max_speed + 1e-12);
    // Clamping is monotone per wheel: the turn never reverses or grows, nor does v.
    ASSERT_GE(c.omega * omega, 0.0) << v << " " << omega;
    ASSERT_GE(c.v * v, 0.0) << v << " " << omega;
    ASSERT_LE(std::abs(c.omega), std::abs(omega) + 1e-12);
    ASSERT_LE(std::abs(c.v), std::abs(v) + 1e-12);
    // The faster wheel stays the faster wheel, i.e. the robot turns the same way.
    const double right_cmd = v + omega * amigo.wheel_base / 2, left_cmd = v - omega * amigo.wheel_base / 2;
    if (right_cmd > left_cmd) {
      ASSERT_GE(right, left - 1e-12);
    } else {
      ASSERT_LE(right, left + 1e-12);
    }
  }
}

TEST(SaturateWheels, RejectsBadParams) {
  EXPECT_THROW(saturate_wheels(0, 0, UnicycleParams{.wheel_base = 0.0}), std::invalid_argument);
  EXPECT_THROW(saturate_wheels(0, 0, UnicycleParams{.wheel_max_speed = -1.0}), std::invalid_argument);
  EXPECT_THROW(saturate_wheels(std::numeric_limits<double>::quiet_NaN(), 0, UnicycleParams{}), std::invalid_argument);
}

// ---------------------------------------------------------------------------
// Potentials (docs/method-a.md §A.3)

TEST(InterRobotPotential, MinimumAtDesiredSpacing) {
  for (double d_r : {0.5, 1.0, 2.0, 3.0}) {
    double best_r = 0.0, best_v = kInfinity;
    for (double r = 0.05; r < 3 * d_r + 1; r += 1e-5) {
      const double v = inter_robot_potential(r, d_r);
      if (v < best_v) best_v = v, best_r = r;
    }
    EXPECT_NEAR(best_r, d_r, 1e-4) << d_r;
    EXPECT_NEAR(best_v, 2.0 + std::log(d_r * d_r), 1e-8) << d_r;
    EXPECT_NEAR(inter_robot_potential(d_r, d_r), 2.0 + std::log(d_r * d_r), 1e-14) << d_r;
  }
}

TEST(InterRobotPotential, PaperFigure2Values) {
  // 1/9 + ln 9 + e^4 = 56.9065 (the top of the paper's Fig. 2 axis).
  EXPECT_NEAR(inter_robot_potential(3.0, 1.0), 1.0 / 9 + std::log(9.0) + std::exp(4.0), 1e-12);
  EXPECT_NEAR(inter_robot_potential(3.0, 1.0), 56.9, 0.01);
  EXPECT_NEAR(inter_robot_potential(0.5, 1.0), 4 + std::log(0.25) + std::exp(0.25), 1e-12);
}

TEST(InterRobotPotential, FiniteAtExtremes) {
  for (double r : {0.0, 1e-300, 1e-9, 1e-3, 25.0, 26.6, 27.0, 1e3, 1e4, 1e100, 1e300,
                   std::numeric_limits<double>::max(), kInfinity}) {
    const double v = inter_robot_potential(r, 1.0);
    EXPECT_TRUE(std::isfinite(v)) << r;
    EXPECT_GT(v, 1.0) << r;
  }
  EXPECT_EQ(inter_robot_potential(0.0, 1.0), inter_robot_potential(kMinPotentialDistance, 1.0));
  EXPECT_EQ(inter_robot_potential(1e-300, 1.0), inter_robot_potential(0.0, 1.0));
}

TEST(InterRobotPotential, ContinuousAndIncreasingPastTheExponentLimit) {
  const double s_max = std::sqrt(kMaxPotentialExponent);  // r − d_r where the continuation starts
  const double below = inter_robot_potential(1.0 + s_max - 1e-9, 1.0);
  const double above = inter_robot_potential(1.0 + s_max + 1e-9, 1.0);
  EXPECT_NEAR(above / below, 1.0, 1e-6);
  // Still increasing, so a far robot keeps a gradient toward its neighbours.
  double previous = inter_robot_potential(20.0, 1.0);
  for (double r : {24.0, 25.5, 26.0, 30.0, 100.0, 1e3, 1e4, 1e6, 1e50, 1e99}) {
    const double v = inter_robot_potential(r, 1.0);
    EXPECT_GT(v, previous) << r;
    previous = v;
  }
  // A 0.1 m step at 1 km is still resolved in double precision.
  EXPECT_GT(inter_robot_potential(1000.1, 1.0), inter_robot_potential(1000.0, 1.0));
}

TEST(InterRobotPotential, RejectsBadInput) {
  EXPECT_THROW(inter_robot_potential(1.0, 0.0), std::invalid_argument);
  EXPECT_THROW(inter_robot_potential(1.0, -1.0), std::invalid_argument);
  EXPECT_THROW(inter_robot_potential(-0.1, 1.0), std::invalid_argument);
  EXPECT_THROW(inter_robot_potential(std::numeric_limits<double>::quiet_NaN(), 1.0), std::invalid_argument);
}

TEST(ObstaclePotential, ShapeAndLimits) {
  EXPECT_EQ(obstacle_potential(1.0, 1.0), 0.0);
  EXPECT_EQ(obstacle_potential(3.0, 1.0), 0.0);
  EXPECT_NEAR(obstacle_potential(0.5, 1.0), 1.0, 1e-15);      // (2 − 1)²
  EXPECT_NEAR(obstacle_potential(0.25, 2.0), 12.25, 1e-12);   // (4 − 0.5)²
  EXPECT_GT(obstacle_potential(0.2, 1.0), obstacle_potential(0.3, 1.0));
  for (double r : {0.0, 1e-300, 1e-12, 1e-9}) {
    const double v = obstacle_potential(r, 1.0);
    EXPECT_TRUE(std::isfinite(v)) << r;
    EXPECT_GT(v, 1e16) << r;
  }
  EXPECT_THROW(obstacle_potential(0.5, 0.0), std::invalid_argument);
  EXPECT_THROW(obstacle_potential(-1.0, 1.0), std::invalid_argument);
}

TEST(EvaluatePotential, PaperWorkedCheck) {
  const std::vector<Vec2> robots = paper_line();
  const double expected[] = {8169.18, 65.26, 12.71, 65.26, 8169.18};
  for (std::size_t i = 0; i < robots.size(); ++i) {
    const PotentialValue v = evaluate_potential(robots[i], others_of(robots, i), SaParams{});
    EXPECT_NEAR(v.alpha, expected[i], 0.01) << i;
    EXPECT_EQ(v.beta, 0.0);
    EXPECT_EQ(v.total, v.alpha);
  }
}

TEST(EvaluatePotential, ObstacleGroupsUseTheNearestPointFromTheCandidate) {
  PotentialInputs in;
  in.obstacle_point_groups = {{{0.5, 0.0}, {0.8, 0.0}}, {}, {{0.0, -2.0}}};
  SaParams p;
  // Group 0 nearest point is 0.5 m away → (2 − 1)² = 1; the empty group and the far group add 0.
  EXPECT_NEAR(evaluate_potential({0, 0}, in, p).beta, 1.0, 1e-15);
  // From another candidate the nearest point of group 0 is the other one: 0.25 m → (4 − 1)² = 9.
  EXPECT_NEAR(evaluate_potential({1.05, 0}, in, p).beta, 9.0, 1e-12);
  // Two obstacles within range add up (eq. 9): 0.5 m and 0.5 m.
  EXPECT_NEAR(evaluate_potential({0.0, -1.5}, in, p).beta,
              obstacle_potential(std::hypot(0.5, 1.5), 1.0) + obstacle_potential(0.5, 1.0), 1e-12);
}

TEST(EvaluatePotential, CAgentTermOnlyInTotal) {
  PotentialInputs in;
  in.neighbours = {{1.0, 0.0}};
  in.c_agent = Vec2(3.0, 4.0);
  SaParams p;
  const PotentialValue off = evaluate_potential({0, 0}, in, p);
  EXPECT_EQ(off.total, off.alpha);
  p.k_c = 0.5;
  const PotentialValue on = evaluate_potential({0, 0}, in, p);
  EXPECT_EQ(on.alpha, off.alpha);
  EXPECT_NEAR(on.total, on.alpha + 0.5 * 25.0, 1e-12);
  in.c_agent.reset();
  EXPECT_EQ(evaluate_potential({0, 0}, in, p).total, off.alpha);
}

TEST(EvaluatePotential, FiniteOnAWideGrid) {
  PotentialInputs in;
  in.neighbours = {{0, 0}, {1, 0}, {-3, 2}, {500, -500}, {1e4, 1e4}};
  in.obstacle_point_groups = {{{0.5, 0.5}, {0.6, 0.5}}, {{-1e4, 0}}};
  in.c_agent = Vec2(2, 2);
  SaParams p;
  p.k_c = 1.0;
  std::vector<double> coords = {0.0, 0.5, 0.6, 1.0, 1e-300, -1e-300};
  for (double m = 1e-6; m <= 1e5; m *= 3.7) coords.push_back(m), coords.push_back(-m);
  int checked = 0;
  for (double x : coords)
    for (double y : coords) {
      const PotentialValue v = evaluate_potential({x, y}, in, p);
      ASSERT_TRUE(std::isfinite(v.alpha) && std::isfinite(v.beta) && std::isfinite(v.total)) << x << "," << y;
      ++checked;
    }
  // Exactly on every neighbour and on a sensed point.
  for (const Vec2& q : in.neighbours) ASSERT_TRUE(std::isfinite(evaluate_potential(q, in, p).total));
  ASSERT_TRUE(std::isfinite(evaluate_potential({0.5, 0.5}, in, p).total));
  EXPECT_GT(checked, 1000);
}

// ---------------------------------------------------------------------------
// Algorithm 1 (docs/method-a.md §A.4)

// A line-by-line transcription of the paper's Algorithm 1 as docs/method-a.md §A.4 reads it,
// kept deliberately naive, to check the library against.
Vec2 reference_algorithm1(const Vec2& r_i, const PotentialInputs& in, const SaParams& p, Rng& rng) {
  const auto V = [&](const Vec2& q) { return evaluate_potential(q, in, p).total; };
  Vec2 r_best = r_i, r_tilde = r_i;
  double lowest = V(r_i);
  for (double T = p.t0; T > p.t_min; T = p.alpha * T) {
    for (int n = 0; n < p.iterations; ++n) {
      Vec2 rho;
      if (p.proposal == SaParams::Proposal::Paper) {
        rho.x() = rng.uniform();
        rho.y() = rng.uniform();
      } else {
        rho.x() = rng.uniform(-1, 1);
        rho.y() = rng.uniform(-1, 1);
      }
      const Vec2 r_new = r_tilde + p.step * rho;
      const double dE = V(r_new) - V(r_tilde);
      if (dE < 0) {
        r_tilde = r_new;
        if (p.best == SaParams::Best::Paper || V(r_tilde) < lowest) r_best = r_tilde, lowest = V(r_tilde);
      } else if (std::exp(-dE / T) > rng.uniform()) {
        r_tilde = r_new;
      }
    }
  }
  return r_best;
}

TEST(Anneal, MatchesTheAlgorithmLineByLine) {
  Rng cases(21);
  for (int c = 0; c < 40; ++c) {
    const RandomCase rc = random_case(cases);
    for (auto proposal : {SaParams::Proposal::Paper, SaParams::Proposal::Symmetric})
      for (auto best : {SaParams::Best::Paper, SaParams::Best::TrueBest}) {
        SaParams p;
        p.proposal = proposal;
        p.best = best;
        p.k_c = 0.2;
        Rng a(1000 + c), b(1000 + c);
        const Vec2 got = anneal(rc.start, rc.inputs, p, a);
        const Vec2 want = reference_algorithm1(rc.start, rc.inputs, p, b);
        ASSERT_EQ(got, want) << "case " << c;
        ASSERT_EQ(a.next(), b.next()) << "same number of draws, case " << c;
      }
  }
}

// The direct reading of eqs. (6), (9), (10) (no prepared arrays, no bounds), which
// the library's evaluation must reproduce bit for bit.
PotentialValue naive_potential(const Vec2& p, const PotentialInputs& in, const SaParams& params) {
  PotentialValue v;
  for (const Vec2& rj : in.neighbours) v.alpha += inter_robot_potential((p - rj).norm(), params.desired_spacing);
  for (const auto& group : in.obstacle_point_groups) {
    if (group.empty()) continue;
    double nearest_sq = kInfinity;
    for (const Vec2& q : group) nearest_sq = std::min(nearest_sq, (p - q).squaredNorm());
    v.beta += obstacle_potential(std::max(0.0, std::sqrt(nearest_sq) - params.obstacle_surface_offset),
                                 params.obstacle_range);
  }
  v.total = v.alpha + v.beta;
  if (in.c_agent && params.k_c > 0.0) v.total += params.k_c * (p - *in.c_agent).squaredNorm();
  return v;
}

// Algorithm 1 with every V_i evaluated in full and the Metropolis test as written,
// counting as AnnealResult does: the library's shortcuts must not change any field.
AnnealResult naive_anneal(const Vec2& start, const PotentialInputs& in, const SaParams& p, Rng& rng) {
  AnnealResult out;
  Vec2 current = start;
  double e = naive_potential(start, in, p).total;
  out.start_energy = out.best_energy = e;
  out.best = start;
  for (double T = p.t0; T > p.t_min; T *= p.alpha) {
    ++out.temperature_levels;
    for (int n = 0; n < p.iterations; ++n) {
      const bool paper = p.proposal == SaParams::Proposal::Paper;
      const double rho1 = paper ? rng.uniform() : rng.uniform(-1.0, 1.0);
      const double rho2 = paper ? rng.uniform() : rng.uniform(-1.0, 1.0);
      const Vec2 candidate = current + p.step * Vec2(rho1, rho2);
      const double ec = naive_potential(candidate, in, p).total;
      ++out.evaluations;
      if (std::isnan(ec) || (std::isinf(ec) && ec == e)) {
        ++out.rejected;
      } else if (ec < e) {
        current = candidate;
        e = ec;
        ++out.downhill_moves;
        if (p.best == SaParams::Best::Paper || e < out.best_energy) out.best = current, out.best_energy = e;
      } else if (std::exp(-(ec - e) / T) > rng.uniform()) {
        current = candidate;
        e = ec;
        ++out.uphill_accepted;
      } else {
        ++out.rejected;
      }
    }
  }
  out.chain_end = current;
  return out;
}

// A denser view than random_case's: up to 12 neighbours, close obstacle groups
// (some empty, some with a NaN echo), as a robot inside a flock next to a wall.
RandomCase crowded_case(Rng& rng) {
  RandomCase c = random_case(rng);
  const int extra = static_cast<int>(rng.uniform() * 7);
  for (int j = 0; j < extra; ++j) c.inputs.neighbours.emplace_back(rng.uniform(-1.5, 1.5), rng.uniform(-1.5, 1.5));
  const int groups = static_cast<int>(rng.uniform() * 4);
  for (int k = 0; k < groups; ++k) {
    std::vector<Vec2> points;
    const int n = static_cast<int>(rng.uniform() * 5);
    for (int q = 0; q < n; ++q) points.emplace_back(c.start.x() + rng.uniform(-1, 1), c.start.y() + rng.uniform(-1, 1));
    if (rng.uniform() < 0.2) points.emplace_back(std::numeric_limits<double>::quiet_NaN(), 0.0);
    c.inputs.obstacle_point_groups.push_back(points);
  }
  return c;
}

TEST(EvaluatePotential, BitIdenticalToTheDirectReading) {
  Rng cases(31);
  for (int c = 0; c < 200; ++c) {
    const RandomCase rc = crowded_case(cases);
    SaParams p;
    p.k_c = c % 2 == 0 ? 0.2 : 0.0;
    p.obstacle_surface_offset = c % 3 == 0 ? 0.165 : 0.0;
    for (int k = 0; k < 20; ++k) {
      const Vec2 q = rc.start + Vec2(cases.uniform(-2, 2), cases.uniform(-2, 2));
      const PotentialValue got = evaluate_potential(q, rc.inputs, p);
      const PotentialValue want = naive_potential(q, rc.inputs, p);
      ASSERT_EQ(got.alpha, want.alpha) << "case " << c;
      ASSERT_EQ(got.beta, want.beta) << "case " << c;
      ASSERT_EQ(got.total, want.total) << "case " << c;
    }
  }
}

TEST(Anneal, EveryFieldBitIdenticalToTheNaiveSearch) {
  // Every comparison decided by the enclosure of V_α must be the exact one's;
  // d_r = 0.3 puts neighbours inside d_r (negative ln r² terms), a non-finite
  // c-agent makes every energy infinite (the exact path throughout).
  Rng cases(32);
  int rejected = 0;
  for (int c = 0; c < 120; ++c) {
    RandomCase rc = crowded_case(cases);
    if (c % 10 == 9) rc.inputs.c_agent = Vec2(kInfinity, 0.0);
    for (auto proposal : {SaParams::Proposal::Paper, SaParams::Proposal::Symmetric})
      for (double d_r : {1.0, 0.3}) {
        SaParams p;
        p.proposal = proposal;
        p.best = c % 2 == 0 ? SaParams::Best::Paper : SaParams::Best::TrueBest;
        p.desired_spacing = d_r;
        p.k_c = c % 3 == 0 ? 0.0 : 0.2;
        p.obstacle_surface_offset = 0.165;
        Rng a(derive_seed(9, static_cast<std::uint64_t>(c))), b = a;
        const AnnealResult got = anneal_detailed(rc.start, rc.inputs, p, a);
        const AnnealResult want = naive_anneal(rc.start, rc.inputs, p, b);
        ASSERT_EQ(got.best, want.best) << "case " << c;
        ASSERT_EQ(got.chain_end, want.chain_end) << "case " << c;
        ASSERT_EQ(got.start_energy, want.start_energy) << "case " << c;
        ASSERT_EQ(got.best_energy, want.best_energy) << "case " << c;
        ASSERT_EQ(got.evaluations, want.evaluations);
        ASSERT_EQ(got.temperature_levels, want.temperature_levels);
        ASSERT_EQ(got.downhill_moves, want.downhill_moves) << "case " << c;
        ASSERT_EQ(got.uphill_accepted, want.uphill_accepted) << "case " << c;
        ASSERT_EQ(got.rejected, want.rejected) << "case " << c;
        ASSERT_EQ(a.next(), b.next()) << "same draws, case " << c;
        rejected += got.rejected;
      }
  }
  EXPECT_GT(rejected, 10000);  // the shortcut paths did run
}

// The result of anneal_detailed against naive_anneal, every field.
void expect_same_search(const AnnealResult& got, const AnnealResult& want, int c) {
  ASSERT_EQ(got.best, want.best) << "case " << c;
  ASSERT_EQ(got.chain_end, want.chain_end) << "case " << c;
  ASSERT_EQ(got.start_energy, want.start_energy) << "case " << c;
  ASSERT_EQ(got.best_energy, want.best_energy) << "case " << c;
  ASSERT_EQ(got.evaluations, want.evaluations) << "case " << c;
  ASSERT_EQ(got.downhill_moves, want.downhill_moves) << "case " << c;
  ASSERT_EQ(got.uphill_accepted, want.uphill_accepted) << "case " << c;
  ASSERT_EQ(got.rejected, want.rejected) << "case " << c;
}

TEST(Anneal, InsideADenseFlockTheEnclosureDecidesAndTheSearchIsTheExactOne) {
  // A robot deep in a swarm at 1 m spacing, as at 10⁴ robots: 20–80 neighbours
  // within 3–5 m, so each V_i has tens of exp and log terms. The enclosure must
  // decide nearly every comparison without libm and change no outcome.
  Rng cases(33);
  long long evaluations = 0, exact = 0;
  for (int c = 0; c < 40; ++c) {
    RandomCase rc;
    rc.start = {cases.uniform(-0.5, 0.5), cases.uniform(-0.5, 0.5)};
    const double reach = cases.uniform(3.0, 5.0);
    const int n = 20 + static_cast<int>(cases.uniform() * 61);
    while (static_cast<int>(rc.inputs.neighbours.size()) < n) {
      const Vec2 q(cases.uniform(-reach, reach), cases.uniform(-reach, reach));
      if (q.norm() <= reach && (q - rc.start).norm() > 0.3) rc.inputs.neighbours.push_back(q);
    }
    if (c % 2 == 0) rc.inputs.c_agent = Vec2(cases.uniform(-3, 3), cases.uniform(-3, 3));
    SaParams p;
    p.k_c = 0.003;
    p.best = c % 4 == 0 ? SaParams::Best::Paper : SaParams::Best::TrueBest;
    p.proposal = c % 3 == 0 ? SaParams::Proposal::Paper : SaParams::Proposal::Symmetric;
    Rng a(derive_seed(10, static_cast<std::uint64_t>(c))), b = a;
    const AnnealResult got = anneal_detailed(rc.start, rc.inputs, p, a);
    expect_same_search(got, naive_anneal(rc.start, rc.inputs, p, b), c);
    ASSERT_EQ(a.next(), b.next()) << "same draws, case " << c;
    evaluations += got.evaluations;
    exact += got.exact_evaluations;
  }
  EXPECT_EQ(evaluations, 40 * 340);
  EXPECT_LT(exact, evaluations / 100) << "the enclosure decided too little";
}

TEST(Anneal, WhereTheEnclosureCannotDecideTheExactValuesDo) {
  // No neighbours, obstacles or c-agent: V_i = 0 everywhere, every comparison a tie.
  Rng a(5), b(5);
  const AnnealResult flat = anneal_detailed({0.0, 0.0}, PotentialInputs{}, SaParams{}, a);
  expect_same_search(flat, naive_anneal({0.0, 0.0}, PotentialInputs{}, SaParams{}, b), 0);
  EXPECT_GT(flat.exact_evaluations, 300);  // each tie takes the exact path
  EXPECT_EQ(flat.uphill_accepted, 340);    // exp(−0/T) = 1 > U every time
  // A neighbour 100 m away, farther than 340 steps of 0.1 m can bring the search:
  // (r − d_r)² > kMaxPotentialExponent, past the polynomials' range.
  PotentialInputs far;
  far.neighbours = {{100.0, 0.0}, {1.0, 0.5}};
  Rng c(6), d(6);
  const AnnealResult got = anneal_detailed({0.0, 0.0}, far, SaParams{}, c);
  expect_same_search(got, naive_anneal({0.0, 0.0}, far, SaParams{}, d), 1);
  EXPECT_EQ(got.exact_evaluations, got.evaluations);  // every candidate, none twice
}

TEST(AlphaEnclosure, PolynomialsAreWithinTheirStatedErrorOfLibm) {
  Rng rng(7);
  double worst_exp = 0.0, worst_log = 0.0;
  for (int k = 0; k < 200000; ++k) {
    const double u = k < 100000 ? rng.uniform(0.0, 5.0) : rng.uniform(0.0, 709.0);
    worst_exp = std::max(worst_exp, std::abs(exp_polynomial(u) / std::exp(u) - 1.0));
    const double r = std::pow(10.0, rng.uniform(-9.0, 100.0));
    worst_log = std::max(worst_log, std::abs(log_polynomial(r) - std::log(r)) / (1.0 + std::abs(std::log(r))));
  }
  for (const double r : {1.0, 0.5, 2.0, std::sqrt(0.5), std::sqrt(2.0), 1e-9, 1.0 + 1e-15, 1.0 - 1e-16})
    worst_log = std::max(worst_log, std::abs(log_polynomial(r) - std::log(r)) / (1.0 + std::abs(std::log(r))));
  EXPECT_LT(worst_exp, 1e-15);
  EXPECT_LT(worst_log, 1e-15);
  EXPECT_EQ(exp_polynomial(0.0), 1.0);
  EXPECT_EQ(log_polynomial(1.0), 0.0);
}

TEST(AlphaEnclosure, ContainsTheExactSumAndIsTightEnoughToDecide) {
  Rng rng(8);
  for (int c = 0; c < 2000; ++c) {
    const int n = static_cast<int>(rng.uniform() * 120);
    const double d_r = c % 3 == 0 ? 0.3 : (c % 3 == 1 ? 1.0 : 2.5);
    std::vector<double> xs, ys;
    for (int j = 0; j < n; ++j) {
      // Mostly near, sometimes on top of the candidate (the 1e-9 clamp), sometimes far.
      const double scale = j % 17 == 0 ? 1e-10 : (j % 11 == 0 ? 12.0 : 4.0);
      xs.push_back(rng.uniform(-scale, scale));
      ys.push_back(rng.uniform(-scale, scale));
    }
    const std::size_t count = xs.size();
    xs.resize(enclosure_padding(count), 1e300);  // the padding is read, never summed
    ys.resize(enclosure_padding(count), 1e300);
    const AlphaEnclosure got = enclose_alpha(xs.data(), ys.data(), count, 0.0, 0.0, d_r);
    double exact = 0.0;
    bool in_range = true;
    for (int j = 0; j < n; ++j) {
      const double r = std::hypot(xs[j], ys[j]);
      exact += inter_robot_potential(std::sqrt(xs[j] * xs[j] + ys[j] * ys[j]), d_r);
      in_range = in_range && std::pow(std::max(r, kMinPotentialDistance) - d_r, 2) <= kMaxPotentialExponent * 0.999;
    }
    if (!got.valid) {
      EXPECT_FALSE(in_range) << "case " << c;
      continue;
    }
    ASSERT_LE(std::abs(got.value - exact), got.error) << "case " << c;
    ASSERT_LE(got.error, 1e-10 * std::max(1.0, got.magnitude)) << "case " << c;
    ASSERT_GE(got.magnitude, std::abs(got.value));
  }
}

TEST(EvaluatePotential, NaNNeighbourStillThrows) {
  PotentialInputs in;
  in.neighbours = {{1, 0}, {std::numeric_limits<double>::quiet_NaN(), 0}};
  EXPECT_THROW(evaluate_potential({0, 0}, in, SaParams{}), std::invalid_argument);
  Rng rng(1);
  EXPECT_THROW(anneal({0, 0}, in, SaParams{}, rng), std::invalid_argument);
}

TEST(Anneal, PaperTableOneMakes340Evaluations) {
  const std::vector<Vec2> robots = paper_line();
  Rng rng(1);
  int evaluations = -1;
  anneal(robots[1], others_of(robots, 1), paper_reproduction(), rng, &evaluations);
  EXPECT_EQ(evaluations, 17 * 20);
  const AnnealResult r = anneal_detailed(robots[1], others_of(robots, 1), SaParams{}, rng);
  EXPECT_EQ(r.temperature_levels, 17);
  EXPECT_EQ(r.evaluations, 340);
  EXPECT_EQ(r.downhill_moves + r.uphill_accepted + r.rejected, r.evaluations);
}

TEST(Anneal, SameSeedSamePoint) {
  // The bottom robot of the paper's line: the flock lies toward +y, so both
  // proposals find downhill moves and the result depends on the draws.
  const std::vector<Vec2> robots = paper_line();
  for (const SaParams& p : {SaParams{}, paper_reproduction()}) {
    Rng a(99), b(99), c(100);
    const Vec2 first = anneal(robots[4], others_of(robots, 4), p, a);
    const Vec2 again = anneal(robots[4], others_of(robots, 4), p, b);
    const Vec2 other = anneal(robots[4], others_of(robots, 4), p, c);
    EXPECT_EQ(first, again);
    EXPECT_NE(first, other);
  }
}

TEST(Anneal, TrueBestNeverWorseThanStart) {
  Rng cases(7);
  int improved = 0;
  for (int c = 0; c < 300; ++c) {
    const RandomCase rc = random_case(cases);
    for (auto proposal : {SaParams::Proposal::Paper, SaParams::Proposal::Symmetric}) {
      SaParams p;
      p.proposal = proposal;
      p.k_c = 0.1;
      Rng rng(derive_seed(5, static_cast<std::uint64_t>(c)));
      const AnnealResult r = anneal_detailed(rc.start, rc.inputs, p, rng);
      const double v_start = evaluate_potential(rc.start, rc.inputs, p).total;
      const double v_best = evaluate_potential(r.best, rc.inputs, p).total;
      ASSERT_LE(v_best, v_start) << "case " << c;
      ASSERT_EQ(v_best, r.best_energy);
      ASSERT_EQ(v_start, r.start_energy);
      if (r.downhill_moves == 0) {
        ASSERT_EQ(r.best, rc.start);
      }
      if (v_best < v_start) ++improved;
    }
  }
  EXPECT_GT(improved, 300);  // the search does find lower points, it is not just returning the start
}

// What holds in paper-best mode: (a) with no downhill move the start is returned;
// (b) otherwise the point of the last downhill move is returned, which is lower
// than the point it moved from but may be HIGHER than the start (uphill moves
// accepted earlier are not undone); (c) the chain is the same as true-best's for
// the same seed, so true-best is never worse than either paper-best or the start.
TEST(Anneal, PaperBestReturnsLastDownhillPointWhichCanBeWorseThanStart) {
  Rng cases(8);
  int worse_than_start = 0, without_downhill = 0;
  for (int c = 0; c < 300; ++c) {
    const RandomCase rc = random_case(cases);
    const SaParams paper = paper_reproduction();
    SaParams truebest = paper;
    truebest.best = SaParams::Best::TrueBest;
    Rng a(derive_seed(6, static_cast<std::uint64_t>(c))), b = a;
    const AnnealResult rp = anneal_detailed(rc.start, rc.inputs, paper, a);
    const AnnealResult rt = anneal_detailed(rc.start, rc.inputs, truebest, b);
    ASSERT_EQ(rp.chain_end, rt.chain_end);  // (c) same chain
    ASSERT_EQ(rp.downhill_moves, rt.downhill_moves);
    ASSERT_LE(rt.best_energy, rp.best_energy);
    ASSERT_LE(rt.best_energy, rp.start_energy);
    if (rp.downhill_moves == 0) {
      ++without_downhill;
      ASSERT_EQ(rp.best, rc.start);  // (a)
      ASSERT_EQ(rt.best, rc.start);
    }
    if (rp.best_energy > rp.start_energy) ++worse_than_start;
  }
  // (b) is real, not hypothetical: with the paper's proposal it happens often.
  EXPECT_GT(worse_than_start, 10) << worse_than_start;
  EXPECT_GT(without_downhill, 0);  // a start at a local minimum of the +x,+y quadrant
}

TEST(Anneal, PaperProposalDriftsOnAFlatPotential) {
  // With no neighbours, obstacles or c-agent V ≡ 0: no move is downhill, so both
  // best modes return the start, and the chain is a pure random walk whose mean
  // step is Step·E[ρ] per proposal: 340 · 0.1 · 0.5 = 17 m per axis for the paper.
  const PotentialInputs flat;
  const int seeds = 400;
  for (auto proposal : {SaParams::Proposal::Paper, SaParams::Proposal::Symmetric}) {
    SaParams p;
    p.proposal = proposal;
    Vec2 sum(0, 0), sum_sq(0, 0);
    for (int s = 0; s < seeds; ++s) {
      Rng rng(static_cast<std::uint64_t>(s));
      const AnnealResult r = anneal_detailed({0, 0}, flat, p, rng);
      ASSERT_EQ(r.best, Vec2(0, 0));
      ASSERT_EQ(r.uphill_accepted, 340);  // ΔE = 0 is always accepted
      sum += r.chain_end;
      sum_sq += r.chain_end.cwiseProduct(r.chain_end);
    }
    const Vec2 mean = sum / seeds;
    const Vec2 var = sum_sq / seeds - mean.cwiseProduct(mean);
    const Vec2 standard_error = (var / seeds).cwiseSqrt();
    if (proposal == SaParams::Proposal::Paper) {
      EXPECT_NEAR(mean.x(), 17.0, 0.2);
      EXPECT_NEAR(mean.y(), 17.0, 0.2);
    } else {
      EXPECT_LT(std::abs(mean.x()), 4 * standard_error.x());
      EXPECT_LT(std::abs(mean.y()), 4 * standard_error.y());
      EXPECT_GT(standard_error.x(), 0.01);  // it did move
    }
  }
}

TEST(Anneal, PaperProposalDriftsTheFlockAndSymmetricDoesNot) {
  // The paper's start, the mechanism of its diagonal drift (docs/method-a.md §A.6): every point
  // the paper's chain visits lies in the +x,+y quadrant of the start.
  const std::vector<Vec2> robots = paper_line();
  for (auto proposal : {SaParams::Proposal::Paper, SaParams::Proposal::Symmetric}) {
    SaParams p;
    p.proposal = proposal;
    Vec2 sum(0, 0), sum_sq(0, 0);
    int n = 0;
    for (int s = 0; s < 200; ++s)
      for (std::size_t i = 0; i < robots.size(); ++i) {
        Rng rng(derive_seed(static_cast<std::uint64_t>(s), i));
        const Vec2 d = anneal(robots[i], others_of(robots, i), p, rng) - robots[i];
        if (proposal == SaParams::Proposal::Paper) {
          ASSERT_TRUE(d.x() >= 0 && d.y() >= 0);
        }
        sum += d;
        sum_sq += d.cwiseProduct(d);
        ++n;
      }
    const Vec2 mean = sum / n;
    const Vec2 standard_error = ((sum_sq / n - mean.cwiseProduct(mean)) / n).cwiseSqrt();
    if (proposal == SaParams::Proposal::Paper) {
      EXPECT_GT(mean.x(), 10 * standard_error.x());
      EXPECT_GT(mean.y(), 10 * standard_error.y());
    } else {
      // The configuration is mirror-symmetric in x and (over all five robots) in y.
      EXPECT_LT(std::abs(mean.x()), 4 * standard_error.x());
      EXPECT_LT(std::abs(mean.y()), 4 * standard_error.y());
    }
  }
}

TEST(Anneal, ZeroLevelsReturnTheStart) {
  SaParams p;
  p.t0 = 0.001;  // not above T_min: the while loop never runs
  Rng rng(1);
  int evaluations = -1;
  EXPECT_EQ(anneal({1, 2}, others_of(paper_line(), 0), p, rng, &evaluations), Vec2(1, 2));
  EXPECT_EQ(evaluations, 0);
}

TEST(Anneal, RejectsBadParamsAndStart) {
  Rng rng(1);
  const PotentialInputs none;
  const auto with = [](auto edit) {
    SaParams p;
    edit(p);
    return p;
  };
  EXPECT_THROW(anneal({0, 0}, none, with([](SaParams& p) { p.alpha = 1.0; }), rng), std::invalid_argument);
  EXPECT_THROW(anneal({0, 0}, none, with([](SaParams& p) { p.alpha = 0.0; }), rng), std::invalid_argument);
  EXPECT_THROW(anneal({0, 0}, none, with([](SaParams& p) { p.t_min = 0.0; }), rng), std::invalid_argument);
  EXPECT_THROW(anneal({0, 0}, none, with([](SaParams& p) { p.iterations = 0; }), rng), std::invalid_argument);
  EXPECT_THROW(anneal({0, 0}, none, with([](SaParams& p) { p.step = -0.1; }), rng), std::invalid_argument);
  EXPECT_THROW(anneal({0, 0}, none, with([](SaParams& p) { p.desired_spacing = 0; }), rng), std::invalid_argument);
  EXPECT_THROW(anneal({0, 0}, none, with([](SaParams& p) { p.k_c = -1; }), rng), std::invalid_argument);
  EXPECT_THROW(anneal({kInfinity, 0}, none, SaParams{}, rng), std::invalid_argument);
  try {
    validate_sa_params(with([](SaParams& p) { p.obstacle_range = -2; }));
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("obstacle_range"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("-2"), std::string::npos) << e.what();
  }
}

// ---------------------------------------------------------------------------
// Heading law, eqs. (14)–(16)

// Closed loop of eq. (15) with exact arc motion; returns θ_e = wrap(θ − θ*) at the
// requested times. `feed_forward` false drops the eq. (14) terms, for contrast.
std::vector<double> heading_errors(UnicyclePose pose, double v, const Vec2& target, double k_w, double dt,
                                   const std::vector<double>& times, bool feed_forward = true) {
  std::vector<double> out;
  double t = 0.0;
  for (double until : times) {
    while (t < until - 1e-12) {
      double omega = heading_law(pose, v, target, k_w, 1e-3);
      if (!feed_forward)
        omega = -k_w * wrap_angle(pose.theta - std::atan2(target.y() - pose.y, target.x() - pose.x));
      pose = integrate_arc(pose, v, omega, dt);
      t += dt;
    }
    out.push_back(wrap_angle(pose.theta - std::atan2(target.y() - pose.y, target.x() - pose.x)));
  }
  return out;
}

TEST(HeadingLaw, ErrorDecaysExponentiallyForAFarTarget) {
  const std::vector<double> times = {0.5, 1.0, 2.0, 3.0, 5.0};
  const double theta0 = 2.0;
  const std::vector<double> e = heading_errors({0, 0, theta0}, 0.02, {1000, 0}, 1.0, 1e-3, times);
  for (std::size_t k = 0; k < times.size(); ++k)
    EXPECT_NEAR(e[k], theta0 * std::exp(-times[k]), 3e-3 * theta0) << "t = " << times[k];
}

TEST(HeadingLaw, FeedForwardKeepsTheDecayExponentialNearTheTarget) {
  // A target 3 m away while driving 0.3 m/s across it: the bearing itself turns
  // noticeably, and only the eq. (14) feed-forward keeps θ̇_e = −k_w θ_e (eq. 16).
  const std::vector<double> times = {0.5, 1.0, 2.0, 3.0};
  const UnicyclePose start{0, 0, kPi / 2};
  const Vec2 target(3, 0);
  const double e0 = wrap_angle(start.theta - 0.0);
  const std::vector<double> with = heading_errors(start, 0.3, target, 1.0, 1e-3, times);
  const std::vector<double> without = heading_errors(start, 0.3, target, 1.0, 1e-3, times, false);
  double worst_without = 0.0;
  for (std::size_t k = 0; k < times.size(); ++k) {
    const double ideal = e0 * std::exp(-times[k]);
    EXPECT_NEAR(with[k], ideal, 3e-3 * e0) << "t = " << times[k];
    worst_without = std::max(worst_without, std::abs(without[k] - ideal));
  }
  EXPECT_GT(worst_without, 10 * 3e-3 * e0);  // the tolerance above has teeth
}

TEST(HeadingLaw, SampledAtTheControlPeriodHalvesTheErrorWithUnitGain) {
  // With ω held over Δt = 0.5 s, θ_e(k+1) = (1 − k_w Δt) θ_e(k): k_w = 1/s halves it.
  const std::vector<double> e = heading_errors({0, 0, 1.5}, 1e-4, {1e4, 0}, 1.0, 0.5, {0.5, 1.0, 1.5, 2.0});
  double previous = 1.5;
  for (double now : e) {
    EXPECT_NEAR(now / previous, 0.5, 1e-4);
    previous = now;
  }
}

TEST(HeadingLaw, SignsAndWrap) {
  // Target to the left: turn left (ω > 0); to the right: turn right.
  EXPECT_GT(heading_law({0, 0, 0}, 0.0, {1, 1}, 1.0, 1e-3), 0.0);
  EXPECT_LT(heading_law({0, 0, 0}, 0.0, {1, -1}, 1.0, 1e-3), 0.0);
  EXPECT_NEAR(heading_law({0, 0, 0}, 0.0, {0, 1}, 2.0, 1e-3), 2.0 * kPi / 2, 1e-12);
  // Heading 170°, target at −170°: the short way is +20°, not −340°.
  const double behind = -170.0 * kPi / 180;
  const double omega = heading_law({0, 0, 170.0 * kPi / 180}, 0.0, {std::cos(behind), std::sin(behind)}, 1.0, 1e-3);
  EXPECT_NEAR(omega, 20.0 * kPi / 180, 1e-12);
  // Feed-forward alone: heading straight at the target its bearing does not turn;
  // driving +x at 0.5 m/s with the target 1 m to the left, θ* turns at v/ρ = 0.5 rad/s.
  EXPECT_NEAR(heading_law({0, 0, kPi / 2}, 0.5, {0, 1}, 1.0, 1e-3), 0.0, 1e-12);
  EXPECT_NEAR(heading_law({0, 0, 0}, 0.5, {0, 1}, 0.0, 1e-3), 0.5, 1e-12);
}

TEST(HeadingLaw, GuardNearTheTarget) {
  EXPECT_EQ(heading_law({1, 1, 0.3}, 0.5, {1, 1}, 1.0, 1e-3), 0.0);
  EXPECT_EQ(heading_law({1, 1, 0.3}, 0.5, {1 + 1e-4, 1}, 1.0, 1e-3), 0.0);
  EXPECT_TRUE(std::isfinite(heading_law({1, 1, 0.3}, 0.5, {1 + 2e-3, 1}, 1.0, 1e-3)));
  EXPECT_THROW(heading_law({}, 0.0, {1, 0}, 1.0, 0.0), std::invalid_argument);
  EXPECT_THROW(heading_law({}, 0.0, {1, 0}, -1.0, 1e-3), std::invalid_argument);
}

// ---------------------------------------------------------------------------
// Speed law, eq. (17) and the docs/method-a.md §A.6 option

TEST(SpeedLaw, ConsensusPlusPullSaturated) {
  EXPECT_NEAR(speed_law(0.02, 1.0, 0.003, 0.05), 0.023, 1e-15);
  EXPECT_DOUBLE_EQ(speed_law(0.04, 10.0, 0.003, 0.05), 0.05);  // saturated at v_max
  EXPECT_DOUBLE_EQ(speed_law(-0.1, 1.0, 0.003, 0.05), 0.0);    // never backwards
  EXPECT_DOUBLE_EQ(speed_law(0.02, 0.0, 0.003, 0.05), 0.02);
  EXPECT_DOUBLE_EQ(speed_law(0.02, 1.0, 0.003, 0.0), 0.0);
  // Without cos scaling the heading error is ignored.
  EXPECT_DOUBLE_EQ(speed_law(0.02, 1.0, 0.003, 0.05, kPi, false), speed_law(0.02, 1.0, 0.003, 0.05));
}

TEST(SpeedLaw, CosScaledPull) {
  const double mean = 0.02, dist = 2.0, k_v = 0.005, v_max = 1.0;
  EXPECT_NEAR(speed_law(mean, dist, k_v, v_max, 0.0, true), mean + k_v * dist, 1e-15);
  EXPECT_NEAR(speed_law(mean, dist, k_v, v_max, kPi / 3, true), mean + 0.5 * k_v * dist, 1e-15);
  EXPECT_NEAR(speed_law(mean, dist, k_v, v_max, -kPi / 3, true), mean + 0.5 * k_v * dist, 1e-15);
  EXPECT_NEAR(speed_law(mean, dist, k_v, v_max, kPi / 2, true), mean, 1e-15);
  EXPECT_DOUBLE_EQ(speed_law(mean, dist, k_v, v_max, 2.5, true), mean);  // facing away: no pull
  EXPECT_DOUBLE_EQ(speed_law(mean, dist, k_v, v_max, kPi, true), mean);
}

TEST(SpeedLaw, RejectsBadInput) {
  EXPECT_THROW(speed_law(0.0, -1.0, 0.003, 0.05), std::invalid_argument);
  EXPECT_THROW(speed_law(0.0, 1.0, -0.003, 0.05), std::invalid_argument);
  EXPECT_THROW(speed_law(0.0, 1.0, 0.003, -0.05), std::invalid_argument);
  EXPECT_THROW(speed_law(std::numeric_limits<double>::quiet_NaN(), 1.0, 0.003, 0.05), std::invalid_argument);
}

}  // namespace
}  // namespace flocksim
