#include "methods/sa_flocking/params.hpp"

namespace flocksim {

void SaFlockingParams::visit(ParamVisitor& v) {
  SaParams& s = search;
  v.number(positive({.key = "desired_spacing", .unit = "m", .doc = "d_r of eq. (5) (Table 1: 1000 mm)"}), s.desired_spacing);
  v.number(positive({.key = "obstacle_range", .unit = "m", .doc = "d_s of eq. (8): distance below which V_ik acts (Table 1: 1000 mm)"}), s.obstacle_range);
  v.number(positive({.key = "t0", .unit = "", .doc = "initial temperature T0 of Algorithm 1"}), s.t0);
  v.number(positive({.key = "t_min", .unit = "", .doc = "Algorithm 1 runs while T > T_min"}), s.t_min);
  v.number({.key = "alpha", .unit = "", .doc = "cooling factor T ← α·T", .min = 0.0, .max = 1.0, .min_open = true, .max_open = true}, s.alpha);
  v.integer({.key = "iterations", .unit = "", .doc = "N_iter proposals per temperature level", .min = 1.0, .max = 1e6}, s.iterations);
  v.number(positive({.key = "step", .unit = "m", .doc = "Step of eq. (13) (Table 1: 100 mm)"}), s.step);
  visit_choice(v, {.key = "proposal", .unit = "", .doc = "proposal ρ ∈ U[0,1) (paper, drifts toward +x,+y) or U[−1,1) (symmetric) (docs/method-a.md §A.4)"},
               s.proposal, {"paper", "symmetric"});
  visit_choice(v, {.key = "best", .unit = "", .doc = "returned point: the last downhill move (paper line 10) or the lowest V visited (docs/method-a.md §A.4)"},
               s.best, {"paper", "true-best"});
  v.number(positive({.key = "share_period", .unit = "s", .doc = "T_share: robots broadcast their state this often, >= time.dt (docs/method-a.md §A.2)"}), share_period);
  v.number(positive({.key = "k_w", .unit = "1/s", .doc = "heading gain of eq. (15)"}), k_w);
  v.number(non_negative({.key = "k_v", .unit = "1/s", .doc = "distance gain of eq. (17)"}), k_v);
  v.number(positive({.key = "v_max", .unit = "m/s", .doc = "speed saturation of eq. (17)"}), v_max);
  v.number(positive({.key = "rho_min", .unit = "m", .doc = "below this distance to r* the heading is kept (Step/2)"}), rho_min);
  // Two flags behind one key: the three speed laws are exclusive.
  int law = speed_regulate ? 2 : speed_cos_scaled ? 1 : 0;
  static constexpr std::string_view kLaws[] = {"paper", "cos-scaled", "regulate"};
  v.choice({.key = "speed_law", .unit = "", .doc = "eq. (17) as printed, with the k_v term scaled by max(0, cos θ_e), or regulating to the neighbours' speed (docs/method-a.md §A.6)"},
           law, kLaws);
  speed_cos_scaled = law == 1;
  speed_regulate = law == 2;
  v.flag({.key = "idle_heading", .unit = "", .doc = "when ‖δr‖ < rho_min: keep the heading (docs/method-a.md §A.5) or turn to the neighbours' mean heading",
          .note = " (keep: docs/method-a.md §A.5)"}, idle_heading_consensus, "keep", "consensus");
  v.number(non_negative({.key = "obstacle_cluster_gap", .unit = "m", .doc = "sonar points closer than this are one obstacle k of eq. (9)",
                         .note = " (0: every echo is its own obstacle)"}), obstacle_cluster_gap);
  v.flag({.key = "obstacle_distance", .unit = "", .doc = "V_β distances from the robot's centre (the paper) or from its surface",
          .note = " (centre: the paper)"}, obstacle_distance_surface, "centre", "surface");
  v.number({.key = "speed_headroom", .unit = "", .doc = "without a c-agent, eq. (17)'s consensus on the neighbours' speed is capped at this fraction of v_max, so robots behind can catch up",
            .min = 0.0, .max = 1.0, .min_open = true, .note = " (1: eq. (17) as printed)"}, speed_headroom);
  v.number(non_negative({.key = "k_regulate", .unit = "1/s", .doc = "gain of the regulating speed law"}), k_regulate);
  v.number(non_negative({.key = "neighbour_expiry", .unit = "s", .doc = "shared states older than this leave A_i (flocksim default: 3·share_period)",
                         .note = " (0: never, the paper)"}), neighbour_expiry);
  v.number(non_negative({.key = "neighbour_range", .unit = "m",
                         .doc = "shared states from robots farther than this leave A_i: O(N·k) steps for big swarms",
                         .note = " (0: unlimited, the paper)"}), neighbour_range);
  visit_on_off(v, {.key = "robot_echo_filter", .unit = "", .doc = "sonar echoes on a neighbour's shared body are that robot, not an obstacle"}, robot_echo_filter);
  v.number(non_negative({.key = "robot_echo_margin", .unit = "m", .doc = "margin beyond body_radius for the robot echo filter (covers a shared position's staleness)"}), robot_echo_margin);
  visit_on_off(v, {.key = "safety", .unit = "", .doc = "safety layer: SA targets pulled back from neighbours, forward speed capped near bodies and echoes"}, safety);
  v.number(positive({.key = "safety_distance", .unit = "m", .doc = "centre-to-centre stop distance to a neighbour"}), safety_distance);
  v.number(positive({.key = "safety_time", .unit = "s", .doc = "the gap beyond safety_distance is closed no faster than gap/safety_time"}), safety_time);
  visit_on_off(v, {.key = "alignment", .unit = "", .doc = "once settled, steer toward r* + alignment_lever·ĥ_ref (ĥ_ref: the shared headings' mean, plus the c-agent's direction) instead of r*",
                   .note = " (off: eq. (15) as published)"}, alignment);
  v.number(positive({.key = "alignment_lever", .unit = "m", .doc = "weight of the flock's heading against δr in the aim point, as a distance"}), alignment_lever);
  v.number(non_negative({.key = "alignment_gate", .unit = "", .doc = "a robot aligns once the mean V_ij over its nearest neighbours is at most this (V_ij(d_r) = 2)",
                         .note = " (0: always)"}), alignment_gate);
  v.integer({.key = "alignment_neighbours", .unit = "", .doc = "how many nearest neighbours of A_i the alignment gate averages V_ij over", .min = 1.0, .max = 1e6}, alignment_neighbours);
  v.number(non_negative({.key = "alignment_obstacle_hold", .unit = "", .doc = "the alignment law holds off while V_β at the robot exceeds this (1: only for an obstacle within d_s/2 of its surface)",
                         .note = " (0: whenever an obstacle is within d_s)"}), alignment_obstacle_hold);
  v.number(non_negative({.key = "alignment_jitter", .unit = "", .doc = "with the symmetric proposal, the lever is at least this times the running mean of how far δr moves between decisions (the SA target's jitter)",
                         .note = " (0: alignment_lever alone)"}), alignment_jitter);
  v.number(non_negative({.key = "alignment_reach", .unit = "", .doc = "with the symmetric proposal and no c-agent, the lever is at least this times ‖δr‖: the SA target turns the aim by at most atan(1/alignment_reach)",
                         .note = " (0: off)"}), alignment_reach);
  visit_on_off(v, {.key = "alignment_gate_symmetric", .unit = "", .doc = "the alignment gate also holds with the symmetric proposal",
                   .note = " (off: only the paper's proposal, which contracts a line by the shear of kept headings, waits for it)"}, alignment_gate_symmetric);
  visit_on_off(v, {.key = "alignment_blocked", .unit = "", .doc = "a robot held by the safety layer (speed below alignment_blocked_speed, SA target beyond rho_min) for alignment_blocked_periods decisions turns toward the neighbours' mean heading",
                   .note = " (off: it keeps facing its unreachable target)"}, alignment_blocked);
  v.integer({.key = "alignment_blocked_periods", .unit = "", .doc = "decisions in a row a robot must be held before it counts as blocked", .min = 1.0, .max = 1e6}, alignment_blocked_periods);
  v.number(non_negative({.key = "alignment_blocked_speed", .unit = "m/s", .doc = "commanded speed below which a robot with a target beyond rho_min counts as held"}), alignment_blocked_speed);
  visit_on_off(v, {.key = "alignment_stalled", .unit = "", .doc = "a robot stopped (speed below alignment_blocked_speed) beside an obstacle (V_β above alignment_obstacle_hold) counts as held by alignment_blocked even with its SA target within rho_min",
                   .note = " (off: it keeps the heading the obstacle stopped it with)"}, alignment_stalled);
  v.number(non_negative({.key = "alignment_c_agent", .unit = "", .doc = "weight of the c-agent's direction in the alignment heading, against the neighbours' mean heading"}), alignment_c_agent);
  v.section({.key = "c_agent", .unit = "", .doc = "group objective: a virtual c-agent the flock follows (docs/method-a.md §A.5); absent = off"}, c_agent,
            [this](ParamVisitor& c) {
              c.number(non_negative({.key = "speed", .unit = "m/s", .doc = "v_r: the c-agent's speed"}), c_agent_speed);
              c.angle_deg({.key = "heading_deg", .unit = "deg", .doc = "its direction when no waypoints are given"}, c_agent_heading);
              c.point2({.key = "start", .unit = "m", .doc = "its position at t = 0"}, c_agent_start);
              c.points2({.key = "waypoints", .unit = "m", .doc = "visited in order at v_r"}, c_agent_waypoints);
              c.number(positive({.key = "gain", .unit = "1/m²", .doc = "k_c of the k_c·‖p − r_c‖² term",
                                 .note = " (the k_c of the group objective)"}), search.k_c);
            });
}

}  // namespace flocksim
