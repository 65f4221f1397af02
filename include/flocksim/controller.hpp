// The controller contract: an observation in, a command and messages out.
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "flocksim/core.hpp"
#include "flocksim/messages.hpp"

namespace flocksim {

/// One sensed neighbour: identity and relative position (world-aligned axes).
struct NeighbourReading {
  int id = -1;
  Vec3 relative_position{0, 0, 0};  ///< neighbour − self, m
  double distance = 0.0;            ///< ‖relative_position‖, m
  /// Neighbour's velocity (world-aligned axes), m/s, as a tracking sensor reports it
  /// (range-rate and bearing-rate): the velocity it moved with last step, process
  /// noise excluded. The baselines need it (docs/baseline-models.md §C.1–C.4); the papers' methods ignore it.
  Vec3 velocity{0, 0, 0};
};

/// Everything a robot's controller may know at one step: nothing else.
struct Observation {
  int self = -1;          ///< own robot id
  int step = 0;           ///< step index k
  double time = 0.0;      ///< k·dt, s
  double dt = 1.0;        ///< control period, s
  std::optional<Vec3> position;  ///< own position, only if the robot can localise itself, m
  std::optional<double> heading; ///< own heading θ (odometry), rad, unicycle robots only
  double speed = 0.0;            ///< own forward speed from wheel odometry (last step), m/s
  /// Own velocity from odometry, m/s: double-integrator and constant-speed robots
  /// only (the velocity they integrate; it excludes process noise and drift)
  std::optional<Vec3> velocity;
  std::vector<NeighbourReading> neighbours;  ///< robots sensed (range + line of sight), by ascending id
  std::vector<Vec3> obstacle_echoes;         ///< sonar returns relative to self (obstacle point − self), m
  /// Outward unit normal of the obstacle surface at each echo point, same order
  /// as obstacle_echoes (the local tangent plane a β-agent or shill agent needs,
  /// docs/baseline-models.md §C.1, §C.4)
  std::vector<Vec3> obstacle_normals;
  std::span<const Message> inbox;            ///< messages delivered this step
  /// The light sensor's reading: the light's position relative to the robot's ground
  /// point (light − own position, world-aligned axes), m, when it reads the light
  /// (Model::light within RobotSpec::light_range, not hidden by a body); else nullopt
  std::optional<Vec3> light;
};

/// Motion command for one control period.
struct Command {
  Vec3 velocity{0, 0, 0};     ///< holonomic robots: velocity s·c, m/s
  double forward_speed = 0.0; ///< unicycle robots: v, m/s (wheel-saturated by the simulator)
  double turn_rate = 0.0;     ///< unicycle robots: ω, rad/s (wheel-saturated by the simulator)
  Vec3 acceleration{0, 0, 0}; ///< double-integrator robots: a, m/s² (clamped to max_acceleration)
  Vec3 direction{0, 0, 0};    ///< constant-speed robots: direction of motion (normalised; zero keeps the current one)
};

/// What a controller returns each step.
struct Decision {
  Command command;
  std::vector<Message> outbox;  ///< sender is filled in by the medium
};

/// A robot's on-board controller. Holds only its own memory; gets the world
/// only through the Observation it is handed.
class Controller {
 public:
  virtual ~Controller() = default;
  /// Decides this step's command and outgoing messages from the observation.
  virtual Decision decide(const Observation& obs) = 0;
  /// Writes the controller's loggable state, one value per status column of its
  /// registry entry (e.g. gathering flag, mode, hop count, parent).
  virtual void status(std::span<double> out) const = 0;
  /// Shown the observation of the initial state once, before the first decide(),
  /// so that status() describes step 0 (the first log row); changes nothing decide() does.
  virtual void observe_initial(const Observation& obs) { (void)obs; }
};

}  // namespace flocksim
