// flocksim.run / mc / sweep / methods: the CLI's batch entry points, their
// summaries as the CLI's JSON text (parsed by python/flocksim/_summaries.py),
// so Python gets the numbers of summary.json, mc_summary.json and sweep.json.
#include <filesystem>

#include "common.hpp"
#include "flocksim/batch.hpp"
#include "flocksim/model_json.hpp"
#include "flocksim/output.hpp"
#include "flocksim/registry.hpp"
#include "flocksim/sweep.hpp"

namespace flocksim::python {

namespace {

namespace fs = std::filesystem;

const char* kinematics_name(Kinematics k) {
  static const char* names[] = {"holonomic", "unicycle", "double_integrator", "constant_speed"};
  return names[static_cast<int>(k)];
}

std::string run(const ScenarioPtr& sp, std::optional<std::uint64_t> seed_opt, const std::string& out, int log_every,
                const std::string& format_name) {
  const Scenario& scenario = sp->scenario;
  const std::uint64_t seed = seed_opt.value_or(scenario.seed);
  if (out.empty()) {
    py::gil_scoped_release release;
    return run_summary_json(run_once(scenario, seed));
  }
  if (log_every < 1) throw py::value_error("log_every must be >= 1");
  // As `flocksim run --out DIR`: trajectory, summary.json, scenario.yaml and model.json.
  const TrajectoryFormat format = resolve_trajectory_format(parse_trajectory_format(format_name),
                                                            scenario.model.robots.size(), scenario.model.max_steps, log_every);
  draw_deployment(scenario, seed);  // a bad deployment fails before anything is written
  fs::create_directories(out);
  RunSummary s;
  {
    py::gil_scoped_release release;
    const std::unique_ptr<TrajectoryWriter> log = make_trajectory_writer(format, out, log_every, scenario.model.max_steps);
    s = run_once(scenario, seed, log.get());
    log->commit();
  }
  std::error_code stale;
  fs::remove(fs::path(out) / trajectory_file_name(format == TrajectoryFormat::Hdf5 ? TrajectoryFormat::Csv
                                                                                   : TrajectoryFormat::Hdf5),
             stale);
  const std::string text = run_summary_json(s);
  write_file_atomic((fs::path(out) / "summary.json").string(), text);
  write_file_atomic((fs::path(out) / "scenario.yaml").string(), effective_scenario_yaml(sp->text, sp->path, sp->overrides));
  write_file_atomic((fs::path(out) / "model.json").string(), model_json(scenario.model));
  return text;
}

std::string mc(const ScenarioPtr& sp, int runs, std::optional<std::uint64_t> seed_opt, int threads, const std::string& out) {
  if (runs < 1) throw py::value_error("runs must be >= 1");
  if (threads < 1) throw py::value_error("threads must be >= 1");
  const Scenario& scenario = sp->scenario;
  McSummary summary;
  {
    py::gil_scoped_release release;
    summary = run_batch(scenario, runs, seed_opt.value_or(scenario.seed), threads);
  }
  for (const ScenarioOverride& o : sp->overrides) summary.overrides.push_back(to_string(o));
  const std::string text = mc_summary_json(summary);
  if (!out.empty()) {
    fs::create_directories(out);
    write_file_atomic((fs::path(out) / "mc_summary.json").string(), text);
  }
  return text;
}

std::string sweep(const ScenarioPtr& sp, const std::vector<std::string>& params, int runs,
                  std::optional<std::uint64_t> seed_opt, int threads, const std::string& out, bool force) {
  if (runs < 1) throw py::value_error("runs must be >= 1");
  if (threads < 1) throw py::value_error("threads must be >= 1");
  SweepSpec spec;
  spec.scenario_path = sp->path;
  spec.scenario_text = sp->text;
  spec.overrides = sp->overrides;
  for (const std::string& p : params) spec.params.push_back(parse_sweep_param(p));
  spec.runs = runs;
  spec.seed = seed_opt.value_or(sp->scenario.seed);
  SweepOptions options;
  options.out_dir = out;
  options.threads = threads;
  options.force = force;
  std::vector<SweepCell> cells;
  {
    py::gil_scoped_release release;
    cells = run_sweep(spec, options);
  }
  return sweep_json(spec, sp->scenario.model.name, cells);
}

py::list methods() {
  py::list out;
  for (const MethodInfo& info : method_registry()) {
    py::dict d;
    d["name"] = info.name;
    d["description"] = info.description;
    d["success_rule"] = info.success_rule;
    d["example"] = info.example;
    d["information"] = info.needs.information;
    d["kinematics"] = kinematics_name(info.needs.kinematics);
    py::list allowed;
    allowed.append(kinematics_name(info.needs.kinematics));
    for (Kinematics k : info.needs.kinematics_allowed)
      if (k != info.needs.kinematics) allowed.append(kinematics_name(k));
    d["kinematics_allowed"] = allowed;
    d["planar"] = info.needs.planar;
    d["leader"] = info.needs.leader;
    d["goal_required"] = info.needs.goal_required;
    d["status_columns"] = info.status_columns;
    d["modes"] = info.modes;
    d["robot_contact_fails"] = info.robot_contact_fails;
    py::list params;
    AnyParams defaults = info.defaults(0);
    for (const ParamRow& r : param_rows([&](ParamVisitor& v) { defaults.visit(v); })) {
      py::dict p;
      p["key"] = r.key;
      p["type"] = r.type;
      p["unit"] = r.unit;
      p["default"] = r.value;
      p["range"] = r.range;
      p["doc"] = r.doc;
      params.append(p);
    }
    d["params"] = params;
    py::list figures;
    for (const FigureInfo& f : info.figures) figures.append(py::dict(py::arg("name") = f.name, py::arg("unit") = f.unit,
                                                                     py::arg("doc") = f.doc, py::arg("series") = f.series));
    d["figures"] = figures;
    out.append(d);
  }
  return out;
}

}  // namespace

void bind_batch(py::module_& m) {
  m.def("_run", &run, py::arg("scenario"), py::arg("seed"), py::arg("out"), py::arg("log_every"), py::arg("format"));
  m.def("_mc", &mc, py::arg("scenario"), py::arg("runs"), py::arg("seed"), py::arg("threads"), py::arg("out"));
  m.def("_sweep", &sweep, py::arg("scenario"), py::arg("params"), py::arg("runs"), py::arg("seed"), py::arg("threads"),
        py::arg("out"), py::arg("force"));
  m.def("_methods", &methods);
  m.def("_batch_run_seed", &batch_run_seed, py::arg("seed"), py::arg("index"));
}

}  // namespace flocksim::python
