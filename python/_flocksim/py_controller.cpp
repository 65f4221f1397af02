// Methods whose controller is a Python class (flocksim.register_method): a
// MethodInfo whose create() instantiates the class once per robot, with the
// parameters of the scenario's `<name>:` section. The engine runs without the
// GIL; each call into Python takes it (so mc with threads > 1 is correct: the
// Python parts run one at a time, the engine's in parallel).
#include <fmt/format.h>

#include "common.hpp"
#include "flocksim/registry.hpp"
#include "observation.hpp"

namespace flocksim::python {

namespace {

/// The declared parameters of a Python method: key, unit, doc, and whether an integer.
struct ParamSchema {
  struct Entry {
    std::string key, unit, doc;
    bool integer = false;
  };
  std::vector<Entry> entries;
};

/// The parameter struct of a Python method: values in declaration order.
struct PyParams {
  std::shared_ptr<const ParamSchema> schema;
  std::vector<double> numbers;
  std::vector<int> integers;

  void visit(ParamVisitor& v) {
    for (std::size_t i = 0; i < schema->entries.size(); ++i) {
      const auto& e = schema->entries[i];
      const ParamDoc d{.key = e.key, .unit = e.unit, .doc = e.doc};
      if (e.integer)
        v.integer(d, integers[i]);
      else
        v.number(d, numbers[i]);
    }
  }
};

/// A Python class held for the life of the process: the registry outlives the
/// interpreter, so it is never released (no decref after finalisation).
struct LeakedClass {
  PyObject* cls;
};

const char* kinematics_name(Kinematics k) {
  static const char* names[] = {"holonomic", "unicycle", "double_integrator", "constant_speed"};
  return names[static_cast<int>(k)];
}

Kinematics kinematics_of(const std::string& name) {
  for (int k = 0; k < 4; ++k)
    if (name == kinematics_name(static_cast<Kinematics>(k))) return static_cast<Kinematics>(k);
  throw py::value_error("kinematics must be holonomic, unicycle, double_integrator or constant_speed, not '" + name + "'");
}

class PyController final : public Controller {
 public:
  PyController(std::string method, int robot, py::object instance, std::size_t columns)
      : method_(std::move(method)), robot_(robot), instance_(std::move(instance)), columns_(columns) {}
  ~PyController() override {
    py::gil_scoped_acquire gil;
    instance_ = py::object();
  }

  Decision decide(const Observation& obs) override {
    py::gil_scoped_acquire gil;
    Decision out;
    try {
      py::object result = instance_.attr("decide")(PyObservation(obs));
      if (!result.is_none()) {
        if (!py::isinstance<PyDecision>(result))
          throw std::runtime_error(fmt::format("decide() returned {}, not a flocksim.Decision",
                                               py::str(result.get_type().attr("__name__")).cast<std::string>()));
        PyDecision& d = result.cast<PyDecision&>();
        out.command = d.command;
        out.outbox = d.outbox;
      }
    } catch (py::error_already_set& e) {
      throw std::runtime_error(fmt::format("Python controller of method '{}', robot {}, step {}: {}", method_, robot_,
                                           obs.step, e.what()));
    } catch (const std::exception& e) {
      throw std::runtime_error(fmt::format("Python controller of method '{}', robot {}, step {}: {}", method_, robot_,
                                           obs.step, e.what()));
    }
    return out;
  }

  void status(std::span<double> out) const override {
    if (columns_ == 0) return;
    py::gil_scoped_acquire gil;
    try {
      const py::sequence values = instance_.attr("status")();
      if (values.size() != columns_)
        throw std::runtime_error(fmt::format("status() returned {} values for {} status columns", values.size(), columns_));
      for (std::size_t c = 0; c < columns_; ++c) out[c] = values[c].cast<double>();
    } catch (py::error_already_set& e) {
      throw std::runtime_error(fmt::format("Python controller of method '{}', robot {}: status(): {}", method_, robot_, e.what()));
    } catch (const py::cast_error& e) {
      throw std::runtime_error(fmt::format("Python controller of method '{}', robot {}: status() must return numbers", method_, robot_));
    }
  }

  void observe_initial(const Observation& obs) override {
    py::gil_scoped_acquire gil;
    try {
      instance_.attr("observe_initial")(PyObservation(obs));
    } catch (py::error_already_set& e) {
      throw std::runtime_error(fmt::format("Python controller of method '{}', robot {}: observe_initial(): {}", method_, robot_, e.what()));
    }
  }

 private:
  std::string method_;
  int robot_;
  py::object instance_;
  std::size_t columns_;
};

// What a robot is told at creation: its own spec and, if it knows it, the goal
// (the leader, or every robot of a leaderless model), as built-in methods are.
py::dict robot_dict(const Model& model, const RobotSpec& r, std::uint64_t seed) {
  py::dict d;
  const bool knows_goal = model.mission.goal && (r.leader || model.leader_id() < 0);
  d["goal"] = knows_goal ? py::object(vec_copy(*model.mission.goal)) : py::object(py::none());
  d["goal_tolerance"] = model.mission.goal_tolerance;
  d["id"] = r.id;
  d["leader"] = r.leader;
  d["localised"] = r.localised;
  d["kinematics"] = kinematics_name(r.kinematics);
  d["max_speed"] = r.max_speed;
  d["max_acceleration"] = r.max_acceleration;
  d["planar"] = r.planar;
  d["sensing_range"] = r.sensing_range;
  d["comm_range"] = r.comm_range;
  d["sonar_range"] = r.sonar_range;
  d["body_radius"] = r.body_radius;
  d["seed"] = seed;
  return d;
}

void register_python_method(const std::string& name, py::object cls, const py::list& params,
                            const std::vector<std::string>& status_columns, const std::string& kinematics,
                            const std::vector<std::string>& kinematics_allowed, bool planar, bool leader,
                            const std::string& localisation, bool goal_required, const std::string& information,
                            const std::string& description, const std::string& success_rule, bool robot_contact_fails,
                            const py::dict& needs) {
  auto schema = std::make_shared<ParamSchema>();
  PyParams defaults;
  defaults.schema = schema;
  for (py::handle item : params) {
    const auto t = item.cast<py::tuple>();  // (key, default, unit, doc)
    ParamSchema::Entry e{t[0].cast<std::string>(), t[2].cast<std::string>(), t[3].cast<std::string>(),
                         py::isinstance<py::int_>(t[1]) && !py::isinstance<py::bool_>(t[1])};
    defaults.numbers.push_back(e.integer ? 0.0 : t[1].cast<double>());
    defaults.integers.push_back(e.integer ? t[1].cast<int>() : 0);
    schema->entries.push_back(std::move(e));
  }

  MethodInfo m;
  m.name = name;
  m.description = description;
  m.success_rule = success_rule;
  m.status_columns = status_columns;
  m.robot_contact_fails = robot_contact_fails;
  // Python code needs the GIL: its robots decide one after another (threads still share sensing).
  m.concurrent_decide = false;
  m.needs.kinematics = kinematics_of(kinematics);
  for (const std::string& k : kinematics_allowed) m.needs.kinematics_allowed.push_back(kinematics_of(k));
  m.needs.planar = planar;
  m.needs.leader = leader;
  if (localisation == "all")
    m.needs.localisation = Localisation::All;
  else if (localisation == "leader")
    m.needs.localisation = Localisation::Leader;
  else if (localisation == "none")
    m.needs.localisation = Localisation::None;
  else
    throw py::value_error("localisation must be 'all', 'leader' or 'none'");
  m.needs.goal_required = goal_required;
  m.needs.information = information;
  for (auto [key, value] : needs) {
    const std::string k = key.cast<std::string>();
    if (k == "dt") m.needs.dt = value.cast<double>();
    else if (k == "max_steps") m.needs.max_steps = value.cast<int>();
    else if (k == "max_speed") m.needs.max_speed = value.cast<double>();
    else if (k == "body_radius") m.needs.body_radius = value.cast<double>();
    else if (k == "process_noise_sigma") m.needs.process_noise_sigma = value.cast<double>();
    else if (k == "comm_range") m.needs.comm_range = value.cast<double>();
    else if (k == "sonar_ring") m.needs.sonar_ring = value.cast<bool>();
    else if (k == "line_of_sight") m.needs.line_of_sight = value.cast<bool>();
    else if (k == "positions_required") m.needs.positions_required = value.cast<bool>();
    else throw py::value_error("register_method: unknown engine default '" + k + "'");
  }
  m.defaults = [defaults](int) { return AnyParams::of(defaults); };
  auto held = std::make_shared<LeakedClass>(LeakedClass{cls.release().ptr()});
  const std::size_t columns = status_columns.size();
  m.create = [held, name, columns](const Model& model, int robot, std::uint64_t seed) -> std::unique_ptr<Controller> {
    py::gil_scoped_acquire gil;
    const PyParams& p = model.params<PyParams>();
    py::dict values;
    for (std::size_t i = 0; i < p.schema->entries.size(); ++i) {
      const auto& e = p.schema->entries[i];
      if (e.integer)
        values[py::str(e.key)] = p.integers[i];
      else
        values[py::str(e.key)] = p.numbers[i];
    }
    try {
      py::object instance = py::handle(held->cls)(values, robot_dict(model, model.robots.at(static_cast<std::size_t>(robot)), seed));
      return std::make_unique<PyController>(name, robot, std::move(instance), columns);
    } catch (py::error_already_set& e) {
      throw std::runtime_error(fmt::format("Python controller of method '{}', robot {}: constructor: {}", name, robot, e.what()));
    }
  };
  register_method(std::move(m));
}

}  // namespace

void bind_controllers(py::module_& m) {
  m.def("_register_method", &register_python_method, py::arg("name"), py::arg("cls"), py::arg("params"),
        py::arg("status_columns"), py::arg("kinematics"), py::arg("kinematics_allowed"), py::arg("planar"),
        py::arg("leader"), py::arg("localisation"), py::arg("goal_required"), py::arg("information"),
        py::arg("description"), py::arg("success_rule"), py::arg("robot_contact_fails"), py::arg("needs"));
}

}  // namespace flocksim::python
