// Parameter sweeps: the cell order, the statistics of a cell, the table
// formats, and the resumable sweep directory — in the library and through
// `flocksim sweep`, including a sweep killed half-way and resumed.
#include <fcntl.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "flocksim/build.hpp"
#include "flocksim/dir_lock.hpp"
#include "flocksim/output.hpp"
#include "flocksim/run_codec.hpp"
#include "flocksim/sweep.hpp"
#include "test_helpers.hpp"

extern char** environ;

namespace flocksim {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using test_util::cell_files;
using test_util::read_file;
using test_util::run_cli;

const std::string kScenario2 = test_util::source_path("scenarios/kim2023/scenario2.yaml");

constexpr const char* kHeaderTail =
    "runs,successes,success_rate,success_ci95_low,success_ci95_high,ttg_mean,ttg_median,ttg_p95,"
    "clearance_min,clearance_mean,collisions_total,robot_contacts_mean,runs_with_contact,"
    "runs_with_robot_contact,interrobot_min,"
    "leader_lost_runs,stalled_runs,diverged_runs,followers_connected_runs,follower_spread_mean,gathered_fraction_mean,heading_spread_deg_mean,spacing_error_mean,polarisation_mean,"
    // the baselines' own figures (a column two methods share appears once)
    "union_final_mean,deviation_energy_final_mean,va_mean,va_sd_mean,order_final_mean,safety_min_mean,"
    "order_second_half_mean,speed_ratio_second_half_mean,"
    // the swarm metrics of every run (src/metrics/run_metrics.cpp)
    "swarm_order_mean_mean,swarm_order_final_mean,swarm_polarisation_mean_mean,swarm_polarisation_final_mean,swarm_safety_min_mean,swarm_safety_obs_min_mean,swarm_union_mean_mean,swarm_union_final_mean,swarm_connectivity_mean_mean,swarm_connectivity_final_mean,swarm_deviation_energy_mean_m2_mean,swarm_cohesion_radius_final_m_mean,swarm_largest_cluster_final_mean,swarm_speed_mean_mps_mean,wall_time_s";

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

/// The CSV without its last column (wall_time_s, the only one timing changes).
std::string without_last_column(const std::string& csv) {
  std::string out;
  for (const std::string& line : lines_of(csv)) out += line.substr(0, line.rfind(',')) + "\n";
  return out;
}

// A small sweep of Kim's scenario 2, short enough to run many times.
SweepSpec small_spec() {
  SweepSpec spec;
  spec.scenario_path = kScenario2;
  spec.scenario_text = read_file(kScenario2);
  spec.overrides = {{"time.max_steps", "300"}};
  spec.params = {{"swarm.process_noise_sigma", {"0.1", "0.5"}}, {"comms.loss_probability", {"0", "0.3"}}};
  spec.runs = 2;
  spec.seed = 9;
  return spec;
}

// --- parameters and cells ----------------------------------------------------

TEST(SweepParams, ParseSplitsOnCommasAndRejectsMalformedOnes) {
  const SweepParam p = parse_sweep_param("swarm.count=5,10, 20");
  EXPECT_EQ(p.key_path, "swarm.count");
  EXPECT_EQ(p.values, (std::vector<std::string>{"5", "10", "20"}));
  EXPECT_EQ(parse_sweep_param("seed=3").values, std::vector<std::string>{"3"});
  for (const char* bad : {"swarm.count", "=1,2", "swarm.count=", "swarm.count=1,,2", "swarm.count=1,", "a=1,2,1"})
    EXPECT_THROW(parse_sweep_param(bad), std::invalid_argument) << bad;
}

TEST(SweepParams, CellsRunInProductOrderFirstParameterSlowest) {
  const std::vector<SweepParam> params = {{"a", {"1", "2"}}, {"b", {"x", "y", "z"}}};
  ASSERT_EQ(sweep_cell_count(params), 6u);
  const std::vector<std::vector<std::string>> expected = {{"1", "x"}, {"1", "y"}, {"1", "z"},
                                                          {"2", "x"}, {"2", "y"}, {"2", "z"}};
  for (std::size_t i = 0; i < 6; ++i) EXPECT_EQ(sweep_cell_values(params, i), expected[i]) << i;

  SweepSpec spec;
  spec.overrides = {{"seed", "4"}};
  spec.params = params;
  const auto overrides = sweep_cell_overrides(spec, 4);
  ASSERT_EQ(overrides.size(), 3u);  // --set first, then the cell's values
  EXPECT_EQ(to_string(overrides[0]), "seed=4");
  EXPECT_EQ(to_string(overrides[1]), "a=2");
  EXPECT_EQ(to_string(overrides[2]), "b=y");
}

TEST(SweepParams, TooManyCellsIsAnError) {
  std::vector<std::string> values;
  for (int i = 0; i < 1000; ++i) values.push_back(std::to_string(i));
  EXPECT_THROW(sweep_cell_count({{"a", values}, {"b", values}}), SweepError);  // 10^6 cells
  values.resize(100);
  EXPECT_EQ(sweep_cell_count({{"a", values}, {"b", std::vector<std::string>(1000, "x")}}), kMaxSweepCells);
}

// --- the statistics of a cell -----------------------------------------------

RunSummary run(bool success, std::optional<double> ttg, int collisions, int contacts) {
  RunSummary r;
  r.success = success;
  r.time_to_goal = ttg;
  r.collisions = collisions;
  r.robot_contacts = contacts;
  return r;
}

RunSummary flock(RunSummary r, double spacing, double heading_spread, double polarisation) {
  r.add_figure("spacing_error_final_m", FigureValue::number(spacing));
  r.add_figure("heading_spread_deg_final", FigureValue::number(heading_spread));
  r.add_figure("polarisation_final", FigureValue::number(polarisation));
  return r;
}

// Four hand-made runs: two successes; contacts in three runs; Method A figures in three.
McSummary hand_made() {
  McSummary mc;
  mc.runs = 4;
  mc.successes = 2;
  mc.success_rate = 0.5;
  mc.ttg_mean = 15.0;
  mc.ttg_median = 15.0;
  mc.ttg_p95 = 19.5;
  // Method figures as summarise_batch aggregates them (tested by ExtraMethod.RunsAndReportsItsOwnFigure).
  mc.method_figures = {{"gathered_fraction", {0.625, 0.5, 0.75, 4}},
                       {"spacing_error_final_m", {0.2, 0.1, 0.3, 3}},
                       {"heading_spread_deg_final", {20.0, 10.0, 30.0, 3}},
                       {"polarisation_final", {0.8, 0.7, 0.9, 3}}};
  mc.clearance_min = 1.5;
  mc.clearance_mean = 2.25;
  mc.wall_total = 3.5;
  mc.per_run = {flock(run(true, 10.0, 0, 0), 0.1, 10.0, 0.9), flock(run(true, 20.0, 0, 2), 0.3, 20.0, 0.7),
                flock(run(false, std::nullopt, 1, 0), 0.2, 30.0, 0.8), run(false, std::nullopt, 2, 3)};
  // The last run lost its leader, and its followers drifted apart.
  mc.per_run[3].end_reason = "leader_lost";
  mc.per_run[3].followers_connected_final = false;
  mc.per_run[2].end_reason = "stalled";  // no progress for mission.stall_timeout
  for (std::size_t i = 0; i < 4; ++i) mc.per_run[i].follower_spread_final = 2.0 * static_cast<double>(i);
  mc.per_run[0].min_interrobot = kInfinity;  // never within a sensing range: left out
  for (std::size_t i = 1; i < 4; ++i) mc.per_run[i].min_interrobot = 0.25 * static_cast<double>(i);
  return mc;
}

TEST(SweepCellStatistics, HandMadeBatchGivesTheExpectedFigures) {
  const SweepCell c = summarise_cell(hand_made(), 7, {"0.1", "x"});
  EXPECT_EQ(c.index, 7u);
  EXPECT_EQ(c.values, (std::vector<std::string>{"0.1", "x"}));
  EXPECT_DOUBLE_EQ(c.wall_time_s, 3.5);
  const auto v = [&](const char* name) { return c.figure(name).value; };
  EXPECT_EQ(v("runs"), 4.0);
  EXPECT_EQ(v("successes"), 2.0);
  EXPECT_EQ(v("success_rate"), 0.5);
  // Wilson 95 % for 2 of 4: centre 0.5, half-width 0.34996...
  EXPECT_NEAR(*v("success_ci95_low"), 0.15003898915214947, 1e-12);
  EXPECT_NEAR(*v("success_ci95_high"), 0.8499610108478506, 1e-12);
  EXPECT_EQ(v("ttg_mean"), 15.0);
  EXPECT_EQ(v("ttg_median"), 15.0);
  EXPECT_EQ(v("ttg_p95"), 19.5);
  EXPECT_EQ(v("gathered_fraction_mean"), 0.625);
  EXPECT_EQ(v("clearance_min"), 1.5);
  EXPECT_EQ(v("clearance_mean"), 2.25);
  EXPECT_EQ(v("collisions_total"), 3.0);
  EXPECT_EQ(v("robot_contacts_mean"), 1.25);  // (0 + 2 + 0 + 3) / 4
  EXPECT_EQ(v("runs_with_contact"), 3.0);     // an obstacle or a robot contact
  EXPECT_EQ(v("runs_with_robot_contact"), 2.0);
  EXPECT_EQ(v("interrobot_min"), 0.25);       // the closest approach over the runs
  EXPECT_EQ(v("leader_lost_runs"), 1.0);
  EXPECT_EQ(v("stalled_runs"), 1.0);
  EXPECT_EQ(v("followers_connected_runs"), 3.0);
  EXPECT_EQ(v("follower_spread_mean"), 3.0);  // (0 + 2 + 4 + 6) / 4
  // Means over the three runs that have Method A figures.
  EXPECT_NEAR(*v("spacing_error_mean"), 0.2, 1e-15);
  EXPECT_NEAR(*v("heading_spread_deg_mean"), 20.0, 1e-12);
  EXPECT_NEAR(*v("polarisation_mean"), 0.8, 1e-15);
  EXPECT_TRUE(c.figure("runs").integer);
  EXPECT_FALSE(c.figure("success_rate").integer);
  EXPECT_THROW(c.figure("no_such_column"), std::out_of_range);
}

TEST(SweepCellStatistics, UndefinedFiguresAreEmpty) {
  McSummary mc;
  mc.runs = 2;
  mc.per_run = {run(false, std::nullopt, 1, 0), run(false, std::nullopt, 0, 0)};
  mc.clearance_min = mc.clearance_mean = kInfinity;  // no obstacle
  const SweepCell c = summarise_cell(mc, 0, {});
  for (const char* name : {"ttg_mean", "ttg_median", "ttg_p95", "clearance_min", "clearance_mean",
                           "spacing_error_mean", "heading_spread_deg_mean", "polarisation_mean"})
    EXPECT_FALSE(c.figure(name).value) << name;
  EXPECT_EQ(c.figure("success_ci95_low").value, 0.0);
  EXPECT_EQ(c.figure("runs_with_contact").value, 1.0);
}

TEST(SweepCellStatistics, ColumnNamesAreThoseOfACell) {
  std::vector<std::string> names;
  for (const auto& f : summarise_cell(hand_made(), 0, {}).figures) names.push_back(f.name);
  EXPECT_EQ(names, sweep_figure_names());
  std::string joined;
  for (const auto& n : names) joined += n + ",";
  EXPECT_EQ(joined + "wall_time_s", kHeaderTail);
}

// --- table formats ------------------------------------------------------------

TEST(SweepTables, CsvHasOneRowPerCellAndEmptyUndefinedFields) {
  const std::vector<SweepParam> params = {{"swarm.count", {"5", "a\"b"}}};
  McSummary none;
  none.runs = 1;
  none.per_run = {run(false, std::nullopt, 0, 0)};
  none.wall_total = 0.25;
  const std::vector<SweepCell> cells = {summarise_cell(hand_made(), 0, {"5"}), summarise_cell(none, 1, {"a\"b"})};
  const auto lines = lines_of(sweep_csv(params, cells));
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_EQ(lines[0], std::string("swarm.count,") + kHeaderTail);
  EXPECT_EQ(lines[1],
            "5,4,2,0.5,0.15003898915214947,0.8499610108478506,15,15,19.5,1.5,2.25,3,1.25,3,2,0.25,1,1,0,3,3,"
            "0.625,20,0.2,0.8," + std::string(22, ',') + "3.5");  // 8 baseline + 14 swarm_* columns: not in this hand-made batch
  // A quote is doubled inside a quoted field; undefined figures are empty.
  EXPECT_EQ(lines[2].substr(0, lines[2].find(',', 8)), "\"a\"\"b\",1");
  EXPECT_THAT(lines[2], HasSubstr(",,,,"));
  EXPECT_EQ(lines[2].substr(lines[2].rfind(',') + 1), "0.25");
}

TEST(SweepTables, JsonHasTheInputsColumnsAndOneObjectPerCell) {
  SweepSpec spec = small_spec();
  spec.params = {{"swarm.count", {"5"}}};
  const auto j = nlohmann::json::parse(sweep_json(spec, "kim2023-scenario2", {summarise_cell(hand_made(), 0, {"5"})}));
  EXPECT_EQ(j["scenario"], "kim2023-scenario2");
  EXPECT_EQ(j["runs"], 2);
  EXPECT_EQ(j["seed"], 9);
  EXPECT_EQ(j["fingerprint"]["overrides"], nlohmann::json::array({"time.max_steps=300"}));
  ASSERT_EQ(j["columns"].size(), 1u + sweep_figure_names().size() + 1u);
  EXPECT_EQ(j["columns"].front(), "swarm.count");
  EXPECT_EQ(j["columns"].back(), "wall_time_s");
  ASSERT_EQ(j["cells"].size(), 1u);
  const auto& cell = j["cells"][0];
  EXPECT_EQ(cell["index"], 0);
  EXPECT_EQ(cell["params"]["swarm.count"], "5");  // as given, a string
  EXPECT_TRUE(cell["runs"].is_number_integer());
  EXPECT_EQ(cell["success_rate"], 0.5);
  EXPECT_EQ(cell["wall_time_s"], 3.5);

  McSummary none;
  none.runs = 1;
  none.per_run = {run(false, std::nullopt, 0, 0)};
  const auto k = nlohmann::json::parse(sweep_json(spec, "x", {summarise_cell(none, 0, {"5"})}));
  EXPECT_TRUE(k["cells"][0]["ttg_mean"].is_null());
}

TEST(SweepFiles, FingerprintCoversEveryInputAndCellNamesAreStable) {
  const SweepSpec base = small_spec();
  const std::string f = sweep_fingerprint(base);
  EXPECT_EQ(sweep_fingerprint(small_spec()), f);
  SweepSpec s = base;
  s.scenario_text += "\n# a comment\n";
  EXPECT_NE(sweep_fingerprint(s), f);
  s = base;
  s.overrides.push_back({"seed", "1"});
  EXPECT_NE(sweep_fingerprint(s), f);
  s = base;
  s.params[1].values.push_back("0.5");
  EXPECT_NE(sweep_fingerprint(s), f);
  s = base;
  s.runs = 3;
  EXPECT_NE(sweep_fingerprint(s), f);
  s = base;
  s.seed = 10;
  EXPECT_NE(sweep_fingerprint(s), f);
  s = base;
  s.scenario_path = "/elsewhere/scenario2.yaml";  // moving the file is not a different sweep
  EXPECT_EQ(sweep_fingerprint(s), f);

  const std::string name0 = sweep_cell_file_name(base, 0);
  EXPECT_THAT(name0, ::testing::MatchesRegex("0000-[0-9a-f]{8}\\.json"));
  EXPECT_EQ(sweep_cell_file_name(small_spec(), 0), name0);
  EXPECT_NE(sweep_cell_file_name(base, 1).substr(5), name0.substr(5));
}

TEST(SweepFiles, FingerprintNamesTheBuild) {
  const std::string build(build_fingerprint());
  EXPECT_THAT(build, ::testing::MatchesRegex("flocksim [0-9.]+; sources sha256:[0-9a-f]{16}; .*"));
  const auto j = nlohmann::json::parse(sweep_fingerprint(small_spec()));
  EXPECT_EQ(j["build"], build);
}

// --- the pieces a distributed sweep reuses -------------------------------------

TEST(SweepPieces, RunSummaryCodecKeepsEveryFieldExactly) {
  RunSummary r;
  r.scenario = "kim, \"quoted\"";
  r.seed = 0xfedcba9876543210ULL;
  r.success = true;
  r.end_reason = "leader_lost";
  r.collisions = 3;
  r.steps = 1234;
  r.time_to_goal = 0.1 + 0.2;  // not a short decimal: the bits must survive
  r.min_clearance = 1e300;
  r.mean_clearance = -0.0;
  r.min_interrobot = 5e-324;
  r.add_figure("gathered_fraction", FigureValue::number(1.0 / 3.0));
  r.add_figure("gathering_fraction", FigureValue::number(2.0 / 3.0));
  r.disconnected_fraction = 0.125;
  r.messages = 1LL << 40;
  r.robot_contacts = 7;
  r.first_robot_contact_time = 3.25;
  r.first_collision_time = 41.0;
  r.disabled_robots = 2;
  r.leader_lost_time = 12.5;
  r.followers_connected_final = false;
  r.follower_spread_final = 9.75;
  r.add_figure("initial_V_alpha", FigureValue::list({1.5, 2.5, 1e-9}));
  r.add_figure("final_V_alpha", FigureValue::list({0.1, 0.7}));
  r.add_figure("heading_spread_deg_final", FigureValue::number(33.3));
  r.add_figure("speed_spread_final_mps", FigureValue::number(0.01));
  r.add_figure("mean_speed_final_mps", FigureValue::number(0.4));
  r.add_figure("spacing_error_final_m", FigureValue::number(0.02));
  r.add_figure("polarisation_final", FigureValue::number(0.99));
  r.wall_time = 0.004;
  std::string bytes;
  encode_run_summary(r, bytes);
  RunSummary other;
  other.time_to_goal.reset();
  encode_run_summary(other, bytes);
  std::size_t pos = 0;
  const RunSummary back = decode_run_summary(bytes, pos);
  const RunSummary back2 = decode_run_summary(bytes, pos);
  EXPECT_EQ(pos, bytes.size());
  EXPECT_EQ(run_summary_json(back), run_summary_json(r));
  EXPECT_EQ(run_summary_json(back2), run_summary_json(other));
  EXPECT_EQ(back.wall_time, r.wall_time);
  EXPECT_EQ(*back.time_to_goal, *r.time_to_goal);
  EXPECT_TRUE(std::signbit(back.mean_clearance));
  EXPECT_FALSE(back2.time_to_goal);
  // Truncated bytes are an error, never a made-up run.
  for (std::size_t cut : {std::size_t{0}, std::size_t{5}, bytes.size() / 2 - 1}) {
    std::size_t p = 0;
    EXPECT_THROW(decode_run_summary(std::string_view(bytes).substr(0, cut), p), std::runtime_error) << cut;
  }
}

TEST(SweepPieces, SummariseBatchOfTheRunsIsRunBatch) {
  const Scenario s = load_scenario_text(read_file(kScenario2), kScenario2, {{"time.max_steps", "200"}});
  McSummary mc = run_batch(s, 3, 4, 2);
  const McSummary again = summarise_batch(s.model.name, 4, 2, mc.per_run, mc.wall_total);
  EXPECT_EQ(mc_summary_json(again), mc_summary_json(mc));
}

TEST(SweepPieces, PlanCompleteAndFinishAreRunSweep) {
  const fs::path dir = test_util::fresh_dir("sweep_pieces");
  const SweepSpec spec = small_spec();
  SweepOptions options;
  options.out_dir = (dir / "a").string();
  const std::vector<SweepCell> whole = run_sweep(spec, options);

  // Cell 2 kept from a first sweep; the others computed out of order.
  options.out_dir = (dir / "b").string();
  SweepPlan plan = plan_sweep(spec, options);
  EXPECT_EQ(plan.pending, (std::vector<std::size_t>{0, 1, 2, 3}));
  EXPECT_EQ(plan.scenario_name, "kim2023-scenario2");
  EXPECT_THROW(finish_sweep(spec, options, plan), std::logic_error);  // never a partial table
  EXPECT_FALSE(fs::exists(dir / "b" / "sweep.csv"));
  for (std::size_t i : {3, 0, 2, 1}) {
    const Scenario s = load_scenario_text(spec.scenario_text, spec.scenario_path, sweep_cell_overrides(spec, i));
    complete_sweep_cell(spec, options, plan, i, run_batch(s, spec.runs, spec.seed, 1));
  }
  finish_sweep(spec, options, plan);
  EXPECT_EQ(without_last_column(read_file((dir / "b" / "sweep.csv").string())),
            without_last_column(read_file((dir / "a" / "sweep.csv").string())));
  // The plan holds DIR's lock as long as it lives; a later plan finds every cell done.
  EXPECT_THROW(plan_sweep(spec, options), SweepDirBusy);
  plan = SweepPlan{};
  EXPECT_TRUE(plan_sweep(spec, options).pending.empty());
}

// --- run_sweep: the resumable directory ----------------------------------------

TEST(RunSweep, WritesEveryCellThenResumesWithoutRecomputing) {
  const fs::path dir = test_util::fresh_dir("sweep_lib");
  const SweepSpec spec = small_spec();
  SweepOptions options;
  options.out_dir = dir.string();
  std::vector<bool> loaded;
  options.progress = [&](std::size_t done, std::size_t total, const SweepCell& cell, bool from_file) {
    EXPECT_EQ(total, 4u);
    EXPECT_EQ(cell.index + 1, done);
    loaded.push_back(from_file);
  };
  const std::vector<SweepCell> first = run_sweep(spec, options);
  ASSERT_EQ(first.size(), 4u);
  EXPECT_EQ(loaded, std::vector<bool>(4, false));
  EXPECT_EQ(cell_files(dir), 4u);
  for (std::size_t i = 0; i < 4; ++i) EXPECT_TRUE(fs::exists(dir / "cells" / sweep_cell_file_name(spec, i))) << i;
  const std::string csv = read_file((dir / "sweep.csv").string());
  EXPECT_EQ(csv, sweep_csv(spec.params, first));

  // The cells are paired: each is exactly the batch run_batch gives for its overrides.
  const Scenario cell2 = load_scenario_text(spec.scenario_text, spec.scenario_path, sweep_cell_overrides(spec, 2));
  const SweepCell direct = summarise_cell(run_batch(cell2, spec.runs, spec.seed, 1), 2, sweep_cell_values(spec.params, 2));
  for (std::size_t f = 0; f < direct.figures.size(); ++f)
    EXPECT_EQ(first[2].figures[f].value, direct.figures[f].value) << direct.figures[f].name;

  // Again with one cell missing and a stray temporary file: one cell recomputed,
  // the temporary file removed, the same table (timing aside).
  fs::remove(dir / "cells" / sweep_cell_file_name(spec, 1));
  std::ofstream(dir / "cells" / "notes.txt") << "not a cell";
  std::ofstream(dir / "cells" / (sweep_cell_file_name(spec, 3) + ".tmp")) << "{\"partial";
  loaded.clear();
  options.threads = 2;
  const std::vector<SweepCell> second = run_sweep(spec, options);
  EXPECT_EQ(loaded, (std::vector<bool>{true, false, true, true}));
  EXPECT_FALSE(fs::exists(dir / "cells" / (sweep_cell_file_name(spec, 3) + ".tmp")));
  EXPECT_TRUE(fs::exists(dir / "cells" / "notes.txt"));  // not ours: left alone
  EXPECT_EQ(without_last_column(read_file((dir / "sweep.csv").string())), without_last_column(csv));
  // Cells read back from their files are the cells that were written.
  EXPECT_EQ(second[0].wall_time_s, first[0].wall_time_s);
  for (std::size_t f = 0; f < first[0].figures.size(); ++f) {
    EXPECT_EQ(second[0].figures[f].value, first[0].figures[f].value);
    EXPECT_EQ(second[0].figures[f].integer, first[0].figures[f].integer);
  }
}

TEST(RunSweep, RefusesTheCellsOfAnotherSweepUnlessForced) {
  const fs::path dir = test_util::fresh_dir("sweep_lib_other");
  SweepSpec spec = small_spec();
  spec.params = {{"swarm.process_noise_sigma", {"0.1", "0.5"}}};
  SweepOptions options;
  options.out_dir = dir.string();
  run_sweep(spec, options);
  const std::string csv = read_file((dir / "sweep.csv").string());

  SweepSpec other = spec;
  other.runs = 3;
  try {
    run_sweep(other, options);
    FAIL() << "mixed two sweeps";
  } catch (const SweepError& e) {
    EXPECT_THAT(e.what(), HasSubstr("different sweep"));
    EXPECT_THAT(e.what(), HasSubstr("runs"));
    EXPECT_THAT(e.what(), HasSubstr("--force"));
  }
  EXPECT_EQ(read_file((dir / "sweep.csv").string()), csv);  // untouched

  options.force = true;
  std::vector<std::string> notices;
  options.notice = [&](const std::string& m) { notices.push_back(m); };
  const auto cells = run_sweep(other, options);
  EXPECT_EQ(cells.front().figure("runs").value, 3.0);
  EXPECT_EQ(cell_files(dir), 2u);
  ASSERT_FALSE(notices.empty());
  EXPECT_THAT(notices.front(), HasSubstr("removed 2 cell files"));
}

TEST(RunSweep, CellsOfAnotherFlocksimBuildAreRefused) {
  const fs::path dir = test_util::fresh_dir("sweep_lib_build");
  SweepSpec spec = small_spec();
  spec.params = {{"swarm.process_noise_sigma", {"0.1", "0.5"}}};
  SweepOptions options;
  options.out_dir = dir.string();
  run_sweep(spec, options);
  // What an older flocksim would have left: the same sweep, another build.
  for (const auto& e : fs::directory_iterator(dir / "cells")) {
    auto j = nlohmann::ordered_json::parse(read_file(e.path().string()));
    j["fingerprint"]["build"] = "flocksim 0.0.1; sources sha256:0123456789abcdef; GNU 1.0; flags: -O0";
    std::ofstream(e.path()) << j.dump(2);
  }
  try {
    run_sweep(spec, options);
    FAIL() << "reused the cells of another build";
  } catch (const SweepError& e) {
    EXPECT_THAT(e.what(), HasSubstr("it differs in: build"));
  }
}

TEST(RunSweep, InvalidCellsFailBeforeAnythingIsWritten) {
  const fs::path dir = test_util::fresh_dir("sweep_lib_bad") / "out";
  SweepSpec spec = small_spec();
  spec.params = {{"swarm.count", {"5", "abc"}}, {"leader_flocking.etta", {"1"}}};
  SweepOptions options;
  options.out_dir = dir.string();
  try {
    run_sweep(spec, options);
    FAIL();
  } catch (const ScenarioError& e) {
    std::string all;
    for (const auto& i : e.issues()) all += i.str() + "\n";
    EXPECT_THAT(all, HasSubstr("--param swarm.count: expected an integer, got 'abc' (in sweep cell 2 of 2"));
    EXPECT_THAT(all, HasSubstr("--param leader_flocking.etta: unknown key 'etta' (did you mean 'eta'?)"));
    EXPECT_EQ(e.issues().size(), 2u) << all;  // each problem once, not once per cell
  }
  EXPECT_FALSE(fs::exists(dir));

  spec.params = {{"swarm.count", {"5"}}, {"swarm.count", {"6"}}};
  EXPECT_THROW(run_sweep(spec, options), SweepError);
  spec.params = {{"time.max_steps", {"5"}}};  // also given as --set
  EXPECT_THROW(run_sweep(spec, options), SweepError);
  spec.params.clear();
  EXPECT_THROW(run_sweep(spec, options), SweepError);
}

// --- the CLI -----------------------------------------------------------------

const std::string kSmallArgs = "sweep " + kScenario2 +
                               " --set time.max_steps=300 --param swarm.process_noise_sigma=0.1,0.5"
                               " --param comms.loss_probability=0,0.3 --runs 3 --seed 9";

TEST(CliSweep, SmallSweepWritesOneRowPerCellWithTheDocumentedHeader) {
  const fs::path out = test_util::fresh_dir("cli_sweep_small");
  const auto r = run_cli(kSmallArgs + " --threads 2 --out " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("cell 4/4  swarm.process_noise_sigma=0.5 comms.loss_probability=0.3  success"));
  const auto lines = lines_of(read_file((out / "sweep.csv").string()));
  ASSERT_EQ(lines.size(), 5u);
  EXPECT_EQ(lines[0], std::string("swarm.process_noise_sigma,comms.loss_probability,") + kHeaderTail);
  EXPECT_EQ(lines[1].rfind("0.1,0,3,", 0), 0u) << lines[1];
  EXPECT_EQ(lines[2].rfind("0.1,0.3,3,", 0), 0u) << lines[2];
  EXPECT_EQ(lines[3].rfind("0.5,0,3,", 0), 0u) << lines[3];
  EXPECT_EQ(lines[4].rfind("0.5,0.3,3,", 0), 0u) << lines[4];
  const auto j = nlohmann::json::parse(read_file((out / "sweep.json").string()));
  ASSERT_EQ(j["cells"].size(), 4u);
  EXPECT_EQ(j["cells"][3]["params"]["comms.loss_probability"], "0.3");
  EXPECT_EQ(cell_files(out), 4u);

  // Same arguments, other parameter values, same DIR: refused, nothing changed.
  const std::string csv = read_file((out / "sweep.csv").string());
  const auto other = run_cli("sweep " + kScenario2 +
                             " --set time.max_steps=300 --param swarm.process_noise_sigma=0.1,0.2"
                             " --param comms.loss_probability=0,0.3 --runs 3 --seed 9 --out " + out.string());
  EXPECT_EQ(other.exit_code, 2) << other.output;
  EXPECT_THAT(other.output, HasSubstr("different sweep (it differs in: params"));
  EXPECT_THAT(other.output, HasSubstr("--force"));
  EXPECT_EQ(read_file((out / "sweep.csv").string()), csv);
  EXPECT_EQ(cell_files(out), 4u);
}

TEST(CliSweep, BadParametersAreExitTwoBeforeAnyCellRuns) {
  const fs::path base = test_util::fresh_dir("cli_sweep_bad");
  struct Case {
    std::string args, expected;
  };
  for (const Case& c : std::vector<Case>{
           {"--param swarm.count=5,abc --runs 2", "--param swarm.count: expected an integer, got 'abc'"},
           {"--param swarm.cuont=5,6 --runs 2", "unknown key 'cuont' (did you mean 'count'?)"},
           {"--param swarm.count --runs 2", "expected KEY=V1,V2,..."},
           {"--param swarm.count=5,6 --set nokey --runs 2", "expected KEY=VALUE"},
           {"--param swarm.count=5,6 --set swarm.count=5 --runs 2", "both --set and --param"},
           {"--param swarm.count=5,6", "--runs is required"},
       }) {
    const fs::path out = base / "out";
    const auto r = run_cli("sweep " + kScenario2 + " " + c.args + " --out " + out.string());
    EXPECT_EQ(r.exit_code, 2) << c.args << "\n" << r.output;
    EXPECT_THAT(r.output, HasSubstr(c.expected)) << c.args;
    EXPECT_FALSE(fs::exists(out)) << c.args;
  }
}

/// Starts the CLI with `args` (stdout and stderr to `log`) and returns its pid.
pid_t spawn_cli(const std::vector<std::string>& args, const fs::path& log) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  std::vector<std::string> words = {FLOCKSIM_CLI};
  words.insert(words.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& w : words) argv.push_back(w.data());
  argv.push_back(nullptr);
  pid_t pid = -1;
  const int err = posix_spawn(&pid, FLOCKSIM_CLI, &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  return err == 0 ? pid : -1;
}

/// Waits until `dir` holds a finished cell, then sends `sig`; returns the wait status.
/// Fails the test if the sweep ended before a cell was seen.
int interrupt_after_first_cell(pid_t pid, const fs::path& dir, int sig) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::minutes(5);
  int status = 0;
  while (cell_files(dir) == 0) {
    if (::waitpid(pid, &status, WNOHANG) == pid) {
      ADD_FAILURE() << "the sweep ended before any cell file was seen";
      return status;
    }
    if (std::chrono::steady_clock::now() > deadline) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  ::kill(pid, sig);
  ::waitpid(pid, &status, 0);
  return status;
}

// Eight cells of 30 and 40 robots: slow enough (well over a second in all)
// that the sweep is still running when the first cell file appears.
std::vector<std::string> slow_args(const fs::path& out, int threads) {
  return {"sweep",   kScenario2, "--set", "time.max_steps=300", "--param", "swarm.count=30,40", "--param",
          "swarm.process_noise_sigma=0.1,0.3,0.5,0.7", "--runs", "3", "--seed", "5", "--threads",
          std::to_string(threads), "--out", out.string()};
}

std::string join_args(const std::vector<std::string>& args) {
  std::string out;
  for (const auto& a : args) out += (out.empty() ? "" : " ") + a;
  return out;
}

TEST(CliSweep, KilledSweepResumesToTheSameTable) {
  const fs::path reference = test_util::fresh_dir("cli_sweep_ref");
  const auto full = run_cli(join_args(slow_args(reference, 1)));
  ASSERT_EQ(full.exit_code, 0) << full.output;
  const std::string expected = without_last_column(read_file((reference / "sweep.csv").string()));
  ASSERT_EQ(lines_of(expected).size(), 9u);

  for (const int sig : {SIGKILL, SIGTERM}) {
    SCOPED_TRACE(sig == SIGKILL ? "SIGKILL" : "SIGTERM");
    const fs::path out = test_util::fresh_dir(sig == SIGKILL ? "cli_sweep_kill" : "cli_sweep_term");
    const fs::path log = out.string() + ".log";
    const pid_t pid = spawn_cli(slow_args(out, 2), log);
    ASSERT_GT(pid, 0);
    const int status = interrupt_after_first_cell(pid, out, sig);
    ASSERT_TRUE(WIFSIGNALED(status)) << read_file(log.string());
    EXPECT_EQ(WTERMSIG(status), sig);
    // Interrupted for real: not every cell done, no table; every cell file is whole.
    const std::size_t kept = cell_files(out);
    EXPECT_GE(kept, 1u);
    EXPECT_LT(kept, 8u);
    EXPECT_FALSE(fs::exists(out / "sweep.csv"));
    for (const auto& e : fs::directory_iterator(out / "cells")) {
      if (e.path().extension() == ".json") {
        EXPECT_NO_THROW(nlohmann::json::parse(read_file(e.path().string()))) << e.path();
      }
    }
    if (sig == SIGTERM) {
      EXPECT_THAT(read_file(log.string()), HasSubstr("interrupted"));
    }

    // The same command again (other thread count): only the missing cells run.
    const auto resumed = run_cli(join_args(slow_args(out, 1)));
    ASSERT_EQ(resumed.exit_code, 0) << resumed.output;
    EXPECT_THAT(resumed.output, HasSubstr("(read from its cell file)"));
    EXPECT_EQ(without_last_column(read_file((out / "sweep.csv").string())), expected);
  }
}

// --- one sweep per DIR ---------------------------------------------------------

TEST(SweepLock, ASecondHolderIsRefusedUntilTheFirstLetsGo) {
  const fs::path dir = test_util::fresh_dir("sweep_lock_lib");
  const std::string path = (dir / kSweepLockFile).string();
  {
    DirLock first(path);
    ASSERT_TRUE(first.supported()) << first.unsupported_reason();
    // flock(2) is per open file description: a second open in this process conflicts too.
    try {
      DirLock second(path);
      FAIL() << "a second lock was granted";
    } catch (const DirLockBusy& e) {
      EXPECT_THAT(e.holder, HasSubstr("pid " + std::to_string(::getpid()) + " on host "));
    }
    // plan_sweep refuses before it reads or removes anything in DIR.
    fs::create_directories(dir / "cells");
    std::ofstream(dir / "cells" / "0000-00000000.json.tmp") << "half a cell";
    SweepOptions options;
    options.out_dir = dir.string();
    EXPECT_THROW(plan_sweep(small_spec(), options), SweepDirBusy);
    EXPECT_TRUE(fs::exists(dir / "cells" / "0000-00000000.json.tmp"));
  }
  DirLock again(path);  // released with its holder
  EXPECT_TRUE(again.supported());
}

TEST(SweepLock, CliRefusesADirAnotherProcessHoldsAndTakesItWhenThatProcessIsKilled) {
  const fs::path out = test_util::fresh_dir("cli_sweep_lock");
  const std::string args = kSmallArgs + " --threads 1 --out " + out.string();
  fs::create_directories(out);
  // The holder: a child that takes the lock as a sweep does, then waits to be killed.
  int ready[2];
  ASSERT_EQ(::pipe(ready), 0);
  const pid_t holder = ::fork();
  ASSERT_GE(holder, 0);
  if (holder == 0) {
    ::close(ready[0]);
    try {
      DirLock lock((out / kSweepLockFile).string());
      const char ok = 'y';
      if (::write(ready[1], &ok, 1) != 1) ::_exit(3);
      while (true) ::pause();
    } catch (...) {
      ::_exit(4);
    }
  }
  ::close(ready[1]);
  char ok = 0;
  ASSERT_EQ(::read(ready[0], &ok, 1), 1) << "the holder could not take the lock";
  ::close(ready[0]);

  const auto refused = run_cli(args);
  EXPECT_EQ(refused.exit_code, 2) << refused.output;
  EXPECT_THAT(refused.output, HasSubstr(out.string() + " is in use by another sweep (pid " +
                                        std::to_string(holder) + " on host "));
  EXPECT_THAT(refused.output, HasSubstr("flock(2)"));
  EXPECT_EQ(cell_files(out), 0u);
  EXPECT_FALSE(fs::exists(out / "sweep.csv"));

  // A holder killed outright leaves no stale lock: the next sweep just runs.
  ::kill(holder, SIGKILL);
  int status = 0;
  ASSERT_EQ(::waitpid(holder, &status, 0), holder);
  ASSERT_TRUE(WIFSIGNALED(status));
  const auto done = run_cli(args);
  ASSERT_EQ(done.exit_code, 0) << done.output;
  EXPECT_EQ(lines_of(read_file((out / "sweep.csv").string())).size(), 5u);
  EXPECT_THAT(read_file((out / kSweepLockFile).string()), HasSubstr("pid "));
}

}  // namespace
}  // namespace flocksim
