// A generated family of Method A starts (lines, grids, Vs, random disks; 3–30
// robots; spacings 0.8–1.2 m; with and without obstacles), for the contact-rate
// tests of test_method_a.cpp and the measurements of docs/method-a.md §10.
#pragma once

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "flocksim/batch.hpp"
#include "flocksim/core.hpp"
#include "flocksim/scenario.hpp"

namespace method_a_family {

struct Case {
  std::string yaml;   ///< the scenario text
  std::string label;  ///< shape, count, obstacles: for failure messages
};

/// Formation of `n` robots, spacing `s` (m), centred near the origin, unrotated.
inline std::vector<Eigen::Vector2d> formation(int shape, int n, double s, flocksim::Rng& rng) {
  std::vector<Eigen::Vector2d> p;
  switch (shape) {
    case 0:  // a line across the direction of travel
      for (int i = 0; i < n; ++i) p.emplace_back(0.0, s * (i - 0.5 * (n - 1)));
      break;
    case 1: {  // a grid, as square as n allows
      const int cols = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(n))));
      for (int i = 0; i < n; ++i) p.emplace_back(s * (i / cols), s * (i % cols));
      break;
    }
    case 2:  // a V opening backwards: the apex leads
      p.emplace_back(0.0, 0.0);
      for (int i = 1; i < n; ++i) {
        const int k = (i + 1) / 2;
        const double side = i % 2 ? 1.0 : -1.0;
        p.emplace_back(-s * k * std::cos(std::numbers::pi / 4), side * s * k * std::sin(std::numbers::pi / 4));
      }
      break;
    default: {  // a random disk, no two robots closer than s
      const double radius = 0.75 * s * std::sqrt(static_cast<double>(n)) + s;
      for (int tries = 0; static_cast<int>(p.size()) < n && tries < 100000; ++tries) {
        const double r = radius * std::sqrt(rng.uniform()), a = rng.uniform(0.0, 2.0 * std::numbers::pi);
        const Eigen::Vector2d q(r * std::cos(a), r * std::sin(a));
        bool ok = true;
        for (const auto& o : p) ok = ok && (q - o).norm() >= s;
        if (ok) p.push_back(q);
      }
      break;
    }
  }
  return p;
}

/// Periods (of dt = 0.5 s) a flock of `n` robots whose farthest robot starts `extent` m from the
/// centroid needs to contract and then align, at least `min_steps`. Measured on the family in
/// flocksim mode (docs/method-a.md §11, "The horizon question"): the flock's radius closes at
/// 7–23 mm/s while it contracts (7 mm/s the slowest, the 22-robot line), it packs to a radius
/// of about 0.5 m·√n, and the headings agree within about 100 periods after it has.
inline int contraction_horizon(int n, double extent, int min_steps) {
  constexpr double kClosing = 0.007;      // m/s: the slowest measured closing speed of the radius
  constexpr double kPacked = 0.5;         // m: packed radius / √n, measured
  constexpr double kDt = 0.5;             // s per period, the family's dt
  constexpr int kSettle = 100;            // periods from contracted to aligned, measured
  const double to_close = std::max(0.0, extent - kPacked * std::sqrt(static_cast<double>(n)));
  return std::max(min_steps, static_cast<int>(std::ceil(to_close / (kClosing * kDt))) + kSettle);
}

/// `count` cases drawn from `seed`; every fourth case of each shape has up to 30 robots,
/// the others 3–10; odd cases have obstacles; cases alternate the paper's and the
/// symmetric proposal (the paper's drifts the flock toward +x,+y, onto the obstacles).
/// Each case runs `max_steps` periods, or, with `scale_horizon`, contraction_horizon(n, extent, max_steps).
inline std::vector<Case> generate(int count, std::uint64_t seed, int max_steps, const std::string& extra_sa = "",
                                  bool scale_horizon = false) {
  static const char* kShape[] = {"line", "grid", "V", "disk"};
  flocksim::Rng rng(seed);
  std::vector<Case> out;
  for (int c = 0; c < count; ++c) {
    const int shape = c % 4;
    const bool big = (c / 4) % 4 == 3;
    const int n = big ? 11 + static_cast<int>(rng.uniform() * 20.0) : 3 + static_cast<int>(rng.uniform() * 8.0);
    const double s = rng.uniform(0.8, 1.2);
    const bool obstacles = c % 2 == 1;
    const bool paper_proposal = (c / 2) % 2 == 0;
    const double rot = rng.uniform(-std::numbers::pi / 4, std::numbers::pi / 4);
    std::vector<Eigen::Vector2d> p = formation(shape, n, s, rng);
    Eigen::Vector2d centre = Eigen::Vector2d::Zero();
    for (auto& q : p) q = Eigen::Rotation2Dd(rot) * q;
    for (const auto& q : p) centre += q / static_cast<double>(p.size());
    for (auto& q : p) q -= centre;
    double extent = 0.0;
    for (const auto& q : p) extent = std::max(extent, q.norm());

    std::string positions, obstacles_yaml;
    for (const auto& q : p) positions += fmt::format("{}[{:.4f}, {:.4f}]", positions.empty() ? "" : ", ", q.x(), q.y());
    if (obstacles) {
      // Two to four obstacles on the flock's way (+x,+y), clear of every robot by 1 m.
      const int k = 2 + static_cast<int>(rng.uniform() * 3.0);
      for (int o = 0, tries = 0; o < k && tries < 1000; ++tries) {
        const double a = rng.uniform(0.0, std::numbers::pi / 2);
        const double d = extent + rng.uniform(1.5, 4.0);
        const Eigen::Vector2d at(d * std::cos(a), d * std::sin(a));
        const double size = rng.uniform(0.3, 0.7);
        bool clear = true;
        for (const auto& q : p) clear = clear && (q - at).norm() > size + 1.0;
        if (!clear) continue;
        const int kind = static_cast<int>(rng.uniform() * 3.0);
        if (kind == 0)
          obstacles_yaml += fmt::format("    - circle: {{center: [{:.3f}, {:.3f}], radius: {:.3f}}}\n", at.x(), at.y(), size);
        else
          obstacles_yaml += fmt::format(
              "    - regular_polygon: {{center: [{:.3f}, {:.3f}], circumradius: {:.3f}, sides: {}, rotation_deg: {:.1f}}}\n",
              at.x(), at.y(), size, kind == 1 ? 4 : 6, rng.uniform(0.0, 90.0));
        ++o;
      }
    }
    const int steps = scale_horizon ? contraction_horizon(n, extent, max_steps) : max_steps;
    Case cs;
    cs.label = fmt::format("case {}: {} of {} robots, spacing {:.2f} m, {} proposal, {}", c, kShape[shape], n, s,
                           paper_proposal ? "paper" : "symmetric", obstacles ? "obstacles" : "no obstacles");
    if (scale_horizon) cs.label += fmt::format(", {} periods", steps);
    cs.yaml = fmt::format(
        "name: family-{}\ncontroller: sa_flocking\nseed: {}\ntime: {{dt: 0.5, max_steps: {}}}\n"
        "world:\n  contact: resolve\n{}"
        "swarm:\n  count: {}\n  body_radius: 0.165\n  process_noise_sigma: 0.0\n"
        "  deployment:\n    positions: [{}]\n    heading_deg: {:.1f}\n    initial_speed: 0.02\n"
        "sa_flocking:\n  proposal: {}\n  best: {}\n{}",
        c, 1000 + c, steps, obstacles_yaml.empty() ? "" : "  obstacles:\n" + obstacles_yaml, n, positions,
        rot * 180.0 / std::numbers::pi, paper_proposal ? "paper" : "symmetric", paper_proposal ? "paper" : "true-best",
        extra_sa);
    out.push_back(std::move(cs));
  }
  return out;
}

struct Tally {
  int runs = 0;
  int robot_contact_runs = 0;     ///< runs with any robot–robot contact
  int obstacle_contact_runs = 0;  ///< runs with any robot–obstacle contact
  double min_interrobot = flocksim::kInfinity;  ///< m
  std::vector<std::string> failures;            ///< labels of runs with robot contact
  std::vector<double> spreads;                  ///< final heading spread of every run, deg
  std::vector<double> radii;                    ///< final cohesion radius of every run (farthest robot from the centroid), m
  std::vector<double> clusters;                 ///< final largest cluster of every run, fraction of the swarm
  std::vector<double> speeds;                   ///< final mean speed of every run, m/s
  std::vector<std::string> misaligned;          ///< labels of runs ending above 15°
  int aligned(double limit_deg = 15.0) const {
    return static_cast<int>(std::count_if(spreads.begin(), spreads.end(), [&](double s) { return s <= limit_deg; }));
  }
  double median_spread() const {
    std::vector<double> s = spreads;
    if (s.empty()) return 0.0;
    std::sort(s.begin(), s.end());
    return s.size() % 2 ? s[s.size() / 2] : 0.5 * (s[s.size() / 2 - 1] + s[s.size() / 2]);
  }
};

/// Runs every case `seeds` times (run_batch on `threads` threads) with `overrides` (--set style).
inline Tally run(const std::vector<Case>& cases, int seeds, int threads, const std::vector<std::string>& overrides) {
  Tally t;
  for (const Case& c : cases) {
    std::vector<flocksim::ScenarioOverride> parsed;
    for (const std::string& o : overrides) parsed.push_back(flocksim::parse_override(o));
    const flocksim::Scenario s = flocksim::load_scenario_text(c.yaml, c.label, parsed);
    const flocksim::McSummary mc = flocksim::run_batch(s, seeds, s.seed, threads);
    for (const auto& r : mc.per_run) {
      ++t.runs;
      t.min_interrobot = std::min(t.min_interrobot, r.min_interrobot);
      if (r.collisions > 0) ++t.obstacle_contact_runs;
      const double spread = r.value_of("heading_spread_deg_final");
      t.spreads.push_back(spread);
      t.radii.push_back(r.value_of("swarm_cohesion_radius_final_m"));
      t.clusters.push_back(r.value_of("swarm_largest_cluster_final"));
      t.speeds.push_back(r.value_of("mean_speed_final_mps"));
      if (spread > 15.0) t.misaligned.push_back(fmt::format("{} seed {} {:.1f}°", c.label, r.seed, spread));
      if (r.robot_contacts > 0) {
        ++t.robot_contact_runs;
        t.failures.push_back(fmt::format("{} seed {} min {:.3f} m", c.label, r.seed, r.min_interrobot));
      }
    }
  }
  return t;
}

}  // namespace method_a_family
