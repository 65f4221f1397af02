// The key schema: the keys of every map section of a scenario file, the
// engine's and each registered method's, so each level is checked against one
// list and a key written in the wrong section can be pointed to its right place.
#include <algorithm>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "flocksim/registry.hpp"
#include "flocksim/scenario.hpp"
#include "loader_impl.hpp"

namespace flocksim {

namespace detail {

namespace {

/// The engine's own sections; every method adds its `<name>:` section (method_sections()).
const Schema& engine_schema() {
  static const Schema sections = {
      {"", {"name", "description", "controller", "seed", "time", "world", "swarm", "comms", "mission", "faults",
           "metrics", "compare"}},
      {"time", {"dt", "max_steps"}},
      {"world", {"obstacles", "contact", "periodic", "robot_collisions", "light", "physics", "rigid"}},
      {"world.rigid", {"iterations", "mass", "max_force", "max_torque"}},
      {"world.obstacles[]", {"sphere", "box", "circle", "polygon", "regular_polygon", "rectangle", "plane", "cylinder"}},
      {"world.obstacles[].sphere", {"center", "radius"}},
      {"world.obstacles[].box", {"min", "max"}},
      {"world.obstacles[].circle", {"center", "radius"}},
      {"world.obstacles[].polygon", {"vertices"}},
      {"world.obstacles[].regular_polygon", {"center", "circumradius", "sides", "rotation_deg"}},
      {"world.obstacles[].rectangle", {"center", "width", "height", "rotation_deg"}},
      {"world.obstacles[].plane", {"point", "normal"}},
      {"world.obstacles[].cylinder", {"center", "radius", "z_min", "z_max"}},
      {"swarm", {"count", "max_speed", "leader_max_speed", "body_radius", "process_noise_sigma", "deployment",
                 "kinematics", "wheel_base", "wheel_max_speed", "obstacle_sensor", "sonar_ring",
                 "ideal_sensor_range", "comm_range", "max_acceleration", "planar", "occlusion",
                 "line_of_sight", "body_height", "light_sensor"}},
      {"swarm.light_sensor", {"range", "occlusion"}},
      {"swarm.sonar_ring", {"bearings_deg", "cone_deg", "rays_per_sonar", "min_range", "max_range", "see_robots"}},
      {"swarm.deployment", {"leader", "follower_half_width", "max_redraws", "positions", "heading_deg",
                            "headings_deg", "initial_speed", "initial_velocity", "region",
                            "random_headings", "square_side", "square_center", "position_jitter",
                            "velocities", "no_overlap"}},
      {"swarm.deployment.initial_velocity", {"min", "max"}},
      {"comms", {"delay_steps", "loss_probability", "line_of_sight"}},
      {"mission", {"goal", "goal_tolerance", "stall_timeout"}},
      {"faults", {"disable", "cuts", "message_loss", "message_delay_steps", "sensor_noise", "drift",
                  "leader_loss_grace"}},
      {"faults.disable[]", {"robot", "time"}},
      {"faults.cuts[]", {"between", "from", "until"}},
      {"faults.message_loss", {"leader", "peer"}},
      {"faults.message_delay_steps", {"leader", "peer"}},
      {"faults.sensor_noise", {"neighbour_sigma", "sonar_sigma"}},
      {"faults.drift", {"velocity", "gradient"}},
      {"metrics", {"enabled", "link_range", "deviation_distance", "every", "connectivity"}},
  };
  return sections;
}

/// The keys of each method's parameter section and its sub-sections, from its visit().
Schema method_sections(const MethodInfo& m) {
  Schema out{{m.name, {}}};
  if (!m.modes.empty()) out[0].second.push_back("mode");
  AnyParams params = m.defaults(0);
  for (const ParamRow& row : param_rows([&](ParamVisitor& v) { params.visit(v); })) {
    const std::size_t dot = row.key.rfind('.');
    const std::string section = dot == std::string::npos ? m.name : m.name + "." + row.key.substr(0, dot);
    const std::string key = dot == std::string::npos ? row.key : row.key.substr(dot + 1);
    auto it = std::find_if(out.begin(), out.end(), [&](const auto& e) { return e.first == section; });
    if (it == out.end()) it = out.insert(out.end(), {section, {}});
    it->second.push_back(key);
  }
  return out;
}

}  // namespace

const Schema& schema() {
  static Schema sections;
  static std::size_t methods = 0;
  if (sections.empty() || methods != method_registry().size()) {
    sections = engine_schema();
    for (const MethodInfo& m : method_registry()) {
      sections[0].second.push_back(m.name);
      for (auto& entry : method_sections(m)) sections.push_back(std::move(entry));
    }
    methods = method_registry().size();
  }
  return sections;
}

const std::vector<std::string>& keys_of(std::string_view section) {
  for (const auto& [path, keys] : schema())
    if (path == section) return keys;
  static const std::vector<std::string> none;
  return none;
}

std::string home_of(std::string_view key) {
  std::vector<std::string> homes;
  for (const auto& [path, keys] : schema())
    if (std::find(keys.begin(), keys.end(), key) != keys.end()) homes.push_back(child(path, key));
  return join(homes);
}

}  // namespace detail

std::vector<std::pair<std::string, std::vector<std::string>>> scenario_schema() { return detail::schema(); }

}  // namespace flocksim
