// Method B's parameters (the `leader_flocking:` section), described once by visit().
#pragma once

#include "flocksim/params.hpp"

namespace flocksim {

/// Which vertical plane the Method B leader circles an obstacle in (docs/method-b.md §B.6 item 2).
enum class CirclingPlane {
  Paper,  ///< recomputed every step from d (eq. (11)); livelocks when the goal is straight above/below the obstacle
  Fixed,  ///< chosen at circling onset and kept until circling ends (docs/method-b.md)
};

/// What the clear-line exit of circling measures the segment u_N–D against (docs/method-b.md §B.6 item 3).
enum class ClearLineTest {
  EchoPoints,     ///< the echo points themselves (paper as implemented)
  TangentPlanes,  ///< each sensed obstacle's extent: the half-space beyond the tangent plane at its echo
};

/// Rule set of Method B (`leader_flocking.mode`): Kim's algorithm as published, or
/// with every flocksim addition of docs/method-b.md §5 (the default).
enum class LeaderFlockingMode { Paper = 0, Flocksim = 1 };

/// Parameters of leader-based flocking (Method B, docs/method-b.md §B.3–B.6). The defaults are
/// `mode: flocksim`; apply_leader_flocking_mode sets every rule of a mode at once.
struct LeaderFlockingParams {
  double follower_range = 10.0;   ///< F_R, m: bounds every neighbour link
  double leader_range = 20.0;     ///< L_R, m, > F_R: leader sensing/comm range
  double eta = 1.0;               ///< η in eq. (2), (0, 1]
  double epsilon = 1.0;           ///< ε hysteresis of eq. (3) and safety margin SM = L_R + ε, m, > 0
  double sonar_range = 40.0;      ///< leader sonar range, m, > SM + S_N·dt
  double meeting_distance = 0.0;  ///< "met" radius of Algorithm 2, m; 0 means S·dt
  double circling_speed = 0.0;    ///< leader speed while circling, m/s; 0 means S_N
  double gather_end_factor = 1.0; ///< gathering ends when all followers < factor·η·F_R (paper: 1)
  int command_timeout_steps = 3;  ///< follower keeps the last leader command this many steps, then stops
  int announce_expiry_steps = 3;  ///< tree heartbeats older than this are forgotten, steps
  int tree_timeout_steps = 0;     ///< leader starts Algorithm 2 on a partial tree after this, steps; 0 = 2N + 5 (and, with scaled_timeouts, a stalled convergecast)
  int gather_timeout_steps = 0;   ///< leader rebuilds the tree if gathering lasts longer, steps; 0 = 20N + 60, or depth-scaled with scaled_timeouts
  int roster_timeout_steps = 0;   ///< improvement: while gathering, a follower unheard this long is left out of eq. (2)/(3); 0 = never (paper)
  bool parent_heartbeat = false;  ///< improvement: a tree parent whose heartbeat went stale counts as a broken link (a silent, disabled parent)
  bool cohere_when_leader_silent = true;  ///< a follower that lost the leader keeps its links (F_R/2 springs) instead of stopping (paper: stop)
  int leader_lost_steps = 10;     ///< cohesion starts once the leader has been silent this long, steps (> command_timeout_steps); 0 = right after command_timeout_steps
  // Additions beyond the paper (docs/method-b.md §5); all off in `mode: paper`.
  LeaderFlockingMode mode = LeaderFlockingMode::Flocksim;  ///< the mode the rules below were set from (reporting only)
  bool parent_repair = true;      ///< §5.2: while building, a follower whose parent is lost (or a descendant) re-applies eq. (4)
  bool dead_reckoning = true;     ///< §5.5: a cut-off follower heads for its target's last position / the leader estimate instead of stopping
  bool leader_from_heartbeats = true;  ///< §5.5: a follower that does not sense the leader re-bases its estimate on a sensed neighbour's heartbeat that names the leader as parent (its sensed offset)
  bool adopt_leader = true;       ///< §5.5: a parentless follower that senses the leader takes it as parent
  bool command_relay = true;      ///< followers relay each new leader command once (paper: heard from the leader directly only)
  bool circle_exit_behind = true; ///< leader also leaves Circle when the obstacle is behind it and beyond R_c (docs/method-b.md §B.6 exit (c))
  int rebuild_grace_steps = 0;    ///< §5.6: a link must stay lost this long before a rebuild request, steps; 0 = max(1, announce_expiry_steps); paper 1
  bool scaled_timeouts = true;    ///< big swarms (§5.10): tree stall detection and depth-scaled gathering/detach timeouts instead of 2N+5, 20N+60, N+1
  CirclingPlane circling_plane = CirclingPlane::Fixed;     ///< Fixed keeps the circling plane from onset to exit (paper: Paper, eq. (11) every step)
  ClearLineTest clear_line = ClearLineTest::TangentPlanes;  ///< TangentPlanes tests against the sensed obstacles' extent (paper: EchoPoints)
  // Bodies kept apart (docs/method-b.md §11, the `separation:` sub-map); off in `mode: paper`.
  bool separation_section = true; ///< the `separation:` sub-map is reported (its keys hold in every mode)
  bool separation = true;         ///< followers keep `separation_distance` from every sensed robot (paper: point agents, off)
  double separation_distance = 0.0;  ///< d_s, m between centres: standoff of an approach and radius of the separation projection; 0 = follower_range/2
  double separation_leader_radius = 7.0;  ///< a flocking follower farther than this from the sensed leader steers back toward it, m; 0 = never
  double separation_max_change = 1.25;  ///< the part of a follower's command that is its own (not the shared leader command) changes by at most this per step beyond braking, m/s; 0 = unlimited
  double separation_floor = 4.0;  ///< after the rate limit, no sensed robot may be predicted closer than this (capped at d_s), m between centres; 0 = no floor
  double separation_parent_hold = 8.0;  ///< a building or waiting follower farther than this from its sensed parent makes room without backing away from it, m; 0 = never (docs/method-b.md §11)
  bool separation_predict_braking = true;  ///< a sensed robot is predicted at the nearest point of its braking segment (it may stop its own motion), not only where its last velocity takes it
  bool separation_leader_room = true;      ///< the leader lowers its broadcast speed so a follower within d_s ahead can open the gap
  bool leader_lockstep = true;    ///< the leader applies its broadcast command one step late, as the followers do (eq. (26) lag removed)

  /// d_s, m: `separation_distance`, or follower_range/2 where it is 0 (unwritten; Method B's resolve writes it).
  double standoff_distance() const { return separation_distance > 0.0 ? separation_distance : 0.5 * follower_range; }

  /// Every key of the `leader_flocking:` section (`mode` is applied before, by apply_leader_flocking_mode).
  void visit(ParamVisitor& v);
};

/// Sets every rule of `mode` (paper: all additions off, flocksim: all on);
/// per-key options are applied after it and override single rules.
void apply_leader_flocking_mode(LeaderFlockingParams& params, LeaderFlockingMode mode);

}  // namespace flocksim
