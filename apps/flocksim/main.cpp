// flocksim command-line interface: run, mc, sweep, tune, compare, plot, view, validate, list.
#ifdef FLOCKSIM_SERIAL_OPENMP
#include <omp.h>
#endif
#include <fmt/format.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <map>
#include <mutex>
#include <optional>
#include <string_view>
#include <thread>
#include <vector>

#include "flocksim/batch.hpp"
#include "flocksim/build.hpp"
#include "flocksim/compare.hpp"
#include "flocksim/data_paths.hpp"
#include "flocksim/model_json.hpp"
#include "flocksim/output.hpp"
#include "flocksim/param_tables.hpp"
#include "flocksim/registry.hpp"
#include "flocksim/scenario.hpp"
#include "flocksim/suggest.hpp"
#include "flocksim/sweep.hpp"
#include "flocksim/objective.hpp"
#include "flocksim/tune.hpp"
#include "progress.hpp"
#ifdef FLOCKSIM_MPI
#include "mpi_driver.hpp"  // flocksim-mpi: sweep and mc over the ranks of an MPI job (docs/cluster.md)
#endif

extern char** environ;

namespace fs = std::filesystem;
using namespace flocksim;

// Each data path has an installed location, relative to the installed bin
// directory, and one in the source or build tree (flocksim/data_paths.hpp).
#if !defined(FLOCKSIM_PYTHON_DIR) || !defined(FLOCKSIM_INSTALLED_PYTHON_DIR)
#error "FLOCKSIM_PYTHON_DIR and FLOCKSIM_INSTALLED_PYTHON_DIR (where the flocksim_plot and flocksim_view packages are) must be defined by the build"
#endif
#if !defined(FLOCKSIM_VIEWER_JS) || !defined(FLOCKSIM_INSTALLED_VIEWER_JS)
#error "FLOCKSIM_VIEWER_JS and FLOCKSIM_INSTALLED_VIEWER_JS (where the viewer bundle is) must be defined by the build"
#endif

namespace {

// Exit codes: 0 the command did its job (a run that misses the goal is still a
// result), 1 an internal or I/O failure, 2 bad input (arguments or scenario).
constexpr int kExitBadInput = 2;
constexpr int kExitFailure = 1;
// A run the engine stopped because its state ran away (end_reason diverged,
// docs/architecture.md#exit-codes): its files are written and finite, but it is not a result.
constexpr int kExitDiverged = 3;

// `flocksim plot` runs the flocksim_plot package under this interpreter (env
// FLOCKSIM_PYTHON overrides it): Debian's python3-matplotlib, python3-numpy and
// python3-yaml are importable only by the system Python.
constexpr const char* kDefaultPython = "/usr/bin/python3";
constexpr const char* kPlotPackages = "python3-matplotlib python3-numpy python3-yaml";  // Debian

// Error messages quote input (paths, values, yaml-cpp's view of the text), and
// input may be binary: control bytes, DEL and bytes that are not valid UTF-8
// are written as \xNN so that stderr stays printable text.
std::string printable(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(text[k]); };
  for (std::size_t i = 0; i < text.size();) {
    const unsigned char c = byte(i);
    std::size_t len = c < 0x80 ? 1 : (c & 0xE0) == 0xC0 ? 2 : (c & 0xF0) == 0xE0 ? 3 : (c & 0xF8) == 0xF0 ? 4 : 0;
    bool valid = len > 0 && i + len <= text.size() && !(len == 2 && c < 0xC2) && !(c > 0xF4);
    for (std::size_t k = 1; valid && k < len; ++k) valid = (byte(i + k) & 0xC0) == 0x80;
    if (valid && len == 3) {  // no overlong forms, no UTF-16 surrogates
      valid = !(c == 0xE0 && byte(i + 1) < 0xA0) && !(c == 0xED && byte(i + 1) >= 0xA0);
    } else if (valid && len == 4) {
      valid = !(c == 0xF0 && byte(i + 1) < 0x90) && !(c == 0xF4 && byte(i + 1) >= 0x90);
    }
    if (!valid || (len == 1 && (c < 0x20 || c == 0x7F) && c != '\t')) {
      out += fmt::format("\\x{:02x}", c);
      ++i;
    } else {
      out.append(text.substr(i, len));
      i += len;
    }
  }
  return out;
}

void print_error(std::string_view message) { std::cerr << "error: " << printable(message) << '\n'; }

void print_issues(const ScenarioError& e) {
  for (const auto& issue : e.issues()) print_error(issue.str());
  std::cerr << fmt::format("{} error{} found\n", e.issues().size(), e.issues().size() == 1 ? "" : "s");
}

// The default --out: runs/<name><suffix>, and with --set the overrides too, so
// that runs with different overrides never share a directory. Overrides whose
// text is short and file-name safe are spelled out (runs/s1-seed7-swarm.count=6);
// others get a hash of their text instead (FNV-1a, stable across builds).
std::string default_out(const Scenario& s, const std::string& suffix, const std::vector<ScenarioOverride>& overrides) {
  std::string name = s.model.name;
  for (char& c : name)
    if (c == '/' || c == ' ') c = '_';
  name += suffix;
  if (!overrides.empty()) {
    std::string text;
    for (const ScenarioOverride& o : overrides) text += (text.empty() ? "" : ",") + to_string(o);
    const bool safe = text.size() <= 64 && text.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                                                                  "0123456789._=,+-") == std::string::npos;
    std::uint64_t hash = 14695981039346656037ull;
    for (const char c : text) hash = (hash ^ static_cast<unsigned char>(c)) * 1099511628211ull;
    name += safe ? "-" + text : fmt::format("-set{:08x}", static_cast<std::uint32_t>(hash ^ (hash >> 32)));
  }
  return (fs::path("runs") / name).string();
}

// What `run`, `mc`, `compare`, `plot` and `view` write into a directory. A
// command writing into an existing DIR first removes these (and nothing else),
// so that figures, a replay or a trajectory of an earlier run are never left
// beside the new results; figures/ loses only its PNG and SVG files.
void clear_previous_outputs(const fs::path& dir) {
  static const char* const kFiles[] = {"trajectory.csv", "trajectory.h5",   "trajectory.h5.sum", "metrics.csv",     "summary.json",
                                       "scenario.yaml",  "model.json",      "mc_summary.json", "comparison.csv",
                                       "comparison.json", "comparison.png", "comparison.svg",  "replay.html"};
  std::error_code ec;
  for (const char* f : kFiles) fs::remove(dir / f, ec);
  const fs::path figures = dir / "figures";
  if (fs::is_directory(figures, ec)) {
    std::vector<fs::path> drawn;
    for (const auto& e : fs::directory_iterator(figures, ec))
      if (e.is_regular_file(ec) && (e.path().extension() == ".png" || e.path().extension() == ".svg"))
        drawn.push_back(e.path());
    for (const fs::path& f : drawn) fs::remove(f, ec);
    if (fs::is_empty(figures, ec)) fs::remove(figures, ec);
  }
}

// A scenario argument is a file, else the name of a shipped scenario as
// `flocksim list` prints it (kim2023/scenario1, with or without .yaml), the
// names Python's flocksim.shipped() takes.
std::string resolve_scenario(const std::string& arg) {
  std::error_code ec;
  if (arg.empty() || fs::exists(arg, ec)) return arg;
  const std::string name = arg.ends_with(".yaml") ? arg.substr(0, arg.size() - 5) : arg;
  for (const ShippedScenario& s : shipped_scenarios())
    if (s.name == name) return s.path;
  return arg;
}

// After "cannot open file": what a scenario argument may be, and the nearest shipped name.
void print_scenario_hint(const std::string& arg) {
  std::error_code ec;
  if (arg.empty() || fs::exists(arg, ec)) return;
  std::vector<std::string> names;
  for (const ShippedScenario& s : shipped_scenarios()) names.push_back(s.name);
  const std::string name = arg.ends_with(".yaml") ? arg.substr(0, arg.size() - 5) : arg;
  std::optional<std::string> near = suggest(name, names);
  if (!near)  // a shipped file named by a path from elsewhere: scenarios/kim2023/scenario1.yaml
    for (const std::string& n : names)
      if (name.ends_with("/" + n) || name == n) near = n;
  std::cerr << fmt::format("hint: a scenario is a YAML file or a shipped scenario's name as `flocksim list` prints it{}\n",
                           near ? fmt::format(" (did you mean '{}'?)", *near) : std::string());
}

std::string plural(std::size_t n, const char* word) { return fmt::format("{} {}{}", n, word, n == 1 ? "" : "s"); }

std::string fmt_opt(const std::optional<double>& v, const char* unit) {
  return v ? fmt::format("{:.1f} {}", *v, unit) : std::string("—");
}

// A distance for the one-line outputs: "none" when unbounded (no obstacle, or
// no two robots ever within a sensing range), never "inf".
std::string fmt_distance(double v, int decimals = 2) {
  return std::isfinite(v) ? fmt::format("{:.{}f} m", v, decimals) : std::string("none");
}

// Which figures of a run apply to its method: time to goal only with a goal,
// and the method's own figures that carry a one-line label (FigureInfo::label).
struct Applicable {
  bool time_to_goal = false;
  std::vector<const FigureInfo*> labelled;
};
Applicable applicable(const Scenario& s) {
  Applicable a{s.model.mission.goal.has_value(), {}};
  if (const MethodInfo* m = find_method(s.model.controller))
    for (const FigureInfo& f : m->figures)
      if (!f.label.empty() && !f.series) a.labelled.push_back(&f);
  // A metric's figure whose label the method's own figures already use is left
  // off the line (summary.json keeps both): one key, one meaning.
  const std::size_t own = a.labelled.size();
  for (const MetricInfo& m : metric_registry())
    for (const FigureInfo& f : m.figures)
      if (!f.label.empty() && !f.series &&
          std::none_of(a.labelled.begin(), a.labelled.begin() + static_cast<std::ptrdiff_t>(own),
                       [&](const FigureInfo* g) { return g->label == f.label; }))
        a.labelled.push_back(&f);
  return a;
}

// A method figure in a one-line output: a fraction as a percentage.
std::string fmt_figure(const FigureInfo& f, double v) {
  if (!std::isfinite(v)) return "none";
  return f.unit == "fraction" ? fmt::format("{:.0f}%", 100 * v) : fmt::format("{:.3g}{}{}", v, f.unit.empty() ? "" : " ", f.unit);
}

/// A malformed command-line argument (`--set`, `--param`, `--out`): exit code 2.
struct BadArgument : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// `--out DIR` (or a plot's RUN_DIR/figures) must be a directory or creatable as
// one: checked before anything is written, so that a regular file named there
// (or on the way there) is left untouched and the user gets a plain reason.
void require_directory_path(const fs::path& dir, const std::string& what) {
  std::error_code ec;
  for (fs::path p = dir; !p.empty(); p = p.parent_path()) {
    const fs::file_status st = fs::status(p, ec);
    if (fs::exists(st) && !fs::is_directory(st))
      throw BadArgument(p == dir ? fmt::format("{} {}: exists and is not a directory", what, dir.string())
                                 : fmt::format("{} {}: {} is not a directory", what, dir.string(), p.string()));
    if (fs::exists(st) || p == p.parent_path()) break;
  }
}

// Creates the output directory, with a plain message (exit 1) if the system refuses.
void create_out_dir(const fs::path& dir, const std::string& what) {
  require_directory_path(dir, what);
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw std::runtime_error(fmt::format("cannot create the directory {} ({}): {}", dir.string(), what, ec.message()));
}

std::vector<ScenarioOverride> parse_overrides(const std::vector<std::string>& texts) {
  std::vector<ScenarioOverride> overrides;
  try {
    for (const auto& t : texts) overrides.push_back(parse_override(t));
  } catch (const std::invalid_argument& e) {
    throw BadArgument(e.what());
  }
  return overrides;
}

// The directory holding the flocksim_plot, flocksim_view and flocksim_common packages.
DataPath python_path() { return resolve_data_path("FLOCKSIM_PYTHON_DIR", FLOCKSIM_INSTALLED_PYTHON_DIR, FLOCKSIM_PYTHON_DIR); }
// The viewer bundle that `flocksim view` inlines (built by viewer/build.sh).
DataPath viewer_path() { return resolve_data_path("FLOCKSIM_VIEWER_JS", FLOCKSIM_INSTALLED_VIEWER_JS, FLOCKSIM_VIEWER_JS); }

// Runs `PYTHON -m <package> ARGS...` with PYTHONPATH at python_path()
// and returns its exit code: 0 done, 2 a missing or malformed input, 1 anything else.
// `packages` names the Debian packages the module needs, for the error message.
int run_python_module(const std::string& package, const std::vector<std::string>& args, const char* packages) {
  const std::string python_dir = python_path().path.string();
  const fs::path package_dir = fs::path(python_dir) / package;
  if (!fs::is_directory(package_dir)) {
    std::cerr << "error: the Python package is missing: no directory " << package_dir.string() << '\n';
    return kExitFailure;
  }
  const char* env_python = std::getenv("FLOCKSIM_PYTHON");
  const std::string python = env_python && *env_python ? env_python : kDefaultPython;
  std::string pythonpath = python_dir;
  if (const char* old = std::getenv("PYTHONPATH"); old && *old) pythonpath += std::string(":") + old;
  ::setenv("PYTHONPATH", pythonpath.c_str(), 1);
  ::setenv("PYTHONDONTWRITEBYTECODE", "1", 1);  // no __pycache__ in the source tree or the prefix
  ::setenv("MPLBACKEND", "Agg", 1);

  std::vector<std::string> words = {python, "-m", package};
  words.insert(words.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& w : words) argv.push_back(w.data());
  argv.push_back(nullptr);
  std::cout.flush();
  std::fflush(stdout);
  pid_t pid = 0;
  if (const int err = ::posix_spawnp(&pid, python.c_str(), nullptr, nullptr, argv.data(), environ); err != 0) {
    std::cerr << fmt::format(
        "error: cannot run the Python interpreter '{}' for {}: {}\n"
        "Install Python and its packages with: apt-get install python3 {}\n"
        "(or set FLOCKSIM_PYTHON to a Python 3 that has them)\n",
        python, package, std::strerror(err), packages);
    return kExitFailure;
  }
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) {
      std::cerr << "error: waiting for " << python << ": " << std::strerror(errno) << '\n';
      return kExitFailure;
    }
  }
  if (WIFSIGNALED(status)) {
    std::cerr << fmt::format("error: {} -m {} was killed by signal {}\n", python, package, WTERMSIG(status));
    return kExitFailure;
  }
  const int code = WIFEXITED(status) ? WEXITSTATUS(status) : kExitFailure;
  return code == 0 || code == kExitBadInput ? code : kExitFailure;
}

int cmd_plot(const std::string& dir) {
  // The figures go to RUN_DIR/figures/: a file of that name must not be overwritten.
  std::error_code ec;
  if (fs::is_directory(dir, ec)) require_directory_path(fs::path(dir) / "figures", "the figures directory");
  return run_python_module("flocksim_plot", {dir}, kPlotPackages);
}

int cmd_view(const std::string& dir, const std::string& out, std::optional<long long> max_robot_steps) {
  if (!out.empty()) {
    std::error_code ec;
    if (fs::is_directory(out, ec)) throw BadArgument(fmt::format("--out {}: is a directory; name the HTML file to write", out));
    const fs::path parent = fs::path(out).parent_path();
    if (!parent.empty() && !fs::is_directory(parent, ec))
      throw BadArgument(fmt::format("--out {}: {} is not an existing directory", out, parent.string()));
  }
  std::vector<std::string> args = {dir};
  if (!out.empty()) args.insert(args.end(), {"--out", out});
  if (max_robot_steps) args.insert(args.end(), {"--max-robot-steps", std::to_string(*max_robot_steps)});
  ::setenv("FLOCKSIM_VIEWER_JS", viewer_path().path.c_str(), 1);
  return run_python_module("flocksim_view", args, "python3-yaml");
}

int cmd_run(const std::string& path, const std::vector<ScenarioOverride>& overrides,
            std::optional<std::uint64_t> seed_opt, std::string out, bool plot, bool view, const std::string& format_name,
            std::optional<int> log_every_opt, const std::string& precision_name, bool gzip, int threads, bool quiet) {
  // CLI11 has checked both; a library caller's bad value is still refused here.
  if (log_every_opt && *log_every_opt < 1)
    throw BadArgument(fmt::format("--log-every {}: must be an integer >= 1", *log_every_opt));
  TrajectoryFormat format;
  TrajectoryPrecision precision;
  try {
    format = parse_trajectory_format(format_name);
  } catch (const std::invalid_argument& e) {
    throw BadArgument(fmt::format("--format: {}", e.what()));
  }
  try {
    precision = parse_trajectory_precision(precision_name);
  } catch (const std::invalid_argument& e) {
    throw BadArgument(fmt::format("--precision: {}", e.what()));
  }
  const std::string file_text = read_scenario_file(path);
  const Scenario scenario = load_scenario_text(file_text, path, overrides);
  // The run directory keeps the scenario as run: the file verbatim, or with the
  // overrides written in, so `flocksim run DIR/scenario.yaml` repeats the run.
  const std::string scenario_text = effective_scenario_yaml(file_text, path, overrides);
  const std::uint64_t seed = seed_opt.value_or(scenario.seed);
  if (out.empty()) out = default_out(scenario, fmt::format("-seed{}", seed), overrides);
  draw_deployment(scenario, seed);  // fail on a bad deployment before creating anything
  create_out_dir(out, "--out");
  clear_previous_outputs(out);
  const std::string summary_path = (fs::path(out) / "summary.json").string();
  // Large runs log every ⌈N/1000⌉-th step in float32 unless told otherwise (output.hpp, kLargeRunRobots).
  const std::size_t n_robots = scenario.model.robots.size();
  const int log_every = log_every_opt.value_or(auto_log_every(n_robots));
  format = resolve_trajectory_format(format, n_robots, scenario.model.max_steps, log_every);
  precision = resolve_trajectory_precision(precision, n_robots);
  const std::unique_ptr<TrajectoryWriter> log =
      make_trajectory_writer(format, out, log_every, scenario.model.max_steps, gzip ? 1 : 0, precision);
  cli::Progress progress(fmt::format("run {}", scenario.model.name), scenario.model.max_steps, "steps", !quiet);
  const RunSummary s =
      run_once(scenario, seed, log.get(), [&](const Simulation& sim) { progress.update(sim.step_index()); }, threads);
  progress.finish();
  log->commit();
  write_file_atomic(summary_path, run_summary_json(s));
  write_file_atomic((fs::path(out) / "scenario.yaml").string(), scenario_text);
  write_file_atomic((fs::path(out) / "model.json").string(), model_json(scenario.model));
  const Applicable show = applicable(scenario);
  std::string line = fmt::format("{}  seed {}  {}  end={}  steps={}", s.scenario, s.seed,
                                 s.success ? "SUCCESS" : "FAILURE", s.end_reason, s.steps);
  if (show.time_to_goal) line += fmt::format("  time_to_goal={}", fmt_opt(s.time_to_goal, "s"));
  line += fmt::format("  collisions={}  robot_contacts={}  min_interrobot={}  min_clearance={}", s.collisions,
                      s.robot_contacts, fmt_distance(s.min_interrobot, 3), fmt_distance(s.min_clearance));
  for (const FigureInfo* f : show.labelled)
    if (const FigureValue* v = s.figure(f->name)) line += fmt::format("  {}={}", f->label, fmt_figure(*f, v->value));
  std::cout << line << fmt::format("  wall={:.2f} ms\n", 1e3 * s.wall_time);
  std::cout << "wrote " << out << "/" << trajectory_file_name(format) << ", " << summary_path << ", " << out
            << "/scenario.yaml and " << out << "/model.json\n";
  if (s.diverged) {
    std::cerr << fmt::format("error: the run diverged at step {}: robot {}'s {} reached {} (see summary.json)\n",
                             s.diverged->step, s.diverged->robot, s.diverged->quantity, s.diverged->value);
    return kExitDiverged;
  }
  if (plot)
    if (const int code = cmd_plot(out); code != 0) return code;
  return view ? cmd_view(out, "", std::nullopt) : 0;
}

int cmd_mc(const std::string& path, const std::vector<ScenarioOverride>& overrides, int runs,
           std::optional<std::uint64_t> seed_opt, int threads, std::string out, bool plot, bool quiet) {
  const Scenario scenario = load_scenario_file(path, overrides);
  const std::uint64_t seed = seed_opt.value_or(scenario.seed);
  if (out.empty()) out = default_out(scenario, "-mc", overrides);
  create_out_dir(out, "--out");
  clear_previous_outputs(out);
  cli::Progress line(fmt::format("mc {}", scenario.model.name), runs, "runs", !quiet);
  auto progress = [&](int done, int) { line.update(done); };
#ifdef FLOCKSIM_MPI
  McSummary mc = mpi::run_batch(read_scenario_file(path), path, overrides, runs, seed, threads, out, progress);
#else
  McSummary mc = run_batch(scenario, runs, seed, threads, progress);
#endif
  line.finish();
  for (const ScenarioOverride& o : overrides) mc.overrides.push_back(to_string(o));
  const std::string summary_path = (fs::path(out) / "mc_summary.json").string();
  write_file_atomic(summary_path, mc_summary_json(mc));
  // Header and row of the table, with only the columns that apply to the method.
  const Applicable show = applicable(scenario);
  std::string header = fmt::format("{:<24} {:>5} {:>9} {:>17}", "scenario", "runs", "success", "95% CI");
  std::string row = fmt::format("{:<24} {:>5} {:>9} {:>17}", mc.scenario, mc.runs,
                                fmt::format("{}/{}", mc.successes, mc.runs),
                                fmt::format("[{:.2f}, {:.2f}]", mc.success_ci95[0], mc.success_ci95[1]));
  const auto column = [&](const std::string& name, const std::string& value, int width) {
    header += fmt::format(" {:>{}}", name, width);
    row += fmt::format(" {:>{}}", value, width);
  };
  if (show.time_to_goal) {
    column("ttg mean", fmt_opt(mc.ttg_mean, "s"), 10);
    column("ttg p95", fmt_opt(mc.ttg_p95, "s"), 10);
  }
  column("min clr", fmt_distance(mc.clearance_min), 10);
  column("robot contact", fmt::format("{}/{} runs", mc.runs_with_robot_contact, mc.runs), 14);
  column("min c-c", fmt_distance(mc.interrobot_min, 3), 10);
  for (const FigureInfo* f : show.labelled) {
    if (f->batch.empty()) continue;  // a run's figure that batches do not summarise
    const McSummary::FigureStats* v = mc.figure(f->name);
    column(f->label, v && v->runs > 0 ? fmt_figure(*f, v->mean) : std::string("none"),
           std::max<int>(9, static_cast<int>(f->label.size()) + 1));  // never run into the column before
  }
  column("wall/run", fmt::format("{:.2f} ms", 1e3 * mc.wall_per_run_mean), 12);
  std::cout << header << '\n' << row << '\n';
  std::string reasons;
  for (const auto& [reason, count] : mc.end_reasons) reasons += fmt::format("{}{} {}", reasons.empty() ? "" : ", ", reason, count);
  if (!reasons.empty()) std::cout << "end reasons: " << reasons << '\n';
  std::cout << "wrote " << summary_path << '\n';
  return plot ? cmd_plot(out) : 0;
}

// `compare`: every listed method on the scenario's world, the same seeds; a
// bad scenario or override is refused before anything is written.
int cmd_compare(const std::string& path, const std::vector<ScenarioOverride>& overrides, const std::string& methods_text,
                int runs, std::optional<std::uint64_t> seed_opt, int threads, std::string out, bool plot, bool quiet) {
  std::vector<std::string> methods;
  if (methods_text.empty()) {
    for (const MethodInfo& m : method_registry()) methods.push_back(m.name);
  } else {
    std::size_t start = 0;
    while (start <= methods_text.size()) {
      const std::size_t comma = std::min(methods_text.find(',', start), methods_text.size());
      std::string name = methods_text.substr(start, comma - start);
      name.erase(0, name.find_first_not_of(' '));
      name.erase(name.find_last_not_of(' ') + 1);
      if (name.empty()) throw BadArgument(fmt::format("--methods '{}': an empty method name", methods_text));
      if (std::find(methods.begin(), methods.end(), name) != methods.end())
        throw BadArgument(fmt::format("--methods '{}': '{}' is listed twice", methods_text, name));
      methods.push_back(name);
      start = comma + 1;
    }
  }
  const std::string text = read_scenario_file(path);
  std::vector<MethodOnWorld> entries;
  try {
    entries = put_methods_on_world(text, path, overrides, methods);
  } catch (const std::invalid_argument& e) {
    throw BadArgument(fmt::format("--methods: {}", e.what()));
  }
  const Scenario world = load_scenario_text(text, path, overrides);
  const std::uint64_t seed = seed_opt.value_or(world.seed);
  if (out.empty()) out = default_out(world, "-compare", overrides);
  create_out_dir(out, "--out");
  clear_previous_outputs(out);
  for (const MethodInfo& m : method_registry()) {  // an earlier comparison's per-method directories
    std::error_code ec;
    if (!fs::is_directory(fs::path(out) / m.name, ec)) continue;
    clear_previous_outputs(fs::path(out) / m.name);
    if (fs::is_empty(fs::path(out) / m.name, ec)) fs::remove(fs::path(out) / m.name, ec);
  }
  // One line over every method's runs: each method's count, summed.
  const long long runnable = std::count_if(entries.begin(), entries.end(), [](const MethodOnWorld& e) { return e.scenario.has_value(); });
  cli::Progress line(fmt::format("compare {}", world.model.name), static_cast<long long>(runs) * runnable, "runs", !quiet);
  std::mutex done_mutex;
  std::map<std::string, int> done_of;
  auto progress = [&](const std::string& method, int done, int) {
    long long total_done = 0;
    {
      std::lock_guard lock(done_mutex);
      done_of[method] = done;
      for (const auto& [m, d] : done_of) total_done += d;
    }
    line.update(total_done);
  };
  // flocksim-mpi leaves --threads 0 for its ranks; compare runs on this machine.
  if (threads < 1) threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  Comparison c = run_comparison(entries, runs, seed, threads, progress);
  line.finish();
  c.scenario = world.model.name;
  c.path = path;
  for (const ScenarioOverride& o : overrides) c.overrides.push_back(to_string(o));
  // Each method's batch and model as `flocksim mc` and `run` would write them.
  for (std::size_t i = 0; i < c.rows.size(); ++i) {
    if (!c.rows[i].batch) continue;
    const fs::path dir = fs::path(out) / c.rows[i].method;
    create_out_dir(dir, "--out");
    McSummary mc = *c.rows[i].batch;
    mc.overrides = c.overrides;
    write_file_atomic((dir / "mc_summary.json").string(), mc_summary_json(mc));
    write_file_atomic((dir / "model.json").string(), model_json(entries[i].scenario->model));
    // The batch's first run again, logged, so that `flocksim view DIR` replays
    // the methods side by side (it is run 0 of the batch: same seed, same result).
    const Scenario& sc = *entries[i].scenario;
    const fs::path run_dir = dir / "run";
    create_out_dir(run_dir, "--out");
    const std::size_t n_robots = sc.model.robots.size();
    const int log_every = auto_log_every(n_robots);  // as `run` logs by default
    const TrajectoryFormat format = resolve_trajectory_format(TrajectoryFormat::Auto, n_robots, sc.model.max_steps, log_every);
    const std::unique_ptr<TrajectoryWriter> log =
        make_trajectory_writer(format, run_dir.string(), log_every, sc.model.max_steps, 0,
                               resolve_trajectory_precision(TrajectoryPrecision::Auto, n_robots));
    const RunSummary first = run_once(sc, batch_run_seed(seed, 0), log.get(), {}, threads);
    log->commit();
    write_file_atomic((run_dir / "summary.json").string(), run_summary_json(first));
    write_file_atomic((run_dir / "model.json").string(), model_json(sc.model));
  }
  write_file_atomic((fs::path(out) / "comparison.csv").string(), comparison_csv(c));
  write_file_atomic((fs::path(out) / "comparison.json").string(), comparison_json(c));
  std::cout << fmt::format("{:<20} {:>9} {:>10} {:>10} {:>12} {:>10} {:>10}\n", "method", "success", "ttg mean",
                           "min c-c", "contacts/run", "min clr", "wall/run");
  for (const ComparisonRow& row : c.rows) {
    if (!row.batch) {
      std::cout << fmt::format("{:<20} did not run: {}\n", row.method, row.reason);
      continue;
    }
    const McSummary& mc = *row.batch;
    std::cout << fmt::format("{:<20} {:>9} {:>10} {:>10} {:>12} {:>10} {:>10}\n", row.method,
                             fmt::format("{}/{}", mc.successes, mc.runs), fmt_opt(mc.ttg_mean, "s"),
                             fmt_distance(mc.interrobot_min, 3), fmt::format("{:.2f}", mc.robot_contacts_mean),
                             fmt_distance(mc.clearance_min), fmt::format("{:.2f} ms", 1e3 * mc.wall_per_run_mean));
  }
  std::cout << "wrote " << out << "/comparison.csv and " << out << "/comparison.json\n";
  return plot ? cmd_plot(out) : 0;
}

int cmd_validate(const std::string& path, const std::vector<ScenarioOverride>& overrides) {
  const Scenario scenario = load_scenario_file(path, overrides);
  draw_deployment(scenario, scenario.seed);
  std::cout << fmt::format("OK: {}{} ({}, {}, {}, dt {} s, max {})\n", path,
                           overrides.empty() ? "" : fmt::format(" with {} --set", overrides.size()),
                           scenario.model.controller, plural(scenario.model.robots.size(), "robot"),
                           plural(scenario.model.world.obstacle_count(), "obstacle"), scenario.model.dt,
                           plural(static_cast<std::size_t>(scenario.model.max_steps), "step"));
  return 0;
}

// On SIGINT/SIGTERM a sweep stops where it is: finished cells are already in
// their files and a half-computed cell is simply redone by the next run. The
// handler only says so (write(2) is async-signal-safe) and dies of the signal.
char g_interrupt_message[1024];
std::size_t g_interrupt_length = 0;

extern "C" void on_sweep_signal(int sig) {
  if (g_interrupt_length > 0) (void)!::write(STDERR_FILENO, g_interrupt_message, g_interrupt_length);
  ::signal(sig, SIG_DFL);
  ::raise(sig);
}

int cmd_sweep(const std::string& path, const std::vector<ScenarioOverride>& overrides,
              const std::vector<std::string>& param_texts, int runs, std::optional<std::uint64_t> seed_opt,
              int threads, std::string out, bool force, bool quiet) {
  SweepSpec spec;
  spec.scenario_path = path;
  spec.scenario_text = read_scenario_file(path);
  spec.overrides = overrides;
  try {
    for (const auto& t : param_texts) spec.params.push_back(parse_sweep_param(t));
  } catch (const std::invalid_argument& e) {
    throw BadArgument(e.what());
  }
  const Scenario base = load_scenario_text(spec.scenario_text, path, overrides);
  spec.runs = runs;
  spec.seed = seed_opt.value_or(base.seed);
  if (out.empty()) out = default_out(base, "_sweep", overrides);
  require_directory_path(out, "--out");

  const std::string message = fmt::format(
      "\nflocksim sweep: interrupted. Finished cells are kept in {}/cells; run the same command again to resume.\n", out);
  g_interrupt_length = std::min(message.size(), sizeof g_interrupt_message);
  std::memcpy(g_interrupt_message, message.data(), g_interrupt_length);
  ::signal(SIGINT, on_sweep_signal);
  ::signal(SIGTERM, on_sweep_signal);

  SweepOptions options;
  options.out_dir = out;
  options.threads = threads;
  options.force = force;
  options.notice = [](const std::string& m) { std::cerr << "note: " << printable(m) << '\n'; };
  long long cell_count = 1;
  for (const SweepParam& p : spec.params) cell_count *= static_cast<long long>(p.values.size());
  cli::Progress line(fmt::format("sweep {}", base.model.name), cell_count, "cells", !quiet);
  options.progress = [&](std::size_t done, std::size_t total, const SweepCell& cell, bool loaded) {
    std::string assignment;
    for (std::size_t p = 0; p < cell.values.size(); ++p)
      assignment += fmt::format("{}{}={}", p ? " " : "", spec.params[p].key_path, cell.values[p]);
    const auto successes = cell.figure("successes").value.value_or(0);
    const auto rate = cell.figure("success_rate").value.value_or(0);
    line.note(fmt::format("cell {}/{}  {}  success {:.0f}/{} ({:.0f}%){}", done, total, printable(assignment), successes,
                          spec.runs, 100 * rate, loaded ? "  (read from its cell file)" : ""));
    line.update(static_cast<long long>(done));
  };
#ifdef FLOCKSIM_MPI
  const std::vector<SweepCell> cells = mpi::run_sweep(spec, options, threads);
#else
  const std::vector<SweepCell> cells = run_sweep(spec, options);
#endif
  line.finish();

  // The table on stdout: parameter values, then the headline figures.
  std::vector<std::size_t> widths;
  for (const SweepParam& p : spec.params) {
    std::size_t w = p.key_path.size();
    for (const auto& v : p.values) w = std::max(w, v.size());
    widths.push_back(w);
  }
  std::string header;
  for (std::size_t p = 0; p < spec.params.size(); ++p) header += fmt::format("{:<{}}  ", spec.params[p].key_path, widths[p]);
  std::cout << header
            << fmt::format("{:>9} {:>14} {:>10} {:>10} {:>14} {:>10}\n", "success", "95% CI", "ttg mean", "min clr",
                           "robot contact", "min c-c");
  for (const SweepCell& cell : cells) {
    std::string row;
    for (std::size_t p = 0; p < cell.values.size(); ++p) row += fmt::format("{:<{}}  ", cell.values[p], widths[p]);
    const auto figure = [&](const char* name) { return cell.figure(name).value; };
    std::cout << row
              << fmt::format("{:>9} {:>14} {:>10} {:>10} {:>14} {:>10}\n",
                             fmt::format("{:.0f}/{}", figure("successes").value_or(0), spec.runs),
                             fmt::format("[{:.2f}, {:.2f}]", figure("success_ci95_low").value_or(0),
                                         figure("success_ci95_high").value_or(1)),
                             fmt_opt(figure("ttg_mean"), "s"),
                             figure("clearance_min") ? fmt::format("{:.2f} m", *figure("clearance_min")) : "none",
                             fmt::format("{:.0f}/{} runs", figure("runs_with_robot_contact").value_or(0), spec.runs),
                             figure("interrobot_min") ? fmt::format("{:.3f} m", *figure("interrobot_min")) : "none");
  }
  std::cout << fmt::format("wrote {}/sweep.csv and {}/sweep.json ({} cells x {} runs)\n", out, out, cells.size(),
                           spec.runs);
  return 0;
}

// `tune`: CMA-ES over --param keys, each trial an MC batch (docs/tune.md).
int cmd_tune(const std::string& path, const std::vector<ScenarioOverride>& overrides,
             const std::vector<std::string>& param_texts, const std::string& method, const std::string& objective,
             int budget, int runs, int holdout, int population, std::optional<std::uint64_t> seed_opt, int threads,
             std::string out, bool force, const std::string& command, bool quiet) {
  if (!tune_available())
    throw BadArgument("this flocksim was built without pagmo2, which `tune` needs (Debian: apt-get install "
                      "libpagmo-dev, then configure again)");
  TuneSpec spec;
  spec.scenario_path = path;
  spec.scenario_text = read_scenario_file(path);
  spec.method = method;
  spec.overrides = overrides;
  for (const auto& t : param_texts) spec.params.push_back(parse_tune_param(t));
  spec.objective = objective;
  spec.budget = budget;
  spec.runs = runs;
  spec.holdout = holdout;
  spec.population = population;
  const Scenario base = tune_scenario(spec.scenario_text, path, method, overrides);
  spec.seed = seed_opt.value_or(base.seed);
  if (out.empty()) out = default_out(base, "_tune", overrides);
  require_directory_path(out, "--out");

  const std::string message = fmt::format(
      "\nflocksim tune: interrupted. Finished trials are kept in {}/evals; run the same command again to resume.\n", out);
  g_interrupt_length = std::min(message.size(), sizeof g_interrupt_message);
  std::memcpy(g_interrupt_message, message.data(), g_interrupt_length);
  ::signal(SIGINT, on_sweep_signal);
  ::signal(SIGTERM, on_sweep_signal);

  TuneOptions options;
  options.out_dir = out;
  options.force = force;
  options.command = command;
  options.notice = [](const std::string& m) { std::cerr << "note: " << printable(m) << '\n'; };
#ifdef FLOCKSIM_MPI
  TuneEvaluator evaluate = [&](const std::vector<std::vector<ScenarioOverride>>& cells, int r, std::uint64_t s,
                               const std::function<void(std::size_t, McSummary&&)>& done) {
    mpi::run_cells(spec.scenario_text, path, method, cells, r, s, threads, out, done);
  };
#else
  TuneEvaluator evaluate = local_tune_evaluator(spec, threads);
#endif
  // The line counts batches: the budget's trials, then the two held-out ones.
  // A generation's batches finish one by one inside `evaluate`, so the line
  // moves during a generation, not only when its trials are reported.
  cli::Progress bar(fmt::format("tune {}", method), budget + (holdout > 0 ? 2 : 0), "batches", !quiet);
  long long reported = 0, in_generation = 0, shown = 0;  // trials reported; batches of this call finished; drawn
  const auto show = [&](long long n) {  // a batch read from DIR/evals counts only when its trial is reported
    shown = std::max(shown, n);
    bar.update(shown);
  };
  options.evaluate = [&](const std::vector<std::vector<ScenarioOverride>>& cells, int r, std::uint64_t s,
                         const std::function<void(std::size_t, McSummary&&)>& done) {
    in_generation = 0;
    evaluate(cells, r, s, [&](std::size_t i, McSummary&& mc) {  // one call at a time (TuneEvaluator)
      done(i, std::move(mc));
      show(reported + ++in_generation);
    });
    if (s != spec.seed) reported += static_cast<long long>(cells.size());  // the held-out batches (their own seed)
  };
  const auto objective_text = [](const std::optional<double>& v) { return v ? fmt::format("{:.4f}", *v) : std::string("undefined"); };
  const auto assignment = [&](const std::vector<std::string>& values) {
    std::string a;
    for (std::size_t i = 0; i < values.size(); ++i) a += fmt::format("{}{}={}", i ? " " : "", spec.params[i].key_path, values[i]);
    return a;
  };
  options.progress = [&](const TuneTrial& t, const TuneTrial& best, bool stored) {
    bar.note(fmt::format("trial {} ({}/{}) gen {}  {}  objective {}  best {} (trial {}){}", t.index, t.index + 1,
                          spec.budget, t.generation, printable(assignment(t.values)), objective_text(t.objective),
                          objective_text(best.objective), best.index, stored ? "  (read from DIR/evals)" : ""));
    reported = t.index + 1;
    show(reported);
  };
  const TuneResult r = run_tune(spec, options);
  bar.finish();
  const TuneTrial& best = r.trials[r.best];
  const TuneTrial& start = r.trials.front();
  const auto figure = [](const SweepCell& c, const char* name) { return c.figure(name).value; };
  const auto line = [&](const char* what, const SweepCell& c, const std::optional<double>& obj, int n) {
    std::cout << fmt::format("{:<14} objective {:>9}  success {:.0f}/{}  contacts/run {:.2f}  order {}  ttg {}\n", what,
                             objective_text(obj), figure(c, "successes").value_or(0), n,
                             figure(c, "robot_contacts_mean").value_or(0),
                             figure(c, "swarm_order_mean_mean") ? fmt::format("{:.2f}", *figure(c, "swarm_order_mean_mean")) : "none",
                             fmt_opt(figure(c, "ttg_mean"), "s"));
  };
  std::cout << fmt::format("{} on {}: {} trials x {} runs ({} computed now), objective {}\n", r.method, r.scenario_name,
                           r.trials.size(), spec.runs, r.evaluated,
                           spec.objective == "default" ? "default (docs/tune.md)" : r.objective);
  std::cout << fmt::format("start  (trial 0)  {}\nbest   (trial {})  {}\n", assignment(start.values), best.index,
                           assignment(best.values));
  line("start, tuning", start.cell, start.objective, spec.runs);
  line("best, tuning", best.cell, best.objective, spec.runs);
  if (r.holdout) {
    line("start, held out", r.holdout->start, r.holdout->start_objective, r.holdout->runs);
    line("best, held out", r.holdout->best, r.holdout->best_objective, r.holdout->runs);
  }
  std::cout << "set: " << read_scenario_file((fs::path(out) / "best_set.txt").string());
  std::cout << fmt::format("wrote {0}/best.yaml, {0}/best_set.txt, {0}/trials.csv and {0}/tune.json\n", out);
  return 0;
}

// What an installed flocksim uses, and why: the install test checks that a
// relocated prefix resolves every path inside itself.
int cmd_list_paths() {
  const auto line = [](const char* what, const DataPath& p) {
    std::cout << fmt::format("{:<11} {}  ({})\n", what, p.path.string(), p.origin);
  };
  line("bin", {executable_dir(), "/proc/self/exe"});
  line("scenarios", shipped_scenario_path());
  line("python", python_path());
  line("viewer", viewer_path());
  return 0;
}

int cmd_list() {
  std::cout << "controllers:\n";
  for (const auto& c : method_registry())
    std::cout << fmt::format("  {:<20} {}\n  {:<20} success: {}\n", c.name, c.description, "", c.success_rule);
  if (!metric_registry().empty()) {
    std::cout << "metrics:\n";
    for (const auto& m : metric_registry()) std::cout << fmt::format("  {:<20} {}\n", m.name, m.description);
  }
  std::cout << "scenarios (" << shipped_scenario_dir() << "; a name works wherever a scenario file does):\n";
  for (const auto& s : shipped_scenarios()) std::cout << fmt::format("  {:<20} {}\n", s.name, s.description);
  return 0;
}

// `list --params [METHOD]`: one method's keys (its section of the scenario file),
// or the methods that have parameters.
int cmd_list_params(const std::string& method, bool markdown) {
  if (method.empty()) {
    std::cout << "methods (flocksim list --params METHOD):\n";
    for (const auto& m : method_registry()) std::cout << fmt::format("  {:<20} {}\n", m.name, m.description);
    std::cout << "engine sections (flocksim list --params SECTION):\n ";
    for (const auto& s : engine_param_sections()) std::cout << " " << s;
    std::cout << "\n";
    return 0;
  }
  if (is_engine_param_section(method)) {
    std::cout << (markdown ? engine_param_table_markdown(method) : engine_param_table_text(method));
    return 0;
  }
  const MethodInfo* m = find_method(method);
  if (!m) throw BadArgument("--params: " + unknown_method_message(method));
  std::cout << (markdown ? param_table_markdown(*m) : param_table_text(*m));
  return 0;
}

// Hidden `docs-tables FILE...`: rewrites the generated regions of
// docs/scenario-format.md (*.md) and fuzz/scenario.dict (*.dict) in place
// (scripts/param_tables.sh).
int cmd_docs_tables(const std::vector<std::string>& files) {
  for (const auto& f : files) {
    const std::string text = read_scenario_file(f);
    std::string updated;
    try {
      updated = fs::path(f).extension() == ".dict" ? update_fuzz_dictionary(text) : update_param_docs(text);
    } catch (const std::invalid_argument& e) {
      throw BadArgument(fmt::format("{}: {}", f, e.what()));
    }
    if (updated != text) write_file_atomic(f, updated);
    std::cout << fmt::format("{} {}\n", updated != text ? "updated" : "unchanged", f);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
#ifdef FLOCKSIM_SERIAL_OPENMP
  // λ₂'s sparse Cholesky (CHOLMOD) asks OpenMP for a team of four at each
  // supernode, whatever OMP_NUM_THREADS says. Beside the run's own threads
  // that team only woke and waited (the ARGoS 10⁴ workload: 31 k futex calls
  // in a 30-step run's two solves, docs/performance.md); serial, λ₂ is bit for
  // bit the same. Not in the library: a host process (Python) keeps its own
  // OpenMP settings.
  omp_set_max_active_levels(0);
#endif
#ifdef FLOCKSIM_MPI
  // Every rank starts here with the same arguments; only rank 0 reads them,
  // the others compute what it hands out until it is done.
  mpi::Session mpi_session(argc, argv);
  if (mpi_session.rank() != 0) return mpi_session.serve();
#endif
  CLI::App app{"flocksim — flocking control of robot swarms (Cheng & Wang 2020, Kim 2023)"};
  app.require_subcommand(1);
  // The build line is what sweep cell files record (docs/sweep.md#resuming).
  app.set_version_flag("--version", fmt::format("flocksim 0.1.0\nbuild: {}", build_fingerprint()));

  std::string scenario_path, out_dir, plot_dir;
  std::optional<std::uint64_t> seed;
  bool plot_after = false;
  int runs = 20;
  int threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));

  auto* run = app.add_subcommand(
      "run", "Run one simulation; writes DIR/trajectory.csv (or .h5), DIR/summary.json, DIR/scenario.yaml (a copy) and DIR/model.json (the resolved model)");
  const std::string replaced = "what an earlier command wrote there is removed first";
  const std::string scenario_help = "Scenario YAML file, or a shipped scenario's name as `flocksim list` prints it";
  run->add_option("scenario", scenario_path, scenario_help)->required();
  run->add_option("--seed", seed, "Run seed (default: the scenario's `seed:`)");
  run->add_option("--out", out_dir, "Output directory (default: runs/<name>-seed<S>, then -<overrides> with --set); " + replaced);
  run->add_flag("--plot", plot_after, "Then write the figures into DIR/figures/ (as `flocksim plot DIR`)");
  bool view_after = false;
  run->add_flag("--view", view_after, "Then write the replay DIR/replay.html (as `flocksim view DIR`)");
  std::string run_format = "auto", run_precision = "auto";
  std::optional<int> log_every;
  bool quiet = false;
  const std::string quiet_help = "No progress line on stderr (it is drawn only on a terminal, for work over 2 s)";
  run->add_option("--format", run_format,
                  fmt::format("Trajectory file: csv (trajectory.csv), hdf5 (trajectory.h5) or auto: hdf5 from {} "
                              "robots on or when robots x logged steps > {}, else csv",
                              kLargeRunRobots, kAutoHdf5Rows))
      ->check(CLI::IsMember({"csv", "hdf5", "auto"}))
      ->capture_default_str();
  run->add_option("--log-every", log_every,
                  fmt::format("Log step 0, every K-th step and the final step (default: 1 below {} robots, else "
                              "ceil(N/{}))",
                              kLargeRunRobots, kLargeRunRobots))
      ->check(CLI::Range(1, 1000000000));
  run->add_option("--precision", run_precision,
                  fmt::format("trajectory.h5's numbers: float64 (lossless), float32 (half the size) or auto: float32 "
                              "from {} robots on",
                              kLargeRunRobots))
      ->check(CLI::IsMember({"float32", "float64", "auto"}))
      ->capture_default_str();
  run->add_flag("--quiet", quiet, quiet_help);
  run->add_option("--threads", threads,
                  "Threads sharing each step (default: all cores; results are bit-identical for any count)")
      ->check(CLI::Range(1, 1024));
  bool run_gzip = false;
  run->add_flag("--gzip", run_gzip, "Compress trajectory.h5 (gzip level 1: ~3x smaller, several times slower to write)");

  auto* mc = app.add_subcommand("mc", "Monte-Carlo batch of independent runs; writes DIR/mc_summary.json");
  mc->add_option("scenario", scenario_path, scenario_help)->required();
  mc->add_option("--runs", runs, "Number of runs")->required()->check(CLI::Range(1, 10000000));
  mc->add_option("--seed", seed, "Batch seed (default: the scenario's `seed:`)");
  mc->add_option("--threads", threads, "Worker threads (results do not depend on it)")->check(CLI::Range(1, 1024));
  mc->add_option("--out", out_dir, "Output directory (default: runs/<name>-mc, then -<overrides> with --set); " + replaced);
  mc->add_flag("--plot", plot_after, "Then write the figures into DIR/figures/ (as `flocksim plot DIR`)");
  mc->add_flag("--quiet", quiet, quiet_help);

  std::vector<std::string> sets, sweep_params;
  bool force = false;
  const std::string set_help =
      "Override a scenario key: KEY=VALUE, KEY a dotted key path (swarm.count, world.obstacles[0].sphere.radius), "
      "VALUE YAML (12, abc, [10,0,0]); repeatable, applied in order";
  run->add_option("--set", sets, set_help)->allow_extra_args(false)->take_all();
  mc->add_option("--set", sets, set_help)->allow_extra_args(false)->take_all();

  std::string compare_methods;
  bool compare_no_plot = false;
  auto* compare = app.add_subcommand(
      "compare", "Every listed method on the scenario's world with the same deployment and seeds; writes "
                 "DIR/comparison.csv, DIR/comparison.json and DIR/comparison.png");
  compare->add_option("scenario", scenario_path, scenario_help + ": the world")->required();
  compare->add_option("--methods", compare_methods, "Comma-separated methods (default: every registered one)");
  compare->add_option("--runs", runs, "Runs per method")->required()->check(CLI::Range(1, 10000000));
  compare->add_option("--seed", seed, "Batch seed of every method (default: the scenario's `seed:`)");
  compare->add_option("--threads", threads, "Worker threads (results do not depend on it)")->check(CLI::Range(1, 1024));
  compare->add_option("--out", out_dir, "Output directory (default: runs/<name>-compare, then -<overrides> with --set); " + replaced);
  compare->add_flag("--no-plot", compare_no_plot, "Do not draw DIR/comparison.png");
  compare->add_flag("--quiet", quiet, quiet_help);
  compare->add_option("--set", sets, set_help)->allow_extra_args(false)->take_all();
  compare->footer(
      "How a method is put on the world (what the world keeps, what the method brings, the scenario's\n"
      "`compare: {<method>: {<key.path>: value}}` overrides): docs/comparison.md. --set applies to every\n"
      "method after that (a key under a method's section only to that method).\n"
      "Exit codes: 0 done (a method that cannot run on the world is a row with its reason), 1 an internal\n"
      "or I/O error, 2 bad input.");

  auto* sweep = app.add_subcommand(
      "sweep", "Monte-Carlo batch for every combination of parameter values; writes DIR/sweep.csv and DIR/sweep.json");
  sweep->add_option("scenario", scenario_path, scenario_help)->required();
  sweep->add_option("--param", sweep_params,
                    "KEY=V1,V2,...: a scenario key and its values (YAML scalars, split on commas, so a value cannot "
                    "contain one); repeatable, the first varies slowest")
      ->required()
      ->allow_extra_args(false)
      ->take_all();
  sweep->add_option("--runs", runs, "Runs per cell")->required()->check(CLI::Range(1, 10000000));
  sweep->add_option("--seed", seed, "Batch seed of every cell (default: the scenario's `seed:`)");
  sweep->add_option("--threads", threads, "Worker threads (results do not depend on it)")->check(CLI::Range(1, 1024));
  sweep->add_option("--out", out_dir, "Output directory (default: runs/<name>_sweep, then -<overrides> with --set)");
  sweep->add_option("--set", sets, set_help)->allow_extra_args(false)->take_all();
  sweep->add_flag("--force", force, "Discard the cells of a different sweep found in DIR instead of refusing");
  sweep->add_flag("--quiet", quiet, quiet_help);
  sweep->footer(
      "Each finished cell is kept in DIR/cells/<index>-<hash>.json with the sweep's fingerprint (scenario content,\n"
      "--set, --param, --runs, --seed); re-running the same command resumes, computing only the missing cells.\n"
      "Exit codes: 0 done, 1 an internal or I/O error, 2 bad input or a DIR holding another sweep.");

  std::vector<std::string> tune_params;
  std::string tune_method, tune_objective = "default";
  int tune_budget = 50, tune_holdout = 0, tune_population = 0;
  auto* tune = app.add_subcommand(
      "tune", "Optimise scenario keys with CMA-ES (pagmo2), each trial a Monte-Carlo batch; writes DIR/best.yaml "
              "(a compare: entry), DIR/best_set.txt, DIR/trials.csv and DIR/tune.json");
  tune->add_option("scenario", scenario_path, scenario_help + ": the world")->required();
  tune->add_option("--method", tune_method,
                   "Put this method on the world as `compare` does (its compare: entry applies); default: the "
                   "scenario's controller as written");
  tune->add_option("--param", tune_params,
                   "KEY=LO:HI[:log|:int]: a numeric scenario key (method keys such as vasarhelyi.p_rep, engine keys "
                   "such as swarm.max_speed) and its search range; repeatable")
      ->required()
      ->allow_extra_args(false)
      ->take_all();
  tune->add_option("--objective", tune_objective,
                   "Expression to maximise over the batch figures (the columns of sweep.csv), or default")
      ->capture_default_str();
  tune->add_option("--budget", tune_budget, "Trials (optimiser evaluations), the start point included")
      ->check(CLI::Range(1, 1000000))
      ->capture_default_str();
  tune->add_option("--runs", runs, "Runs per trial")->required()->check(CLI::Range(1, 10000000));
  tune->add_option("--holdout", tune_holdout,
                   "Then re-run the start and the best on this many runs of seeds the tune never used")
      ->check(CLI::Range(0, 10000000));
  tune->add_option("--population", tune_population, "CMA-ES population (default: 4 + 3 ln(keys), at least 5)")
      ->check(CLI::Range(5, 100000));
  tune->add_option("--seed", seed, "Batch seed of every trial, and the optimiser's (default: the scenario's `seed:`)");
  tune->add_option("--threads", threads, "Worker threads (results do not depend on it)")->check(CLI::Range(1, 1024));
  tune->add_option("--out", out_dir, "Output directory (default: runs/<name>_tune, then -<overrides> with --set)");
  tune->add_option("--set", sets, set_help)->allow_extra_args(false)->take_all();
  tune->add_flag("--force", force, "Discard the evaluations of a different tune found in DIR instead of refusing");
  tune->add_flag("--quiet", quiet, quiet_help);
  tune->footer(
      "Each finished batch is kept in DIR/evals/<hash>.json; re-running the same command replays the seeded\n"
      "optimiser and computes only the batches that are missing, so an interrupted tune resumes to the same result.\n"
      "Exit codes: 0 done, 1 an internal or I/O error, 2 bad input or a DIR holding another tune.");

  auto* plot = app.add_subcommand(
      "plot", "Write the figures of a run, Monte-Carlo, sweep, comparison or tune directory into RUN_DIR/figures/ (PNG and SVG)");
  plot->add_option("run_dir", plot_dir, "Directory written by `flocksim run`, `mc`, `sweep`, `compare` or `tune`")->required();
  std::string plot_kinds;  // each method's plot kinds, from the registry (model.json carries them per run)
  for (const auto& m : method_registry()) {
    std::string kinds;
    for (const auto& k : m.plots) kinds += (kinds.empty() ? "" : ", ") + k;
    plot_kinds += fmt::format("  run dir, {:<25} {}\n", m.name + ":", kinds.empty() ? "(none)" : kinds);
  }
  plot->footer(fmt::format(
      "Figures:\n"
      "{}"
      "  every run dir: closest_distance; swarm_metrics (when metrics.csv or trajectory.h5 has them);\n"
      "    a 3D run (z varies) also paths3d and views; above 50 robots, 50 sampled tracks over a density image\n"
      "  Monte-Carlo dir (mc_summary.json): mc_time_to_goal, mc_success, mc_clearance, mc_distributions\n"
      "  sweep dir (sweep.csv, sweep.json): sweep_success, sweep_metrics (heat maps for two --param)\n"
      "  comparison dir (comparison.json): comparison, as RUN_DIR/comparison.png and .svg\n"
      "  tune dir (tune.json, trials.csv): tune_convergence, tune_params\n"
      "Obstacles and the goal come from RUN_DIR/model.json (written by `run`).\n"
      "Runs {} -m flocksim_plot RUN_DIR (env FLOCKSIM_PYTHON overrides the interpreter); needs\n"
      "matplotlib, numpy and PyYAML: apt-get install {}\n"
      "Exit codes: 0 done, 1 a missing package or an internal error, 2 a missing or malformed RUN_DIR.",
      plot_kinds, kDefaultPython, kPlotPackages));

  std::string view_dir, view_out;
  std::optional<long long> view_max;
  auto* view = app.add_subcommand(
      "view", "Write RUN_DIR/replay.html: a self-contained interactive replay of a run (opens offline)");
  view->add_option("run_dir", view_dir, "Directory written by `flocksim run`, or by `flocksim compare` (one pane per method)")
      ->required();
  view->add_option("--out", view_out, "Output HTML file (default: RUN_DIR/replay.html)");
  view->add_option("--max-robot-steps", view_max, "Subsample steps above this many robot-steps (default 2e6)")
      ->check(CLI::Range(1LL, 1000000000000LL));
  view->footer(fmt::format(
      "Runs {} -m flocksim_view RUN_DIR (env FLOCKSIM_PYTHON overrides the interpreter); needs PyYAML\n"
      "(apt-get install python3-yaml) and the viewer bundle: env FLOCKSIM_VIEWER_JS, else the installed\n"
      "share/flocksim/viewer/viewer.js, else viewer/dist/viewer.js (built by viewer/build.sh).\n"
      "Exit codes: 0 done, 1 an internal error, 2 a missing or malformed RUN_DIR or a missing bundle.",
      kDefaultPython));

  auto* validate = app.add_subcommand("validate", "Check a scenario file; prints every error found");
  validate->add_option("scenario", scenario_path, scenario_help)->required();
  validate->add_option("--set", sets, set_help)->allow_extra_args(false)->take_all();

  bool list_paths = false;
  auto* list = app.add_subcommand("list", "List the registered controllers and the shipped scenarios");
  list->add_flag("--paths", list_paths,
                 "Print instead the data paths in use (scenarios, Python packages, viewer bundle) and how each was "
                 "found: env FLOCKSIM_SCENARIO_DIR / FLOCKSIM_PYTHON_DIR / FLOCKSIM_VIEWER_JS, installed "
                 "(../share/flocksim, ... beside the executable), or build tree");

  std::string params_method;
  bool params_markdown = false;
  auto* list_params = list->add_option("--params", params_method,
                                       "Instead, the parameters of METHOD's section: key, type, unit, default (one "
                                       "column per mode), range, doc; without METHOD, the methods")
                          ->expected(0, 1);
  list->add_flag("--markdown", params_markdown, "With --params: a Markdown table (as in docs/scenario-format.md)")
      ->needs(list_params);

  std::vector<std::string> docs_files;
  auto* docs_tables = app.add_subcommand("docs-tables", "Rewrite the generated parameter tables of FILE.md / FILE.dict");
  docs_tables->add_option("files", docs_files, "docs/scenario-format.md, fuzz/scenario.dict")->required();
  docs_tables->group("");  // hidden: scripts/param_tables.sh runs it

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : kExitBadInput;
  }

#ifdef FLOCKSIM_MPI
  // Without --threads each rank takes its share of its node's cores (mpi::default_threads).
  if (!mc->count("--threads") && !sweep->count("--threads") && !run->count("--threads") && !tune->count("--threads"))
    threads = 0;
#endif
  try {
    if (*run || *mc || *compare || *sweep || *tune || *validate) scenario_path = resolve_scenario(scenario_path);
    if (*run)
      return cmd_run(scenario_path, parse_overrides(sets), seed, out_dir, plot_after, view_after, run_format,
                     log_every, run_precision, run_gzip, std::max(1, threads), quiet);
    if (*mc) return cmd_mc(scenario_path, parse_overrides(sets), runs, seed, threads, out_dir, plot_after, quiet);
    if (*compare)
      return cmd_compare(scenario_path, parse_overrides(sets), compare_methods, runs, seed, threads, out_dir,
                         !compare_no_plot, quiet);
    if (*sweep)
      return cmd_sweep(scenario_path, parse_overrides(sets), sweep_params, runs, seed, threads, out_dir, force, quiet);
    if (*tune) {
      std::string command = "flocksim";
      for (int i = 1; i < argc; ++i) command += std::string(" ") + argv[i];
      return cmd_tune(scenario_path, parse_overrides(sets), tune_params, tune_method, tune_objective, tune_budget, runs,
                      tune_holdout, tune_population, seed, threads, out_dir, force, command, quiet);
    }
    if (*plot) return cmd_plot(plot_dir);
    if (*view) return cmd_view(view_dir, view_out, view_max);
    if (*validate) return cmd_validate(scenario_path, parse_overrides(sets));
    if (*list)
      return list_paths ? cmd_list_paths()
             : list->count("--params") ? cmd_list_params(params_method, params_markdown)
                                       : cmd_list();
    if (*docs_tables) return cmd_docs_tables(docs_files);
  } catch (const ScenarioError& e) {
    print_issues(e);
    if (*run || *mc || *compare || *sweep || *tune || *validate) print_scenario_hint(scenario_path);
    return kExitBadInput;
  } catch (const BadArgument& e) {
    print_error(e.what());
    return kExitBadInput;
  } catch (const SweepError& e) {
    print_error(e.what());
    return kExitBadInput;
  } catch (const TuneError& e) {
    print_error(e.what());
    return kExitBadInput;
  } catch (const ObjectiveError& e) {
    print_error(e.what());
    return kExitBadInput;
  } catch (const fs::filesystem_error& e) {
    // What the system refused, on which path, without the library's prefix.
    print_error(e.path1().empty() ? e.code().message() : fmt::format("{}: {}", e.path1().string(), e.code().message()));
    return kExitFailure;
  } catch (const std::exception& e) {
    print_error(e.what());
    return kExitFailure;
  }
  return kExitFailure;
}
