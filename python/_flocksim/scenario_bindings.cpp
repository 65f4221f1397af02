// flocksim.load's C++ half: a scenario file or text, with overrides, as a Scenario object.
#include "common.hpp"
#include "flocksim/model_json.hpp"

namespace flocksim::python {

namespace {

std::vector<ScenarioOverride> parse_overrides(const std::vector<std::string>& texts) {
  std::vector<ScenarioOverride> out;
  for (const std::string& t : texts) out.push_back(parse_override(t));
  return out;
}

const char* kinematics_name(Kinematics k) {
  switch (k) {
    case Kinematics::Holonomic: return "holonomic";
    case Kinematics::Unicycle: return "unicycle";
    case Kinematics::DoubleIntegrator: return "double_integrator";
    case Kinematics::ConstantSpeed: return "constant_speed";
  }
  return "holonomic";
}

}  // namespace

void bind_scenario(py::module_& m) {
  py::class_<PyScenario, std::shared_ptr<PyScenario>>(m, "Scenario", R"doc(
A loaded, validated scenario (flocksim.load() makes one): the model, its
default seed, and the YAML text and overrides it came from. Immutable.)doc")
      .def_property_readonly("path", [](const PyScenario& s) { return s.path; }, "file it was loaded from (\"<dict>\" for a dict)")
      .def_property_readonly("name", [](const PyScenario& s) { return s.scenario.model.name; }, "the scenario's `name:`")
      .def_property_readonly("controller", [](const PyScenario& s) { return s.scenario.model.controller; },
                             "registered method name (`controller:`)")
      .def_property_readonly("seed", [](const PyScenario& s) { return s.scenario.seed; }, "default run seed (`seed:`)")
      .def_property_readonly("robots", [](const PyScenario& s) { return s.scenario.model.robots.size(); }, "number of robots N")
      .def_property_readonly("dt", [](const PyScenario& s) { return s.scenario.model.dt; }, "control period, s")
      .def_property_readonly("max_steps", [](const PyScenario& s) { return s.scenario.model.max_steps; }, "time limit, steps")
      .def_property_readonly("kinematics", [](const PyScenario& s) {
        return std::string(kinematics_name(s.scenario.model.robots.empty() ? Kinematics::Holonomic
                                                                           : s.scenario.model.robots[0].kinematics));
      }, "kinematics of the robots: holonomic, unicycle, double_integrator or constant_speed")
      .def_property_readonly("obstacles", [](const PyScenario& s) { return s.scenario.model.world.obstacle_count(); },
                             "number of obstacles")
      .def_property_readonly("goal", [](const PyScenario& s) -> py::object {
        if (!s.scenario.model.mission.goal) return py::none();
        return vec_copy(*s.scenario.model.mission.goal);
      }, "mission goal D, m (None without one)")
      .def_property_readonly("text", [](const PyScenario& s) { return s.text; }, "the YAML text as read, before the overrides")
      .def_property_readonly("overrides", [](const PyScenario& s) {
        std::vector<std::string> out;
        for (const auto& o : s.overrides) out.push_back(to_string(o));
        return out;
      }, "the overrides as KEY=VALUE, in the order applied")
      .def("effective_yaml", [](const PyScenario& s) { return effective_scenario_yaml(s.text, s.path, s.overrides); },
           "The scenario as run, as YAML text that loads to the same scenario without overrides (a run directory's scenario.yaml).")
      .def("model_json", [](const PyScenario& s) { return model_json(s.scenario.model); },
           "The resolved model as JSON text (a run directory's model.json).")
      .def("__repr__", [](const PyScenario& s) {
        return "<flocksim.Scenario '" + s.scenario.model.name + "' controller=" + s.scenario.model.controller +
               " robots=" + std::to_string(s.scenario.model.robots.size()) + ">";
      });

  m.def("_load_file", [](const std::string& path, const std::vector<std::string>& overrides) {
    auto s = std::make_shared<PyScenario>();
    s->path = path;
    s->overrides = parse_overrides(overrides);
    s->text = read_scenario_file(path);
    s->scenario = load_scenario_text(s->text, path, s->overrides);
    return s;
  }, py::arg("path"), py::arg("overrides"));
  m.def("_load_text", [](const std::string& text, const std::string& name, const std::vector<std::string>& overrides) {
    auto s = std::make_shared<PyScenario>();
    s->path = name;
    s->overrides = parse_overrides(overrides);
    s->text = text;
    s->scenario = load_scenario_text(s->text, name, s->overrides);
    return s;
  }, py::arg("text"), py::arg("name"), py::arg("overrides"));
  m.def("shipped_scenarios", [] {
    py::list out;
    for (const ShippedScenario& s : shipped_scenarios())
      out.append(py::make_tuple(s.name, s.path, s.description));
    return out;
  }, "The scenarios shipped with flocksim, as (name, path, description) tuples sorted by name (`flocksim list`).");
  m.def("shipped_scenario_dir", &shipped_scenario_dir, "Directory of the shipped scenarios.");
}

}  // namespace flocksim::python
