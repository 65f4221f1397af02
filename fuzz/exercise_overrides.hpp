// The body of the `--set` fuzzer (fuzz/fuzz_overrides.cpp), shared with its
// regression test: overrides applied to a shipped scenario, where most user
// mistakes happen. An input is text: its first line names a shipped scenario
// (any other line picks one by its bytes), every further line is one
// KEY=VALUE as `flocksim run --set` takes it.
#pragma once

#include <cstddef>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "exercise_scenario.hpp"
#include "flocksim/model_json.hpp"

namespace flocksim::fuzz {

/// Overrides read from one input, at most (a longer list only repeats the loader's work).
inline constexpr std::size_t kMaxOverrides = 8;

/// (name, text) of every shipped scenario, read once, in shipped_scenarios() order.
inline const std::vector<std::pair<std::string, std::string>>& shipped_texts() {
  static const std::vector<std::pair<std::string, std::string>> texts = [] {
    std::vector<std::pair<std::string, std::string>> out;
    for (const ShippedScenario& s : shipped_scenarios()) out.emplace_back(s.name, read_scenario_file(s.path));
    if (out.empty()) throw std::runtime_error("fuzz_overrides: no shipped scenarios at " + shipped_scenario_dir());
    return out;
  }();
  return texts;
}

/// Robots of a model whose specs the round-trip check compares one by one, at most.
inline constexpr std::size_t kComparedRobots = 64;

/// model_json(model), but of a swarm over kComparedRobots only the first
/// kComparedRobots - 1 robots and the last (the leader) are written, after
/// their count. The loader fills every robot from the same swarm-level values
/// (and the leader from its own), which the rest of the JSON holds, so the
/// others add nothing to the comparison but its cost: with every robot's JSON,
/// an input on stress/argos_100000.yaml took 4.2 s (0.9 s now) and one on
/// argos_10000.yaml 99 ms (7 ms), in the g++ -O2 build (docs/fuzzing.md).
inline std::string compared_model_json(const Model& model) {
  if (model.robots.size() <= kComparedRobots) return model_json(model);
  Model head = model;
  head.robots.erase(head.robots.begin() + static_cast<std::ptrdiff_t>(kComparedRobots - 1), head.robots.end() - 1);
  return std::to_string(model.robots.size()) + " robots\n" + model_json(head);
}

/// Applies the input's overrides to its scenario; a rejection (a malformed
/// KEY=VALUE, or a ScenarioError whose every issue names a key) is expected.
/// Beyond exercise_loaded()'s invariants: the effective scenario the CLI
/// writes as scenario.yaml must load, without overrides, to the same model.
inline Outcome exercise_overrides(std::string_view data) {
  Outcome out;
  const auto& shipped = shipped_texts();
  const std::size_t eol = data.find('\n');
  const std::string_view first = data.substr(0, eol);
  std::size_t pick = shipped.size();
  for (std::size_t i = 0; i < shipped.size(); ++i)
    if (shipped[i].first == first) pick = i;
  if (pick == shipped.size()) {
    std::size_t h = 0;
    for (char c : first) h = h * 31 + static_cast<unsigned char>(c);
    pick = h % shipped.size();
  }
  const auto& [name, text] = shipped[pick];

  std::vector<ScenarioOverride> overrides;
  std::string_view rest = eol == std::string_view::npos ? std::string_view() : data.substr(eol + 1);
  while (!rest.empty() && overrides.size() < kMaxOverrides) {
    const std::size_t end = rest.find('\n');
    const std::string_view line = rest.substr(0, end);
    rest = end == std::string_view::npos ? std::string_view() : rest.substr(end + 1);
    if (line.empty()) continue;
    try {
      overrides.push_back(parse_override(line));
    } catch (const std::invalid_argument& e) {
      if (std::string_view(e.what()).find("--set") == std::string_view::npos)
        out.violation = std::string("a malformed override's message does not name --set: ") + e.what();
      return out;
    }
  }

  Scenario scenario;
  try {
    scenario = load_scenario_text(text, name, overrides);
  } catch (const ScenarioError& e) {
    out.issues = e.issues();
    if (out.issues.empty()) out.violation = "ScenarioError without issues";
    for (const ScenarioIssue& i : out.issues)
      if (i.message.empty()) out.violation = "an issue without a message at " + i.key_path;
    return out;
  }
  out.loaded = true;

  std::string effective;
  try {
    effective = effective_scenario_yaml(text, name, overrides);
  } catch (const std::exception& e) {
    out.violation = std::string("the effective scenario of a valid one cannot be written: ") + e.what();
    return out;
  }
  try {
    const Scenario again = load_scenario_text(effective, name);
    if (again.seed != scenario.seed || compared_model_json(again.model) != compared_model_json(scenario.model))
      out.violation = "the effective scenario (scenario.yaml) loads to another model than the overridden one";
  } catch (const ScenarioError& e) {
    out.violation = std::string("the effective scenario (scenario.yaml) does not load: ") + e.what();
  }
  if (!out.violation.empty()) return out;
  return exercise_loaded(scenario, std::move(out));
}

}  // namespace flocksim::fuzz
