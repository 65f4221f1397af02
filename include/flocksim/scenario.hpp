// Scenario files: YAML → validated Model, with errors that say where and why.
#pragma once

#include <cstdint>
#include <map>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "flocksim/model.hpp"

namespace flocksim {

/// One problem found in a scenario file.
struct ScenarioIssue {
  std::string file;      ///< path as given
  int line = 0;          ///< 1-based, 0 if unknown
  int column = 0;        ///< 1-based, 0 if unknown
  std::string key_path;  ///< e.g. "swarm.follower_range" or "world.obstacles[2].radius"
  std::string message;   ///< what was expected and what was found
  /// "file:line:column: key_path: message".
  std::string str() const;
};

/// Thrown when a scenario is invalid; carries every issue found.
class ScenarioError : public std::runtime_error {
 public:
  explicit ScenarioError(std::vector<ScenarioIssue> issues);
  const std::vector<ScenarioIssue>& issues() const { return issues_; }

 private:
  std::vector<ScenarioIssue> issues_;
};

/// A loaded scenario: the model, the default seed and where each key was.
struct Scenario {
  std::string path;                 ///< file it came from ("<string>" for text)
  Model model;
  std::uint64_t seed = 1;           ///< default run seed (`seed:`), overridden by --seed
  std::map<std::string, std::pair<int, int>> marks;  ///< key path → (line, column)

  /// An issue located at `key_path` (falls back to its nearest located parent).
  ScenarioIssue issue_at(const std::string& key_path, std::string message) const;
};

/// Loads and validates a scenario file; throws ScenarioError listing every problem.
Scenario load_scenario_file(const std::string& path);
/// Same, from YAML text; `name` is used as the file name in messages.
Scenario load_scenario_text(std::string_view yaml, const std::string& name = "<string>");

/// A scenario shipped with flocksim.
struct ShippedScenario {
  std::string path;         ///< absolute path of the file
  std::string name;         ///< e.g. "kim2023/scenario1"
  std::string description;  ///< its `description:` line
};
/// Scenarios found under the shipped scenario directory, sorted by name.
std::vector<ShippedScenario> shipped_scenarios();
/// Directory of the shipped scenarios (FLOCKSIM_SCENARIO_DIR env var overrides).
std::string shipped_scenario_dir();

/// Draws the initial positions for `seed` (SPEC B.7): leader at its start,
/// followers uniform in the cube, redrawn until the neighbour graph (range F_R,
/// line of sight) is connected and no robot overlaps an obstacle.
/// Throws ScenarioError at `swarm.deployment` when max_redraws draws all fail.
std::vector<Vec3> draw_deployment(const Scenario& scenario, std::uint64_t seed);
/// Same without file context (errors name only the key path).
std::vector<Vec3> draw_deployment(const Model& model, std::uint64_t seed);

}  // namespace flocksim
