// The swarm metrics of every run (src/metrics/run_metrics.cpp): metrics.csv and
// trajectory.h5's metrics/ on a hand-checkable start, their decimation and
// determinism, the swarm_* figures, and the `metrics:` section of the loader.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <hdf5.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "flocksim/batch.hpp"
#include "flocksim/output.hpp"
#include "flocksim/registry.hpp"
#include "flocksim/scenario.hpp"
#include "flocksim/trajectory_hdf5.hpp"
#include "test_helpers.hpp"

using namespace flocksim;
namespace fs = std::filesystem;
using ::testing::HasSubstr;

namespace {

// Three unicycles on the x-axis at 0, 1 and 5 m, headings 0°, 90°, 0° at
// 0.2 m/s, r_link = 2 m: G is the one link 0–1 and robot 2 alone. A circle 10 m
// above robot 0. Step 0 by hand (docs/metrics.md):
//   order = (cos 90° + cos 90° + 1 (no neighbour)) / 3 = 1/3
//   polarisation = ‖(0.4, 0.2)‖ / 0.6 = √5 / 3
//   safety = 1 (no pair closer than 2·0.3), safety_obs = 1, min gap = 10 − 1 − 0.3
//   union = (3 − 2) / 2, components 2, links 1, λ₂/N = 0 (disconnected)
//   deviation energy = (1 − 0.8)² / (1 + 1), cohesion radius = 3 (centroid x = 2)
//   largest cluster = 2/3, speed 0.2 ± 0
constexpr const char* kThree = R"(
name: three
controller: sa_flocking
time: {dt: 0.5, max_steps: 23}
world:
  obstacles:
    - circle: {center: [0, 10], radius: 1}
swarm:
  count: 3
  body_radius: 0.3
  process_noise_sigma: 0.0
  deployment:
    positions: [[0, 0], [1, 0], [5, 0]]
    headings_deg: [0, 90, 0]
    initial_speed: 0.2
metrics:
  link_range: 2
  deviation_distance: 0.8
)";

struct Table {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  std::size_t col(const std::string& name) const {
    for (std::size_t i = 0; i < header.size(); ++i)
      if (header[i] == name) return i;
    ADD_FAILURE() << "no column " << name;
    return 0;
  }
  double at(std::size_t row, const std::string& name) const { return std::stod(rows.at(row).at(col(name))); }
};

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::string cell;
  std::istringstream in(line);
  while (std::getline(in, cell, ',')) out.push_back(cell);
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

Table read_csv(const fs::path& p) {
  Table t;
  std::istringstream in(slurp(p));
  std::string line;
  if (std::getline(in, line)) t.header = split(line);
  while (std::getline(in, line)) t.rows.push_back(split(line));
  return t;
}

// Runs `yaml` with the CSV writer at `log_every` into a fresh directory; returns it.
fs::path run_csv(const std::string& yaml, const std::string& name, int log_every = 1,
                 RunSummary* summary = nullptr) {
  const fs::path dir = test_util::fresh_dir(name);
  const Scenario s = load_scenario_text(yaml, name + ".yaml");
  CsvTrajectoryWriter log((dir / "trajectory.csv").string(), log_every);
  RunSummary r = run_once(s, 7, &log);
  log.commit();
  if (summary) *summary = r;
  return dir;
}

TEST(RunMetricsCsv, StepZeroIsTheHandComputedValues) {
  const Table t = read_csv(run_csv(kThree, "metrics_three") / "metrics.csv");
  const std::vector<std::string> expected = {
      "step",  "time",       "order", "polarisation",           "safety",
      "safety_obs", "min_obstacle_distance_m", "union", "components", "links",
      "algebraic_connectivity", "deviation_energy_m2", "cohesion_radius_m", "largest_cluster",
      "speed_mean_mps", "speed_sd_mps"};
  EXPECT_EQ(t.header, expected);
  ASSERT_FALSE(t.rows.empty());
  EXPECT_EQ(t.rows[0][0], "0");
  EXPECT_EQ(t.rows[0][1], "0.000");
  EXPECT_DOUBLE_EQ(t.at(0, "order"), 1.0 / 3.0);
  EXPECT_NEAR(t.at(0, "polarisation"), std::sqrt(5.0) / 3.0, 1e-12);
  EXPECT_EQ(t.rows[0][t.col("safety")], "1");
  EXPECT_EQ(t.rows[0][t.col("safety_obs")], "1");
  EXPECT_NEAR(t.at(0, "min_obstacle_distance_m"), 8.7, 1e-9);
  EXPECT_EQ(t.rows[0][t.col("union")], "0.5");
  EXPECT_EQ(t.rows[0][t.col("components")], "2");
  EXPECT_EQ(t.rows[0][t.col("links")], "1");
  EXPECT_EQ(t.rows[0][t.col("algebraic_connectivity")], "0");
  EXPECT_NEAR(t.at(0, "deviation_energy_m2"), 0.02, 1e-12);
  EXPECT_DOUBLE_EQ(t.at(0, "cohesion_radius_m"), 3.0);
  EXPECT_DOUBLE_EQ(t.at(0, "largest_cluster"), 2.0 / 3.0);
  EXPECT_NEAR(t.at(0, "speed_mean_mps"), 0.2, 1e-12);
  EXPECT_NEAR(t.at(0, "speed_sd_mps"), 0.0, 1e-12);
}

TEST(RunMetricsCsv, EveryLoggedStepHasARowOfFiniteValues) {
  RunSummary summary;
  // λ₂ every step (the auto schedule leaves its cell empty in between).
  const fs::path dir = run_csv(std::string(kThree) + "  every: 1\n", "metrics_finite", 1, &summary);
  const Table t = read_csv(dir / "metrics.csv");
  ASSERT_EQ(t.rows.size(), static_cast<std::size_t>(summary.steps + 1));
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    ASSERT_EQ(t.rows[r].size(), t.header.size()) << "row " << r;
    EXPECT_EQ(std::stoi(t.rows[r][0]), static_cast<int>(r));
    for (std::size_t c = 0; c < t.header.size(); ++c) {
      ASSERT_FALSE(t.rows[r][c].empty()) << t.header[c] << " row " << r;
      EXPECT_TRUE(std::isfinite(std::stod(t.rows[r][c]))) << t.header[c] << " row " << r;
    }
  }
  // And no NaN/inf in the summary: every swarm_* figure is a finite number.
  const auto j = nlohmann::json::parse(run_summary_json(summary));
  int swarm = 0;
  for (const auto& [key, value] : j.items())
    if (key.rfind("swarm_", 0) == 0) {
      ++swarm;
      EXPECT_TRUE(value.is_number()) << key;
    }
  EXPECT_EQ(swarm, 14);
  EXPECT_DOUBLE_EQ(j.at("swarm_union_final").get<double>(), summary.value_of("swarm_union_final"));
  EXPECT_LE(j.at("swarm_safety_min").get<double>(), 1.0);
}

TEST(RunMetricsCsv, SameSeedSameFile) {
  const std::string a = slurp(run_csv(kThree, "metrics_det_a") / "metrics.csv");
  const std::string b = slurp(run_csv(kThree, "metrics_det_b") / "metrics.csv");
  EXPECT_FALSE(a.empty());
  EXPECT_EQ(a, b);
}

TEST(RunMetricsCsv, LogEveryKeepsTheTrajectorysStepsWithTheSameValues) {
  RunSummary full_summary, decimated_summary;
  const Table full = read_csv(run_csv(kThree, "metrics_k1", 1, &full_summary) / "metrics.csv");
  const Table k5 = read_csv(run_csv(kThree, "metrics_k5", 5, &decimated_summary) / "metrics.csv");
  // 0, 5, ..., 20 and the last step, 23.
  std::vector<int> steps;
  for (const auto& row : k5.rows) steps.push_back(std::stoi(row[0]));
  EXPECT_EQ(steps, (std::vector<int>{0, 5, 10, 15, 20, 23}));
  for (std::size_t r = 0; r < k5.rows.size(); ++r) EXPECT_EQ(k5.rows[r], full.rows.at(static_cast<std::size_t>(steps[r]))) << "step " << steps[r];
  // The summary does not depend on the decimation (the wall time aside).
  full_summary.wall_time = decimated_summary.wall_time = 0.0;
  EXPECT_EQ(run_summary_json(full_summary), run_summary_json(decimated_summary));
  EXPECT_DOUBLE_EQ(full_summary.value_of("swarm_order_mean"), decimated_summary.value_of("swarm_order_mean"));
}

TEST(RunMetricsCsv, ConnectivityEveryKIsAbsentBetween) {
  std::string yaml = kThree;
  // Robots 0 and 2 closer: one flock with λ₂ > 0 for a while.
  yaml.replace(yaml.find("[5, 0]"), 6, "[2, 0]");
  // The same run with λ₂ every step: the metrics do not move the robots.
  RunSummary each_summary, every4_summary;
  const Table each = read_csv(run_csv(yaml + "  every: 1\n", "metrics_every_1", 1, &each_summary) / "metrics.csv");
  const Table t = read_csv(run_csv(yaml + "  every: 4\n", "metrics_every", 1, &every4_summary) / "metrics.csv");
  const std::size_t c = t.col("algebraic_connectivity");
  ASSERT_EQ(t.rows.size(), 24u);  // steps 0..23
  ASSERT_EQ(each.rows.size(), t.rows.size());
  EXPECT_GT(t.at(0, "algebraic_connectivity"), 0.0);
  const std::size_t last = t.rows.size() - 1;
  double sum = 0.0;
  int computed = 0;
  for (std::size_t r = 0; r <= last; ++r) {
    // Steps 0, 4, 8, ... and the last are computed (the every-step value); the
    // others have an empty cell: no carried or made-up value.
    ASSERT_EQ(t.rows[r].size(), t.header.size()) << "row " << r;
    if (r % 4 == 0 || r == last) {
      EXPECT_EQ(t.rows[r][c], each.rows[r][c]) << "row " << r;
      sum += std::stod(each.rows[r][c]);
      ++computed;
    } else {
      EXPECT_EQ(t.rows[r][c], "") << "row " << r;
    }
    // Every other column is the every-step run's.
    for (std::size_t k = 0; k < t.header.size(); ++k)
      if (k != c) {
        EXPECT_EQ(t.rows[r][k], each.rows[r][k]) << "row " << r << " " << t.header[k];
      }
  }
  EXPECT_EQ(computed, 7);  // 0, 4, ..., 20 and 23
  // The summary's λ₂ figures are over the computed steps, the last always among them.
  EXPECT_DOUBLE_EQ(every4_summary.value_of("swarm_connectivity_mean"), sum / computed);
  EXPECT_EQ(every4_summary.value_of("swarm_connectivity_final"), each_summary.value_of("swarm_connectivity_final"));
  EXPECT_NE(every4_summary.value_of("swarm_connectivity_mean"), each_summary.value_of("swarm_connectivity_mean"));
}

TEST(RunMetricsCsv, ConnectivityAtTheEndOnlyOrOff) {
  RunSummary each, end, off;
  const Table e = read_csv(run_csv(kThree, "metrics_conn_each", 1, &each) / "metrics.csv");
  const Table t = read_csv(run_csv(std::string(kThree) + "  connectivity: end\n", "metrics_conn_end", 1, &end) / "metrics.csv");
  const std::size_t c = t.col("algebraic_connectivity");
  for (std::size_t r = 0; r + 1 < t.rows.size(); ++r) EXPECT_EQ(t.rows[r][c], "") << "row " << r;
  EXPECT_EQ(t.rows.back()[c], e.rows.back()[c]);
  EXPECT_EQ(end.value_of("swarm_connectivity_final"), each.value_of("swarm_connectivity_final"));
  EXPECT_EQ(end.value_of("swarm_connectivity_mean"), end.value_of("swarm_connectivity_final"));
  // off: no column, no figure (on demand: the library's algebraic_connectivity, Python's Simulation.swarm_metrics).
  const Table o = read_csv(run_csv(std::string(kThree) + "  connectivity: off\n", "metrics_conn_off", 1, &off) / "metrics.csv");
  EXPECT_EQ(std::find(o.header.begin(), o.header.end(), "algebraic_connectivity"), o.header.end());
  EXPECT_EQ(o.header.size() + 1, e.header.size());
  EXPECT_EQ(off.figure("swarm_connectivity_mean"), nullptr);
  EXPECT_EQ(off.figure("swarm_connectivity_final"), nullptr);
  EXPECT_EQ(off.value_of("swarm_order_mean"), each.value_of("swarm_order_mean"));
}

// docs/metrics.md#schedules is the schedule every run uses: its table of columns
// (every step, or on the metrics.every schedule) against the probe's sparse
// columns, its table of auto k against auto_metrics_every, and the key's default.
TEST(RunMetricsSchedule, EachMetricsDefaultScheduleIsTheDocumentedOne) {
  const std::string doc = slurp(fs::path(FLOCKSIM_SOURCE_DIR) / "docs" / "metrics.md");
  const std::size_t at = doc.find("\n### Schedules\n");
  ASSERT_NE(at, std::string::npos) << "docs/metrics.md has no '### Schedules' section";
  const std::size_t end = doc.find("\n#", at + 1);  // the next heading of any level
  const std::string section = doc.substr(at, end == std::string::npos ? std::string::npos : end - at);
  // Table rows "| `column` | schedule |" and "| N | k |".
  std::map<std::string, std::string> schedule_of;
  std::vector<std::pair<long long, int>> auto_k;
  std::istringstream in(section);
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("| `", 0) == 0) {
      const std::size_t a = line.find('`') + 1, b = line.find('`', a);
      const std::size_t cell = line.find('|', b) + 1;
      std::string text = line.substr(cell, line.find('|', cell) - cell);
      text.erase(0, text.find_first_not_of(' '));
      text.erase(text.find_last_not_of(' ') + 1);
      schedule_of[line.substr(a, b - a)] = text;
    } else if (line.size() > 2 && line[0] == '|' && std::isdigit(static_cast<unsigned char>(line[2]))) {
      long long n = 0;
      int k = 0;
      std::string digits;
      for (char ch : line.substr(1, line.find('|', 1) - 1))
        if (std::isdigit(static_cast<unsigned char>(ch))) digits += ch;
      n = std::stoll(digits);
      const std::size_t cell = line.find('|', 1) + 1;
      k = std::stoi(line.substr(cell));
      auto_k.emplace_back(n, k);
    }
  }
  // The probe of a default run: which columns it writes, and which may be absent.
  const Scenario s = load_scenario_text(kThree, "three.yaml");
  EXPECT_EQ(s.model.metrics.every, 0);  // auto
  EXPECT_EQ(s.model.metrics.connectivity, MetricsConfig::Connectivity::kScheduled);
  const MetricInfo* swarm = nullptr;
  for (const MetricInfo& m : metric_registry())
    if (m.name == "swarm") swarm = &m;
  ASSERT_NE(swarm, nullptr);
  const std::unique_ptr<RunProbe> probe = swarm->probe(s.model);
  const std::vector<std::string> columns = probe->series_columns();
  const std::vector<std::string> sparse = probe->series_sparse_columns();
  ASSERT_FALSE(columns.empty());
  for (const std::string& c : columns) {
    ASSERT_TRUE(schedule_of.count(c)) << c << " has no row in docs/metrics.md#schedules";
    const bool scheduled = std::find(sparse.begin(), sparse.end(), c) != sparse.end();
    EXPECT_EQ(schedule_of[c], scheduled ? "`metrics.every`" : "every step") << c;
  }
  for (const auto& [c, text] : schedule_of)
    EXPECT_TRUE(std::find(columns.begin(), columns.end(), c) != columns.end() || c == "min_obstacle_distance_m")
        << "docs/metrics.md#schedules lists " << c << ", which the probe does not write";
  ASSERT_GE(auto_k.size(), 4u) << "no table of auto k in docs/metrics.md#schedules";
  for (const auto& [n, k] : auto_k) EXPECT_EQ(auto_metrics_every(static_cast<std::size_t>(n)), k) << "N = " << n;
  // And the schedule in a run follows it: a 3-robot run of 23 steps computes λ₂
  // at steps 0, 20 and 23 (auto k = kMetricsMinEvery), its cell empty elsewhere.
  EXPECT_EQ(metrics_every(s.model), kMetricsMinEvery);
  ASSERT_EQ(kMetricsMinEvery, 20);
  const Table t = read_csv(run_csv(kThree, "metrics_auto_schedule") / "metrics.csv");
  ASSERT_EQ(t.rows.size(), 24u);
  const std::size_t c = t.col("algebraic_connectivity");
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    if (r == 0 || r == 20 || r == 23) {
      EXPECT_FALSE(t.rows[r][c].empty()) << "row " << r;
    } else {
      EXPECT_EQ(t.rows[r][c], "") << "row " << r;
    }
  }
  // Every column the table calls `every step` has its value in every row.
  int per_step = 0;
  for (const auto& [name, text] : schedule_of) {
    if (text != "every step" || std::find(t.header.begin(), t.header.end(), name) == t.header.end()) continue;
    ++per_step;
    for (std::size_t r = 0; r < t.rows.size(); ++r) EXPECT_FALSE(t.rows[r][t.col(name)].empty()) << name << " row " << r;
  }
  EXPECT_GE(per_step, 12);
}

TEST(RunMetricsCsv, NoObstacleNoGapColumnAndDisabledNoFile) {
  std::string yaml = kThree;
  yaml.replace(yaml.find("world:"), yaml.find("swarm:") - yaml.find("world:"), "");
  const Table t = read_csv(run_csv(yaml, "metrics_noobs") / "metrics.csv");
  for (const auto& h : t.header) EXPECT_NE(h, "min_obstacle_distance_m");
  EXPECT_EQ(t.rows[0][t.col("safety_obs")], "1");

  RunSummary off;
  const fs::path dir = run_csv(yaml + "  enabled: false\n", "metrics_off", 1, &off);
  EXPECT_FALSE(fs::exists(dir / "metrics.csv"));
  EXPECT_TRUE(fs::exists(dir / "trajectory.csv"));
  EXPECT_EQ(off.figure("swarm_order_mean"), nullptr);
}

// The same series in trajectory.h5's metrics/, read back through the C API.
TEST(RunMetricsHdf5, GroupHoldsTheCsvValues) {
  // λ₂ every step: every cell has a value to compare (the auto schedule leaves gaps).
  const std::string yaml = std::string(kThree) + "  every: 1\n";
  const Table csv = read_csv(run_csv(yaml, "metrics_h5_csv", 2) / "metrics.csv");
  const fs::path dir = test_util::fresh_dir("metrics_h5");
  const std::string path = (dir / "trajectory.h5").string();
  {
    Hdf5TrajectoryOptions o;
    o.log_every = 2;
    Hdf5TrajectoryWriter log(path, o);
    run_once(load_scenario_text(yaml, "three.yaml"), 7, &log);
    log.commit();
  }
  EXPECT_FALSE(fs::exists(dir / "metrics.csv"));
  const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  ASSERT_GE(f, 0);
  for (std::size_t c = 2; c < csv.header.size(); ++c) {
    const std::string name = "metrics/" + csv.header[c];
    const hid_t d = H5Dopen2(f, name.c_str(), H5P_DEFAULT);
    ASSERT_GE(d, 0) << name;
    const hid_t space = H5Dget_space(d);
    hsize_t n = 0;
    H5Sget_simple_extent_dims(space, &n, nullptr);
    ASSERT_EQ(n, csv.rows.size()) << name;
    std::vector<double> v(n);
    H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
    for (std::size_t r = 0; r < n; ++r) EXPECT_EQ(v[r], std::stod(csv.rows[r][c])) << name << " row " << r;
    H5Sclose(space);
    H5Dclose(d);
  }
  H5Fclose(f);
}

// --- the `metrics:` section of the loader --------------------------------------

std::vector<ScenarioIssue> issues_of(const std::string& text) {
  try {
    load_scenario_text(text, "test.yaml");
  } catch (const ScenarioError& e) {
    return e.issues();
  }
  ADD_FAILURE() << "loaded but should have been rejected:\n" << text;
  return {};
}

constexpr const char* kMinimal = "swarm: {count: 4}\nmission: {goal: [200, 200, 200]}\n";

void expect_issue(const std::string& metrics, const std::string& key_path, const std::string& text) {
  const auto issues = issues_of(std::string(kMinimal) + "metrics:\n" + metrics);
  ASSERT_EQ(issues.size(), 1u);
  EXPECT_EQ(issues[0].key_path, key_path);
  EXPECT_EQ(issues[0].line, 4);
  EXPECT_THAT(issues[0].message, HasSubstr(text));
}

TEST(MetricsSection, DefaultsResolveFromTheRobots) {
  const Scenario s = load_scenario_text(kMinimal, "test.yaml");
  EXPECT_TRUE(s.model.metrics.enabled);
  EXPECT_EQ(s.model.metrics.every, 0);  // auto: every max(20, ⌈N/25⌉) steps
  EXPECT_EQ(metrics_every(s.model), kMetricsMinEvery);
  double link = 1e300;
  for (const auto& r : s.model.robots) link = std::min(link, r.comm_range);
  EXPECT_DOUBLE_EQ(s.model.metrics.link_range, link);
  EXPECT_DOUBLE_EQ(s.model.metrics.deviation_distance, link / 1.2);
  const Scenario t = load_scenario_text(std::string(kMinimal) + "metrics: {link_range: 4, every: 10, enabled: false}\n",
                                        "test.yaml");
  EXPECT_DOUBLE_EQ(t.model.metrics.link_range, 4.0);
  EXPECT_DOUBLE_EQ(t.model.metrics.deviation_distance, 4.0 / 1.2);
  EXPECT_EQ(t.model.metrics.every, 10);
  EXPECT_FALSE(t.model.metrics.enabled);
}

TEST(MetricsSection, BadValuesAreReportedAtTheirKey) {
  expect_issue("  every: -1\n", "metrics.every", "must be >= 0");
  expect_issue("  connectivity: sometimes\n", "metrics.connectivity", "must be one of 'every', 'end', 'off'");
  expect_issue("  every: 1.5\n", "metrics.every", "expected an integer");
  expect_issue("  link_range: -1\n", "metrics.link_range", "must be >= 0");
  expect_issue("  deviation_distance: x\n", "metrics.deviation_distance", "expected a number");
  expect_issue("  enabled: maybe\n", "metrics.enabled", "must be one of 'true', 'false'");
  expect_issue("  evry: 3\n", "metrics.evry", "did you mean 'every'?");
}

}  // namespace
