// The parameter tables of docs/scenario-format.md and the generated keys of
// fuzz/scenario.dict must be what the methods' visit() describes now.
#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <string>

#include "flocksim/engine_params.hpp"
#include "flocksim/param_tables.hpp"
#include "flocksim/registry.hpp"
#include "flocksim/scenario.hpp"
#include "test_helpers.hpp"

namespace {

using namespace flocksim;
using flocksim::test_util::read_file;
using flocksim::test_util::source_path;

constexpr const char* kRegenerate = "run scripts/param_tables.sh (after building build/release/flocksim) and commit the result";

/// The text between `begin` and `end`, or "<missing>".
std::string region(const std::string& text, const std::string& begin, const std::string& end) {
  const auto b = text.find(begin);
  const auto e = b == std::string::npos ? b : text.find(end, b);
  return e == std::string::npos ? "<missing>" : text.substr(b + begin.size(), e - b - begin.size());
}

TEST(ParamDocs, ScenarioFormatTablesMatchTheCode) {
  const std::string doc = read_file(source_path("docs/scenario-format.md"));
  const std::string expected = update_param_docs(doc);
  for (const MethodInfo& m : method_registry()) {
    const std::string begin = "<!-- params:" + m.name + ":begin -->", end = "<!-- params:" + m.name + ":end -->";
    EXPECT_NE(doc.find(begin), std::string::npos) << "docs/scenario-format.md has no " << begin << " table";
    EXPECT_EQ(region(doc, begin, end), region(expected, begin, end))
        << "docs/scenario-format.md: the " << m.name << " table differs from the code: " << kRegenerate;
  }
  EXPECT_TRUE(doc == expected) << "docs/scenario-format.md is out of date: " << kRegenerate;
}

TEST(ParamDocs, FuzzDictionaryMatchesTheCode) {
  const std::string dict = read_file(source_path("fuzz/scenario.dict"));
  const std::string begin = "# BEGIN generated keys", end = "# END generated keys";
  EXPECT_EQ(region(dict, begin, end), region(update_fuzz_dictionary(dict), begin, end))
      << "fuzz/scenario.dict: the generated keys differ from the code: " << kRegenerate;
}

TEST(ParamDocs, DictionaryHoldsEveryKeyAndSpelling) {
  const auto lines = fuzz_dictionary_lines();
  const auto has = [&](const std::string& token) {
    return std::any_of(lines.begin(), lines.end(), [&](const std::string& l) { return l.ends_with("=\"" + token + "\""); });
  };
  for (const auto& [section, keys] : scenario_schema())
    for (const auto& k : keys) EXPECT_TRUE(has(k + ":")) << section << "." << k;
  EXPECT_TRUE(has("leader_flocking"));
  EXPECT_TRUE(has("true-best"));
  EXPECT_TRUE(has("tangent_planes"));
  EXPECT_TRUE(has("c_agent:"));  // a sub-section of sa_flocking
  EXPECT_TRUE(has("heading_deg:"));
}

TEST(ParamDocs, EveryParameterHasADoc) {
  for (const MethodInfo& m : method_registry()) {
    AnyParams params = m.defaults(0);
    for (const ParamRow& row : param_rows([&](ParamVisitor& v) { params.visit(v); })) {
      EXPECT_FALSE(row.doc.empty()) << m.name << "." << row.key << " has no doc";
      EXPECT_FALSE(row.type.empty()) << m.name << "." << row.key;
    }
  }
}

// find_param: what `tune --param` checks a key against. A key inside a
// sub-section by its dotted path, an angle in degrees, an integer as such;
// non-numeric keys have no value, and an unknown key is not found.
TEST(ParamDocs, FindParamGivesADottedKeysDeclarationAndValue) {
  const MethodInfo* m = find_method("sa_flocking");
  ASSERT_NE(m, nullptr);
  AnyParams params = m->defaults(0);
  const auto find = [&](std::string_view key) { return find_param([&](ParamVisitor& v) { params.visit(v); }, key); };
  const auto speed = find("c_agent.speed");
  ASSERT_TRUE(speed && speed->value);
  EXPECT_EQ(speed->type, "number");
  EXPECT_EQ(speed->doc.key, "speed");
  EXPECT_EQ(speed->doc.unit, "m/s");
  const auto heading = find("c_agent.heading_deg");
  ASSERT_TRUE(heading && heading->value);
  for (const ParamRow& row : param_rows([&](ParamVisitor& v) { params.visit(v); }))
    if (row.key == "c_agent.heading_deg") {
      EXPECT_EQ(fmt::format("{}", *heading->value), row.value);
    }
  const auto section = find("c_agent");
  ASSERT_TRUE(section);
  EXPECT_FALSE(section->value);
  EXPECT_EQ(section->type, "map");
  EXPECT_FALSE(find("c_agent.nope"));
  EXPECT_FALSE(find("speed"));  // only the dotted path names it
}

TEST(ParamDocs, EveryModesDefaultsPassTheirRangeChecks) {
  for (const MethodInfo& m : method_registry()) {
    const int modes = m.modes.empty() ? 1 : static_cast<int>(m.modes.size());
    for (int mode = 0; mode < modes; ++mode) {
      AnyParams params = m.defaults(mode);
      for (const auto& [key, message] : param_range_errors([&](ParamVisitor& v) { params.visit(v); }))
        ADD_FAILURE() << m.name << " mode " << (m.modes.empty() ? "-" : m.modes[mode]) << ": " << key << ": " << message;
    }
  }
}

TEST(ParamDocs, TableHasOneDefaultColumnPerMode) {
  const MethodInfo* m = find_method("sa_flocking");
  ASSERT_NE(m, nullptr);
  const MethodParamTable t = method_param_table(*m);
  ASSERT_EQ(t.modes, m->modes);
  ASSERT_EQ(t.rows.size(), t.defaults.size());
  EXPECT_EQ(t.rows[0].key, "mode");
  for (std::size_t i = 0; i < t.rows.size(); ++i) EXPECT_EQ(t.defaults[i].size(), m->modes.size()) << t.rows[i].key;
  const std::string md = param_table_markdown(*m);
  EXPECT_NE(md.find("| `safety` | `off` \\| `on` |"), std::string::npos) << md;
}

TEST(ParamDocs, UnknownMethodSuggestsTheClosest) {
  EXPECT_EQ(unknown_method_message("sa_flockin"), "unknown method 'sa_flockin' (did you mean 'sa_flocking'?)");
  EXPECT_NE(unknown_method_message("zzz").find("registered: leader_flocking"), std::string::npos);
  EXPECT_THROW(update_param_docs("<!-- params:nope:begin -->\n<!-- params:nope:end -->"), std::invalid_argument);
  EXPECT_THROW(update_param_docs("<!-- params:sa_flocking:begin -->\n"), std::invalid_argument);
  EXPECT_THROW(update_fuzz_dictionary("key_a=\"a:\"\n"), std::invalid_argument);
}

// Issue 26: every number of the engine's sections has a declared, bounded
// range (engine_params.hpp), so a file that validates cannot overflow a run.
TEST(ParamDocs, EveryNumericEngineKeyDeclaresABoundedRange) {
  // Strings, choices and flags; `seed` has its own range, 0 ... 2^64 - 1 (beyond a double's exact integers).
  const std::set<std::string> not_numbers = {
      "name", "description", "controller", "seed", "compare", "world.contact", "world.robot_collisions", "world.physics",
      "swarm.kinematics", "swarm.obstacle_sensor", "swarm.planar", "swarm.occlusion", "swarm.line_of_sight", "swarm.sonar_ring.see_robots",
      "swarm.deployment.region", "swarm.deployment.random_headings", "comms.line_of_sight", "metrics.enabled",
      "swarm.light_sensor.occlusion", "swarm.deployment.no_overlap", "metrics.connectivity"};
  int declared = 0;
  for (const auto& [section, keys] : scenario_schema()) {
    const std::string top = section.substr(0, section.find_first_of(".["));
    if (find_method(top)) continue;  // a method's keys: ParamDocs.EveryModesDefaultsPassTheirRangeChecks
    for (const std::string& key : keys) {
      const std::string path = section.empty() ? key : section + "." + key;
      if (not_numbers.count(path) || find_method(path)) continue;
      const auto is_section = [&](const std::string& p) {
        for (const auto& [s, k] : scenario_schema())
          if (s == p) return true;
        return false;
      };
      if (is_section(path) || is_section(path + "[]")) continue;  // a map or a list of maps
      const EngineParam* p = find_engine_param(path);
      if (!p) p = find_engine_param(path + "[]");
      ASSERT_NE(p, nullptr) << path << " has no declared range (src/scenario/engine_params.cpp)";
      EXPECT_TRUE(std::isfinite(p->doc.min) && std::isfinite(p->doc.max)) << path << ": " << range_text(p->doc);
      EXPECT_FALSE(p->doc.doc.empty()) << path;
      ++declared;
    }
  }
  EXPECT_EQ(declared, static_cast<int>(engine_params().size()));  // and no declaration names a key that is not one
}

TEST(ParamDocs, EngineRangesAreEnforcedAtTheKeyWithTheBoundAndReason) {
  try {
    load_scenario_text("time:\n  dt: 20\nswarm: {count: 3}\nmission: {goal: [9, 0, 0]}\n", "r.yaml");
    FAIL() << "dt 20 s must be refused";
  } catch (const ScenarioError& e) {
    ASSERT_EQ(e.issues().size(), 1u) << e.what();
    EXPECT_EQ(e.issues()[0].str(),
              "r.yaml:2:7: time.dt: must be in (0, 10] (s; a control period over 10 s is no swarm's, and forward "
              "Euler needs short steps) (got 20)");
  }
  try {
    load_scenario_text("swarm: {count: 3}\nmission: {goal: [2e6, 0, 0]}\n", "r.yaml");
    FAIL() << "a goal 2000 km away must be refused";
  } catch (const ScenarioError& e) {
    ASSERT_EQ(e.issues().size(), 1u) << e.what();
    EXPECT_EQ(e.issues()[0].key_path, "mission.goal[0]");
    EXPECT_EQ(e.issues()[0].line, 2);
    EXPECT_EQ(e.issues()[0].column, 18);
    EXPECT_THAT(e.issues()[0].message, ::testing::HasSubstr("must be in [-1000000, 1000000] (m; a world wider than"));
  }
  // `list --params time` and the docs show the same range.
  const auto rows = engine_param_rows("time");
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].key, "time.dt");
  EXPECT_EQ(rows[0].range, "in (0, 10]");
  EXPECT_NE(engine_param_table_markdown("faults").find("| `faults.drift.gradient[]` | list of numbers | 1/s | in [-1, 1] |"),
            std::string::npos)
      << engine_param_table_markdown("faults");
}

}  // namespace
