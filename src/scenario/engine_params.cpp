// The engine's numeric keys with their ranges (engine_params.hpp). Each upper
// bound is where a value stops describing a swarm and starts being a typo or an
// overflow: it keeps every product the engine forms (speed·dt, σ·√dt, G·p)
// many orders of magnitude inside a double, so a run that validates stays
// finite. The reason follows the bound in the loader's message.
#include "flocksim/engine_params.hpp"

#include <algorithm>
#include <limits>

namespace flocksim {

namespace {

constexpr double kC = kMaxScenarioCoordinate;
constexpr double kV = kMaxScenarioSpeed;

// Shorthands: a closed range [lo, hi], and (0, hi].
constexpr ParamDoc in(ParamDoc d, double lo, double hi) { return d.min = lo, d.max = hi, d; }
constexpr ParamDoc pos(ParamDoc d, double hi) { return d.min = 0.0, d.min_open = true, d.max = hi, d; }

constexpr std::string_view kCoordNote = " (m; a world wider than 1000 km is a typo, and the engine stops a run beyond 1e9 m)";
constexpr std::string_view kLengthNote = " (m; longer than 1000 km is no robot's or obstacle's)";
constexpr std::string_view kSpeedNote = " (m/s; faster than 1 km/s is no robot's)";
constexpr std::string_view kAngleNote = " (degrees; one turn either way)";
constexpr std::string_view kProbNote = "";  // a probability needs no reason
constexpr std::string_view kTimeNote = " (s; 1e9 s is 30 years)";
constexpr std::string_view kStepsNote = " (a million steps of delay is no link's)";

ParamDoc coord(std::string_view key, std::string_view doc) {
  return in({.key = key, .unit = "m", .doc = doc, .note = kCoordNote}, -kC, kC);
}
ParamDoc length(std::string_view key, std::string_view doc) {
  return pos({.key = key, .unit = "m", .doc = doc, .note = kLengthNote}, kC);
}
ParamDoc length0(std::string_view key, std::string_view doc) {
  return in({.key = key, .unit = "m", .doc = doc, .note = kLengthNote}, 0.0, kC);
}
ParamDoc angle(std::string_view key, std::string_view doc) {
  return in({.key = key, .unit = "deg", .doc = doc, .note = kAngleNote}, -360.0, 360.0);
}

const std::vector<EngineParam>& table() {
  static const std::vector<EngineParam> params = {
      // --- time ----------------------------------------------------------------
      {"number", pos({.key = "time.dt", .unit = "s", .doc = "control period Δt: every robot senses, decides and moves once per step",
                      .note = " (s; a control period over 10 s is no swarm's, and forward Euler needs short steps)"},
                     10.0)},
      {"integer", in({.key = "time.max_steps", .unit = "steps", .doc = "the run ends time_limit after this many steps",
                      .note = " (1e8 steps is over a year at 0.1 s)"},
                     1.0, 1e8)},
      // --- world ---------------------------------------------------------------
      {"list of numbers", pos({.key = "world.periodic[]", .unit = "m", .doc = "periodic box [0, L) per axis: [L_x, L_y] or [L_x, L_y, L_z]",
                               .note = kLengthNote},
                              kC)},
      {"[x, y, z]", coord("world.light", "the one point light the robots' light sensors read ([x, y]: on the ground)")},
      {"integer", in({.key = "world.rigid.iterations", .doc = "world.physics: rigid: physics sub-steps per step, and the solver's iterations per sub-step (ARGoS's `iterations`)",
                      .note = " (1000 sub-steps of a step is beyond any contact's need)"},
                     1.0, 1000.0)},
      {"number", pos({.key = "world.rigid.mass", .unit = "kg", .doc = "robot base mass (the foot-bot's 1.6 kg; its pinned gripper adds 1/20)",
                      .note = " (kg; a robot over 100 t is no robot)"},
                     1e5)},
      {"number", pos({.key = "world.rigid.max_force", .unit = "N", .doc = "force limit of the drive's velocity constraint (the foot-bot's 15 N)",
                      .note = " (N; 1 MN drives no robot)"},
                     1e6)},
      {"number", pos({.key = "world.rigid.max_torque", .unit = "N·m", .doc = "torque limit of the drive's angular constraint (the foot-bot's 150 N·m)",
                      .note = " (N·m; 1 MN·m turns no robot)"},
                     1e6)},
      {"[x, y, z]", coord("world.obstacles[].sphere.center", "sphere centre")},
      {"number", length("world.obstacles[].sphere.radius", "sphere radius")},
      {"[x, y, z]", coord("world.obstacles[].box.min", "box corner with the smallest coordinates")},
      {"[x, y, z]", coord("world.obstacles[].box.max", "box corner with the largest coordinates (> min on every axis)")},
      {"[x, y]", coord("world.obstacles[].circle.center", "circle centre (a 2D obstacle: an infinite cylinder along z)")},
      {"number", length("world.obstacles[].circle.radius", "circle radius")},
      {"[x, y]", coord("world.obstacles[].polygon.vertices[]", "polygon vertices in order, a simple polygon")},
      {"[x, y]", coord("world.obstacles[].regular_polygon.center", "centre of the circumscribed circle")},
      {"number", length("world.obstacles[].regular_polygon.circumradius", "circumscribed radius")},
      {"integer", in({.key = "world.obstacles[].regular_polygon.sides", .doc = "number of sides",
                      .note = " (a polygon of more than 1000 sides: use a circle)"},
                     3.0, 1000.0)},
      {"number", angle("world.obstacles[].regular_polygon.rotation_deg", "rotation about the centre, counter-clockwise")},
      {"[x, y]", coord("world.obstacles[].rectangle.center", "rectangle centre")},
      {"number", length("world.obstacles[].rectangle.width", "side along x before rotation")},
      {"number", length("world.obstacles[].rectangle.height", "side along y before rotation")},
      {"number", angle("world.obstacles[].rectangle.rotation_deg", "rotation about the centre, counter-clockwise")},
      {"[x, y, z]", coord("world.obstacles[].plane.point", "a point of the plane")},
      {"[x, y, z]", in({.key = "world.obstacles[].plane.normal", .doc = "outward normal (non-zero; normalised)",
                        .note = " (a direction: any non-zero length up to 1e6 will do)"},
                       -kC, kC)},
      {"[x, y]", coord("world.obstacles[].cylinder.center", "axis position")},
      {"number", length("world.obstacles[].cylinder.radius", "cylinder radius")},
      {"number", coord("world.obstacles[].cylinder.z_min", "bottom (absent: unbounded)")},
      {"number", coord("world.obstacles[].cylinder.z_max", "top, > z_min (absent: unbounded)")},
      // --- swarm ---------------------------------------------------------------
      {"integer", in({.key = "swarm.count", .doc = "number of robots N (the leader is the last of a leader-based method)",
                      .note = " (a million robots is the engine's limit)"},
                     2.0, 1e6)},
      {"number", pos({.key = "swarm.max_speed", .unit = "m/s", .doc = "speed limit of every robot (followers)", .note = kSpeedNote}, kV)},
      {"number", pos({.key = "swarm.leader_max_speed", .unit = "m/s", .doc = "the leader's speed limit (absent: max_speed)", .note = kSpeedNote}, kV)},
      {"number", length0("swarm.body_radius", "robot body radius; contacts and clearances are measured to its surface")},
      {"number", in({.key = "swarm.process_noise_sigma", .unit = "m", .doc = "σ of the N(0, σ²I) position noise added per step",
                     .note = " (m per step; beyond 1 km the noise is the motion)"},
                    0.0, 1e3)},
      {"number", pos({.key = "swarm.wheel_base", .unit = "m", .doc = "unicycle wheel separation", .note = " (m; a 100 m axle is no robot's)"}, 100.0)},
      {"number", pos({.key = "swarm.wheel_max_speed", .unit = "m/s", .doc = "unicycle wheel speed limit", .note = kSpeedNote}, kV)},
      {"number", length("swarm.ideal_sensor_range", "range of the ideal obstacle sensor")},
      {"number", length("swarm.comm_range", "sensing and communication range")},
      {"number", length("swarm.body_height", "body height: a ray to world.light passes over a body above this (absent: bodies are unbounded columns)")},
      {"number", length("swarm.light_sensor.range", "the light sensor reads nothing when world.light is farther (3D distance from the robot's ground point; absent: unlimited)")},
      {"number", pos({.key = "swarm.max_acceleration", .unit = "m/s²", .doc = "acceleration limit (absent: none)",
                      .note = " (m/s²; 1e6 m/s² is a bullet's; leave the key out for no limit)"},
                     1e6)},
      {"list of numbers", angle("swarm.sonar_ring.bearings_deg[]", "sonar bearings relative to the heading")},
      {"number", in({.key = "swarm.sonar_ring.cone_deg", .unit = "deg", .doc = "full opening angle of each sonar's cone",
                     .note = " (degrees; a cone is at most the full circle)"},
                    0.0, 360.0)},
      {"integer", in({.key = "swarm.sonar_ring.rays_per_sonar", .doc = "rays cast per sonar across its cone",
                      .note = " (more than 1000 rays per sonar costs without changing the reading)"},
                     1.0, 1000.0)},
      {"number", length0("swarm.sonar_ring.min_range", "shortest range a sonar reports")},
      {"number", length0("swarm.sonar_ring.max_range", "longest range a sonar reports (>= min_range)")},
      {"[x, y, z]", coord("swarm.deployment.leader", "the leader's start")},
      {"number", length("swarm.deployment.follower_half_width", "followers start uniform in the cube leader ± this")},
      {"integer", in({.key = "swarm.deployment.max_redraws", .doc = "draws of the followers before a disconnected start is an error",
                      .note = " (a million draws that all fail will not succeed on the next)"},
                     1.0, 1e6)},
      {"[x, y, z]", coord("swarm.deployment.positions[]", "explicit starts, one per robot (the leader last)")},
      {"number", angle("swarm.deployment.heading_deg", "every robot's initial heading")},
      {"list of numbers", angle("swarm.deployment.headings_deg[]", "initial headings, one per robot")},
      {"number", in({.key = "swarm.deployment.initial_speed", .unit = "m/s", .doc = "initial speed along the heading", .note = kSpeedNote},
                    0.0, kV)},
      {"[x, y, z]", in({.key = "swarm.deployment.initial_velocity.min", .unit = "m/s", .doc = "initial velocities uniform in [min, max] per axis",
                        .note = kSpeedNote},
                       -kV, kV)},
      {"[x, y, z]", in({.key = "swarm.deployment.initial_velocity.max", .unit = "m/s", .doc = "upper corner of the initial velocity box",
                        .note = kSpeedNote},
                       -kV, kV)},
      {"[vx, vy, vz]", in({.key = "swarm.deployment.velocities[]", .unit = "m/s",
                           .doc = "explicit start velocities, one per robot (no faster than max_speed)", .note = kSpeedNote},
                          -kV, kV)},
      {"number", length0("swarm.deployment.square_side", "side of the start square (0: the follower cube)")},
      {"[x, y, z]", coord("swarm.deployment.square_center", "centre of the start square")},
      {"[x, y, z]", in({.key = "swarm.deployment.position_jitter", .unit = "m", .doc = "uniform jitter added to each start, per axis",
                        .note = kLengthNote},
                       0.0, kC)},
      // --- comms ---------------------------------------------------------------
      {"integer", in({.key = "comms.delay_steps", .unit = "steps", .doc = "every message arrives this many steps late", .note = kStepsNote},
                     0.0, 1e6)},
      {"number", in({.key = "comms.loss_probability", .doc = "every message is dropped with this probability", .note = kProbNote}, 0.0, 1.0)},
      // --- mission -------------------------------------------------------------
      {"[x, y, z]", coord("mission.goal", "goal D")},
      {"number", length("mission.goal_tolerance", "the goal is reached within this distance (absent: leader_max_speed·dt)")},
      {"number", in({.key = "mission.stall_timeout", .unit = "s", .doc = "the run ends stalled when no progress is made for this long (0: off)",
                     .note = kTimeNote},
                    0.0, 1e9)},
      // --- faults --------------------------------------------------------------
      {"integer", in({.key = "faults.disable[].robot", .doc = "robot id (or leader)", .note = " (an id below swarm.count)"}, 0.0, 1e6)},
      {"number", in({.key = "faults.disable[].time", .unit = "s", .doc = "when the robot powers off", .note = kTimeNote}, 0.0, 1e9)},
      {"list of numbers", in({.key = "faults.cuts[].between[]", .doc = "the two robot ids [a, b] whose link is cut",
                              .note = " (ids below swarm.count)"},
                             0.0, 1e6)},
      {"number", in({.key = "faults.cuts[].from", .unit = "s", .doc = "the link is cut from this time", .note = kTimeNote}, 0.0, 1e9)},
      {"number", in({.key = "faults.cuts[].until", .unit = "s", .doc = "... until this time (absent: for ever)", .note = kTimeNote}, 0.0, 1e9)},
      {"number", in({.key = "faults.message_loss.leader", .doc = "loss probability of links with the leader", .note = kProbNote}, 0.0, 1.0)},
      {"number", in({.key = "faults.message_loss.peer", .doc = "loss probability of the other links", .note = kProbNote}, 0.0, 1.0)},
      {"integer", in({.key = "faults.message_delay_steps.leader", .unit = "steps", .doc = "delay of links with the leader", .note = kStepsNote},
                     0.0, 1e6)},
      {"integer", in({.key = "faults.message_delay_steps.peer", .unit = "steps", .doc = "delay of the other links", .note = kStepsNote},
                     0.0, 1e6)},
      {"number", in({.key = "faults.sensor_noise.neighbour_sigma", .unit = "m", .doc = "σ added to every relative-position reading",
                     .note = " (m; beyond 1 km the noise is the reading)"},
                    0.0, 1e3)},
      {"number", in({.key = "faults.sensor_noise.sonar_sigma", .unit = "m", .doc = "σ added to every sonar range",
                     .note = " (m; beyond 1 km the noise is the reading)"},
                    0.0, 1e3)},
      {"[x, y, z]", in({.key = "faults.drift.velocity", .unit = "m/s", .doc = "uniform drift (a current) added to every robot's motion",
                        .note = " (m/s; the fastest ocean currents run at about 2.5 m/s)"},
                       -10.0, 10.0)},
      {"list of numbers", in({.key = "faults.drift.gradient[]", .unit = "1/s", .doc = "∂v/∂p row by row: drift(p) = velocity + G·p; "
                                                                                   "the Euler map I + Δt·G may not grow a position over "
                                                                                   "1000-fold in max_steps",
                              .note = " (1/s; real currents shear at about 1e-3 1/s)"},
                             -1.0, 1.0)},
      {"number", in({.key = "faults.leader_loss_grace", .unit = "s", .doc = "after the leader is lost the run goes on this long", .note = kTimeNote},
                    0.0, 1e9)},
      // --- metrics -------------------------------------------------------------
      {"number", length0("metrics.link_range", "two robots closer than this are linked (0: the shortest comm range)")},
      {"number", length0("metrics.deviation_distance", "the deviation metric's distance (0: link_range / 1.2)")},
      {"integer", in({.key = "metrics.every", .unit = "steps",
                      .doc = "λ₂ is computed at steps 0, k, 2k, ... and the last (0: auto, every max(20, ceil(N/25)) "
                             "steps)",
                      .note = " (a row per 1e8 steps is no series)"},
                     0.0, 1e8)},
  };
  return params;
}

/// "a.b[12].c" → "a.b[].c".
std::string schema_path(std::string_view key_path) {
  std::string out;
  for (std::size_t i = 0; i < key_path.size(); ++i) {
    out += key_path[i];
    if (key_path[i] == '[') {
      while (i + 1 < key_path.size() && key_path[i + 1] != ']') ++i;
    }
  }
  return out;
}

std::string section_of(std::string_view path) { return std::string(path.substr(0, path.find_first_of(".["))); }

}  // namespace

std::span<const EngineParam> engine_params() { return table(); }

const EngineParam* find_engine_param(std::string_view key_path) {
  const std::string p = schema_path(key_path);
  for (const EngineParam& e : table())
    if (e.doc.key == p) return &e;
  return nullptr;
}

std::vector<std::string> engine_param_sections() {
  std::vector<std::string> out;
  for (const EngineParam& e : table()) {
    const std::string s = section_of(e.doc.key);
    if (std::find(out.begin(), out.end(), s) == out.end()) out.push_back(s);
  }
  return out;
}

std::vector<ParamRow> engine_param_rows(std::string_view section) {
  std::vector<ParamRow> rows;
  for (const EngineParam& e : table()) {
    if (section_of(e.doc.key) != section) continue;
    std::string range = range_text(e.doc);
    if (range.rfind("must be ", 0) == 0) range = range.substr(8);
    rows.push_back(ParamRow{std::string(e.doc.key), std::string(e.type), std::string(e.doc.unit), "", std::move(range),
                            std::string(e.doc.doc)});
  }
  return rows;
}

}  // namespace flocksim
