// Method A's mathematics (Cheng & Wang 2020, docs/method-a.md §A.3–A.5): the potentials, the
// simulated-annealing search of the desired position (Algorithm 1) and the motion
// laws. Pure functions of their arguments: no world, no engine, no controller
// state — the controller (sa_flocking_controller.hpp) composes them.
#pragma once

#include <optional>
#include <vector>

#include "flocksim/core.hpp"
#include "flocksim/unicycle.hpp"

namespace flocksim {

/// Parameters of the potentials and of Algorithm 1 (paper Table 1 converted to m).
struct SaParams {
  /// How a proposal steps from the current point (docs/method-a.md §A.4).
  enum class Proposal {
    Paper,      ///< ρ ∈ U[0, 1): every step goes toward +x, +y (the paper's drift)
    Symmetric,  ///< ρ ∈ U[−1, 1): unbiased
  };
  /// Which point Algorithm 1 returns (docs/method-a.md §A.4).
  enum class Best {
    Paper,     ///< the point reached by the last downhill move (paper line 10), else the start
    TrueBest,  ///< the lowest-V point visited (the start included)
  };

  double desired_spacing = 1.0;  ///< d_r of eq. (5), m, > 0 (Table 1: 1000 mm)
  /// d_s of eq. (8): robot-centre-to-sensed-point distance below which V_ik acts, m, > 0 (Table 1: 1000 mm)
  double obstacle_range = 1.0;
  double t0 = 100.0;             ///< initial temperature T0, energy units, > 0
  double t_min = 0.001;          ///< the search runs while T > T_min, > 0
  double alpha = 0.5;            ///< cooling factor T ← α·T, in (0, 1)
  int iterations = 20;           ///< N_iter proposals per temperature level, >= 1
  double step = 0.1;             ///< Step of eq. (13), m, > 0 (Table 1: 100 mm)
  Proposal proposal = Proposal::Symmetric;  ///< proposal distribution (paper reproduction: Paper)
  Best best = Best::TrueBest;               ///< returned point (paper reproduction: Paper)
  double k_c = 0.0;  ///< c-agent attraction gain of the k_c·‖p − r_c‖² term, 1/m², >= 0; 0 = off
  /// Subtracted from every robot–obstacle distance before eq. (8), m, >= 0: 0 measures from the
  /// robot's centre (the paper); the body radius measures from its surface (obstacle_distance: surface).
  double obstacle_surface_offset = 0.0;
};

/// Throws std::invalid_argument naming the field and its value when `params` is out of range.
void validate_sa_params(const SaParams& params);

/// Distances below this are evaluated as this, m (keeps d_r²/r² and 1/r finite at r = 0).
inline constexpr double kMinPotentialDistance = 1e-9;
/// Distances above this are evaluated as this, m (keeps every term finite even for r = ∞).
inline constexpr double kMaxPotentialDistance = 1e100;
/// Largest exponent (r − d_r)² evaluated exactly in eq. (5) (e^600 ≈ 3.8e260); beyond
/// it the term continues finitely and increasingly (see inter_robot_potential).
inline constexpr double kMaxPotentialExponent = 600.0;

/// V_ij(r) = d_r²/r² + ln r² + exp((r − d_r)²), eq. (5); r, d_r in m (d_r > 0), result
/// dimensionless. Exact for kMinPotentialDistance ≤ r and (r − d_r)² ≤ kMaxPotentialExponent;
/// r below the minimum counts as the minimum, and past the exponent limit the exp term
/// becomes e^u_max·(1 + ln(1 + u − u_max)), u = (r − d_r)², which is C¹, still increasing
/// in r and at most ~3e263, so sums stay finite. Throws std::invalid_argument for NaN or
/// negative r, or d_r not finite and > 0.
double inter_robot_potential(double r, double d_r);

/// V_ik(r) = (1/r − 1/d_s)² for r < d_s, else 0, eq. (8); r, d_s in m (d_s > 0), r below
/// kMinPotentialDistance counts as that (so the value is finite, ~1e18, at r = 0).
/// Throws std::invalid_argument for NaN or negative r, or d_s not finite and > 0.
double obstacle_potential(double r, double d_s);

/// What robot i knows when it evaluates V_i: world-frame positions, m.
struct PotentialInputs {
  std::vector<Eigen::Vector2d> neighbours;  ///< r_j of every j ∈ A_i (the last shared positions)
  /// Obstacle points sensed this period, one group per obstacle k ∈ O_i (empty groups are skipped).
  std::vector<std::vector<Eigen::Vector2d>> obstacle_point_groups;
  std::optional<Eigen::Vector2d> c_agent;  ///< r_c of the virtual c-agent, when the group objective is on
};

/// V_i at one point, dimensionless.
struct PotentialValue {
  double alpha = 0.0;  ///< V_α^i, eq. (6)
  double beta = 0.0;   ///< V_β^i, eq. (9)
  double total = 0.0;  ///< V_i = V_α + V_β, eq. (10), plus k_c·‖p − r_c‖² when a c-agent is given
};

/// V_i evaluated at candidate position p (m): eqs. (6), (9), (10) with distances from p —
/// ‖p − r_j‖ to each neighbour and, per obstacle group, the distance from p to its
/// nearest sensed point (docs/method-a.md §A.3) — plus k_c·‖p − r_c‖². Always finite for finite input.
PotentialValue evaluate_potential(const Eigen::Vector2d& p, const PotentialInputs& inputs, const SaParams& params);

/// Everything one run of Algorithm 1 did, for logs and tests.
struct AnnealResult {
  Eigen::Vector2d best{0, 0};       ///< r*_i, the returned desired position, m
  Eigen::Vector2d chain_end{0, 0};  ///< r̃_i when the search stopped, m
  double start_energy = 0.0;        ///< V_i(start)
  double best_energy = 0.0;         ///< V_i(best)
  int evaluations = 0;              ///< candidates evaluated (= levels · N_iter; V_i(start) not counted)
  int temperature_levels = 0;       ///< temperatures visited (17 for Table 1)
  int downhill_moves = 0;           ///< proposals with ΔE < 0 (always taken)
  int uphill_accepted = 0;          ///< proposals with ΔE ≥ 0 taken because exp(−ΔE/T) > U(0, 1)
  int rejected = 0;                 ///< proposals not taken
  /// V_i evaluated exactly (libm's exp and log) besides V_i(start): where the enclosure of
  /// alpha_enclosure.hpp could not decide a comparison, or did not apply
  int exact_evaluations = 0;
};

/// Algorithm 1 (docs/method-a.md §A.4) from `start` (m) on V_i of `inputs`, drawing from `rng`
/// in a fixed order (ρ1, ρ2 per proposal, then U only for an uphill proposal), so
/// equal seeds give identical results. Throws std::invalid_argument for bad params
/// (validate_sa_params) or a non-finite start.
AnnealResult anneal_detailed(const Eigen::Vector2d& start, const PotentialInputs& inputs, const SaParams& params,
                             Rng& rng);

/// r*_i of Algorithm 1 (anneal_detailed(...).best), m; `evaluations`, when given,
/// receives the number of candidates evaluated.
Eigen::Vector2d anneal(const Eigen::Vector2d& start, const PotentialInputs& inputs, const SaParams& params, Rng& rng,
                       int* evaluations = nullptr);

/// Turn rate ω_i of eq. (15), rad/s: −k_w·wrap(θ − θ*) plus the feed-forward
/// v(∂θ*/∂x cos θ + ∂θ*/∂y sin θ) of eq. (14), with θ* the bearing from the pose to
/// `target` (m). v in m/s, k_w in 1/s (>= 0). Returns 0 (keep the heading) when the
/// target is closer than rho_min (m, > 0). Throws std::invalid_argument for k_w < 0 or
/// rho_min <= 0.
double heading_law(const UnicyclePose& pose, double v, const Eigen::Vector2d& target, double k_w, double rho_min);

/// Forward speed of eq. (17), m/s: mean_neighbour_speed (m/s) + k_v (1/s, >= 0) ·
/// distance_to_target (‖δr_i‖, m, >= 0), saturated to [0, v_max] (m/s, >= 0). With
/// cos_scaled the k_v term is multiplied by max(0, cos heading_error) (rad), the
/// option of docs/method-a.md §A.6. Throws std::invalid_argument for non-finite or out-of-range input.
double speed_law(double mean_neighbour_speed, double distance_to_target, double k_v, double v_max,
                 double heading_error = 0.0, bool cos_scaled = false);

}  // namespace flocksim
