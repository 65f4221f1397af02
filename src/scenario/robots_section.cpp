// The robots' part of `swarm:`: hardware and sensors (kinematics, wheels, sonar
// ring, ranges), initial headings, speed and velocity box, and explicit start positions.
#include <fmt/core.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <numbers>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "flocksim/sensing.hpp"
#include "flocksim/unicycle.hpp"
#include "loader_impl.hpp"

namespace flocksim::detail {

void Loader::load_hardware(const Section& swarm, int count, bool count_ok, const MethodNeeds& needs) {
  Model& model = scenario_.model;
  constexpr double kDeg = std::numbers::pi / 180.0;

  // --- robot hardware and sensors (docs/method-a.md §A.1, §A.2) ---------------------------
  static constexpr std::string_view kKinematics[] = {"holonomic", "unicycle", "double_integrator", "constant_speed"};
  Field<std::string> kinematics = choice(swarm, "kinematics", std::string(kKinematics[static_cast<int>(needs.kinematics)]),
                                         {"holonomic", "unicycle", "double_integrator", "constant_speed"},
                                         " (holonomic: the command is a velocity; unicycle: wheel speeds; "
                                         "double_integrator: an acceleration; constant_speed: a direction at max_speed)");
  Kinematics chosen = needs.kinematics;
  for (int k = 0; k < 4; ++k)
    if (kinematics.value == kKinematics[k]) chosen = static_cast<Kinematics>(k);
  // A controller drives the robots it was written for (MethodNeeds::kinematics_allowed).
  if (kinematics.ok && chosen != needs.kinematics &&
      std::find(needs.kinematics_allowed.begin(), needs.kinematics_allowed.end(), chosen) == needs.kinematics_allowed.end())
    fail(kinematics, fmt::format("must be '{}' for {} (the commands its controller gives)",
                                 kKinematics[static_cast<int>(needs.kinematics)], scenario_.model.controller));
  Field<double> max_acceleration = number(swarm, "max_acceleration", kInfinity);
  check(max_acceleration, max_acceleration.value > 0.0, "must be > 0 (m/s²; absent: no limit)");
  if (max_acceleration.ok) max_acceleration_ = max_acceleration.value;
  planar_motion_ = choice(swarm, "planar", "false", {"true", "false"}, " (true: motion, noise and drift stay in the xy-plane)")
                           .value == "true";
  Field<double> wheel_base = number(swarm, "wheel_base", needs.wheel_base);
  check(wheel_base, wheel_base.value > 0.0, "must be > 0");
  Field<double> wheel_max = number(swarm, "wheel_max_speed", needs.wheel_max_speed);
  check(wheel_max, wheel_max.value > 0.0, "must be > 0");
  Field<std::string> sensor =
      choice(swarm, "obstacle_sensor", needs.sonar_ring ? "sonar_ring" : "ideal", {"sonar_ring", "ideal"});
  Field<double> ideal_range = number(swarm, "ideal_sensor_range", 5.0);
  check(ideal_range, ideal_range.value > 0.0, "must be > 0");
  occlusion_ = choice(swarm, "occlusion", "none", {"none", "robots"},
                      " (robots: another robot's body on the sight line hides a neighbour)")
                   .value == "robots";
  line_of_sight_ = choice(swarm, "line_of_sight", "true", {"true", "false"},
                          " (false: obstacles hide no neighbour from neighbour sensing, as in SwarmLab)")
                       .value == "true";
  Field<double> body_height = number(swarm, "body_height", needs.body_height);
  check(body_height, body_height.value > 0.0, "must be > 0 (m)");
  const Section light = open(swarm, "light_sensor", keys_of("swarm.light_sensor"));
  Field<double> light_range = number(light, "range", needs.light_range);
  check(light_range, light_range.value > 0.0, "must be > 0 (m)");
  light_occlusion_ = choice(light, "occlusion", needs.light_occlusion ? "robots" : "none", {"none", "robots"},
                            " (robots: another robot's body on the ray to world.light, below swarm.body_height, "
                            "hides the light)")
                         .value == "robots";
  Field<double> comm_range = number(swarm, "comm_range", needs.comm_range);
  check(comm_range, comm_range.value > 0.0, "must be > 0");

  SonarRing ring = amigobot_sonar_ring();
  const Section ring_section = open(swarm, "sonar_ring", keys_of("swarm.sonar_ring"));
  if (auto bearings = numbers(ring_section, "bearings_deg")) {
    ring.bearings_rad.clear();
    for (double b : *bearings) ring.bearings_rad.push_back(b * kDeg);
  }
  Field<double> cone = number(ring_section, "cone_deg", ring.cone_rad / kDeg);
  check(cone, cone.value >= 0.0 && cone.value <= 360.0, "must be in [0, 360]");
  Field<long long> rays = integer(ring_section, "rays_per_sonar", ring.rays_per_sonar, 1, 1000);
  Field<double> min_range = number(ring_section, "min_range", ring.min_range);
  check(min_range, min_range.value >= 0.0, "must be >= 0");
  Field<double> max_range = number(ring_section, "max_range", ring.max_range);
  if (min_range.ok)
    check(max_range, max_range.value >= min_range.value,
          fmt::format("must be >= min_range = {}", format_number(min_range.value)));
  ring.cone_rad = cone.value * kDeg;
  ring.rays_per_sonar = static_cast<int>(rays.value);
  ring.min_range = min_range.value;
  ring.max_range = max_range.value;
  ring.see_robots =
      choice(ring_section, "see_robots", "true", {"true", "false"}, " (true: robots echo, as in MobileSim)").value ==
      "true";

  // --- initial headings and speed (docs/method-a.md §A.6: θ = 0, v = 0.02 m/s) -----------
  const Section deployment = open(swarm, "deployment", keys_of("swarm.deployment"));
  Field<double> heading = number(deployment, "heading_deg", 0.0);
  Field<double> initial_speed = number(deployment, "initial_speed", 0.0);
  check(initial_speed, initial_speed.value >= 0.0, "must be >= 0");
  model.deployment.initial_speed = initial_speed.value;
  Field<double> square_side = number(deployment, "square_side", 0.0);
  check(square_side, square_side.value >= 0.0, "must be >= 0 (m; 0 = the follower cube)");
  model.deployment.square_side = square_side.value;
  Field<Vec3> square_center = vector(deployment, "square_center", Vec3::Zero());
  model.deployment.square_center = square_center.value;
  {
    // [jx, jy] (jz = 0, the plane) or [jx, jy, jz].
    const Section::Entry* e = deployment.find("position_jitter");
    Field<Vec3> jitter = vector(deployment, "position_jitter", Vec3::Zero(), e && e->value.IsSequence() && e->value.size() == 2);
    check(jitter, (jitter.value.array() >= 0.0).all(), "must be >= 0 on every axis (m)");
    if (e && jitter.ok && !deployment.find("positions"))
      add(value_mark(*e), child(deployment.path, "position_jitter"), "moves explicit positions: needs swarm.deployment.positions");
    if (jitter.ok) model.deployment.position_jitter = jitter.value;
  }
  if (count_ok) model.deployment.headings.assign(static_cast<std::size_t>(count), heading.value * kDeg);
  if (auto headings = numbers(deployment, "headings_deg")) {
    if (count_ok && headings->size() != static_cast<std::size_t>(count)) {
      add_at(child(deployment.path, "headings_deg"),
             fmt::format("expected exactly swarm.count = {} headings, got {}", count, headings->size()));
    } else {
      model.deployment.headings.clear();
      for (double h : *headings) model.deployment.headings.push_back(h * kDeg);
    }
  }

  // --- initial velocity box (docs/baseline-models.md §C.1: p uniform in [−2, −1]²) ---------
  if (const Section::Entry* e = deployment.find("initial_velocity"); e && !e->value.IsNull()) {
    const Section box = open(deployment, "initial_velocity", keys_of("swarm.deployment.initial_velocity"));
    // A corner is [vx, vy, vz], or [vx, vy] (vz = 0) for the plane.
    auto corner = [&](std::string_view key) {
      const Section::Entry* c = box.find(key);
      Field<Vec3> f = vector(box, key, Vec3::Zero(), c && c->value.IsSequence() && c->value.size() == 2);
      require(f, box, "m/s, [vx, vy] or [vx, vy, vz]");
      return f;
    };
    Field<Vec3> lo = corner("min");
    Field<Vec3> hi = corner("max");
    if (lo.ok)
      check(hi, (hi.value.array() >= lo.value.array()).all(),
            fmt::format("must be >= min = {} on every axis", lo.text));
    if (kinematics.ok && chosen != Kinematics::DoubleIntegrator && chosen != Kinematics::Holonomic)
      add(value_mark(*e), box.path,
          fmt::format("only double_integrator and holonomic robots take an initial velocity (swarm.kinematics is '{}')",
                      kinematics.value));
    else if (lo.ok && hi.ok && box.ok)
      model.deployment.initial_velocity = VelocityBox{lo.value, hi.value};
  }
  model.deployment.random_headings =
      choice(deployment, "random_headings", "false", {"true", "false"},
             " (true: every heading uniform in [-180, 180) deg, drawn per run; overrides heading_deg/headings_deg)")
          .value == "true";

  kinematics_ = chosen;
  wheel_base_ = wheel_base.value;
  wheel_max_speed_ = wheel_max.value;
  comm_range_ = comm_range.value;
  body_height_ = body_height.value;
  light_range_ = light_range.value;
  ideal_range_ = ideal_range.value;
  sonar_ring_ = sensor.value == "sonar_ring";
  ring_ = ring;
}

void Loader::load_positions(const Section& deployment, int count, bool count_ok, double body_radius,
                            bool body_radius_ok) {
  const Section::Entry* e = deployment.find("positions");
  const std::string path = child(deployment.path, "positions");
  if (!e || e->value.IsNull()) return;
  if (!e->value.IsSequence()) {
    add(value_mark(*e), path, fmt::format("expected a list of [x, y, z] positions, got {}", describe(e->value)));
    return;
  }
  if (count_ok && e->value.size() != static_cast<std::size_t>(count)) {
    add(value_mark(*e), path,
        fmt::format("expected exactly swarm.count = {} positions (followers first, the leader last), got {}",
                    count, e->value.size()));
  }
  std::vector<Vec3> positions;
  bool ok = true;
  for (std::size_t i = 0; i < e->value.size(); ++i) {
    const YAML::Node item = e->value[i];
    Field<Vec3> f;
    f.path = indexed(path, i);
    f.given = true;
    record(f.path, item.Mark());
    const YAML::Mark m = mark_known(item.Mark()) && !item.IsNull() ? item.Mark() : value_mark(*e);
    if (mark_known(m)) {
      f.line = m.line + 1;
      f.column = m.column + 1;
    }
    const auto v = vec3(item, m, f.path);
    if (!v) {
      ok = false;
      continue;
    }
    f.value = *v;
    f.text = format_vec(*v);
    check_clear(f, body_radius, body_radius_ok);
    positions.push_back(*v);
  }
  if (ok) scenario_.model.deployment.positions = std::move(positions);
}

// Written velocities are a state to start from exactly, so they are checked, not
// saturated: a speed above max_speed is an error, as is a second velocity source.
void Loader::load_velocities(const Section& deployment, int count, bool count_ok, double max_speed,
                             bool max_speed_ok) {
  const Section::Entry* e = deployment.find("velocities");
  const std::string path = child(deployment.path, "velocities");
  if (!e || e->value.IsNull()) return;
  if (!e->value.IsSequence()) {
    add(value_mark(*e), path, fmt::format("expected a list of [vx, vy, vz] velocities (m/s), got {}", describe(e->value)));
    return;
  }
  bool ok = true;
  if (count_ok && e->value.size() != static_cast<std::size_t>(count)) {
    add(value_mark(*e), path,
        fmt::format("expected exactly swarm.count = {} velocities (one per robot, in the order of positions), got {}",
                    count, e->value.size()));
    ok = false;
  }
  if (kinematics_ != Kinematics::DoubleIntegrator && kinematics_ != Kinematics::Holonomic) {
    add(value_mark(*e), path, "only double_integrator and holonomic robots take start velocities");
    ok = false;
  }
  if (const Section::Entry* box = deployment.find("initial_velocity"); box && !box->value.IsNull()) {
    add(value_mark(*e), path, "give either velocities or initial_velocity, not both");
    ok = false;
  }
  std::vector<Vec3> velocities;
  for (std::size_t i = 0; i < e->value.size(); ++i) {
    const YAML::Node item = e->value[i];
    const std::string item_path = indexed(path, i);
    record(item_path, item.Mark());
    const YAML::Mark m = mark_known(item.Mark()) && !item.IsNull() ? item.Mark() : value_mark(*e);
    const auto v = vec3(item, m, item_path);
    if (!v) {
      ok = false;
      continue;
    }
    if (max_speed_ok && v->norm() > max_speed) {
      add(m, item_path,
          fmt::format("speed {} m/s exceeds swarm.max_speed = {}", format_number(v->norm()), format_number(max_speed)));
      ok = false;
      continue;
    }
    velocities.push_back(*v);
  }
  if (ok) scenario_.model.deployment.velocities = std::move(velocities);
}

}  // namespace flocksim::detail
