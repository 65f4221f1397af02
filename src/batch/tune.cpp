// `flocksim tune` with pagmo2's CMA-ES (docs/tune.md).
//
// CMA-ES draws a generation's λ points from its state alone, then evaluates
// them one by one (pagmo's cmaes::evolve). To evaluate a generation as one
// batch (over threads or MPI ranks), each generation is evolved twice from a
// copy of the same state: the first pass only records the points asked for
// (answering each unknown point with a throw-away fitness, then discarding that pass), the
// batch computes them, and the second pass, now answered from the results,
// is kept. The optimiser is seeded, and every trial is a pure function of its
// parameter values, so the same command gives the same trials; a rerun after
// an interrupt replays the optimiser and takes the finished batches from
// DIR/evals instead of computing them again.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <tuple>
#include <yaml-cpp/yaml.h>

#include "batch/cmaes.hpp"
#include "flocksim/build.hpp"
#include "flocksim/core.hpp"
#include "flocksim/engine_params.hpp"
#include "flocksim/objective.hpp"
#include "flocksim/output.hpp"
#include "flocksim/params.hpp"
#include "flocksim/registry.hpp"
#include "flocksim/tune.hpp"

namespace flocksim {

namespace {

namespace fs = std::filesystem;
using ordered_json = nlohmann::ordered_json;

constexpr std::uint64_t kStreamTuneStart = (1ULL << 44) + 1;    ///< the random points of the initial population
constexpr std::uint64_t kStreamTuneCmaes = (1ULL << 44) + 2;    ///< CMA-ES's own generator
constexpr std::uint64_t kStreamTuneHoldout = (1ULL << 44) + 3;  ///< the held-out batch seed

std::uint64_t fnv1a(std::string_view text) {
  std::uint64_t h = 14695981039346656037ULL;
  for (unsigned char c : text) h = (h ^ c) * 1099511628211ULL;
  return h;
}

// --- the keys ------------------------------------------------------------------

/// A tuned key checked against its declaration: its start value (the scenario's), if known.
std::optional<double> check_key(const TuneParam& p, const Scenario& base) {
  const std::string section = p.key_path.substr(0, p.key_path.find_first_of(".["));
  std::optional<ParamDoc> doc;
  std::optional<double> start;
  bool integer = false;
  if (const MethodInfo* m = find_method(section)) {
    if (section != base.model.controller)
      throw TuneError(fmt::format("--param {}: a key of {}, but the trials run {}", p.key_path, section,
                                  base.model.controller));
    const std::string key = p.key_path.substr(std::min(p.key_path.size(), section.size() + 1));
    AnyParams params = base.model.method_params;  // visit() takes its fields by reference
    const std::optional<ParamField> field = find_param([&](ParamVisitor& v) { params.visit(v); }, key);
    if (!field)
      throw TuneError(fmt::format("--param {}: {} has no key '{}' (flocksim list --params {})", p.key_path, m->name,
                                  key, m->name));
    if (!field->value)
      throw TuneError(fmt::format("--param {}: not a number (only numeric keys can be tuned)", p.key_path));
    doc = field->doc;
    start = field->value;
    integer = field->type == "integer";
  } else if (const EngineParam* e = find_engine_param(p.key_path)) {
    if (e->type != "number" && e->type != "integer")
      throw TuneError(fmt::format("--param {}: a {}, not a number (only numeric keys can be tuned)", p.key_path, e->type));
    doc = e->doc;
    integer = e->type == "integer";
    // The engine keys whose value the resolved model holds once for every
    // follower (the leader may have its own); others start mid-range.
    const Model& m = base.model;
    const auto follower = std::find_if(m.robots.begin(), m.robots.end(), [](const RobotSpec& r) { return !r.leader; });
    if (p.key_path == "time.dt") start = m.dt;
    else if (p.key_path == "swarm.process_noise_sigma") start = m.process_noise_sigma;
    else if (follower != m.robots.end()) {
      if (p.key_path == "swarm.max_speed") start = follower->max_speed;
      else if (p.key_path == "swarm.body_radius") start = follower->body_radius;
      else if (p.key_path == "swarm.comm_range") start = follower->comm_range;
      else if (p.key_path == "swarm.max_acceleration" && std::isfinite(follower->max_acceleration))
        start = follower->max_acceleration;
    }
  } else {
    throw TuneError(fmt::format("--param {}: not a declared numeric key of the scenario (flocksim list --params "
                                "shows a method's keys and the engine sections')",
                                p.key_path));
  }
  if (integer && p.scale != TuneParam::Scale::Integer)
    throw TuneError(fmt::format("--param {}: an integer key; write its range as LO:HI:int", p.text));
  for (const double bound : {p.lo, p.hi})
    if (!in_range(*doc, bound))
      throw TuneError(fmt::format("--param {}: {} lies outside the key's declared range: {}{}", p.text, bound,
                                  range_text(*doc), doc->note));
  return start;
}

// --- the search space ----------------------------------------------------------

/// A point of the unit cube [0, 1]^d as the parameter texts the trial runs with.
std::vector<std::string> values_of(const std::vector<TuneParam>& params, const std::vector<double>& u) {
  std::vector<std::string> out;
  for (std::size_t i = 0; i < params.size(); ++i) {
    const TuneParam& p = params[i];
    const double t = std::clamp(u[i], 0.0, 1.0);
    if (p.scale == TuneParam::Scale::Integer) {
      out.push_back(fmt::format("{}", std::llround(p.lo + t * (p.hi - p.lo))));
      continue;
    }
    double v = p.scale == TuneParam::Scale::Log ? std::exp(std::log(p.lo) + t * (std::log(p.hi) - std::log(p.lo)))
                                                : p.lo + t * (p.hi - p.lo);
    v = std::clamp(v, p.lo, p.hi);
    // Six significant digits: what a --set list shows, and what the batch runs.
    out.push_back(fmt::format("{:.6g}", v));
  }
  return out;
}

double unit_of(const TuneParam& p, double v) {
  if (p.scale == TuneParam::Scale::Log) return (std::log(v) - std::log(p.lo)) / (std::log(p.hi) - std::log(p.lo));
  return (v - p.lo) / (p.hi - p.lo);
}

/// pagmo minimises; an undefined objective ranks below every defined one.
double pagmo_fitness(const std::optional<double>& objective) { return objective ? -*objective : 1e300; }

// --- the evaluation store --------------------------------------------------------

ordered_json store_fingerprint(const TuneSpec& spec) {
  ordered_json j;
  j["scenario_hash"] = fmt::format("fnv1a64:{:016x}", fnv1a(spec.scenario_text));
  j["method"] = spec.method;
  ordered_json overrides = ordered_json::array();
  for (const ScenarioOverride& o : spec.overrides) overrides.push_back(to_string(o));
  j["overrides"] = std::move(overrides);
  j["columns"] = sweep_figure_names();
  j["build"] = std::string(build_fingerprint());
  return j;
}

/// One batch: its overrides (the trial's --set list), runs and seed.
struct EvalKey {
  std::vector<std::string> set;
  int runs = 0;
  std::uint64_t seed = 0;
  bool operator<(const EvalKey& o) const { return std::tie(set, runs, seed) < std::tie(o.set, o.runs, o.seed); }
  std::string file_name() const {
    std::string text = fmt::format("{}/{}", runs, seed);
    for (const std::string& s : set) text += "\n" + s;
    return fmt::format("{:016x}.json", fnv1a(text));
  }
};

ordered_json cell_json(const SweepCell& cell) {
  ordered_json f;
  for (const SweepFigure& x : cell.figures) {
    if (!x.value) f[x.name] = nullptr;
    else if (x.integer) f[x.name] = static_cast<long long>(std::llround(*x.value));
    else f[x.name] = *x.value;
  }
  return f;
}

SweepCell cell_from_json(const nlohmann::json& f) {
  // The columns are those of this build (the fingerprint says so): the same
  // names and integer flags as summarise_cell of an empty batch.
  SweepCell cell = summarise_cell(McSummary{}, 0, {});
  for (SweepFigure& x : cell.figures) {
    const auto it = f.find(x.name);
    if (it == f.end() || it->is_null()) x.value.reset();
    else x.value = it->get<double>();
  }
  return cell;
}

class EvalStore {
 public:
  EvalStore(const TuneSpec& spec, const TuneOptions& options)
      : dir_(fs::path(options.out_dir) / "evals"), fingerprint_(store_fingerprint(spec)) {
    std::error_code ec;
    if (!fs::is_directory(dir_, ec)) return;
    std::vector<fs::path> foreign;
    for (const auto& e : fs::directory_iterator(dir_)) {
      if (e.path().extension() != ".json") continue;
      std::ifstream in(e.path(), std::ios::binary);
      std::stringstream text;
      text << in.rdbuf();
      nlohmann::json j = nlohmann::json::parse(text.str(), nullptr, false);
      if (j.is_discarded() || !j.contains("fingerprint") || !j.contains("figures")) {
        if (options.notice) options.notice(fmt::format("ignored {}: not an evaluation file", e.path().string()));
        continue;
      }
      if (j["fingerprint"] != nlohmann::json(fingerprint_)) {
        foreign.push_back(e.path());
        continue;
      }
      EvalKey key{j["set"].get<std::vector<std::string>>(), j["runs"].get<int>(), j["seed"].get<std::uint64_t>()};
      cells_[key] = cell_from_json(j["figures"]);
    }
    if (!foreign.empty()) {
      if (!options.force)
        throw TuneError(fmt::format(
            "{} holds {} evaluation(s) of another tune (another scenario, method, --set or flocksim build); "
            "use another --out, or --force to discard them",
            dir_.string(), foreign.size()));
      for (const fs::path& f : foreign) fs::remove(f);
      if (options.notice) options.notice(fmt::format("removed {} evaluation(s) of another tune from {}", foreign.size(), dir_.string()));
    }
  }

  const SweepCell* find(const EvalKey& key) const {
    const auto it = cells_.find(key);
    return it == cells_.end() ? nullptr : &it->second;
  }

  const SweepCell& put(const EvalKey& key, const McSummary& mc) {
    fs::create_directories(dir_);
    SweepCell cell = summarise_cell(mc, 0, key.set);
    ordered_json j;
    j["fingerprint"] = fingerprint_;
    j["set"] = key.set;
    j["runs"] = key.runs;
    j["seed"] = key.seed;
    j["figures"] = cell_json(cell);
    write_file_atomic((dir_ / key.file_name()).string(), j.dump(1) + "\n");
    ++written_;
    // Test hook (tests/test_tune.cpp): dies as a killed job would, after n batches.
    if (const char* n = std::getenv("FLOCKSIM_TUNE_TEST_DIE_AFTER"); n && *n && written_ >= std::atol(n))
      std::raise(SIGKILL);
    return cells_[key] = std::move(cell);
  }
  int written() const { return written_; }

 private:
  fs::path dir_;
  ordered_json fingerprint_;
  std::map<EvalKey, SweepCell> cells_;
  int written_ = 0;
};

// --- outputs -------------------------------------------------------------------

std::string csv_field(const std::string& text) {
  if (text.find_first_of(",\"\r\n") == std::string::npos) return text;
  std::string out = "\"";
  for (char c : text) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

std::string number_text(const std::optional<double>& v, bool integer = false) {
  if (!v) return "";
  return integer ? fmt::format("{}", std::llround(*v)) : fmt::format("{}", *v);
}

std::string trials_csv(const TuneSpec& spec, const std::vector<TuneTrial>& trials) {
  std::vector<std::string> header = {"trial", "generation"};
  for (const TuneParam& p : spec.params) header.push_back(csv_field(p.key_path));
  header.push_back("objective");
  header.push_back("best_so_far");
  for (const std::string& n : sweep_figure_names()) header.push_back(n);
  std::string out = fmt::format("{}\n", fmt::join(header, ","));
  std::optional<double> best;
  for (const TuneTrial& t : trials) {
    if (t.objective && (!best || *t.objective > *best)) best = t.objective;
    std::vector<std::string> row = {std::to_string(t.index), std::to_string(t.generation)};
    for (const std::string& v : t.values) row.push_back(csv_field(v));
    row.push_back(number_text(t.objective));
    row.push_back(number_text(best));
    for (const SweepFigure& f : t.cell.figures) row.push_back(number_text(f.value, f.integer));
    out += fmt::format("{}\n", fmt::join(row, ","));
  }
  return out;
}

std::map<std::string, double> variables_of(const SweepCell& cell, double horizon_s, double max_speed,
                                           double body_radius) {
  std::map<std::string, double> v;
  for (const SweepFigure& f : cell.figures)
    if (f.value) v[f.name] = *f.value;
  v["horizon_s"] = horizon_s;
  v["max_speed"] = max_speed;
  v["body_radius"] = body_radius;
  return v;
}

ordered_json figures_summary(const SweepCell& cell) {
  ordered_json j;
  for (const char* name : {"success_rate", "ttg_mean", "robot_contacts_mean", "runs_with_contact", "collisions_total",
                           "clearance_min", "interrobot_min", "swarm_order_mean_mean", "swarm_union_mean_mean"}) {
    for (const SweepFigure& f : cell.figures)
      if (f.name == name) {
        if (!f.value) j[name] = nullptr;
        else if (f.integer) j[name] = static_cast<long long>(std::llround(*f.value));
        else j[name] = *f.value;
      }
  }
  return j;
}

ordered_json nullable(const std::optional<double>& v) { return v ? ordered_json(*v) : ordered_json(nullptr); }

/// YAML flow text of a value the loader reads back as the same: numbers as they are, others quoted when needed.
std::string yaml_value(const std::string& v) {
  const bool plain = !v.empty() && v.find_first_of(":{}[],#&*!|>'\"%@`") == std::string::npos && v.front() != ' ' &&
                     v.back() != ' ';
  return plain ? v : nlohmann::json(v).dump();
}

}  // namespace

TuneResult run_tune(const TuneSpec& spec, const TuneOptions& options) {
  if (spec.params.empty()) throw TuneError("tune needs at least one --param KEY=LO:HI");
  for (std::size_t i = 0; i < spec.params.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      if (spec.params[i].key_path == spec.params[j].key_path)
        throw TuneError(fmt::format("--param {}: the key is tuned twice", spec.params[i].key_path));
  if (spec.budget < 1) throw TuneError("--budget must be at least 1");
  if (spec.runs < 1) throw TuneError("--runs must be at least 1");
  // The optimiser's module before any batch runs: a broken install fails at once.
  load_cmaes_module();

  // The base scenario: the world with the method on it and --set, checked before anything runs.
  const Scenario base = tune_scenario(spec.scenario_text, spec.scenario_path, spec.method, spec.overrides);
  TuneResult result;
  result.scenario_name = base.model.name;
  result.method = base.model.controller;
  const std::size_t dim = spec.params.size();

  // The start point: the scenario's own values (an engine key's is the middle of its range).
  std::vector<double> start_u(dim, 0.5);
  for (std::size_t i = 0; i < dim; ++i) {
    const TuneParam& p = spec.params[i];
    const std::optional<double> start = check_key(p, base);
    if (!start) continue;
    // A start outside the range is moved to its nearest bound (said so): the
    // optimiser searches the box only, and trial 0 must be a point of it.
    if ((*start < p.lo || *start > p.hi) && options.notice)
      options.notice(fmt::format("--param {}: the scenario's value {} lies outside {}:{}; the start point takes {}",
                                 p.text, *start, p.lo, p.hi, *start < p.lo ? p.lo : p.hi));
    start_u[i] = std::clamp(unit_of(p, std::clamp(*start, p.lo, p.hi)), 0.0, 1.0);
  }
  // Every point's scenario must load (a range inside the declared one may still
  // break a cross-field check): the corners are tried before anything runs.
  const auto trial_overrides = [&](const std::vector<std::string>& values) {
    std::vector<ScenarioOverride> o = spec.overrides;
    for (std::size_t i = 0; i < dim; ++i) o.push_back({spec.params[i].key_path, values[i]});
    return o;
  };
  for (const double corner : {0.0, 1.0})
    (void)tune_scenario(spec.scenario_text, spec.scenario_path, spec.method,
                        trial_overrides(values_of(spec.params, std::vector<double>(dim, corner))));
  result.start_values = values_of(spec.params, start_u);

  const bool has_goal = base.model.mission.goal.has_value();
  result.objective = spec.objective == "default" ? default_objective(has_goal) : spec.objective;
  const Objective objective(result.objective, tune_variables());
  const double horizon_s = base.model.dt * base.model.max_steps;
  const double max_speed = base.model.robots.empty() ? 1.0 : base.model.robots.front().max_speed;
  // The largest: the margins it sets are then never short of any robot's body.
  double body_radius = 0.0;
  for (const auto& r : base.model.robots) body_radius = std::max(body_radius, r.body_radius);
  const auto score = [&](const SweepCell& cell) -> std::optional<double> {
    const double v = objective.evaluate(variables_of(cell, horizon_s, max_speed, body_radius));
    return std::isfinite(v) ? std::optional<double>(v) : std::nullopt;
  };

  const fs::path out(options.out_dir);
  fs::create_directories(out);
  EvalStore store(spec, options);

  // Evaluates `points` as trials of `generation` (one batch for those not known yet).
  auto oracle = std::make_shared<CmaesOracle>();
  std::size_t best = 0;
  const auto ask = [&](const std::vector<std::vector<double>>& points, int generation) {
    std::vector<std::vector<std::string>> values;
    std::vector<EvalKey> missing;
    for (const auto& u : points) {
      values.push_back(values_of(spec.params, u));
      const EvalKey key{values.back(), spec.runs, spec.seed};
      if (!store.find(key) && std::find_if(missing.begin(), missing.end(), [&](const EvalKey& k) {
                                 return !(k < key) && !(key < k);
                               }) == missing.end())
        missing.push_back(key);
    }
    if (!missing.empty()) {
      std::vector<std::vector<ScenarioOverride>> cells;
      for (const EvalKey& k : missing) cells.push_back(trial_overrides(k.set));
      options.evaluate(cells, spec.runs, spec.seed, [&](std::size_t i, McSummary&& mc) { store.put(missing[i], mc); });
    }
    for (std::size_t i = 0; i < points.size(); ++i) {
      const EvalKey key{values[i], spec.runs, spec.seed};
      const SweepCell* cell = store.find(key);
      if (!cell) throw std::logic_error("tune: a batch of the generation was not computed");
      TuneTrial t;
      t.index = static_cast<int>(result.trials.size());
      t.generation = generation;
      t.values = values[i];
      t.cell = *cell;
      t.objective = score(*cell);
      oracle->known[points[i]] = pagmo_fitness(t.objective);
      result.trials.push_back(std::move(t));
      const TuneTrial& added = result.trials.back();
      const TuneTrial& b = result.trials[best];
      if (added.objective && (!b.objective || *added.objective > *b.objective)) best = result.trials.size() - 1;
      const bool from_store = std::find_if(missing.begin(), missing.end(), [&](const EvalKey& k) {
                                return !(k < key) && !(key < k);
                              }) == missing.end();
      if (options.progress) options.progress(result.trials.back(), result.trials[best], from_store);
    }
    result.best = best;
    write_file_atomic((out / "trials.csv").string(), trials_csv(spec, result.trials));
  };

  // The initial population: the start point, then random points of the box.
  const std::size_t lambda = spec.population > 0
                                 ? static_cast<std::size_t>(spec.population)
                                 : std::max<std::size_t>(5, 4 + static_cast<std::size_t>(3 * std::log(double(dim))));
  if (lambda < 5) throw TuneError("--population must be at least 5 (pagmo's CMA-ES)");
  std::mt19937_64 rng(derive_seed(spec.seed, kStreamTuneStart));
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  std::vector<std::vector<double>> initial = {start_u};
  while (initial.size() < lambda) {
    std::vector<double> u(dim);
    for (double& x : u) x = uniform(rng);
    initial.push_back(std::move(u));
  }
  const std::size_t budget = static_cast<std::size_t>(spec.budget);
  if (initial.size() > budget) initial.resize(budget);
  ask(initial, 0);

  if (result.trials.size() < budget && initial.size() == lambda) {
    const std::unique_ptr<CmaesSearch> search =
        make_cmaes_search(*oracle, dim, initial, static_cast<unsigned>(derive_seed(spec.seed, kStreamTuneCmaes)),
                          static_cast<unsigned>(derive_seed(spec.seed, kStreamTuneCmaes) >> 32));
    for (int generation = 1; result.trials.size() < budget; ++generation) {
      oracle->asked.clear();
      std::vector<std::vector<double>> points = search->probe();
      if (points.empty()) break;  // nothing more to ask (cannot happen without a tolerance stop)
      const bool last = result.trials.size() + points.size() >= budget;
      points.resize(std::min(points.size(), budget - result.trials.size()));
      ask(points, generation);
      if (last) break;
      oracle->asked.clear();
      search->advance();
    }
  }
  result.best = best;
  result.evaluated = store.written();

  // The held-out check: the start and the best on seeds the tune never saw.
  if (spec.holdout > 0) {
    TuneHoldout h;
    h.runs = spec.holdout;
    h.seed = derive_seed(spec.seed, kStreamTuneHoldout);
    const TuneTrial& b = result.trials[result.best];
    std::vector<EvalKey> keys = {{result.trials.front().values, h.runs, h.seed}, {b.values, h.runs, h.seed}};
    std::vector<EvalKey> missing;
    for (const EvalKey& k : keys)
      if (!store.find(k) && (missing.empty() || missing.front() < k || k < missing.front())) missing.push_back(k);
    if (!missing.empty()) {
      std::vector<std::vector<ScenarioOverride>> cells;
      for (const EvalKey& k : missing) cells.push_back(trial_overrides(k.set));
      options.evaluate(cells, h.runs, h.seed, [&](std::size_t i, McSummary&& mc) { store.put(missing[i], mc); });
    }
    h.start = *store.find(keys[0]);
    h.best = *store.find(keys[1]);
    h.start_objective = score(h.start);
    h.best_objective = score(h.best);
    result.holdout = h;
    result.evaluated = store.written();
  }

  // The outputs: a ready compare: entry, the --set list and tune.json.
  const TuneTrial& b = result.trials[result.best];
  // A --set of a tuned key only gave the start point: the tuned value replaces it.
  const auto tuned = [&](const std::string& key) {
    return std::any_of(spec.params.begin(), spec.params.end(), [&](const TuneParam& p) { return p.key_path == key; });
  };
  std::vector<std::string> set;
  for (const ScenarioOverride& o : spec.overrides)
    if (!tuned(o.key_path)) set.push_back(to_string(o));
  for (std::size_t i = 0; i < dim; ++i) set.push_back(spec.params[i].key_path + "=" + b.values[i]);
  std::string set_text;
  for (const std::string& s : set) set_text += fmt::format("--set {} ", s);
  if (!set_text.empty()) set_text.pop_back();
  write_file_atomic((out / "best_set.txt").string(), set_text + "\n");

  // The method's compare: entry of the world file, with the tuned keys in it
  // (the file's entries apply before --set, so a tuned key replaces its own).
  std::vector<std::pair<std::string, std::string>> entry;
  if (!spec.method.empty()) {
    try {
      const YAML::Node root = YAML::Load(spec.scenario_text);
      if (root["compare"] && root["compare"][spec.method] && root["compare"][spec.method].IsMap())
        for (const auto& kv : root["compare"][spec.method]) {
          YAML::Emitter e;
          e << YAML::Flow << kv.second;
          entry.emplace_back(kv.first.as<std::string>(), e.c_str());
        }
    } catch (const YAML::Exception&) {
      // The scenario loaded above; a file yaml-cpp reads there reads here too.
    }
  }
  const auto put_entry = [&](const std::string& key, const std::string& value) {
    for (auto& kv : entry)
      if (kv.first == key) return void(kv.second = value);
    entry.emplace_back(key, value);
  };
  // The method's own --set keys belong in its entry; keys that change the world
  // itself (its horizon, geometry, goal, robots) do not: an entry is applied to
  // the world as written, so they are named in a comment instead.
  std::vector<std::string> world_keys;
  for (const ScenarioOverride& o : spec.overrides) {
    if (tuned(o.key_path)) continue;
    const std::string first = o.key_path.substr(0, o.key_path.find_first_of(".["));
    if (first == "time" || first == "world" || first == "mission" || first == "seed" ||
        o.key_path.starts_with("swarm.count") || o.key_path.starts_with("swarm.deployment"))
      world_keys.push_back(to_string(o));
    else
      put_entry(o.key_path, o.value);
  }
  for (std::size_t i = 0; i < dim; ++i) put_entry(spec.params[i].key_path, yaml_value(b.values[i]));
  std::string entry_text;
  for (const auto& [k, v] : entry) entry_text += fmt::format("{}{}: {}", entry_text.empty() ? "" : ", ", k, v);

  std::string yaml = "# Written by flocksim tune (docs/tune.md): the best of " + std::to_string(result.trials.size()) +
                     " trials.\n";
  if (!options.command.empty()) yaml += "# " + options.command + "\n";
  yaml += fmt::format("# objective ({} runs per trial, seed {}): {}\n", spec.runs, spec.seed, result.objective);
  yaml += fmt::format("# best: trial {}, objective {} (start: {})\n", b.index, number_text(b.objective),
                      number_text(result.trials.front().objective));
  if (result.holdout)
    yaml += fmt::format("# held out ({} runs, seed {}): best {}, start {}\n", result.holdout->runs,
                        result.holdout->seed, number_text(result.holdout->best_objective),
                        number_text(result.holdout->start_objective));
  if (!world_keys.empty())
    yaml += fmt::format("# tuned on the world changed by --set {} (not part of the entry)\n", fmt::join(world_keys, " --set "));
  yaml += "compare:\n  " + result.method + ": {" + entry_text + "}\n";
  yaml += "set:\n";
  for (const std::string& s : set) yaml += "  - " + yaml_value(s) + "\n";
  write_file_atomic((out / "best.yaml").string(), yaml);

  ordered_json j;
  j["kind"] = "tune";
  j["scenario"] = result.scenario_name;
  j["scenario_file"] = spec.scenario_path;
  j["method"] = result.method;
  j["placed_on_world"] = !spec.method.empty();
  j["command"] = options.command;
  j["optimiser"] = {{"library", "pagmo2"}, {"algorithm", "cmaes"}, {"population", lambda}, {"sigma0", 0.3}};
  ordered_json params = ordered_json::array();
  for (std::size_t i = 0; i < dim; ++i) {
    const TuneParam& p = spec.params[i];
    params.push_back({{"key", p.key_path},
                      {"lo", p.lo},
                      {"hi", p.hi},
                      {"scale", p.scale == TuneParam::Scale::Log ? "log" : p.scale == TuneParam::Scale::Integer ? "int" : "linear"},
                      {"start", result.start_values[i]},
                      {"best", b.values[i]}});
  }
  j["params"] = std::move(params);
  j["objective"] = result.objective;
  j["budget"] = spec.budget;
  j["runs"] = spec.runs;
  j["seed"] = spec.seed;
  j["trials"] = result.trials.size();
  j["best"] = {{"trial", b.index}, {"objective", nullable(b.objective)}, {"figures", figures_summary(b.cell)}};
  j["start"] = {{"trial", 0},
                {"objective", nullable(result.trials.front().objective)},
                {"figures", figures_summary(result.trials.front().cell)}};
  if (result.holdout) {
    const TuneHoldout& h = *result.holdout;
    j["holdout"] = {{"runs", h.runs},
                    {"seed", h.seed},
                    {"best", {{"objective", nullable(h.best_objective)}, {"figures", figures_summary(h.best)}}},
                    {"start", {{"objective", nullable(h.start_objective)}, {"figures", figures_summary(h.start)}}}};
  }
  j["compare_entry"] = {{result.method, entry_text}};
  j["set"] = set;
  write_file_atomic((out / "tune.json").string(), j.dump(2) + "\n");
  return result;
}

}  // namespace flocksim
