// flocksim compare: one Monte-Carlo batch per method on the same world and
// seeds (run_batch, as `flocksim mc`), and the table of their rows.
#include "flocksim/compare.hpp"

#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "flocksim/registry.hpp"

namespace flocksim {

namespace {

using nlohmann::ordered_json;

/// Mean and sample standard deviation of the finite values (nullopt without any).
struct Moments {
  std::optional<double> mean, sd, min;
  int n = 0;
};

template <class Get>
Moments moments(const std::vector<RunSummary>& runs, Get get) {
  std::vector<double> v;
  for (const RunSummary& r : runs)
    if (const std::optional<double> x = get(r); x && std::isfinite(*x)) v.push_back(*x);
  Moments m;
  m.n = static_cast<int>(v.size());
  if (v.empty()) return m;
  double sum = 0.0;
  for (double x : v) sum += x;
  const double mean = sum / static_cast<double>(v.size());
  double ss = 0.0;
  for (double x : v) ss += (x - mean) * (x - mean);
  m.mean = mean;
  m.sd = v.size() > 1 ? std::sqrt(ss / static_cast<double>(v.size() - 1)) : 0.0;
  m.min = *std::min_element(v.begin(), v.end());
  return m;
}

/// A cell: a number, a text, or nothing (the figure does not apply).
struct Cell {
  std::optional<double> number;
  std::optional<std::string> text;
};

Cell num(std::optional<double> v) { return Cell{v && std::isfinite(*v) ? v : std::nullopt, std::nullopt}; }
Cell num(double v) { return num(std::optional<double>(v)); }
Cell txt(std::string s) { return Cell{std::nullopt, std::move(s)}; }

/// The registered figures with a batch column: the metrics' (every run has
/// them), then each method's, each column once.
std::vector<const FigureInfo*> batch_figures() {
  std::vector<const FigureInfo*> out;
  const auto add = [&](const std::vector<FigureInfo>& figures) {
    for (const FigureInfo& f : figures) {
      if (f.batch.empty() || f.series) continue;
      if (std::none_of(out.begin(), out.end(), [&](const FigureInfo* g) { return g->batch == f.batch; }))
        out.push_back(&f);
    }
  };
  for (const MetricInfo& m : metric_registry()) add(m.figures);
  for (const MethodInfo& m : method_registry()) add(m.figures);
  return out;
}

/// How the failed runs ended: "time_limit 12, collision 3", most frequent first
/// (ties by name); empty when no run failed.
std::string failure_reasons(const std::vector<RunSummary>& runs) {
  std::map<std::string, int> counts;
  for (const RunSummary& r : runs)
    if (!r.success) ++counts[r.end_reason];
  std::vector<std::pair<std::string, int>> sorted(counts.begin(), counts.end());
  std::stable_sort(sorted.begin(), sorted.end(), [](const auto& a, const auto& b) { return a.second > b.second; });
  std::string out;
  for (const auto& [reason, n] : sorted) out += fmt::format("{}{} {}", out.empty() ? "" : ", ", reason, n);
  return out;
}

/// The cells of one row, in comparison_columns() order.
std::vector<Cell> row_cells(const ComparisonRow& row) {
  std::vector<Cell> c;
  c.push_back(txt(row.method));
  c.push_back(row.reason.empty() ? Cell{} : txt(row.reason));
  const std::vector<const FigureInfo*> figures = batch_figures();
  if (!row.batch) {
    const std::size_t blanks = comparison_columns().size() - 3;
    c.insert(c.end(), blanks, Cell{});
    c.push_back(txt(row.information));
    return c;
  }
  const McSummary& mc = *row.batch;
  const std::vector<RunSummary>& runs = mc.per_run;
  c.push_back(num(mc.runs));
  c.push_back(num(mc.successes));
  c.push_back(num(mc.success_rate));
  c.push_back(num(mc.success_ci95[0]));
  c.push_back(num(mc.success_ci95[1]));
  // Time to goal over the successful runs, as mc_summary.json's ttg.
  const Moments ttg = moments(runs, [](const RunSummary& r) { return r.success ? r.time_to_goal : std::nullopt; });
  c.push_back(num(ttg.mean));
  c.push_back(num(ttg.sd));
  c.push_back(num(ttg.n));
  const Moments inter = moments(runs, [](const RunSummary& r) { return std::optional<double>(r.min_interrobot); });
  c.push_back(num(inter.min));
  c.push_back(num(inter.mean));
  c.push_back(num(inter.sd));
  const Moments contacts =
      moments(runs, [](const RunSummary& r) { return std::optional<double>(r.robot_contacts); });
  c.push_back(num(contacts.mean));
  c.push_back(num(contacts.sd));
  c.push_back(num(mc.runs_with_robot_contact));
  const Moments collisions = moments(runs, [](const RunSummary& r) { return std::optional<double>(r.collisions); });
  c.push_back(num(collisions.mean));
  c.push_back(num(collisions.sd));
  c.push_back(num(mc.runs_with_collision));
  // Runs the engine stopped (end_reason diverged): counted, never averaged into a figure silently.
  const auto diverged = mc.end_reasons.find("diverged");
  c.push_back(num(diverged == mc.end_reasons.end() ? 0 : diverged->second));
  // A success that touched something is not one a robot would survive: the
  // papers' rules differ (Method B ignores robot contacts), this column does not.
  c.push_back(num(static_cast<double>(std::count_if(runs.begin(), runs.end(), [](const RunSummary& r) {
    return r.success && r.robot_contacts == 0 && r.collisions == 0;
  }))));
  c.push_back(txt(failure_reasons(runs)));
  const Moments clearance = moments(runs, [](const RunSummary& r) { return std::optional<double>(r.min_clearance); });
  c.push_back(num(clearance.min));
  c.push_back(num(clearance.mean));
  c.push_back(num(clearance.sd));
  for (const FigureInfo* f : figures) {
    const McSummary::FigureStats* s = mc.figure(f->name);
    c.push_back(s && s->runs > 0 ? num(s->mean) : Cell{});
  }
  c.push_back(num(mc.wall_per_run_mean));
  c.push_back(txt(row.information));
  return c;
}

std::string csv_text(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string out = "\"";
  for (char ch : s) {
    if (ch == '"') out += '"';
    out += ch;
  }
  return out + "\"";
}

}  // namespace

std::vector<ComparisonColumn> comparison_columns() {
  std::vector<ComparisonColumn> c = {
      {"method", "", "the registered method"},
      {"reason", "", "why the method did not run on this world (empty: it ran)"},
      {"runs", "", "runs (seeds batch_run_seed(seed, i), i < runs, the same for every method)"},
      {"successes", "", "runs that met the method's success rule"},
      {"success_rate", "fraction", "successes / runs"},
      {"success_ci95_low", "fraction", "Wilson 95 % interval, low end"},
      {"success_ci95_high", "fraction", "Wilson 95 % interval, high end"},
      {"time_to_goal_mean_s", "s", "mean time to goal over the successful runs"},
      {"time_to_goal_sd_s", "s", "its sample standard deviation"},
      {"time_to_goal_runs", "", "successful runs with a time to goal"},
      {"min_interrobot_min_m", "m", "safety: the closest two robot centres came in any run"},
      {"min_interrobot_mean_m", "m", "safety: mean over runs of each run's closest centre distance"},
      {"min_interrobot_sd_m", "m", "its sample standard deviation"},
      {"robot_contacts_mean", "", "safety: robot-robot contact onsets per run (bodies overlapping)"},
      {"robot_contacts_sd", "", "its sample standard deviation"},
      {"runs_with_robot_contact", "", "runs with at least one robot-robot contact"},
      {"obstacle_contacts_mean", "", "safety_obs: robot-obstacle contact onsets per run"},
      {"obstacle_contacts_sd", "", "its sample standard deviation"},
      {"runs_with_collision", "", "runs with at least one robot-obstacle contact"},
      {"runs_diverged", "", "runs the engine stopped with end_reason diverged (docs/architecture.md#divergence)"},
      {"successes_no_contact", "", "successful runs with no robot-robot and no robot-obstacle contact"},
      {"failure_reasons", "", "end_reason counts over the failed runs, most frequent first (empty: none failed)"},
      {"min_clearance_min_m", "m", "safety_obs: smallest robot-surface to obstacle-surface distance in any run"},
      {"min_clearance_mean_m", "m", "safety_obs: mean over runs of each run's smallest clearance"},
      {"min_clearance_sd_m", "m", "its sample standard deviation"},
  };
  for (const FigureInfo* f : batch_figures())
    c.push_back({f->batch, f->unit, fmt::format("mean over runs of {}: {}", f->name, f->doc)});
  c.push_back({"wall_per_run_s", "s", "wall time per run (machine-dependent; not part of the determinism contract)"});
  c.push_back({"information", "", "the method's MethodNeeds::information: who localises, who knows the goal, what is communicated"});
  return c;
}

Comparison run_comparison(const std::vector<MethodOnWorld>& entries, int runs, std::uint64_t seed, int threads,
                          const std::function<void(const std::string&, int, int)>& progress) {
  Comparison c;
  c.seed = seed;
  c.runs = runs;
  c.threads = threads;
  for (const MethodOnWorld& e : entries) {
    ComparisonRow row;
    row.method = e.method;
    if (const MethodInfo* m = find_method(e.method)) row.information = m->needs.information;
    row.reason = e.reason;
    if (e.scenario) {
      if (c.scenario.empty()) {
        c.scenario = e.scenario->model.name;
        c.path = e.scenario->path;
      }
      try {
        std::function<void(int, int)> each;
        if (progress) each = [&](int done, int total) { progress(e.method, done, total); };
        row.batch = run_batch(*e.scenario, runs, seed, threads, each);
      } catch (const ScenarioError& err) {
        // A random deployment the method's link range cannot connect, say.
        const ScenarioIssue& first = err.issues().front();
        row.reason = fmt::format("cannot deploy on this world: {}: {}", first.key_path, first.message);
      }
    }
    c.rows.push_back(std::move(row));
  }
  return c;
}

std::string comparison_csv(const Comparison& c) {
  const std::vector<ComparisonColumn> columns = comparison_columns();
  std::string out;
  for (std::size_t i = 0; i < columns.size(); ++i) out += (i ? "," : "") + columns[i].name;
  out += '\n';
  for (const ComparisonRow& row : c.rows) {
    const std::vector<Cell> cells = row_cells(row);
    for (std::size_t i = 0; i < cells.size(); ++i) {
      if (i) out += ',';
      if (cells[i].number) out += fmt::format("{:.6g}", *cells[i].number);
      if (cells[i].text) out += csv_text(*cells[i].text);
    }
    out += '\n';
  }
  return out;
}

std::string comparison_json(const Comparison& c) {
  const std::vector<ComparisonColumn> columns = comparison_columns();
  ordered_json j;
  j["format"] = 1;
  j["kind"] = "comparison";
  j["scenario"] = c.scenario;
  j["scenario_path"] = c.path;
  j["seed"] = c.seed;
  j["runs"] = c.runs;
  j["threads"] = c.threads;
  j["overrides"] = c.overrides;
  ordered_json cols = ordered_json::array();
  for (const ComparisonColumn& col : columns) cols.push_back({{"name", col.name}, {"unit", col.unit}, {"doc", col.doc}});
  j["columns"] = cols;
  ordered_json rows = ordered_json::array();
  for (const ComparisonRow& row : c.rows) {
    const std::vector<Cell> cells = row_cells(row);
    ordered_json r;
    for (std::size_t i = 0; i < cells.size(); ++i) {
      if (cells[i].number)
        r[columns[i].name] = *cells[i].number;
      else if (cells[i].text)
        r[columns[i].name] = *cells[i].text;
      else
        r[columns[i].name] = nullptr;
    }
    rows.push_back(r);
  }
  j["rows"] = rows;
  return j.dump(2) + "\n";
}

}  // namespace flocksim
