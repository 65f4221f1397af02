// Methods registered by name: each method folder (src/methods/<name>/) fills
// one MethodInfo, and nothing outside the folder names the method.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "flocksim/controller.hpp"
#include "flocksim/figures.hpp"
#include "flocksim/model.hpp"
#include "flocksim/params.hpp"

namespace flocksim {

class Simulation;
struct RunSummary;

/// Who among the robots can localise itself (Observation::position).
enum class Localisation { All, Leader, None };

/// What a method needs from the engine, and the defaults its scenarios start from.
struct MethodNeeds {
  Kinematics kinematics = Kinematics::Holonomic;  ///< default swarm.kinematics
  std::vector<Kinematics> kinematics_allowed;     ///< others its controller can drive (swarm.kinematics)
  bool planar = false;          ///< 2D: positions in the plane z = 0, points may be written [x, y]
  bool leader = false;          ///< the last robot (the papers' u_N) is the leader
  Localisation localisation = Localisation::All;
  bool goal_required = false;   ///< mission.goal must be given (known to the leader, or to all without one)
  bool positions_required = false;  ///< swarm.deployment.positions must be given
  bool sonar_ring = false;      ///< default swarm.obstacle_sensor: the sonar ring (else ideal closest points)
  bool line_of_sight = true;    ///< default comms.line_of_sight
  double dt = 1.0;              ///< default time.dt, s
  int max_steps = 1000;         ///< default time.max_steps
  double max_speed = 3.0;       ///< default swarm.max_speed, m/s
  double body_radius = 0.5;     ///< default swarm.body_radius, m
  double process_noise_sigma = 0.5;  ///< default swarm.process_noise_sigma, m
  double comm_range = 10.0;     ///< default swarm.comm_range (and sensing range), m
  double wheel_base = 0.28;     ///< default swarm.wheel_base, m (the AmigoBot's)
  double wheel_max_speed = 0.75;  ///< default swarm.wheel_max_speed, m/s (the AmigoBot's)
  double body_height = kInfinity;  ///< default swarm.body_height, m
  double light_range = kInfinity;  ///< default swarm.light_sensor.range, m
  bool light_occlusion = false;    ///< default swarm.light_sensor.occlusion (true: robots)
  std::string information;      ///< one line: who localises, who knows the goal, what is communicated
};

/// A per-run observer of the true state, for figures a method adds to its
/// summary (the harness's measurement, never seen by a controller).
class RunProbe {
 public:
  virtual ~RunProbe() = default;
  /// The initial state, before the first step.
  virtual void start(const Simulation& sim) { (void)sim; }
  /// After every step.
  virtual void step(const Simulation& sim) { (void)sim; }
  /// At the end of the run: writes the method's figures.
  virtual void finish(const Simulation& sim, RunSummary& summary) = 0;
  /// Columns of a per-step time series for the run log (metrics.csv, trajectory.h5's
  /// `metrics/`), fixed for the run; empty: none. Asked once, after start().
  virtual std::vector<std::string> series_columns() const { return {}; }
  /// The current row of series_columns(), after start() or step(); finite values,
  /// or kSeriesAbsent in a column of series_sparse_columns() not computed at this step.
  virtual void series_values(std::vector<double>& out) const { (void)out; }
  /// The columns that may be absent from a row (a metric on a schedule): an empty
  /// cell in metrics.csv, left out of trajectory.h5 (docs/metrics.md#in-runs).
  virtual std::vector<std::string> series_sparse_columns() const { return {}; }
};

/// Reports a cross-field problem at a key path ("leader_flocking.sonar_range").
using IssueSink = std::function<void(const std::string& key_path, const std::string& message)>;

/// A named method. `create` hands each robot only its own parameters (never
/// the world or other robots' state).
struct MethodInfo {
  std::string name;         ///< key used in scenario files (`controller:`) and as the parameter section
  std::string description;  ///< one line for `flocksim list`
  std::string success_rule; ///< one line for `flocksim list`: what a successful run is
  std::string example;      ///< its example scenario, relative to the shipped scenario directory
  MethodNeeds needs;
  std::vector<std::string> status_columns;  ///< per-robot log columns written by Controller::status
  /// True if a robot–robot body contact fails the run (and, with `contact: end_run`, ends it).
  bool robot_contact_fails = false;
  /// True if the robots' controllers may decide concurrently (they share no
  /// mutable state); false e.g. for controllers written in Python (the GIL).
  bool concurrent_decide = true;
  std::vector<std::string> modes;  ///< values of `<name>.mode`, the default first; empty: no mode key
  /// The parameters of `mode` (an index into `modes`, 0 without modes): the defaults every key starts from.
  std::function<AnyParams(int mode)> defaults;
  /// After loading: derived defaults (`written` = keys given in the section) and the robots' method fields.
  std::function<void(Model& model, const std::vector<std::string>& written)> resolve;
  /// Cross-field checks of a resolved model, reported through `issue`.
  std::function<void(const Model& model, const IssueSink& issue)> check;
  std::function<std::unique_ptr<Controller>(const Model&, int robot, std::uint64_t seed)> create;
  /// Measures the method's figures on the true state (null: none).
  std::function<std::unique_ptr<RunProbe>(const Model&)> probe;
  /// The figures the probe writes (RunSummary::add_figure), described once.
  std::vector<FigureInfo> figures;
  /// Plot kinds `flocksim plot` draws for its run directories, in order (keys of
  /// python/flocksim_plot/kinds.py's PLOTS; written to model.json's "method").
  std::vector<std::string> plots;
};

/// Every registered method, in a stable order (the built-in ones first, as CMake lists them).
const std::vector<MethodInfo>& method_registry();
/// The method called `name`, or nullptr.
const MethodInfo* find_method(std::string_view name);
/// Adds a method (e.g. one defined by a test or a plug-in) after the built-in ones; throws
/// on a duplicate name or a status_columns clash (status_column_clash).
void register_method(MethodInfo info);
/// Why `info`'s status columns cannot head trajectory.csv columns: one named twice, or
/// like a column every row has (trajectory_csv_columns); empty when they can.
std::string status_column_clash(const MethodInfo& info);
/// The registered method of `model` (throws std::invalid_argument naming it if unknown).
const MethodInfo& method_of(const Model& model);

/// A metric: figures measured on every run, whatever the method (its own file
/// and one register_metric() call; the engine's built-in figures are in src/io/output.cpp).
struct MetricInfo {
  std::string name;         ///< for `flocksim list`
  std::string description;  ///< one line
  std::vector<FigureInfo> figures;  ///< what its probe writes, described once
  /// The run's probe; it may return null (the metric is off for this model, e.g. `metrics.enabled: false`).
  std::function<std::unique_ptr<RunProbe>(const Model&)> probe;
};
/// Every registered metric, in registration order.
const std::vector<MetricInfo>& metric_registry();
/// Adds a metric; throws on a duplicate name or a figure name already registered.
void register_metric(MetricInfo info);

/// The registered figure (of a method or a metric) called `name`, or nullptr.
const FigureInfo* find_method_figure(std::string_view name);

/// Every range violation of the model's method parameters, as (key path, message).
std::vector<std::pair<std::string, std::string>> check_method_params(const Model& model);

}  // namespace flocksim
