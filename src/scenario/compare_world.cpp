// Putting a method on another scenario's world (flocksim compare): the rules of
// docs/comparison.md "How compare works", applied to the parsed document so that
// every value the world keeps is still checked, and reported, at its place in the file.
#include <fmt/core.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <iterator>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "flocksim/compare.hpp"
#include "flocksim/registry.hpp"
#include "loader.hpp"
#include "loader_impl.hpp"

namespace flocksim {

namespace {

constexpr std::string_view kKinematicsNames[] = {"holonomic", "unicycle", "double_integrator", "constant_speed"};

std::string_view kinematics_name(Kinematics k) { return kKinematicsNames[static_cast<int>(k)]; }

/// The engine keys of `swarm:` and `comms:` that describe a method's robots rather
/// than the world: dropped, so that the method's own defaults (MethodNeeds) apply.
constexpr std::string_view kMethodSwarmKeys[] = {"max_speed", "leader_max_speed", "process_noise_sigma",
                                                 "obstacle_sensor", "sonar_ring", "ideal_sensor_range",
                                                 "comm_range", "planar"};
/// Hardware that only means something with the kinematics it belongs to.
constexpr std::string_view kKinematicsKeys[] = {"wheel_base", "wheel_max_speed", "max_acceleration"};

std::string number_text(double v) { return fmt::format("{}", v); }

/// The map at `key` of `parent`, created when absent or written empty.
YAML::Node section(YAML::Node parent, const char* key) {
  if (!parent[key] || parent[key].IsNull()) parent[key] = YAML::Node(YAML::NodeType::Map);
  return parent[key];
}

bool is_map(const YAML::Node& n) { return n && n.IsMap(); }

/// One `compare.<method>` entry: its key path and the value node (with its file position).
struct FileOverride {
  std::string key_path;
  YAML::Node key;
  YAML::Node value;
};

std::vector<FileOverride> file_overrides(const YAML::Node& root, const std::string& method) {
  std::vector<FileOverride> out;
  const YAML::Node compare = root["compare"];
  if (!is_map(compare)) return out;
  for (auto it = compare.begin(); it != compare.end(); ++it) {
    if (!it->first.IsScalar() || it->first.Scalar() != method || !it->second.IsMap()) continue;
    for (auto kv = it->second.begin(); kv != it->second.end(); ++kv)
      out.push_back(FileOverride{kv->first.Scalar(), kv->first, kv->second});
  }
  return out;
}

ScenarioIssue issue_at_mark(const std::string& file, const YAML::Mark& m, std::string key_path, std::string message) {
  const bool known = detail::mark_known(m);
  return ScenarioIssue{file, known ? m.line + 1 : 0, known ? m.column + 1 : 0, std::move(key_path), std::move(message)};
}

/// Writes `o.value` (the node itself, keeping its position) at `o.key_path` of `root`.
void set_node(YAML::Node& root, const FileOverride& o, const std::string& file, const std::string& method) {
  const std::string at = "compare." + method + "." + o.key_path;
  // The loader has checked the path (compare_key_problem); only list indexes can still be out of range.
  std::vector<std::pair<std::string, std::size_t>> steps;
  {
    std::size_t i = 0;
    const std::string& p = o.key_path;
    while (i < p.size()) {
      if (p[i] == '.') ++i;
      if (p[i] == '[') {
        const std::size_t close = p.find(']', i);
        steps.emplace_back("", std::stoul(p.substr(i + 1, close - i - 1)));
        i = close + 1;
        continue;
      }
      const std::size_t end = p.find_first_of(".[", i);
      steps.emplace_back(p.substr(i, end == std::string::npos ? std::string::npos : end - i), 0);
      i = end == std::string::npos ? p.size() : end;
    }
  }
  YAML::Node node;
  node.reset(root);
  for (std::size_t s = 0; s < steps.size(); ++s) {
    const auto& [key, index] = steps[s];
    const bool last = s + 1 == steps.size();
    if (key.empty()) {
      if (!node.IsSequence() || index >= node.size())
        throw ScenarioError({issue_at_mark(file, o.key.Mark(), at,
                                           fmt::format("the world has no item [{}] there (an override changes list "
                                                       "items, it cannot add them)",
                                                       index))});
      if (last) {
        node[index] = o.value;
      } else {
        YAML::Node next = node[index];
        node.reset(next);
      }
      continue;
    }
    if (node.IsNull()) node = YAML::Node(YAML::NodeType::Map);
    if (!node.IsMap())
      throw ScenarioError({issue_at_mark(file, o.key.Mark(), at, fmt::format("the world's value there is not a map, so it has no key '{}'", key))});
    if (last) {
      node[key] = o.value;
    } else {
      if (!node[key] || node[key].IsNull()) node[key] = YAML::Node(YAML::NodeType::Map);
      YAML::Node next = node[key];
      node.reset(next);
    }
  }
}

/// A planar world's point written [x, y] as [x, y, 0], for a method that reads [x, y, z].
void pad_point(YAML::Node point) {
  if (point && point.IsSequence() && point.size() == 2) point.push_back("0");
}

/// Whether the world needs three dimensions: a planar method cannot run on it.
bool world_is_3d(const Model& ref, const MethodInfo& ref_method) {
  if (ref_method.needs.planar) return false;
  if (!ref.robots.empty() && ref.robots.front().planar) return false;
  if (ref.mission.goal && ref.mission.goal->z() != 0.0) return true;
  if (ref.deployment.positions.empty()) return true;  // followers drawn in a cube
  return std::any_of(ref.deployment.positions.begin(), ref.deployment.positions.end(),
                     [](const Vec3& p) { return p.z() != 0.0; });
}

/// The written time.dt of the overrides, if one parses as a number (else the method's default).
double method_dt(const MethodInfo& m, const std::vector<FileOverride>& file, const std::vector<ScenarioOverride>& cli) {
  double dt = m.needs.dt;
  const auto take = [&](const std::string& text) {
    if (const auto v = detail::parse_double(text); v && *v > 0.0 && std::isfinite(*v)) dt = *v;
  };
  for (const FileOverride& o : file)
    if (o.key_path == "time.dt" && o.value.IsScalar()) take(o.value.Scalar());
  for (const ScenarioOverride& o : cli)
    if (o.key_path == "time.dt") take(o.value);
  return dt;
}

/// The --set overrides that concern `method`: the engine's keys, and its own
/// section. Not time.max_steps: it counts the world's steps, and is in the
/// horizon already (a method's own step count comes from its dt).
std::vector<ScenarioOverride> overrides_for(const std::vector<ScenarioOverride>& overrides, const std::string& method) {
  std::vector<ScenarioOverride> out;
  for (const ScenarioOverride& o : overrides) {
    const std::string first = o.key_path.substr(0, o.key_path.find_first_of(".["));
    if (first != method && find_method(first)) continue;
    if (o.key_path == "time.max_steps") continue;
    out.push_back(o);
  }
  return out;
}

MethodOnWorld put_on_world(std::string_view yaml, const std::string& file, const Scenario& reference, double horizon,
                           const MethodInfo& m, const std::vector<ScenarioOverride>& overrides) {
  const Model& ref = reference.model;
  const MethodInfo& ref_method = method_of(ref);
  MethodOnWorld out{m.name, std::nullopt, ""};

  // Reasons a method cannot run here at all, said plainly (before the loader's detail).
  const bool three_d = world_is_3d(ref, ref_method);
  if (m.needs.planar && three_d) {
    out.reason = "planar method in a 3D world";
    return out;
  }
  if (m.needs.goal_required && !ref.mission.goal) {
    out.reason = "needs a goal (the world has no mission.goal)";
    return out;
  }
  if (m.needs.positions_required && ref.deployment.positions.empty()) {
    out.reason = "needs explicit start positions (the world draws swarm.deployment at random)";
    return out;
  }

  YAML::Node root = detail::parse_scenario_yaml(yaml, file);
  const std::vector<FileOverride> file_set = file_overrides(root, m.name);
  root["controller"] = m.name;
  root.remove("compare");
  for (const MethodInfo& other : method_registry()) root.remove(other.name);

  // Time: the world's horizon in seconds, the method's step.
  const double dt = method_dt(m, file_set, overrides);
  YAML::Node time = section(root, "time");
  time.remove("dt");
  time["max_steps"] = std::to_string(std::max<long long>(1, std::llround(std::ceil(horizon / dt - 1e-9))));

  // Swarm: the world's robots (count, body, start); the method's hardware.
  YAML::Node swarm = section(root, "swarm");
  for (std::string_view k : kMethodSwarmKeys) swarm.remove(std::string(k));
  const Kinematics world_kinematics = ref.robots.front().kinematics;
  const bool keep_kinematics =
      world_kinematics == m.needs.kinematics ||
      std::find(m.needs.kinematics_allowed.begin(), m.needs.kinematics_allowed.end(), world_kinematics) !=
          m.needs.kinematics_allowed.end();
  if (keep_kinematics) {
    swarm["kinematics"] = std::string(kinematics_name(world_kinematics));
  } else {
    swarm.remove("kinematics");
    for (std::string_view k : kKinematicsKeys) swarm.remove(std::string(k));
  }
  if (!swarm["body_radius"]) swarm["body_radius"] = number_text(ref.robots.front().body_radius);
  YAML::Node deployment = section(swarm, "deployment");
  if (!three_d && !m.needs.planar) {
    swarm["planar"] = "true";  // a 2D world keeps every method in its plane
    if (ref_method.needs.planar) {
      if (deployment["positions"] && deployment["positions"].IsSequence())
        for (YAML::Node p : deployment["positions"]) pad_point(p);
      if (deployment["velocities"] && deployment["velocities"].IsSequence())
        for (YAML::Node v : deployment["velocities"]) pad_point(v);
      pad_point(deployment["leader"]);
      if (is_map(root["mission"])) pad_point(root["mission"]["goal"]);
    }
  }
  if (ref.deployment.positions.empty() && !deployment["follower_half_width"])
    deployment["follower_half_width"] = number_text(ref.deployment.follower_half_width);

  if (is_map(root["comms"])) root["comms"].remove("line_of_sight");

  if (ref.mission.goal) {
    YAML::Node mission = section(root, "mission");
    if (!mission["goal_tolerance"]) mission["goal_tolerance"] = number_text(ref.mission.goal_tolerance);
  }

  // Then the file's compare.<method> entries, then --set (the command line wins).
  for (const FileOverride& o : file_set) set_node(root, o, file, m.name);
  std::vector<std::string> overridden;
  for (const ScenarioOverride& o : overrides_for(overrides, m.name)) detail::apply_override(root, o, overridden);

  // A kinematics the method's controller cannot drive, asked for by an override.
  if (const YAML::Node k = root["swarm"]["kinematics"]; k && k.IsScalar()) {
    const auto it = std::find(std::begin(kKinematicsNames), std::end(kKinematicsNames), k.Scalar());
    if (it != std::end(kKinematicsNames)) {
      const auto chosen = static_cast<Kinematics>(it - std::begin(kKinematicsNames));
      if (chosen != m.needs.kinematics &&
          std::find(m.needs.kinematics_allowed.begin(), m.needs.kinematics_allowed.end(), chosen) ==
              m.needs.kinematics_allowed.end()) {
        std::string allowed(kinematics_name(m.needs.kinematics));
        for (Kinematics a : m.needs.kinematics_allowed) allowed += ", " + std::string(kinematics_name(a));
        out.reason = fmt::format("kinematics {} not allowed (its controller drives: {})", k.Scalar(), allowed);
        return out;
      }
    }
  }

  try {
    out.scenario = detail::load_scenario_node(root, file, overridden);
  } catch (const ScenarioError& e) {
    // A problem with an override is the user's input; anything else is the
    // world not fitting the method, which is a row of the comparison.
    std::vector<ScenarioIssue> input;
    for (ScenarioIssue issue : e.issues()) {
      if (!issue.option.empty()) {
        input.push_back(issue);
        continue;
      }
      for (const FileOverride& o : file_set)
        if (detail::under_override({o.key_path}, issue.key_path)) {
          issue.key_path = "compare." + m.name + "." + issue.key_path;
          // A cross-field check locates its key by the marks of the document's
          // keys; this one was written in the compare: entry.
          if (issue.line == 0) {
            const ScenarioIssue at = issue_at_mark(file, o.value.Mark(), "", "");
            issue.line = at.line;
            issue.column = at.column;
          }
          if (const auto by = issue.message.rfind(" by default)"); by != std::string::npos)
            issue.message.erase(by, 11);
          input.push_back(issue);
          break;
        }
    }
    if (!input.empty()) throw ScenarioError(std::move(input));
    const ScenarioIssue& first = e.issues().front();
    out.reason = fmt::format("does not load on this world: {}{}{}", first.key_path, first.key_path.empty() ? "" : ": ",
                             first.message);
  }
  return out;
}

}  // namespace

std::vector<MethodOnWorld> put_methods_on_world(std::string_view yaml, const std::string& name,
                                                const std::vector<ScenarioOverride>& overrides,
                                                const std::vector<std::string>& methods) {
  std::vector<const MethodInfo*> infos;
  for (const std::string& method : methods) {
    const MethodInfo* m = find_method(method);
    if (!m) {
      std::vector<std::string> names;
      for (const MethodInfo& info : method_registry()) names.push_back(info.name);
      const auto hint = suggest(method, names);
      throw std::invalid_argument(hint ? fmt::format("unknown method '{}' (did you mean '{}'?)", method, *hint)
                                       : fmt::format("unknown method '{}' (registered: {})", method,
                                                     detail::join(names)));
    }
    infos.push_back(m);
  }
  // The world as written (with --set) must itself be a valid scenario: it is
  // the reference every method is put on, and it checks the compare: section.
  const Scenario reference = load_scenario_text(yaml, name, overrides);
  // The horizon is the world's: its file's dt times its step count (--set
  // time.max_steps counts those steps). A --set time.dt sets every method's
  // step, not the horizon, so the horizon is taken without it.
  std::vector<ScenarioOverride> without_dt;
  std::copy_if(overrides.begin(), overrides.end(), std::back_inserter(without_dt),
               [](const ScenarioOverride& o) { return o.key_path != "time.dt"; });
  const auto horizon_of = [](const Model& h) { return h.dt * h.max_steps; };
  const double horizon = without_dt.size() == overrides.size()
                             ? horizon_of(reference.model)
                             : horizon_of(load_scenario_text(yaml, name, without_dt).model);
  std::vector<MethodOnWorld> out;
  for (const MethodInfo* m : infos) out.push_back(put_on_world(yaml, name, reference, horizon, *m, overrides));
  return out;
}

}  // namespace flocksim
