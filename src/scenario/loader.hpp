// Internal to src/scenario: the loader's entry points below text, shared by
// scenario.cpp (the schema and loader) and overrides.cpp (--set KEY=VALUE).
#pragma once

#include <yaml-cpp/yaml.h>

#include <string>
#include <string_view>
#include <vector>

#include "flocksim/scenario.hpp"

namespace flocksim::detail {

/// The single YAML document of `text`; throws ScenarioError at the parser's position in `file`.
YAML::Node parse_scenario_yaml(std::string_view text, const std::string& file);

/// Loads and validates the document `root` read from `file`. Issues at or below
/// a key path of `overridden` are reported as "--set KEY" (those nodes have no
/// position in the file). Throws ScenarioError listing every problem.
Scenario load_scenario_node(const YAML::Node& root, const std::string& file, std::vector<std::string> overridden);

/// Writes the override `o` into `root` (as `--set` does); appends to `overridden` the
/// key path set and every map it had to create. Throws ScenarioError at "--set KEY".
void apply_override(YAML::Node& root, const ScenarioOverride& o, std::vector<std::string>& overridden);

/// True when `key_path` is one of `overridden` or lies below one: "a.b" covers
/// "a.b", "a.b.c" and "a.b[0]" but not "a.bc".
inline bool under_override(const std::vector<std::string>& overridden, std::string_view key_path) {
  for (const std::string& o : overridden) {
    if (key_path.size() < o.size() || key_path.substr(0, o.size()) != o) continue;
    if (key_path.size() == o.size() || key_path[o.size()] == '.' || key_path[o.size()] == '[') return true;
  }
  return false;
}

}  // namespace flocksim::detail
