// `flocksim tune` (docs/tune.md): the objective's parser, and end to end on a
// small world: the same command gives the same trials at any thread count, an
// interrupted tune resumes to the same result, a tiny budget measurably
// improves a deliberately bad start, and bad input exits 2 with no output.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>

#include "flocksim/objective.hpp"
#include "flocksim/tune.hpp"
#include "test_helpers.hpp"

namespace flocksim {
namespace {

namespace fs = std::filesystem;
using test_util::read_file;
using test_util::run_cli;
using ::testing::HasSubstr;

// --- the objective -------------------------------------------------------------

TEST(TuneObjective, EvaluatesArithmeticPrecedenceAndFunctions) {
  const std::vector<std::string> vars = {"a", "b", "c"};
  const std::map<std::string, double> v = {{"a", 2.0}, {"b", 3.0}, {"c", 0.5}};
  EXPECT_DOUBLE_EQ(Objective("a + b * c", vars).evaluate(v), 3.5);
  EXPECT_DOUBLE_EQ(Objective("(a + b) * c", vars).evaluate(v), 2.5);
  EXPECT_DOUBLE_EQ(Objective("-a ^ 2", vars).evaluate(v), -4.0);  // unary minus binds looser than ^
  EXPECT_DOUBLE_EQ(Objective("2 ^ 3 ^ 2", vars).evaluate(v), 512.0);
  EXPECT_DOUBLE_EQ(Objective("a - b - c", vars).evaluate(v), -1.5);
  EXPECT_DOUBLE_EQ(Objective("clamp(b, 0, 1) + min(a, c) + max(a, b)", vars).evaluate(v), 4.5);
  EXPECT_DOUBLE_EQ(Objective("sqrt(4) * abs(-c) + log(exp(1)) + pow(a, 2)", vars).evaluate(v), 6.0);
  EXPECT_DOUBLE_EQ(Objective("(a < b) + (a >= b) * 10", vars).evaluate(v), 1.0);
  EXPECT_DOUBLE_EQ(Objective("1.5e1", vars).evaluate(v), 15.0);
}

TEST(TuneObjective, AnUndefinedFigureIsUndefinedUnlessIfnullReplacesIt) {
  const std::vector<std::string> vars = {"ttg_mean", "runs"};
  const std::map<std::string, double> v = {{"runs", 10.0}};  // ttg_mean undefined: no run succeeded
  EXPECT_TRUE(std::isnan(Objective("runs - ttg_mean", vars).evaluate(v)));
  EXPECT_DOUBLE_EQ(Objective("runs - ifnull(ttg_mean, 4)", vars).evaluate(v), 6.0);
  EXPECT_TRUE(std::isnan(Objective("runs / 0", vars).evaluate(v)));  // inf is as undefined as NaN
  EXPECT_THAT(Objective("b * ifnull(a, 1) + a", {"a", "b"}).names(), ::testing::ElementsAre("a", "b"));
}

TEST(TuneObjective, MalformedExpressionsSayWhereAndWhat) {
  const std::vector<std::string> vars = tune_variables();
  const auto message = [&](const std::string& text) {
    try {
      Objective o(text, vars);
    } catch (const ObjectiveError& e) {
      return std::string(e.what());
    }
    return std::string("(accepted)");
  };
  EXPECT_THAT(message("success_rat * 2"), HasSubstr("column 1: unknown figure 'success_rat' (did you mean 'success_rate'?)"));
  EXPECT_THAT(message("success_rate * (1 - runs"), HasSubstr("expected ')'"));
  EXPECT_THAT(message("sqrt(1, 2)"), HasSubstr("sqrt() takes 1 argument, got 2"));
  EXPECT_THAT(message("sqr(2)"), HasSubstr("unknown function 'sqr' (did you mean 'sqrt'?)"));
  EXPECT_THAT(message("2 3"), HasSubstr("column 3: unexpected '3'"));
  EXPECT_THAT(message(""), HasSubstr("at the end"));
  // Both defaults parse over the figures this build writes.
  EXPECT_NO_THROW(Objective(default_objective(true), vars));
  EXPECT_NO_THROW(Objective(default_objective(false), vars));
}

TEST(TuneObjective, TheDefaultsMarginsAskForABodyRadiusOfGap) {
  const std::vector<std::string> vars = tune_variables();
  const Objective with_goal(default_objective(true), vars);
  // A perfect batch but for its closest approaches: every other term is 1.
  const auto value = [&](double body, std::optional<double> interrobot, std::optional<double> clearance) {
    std::map<std::string, double> v = {{"success_rate", 1.0}, {"robot_contacts_mean", 0.0}, {"collisions_total", 0.0},
                                       {"runs", 10.0}, {"swarm_order_mean_mean", 1.0}, {"swarm_union_mean_mean", 1.0},
                                       {"ttg_mean", 0.0}, {"horizon_s", 100.0}, {"max_speed", 1.0},
                                       {"body_radius", body}};
    if (interrobot) v["interrobot_min"] = *interrobot;
    if (clearance) v["clearance_min"] = *clearance;
    return with_goal.evaluate(v);
  };
  EXPECT_DOUBLE_EQ(value(0.5, 1.5, 0.5), 1.0);          // a body radius of gap to both: full terms
  EXPECT_DOUBLE_EQ(value(0.5, 4.0, 3.0), 1.0);          // more gap earns nothing more
  EXPECT_DOUBLE_EQ(value(0.5, 1.0, 3.0), 0.1);          // two bodies touching: the robots' floor
  EXPECT_DOUBLE_EQ(value(0.5, 0.2, 3.0), 0.1);          // overlapping: no lower
  EXPECT_DOUBLE_EQ(value(0.5, 1.25, 3.0), 0.55);        // half the gap: half way up
  EXPECT_DOUBLE_EQ(value(0.5, 3.0, 0.0), 0.1);          // a body on an obstacle's surface
  EXPECT_DOUBLE_EQ(value(0.5, 3.0, 0.25), 0.55);
  EXPECT_NEAR(value(0.5, 1.25, 0.25), 0.55 * 0.55, 1e-15);  // the two terms multiply
  EXPECT_DOUBLE_EQ(value(0.5, std::nullopt, std::nullopt), 1.0);  // one robot, no obstacle: nothing to keep from
  EXPECT_DOUBLE_EQ(value(0.0, 0.01, 0.01), 1.0);       // point robots: any gap is full
  EXPECT_DOUBLE_EQ(value(0.0, 0.01, -0.01), 0.1);      // but a point inside an obstacle is not
}

TEST(TuneParamText, ParsesRangesAndScalesAndRefusesBadOnes) {
  const TuneParam p = parse_tune_param("vasarhelyi.p_rep=0.01:2:log");
  EXPECT_EQ(p.key_path, "vasarhelyi.p_rep");
  EXPECT_DOUBLE_EQ(p.lo, 0.01);
  EXPECT_DOUBLE_EQ(p.hi, 2.0);
  EXPECT_EQ(p.scale, TuneParam::Scale::Log);
  EXPECT_EQ(parse_tune_param("swarm.count=3:9:int").scale, TuneParam::Scale::Integer);
  for (const char* bad : {"p_rep", "=1:2", "k=1", "k=2:1", "k=0:1:log", "k=a:1", "k=0:1:cube", "k=0.5:2:int", "k=1:2:3:4"})
    EXPECT_THROW(parse_tune_param(bad), TuneError) << bad;
}

// --- end to end ----------------------------------------------------------------

// Vásárhelyi in the open-migration compare world (its untuned entries, frozen
// in tests/data/tune/) with the goal 60 m away (a run is ~20 s of flight,
// ~40 ms of CPU): the pile-up at the goal.
const std::string kWorld = test_util::source_path("tests/data/tune/open_migration_untuned.yaml");
const std::string kBase = "tune " + kWorld + " --method vasarhelyi --set mission.goal=[60,0,0] --runs 3 --seed 5";

std::string tune_args(const std::string& extra, const fs::path& out, int threads) {
  return kBase + " " + extra + " --threads " + std::to_string(threads) + " --out " + out.string();
}

#define REQUIRE_TUNE() \
  if (!tune_available()) GTEST_SKIP() << "built without pagmo2 (libpagmo-dev)"

const std::string kParams = "--param vasarhelyi.p_rep=0.005:2:log --param vasarhelyi.r0_rep=0.5:6 --budget 12";

TEST(TuneCli, TheSameCommandGivesTheSameTrialsAtAnyThreadCount) {
  REQUIRE_TUNE();
  const fs::path a = test_util::fresh_dir("tune_threads1"), b = test_util::fresh_dir("tune_threads2");
  const auto one = run_cli(tune_args(kParams, a, 1));
  ASSERT_EQ(one.exit_code, 0) << one.output;
  // The world's r0_rep (25 m) is outside the range: the start takes the nearest bound, and says so.
  EXPECT_THAT(one.output, HasSubstr("the scenario's value 25 lies outside 0.5:6; the start point takes 6"));
  const auto two = run_cli(tune_args(kParams, b, 2));
  ASSERT_EQ(two.exit_code, 0) << two.output;
  const std::string trials = read_file((a / "trials.csv").string());
  EXPECT_EQ(std::count(trials.begin(), trials.end(), '\n'), 13);  // header + 12 trials
  EXPECT_EQ(trials, read_file((b / "trials.csv").string()));
  EXPECT_EQ(read_file((a / "best_set.txt").string()), read_file((b / "best_set.txt").string()));
  // The entry is a ready compare: entry: the world's own keys for the method, the tuned ones replaced.
  const std::string best = read_file((a / "best.yaml").string());
  EXPECT_THAT(best, HasSubstr("compare:\n  vasarhelyi: {vasarhelyi.propulsion: goal,"));
  EXPECT_THAT(best, HasSubstr("vasarhelyi.p_rep: "));
  const auto j = nlohmann::json::parse(read_file((a / "tune.json").string()));
  EXPECT_EQ(j["trials"], 12);
  EXPECT_EQ(j["optimiser"]["algorithm"], "cmaes");
  // The convergence figure (flocksim plot dispatches on tune.json + trials.csv).
  const auto plot = run_cli("plot " + a.string());
  ASSERT_EQ(plot.exit_code, 0) << plot.output;
  EXPECT_TRUE(fs::exists(a / "figures" / "tune_convergence.png"));
  EXPECT_TRUE(fs::exists(a / "figures" / "tune_params.svg"));
  // A second run of the same command in the same DIR computes nothing and writes the same.
  const auto again = run_cli(tune_args(kParams, a, 2));
  ASSERT_EQ(again.exit_code, 0) << again.output;
  EXPECT_THAT(again.output, HasSubstr("(0 computed now)"));
  EXPECT_EQ(read_file((a / "trials.csv").string()), trials);
}

// The progress line counts the trials' batches (apps/flocksim/progress.hpp), as
// run's counts steps: drawn on a terminal (script(1) gives one), the trial log
// above it; with --quiet, or into a pipe, no line, and the trial log stays.
TEST(TuneCli, DrawsItsProgressLineOnATerminalOnlyAndNeverWithQuiet) {
  REQUIRE_TUNE();
  if (test_util::run_command("command -v script >/dev/null").exit_code != 0) GTEST_SKIP() << "needs script(1)";
  const fs::path out = test_util::fresh_dir("tune_progress");
  const std::string tune = std::string("FLOCKSIM_PROGRESS_AFTER=0 \"") + FLOCKSIM_CLI + "\" " +
                           tune_args("--param vasarhelyi.p_rep=0.005:2:log --budget 5 --holdout 2", out, 2) + " --force";
  const auto on_tty = test_util::run_command("script -qec '" + tune + "' /dev/null");
  ASSERT_EQ(on_tty.exit_code, 0) << on_tty.output;
  EXPECT_THAT(on_tty.output, HasSubstr("\r\033[Ktune vasarhelyi: "));
  EXPECT_THAT(on_tty.output, HasSubstr("/7 batches"));  // 5 trials + the 2 held-out batches
  EXPECT_THAT(on_tty.output, HasSubstr("trial 4 (5/5)"));
  const auto quiet = test_util::run_command("script -qec '" + tune + " --quiet' /dev/null");
  ASSERT_EQ(quiet.exit_code, 0) << quiet.output;
  EXPECT_EQ(quiet.output.find("batches/s"), std::string::npos) << quiet.output;
  EXPECT_THAT(quiet.output, HasSubstr("trial 4 (5/5)"));
  const auto piped = test_util::run_command(tune);
  ASSERT_EQ(piped.exit_code, 0) << piped.output;
  EXPECT_EQ(piped.output.find('\r'), std::string::npos) << piped.output;
  EXPECT_THAT(piped.output, HasSubstr("wrote "));
}

TEST(TuneCli, AnInterruptedTuneResumesToTheSameResult) {
  REQUIRE_TUNE();
  const fs::path ref = test_util::fresh_dir("tune_resume_ref"), out = test_util::fresh_dir("tune_resume");
  const auto full = run_cli(tune_args(kParams, ref, 2));
  ASSERT_EQ(full.exit_code, 0) << full.output;
  // Killed (SIGKILL, as a lost node) after 7 batches: past the initial population, mid-generation.
  const auto killed = test_util::run_command("FLOCKSIM_TUNE_TEST_DIE_AFTER=7 \"" + std::string(FLOCKSIM_CLI) + "\" " +
                                            tune_args(kParams, out, 2));
  EXPECT_NE(killed.exit_code, 0) << killed.output;
  EXPECT_FALSE(fs::exists(out / "best.yaml"));
  std::size_t kept = 0;
  for (const auto& e : fs::directory_iterator(out / "evals")) kept += e.path().extension() == ".json";
  EXPECT_EQ(kept, 7u);
  const auto resumed = run_cli(tune_args(kParams, out, 1));
  ASSERT_EQ(resumed.exit_code, 0) << resumed.output;
  EXPECT_THAT(resumed.output, HasSubstr("(read from DIR/evals)"));
  EXPECT_EQ(read_file((out / "trials.csv").string()), read_file((ref / "trials.csv").string()));
  EXPECT_EQ(read_file((out / "best.yaml").string()).substr(read_file((out / "best.yaml").string()).find("compare:")),
            read_file((ref / "best.yaml").string()).substr(read_file((ref / "best.yaml").string()).find("compare:")));
}

TEST(TuneCli, ATinyBudgetImprovesADeliberatelyBadStartOnHeldOutSeedsToo) {
  REQUIRE_TUNE();
  const fs::path out = test_util::fresh_dir("tune_improve");
  // p_rep 0.005 with a short repulsion range: the robots drive onto each other (~12 contacts per run).
  const auto r = run_cli(tune_args("--set vasarhelyi.p_rep=0.005 --set vasarhelyi.r0_rep=1 " + kParams + " --holdout 4",
                                   out, 2));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto j = nlohmann::json::parse(read_file((out / "tune.json").string()));
  const double start = j["start"]["objective"], best = j["best"]["objective"];
  EXPECT_GT(best, 1.5 * start) << r.output;
  const double h_start = j["holdout"]["start"]["objective"], h_best = j["holdout"]["best"]["objective"];
  EXPECT_GT(h_best, 1.5 * h_start) << r.output;  // not an artefact of the tuning seeds
  EXPECT_LT(j["best"]["figures"]["robot_contacts_mean"].get<double>(),
            j["start"]["figures"]["robot_contacts_mean"].get<double>());
  EXPECT_THAT(r.output, HasSubstr("best, held out"));
  // best_set.txt is the best trial: `compare --methods vasarhelyi` with it, on the same seeds, gives its batch.
  const fs::path cmp = test_util::fresh_dir("tune_improve_compare");
  const auto c = run_cli("compare " + kWorld + " --methods vasarhelyi --runs 3 --seed 5 --no-plot --threads 2 " +
                         read_file((out / "best_set.txt").string()).substr(0, read_file((out / "best_set.txt").string()).size() - 1) +
                         " --out " + cmp.string());
  ASSERT_EQ(c.exit_code, 0) << c.output;
  const auto row = nlohmann::json::parse(read_file((cmp / "comparison.json").string()))["rows"][0];
  EXPECT_EQ(row["robot_contacts_mean"], j["best"]["figures"]["robot_contacts_mean"]);
  EXPECT_EQ(row["success_rate"], j["best"]["figures"]["success_rate"]);
  EXPECT_NEAR(row["time_to_goal_mean_s"].get<double>(), j["best"]["figures"]["ttg_mean"].get<double>(), 1e-9);
}

TEST(TuneCli, TheStartPointIsTheScenariosValueOfAMethodOrEngineKey) {
  REQUIRE_TUNE();
  const fs::path out = test_util::fresh_dir("tune_start");
  // The world's compare entry gives Vásárhelyi swarm.max_speed 3.5; --set gives p_rep 0.2.
  const auto r = run_cli(tune_args("--set vasarhelyi.p_rep=0.2 --param swarm.max_speed=1:5 --param vasarhelyi.p_rep=0.01:1:log "
                                   "--budget 1", out, 1));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("start  (trial 0)  swarm.max_speed=3.5 vasarhelyi.p_rep=0.2"));
  const std::string trials = read_file((out / "trials.csv").string());
  EXPECT_THAT(trials, HasSubstr("\n0,0,3.5,0.2,"));
}

TEST(TuneCli, BadInputExitsTwoAndWritesNothing) {
  REQUIRE_TUNE();
  struct Case {
    std::string args, message;
  };
  const std::vector<Case> cases = {
      {"--param vasarhelyi.p_rep=-1:2 --budget 5", "lies outside the key's declared range: must be >= 0"},
      {"--param vasarhelyi.p_rep=0:2:log --budget 5", "a log scale needs LO > 0"},
      {"--param vasarhelyi.nope=0:1 --budget 5", "vasarhelyi has no key 'nope'"},
      {"--param vasarhelyi.propulsion=0:1 --budget 5", "not a number"},
      {"--param olfati_saber.d=1:2 --budget 5", "a key of olfati_saber, but the trials run vasarhelyi"},
      {"--param world.nothing=1:2 --budget 5", "not a declared numeric key"},
      {"--param vasarhelyi.p_rep=0.01:2 --objective 'success_rat' --budget 5", "did you mean 'success_rate'"},
      {"--param vasarhelyi.max_neighbours=1:20 --budget 5", "an integer key; write its range as LO:HI:int"},
      {"--param vasarhelyi.p_rep=0.01:2 --budget 5 --population 3", "--population"},
  };
  for (const Case& c : cases) {
    const fs::path out = test_util::fresh_dir("tune_bad");
    fs::remove_all(out);
    const auto r = run_cli(tune_args(c.args, out, 1));
    EXPECT_EQ(r.exit_code, 2) << c.args << "\n" << r.output;
    EXPECT_THAT(r.output, HasSubstr(c.message)) << c.args;
    EXPECT_FALSE(fs::exists(out)) << c.args;
  }
  const auto method = run_cli("tune " + kWorld + " --method vasarhelyy --param vasarhelyi.p_rep=0.1:1 --runs 1");
  EXPECT_EQ(method.exit_code, 2);
  EXPECT_THAT(method.output, HasSubstr("did you mean 'vasarhelyi'"));
}

}  // namespace
}  // namespace flocksim
