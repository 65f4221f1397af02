#include "flocksim/output.hpp"

#include "flocksim/trajectory_hdf5.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "flocksim/registry.hpp"
#include "io/csv_number.hpp"
#include <stdexcept>

namespace flocksim {

namespace {

using nlohmann::ordered_json;

// JSON has no inf/NaN: a non-finite figure (e.g. clearance with no obstacle) is null.
ordered_json number_or_null(double v) { return std::isfinite(v) ? ordered_json(v) : ordered_json(nullptr); }
ordered_json number_or_null(const std::optional<double>& v) { return v ? number_or_null(*v) : ordered_json(nullptr); }

// The engine's figures of summary.json, in order, each described once with
// how it is read from a RunSummary (the methods' own follow MethodInfo::figures).
struct EngineFigure {
  FigureInfo info;
  ordered_json (*get)(const RunSummary&);
};

const std::vector<EngineFigure>& engine_figures() {
  static const std::vector<EngineFigure> figures = {
      {{.name = "collisions", .unit = "", .doc = "robot-obstacle contact onsets"}, [](const RunSummary& s) { return ordered_json(s.collisions); }},
      {{.name = "steps", .unit = "", .doc = "steps run"}, [](const RunSummary& s) { return ordered_json(s.steps); }},
      {{.name = "time_to_goal_s", .unit = "s", .doc = "time at which the goal was reached (null: not reached)"},
       [](const RunSummary& s) { return number_or_null(s.time_to_goal); }},
      {{.name = "min_clearance_m", .unit = "m", .doc = "smallest robot-surface to obstacle-surface distance (null: no obstacle)"},
       [](const RunSummary& s) { return number_or_null(s.min_clearance); }},
      {{.name = "mean_clearance_m", .unit = "m", .doc = "mean over steps of the per-step smallest clearance"},
       [](const RunSummary& s) { return number_or_null(s.mean_clearance); }},
      {{.name = "min_interrobot_m", .unit = "m", .doc = "smallest centre distance of two robots (null: never within a grid cell)"},
       [](const RunSummary& s) { return number_or_null(s.min_interrobot); }},
      {{.name = "disconnected_fraction", .unit = "fraction", .doc = "fraction of steps with the neighbour graph disconnected"},
       [](const RunSummary& s) { return ordered_json(s.disconnected_fraction); }},
      {{.name = "messages_delivered", .unit = "", .doc = "messages delivered"}, [](const RunSummary& s) { return ordered_json(s.messages); }},
      {{.name = "robot_contacts", .unit = "", .doc = "robot-robot contact onsets"},
       [](const RunSummary& s) { return ordered_json(s.robot_contacts); }},
      {{.name = "first_robot_contact_time_s", .unit = "s", .doc = "time of the first robot-robot contact (null: none)"},
       [](const RunSummary& s) { return number_or_null(s.first_robot_contact_time); }},
      {{.name = "first_collision_time_s", .unit = "s", .doc = "time of the first robot-obstacle contact (null: none)"},
       [](const RunSummary& s) { return number_or_null(s.first_collision_time); }},
      {{.name = "disabled_robots", .unit = "", .doc = "robots disabled by faults"},
       [](const RunSummary& s) { return ordered_json(s.disabled_robots); }},
      {{.name = "leader_lost_time_s", .unit = "s", .doc = "time the leader was disabled (null: never)"},
       [](const RunSummary& s) { return number_or_null(s.leader_lost_time); }},
      {{.name = "followers_connected_final", .unit = "", .doc = "the active followers' neighbour graph is connected at the end"},
       [](const RunSummary& s) { return ordered_json(s.followers_connected_final); }},
      {{.name = "follower_spread_final_m", .unit = "m", .doc = "largest distance of an active follower from their centroid at the end"},
       [](const RunSummary& s) { return ordered_json(s.follower_spread_final); }},
  };
  return figures;
}

ordered_json figure_json(const FigureValue& v) {
  if (!v.is_series) return number_or_null(v.value);
  ordered_json a = ordered_json::array();
  for (double x : v.series) a.push_back(number_or_null(x));
  return a;
}

ordered_json to_json(const RunSummary& s) {
  ordered_json j;
  j["scenario"] = s.scenario;
  j["seed"] = s.seed;
  j["success"] = s.success;
  j["end_reason"] = s.end_reason;
  // Only a diverged run has the key, so every other summary is as before. The
  // value is text: JSON has no NaN or inf, and it may be either.
  if (s.diverged)
    j["diverged"] = {{"robot", s.diverged->robot},
                     {"quantity", s.diverged->quantity},
                     {"step", s.diverged->step},
                     {"value", fmt::format("{}", s.diverged->value)}};
  // A method figure goes after the key its FigureInfo names, else after the engine's.
  std::vector<char> placed(s.method_figures.size(), 0);
  const auto place_after = [&](const std::string& key) {
    for (std::size_t i = 0; i < s.method_figures.size(); ++i) {
      const FigureInfo* info = find_method_figure(s.method_figures[i].first);
      if (placed[i] || !info || info->after != key) continue;
      placed[i] = 1;
      j[s.method_figures[i].first] = figure_json(s.method_figures[i].second);
    }
  };
  for (const EngineFigure& f : engine_figures()) {
    j[f.info.name] = f.get(s);
    // Twice: a figure may follow a method figure placed here.
    for (int pass = 0; pass < 2; ++pass) {
      place_after(f.info.name);
      for (std::size_t i = 0; i < s.method_figures.size(); ++i)
        if (placed[i]) place_after(s.method_figures[i].first);
    }
  }
  for (std::size_t i = 0; i < s.method_figures.size(); ++i)
    if (!placed[i]) j[s.method_figures[i].first] = figure_json(s.method_figures[i].second);
  j["wall_time_s"] = s.wall_time;
  return j;
}

}  // namespace

std::string run_summary_json(const RunSummary& s) { return to_json(s).dump(2) + "\n"; }

std::string mc_summary_json(const McSummary& s) {
  ordered_json j;
  j["scenario"] = s.scenario;
  j["seed"] = s.seed;
  j["overrides"] = s.overrides;  // `mc --set`: the batch is repeatable from this file
  j["runs"] = s.runs;
  j["threads"] = s.threads;
  j["successes"] = s.successes;
  j["success_rate"] = s.success_rate;
  j["success_ci95"] = {s.success_ci95[0], s.success_ci95[1]};
  ordered_json reasons = ordered_json::object();
  for (const auto& [reason, count] : s.end_reasons) reasons[reason] = count;
  j["end_reasons"] = std::move(reasons);
  j["time_to_goal_s"] = {{"mean", number_or_null(s.ttg_mean)},
                         {"median", number_or_null(s.ttg_median)},
                         {"p95", number_or_null(s.ttg_p95)}};
  j["min_clearance_m"] = {{"min", number_or_null(s.clearance_min)}, {"mean", number_or_null(s.clearance_mean)}};
  // Each method figure with a batch column: its mean over the runs under that
  // name, and its min, max and run count under method_figures.
  ordered_json figures = ordered_json::object();
  for (const auto& [name, f] : s.method_figures) {
    const FigureInfo* info = find_method_figure(name);
    j[info && !info->batch.empty() ? info->batch : name + "_mean"] = number_or_null(f.mean);
    figures[name] = {{"mean", number_or_null(f.mean)}, {"min", number_or_null(f.min)}, {"max", number_or_null(f.max)},
                     {"runs", f.runs}};
  }
  if (!figures.empty()) j["method_figures"] = std::move(figures);
  j["runs_with_collision"] = s.runs_with_collision;
  j["robot_contacts"] = {{"total", s.robot_contacts_total},
                         {"mean", s.robot_contacts_mean},
                         {"runs_with_contact", s.runs_with_robot_contact}};
  j["min_interrobot_m"] = {{"min", number_or_null(s.interrobot_min)}, {"mean", number_or_null(s.interrobot_mean)}};
  j["wall_time_s"] = {{"total", s.wall_total}, {"per_run_mean", s.wall_per_run_mean}};
  ordered_json runs = ordered_json::array();
  for (const auto& r : s.per_run) runs.push_back(to_json(r));
  j["per_run"] = std::move(runs);
  return j.dump(2) + "\n";
}

void write_file_atomic(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error("cannot write " + tmp + ": " + std::strerror(errno));
    out << text;
    out.flush();
    if (!out) throw std::runtime_error("error writing " + tmp);
  }
  std::filesystem::rename(tmp, path);
}

TrajectoryWriter::TrajectoryWriter(int log_every) : log_every_(log_every) {
  if (log_every < 1) throw std::invalid_argument(fmt::format("log_every must be >= 1, got {}", log_every));
}

void TrajectoryWriter::write(const Simulation& sim) {
  if (keeps(sim.step_index(), sim.finished())) write_step(sim);
}

void TrajectoryWriter::write(const Simulation& sim, const std::vector<std::string>& columns,
                             const std::vector<double>& values, const std::vector<char>& sparse) {
  if (!keeps(sim.step_index(), sim.finished())) return;
  if (!columns.empty()) {
    if (values.size() != columns.size())
      throw std::logic_error(fmt::format("metrics row has {} values for {} columns", values.size(), columns.size()));
    const std::vector<char> flags = sparse.empty() ? std::vector<char>(columns.size(), 0) : sparse;
    if (flags.size() != columns.size())
      throw std::logic_error(fmt::format("metrics row has {} sparse flags for {} columns", flags.size(), columns.size()));
    write_metrics(sim, columns, values, flags);
  }
  write_step(sim);
}

TrajectoryFormat parse_trajectory_format(const std::string& name) {
  if (name == "csv") return TrajectoryFormat::Csv;
  if (name == "hdf5") return TrajectoryFormat::Hdf5;
  if (name == "auto") return TrajectoryFormat::Auto;
  throw std::invalid_argument(fmt::format("unknown trajectory format '{}' (expected csv, hdf5 or auto)", name));
}

namespace {
// Logged steps of a run of max_steps at log_every: 0, K, 2K, ... and the last.
long long logged_steps(int max_steps, int log_every) { return max_steps / log_every + 2; }
}  // namespace

TrajectoryFormat resolve_trajectory_format(TrajectoryFormat f, std::size_t n_robots, int max_steps, int log_every) {
  if (f != TrajectoryFormat::Auto) return f;
  // A large swarm's file is HDF5 even when decimation keeps its rows few: float32 storage is HDF5's.
  if (n_robots >= static_cast<std::size_t>(kLargeRunRobots)) return TrajectoryFormat::Hdf5;
  const long long rows = static_cast<long long>(n_robots) * logged_steps(max_steps, std::max(1, log_every));
  return rows > kAutoHdf5Rows ? TrajectoryFormat::Hdf5 : TrajectoryFormat::Csv;
}

int auto_log_every(std::size_t n_robots) {
  if (n_robots < static_cast<std::size_t>(kLargeRunRobots)) return 1;
  return static_cast<int>((n_robots + kLargeRunRobots - 1) / kLargeRunRobots);
}

TrajectoryPrecision parse_trajectory_precision(const std::string& name) {
  if (name == "float32") return TrajectoryPrecision::Float32;
  if (name == "float64") return TrajectoryPrecision::Float64;
  if (name == "auto") return TrajectoryPrecision::Auto;
  throw std::invalid_argument(fmt::format("unknown precision '{}' (expected float32, float64 or auto)", name));
}

TrajectoryPrecision resolve_trajectory_precision(TrajectoryPrecision p, std::size_t n_robots) {
  if (p != TrajectoryPrecision::Auto) return p;
  return n_robots >= static_cast<std::size_t>(kLargeRunRobots) ? TrajectoryPrecision::Float32 : TrajectoryPrecision::Float64;
}

std::string trajectory_file_name(TrajectoryFormat f) {
  return f == TrajectoryFormat::Hdf5 ? "trajectory.h5" : "trajectory.csv";
}

std::unique_ptr<TrajectoryWriter> make_trajectory_writer(TrajectoryFormat f, const std::string& dir, int log_every,
                                                         int max_steps, int gzip_level, TrajectoryPrecision precision) {
  const std::string path = (std::filesystem::path(dir) / trajectory_file_name(f)).string();
  if (f == TrajectoryFormat::Hdf5) {
    Hdf5TrajectoryOptions o;
    o.log_every = log_every;
    o.gzip_level = gzip_level;
    o.float64 = precision != TrajectoryPrecision::Float32;
    o.expected_rows = static_cast<int>(std::min<long long>(logged_steps(max_steps, std::max(1, log_every)), 1 << 30));
    return std::make_unique<Hdf5TrajectoryWriter>(path, o);
  }
  return std::make_unique<CsvTrajectoryWriter>(path, log_every);
}

CsvTrajectoryWriter::CsvTrajectoryWriter(std::string path, int log_every)
    : TrajectoryWriter(log_every), path_(std::move(path)), partial_(path_ + ".partial") {
  metrics_path_ = (std::filesystem::path(path_).parent_path() / kMetricsCsv).string();
  metrics_partial_ = metrics_path_ + ".partial";
  file_ = std::fopen(partial_.c_str(), "wb");
  if (!file_) throw std::runtime_error("cannot write " + partial_ + ": " + std::strerror(errno));
}

CsvTrajectoryWriter::~CsvTrajectoryWriter() {
  if (file_) {
    std::fclose(file_);
    std::remove(partial_.c_str());
  }
  if (metrics_file_) {
    std::fclose(metrics_file_);
    std::remove(metrics_partial_.c_str());
  }
}

void CsvTrajectoryWriter::write_metrics(const Simulation& sim, const std::vector<std::string>& columns,
                                        const std::vector<double>& values, const std::vector<char>& sparse) {
  buffer_.clear();
  if (!metrics_file_) {
    metrics_file_ = std::fopen(metrics_partial_.c_str(), "wb");
    if (!metrics_file_) throw std::runtime_error("cannot write " + metrics_partial_ + ": " + std::strerror(errno));
    buffer_ += "step,time";
    for (const auto& c : columns) buffer_ += "," + c;
    buffer_ += '\n';
  }
  fmt::format_to(std::back_inserter(buffer_), "{},{:.3f}", sim.step_index(), sim.time());
  // Shortest round-trip form: exact, and 1 stays "1"; a metric not computed at this step is empty.
  for (std::size_t k = 0; k < values.size(); ++k) {
    buffer_ += ',';
    if (!(sparse[k] && std::isnan(values[k]))) fmt::format_to(std::back_inserter(buffer_), "{}", values[k]);
  }
  buffer_ += '\n';
  if (std::fwrite(buffer_.data(), 1, buffer_.size(), metrics_file_) != buffer_.size())
    throw std::runtime_error("error writing " + metrics_partial_);
}

const std::vector<std::string>& trajectory_csv_columns() {
  static const std::vector<std::string> columns = {
      "step", "time", "robot", "leader", "x", "y", "z", "heading", "vx", "vy", "vz", "speed", "clearance"};
  return columns;
}

void CsvTrajectoryWriter::write_step(const Simulation& sim) {
  std::size_t used = 0;  // rows_ keeps its size between steps: the bytes written are rows_[0, used)
  if (!header_written_) {
    std::string header = fmt::format("{}", fmt::join(trajectory_csv_columns(), ","));
    for (const auto& c : sim.status_columns()) header += "," + c;
    header += '\n';
    if (rows_.size() < header.size()) rows_.resize(header.size());
    used = static_cast<std::size_t>(std::copy(header.begin(), header.end(), rows_.data()) - rows_.data());
    header_written_ = true;
  }
  const auto& robots = sim.model().robots;
  const auto& world = sim.model().world;
  // Every row of the step starts with the same "step,time,".
  std::string& step_prefix = prefix_;
  step_prefix.clear();
  csv::append_int(step_prefix, sim.step_index());
  step_prefix += ',';
  csv::append_fixed<3>(step_prefix, sim.time());
  step_prefix += ',';
  // Rows are written through a cursor into room made once per row for its
  // longest possible form (every number at most csv::kMaxNumberChars): no
  // capacity check per number.
  const std::size_t status_count = sim.status_columns().size();
  const std::size_t row_max = step_prefix.size() + 32 + (9 + status_count) * (csv::kMaxNumberChars + 1);
  for (std::size_t i = 0; i < sim.positions().size(); ++i) {
    if (rows_.size() - used < row_max) rows_.resize(std::max(2 * rows_.size(), used + row_max));
    char* const row = rows_.data() + used;
    char* w = row;
    const Vec3& p = sim.positions()[i];
    const Vec3& v = sim.velocities()[i];
    const double clearance = world.clearance(p) - robots[i].body_radius;
    // "{},{:.3f},{},{},{:.6f}×8," (csv_number.hpp writes fmt's bytes without the format string).
    w = std::copy(step_prefix.begin(), step_prefix.end(), w);
    w = csv::write_int(w, i);
    *w++ = ',';
    *w++ = robots[i].leader ? '1' : '0';
    *w++ = ',';
    for (const double value : {p.x(), p.y(), p.z(), sim.headings()[i], v.x(), v.y(), v.z(), v.norm()}) {
      w = csv::write_fixed<6>(w, value);
      *w++ = ',';
    }
    // No obstacle at all: clearance is unbounded, logged as empty.
    if (std::isfinite(clearance)) w = csv::write_fixed<6>(w, clearance);
    // A non-finite status (a controller's diagnostic, not the state) is an empty cell, as clearance is.
    for (double s : sim.status(static_cast<int>(i))) {
      *w++ = ',';
      if (std::isfinite(s)) w = csv::write_general(w, s);
    }
    *w++ = '\n';
    used += static_cast<std::size_t>(w - row);
  }
  if (std::fwrite(rows_.data(), 1, used, file_) != used) throw std::runtime_error("error writing " + partial_);
}

void CsvTrajectoryWriter::commit() {
  if (!file_) return;
  if (std::fclose(file_) != 0) {
    file_ = nullptr;
    throw std::runtime_error("error closing " + partial_);
  }
  file_ = nullptr;
  std::filesystem::rename(partial_, path_);
  if (metrics_file_) {
    const int closed = std::fclose(metrics_file_);
    metrics_file_ = nullptr;
    if (closed != 0) throw std::runtime_error("error closing " + metrics_partial_);
    std::filesystem::rename(metrics_partial_, metrics_path_);
  } else {
    // A rerun into the same directory without metrics must not leave an old series.
    std::error_code stale;
    std::filesystem::remove(metrics_path_, stale);
  }
}

}  // namespace flocksim
