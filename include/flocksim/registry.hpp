// Controllers registered by name, with a description `flocksim list` prints.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "flocksim/controller.hpp"
#include "flocksim/model.hpp"

namespace flocksim {

/// A named controller family. `create` hands each robot only its own
/// parameters (never the world or other robots' state).
struct ControllerInfo {
  std::string name;                         ///< key used in scenario files (`controller:`)
  std::string description;                  ///< one line for `flocksim list`
  std::vector<std::string> status_columns;  ///< per-robot log columns written by Controller::status
  std::function<std::unique_ptr<Controller>(const Model&, int robot, std::uint64_t seed)> create;
  /// True if a robot–robot body contact fails the run (and, with `contact: end_run`, ends it) as an obstacle contact does.
  bool robot_contact_fails = false;
  /// One line for `flocksim list`: what a successful run of this method is.
  std::string success_rule;
};

/// Every registered controller, in a stable order.
const std::vector<ControllerInfo>& controller_registry();
/// The controller called `name`, or nullptr.
const ControllerInfo* find_controller(std::string_view name);

}  // namespace flocksim
