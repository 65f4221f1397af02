// The `compare:` section: per-method overrides that `flocksim compare` applies
// when it puts a method on this scenario's world (docs/comparison.md). A run
// ignores the section, but every run still checks it, so that a typo in a
// method name or a key is found at its file position, not later by compare.
#include <fmt/core.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <optional>
#include <string>
#include <vector>

#include "flocksim/registry.hpp"
#include "loader_impl.hpp"

namespace flocksim::detail {

std::optional<std::vector<std::string>> key_path_steps(const std::string& key_path) {
  std::vector<std::string> steps;
  std::size_t i = 0;
  while (i < key_path.size()) {
    if (key_path[i] == '[') {
      const std::size_t close = key_path.find(']', i);
      if (steps.empty() || close == std::string::npos || close == i + 1) return std::nullopt;
      for (std::size_t k = i + 1; k < close; ++k)
        if (!std::isdigit(static_cast<unsigned char>(key_path[k]))) return std::nullopt;
      steps.emplace_back("[]");
      i = close + 1;
      if (i < key_path.size() && key_path[i] != '.' && key_path[i] != '[') return std::nullopt;
      continue;
    }
    if (key_path[i] == '.') {
      if (steps.empty()) return std::nullopt;
      ++i;
    }
    const std::size_t end = key_path.find_first_of(".[]", i);
    const std::string key = key_path.substr(i, end == std::string::npos ? std::string::npos : end - i);
    if (key.empty() || (end != std::string::npos && key_path[end] == ']')) return std::nullopt;
    steps.push_back(key);
    i = end == std::string::npos ? key_path.size() : end;
  }
  if (steps.empty()) return std::nullopt;
  return steps;
}

std::string compare_key_problem(const std::string& key_path, const std::string& method) {
  const auto steps = key_path_steps(key_path);
  if (!steps) return "malformed key path (expected a dotted scenario key such as swarm.max_speed or world.obstacles[0].sphere.radius)";
  const std::string& first = steps->front();
  // What compare sets itself, or what would make the row another scenario.
  if (first == "controller" || first == "compare" || first == "name" || first == "description" || first == "seed")
    return fmt::format("'{}' cannot be overridden per method (compare sets the controller; the world keeps its name and seed)",
                       first);
  if (first != method && find_method(first))
    return fmt::format("'{}' is another method's section; only {}'s own section or the engine's keys may be set here",
                       first, method);
  std::string section;
  for (std::size_t s = 0; s < steps->size(); ++s) {
    const std::string& step = (*steps)[s];
    if (step == "[]") {
      section += "[]";
      continue;
    }
    const std::vector<std::string>& keys = keys_of(section);
    if (keys.empty())
      return fmt::format("{} is a value, not a section: it has no key '{}'", section, step);
    if (std::find(keys.begin(), keys.end(), step) == keys.end()) {
      const std::string where = section.empty() ? "the top level" : section;
      if (const auto hint = suggest(step, keys))
        return fmt::format("unknown key '{}' in {} (did you mean '{}'?)", step, where, *hint);
      return fmt::format("unknown key '{}' in {} (expected one of: {})", step, where, join(keys));
    }
    section = child(section, step);
  }
  return "";
}

void Loader::load_compare(const Section& top) {
  const Section::Entry* e = top.find("compare");
  if (!e || e->value.IsNull()) return;
  if (!e->value.IsMap()) {
    add(value_mark(*e), "compare",
        fmt::format("expected a map of method name to {{key.path: value, ...}}, got {}", describe(e->value)));
    return;
  }
  std::vector<std::string> names;
  for (const MethodInfo& m : method_registry()) names.push_back(m.name);
  std::vector<std::string> seen;
  for (auto it = e->value.begin(); it != e->value.end(); ++it) {
    const YAML::Node key = it->first;
    const YAML::Node value = it->second;
    if (!key.IsScalar()) {
      add(key.Mark(), "compare", fmt::format("expected a method name, got {}", describe(key)));
      continue;
    }
    const std::string name = key.Scalar();
    const std::string path = child("compare", name);
    if (std::find(names.begin(), names.end(), name) == names.end()) {
      const auto hint = suggest(name, names);
      add(key.Mark(), path,
          hint ? fmt::format("unknown method '{}' (did you mean '{}'?)", name, *hint)
               : fmt::format("unknown method '{}' (registered: {})", name, join(names)));
      continue;
    }
    if (std::find(seen.begin(), seen.end(), name) != seen.end()) {
      add(key.Mark(), path, fmt::format("duplicate method '{}'", name));
      continue;
    }
    seen.push_back(name);
    record(path, key.Mark());
    if (value.IsNull()) continue;
    if (!value.IsMap()) {
      add(value.Mark(), path,
          fmt::format("expected a map of scenario key paths to values (e.g. {{time.dt: 0.1}}), got {}", describe(value)));
      continue;
    }
    std::vector<std::string> keys_seen;
    for (auto kv = value.begin(); kv != value.end(); ++kv) {
      const YAML::Node k = kv->first;
      if (!k.IsScalar()) {
        add(k.Mark(), path, fmt::format("expected a scenario key path, got {}", describe(k)));
        continue;
      }
      const std::string key_path = k.Scalar();
      const std::string at = child(path, key_path);
      if (std::find(keys_seen.begin(), keys_seen.end(), key_path) != keys_seen.end()) {
        add(k.Mark(), at, fmt::format("duplicate key '{}'", key_path));
        continue;
      }
      keys_seen.push_back(key_path);
      if (const std::string problem = compare_key_problem(key_path, name); !problem.empty()) {
        add(k.Mark(), at, problem);
        continue;
      }
      record(at, k.Mark());
    }
  }
}

}  // namespace flocksim::detail
