#include "methods/sa_flocking/sa_flocking.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

#include "methods/sa_flocking/alpha_enclosure.hpp"

namespace flocksim {

namespace {

[[noreturn]] void bad(const std::string& what, double value) {
  std::ostringstream message;
  message << what << ", got " << value;
  throw std::invalid_argument(message.str());
}

bool finite_positive(double x) { return std::isfinite(x) && x > 0.0; }

// Distance as the potentials evaluate it: NaN and negative distances are caller
// bugs; the clamps keep d²/r², 1/r and (r − d)² finite.
double potential_distance(double r, const char* who) {
  if (std::isnan(r) || r < 0.0) bad(std::string(who) + ": distance r must be >= 0", r);
  return std::clamp(r, kMinPotentialDistance, kMaxPotentialDistance);
}

// Below this exponent exp(x) <= e^-40 ≈ 4.2e-18 (glibc's exp is within 1 ulp).
constexpr double kNegligibleExponent = -40.0;
// A uniform draw at or above this is certainly >= exp(x) for x < kNegligibleExponent.
constexpr double kNegligibleUniform = 1e-17;

// Metropolis test exp(x) > u of Algorithm 1 line 11 (x = −ΔE/T <= 0, u ∈ [0, 1)),
// with the same outcome as evaluating it. At low temperatures most uphill
// proposals have x far below −40, where exp is negligible (and, past −708,
// takes libm's slow underflow path) yet cannot beat any u >= 1e-17.
inline bool metropolis_accepts(double x, double u) {
  if (x < kNegligibleExponent && u >= kNegligibleUniform) return false;
  return std::exp(x) > u;
}

// ΔE above which the Metropolis exponent −ΔE/T is certainly below kNegligibleExponent,
// for T > 0: 41·T (the extra 1 covers every rounding of ΔE/T with room to spare).
inline double hopeless_delta(double temperature) { return (1.0 - kNegligibleExponent) * temperature; }
// Smallest d_r (m) for which no eq. (5) term can be negative: eq. (5) is >= 2 + 2 ln d_r.
constexpr double kMinBoundedSpacing = 0.5;

}  // namespace

void validate_sa_params(const SaParams& p) {
  if (!finite_positive(p.desired_spacing)) bad("SaParams.desired_spacing must be finite and > 0", p.desired_spacing);
  if (!finite_positive(p.obstacle_range)) bad("SaParams.obstacle_range must be finite and > 0", p.obstacle_range);
  if (!(p.obstacle_surface_offset >= 0.0) || !std::isfinite(p.obstacle_surface_offset))
    bad("SaParams.obstacle_surface_offset must be finite and >= 0", p.obstacle_surface_offset);
  if (!finite_positive(p.t0)) bad("SaParams.t0 must be finite and > 0", p.t0);
  if (!finite_positive(p.t_min)) bad("SaParams.t_min must be finite and > 0", p.t_min);
  if (!(p.alpha > 0.0 && p.alpha < 1.0)) bad("SaParams.alpha must be in (0, 1)", p.alpha);
  if (p.iterations < 1) bad("SaParams.iterations must be >= 1", p.iterations);
  if (!finite_positive(p.step)) bad("SaParams.step must be finite and > 0", p.step);
  if (!std::isfinite(p.k_c) || p.k_c < 0.0) bad("SaParams.k_c must be finite and >= 0", p.k_c);
}

namespace {

// eq. (5) at a distance already clamped by potential_distance.
inline double inter_robot_term(double rr, double d_r) {
  const double ratio = d_r / rr;
  const double s = rr - d_r;
  const double u = s * s;  // (r − d_r)², at most 1e200 after the distance clamp
  // eq. (5). ln r² is formed as 2 ln r so that a tiny r cannot underflow r² to 0.
  double exp_term;
  if (u <= kMaxPotentialExponent) {
    exp_term = std::exp(u);
  } else {
    // exp would overflow at u ≈ 709.8. A constant cap would make V flat there and
    // hide every other term; this continuation keeps the value and slope of exp at
    // u_max, still grows with r (so a far robot is still pulled back) and stays
    // below e^600·(1 + 461) ≈ 1.7e263, so sums over any realistic A_i stay finite.
    exp_term = std::exp(kMaxPotentialExponent) * (1.0 + std::log1p(u - kMaxPotentialExponent));
  }
  return ratio * ratio + 2.0 * std::log(rr) + exp_term;
}

// eq. (8) at a distance already clamped; inv_d_s is 1/d_s, formed once.
inline double obstacle_term(double rr, double d_s, double inv_d_s) {
  if (rr >= d_s) return 0.0;
  const double g = 1.0 / rr - inv_d_s;
  return g * g;
}

// V_i at a point: exactly `value` when `exact`, else within ± error of it.
struct Energy {
  double value = 0.0;
  double error = 0.0;
  bool exact = true;
  static Energy exactly(double v) { return {v, 0.0, true}; }
  double lower() const { return value - error; }
  double upper() const { return value + error; }
};

// V_i of one PotentialInputs, laid out for the ~340 evaluations of one search:
// coordinates in contiguous arrays, empty obstacle groups dropped, parameters
// checked and 1/d_s formed once. Every exact value is bit-identical to the direct
// reading of eqs. (6)–(10): the same operations on the same operands in the
// same order (the golden summaries and test_sa_flocking check this).
class PreparedPotential {
 public:
  PreparedPotential(const PotentialInputs& inputs, const SaParams& params)
      : d_r_(params.desired_spacing),
        d_s_(params.obstacle_range),
        offset_(params.obstacle_surface_offset),
        k_c_(params.k_c) {
    const std::size_t n = n_ = inputs.neighbours.size();
    if (n > 0 && !finite_positive(d_r_)) bad("inter_robot_potential: d_r must be finite and > 0", d_r_);
    nx_.reserve(n);
    ny_.reserve(n);
    for (const Eigen::Vector2d& rj : inputs.neighbours) {
      nx_.push_back(rj.x());
      ny_.push_back(rj.y());
    }
    for (const auto& group : inputs.obstacle_point_groups) {
      if (group.empty()) continue;
      if (!finite_positive(d_s_)) bad("obstacle_potential: d_s must be finite and > 0", d_s_);
      for (const Eigen::Vector2d& q : group) {
        qx_.push_back(q.x());
        qy_.push_back(q.y());
      }
      group_end_.push_back(qx_.size());
    }
    inv_d_s_ = 1.0 / d_s_;
    c_on_ = inputs.c_agent.has_value() && k_c_ > 0.0;
    if (c_on_) {
      cx_ = inputs.c_agent->x();
      cy_ = inputs.c_agent->y();
    }
    // enclose_alpha reads whole vectors; the padding is any finite point, never summed.
    nx_.resize(enclosure_padding(n), 0.0);
    ny_.resize(enclosure_padding(n), 0.0);
    bounded_ = d_r_ >= kMinBoundedSpacing && (!c_on_ || (std::isfinite(cx_) && std::isfinite(cy_)));
  }

  // Whether V_i >= V_β holds for every point: no eq. (5) or c-agent term is negative.
  bool bounded() const { return bounded_; }

  // V_i at (x, y), m. Exactly evaluate_potential's arithmetic.
  PotentialValue at(double x, double y) const {
    PotentialValue v;
    // eq. (6): sum of eq. (5) over the neighbour set, distances from the candidate.
    for (std::size_t j = 0; j < n_; ++j) v.alpha += neighbour_term(x, y, j);
    v.beta = beta_at(x, y);
    v.total = v.alpha + v.beta;  // eq. (10)
    if (c_on_) v.total += c_term(x, y);
    return v;
  }

  // eq. (9): per obstacle, the β-agent of eq. (7) is its sensed point nearest to (x, y).
  double beta_at(double x, double y) const {
    double beta = 0.0;
    std::size_t i = 0;
    for (const std::size_t end : group_end_) {
      double nearest_sq = kInfinity;
      for (; i < end; ++i) {
        const double dx = x - qx_[i];
        const double dy = y - qy_[i];
        nearest_sq = std::min(nearest_sq, dx * dx + dy * dy);
      }
      // potential_distance: the max keeps it >= 0 and it is never NaN (std::min drops NaN distances).
      const double r = std::max(0.0, std::sqrt(nearest_sq) - offset_);
      beta += obstacle_term(std::clamp(r, kMinPotentialDistance, kMaxPotentialDistance), d_s_, inv_d_s_);
    }
    return beta;
  }

  // V_i(x, y).total as an interval (alpha_enclosure.hpp), or exactly where the
  // enclosure does not apply; `beta` is beta_at(x, y). β and the c-agent term are exact.
  Energy enclose(double x, double y, double beta) const {
    const AlphaEnclosure alpha = enclose_alpha(nx_.data(), ny_.data(), n_, x, y, d_r_);
    if (!alpha.valid) return Energy::exactly(at(x, y).total);
    double total = alpha.value + beta;
    double magnitude = alpha.magnitude + std::abs(beta);
    if (c_on_) {
      const double c = c_term(x, y);
      total += c;
      magnitude += c;
    }
    if (!std::isfinite(total)) return Energy::exactly(at(x, y).total);
    // The two additions above and the exact evaluation's two round by at most 2^-53 of the
    // magnitude each, and lower()/upper() once more: 8 of them covers all.
    return {total, alpha.error + 8.0 * 0x1p-53 * magnitude, false};
  }

 private:
  // eq. (5) for neighbour j from (x, y).
  double neighbour_term(double x, double y, std::size_t j) const {
    const double dx = x - nx_[j];
    const double dy = y - ny_[j];
    const double r = std::sqrt(dx * dx + dy * dy);
    if (std::isnan(r)) bad("inter_robot_potential: distance r must be >= 0", r);
    return inter_robot_term(std::clamp(r, kMinPotentialDistance, kMaxPotentialDistance), d_r_);
  }

  // Optional group objective (docs/method-a.md §A.5): attraction k_c·‖p − r_c‖² to the virtual c-agent.
  double c_term(double x, double y) const {
    const double dx = x - cx_;
    const double dy = y - cy_;
    return k_c_ * (dx * dx + dy * dy);
  }

  double d_r_, d_s_, inv_d_s_ = 0.0, offset_, k_c_;
  std::size_t n_ = 0;                   // neighbours
  std::vector<double> nx_, ny_;         // neighbour positions, m, then enclose_alpha's padding
  std::vector<double> qx_, qy_;         // sensed obstacle points, grouped, m
  std::vector<std::size_t> group_end_;  // one past each (non-empty) group's last point
  bool c_on_ = false;
  double cx_ = 0.0, cy_ = 0.0;  // c-agent, m
  bool bounded_ = false;         // V_β is a lower bound of V_i
};

// A point of the search and V_i there: exact once `exact` is set, else within
// ± error of value (PreparedPotential::enclose).
struct SearchPoint {
  double x = 0.0, y = 0.0;
  Energy energy;
};

// Algorithm 1's comparisons on SearchPoints: each decided by the intervals when
// they decide it, else by the exact energies, evaluated then (and kept). So every
// outcome is the exact evaluation's.
class Comparisons {
 public:
  // `exact_evaluations` counts the exact evaluations these comparisons needed.
  Comparisons(const PreparedPotential& potential, int& exact_evaluations)
      : potential_(potential), exact_evaluations_(exact_evaluations) {}

  // V(a) < V(b), as the exact energies compare.
  bool less(SearchPoint& a, SearchPoint& b) const {
    if (a.energy.upper() < b.energy.lower()) return true;
    if (a.energy.lower() > b.energy.upper()) return false;
    return exact(a) < exact(b);
  }

  // Line 11 for the uphill (or level) candidate c from the current point k: the
  // outcome of metropolis_accepts(−(V(c) − V(k))/T, u) on the exact energies.
  bool accepts(SearchPoint& c, SearchPoint& k, double temperature, double u) const {
    if (!c.energy.exact || !k.energy.exact) {
      // ΔE's interval, widened by the subtraction's rounding; x = −ΔE/T rounds monotonically.
      const double slack = 0x1p-52 * (std::abs(c.energy.value) + std::abs(k.energy.value));
      const double x_high = -(c.energy.lower() - k.energy.upper() - slack) / temperature;
      const double x_low = -(c.energy.upper() - k.energy.lower() + slack) / temperature;
      // libm's exp is within 0.52 ulp: the 1e-14 margins cover it at both ends.
      if (x_high < kNegligibleExponent && u >= kNegligibleUniform) return false;
      if (std::exp(x_high) * (1.0 + 1e-14) < u) return false;
      if (x_low >= kNegligibleExponent || u < kNegligibleUniform) {
        const double surely = std::exp(x_low);
        if (surely > u * (1.0 + 1e-14) && surely > 1e-300) return true;
      }
    }
    return metropolis_accepts(-(exact(c) - exact(k)) / temperature, u);
  }

  double exact(SearchPoint& p) const {
    if (!p.energy.exact) {
      p.energy = Energy::exactly(potential_.at(p.x, p.y).total);
      ++exact_evaluations_;
    }
    return p.energy.value;
  }

 private:
  const PreparedPotential& potential_;
  int& exact_evaluations_;
};

}  // namespace

double inter_robot_potential(double r, double d_r) {
  if (!finite_positive(d_r)) bad("inter_robot_potential: d_r must be finite and > 0", d_r);
  return inter_robot_term(potential_distance(r, "inter_robot_potential"), d_r);
}

double obstacle_potential(double r, double d_s) {
  if (!finite_positive(d_s)) bad("obstacle_potential: d_s must be finite and > 0", d_s);
  return obstacle_term(potential_distance(r, "obstacle_potential"), d_s, 1.0 / d_s);
}

PotentialValue evaluate_potential(const Eigen::Vector2d& p, const PotentialInputs& inputs, const SaParams& params) {
  return PreparedPotential(inputs, params).at(p.x(), p.y());
}

AnnealResult anneal_detailed(const Eigen::Vector2d& start, const PotentialInputs& inputs, const SaParams& params,
                             Rng& rng) {
  validate_sa_params(params);
  if (!std::isfinite(start.x()) || !std::isfinite(start.y()))
    throw std::invalid_argument("anneal: start position must be finite");

  const bool paper_proposal = params.proposal == SaParams::Proposal::Paper;
  const bool paper_best = params.best == SaParams::Best::Paper;
  PreparedPotential potential(inputs, params);  // once per search, not per candidate

  AnnealResult out;
  const Comparisons compare(potential, out.exact_evaluations);
  // Lines 3–4: r_best ← r_i, r̃ ← r_i (the search starts where the robot is, not at random).
  SearchPoint current{start.x(), start.y(), Energy::exactly(potential.at(start.x(), start.y()).total)};
  SearchPoint best = current;
  out.start_energy = current.energy.value;

  // Line 5, read as "while T > T_min" (docs/method-a.md §A.4): Table 1 gives 17 levels.
  for (double temperature = params.t0; temperature > params.t_min; temperature *= params.alpha) {
    ++out.temperature_levels;
    for (int n = 0; n < params.iterations; ++n) {
      // eq. (13): r_new = r̃ + Step·[ρ1, ρ2]ᵀ; ρ1 is drawn before ρ2.
      const double rho1 = paper_proposal ? rng.uniform() : rng.uniform(-1.0, 1.0);
      const double rho2 = paper_proposal ? rng.uniform() : rng.uniform(-1.0, 1.0);
      SearchPoint candidate{current.x + params.step * rho1, current.y + params.step * rho2, {}};
      ++out.evaluations;
      // Near an obstacle most uphill proposals at low temperature are hopeless from
      // V_β alone: U of line 11, drawn here in its usual place, settles them.
      const double beta = potential.beta_at(candidate.x, candidate.y);
      double u = -1.0;  // not drawn yet
      if (potential.bounded() && beta - current.energy.upper() > hopeless_delta(temperature)) {
        u = rng.uniform();
        if (u >= kNegligibleUniform) {
          ++out.rejected;
          continue;
        }
      }
      candidate.energy = potential.enclose(candidate.x, candidate.y, beta);
      if (candidate.energy.exact) ++out.exact_evaluations;

      // Energies are finite by construction; should one ever not be, a NaN is
      // never taken and two infinities are compared, never subtracted.
      const Energy& e = candidate.energy;
      const bool same_infinity = std::isinf(e.value) && current.energy.exact && e.value == current.energy.value;
      if (e.exact && (std::isnan(e.value) || same_infinity)) {
        ++out.rejected;
        continue;
      }
      if (compare.less(candidate, current)) {
        // Lines 8–10: a downhill move (ΔE < 0, eq. (12)) is always taken.
        current = candidate;
        ++out.downhill_moves;
        // Line 10 stores r̃ on every downhill move; true-best only on a new minimum.
        // (Uphill and rejected proposals can never be a new minimum: they are ≥ V(r̃) ≥ min.)
        if (paper_best || compare.less(current, best)) best = current;
        continue;
      }
      // Lines 11–12: Metropolis acceptance of an uphill (or level) move, ΔE ≥ 0.
      if (u < 0.0) u = rng.uniform();
      if (compare.accepts(candidate, current, temperature, u)) {
        current = candidate;
        ++out.uphill_accepted;
      } else {
        ++out.rejected;
      }
    }
  }
  out.best = {best.x, best.y};
  out.best_energy = compare.exact(best);
  out.chain_end = {current.x, current.y};
  return out;  // line 14: r*_i ← r_best
}

Eigen::Vector2d anneal(const Eigen::Vector2d& start, const PotentialInputs& inputs, const SaParams& params, Rng& rng,
                       int* evaluations) {
  const AnnealResult result = anneal_detailed(start, inputs, params, rng);
  if (evaluations != nullptr) *evaluations = result.evaluations;
  return result.best;
}

double heading_law(const UnicyclePose& pose, double v, const Eigen::Vector2d& target, double k_w, double rho_min) {
  if (!std::isfinite(k_w) || k_w < 0.0) bad("heading_law: k_w must be finite and >= 0", k_w);
  if (!finite_positive(rho_min)) bad("heading_law: rho_min must be finite and > 0", rho_min);
  const double dx = pose.x - target.x();
  const double dy = pose.y - target.y();
  const double rho_sq = dx * dx + dy * dy;
  // At the target the bearing θ* is undefined and eq. (14) divides by ρ² → 0:
  // keep the heading. The negated test also catches a NaN distance.
  if (!(std::sqrt(rho_sq) >= rho_min)) return 0.0;
  const double bearing = std::atan2(-dy, -dx);  // θ* = atan2(y* − y, x* − x)
  const double dbearing_dx = -dy / rho_sq;      // eq. (14)
  const double dbearing_dy = dx / rho_sq;       // eq. (14)
  // eq. (15): the feed-forward is θ̇* along the robot's own motion (ẋ = v cos θ,
  // ẏ = v sin θ, docs/method-a.md §A.5), so that θ̇_e = −k_w θ_e for a fixed target.
  return -k_w * wrap_angle(pose.theta - bearing) +
         v * (dbearing_dx * std::cos(pose.theta) + dbearing_dy * std::sin(pose.theta));
}

double speed_law(double mean_neighbour_speed, double distance_to_target, double k_v, double v_max,
                 double heading_error, bool cos_scaled) {
  if (!std::isfinite(mean_neighbour_speed)) bad("speed_law: mean_neighbour_speed must be finite", mean_neighbour_speed);
  if (!std::isfinite(distance_to_target) || distance_to_target < 0.0)
    bad("speed_law: distance_to_target must be finite and >= 0", distance_to_target);
  if (!std::isfinite(k_v) || k_v < 0.0) bad("speed_law: k_v must be finite and >= 0", k_v);
  if (!std::isfinite(v_max) || v_max < 0.0) bad("speed_law: v_max must be finite and >= 0", v_max);
  if (cos_scaled && !std::isfinite(heading_error)) bad("speed_law: heading_error must be finite", heading_error);
  // eq. (17): consensus on the neighbours' speeds plus a pull growing with ‖δr_i‖.
  double pull = k_v * distance_to_target;
  // docs/method-a.md §A.6 option: no extra speed while facing away from r*, so a robot turns
  // before it accelerates instead of running past its target.
  if (cos_scaled) pull *= std::max(0.0, std::cos(heading_error));
  return std::clamp(mean_neighbour_speed + pull, 0.0, v_max);
}

}  // namespace flocksim
