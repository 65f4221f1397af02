#include "methods/leader_flocking/params.hpp"

namespace flocksim {

void LeaderFlockingParams::visit(ParamVisitor& v) {
  v.number(positive({.key = "follower_range", .unit = "m", .doc = "F_R: sensing and radio range of a follower, bounds every neighbour link (docs/method-b.md §B.2)"}), follower_range);
  v.number(positive({.key = "leader_range", .unit = "m", .doc = "L_R: the leader's sensing and radio range, > follower_range (docs/method-b.md §B.2)"}), leader_range);
  v.number({.key = "eta", .unit = "", .doc = "η of eq. (2): gathered means every follower within η·F_R of the leader",
            .min = 0.0, .max = 1.0, .min_open = true}, eta);
  v.number(positive({.key = "epsilon", .unit = "m", .doc = "ε: hysteresis of eq. (3) and safety margin SM = L_R + ε"}), epsilon);
  v.number(positive({.key = "sonar_range", .unit = "m", .doc = "the leader's obstacle sonar range, > leader_range + epsilon + leader_max_speed·dt (docs/method-b.md §B.6)"}), sonar_range);
  v.number(non_negative({.key = "meeting_distance", .unit = "m", .doc = "\"met\" radius of Algorithm 2; 0 = swarm.max_speed·dt", .note = " (default: swarm.max_speed·dt)"}), meeting_distance);
  v.number(non_negative({.key = "circling_speed", .unit = "m/s", .doc = "leader speed while circling an obstacle, <= swarm.leader_max_speed; 0 = swarm.leader_max_speed", .note = " (default: swarm.leader_max_speed)"}), circling_speed);
  v.number({.key = "gather_end_factor", .unit = "", .doc = "gathering ends when every follower is within factor·η·F_R (paper: 1)",
            .min = 0.0, .max = 1.0, .min_open = true}, gather_end_factor);
  v.integer(non_negative({.key = "command_timeout_steps", .unit = "steps", .doc = "a follower keeps the last leader command this long, then stops"}), command_timeout_steps);
  v.integer({.key = "announce_expiry_steps", .unit = "steps", .doc = "tree heartbeats older than this are forgotten", .min = 1.0}, announce_expiry_steps);
  v.integer(non_negative({.key = "tree_timeout_steps", .unit = "steps", .doc = "the leader starts Algorithm 2 on a partial tree after this; 0 = 2N + 5 (or a stalled convergecast)"}), tree_timeout_steps);
  v.integer(non_negative({.key = "gather_timeout_steps", .unit = "steps", .doc = "the leader rebuilds the tree when gathering lasts longer; 0 = 20N + 60 (or depth-scaled)"}), gather_timeout_steps);
  v.integer(non_negative({.key = "roster_timeout_steps", .unit = "steps", .doc = "while gathering, a follower unheard this long is left out of eqs. (2)/(3); 0 = never (paper)"}), roster_timeout_steps);
  v.flag({.key = "parent_heartbeat", .unit = "", .doc = "a tree parent whose heartbeat went stale counts as a broken link",
          .note = " (off: the paper, a link breaks only when not sensed)"}, parent_heartbeat, "off", "on");
  v.flag({.key = "leader_silent", .unit = "", .doc = "what followers do when the leader's commands stop: stop (paper) or cohere on F_R/2 springs",
          .note = " (what followers do when the leader's commands stop)"}, cohere_when_leader_silent, "stop", "cohere");
  v.integer(non_negative({.key = "leader_lost_steps", .unit = "steps", .doc = "cohesion starts once the leader has been silent this long"}), leader_lost_steps);
  visit_on_off(v, {.key = "parent_repair", .unit = "", .doc = "§5.2: while building, a follower whose parent is lost re-applies eq. (4)"}, parent_repair);
  visit_on_off(v, {.key = "dead_reckoning", .unit = "", .doc = "§5.5: a cut-off follower heads for its target's last position instead of stopping"}, dead_reckoning);
  visit_on_off(v, {.key = "leader_from_heartbeats", .unit = "", .doc = "§5.5: a follower that does not sense the leader takes its estimate from a sensed neighbour's fresh heartbeat when that neighbour's parent is the leader (the offset it senses) instead of dead reckoning alone"}, leader_from_heartbeats);
  visit_on_off(v, {.key = "adopt_leader", .unit = "", .doc = "§5.5: a parentless follower that senses the leader takes it as parent"}, adopt_leader);
  visit_on_off(v, {.key = "command_relay", .unit = "", .doc = "followers relay each new leader command once (paper: heard from the leader only)"}, command_relay);
  visit_on_off(v, {.key = "circle_exit_behind", .unit = "", .doc = "the leader also leaves Circle when the obstacle is behind it and beyond R_c (docs/method-b.md §B.6 exit (c))"}, circle_exit_behind);
  v.integer(non_negative({.key = "rebuild_grace_steps", .unit = "steps", .doc = "§5.6: a link must stay lost this long before a rebuild request; 0 = max(1, announce_expiry_steps)"}), rebuild_grace_steps);
  visit_on_off(v, {.key = "scaled_timeouts", .unit = "", .doc = "§5.10: tree stall detection and depth-scaled timeouts instead of 2N+5, 20N+60, N+1"}, scaled_timeouts);
  visit_choice(v, {.key = "circling_plane", .unit = "", .doc = "paper: eq. (11) every step; fixed: the plane chosen at circling onset",
                   .note = " (paper: eq. (11) every step; fixed: the plane chosen at circling onset)"},
               circling_plane, {"paper", "fixed"});
  visit_choice(v, {.key = "clear_line", .unit = "", .doc = "what the clear-line exit of circling is tested against: the echo points or their tangent planes",
                   .note = " (what the clear-line exit of circling measures against)"},
               clear_line, {"echo_points", "tangent_planes"});
  v.section({.key = "separation", .unit = "", .doc = "collision avoidance between the robots' bodies (docs/method-b.md §11); flocksim: on, paper: off"},
            separation_section, [this](ParamVisitor& s) {
              visit_on_off(s, {.key = "enabled", .unit = "", .doc = "followers stop d_s short of the robot they approach and project their command so no sensed robot comes closer than d_s"}, separation);
              s.number(non_negative({.key = "distance", .unit = "m", .doc = "d_s: centre distance kept from every sensed robot; the meeting radius of Algorithm 2 grows by it; 0 = follower_range/2", .note = " (default: follower_range/2)"}), separation_distance);
              s.number(non_negative({.key = "leader_radius", .unit = "m", .doc = "a flocking follower farther than this from the sensed leader adds (d − radius)/(2·dt) toward it, against separation's outward push; 0 = never"}), separation_leader_radius);
              s.number(non_negative({.key = "max_change", .unit = "m/s", .doc = "a follower's own velocity (its command minus the shared leader command) changes by at most this per step beyond braking (slowing down along its direction is free), so the neighbours' predictions hold; while gathering, the separation keeps d_s + this·dt; 0 = unlimited"}), separation_max_change);
              s.number(non_negative({.key = "floor", .unit = "m", .doc = "after max_change, the command is projected (three sequential passes, full share) so that no sensed robot is predicted closer than this, capped at d_s; 0 = no floor"}), separation_floor);
              s.number(non_negative({.key = "parent_hold", .unit = "m", .doc = "a follower standing for the tree (building, or waiting for its descendants) farther than this from its sensed parent drops the part of its separation command that leads away from the parent; 0 = never"}), separation_parent_hold);
              visit_on_off(s, {.key = "predict_braking", .unit = "", .doc = "a sensed robot's own motion (its velocity minus the shared leader command) is predicted as possibly braking: the projection and the floor take the point of the segment from where its last velocity takes it back to where braking to rest leaves it that is nearest (off: its last velocity only)"}, separation_predict_braking);
              visit_on_off(s, {.key = "leader_room", .unit = "", .doc = "the leader lowers the speed it broadcasts while a follower within d_s ahead could not open the gap at its own speed limit (off: the guidance's speed)"}, separation_leader_room);
              visit_on_off(s, {.key = "leader_lockstep", .unit = "", .doc = "the leader moves with the command it broadcast the step before, in step with the followers (no eq. (26) lag)"}, leader_lockstep);
            });
}

}  // namespace flocksim
