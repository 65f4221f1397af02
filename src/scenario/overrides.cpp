// Scenario overrides (`--set KEY=VALUE`): the file is parsed, each override is
// written into the document along its key path, and the ordinary loader runs
// on the result, so an override is checked exactly like the key in a file.
#include <fmt/core.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "flocksim/scenario.hpp"
#include "loader.hpp"

namespace flocksim {

namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front()))) s.remove_prefix(1);
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.remove_suffix(1);
  return s;
}

[[noreturn]] void fail(const std::string& key_path, std::string message) {
  ScenarioIssue issue;
  issue.key_path = key_path;
  issue.message = std::move(message);
  issue.option = "--set";
  throw ScenarioError({std::move(issue)});
}

/// One step of a key path: a map key, or a list index.
struct Step {
  std::string key;  ///< empty for an index
  std::size_t index = 0;
  std::string path;  ///< the key path up to and including this step
};

/// "world.obstacles[0].sphere.radius" → world, obstacles, [0], sphere, radius.
std::vector<Step> split_path(const std::string& key_path) {
  if (key_path.empty()) fail("", "empty key (expected KEY=VALUE, e.g. swarm.count=12)");
  std::vector<Step> steps;
  std::size_t i = 0;
  while (i < key_path.size()) {
    const std::string so_far = key_path.substr(0, i);
    if (key_path[i] == '[') {
      const std::size_t close = key_path.find(']', i);
      const std::string digits = close == std::string::npos ? "" : key_path.substr(i + 1, close - i - 1);
      const bool numeric =
          !digits.empty() && digits.size() <= 9 &&
          std::all_of(digits.begin(), digits.end(), [](char c) { return std::isdigit(static_cast<unsigned char>(c)); });
      if (steps.empty() || !numeric)
        fail(key_path, fmt::format("malformed key path: expected a list index such as [0] after '{}'", so_far));
      steps.push_back(Step{"", std::stoul(digits), key_path.substr(0, close + 1)});
      i = close + 1;
      if (i < key_path.size() && key_path[i] != '.' && key_path[i] != '[')
        fail(key_path, fmt::format("malformed key path: expected '.' or '[' after '{}'", steps.back().path));
      continue;
    }
    if (key_path[i] == '.') {
      if (steps.empty()) fail(key_path, "malformed key path: it starts with '.'");
      ++i;
    }
    const std::size_t end = key_path.find_first_of(".[]", i);
    const std::string key = key_path.substr(i, end == std::string::npos ? std::string::npos : end - i);
    if (key.empty() || (end != std::string::npos && key_path[end] == ']'))
      fail(key_path, so_far.empty() ? std::string("malformed key path: it must start with a key name")
                                    : fmt::format("malformed key path: expected a key name after '{}'", so_far));
    i = end == std::string::npos ? key_path.size() : end;
    steps.push_back(Step{key, 0, key_path.substr(0, i)});
  }
  return steps;
}

std::string kind(const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Scalar: return fmt::format("the value '{}'", node.Scalar());
    case YAML::NodeType::Sequence: return fmt::format("a list of {} items", node.size());
    case YAML::NodeType::Map: return "a map";
    default: return "empty";
  }
}

/// Writes `o` into `root`; appends to `overridden` the key path set and every map it had to create.
void apply(YAML::Node& root, const ScenarioOverride& o, std::vector<std::string>& overridden) {
  const std::string key_path(trim(o.key_path));
  const std::vector<Step> steps = split_path(key_path);
  YAML::Node value;
  try {
    value = YAML::Load(o.value);
  } catch (const YAML::Exception& e) {
    fail(key_path, fmt::format("malformed YAML value '{}': {}", o.value, e.msg));
  }

  // A file with no document at all is an empty map for this purpose.
  if (!root.IsDefined() || root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
  // yaml-cpp's Node is a handle: assigning to `at` would overwrite the node it
  // refers to, so it is moved along the path with reset(). Every container is
  // checked before indexing because a non-const operator[] silently turns a
  // list into a map (string key) or grows it (index == size).
  YAML::Node at;
  at.reset(root);
  std::string parent = "the document";
  for (std::size_t s = 0; s < steps.size(); ++s) {
    const Step& step = steps[s];
    const bool last = s + 1 == steps.size();
    if (step.key.empty()) {
      if (!at.IsSequence())
        fail(key_path, fmt::format("{} is {}, not a list, so it has no item {}", parent, kind(at),
                                   step.path.substr(step.path.rfind('['))));
      if (step.index >= at.size())
        fail(key_path, fmt::format("{} has {} item{}: index {} does not exist (an override changes list items, "
                                   "it cannot add them)",
                                   parent, at.size(), at.size() == 1 ? "" : "s", step.index));
      if (last) {
        at[step.index] = value;
      } else {
        YAML::Node next = at[step.index];
        at.reset(next);
      }
    } else {
      if (at.IsNull()) at = YAML::Node(YAML::NodeType::Map);  // a section written empty (`comms:`)
      if (!at.IsMap()) fail(key_path, fmt::format("{} is {}, not a map, so it has no key '{}'", parent, kind(at), step.key));
      if (last) {
        at[step.key] = value;
      } else {
        if (!at[step.key].IsDefined()) {
          if (steps[s + 1].key.empty())
            fail(key_path, fmt::format("{} is not in the file, so it has no item {}", step.path,
                                       steps[s + 1].path.substr(step.path.size())));
          at[step.key] = YAML::Node(YAML::NodeType::Map);
          overridden.push_back(step.path);
        }
        YAML::Node next = at[step.key];
        at.reset(next);
      }
    }
    parent = step.path;
  }
  overridden.push_back(key_path);
}

/// The document of `yaml` with `overrides` applied, and the key paths they set.
YAML::Node overridden_document(std::string_view yaml, const std::string& name,
                               const std::vector<ScenarioOverride>& overrides, std::vector<std::string>& overridden) {
  YAML::Node root = detail::parse_scenario_yaml(yaml, name);
  for (const ScenarioOverride& o : overrides) apply(root, o, overridden);
  return root;
}

/// Emits `node` keeping what the loader distinguishes: a quoted scalar stays
/// quoted (a number written "1" is a string) and flow collections stay flow.
/// Emitting the Node directly would drop the quotes.
void emit(YAML::Emitter& out, const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Map:
      if (node.Style() == YAML::EmitterStyle::Flow) out << YAML::Flow;
      out << YAML::BeginMap;
      for (auto it = node.begin(); it != node.end(); ++it) {
        out << YAML::Key;
        emit(out, it->first);
        out << YAML::Value;
        emit(out, it->second);
      }
      out << YAML::EndMap;
      break;
    case YAML::NodeType::Sequence:
      if (node.Style() == YAML::EmitterStyle::Flow) out << YAML::Flow;
      out << YAML::BeginSeq;
      for (const YAML::Node& item : node) emit(out, item);
      out << YAML::EndSeq;
      break;
    case YAML::NodeType::Scalar:
      if (node.Tag() == "!") out << YAML::DoubleQuoted;
      out << node.Scalar();
      break;
    case YAML::NodeType::Null:
    case YAML::NodeType::Undefined:
      out << YAML::Null;
      break;
  }
}

}  // namespace

namespace detail {

void apply_override(YAML::Node& root, const ScenarioOverride& o, std::vector<std::string>& overridden) {
  apply(root, o, overridden);
}

}  // namespace detail

ScenarioOverride parse_override(std::string_view text) {
  const std::size_t eq = text.find('=');
  if (eq == std::string_view::npos)
    throw std::invalid_argument(fmt::format("--set '{}': expected KEY=VALUE (no '='), e.g. swarm.count=12", text));
  const std::string_view key = trim(text.substr(0, eq));
  if (key.empty())
    throw std::invalid_argument(fmt::format("--set '{}': expected KEY=VALUE (the KEY is empty), e.g. swarm.count=12", text));
  return ScenarioOverride{std::string(key), std::string(text.substr(eq + 1))};
}

std::string to_string(const ScenarioOverride& o) { return o.key_path + "=" + o.value; }

Scenario load_scenario_text(std::string_view yaml, const std::string& name,
                            const std::vector<ScenarioOverride>& overrides) {
  std::vector<std::string> overridden;
  const YAML::Node root = overridden_document(yaml, name, overrides, overridden);
  return detail::load_scenario_node(root, name, std::move(overridden));
}

Scenario load_scenario_file(const std::string& path, const std::vector<ScenarioOverride>& overrides) {
  return load_scenario_text(read_scenario_file(path), path, overrides);
}

std::string effective_scenario_yaml(std::string_view yaml, const std::string& name,
                                    const std::vector<ScenarioOverride>& overrides) {
  const Scenario scenario = load_scenario_text(yaml, name, overrides);  // only a valid scenario is written
  if (overrides.empty()) return std::string(yaml);
  std::vector<std::string> overridden;
  YAML::Node root = overridden_document(yaml, name, overrides, overridden);
  // The default name is the file's stem; a copy under another file name must
  // keep it, or its runs would be reported under a different scenario name.
  if (!root["name"]) root["name"] = scenario.model.name;
  YAML::Emitter out;
  emit(out, root);
  if (!out.good()) throw std::runtime_error("cannot write the effective scenario: " + out.GetLastError());
  std::string text = fmt::format("# The scenario {} with these overrides applied, in order:\n", name);
  for (const ScenarioOverride& o : overrides) {
    std::string line = "--set " + to_string(o);
    for (char& c : line)
      if (c == '\n' || c == '\r') c = ' ';  // one comment line per override
    text += "#   " + line + "\n";
  }
  text += "# (the file's own comments are not kept)\n";
  text += out.c_str();
  text += "\n";
  return text;
}

}  // namespace flocksim
