// Method A's parameters (the `sa_flocking:` section), described once by visit().
#pragma once

#include <Eigen/Core>
#include <vector>

#include "flocksim/params.hpp"
#include "methods/sa_flocking/sa_flocking.hpp"

namespace flocksim {

/// sa_flocking.mode: which defaults every Method A key starts from (sa_flocking_defaults).
enum class SaMode {
  Paper,     ///< the paper's mechanics: no addition beyond Cheng & Wang 2020
  Flocksim,  ///< the measured additions on (docs/method-a.md §10): the default
};

/// Parameters of SA flocking (Method A, docs/method-a.md §A.2–A.5).
struct SaFlockingParams {
  SaMode mode = SaMode::Paper;      ///< the defaults these values started from
  SaParams search;                  ///< potentials and Algorithm 1 (sa_flocking.hpp)
  double share_period = 1.0;        ///< T_share: robots broadcast their state this often, s, > 0
  double k_w = 1.0;                 ///< heading gain of eq. (15), 1/s, > 0
  double k_v = 0.003;               ///< distance gain of eq. (17), 1/s, >= 0 (the paper's value carries over: docs/method-a.md)
  double v_max = 0.05;              ///< speed saturation of eq. (17), m/s, > 0
  double rho_min = 0.05;            ///< below this distance to r* the heading is kept, m, > 0 (Step/2)
  bool speed_cos_scaled = false;    ///< improvement: scale the k_v term by max(0, cos θ_e) (docs/method-a.md §A.6)
  bool speed_regulate = false;      ///< improvement: v = v_ref + k_regulate·‖δr‖·cos θ_e in [0, v_max] (v_ref = v_r with a c-agent, else the neighbours' mean)
  /// Flocksim, no c-agent: eq. (17)'s consensus term is capped at speed_headroom·v_max, so a robot behind its
  /// target can still go faster than the flock, in (0, 1] (1: off, eq. (17) as printed; docs/method-a.md §11)
  double speed_headroom = 1.0;
  double k_regulate = 0.5;          ///< gain of the regulating speed law, 1/s, >= 0
  bool idle_heading_consensus = false;  ///< improvement: when ‖δr‖ < rho_min turn toward the neighbours' mean heading instead of keeping the heading
  double obstacle_cluster_gap = 0.3;  ///< sonar points closer than this are one obstacle, m, >= 0 (0: every echo is its own obstacle)
  /// Shared states older than this leave A_i, s, >= 0; 0 = never (the paper keeps the last values)
  double neighbour_expiry = 0.0;
  /// Shared states from farther than this leave A_i, m, >= 0; 0 = unlimited (the paper's
  /// "full information"). Finite, it bounds A_i by the local density: a step costs O(N·k).
  double neighbour_range = 0.0;
  /// Flocksim: sonar echoes within body_radius + robot_echo_margin of a neighbour's (predicted)
  /// shared position are that robot, not an obstacle, and are dropped from O_i
  bool robot_echo_filter = false;
  double robot_echo_margin = 0.15;  ///< m, >= 0 (covers the staleness of a shared position)
  /// Flocksim safety layer: SA targets that bring the robot within safety_distance of a neighbour are
  /// pulled back, and forward speed toward a close neighbour or sonar echo is limited (docs/method-a.md §10)
  bool safety = false;
  double safety_distance = 0.45;   ///< centre-to-centre stop distance to a neighbour, m, > 0 (2·0.165 m bodies + 0.12 m)
  double safety_time = 2.0;        ///< the gap beyond safety_distance is closed no faster than gap/safety_time, s, > 0
  /// Flocksim alignment (docs/method-a.md §11): once settled, steer toward r* + alignment_lever·ĥ_ref,
  /// ĥ_ref the unit mean of the shared headings (plus the c-agent's direction), instead of toward r*
  bool alignment = false;
  double alignment_lever = 1.0;     ///< weight of ĥ_ref against δr in the aim, as a distance, m, > 0
  /// The robot is settled (aligns) when the mean V_ij over its alignment_neighbours nearest neighbours of
  /// A_i is at most this, dimensionless, >= 0 (0: always; V_ij(d_r) = 2 is the least possible)
  double alignment_gate = 3.0;
  int alignment_neighbours = 6;     ///< how many nearest neighbours of A_i the gate averages over, >= 1
  /// Flocksim, symmetric proposal only: the lever grows to alignment_jitter times the SA target's jitter (a running
  /// mean of how far δr moves between decisions, m) when that is longer, so a churning target cannot outweigh the
  /// heading (0: fixed lever).
  double alignment_jitter = 0.0;
  /// Flocksim, symmetric proposal without a c-agent: the lever is at least alignment_reach times ‖δr‖, so a
  /// lattice target turns the aim by at most atan(1/alignment_reach) off the flock's heading; a flock with no
  /// group objective has no other direction to keep (0: off; docs/method-a.md §11, "Re-forming lattice").
  double alignment_reach = 0.0;
  /// Whether the gate also holds with the symmetric proposal. Its reason, a line that contracts only by the
  /// shear of kept headings, is the paper's proposal's (it cannot step back); flocksim: off.
  bool alignment_gate_symmetric = true;
  double alignment_c_agent = 1.0;   ///< weight of the c-agent's direction in ĥ_ref against the neighbours' mean, >= 0
  /// The law holds off while V_β at the robot's position exceeds this, dimensionless, >= 0 (0: any obstacle within d_s)
  double alignment_obstacle_hold = 0.0;
  /// Flocksim: a robot the safety layer has held (commanded speed below alignment_blocked_speed while its SA target
  /// is beyond rho_min) for alignment_blocked_periods decisions in a row turns toward the neighbours' mean shared
  /// heading instead of toward its unreachable target (it cannot move anyway; turning costs no contact)
  bool alignment_blocked = false;
  int alignment_blocked_periods = 10;     ///< decisions in a row, >= 1
  double alignment_blocked_speed = 0.01;  ///< m/s, >= 0
  /// Flocksim: a robot stopped (commanded speed below alignment_blocked_speed) beside an obstacle (V_β above
  /// alignment_obstacle_hold) counts as held even with its SA target within rho_min, so it turns toward the
  /// neighbours' mean heading after alignment_blocked_periods decisions instead of keeping the heading it had
  /// when the obstacle stopped it (docs/method-a.md §11, "Stalled beside an obstacle")
  bool alignment_stalled = false;
  bool obstacle_distance_surface = false;  ///< V_β distances from the robot's surface instead of its centre (resolve() sets search.obstacle_surface_offset)
  bool c_agent = false;             ///< group objective on (docs/method-a.md §A.5); off for the paper reproduction
  double c_agent_speed = 0.0;       ///< v_r, m/s, >= 0
  double c_agent_heading = 0.0;     ///< direction when no waypoints are given, rad
  Eigen::Vector2d c_agent_start{0, 0};            ///< c-agent position at t = 0, m
  std::vector<Eigen::Vector2d> c_agent_waypoints; ///< visited in order at v_r, m

  /// Every key of the `sa_flocking:` section (`mode` is applied before, by sa_flocking_defaults).
  void visit(ParamVisitor& v);
};

/// The defaults of every Method A parameter in `mode` (sa_flocking.mode): Paper is the
/// paper's mechanics, Flocksim turns on every addition together (docs/method-a.md §10).
/// The loader applies it first, then each key written in the scenario on top.
SaFlockingParams sa_flocking_defaults(SaMode mode);

}  // namespace flocksim
