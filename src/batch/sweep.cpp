// Parameter sweeps. A sweep directory holds one file per finished cell, each
// written atomically and stamped with the sweep's fingerprint; a restart reads
// the cells that are there and runs only the others, so an interrupted sweep
// loses at most the cell it was computing, and cells of a different sweep are
// never mixed in.
#include "flocksim/sweep.hpp"

#include "flocksim/registry.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "flocksim/build.hpp"
#include "flocksim/output.hpp"

namespace flocksim {

namespace fs = std::filesystem;
using nlohmann::ordered_json;

namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front()))) s.remove_prefix(1);
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.remove_suffix(1);
  return s;
}

/// True when `key_path` is `prefix` or lies below it ("a.b" covers "a.b.c" and "a.b[0]", not "a.bc").
bool within(std::string_view prefix, std::string_view key_path) {
  if (!key_path.starts_with(prefix)) return false;
  return key_path.size() == prefix.size() || key_path[prefix.size()] == '.' || key_path[prefix.size()] == '[';
}

/// FNV-1a, 64 bits: a stable content hash (the same on every machine and run),
/// enough to tell two scenario files or two cells apart; not a security measure.
std::uint64_t fnv1a(std::string_view text) {
  std::uint64_t h = 14695981039346656037ULL;
  for (unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ULL;
  }
  return h;
}

/// 64 → 32 bits, keeping the high half's variation (FNV's low bits differ little between similar texts).
std::uint32_t fold32(std::uint64_t h) { return static_cast<std::uint32_t>(h ^ (h >> 32)); }

ordered_json number_or_null(const SweepFigure& f) {
  if (!f.value) return nullptr;
  if (f.integer) return static_cast<long long>(std::llround(*f.value));
  return *f.value;
}

ordered_json cell_json(const std::vector<SweepParam>& params, const SweepCell& cell) {
  ordered_json j;
  j["index"] = cell.index;
  ordered_json values = ordered_json::object();
  for (std::size_t p = 0; p < params.size() && p < cell.values.size(); ++p) values[params[p].key_path] = cell.values[p];
  j["params"] = std::move(values);
  for (const SweepFigure& f : cell.figures) j[f.name] = number_or_null(f);
  j["wall_time_s"] = cell.wall_time_s;
  return j;
}

/// The cell in `j` (as cell_json writes it), or nullopt if `j` is not one.
std::optional<SweepCell> cell_from_json(const ordered_json& j, const std::vector<SweepParam>& params) {
  if (!j.is_object() || !j.contains("index") || !j.contains("params") || !j.contains("wall_time_s")) return std::nullopt;
  if (!j["index"].is_number_unsigned() || !j["params"].is_object() || !j["wall_time_s"].is_number())
    return std::nullopt;
  SweepCell cell;
  cell.index = j["index"].get<std::size_t>();
  cell.wall_time_s = j["wall_time_s"].get<double>();
  for (const SweepParam& p : params) {
    const auto it = j["params"].find(p.key_path);
    if (it == j["params"].end() || !it->is_string()) return std::nullopt;
    cell.values.push_back(it->get<std::string>());
  }
  for (const auto& [name, value] : j.items()) {
    if (name == "index" || name == "params" || name == "wall_time_s") continue;
    SweepFigure f{name, std::nullopt, false};
    if (value.is_number()) {
      f.value = value.get<double>();
      f.integer = value.is_number_integer();
    } else if (!value.is_null()) {
      return std::nullopt;
    }
    cell.figures.push_back(std::move(f));
  }
  std::vector<std::string> names;
  for (const SweepFigure& f : cell.figures) names.push_back(f.name);
  if (names != sweep_figure_names()) return std::nullopt;
  return cell;
}

ordered_json fingerprint_json(const SweepSpec& spec) {
  ordered_json j;
  j["scenario_hash"] = fmt::format("fnv1a64:{:016x}", fnv1a(spec.scenario_text));
  ordered_json overrides = ordered_json::array();
  for (const ScenarioOverride& o : spec.overrides) overrides.push_back(to_string(o));
  j["overrides"] = std::move(overrides);
  ordered_json params = ordered_json::array();
  for (const SweepParam& p : spec.params) params.push_back({{"key", p.key_path}, {"values", p.values}});
  j["params"] = std::move(params);
  j["runs"] = spec.runs;
  j["seed"] = spec.seed;
  // A flocksim that writes other columns, or computes them with other code,
  // must not resume this sweep's cells.
  j["columns"] = sweep_figure_names();
  j["build"] = std::string(build_fingerprint());
  return j;
}

/// A CSV field, quoted when it holds a separator, a quote or a line break.
std::string csv_field(const std::string& text) {
  if (text.find_first_of(",\"\r\n") == std::string::npos) return text;
  std::string out = "\"";
  for (char c : text) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

std::string csv_number(const SweepFigure& f) {
  if (!f.value) return "";
  if (f.integer) return fmt::format("{}", std::llround(*f.value));
  return fmt::format("{}", *f.value);  // shortest text that reads back as the same double
}

std::string read_file(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  if (!in && !in.eof()) throw std::runtime_error("cannot read " + path.string());
  return text.str();
}

std::string describe_cell(const SweepSpec& spec, std::size_t index) {
  const std::vector<std::string> values = sweep_cell_values(spec.params, index);
  std::string out;
  for (std::size_t p = 0; p < values.size(); ++p)
    out += (p ? ", " : "") + spec.params[p].key_path + "=" + values[p];
  return out;
}

void check_spec(const SweepSpec& spec) {
  if (spec.runs < 1) throw SweepError(fmt::format("--runs must be >= 1 (got {})", spec.runs));
  if (spec.params.empty()) throw SweepError("a sweep needs at least one --param KEY=V1,V2,...");
  std::set<std::string> keys;
  for (const SweepParam& p : spec.params) {
    if (p.values.empty()) throw SweepError(fmt::format("--param {}: no values", p.key_path));
    if (!keys.insert(p.key_path).second) throw SweepError(fmt::format("--param {} is given twice", p.key_path));
  }
  for (const ScenarioOverride& o : spec.overrides)
    if (keys.count(o.key_path))
      throw SweepError(fmt::format("{} is both --set and --param: give it once (a --param with one value fixes it)",
                                   o.key_path));
}

}  // namespace

SweepParam parse_sweep_param(std::string_view text) {
  const std::size_t eq = text.find('=');
  if (eq == std::string_view::npos)
    throw std::invalid_argument(fmt::format("--param '{}': expected KEY=V1,V2,... (no '=')", text));
  SweepParam param{std::string(trim(text.substr(0, eq))), {}};
  if (param.key_path.empty())
    throw std::invalid_argument(fmt::format("--param '{}': expected KEY=V1,V2,... (the KEY is empty)", text));
  std::string_view rest = text.substr(eq + 1);
  while (true) {
    const std::size_t comma = rest.find(',');
    const std::string value(trim(rest.substr(0, comma)));
    if (value.empty())
      throw std::invalid_argument(fmt::format("--param '{}': empty value (values are separated by commas)", text));
    if (std::find(param.values.begin(), param.values.end(), value) != param.values.end())
      throw std::invalid_argument(fmt::format("--param '{}': the value '{}' is given twice", text, value));
    param.values.push_back(value);
    if (comma == std::string_view::npos) break;
    rest.remove_prefix(comma + 1);
  }
  return param;
}

std::size_t sweep_cell_count(const std::vector<SweepParam>& params) {
  std::size_t cells = 1;
  for (const SweepParam& p : params) {
    if (p.values.empty()) return 0;
    if (cells > kMaxSweepCells / p.values.size())
      throw SweepError(fmt::format("the sweep has more than {} cells", kMaxSweepCells));
    cells *= p.values.size();
  }
  return cells;
}

std::vector<std::string> sweep_cell_values(const std::vector<SweepParam>& params, std::size_t index) {
  // Mixed radix with the last parameter as the fastest digit.
  std::vector<std::string> values(params.size());
  for (std::size_t p = params.size(); p-- > 0;) {
    const std::size_t n = params[p].values.size();
    values[p] = params[p].values.at(index % n);
    index /= n;
  }
  return values;
}

std::vector<ScenarioOverride> sweep_cell_overrides(const SweepSpec& spec, std::size_t index) {
  std::vector<ScenarioOverride> overrides = spec.overrides;
  const std::vector<std::string> values = sweep_cell_values(spec.params, index);
  for (std::size_t p = 0; p < values.size(); ++p) overrides.push_back({spec.params[p].key_path, values[p]});
  return overrides;
}

const SweepFigure& SweepCell::figure(std::string_view name) const {
  for (const SweepFigure& f : figures)
    if (f.name == name) return f;
  throw std::out_of_range(fmt::format("sweep cell has no figure '{}'", name));
}

SweepCell summarise_cell(const McSummary& mc, std::size_t index, std::vector<std::string> values) {
  SweepCell cell;
  cell.index = index;
  cell.values = std::move(values);
  cell.wall_time_s = mc.wall_total;

  long long collisions = 0;
  int with_contact = 0, with_robot_contact = 0, leader_lost = 0, stalled = 0, diverged = 0, connected = 0;
  std::optional<double> interrobot_min;  // m, over the runs where it is finite
  double contacts = 0.0, spread = 0.0;
  for (const RunSummary& r : mc.per_run) {
    collisions += r.collisions;
    leader_lost += r.end_reason == "leader_lost";
    stalled += r.end_reason == "stalled";
    diverged += r.end_reason == "diverged";
    connected += r.followers_connected_final;
    spread += r.follower_spread_final;
    contacts += r.robot_contacts;
    if (r.collisions > 0 || r.robot_contacts > 0) ++with_contact;
    with_robot_contact += r.robot_contacts > 0;
    if (std::isfinite(r.min_interrobot))
      interrobot_min = std::min(interrobot_min.value_or(r.min_interrobot), r.min_interrobot);
  }
  const auto mean = [](double sum, std::size_t n) { return n ? std::optional<double>(sum / n) : std::nullopt; };
  const std::size_t n = mc.per_run.size();
  const auto [ci_low, ci_high] = wilson_interval(mc.successes, mc.runs);

  // The columns of sweep.csv, in order. A figure that is not finite (clearance
  // with no obstacle) or not defined (time to goal with no success) is empty.
  const auto add = [&](std::string name, std::optional<double> value, bool integer = false) {
    if (value && !std::isfinite(*value)) value.reset();
    cell.figures.push_back(SweepFigure{std::move(name), value, integer});
  };
  add("runs", mc.runs, true);
  add("successes", mc.successes, true);
  add("success_rate", mc.success_rate);
  add("success_ci95_low", ci_low);
  add("success_ci95_high", ci_high);
  add("ttg_mean", mc.ttg_mean);
  add("ttg_median", mc.ttg_median);
  add("ttg_p95", mc.ttg_p95);
  add("clearance_min", mc.clearance_min);
  add("clearance_mean", mc.clearance_mean);
  add("collisions_total", static_cast<double>(collisions), true);
  add("robot_contacts_mean", mean(contacts, n));
  add("runs_with_contact", with_contact, true);
  // Robot–robot contacts alone, for both methods (Method B's success ignores them).
  add("runs_with_robot_contact", with_robot_contact, true);
  add("interrobot_min", interrobot_min);
  // Faults: what is left to judge when the leader is lost.
  add("leader_lost_runs", leader_lost, true);
  add("stalled_runs", stalled, true);  // no progress for mission.stall_timeout
  add("diverged_runs", diverged, true);  // stopped by the engine's guard (end_reason diverged)
  add("followers_connected_runs", connected, true);
  add("follower_spread_mean", mean(spread, n));
  // Every registered method figure with a batch column (FigureInfo::batch), in
  // registry order: the mean over the cell's runs, empty where the method has none.
  // A column several methods share (the same figure name) appears once.
  std::vector<std::string> added;
  const auto add_batch = [&](const std::vector<FigureInfo>& figures) {
    for (const FigureInfo& f : figures) {
      if (f.batch.empty() || f.series) continue;
      if (std::find(added.begin(), added.end(), f.batch) != added.end()) continue;
      added.push_back(f.batch);
      const McSummary::FigureStats* stats = mc.figure(f.name);
      add(f.batch, stats && stats->runs > 0 ? std::optional<double>(stats->mean) : std::nullopt);
    }
  };
  for (const MethodInfo& m : method_registry()) add_batch(m.figures);
  for (const MetricInfo& m : metric_registry()) add_batch(m.figures);
  return cell;
}

std::vector<std::string> sweep_figure_names() {
  std::vector<std::string> names;
  for (const SweepFigure& f : summarise_cell(McSummary{}, 0, {}).figures) names.push_back(f.name);
  return names;
}

std::string sweep_csv(const std::vector<SweepParam>& params, const std::vector<SweepCell>& cells) {
  std::string out;
  std::vector<std::string> header;
  for (const SweepParam& p : params) header.push_back(csv_field(p.key_path));
  for (const std::string& name : sweep_figure_names()) header.push_back(name);
  header.push_back("wall_time_s");  // last, so a comparison can drop it: the one column timing changes
  out += fmt::format("{}\n", fmt::join(header, ","));
  for (const SweepCell& cell : cells) {
    std::vector<std::string> row;
    for (const std::string& v : cell.values) row.push_back(csv_field(v));
    for (const SweepFigure& f : cell.figures) row.push_back(csv_number(f));
    row.push_back(fmt::format("{}", cell.wall_time_s));
    out += fmt::format("{}\n", fmt::join(row, ","));
  }
  return out;
}

std::string sweep_json(const SweepSpec& spec, const std::string& scenario_name, const std::vector<SweepCell>& cells) {
  ordered_json j;
  j["scenario"] = scenario_name;
  j["scenario_file"] = spec.scenario_path;
  j["runs"] = spec.runs;
  j["seed"] = spec.seed;
  j["fingerprint"] = fingerprint_json(spec);
  std::vector<std::string> columns;
  for (const SweepParam& p : spec.params) columns.push_back(p.key_path);
  for (const std::string& name : sweep_figure_names()) columns.push_back(name);
  columns.push_back("wall_time_s");
  j["columns"] = columns;
  ordered_json rows = ordered_json::array();
  for (const SweepCell& cell : cells) rows.push_back(cell_json(spec.params, cell));
  j["cells"] = std::move(rows);
  return j.dump(2) + "\n";
}

std::string sweep_fingerprint(const SweepSpec& spec) { return fingerprint_json(spec).dump(); }

std::string sweep_cell_file_name(const SweepSpec& spec, std::size_t index) {
  std::string assignment;
  const std::vector<std::string> values = sweep_cell_values(spec.params, index);
  for (std::size_t p = 0; p < values.size(); ++p) assignment += spec.params[p].key_path + "=" + values[p] + "\n";
  return fmt::format("{:04}-{:08x}.json", index, fold32(fnv1a(assignment)));
}

std::string sweep_cell_file_text(const SweepSpec& spec, const SweepCell& cell) {
  ordered_json j;
  j["fingerprint"] = fingerprint_json(spec);
  j["cell"] = cell_json(spec.params, cell);
  return j.dump(2) + "\n";
}

SweepPlan plan_sweep(const SweepSpec& spec, const SweepOptions& options) {
  check_spec(spec);
  const std::size_t total = sweep_cell_count(spec.params);
  const auto notice = [&](const std::string& message) {
    if (options.notice) options.notice(message);
  };
  // --- 1. every cell's scenario, before anything runs ------------------------
  // The base first, so a problem of the file itself is reported once and
  // without a cell; then each cell, each distinct problem once, with the first
  // cell that shows it.
  const Scenario base = load_scenario_text(spec.scenario_text, spec.scenario_path, spec.overrides);
  std::vector<ScenarioIssue> issues;
  std::set<std::string> seen;
  for (std::size_t i = 0; i < total; ++i) {
    try {
      const Scenario s = load_scenario_text(spec.scenario_text, spec.scenario_path, sweep_cell_overrides(spec, i));
      // A deployment that cannot be drawn fails every run: catch the systematic case now.
      draw_deployment(s, batch_run_seed(spec.seed, 0));
    } catch (const ScenarioError& e) {
      for (ScenarioIssue issue : e.issues()) {
        // A swept value is named by the option it came from.
        if (!issue.option.empty())
          for (const SweepParam& p : spec.params)
            if (within(p.key_path, issue.key_path)) issue.option = "--param";
        if (!seen.insert(issue.str()).second) continue;
        issue.message += fmt::format(" (in sweep cell {} of {}: {})", i + 1, total, describe_cell(spec, i));
        issues.push_back(std::move(issue));
      }
    }
  }
  if (!issues.empty()) throw ScenarioError(std::move(issues));

  // --- 2. the cells already in DIR -------------------------------------------
  const fs::path dir = options.out_dir;
  const fs::path cells_dir = dir / "cells";
  fs::create_directories(cells_dir);
  // Before DIR is read or anything in it removed: another sweep may be writing it.
  std::shared_ptr<DirLock> lock;
  try {
    lock = std::make_shared<DirLock>((dir / kSweepLockFile).string());
  } catch (const DirLockBusy& e) {
    throw SweepDirBusy(fmt::format(
        "{} is in use by another sweep ({}): two sweeps must not write one DIR at once. Wait for it to end, or "
        "give another --out DIR. (The lock is {} held with flock(2), which the system releases when that process "
        "ends, however it ends: nothing needs cleaning up after a crash.)",
        dir.string(), e.holder.empty() ? "its process did not say which" : e.holder,
        (dir / kSweepLockFile).string()));
  }
  if (!lock->supported())
    notice(fmt::format("cannot lock {} ({}): this file system has no flock(2), so another sweep writing the same "
                       "DIR would not be refused",
                       (dir / kSweepLockFile).string(), lock->unsupported_reason()));
  const ordered_json fingerprint = fingerprint_json(spec);
  SweepPlan plan;
  plan.lock = std::move(lock);
  plan.total = total;
  plan.scenario_name = base.model.name;
  std::vector<std::optional<SweepCell>>& done = plan.done;
  done.resize(total);
  std::vector<fs::path> foreign;
  std::set<std::string> differences;
  std::vector<fs::path> entries;
  for (const auto& entry : fs::directory_iterator(cells_dir)) entries.push_back(entry.path());
  std::sort(entries.begin(), entries.end());
  for (const fs::path& path : entries) {
    const std::string name = path.filename().string();
    // What an interrupted atomic write leaves behind; never a result.
    if (path.extension() == ".tmp") {
      fs::remove(path);
      notice(fmt::format("removed {} (left by an interrupted write)", path.string()));
      continue;
    }
    if (path.extension() != ".json") continue;
    ordered_json j;
    try {
      j = ordered_json::parse(read_file(path));
    } catch (const ordered_json::parse_error&) {
    }
    std::optional<SweepCell> cell;
    if (j.is_object() && j.contains("fingerprint") && j["fingerprint"].is_object() && j.contains("cell"))
      cell = cell_from_json(j["cell"], spec.params);
    if (!cell) {
      notice(fmt::format("ignoring {}: not a sweep cell file", path.string()));
      continue;
    }
    if (j["fingerprint"] != fingerprint) {
      foreign.push_back(path);
      for (const auto& [key, value] : fingerprint.items())
        if (!j["fingerprint"].contains(key) || j["fingerprint"][key] != value) differences.insert(key);
      continue;
    }
    if (cell->index >= total || name != sweep_cell_file_name(spec, cell->index) ||
        cell->values != sweep_cell_values(spec.params, cell->index)) {
      notice(fmt::format("ignoring {}: its name does not match its content", path.string()));
      continue;
    }
    done[cell->index] = std::move(cell);
  }
  if (!foreign.empty()) {
    std::vector<std::string> fields(differences.begin(), differences.end());
    if (!options.force)
      throw SweepError(fmt::format(
          "{} holds {} cell file{} of a different sweep (it differs in: {}; e.g. {}). Results of two sweeps are not "
          "mixed: use a fresh --out DIR, or --force to discard those cells",
          cells_dir.string(), foreign.size(), foreign.size() == 1 ? "" : "s", fmt::join(fields, ", "),
          foreign.front().string()));
    for (const fs::path& path : foreign) fs::remove(path);
    notice(fmt::format("--force: removed {} cell file{} of a different sweep from {}", foreign.size(),
                       foreign.size() == 1 ? "" : "s", cells_dir.string()));
  }
  // Leftovers of an interrupted final write go; so do the tables of a
  // discarded sweep, so that DIR never shows a sweep.csv its cells do not back.
  for (const char* name : {"sweep.csv.tmp", "sweep.json.tmp"}) fs::remove(dir / name);
  if (!foreign.empty())
    for (const char* name : {"sweep.csv", "sweep.json"}) fs::remove(dir / name);

  for (std::size_t i = 0; i < total; ++i)
    if (!done[i]) plan.pending.push_back(i);
  return plan;
}

const SweepCell& complete_sweep_cell(const SweepSpec& spec, const SweepOptions& options, SweepPlan& plan,
                                     std::size_t index, const McSummary& mc) {
  SweepCell cell = summarise_cell(mc, index, sweep_cell_values(spec.params, index));
  const fs::path file = fs::path(options.out_dir) / "cells" / sweep_cell_file_name(spec, index);
  write_file_atomic(file.string(), sweep_cell_file_text(spec, cell));
  plan.done.at(index) = std::move(cell);
  return *plan.done[index];
}

std::vector<SweepCell> finish_sweep(const SweepSpec& spec, const SweepOptions& options, const SweepPlan& plan) {
  std::vector<SweepCell> cells;
  cells.reserve(plan.total);
  for (std::size_t i = 0; i < plan.total; ++i) {
    if (!plan.done.at(i)) throw std::logic_error(fmt::format("finish_sweep: cell {} was not computed", i));
    cells.push_back(*plan.done[i]);
  }
  const fs::path dir = options.out_dir;
  write_file_atomic((dir / "sweep.csv").string(), sweep_csv(spec.params, cells));
  write_file_atomic((dir / "sweep.json").string(), sweep_json(spec, plan.scenario_name, cells));
  return cells;
}

std::vector<SweepCell> run_sweep(const SweepSpec& spec, const SweepOptions& options) {
  SweepPlan plan = plan_sweep(spec, options);
  // The missing cells, in order; each batch on the threads of this machine.
  for (std::size_t i = 0; i < plan.total; ++i) {
    const bool loaded = plan.done[i].has_value();
    if (!loaded) {
      const Scenario scenario =
          load_scenario_text(spec.scenario_text, spec.scenario_path, sweep_cell_overrides(spec, i));
      complete_sweep_cell(spec, options, plan, i, run_batch(scenario, spec.runs, spec.seed, options.threads));
    }
    if (options.progress) options.progress(i + 1, plan.total, *plan.done[i], loaded);
  }
  return finish_sweep(spec, options, plan);
}

}  // namespace flocksim
