// flocksim.ParallelEnv: a PettingZoo-parallel-like stepping interface. The
// robots run the built-in method "external", whose command is the agent's
// action; the agent gets each robot's Observation (what its sensors give,
// nothing of the world state), taken by Simulation::begin_step() so the action
// is chosen from the very observation the engine's step decides on.
#include <fmt/format.h>

#include <map>
#include <mutex>

#include "common.hpp"
#include "flocksim/batch.hpp"
#include "flocksim/output.hpp"
#include "flocksim/registry.hpp"
#include "observation.hpp"

namespace flocksim::python {

namespace {

/// The commands of one environment's robots, written by ParallelEnv.step().
struct ActionBuffer {
  std::vector<Command> commands;
};

/// Which buffer the controllers of a model read: the environment's own model copy is the key.
std::mutex g_buffers_mutex;
std::map<const Model*, std::shared_ptr<ActionBuffer>> g_buffers;

struct NoParams {
  void visit(ParamVisitor&) {}
};

class ExternalController final : public Controller {
 public:
  ExternalController(std::shared_ptr<ActionBuffer> buffer, int robot) : buffer_(std::move(buffer)), robot_(robot) {}
  Decision decide(const Observation&) override {
    Decision d;
    d.command = buffer_->commands[static_cast<std::size_t>(robot_)];
    return d;
  }
  void status(std::span<double>) const override {}

 private:
  std::shared_ptr<ActionBuffer> buffer_;
  int robot_;
};

MethodInfo external_method() {
  MethodInfo m;
  m.name = "external";
  m.description = "commands from outside the engine: flocksim.ParallelEnv's actions (docs/python.md)";
  m.success_rule = "with a goal, the leader reaches it; without one, the run reaches its time limit; never touching an obstacle";
  m.needs.information = "each agent gets its robot's Observation; the command is the agent's action";
  m.needs.kinematics_allowed = {Kinematics::Unicycle, Kinematics::DoubleIntegrator, Kinematics::ConstantSpeed};
  m.defaults = [](int) { return AnyParams::of(NoParams{}); };
  m.create = [](const Model& model, int robot, std::uint64_t) -> std::unique_ptr<Controller> {
    std::shared_ptr<ActionBuffer> buffer;
    {
      std::lock_guard lock(g_buffers_mutex);
      const auto it = g_buffers.find(&model);
      if (it != g_buffers.end()) buffer = it->second;
    }
    if (!buffer)
      throw std::runtime_error(
          "controller 'external' takes its commands from flocksim.ParallelEnv: run the scenario through ParallelEnv");
    return std::make_unique<ExternalController>(std::move(buffer), robot);
  };
  return m;
}

Command command_of(py::handle action, const RobotSpec& robot) {
  Command c;
  if (action.is_none()) return c;
  if (py::isinstance<PyDecision>(action)) return action.cast<const PyDecision&>().command;
  if (py::isinstance<py::dict>(action)) {
    const auto d = action.cast<py::dict>();
    for (auto [key, value] : d) {
      const std::string k = key.cast<std::string>();
      if (k == "velocity") c.velocity = to_vec3(value, "velocity");
      else if (k == "acceleration") c.acceleration = to_vec3(value, "acceleration");
      else if (k == "direction") c.direction = to_vec3(value, "direction");
      else if (k == "forward_speed") c.forward_speed = value.cast<double>();
      else if (k == "turn_rate") c.turn_rate = value.cast<double>();
      else throw py::value_error("action key '" + k + "': expected velocity, acceleration, direction, forward_speed or turn_rate");
    }
    return c;
  }
  switch (robot.kinematics) {
    case Kinematics::Unicycle: {
      const auto a = py::array_t<double, py::array::forcecast>::ensure(action);
      if (!a || a.ndim() != 1 || a.size() != 2)
        throw py::value_error(fmt::format("robot {}: a unicycle action is [forward_speed, turn_rate]", robot.id));
      c.forward_speed = a.at(0);
      c.turn_rate = a.at(1);
      return c;
    }
    case Kinematics::DoubleIntegrator: c.acceleration = to_vec3(action, "acceleration"); return c;
    case Kinematics::ConstantSpeed: c.direction = to_vec3(action, "direction"); return c;
    case Kinematics::Holonomic: break;
  }
  c.velocity = to_vec3(action, "velocity");
  return c;
}

class ParallelEnv {
 public:
  ParallelEnv(const ScenarioPtr& scenario, std::optional<std::uint64_t> seed)
      : source_(scenario), scenario_(std::make_unique<Scenario>(scenario->scenario)),
        seed_(seed.value_or(scenario->scenario.seed)) {
    // The robots are driven by the actions: the scenario's method is replaced
    // (its parameters are unused), everything else stays as loaded.
    scenario_->model.controller = "external";
    scenario_->model.method_params = AnyParams::of(NoParams{});
    buffer_ = std::make_shared<ActionBuffer>();
    buffer_->commands.resize(scenario_->model.robots.size());
    std::lock_guard lock(g_buffers_mutex);
    g_buffers[&scenario_->model] = buffer_;
  }
  ~ParallelEnv() {
    run_.reset();
    std::lock_guard lock(g_buffers_mutex);
    g_buffers.erase(&scenario_->model);
  }

  py::dict reset(std::optional<std::uint64_t> seed) {
    if (seed) seed_ = *seed;
    run_.reset();
    std::fill(buffer_->commands.begin(), buffer_->commands.end(), Command{});
    summary_.reset();
    {
      py::gil_scoped_release release;
      run_ = std::make_unique<SteppedRun>(*scenario_, seed_);
      run_->simulation().begin_step();
    }
    return observations();
  }

  py::tuple step(const py::dict& actions) {
    if (!run_) throw std::runtime_error("ParallelEnv.step(): call reset() first");
    Simulation& sim = run_->simulation();
    if (sim.finished()) throw std::runtime_error("ParallelEnv.step(): the episode has ended; call reset()");
    const auto& robots = scenario_->model.robots;
    std::fill(buffer_->commands.begin(), buffer_->commands.end(), Command{});
    for (auto [key, value] : actions) {
      const int id = key.cast<int>();
      if (id < 0 || id >= static_cast<int>(robots.size()))
        throw py::key_error(fmt::format("no agent {} (agents are 0..{})", id, robots.size() - 1));
      buffer_->commands[static_cast<std::size_t>(id)] = command_of(value, robots[static_cast<std::size_t>(id)]);
    }
    {
      py::gil_scoped_release release;
      run_->end_step();
      sim.begin_step();
    }
    const bool done = sim.finished();
    const bool truncated = done && sim.metrics().end == EndReason::TimeLimit;
    py::dict terminations, truncations, infos;
    for (int i = 0; i < static_cast<int>(robots.size()); ++i) {
      if (was_done_.size() == robots.size() && was_done_[static_cast<std::size_t>(i)]) continue;
      const bool off = sim.disabled(i);
      terminations[py::int_(i)] = (done && !truncated) || off;
      truncations[py::int_(i)] = truncated;
      py::dict info;
      info["step"] = sim.step_index();
      info["time"] = sim.time();
      info["end_reason"] = to_string(sim.metrics().end);
      info["disabled"] = off;
      infos[py::int_(i)] = info;
    }
    was_done_.assign(robots.size(), false);
    for (int i = 0; i < static_cast<int>(robots.size()); ++i) was_done_[static_cast<std::size_t>(i)] = done || sim.disabled(i);
    return py::make_tuple(observations(), infos, terminations, truncations);
  }

  py::dict observations() const {
    py::dict out;
    const Simulation& sim = run_->simulation();
    for (int i = 0; i < static_cast<int>(scenario_->model.robots.size()); ++i)
      if (const Observation* o = sim.observation(i)) out[py::int_(i)] = observation_dict(*o);
    return out;
  }

  std::vector<int> agents() const {
    std::vector<int> a;
    if (!run_ || run_->simulation().finished()) return a;
    for (int i = 0; i < static_cast<int>(scenario_->model.robots.size()); ++i)
      if (!run_->simulation().disabled(i)) a.push_back(i);
    return a;
  }

  const Simulation& sim() const {
    if (!run_) throw std::runtime_error("ParallelEnv: call reset() first");
    return run_->simulation();
  }

  py::object summary() {
    if (!sim().finished()) throw std::runtime_error("ParallelEnv.summary(): the episode has not ended");
    if (!summary_) summary_ = run_->summary();
    return py::module_::import("flocksim._summaries").attr("run_summary")(run_summary_json(*summary_));
  }

  ScenarioPtr source_;
  std::unique_ptr<Scenario> scenario_;
  std::uint64_t seed_;
  std::shared_ptr<ActionBuffer> buffer_;
  std::unique_ptr<SteppedRun> run_;
  std::optional<RunSummary> summary_;
  std::vector<bool> was_done_;
};

}  // namespace

// The engine's cost per step with a trivial C++ controller (every robot's
// command a constant velocity, the "external" method), for the bridge
// measurement of docs/python.md (benchmarks/python_bridge.py): seconds for `steps` steps.
double time_constant_velocity(const ScenarioPtr& sp, std::uint64_t seed, int steps, const Vec3& velocity) {
  Scenario scenario = sp->scenario;
  scenario.model.controller = "external";
  scenario.model.method_params = AnyParams::of(NoParams{});
  auto buffer = std::make_shared<ActionBuffer>();
  buffer->commands.assign(scenario.model.robots.size(), Command{});
  for (Command& c : buffer->commands) c.velocity = velocity;
  {
    std::lock_guard lock(g_buffers_mutex);
    g_buffers[&scenario.model] = buffer;
  }
  double seconds = 0.0;
  {
    py::gil_scoped_release release;
    SteppedRun run(scenario, seed);
    const double t0 = run.elapsed();
    for (int k = 0; k < steps && !run.simulation().finished(); ++k) run.step();
    seconds = run.elapsed() - t0;
  }
  std::lock_guard lock(g_buffers_mutex);
  g_buffers.erase(&scenario.model);
  return seconds;
}

void bind_parallel_env(py::module_& m) {
  if (!find_method("external")) register_method(external_method());
  m.def("_time_constant_velocity", [](const ScenarioPtr& sp, std::uint64_t seed, int steps, py::object velocity) {
    return time_constant_velocity(sp, seed, steps, to_vec3(velocity, "velocity"));
  }, py::arg("scenario"), py::arg("seed"), py::arg("steps"), py::arg("velocity"));
  py::class_<ParallelEnv>(m, "ParallelEnv", R"doc(
ParallelEnv(scenario, seed=None)

A parallel multi-agent stepping interface in the style of PettingZoo's
ParallelEnv (without depending on it). Every robot of `scenario` is an agent,
id 0..N-1, driven by the built-in method "external": its command is the
agent's action (the scenario's own method and its parameters are not used).

reset(seed=None) -> {agent: observation}
step(actions) -> (observations, infos, terminations, truncations)

An observation is a dict of numpy arrays and numbers with the Observation
fields (neighbour_positions, obstacle_echoes, ...): what the robot senses,
nothing else. An action is a flocksim.Decision, a dict of command fields, or
an array: velocity (holonomic), [forward_speed, turn_rate] (unicycle),
acceleration (double_integrator) or direction (constant_speed); a missing
agent's command is zero. There are no rewards: compute them from the
observations, or from state() (the true state, for rewards and logging only).)doc")
      .def(py::init<const ScenarioPtr&, std::optional<std::uint64_t>>(), py::arg("scenario"), py::arg("seed") = py::none())
      .def("reset", &ParallelEnv::reset, py::arg("seed") = py::none(),
           "Starts an episode (deployment drawn from `seed`, default the last one) and returns {agent: observation}.")
      .def("step", &ParallelEnv::step, py::arg("actions"),
           "Applies {agent: action} for one step; returns (observations, infos, terminations, truncations).")
      .def_property_readonly("agents", &ParallelEnv::agents, "agents still acting: not disabled, episode not ended")
      .def_property_readonly("possible_agents", [](const ParallelEnv& e) {
        std::vector<int> a(e.scenario_->model.robots.size());
        for (std::size_t i = 0; i < a.size(); ++i) a[i] = static_cast<int>(i);
        return a;
      }, "every agent id, 0..N-1")
      .def_property_readonly("kinematics", [](const ParallelEnv& e) {
        static const char* names[] = {"holonomic", "unicycle", "double_integrator", "constant_speed"};
        return std::string(names[static_cast<int>(e.scenario_->model.robots.at(0).kinematics)]);
      }, "the robots' kinematics: what an array action means")
      .def_property_readonly("done", [](const ParallelEnv& e) { return e.run_ && e.run_->simulation().finished(); },
                             "True once the episode has ended")
      .def_property_readonly("step_index", [](const ParallelEnv& e) { return e.sim().step_index(); }, "steps executed")
      .def_property_readonly("end_reason", [](const ParallelEnv& e) { return std::string(to_string(e.sim().metrics().end)); },
                             "why the episode ended (\"running\" before)")
      .def("state", [](const ParallelEnv& e) {
        py::dict d;
        d["positions"] = points_copy(e.sim().positions());
        d["velocities"] = points_copy(e.sim().velocities());
        d["time"] = e.sim().time();
        return d;
      }, "The true state (positions, velocities as N×3 copies, time): for rewards and logging, never an agent's input.")
      .def("summary", &ParallelEnv::summary, "The episode's summary (summary.json's content), once done.");
}

}  // namespace flocksim::python
