// Scenario loader: YAML text → validated Model. Every problem is collected with
// its file position and key path before anything is thrown, so a user fixes a
// file in one pass instead of one error per run.
#include "flocksim/scenario.hpp"

#include <fmt/core.h>
#include <yaml-cpp/depthguard.h>
#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <climits>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <string_view>
#include <system_error>
#include <utility>
#include <vector>

#include "flocksim/data_paths.hpp"
#include "flocksim/registry.hpp"
#include "loader.hpp"
#include "loader_impl.hpp"
#include "world/rigid_world.hpp"

namespace flocksim {

// ---------------------------------------------------------------------------
// Issues and errors

ScenarioIssue Scenario::issue_at(const std::string& key_path, std::string message) const {
  ScenarioIssue issue{path, 0, 0, key_path, std::move(message)};
  if (detail::under_override(overridden, key_path)) {
    issue.option = "--set";
    return issue;
  }
  // Walk up "a.b[2].c" → "a.b[2]" → "a.b" → "a" until some level was written
  // in the file; defaulted keys are thus reported at the section that lacks them.
  std::string probe = key_path;
  while (!probe.empty()) {
    if (const auto it = marks.find(probe); it != marks.end()) {
      issue.line = it->second.first;
      issue.column = it->second.second;
      break;
    }
    const auto cut = probe.find_last_of(".[");
    probe.resize(cut == std::string::npos ? 0 : cut);
  }
  return issue;
}

namespace detail {

// ---------------------------------------------------------------------------
// The loader: every section in file order

void Loader::load(const YAML::Node& root) {
  Model& model = scenario_.model;
  const std::vector<std::string>& top_keys = keys_of("");
  if (!root.IsMap()) {
    add(root.Mark(), "",
        fmt::format("the document must be a map of scenario keys ({}), got {}", join(top_keys), describe(root)));
    return;
  }
  const Section top = open(root, root.Mark(), "", top_keys);

  // --- identity ------------------------------------------------------------
  Field<std::string> name = string(top, "name", std::filesystem::path(scenario_.path).stem().string());
  // The description has no place in the Model (shipped_scenarios() reads it for
  // listing) but is still type-checked here.
  string(top, "description", "");
  Field<std::string> controller = string(top, "controller", "leader_flocking");
  const MethodInfo* method = controller.ok ? find_method(controller.value) : nullptr;
  if (controller.ok && !method) {
    std::vector<std::string> names;
    for (const auto& info : method_registry()) names.push_back(info.name);
    const auto hint = suggest(controller.value, names);
    report(controller, hint ? fmt::format("unknown controller '{}' (did you mean '{}'?)", controller.value, *hint)
                            : fmt::format("unknown controller '{}' (registered: {})", controller.value, join(names)));
  }
  model.name = name.value;
  model.controller = controller.value;
  // Each method has its own defaults for the engine's keys (MethodNeeds); a
  // planar method's points may be written [x, y].
  const MethodNeeds needs = method ? method->needs : MethodNeeds{};
  planar_ = needs.planar;

  {
    Field<long long> seed;
    const Section::Entry* e = start(top, "seed", 1LL, seed);
    // Seeds span the full unsigned 64-bit range, so they bypass integer().
    if (e) {
      const std::optional<long long> as_signed = plain_scalar(e->value) ? parse_integer(e->value.Scalar()) : std::nullopt;
      std::string_view text = as_signed ? std::string_view(e->value.Scalar()) : std::string_view();
      if (!text.empty() && text.front() == '+') text.remove_prefix(1);
      std::uint64_t value = 0;
      if (!as_signed) {
        wrong_type(seed, e->value, "an integer >= 0");
      } else if (*as_signed < 0) {
        fail(seed, "must be >= 0");
      } else if (std::from_chars(text.data(), text.data() + text.size(), value).ec != std::errc()) {
        fail(seed, "must be < 2^64");
      } else {
        scenario_.seed = value;
      }
    }
  }

  // --- time ----------------------------------------------------------------
  const Section time = open(top, "time", keys_of("time"));
  Field<double> dt = number(time, "dt", needs.dt);
  check(dt, dt.value > 0.0, "must be > 0");
  Field<long long> max_steps = integer(time, "max_steps", needs.max_steps, 1);
  model.dt = dt.value;
  model.max_steps = static_cast<int>(max_steps.value);

  // --- world ---------------------------------------------------------------
  load_world(top);

  // --- the method's parameters (read early: some set engine defaults) -------
  std::vector<std::string> method_keys;
  if (method) method_keys = load_method_params(top, *method);

  // --- swarm ---------------------------------------------------------------
  const Section swarm = open(top, "swarm", keys_of("swarm"));
  Field<long long> count = integer(swarm, "count", 0, 2, kMaxRobots);
  if (!count.given) {
    count.ok = false;
    if (swarm.ok) add_at("swarm.count", "required key missing (number of robots N, >= 2)");
  }
  Field<double> max_speed = number(swarm, "max_speed", needs.max_speed);
  check(max_speed, max_speed.value > 0.0, "must be > 0");
  Field<double> leader_max_speed = number(swarm, "leader_max_speed", 0.0);
  derive(leader_max_speed, max_speed.value, max_speed.ok);
  check(leader_max_speed, leader_max_speed.value > 0.0, "must be > 0");
  Field<double> body_radius = number(swarm, "body_radius", needs.body_radius);
  check(body_radius, body_radius.value >= 0.0, "must be >= 0");
  Field<double> sigma = number(swarm, "process_noise_sigma", needs.process_noise_sigma);
  check(sigma, sigma.value >= 0.0, "must be >= 0");
  model.process_noise_sigma = sigma.value;

  load_hardware(swarm, static_cast<int>(count.value), count.ok, needs);
  if (model.physics == Physics::Rigid && count.ok)
    if (const std::string problem = rigid_physics_problem(model); !problem.empty())
      add_at("world.physics", "rigid " + problem);

  // --- deployment ----------------------------------------------------------
  const Section deployment = open(swarm, "deployment", keys_of("swarm.deployment"));
  Field<Vec3> leader_start = vector(deployment, "leader", Vec3::Zero());
  Field<double> half_width = number(deployment, "follower_half_width", 0.0);
  if (half_width.given) check(half_width, half_width.value > 0.0, "must be > 0");
  Field<long long> max_redraws = integer(deployment, "max_redraws", 1000, 1);
  Field<std::string> region = choice(deployment, "region", "around_leader", {"around_leader", "periodic_box"},
                                     " (around_leader: the cube leader ± follower_half_width, redrawn until connected; "
                                     "periodic_box: uniform in world.periodic, no connectivity asked)");
  if (region.value == "periodic_box") {
    check(region, scenario_.model.world.periodic() != nullptr, "periodic_box needs world.periodic (the box to draw in)");
    model.deployment.region = DeploymentRegion::PeriodicBox;
  }
  // The default start is used only by a leader-based method without explicit
  // positions (then the leader starts at the last one, checked with the others);
  // a leaderless method's world may well cover the origin.
  const Section::Entry* written_positions = deployment.find("positions");
  if (leader_start.given || (needs.leader && (!written_positions || written_positions->value.IsNull())))
    check_clear(leader_start, body_radius.value, body_radius.ok);
  load_positions(deployment, static_cast<int>(count.value), count.ok, body_radius.value, body_radius.ok);
  load_velocities(deployment, static_cast<int>(count.value), count.ok, max_speed.value, max_speed.ok);
  model.deployment.leader_position = leader_start.value;
  model.deployment.follower_half_width = half_width.value;
  written_half_width_ = half_width.given;
  model.deployment.max_redraws = static_cast<int>(max_redraws.value);
  model.deployment.no_overlap =
      choice(deployment, "no_overlap", "false", {"true", "false"},
             " (true: a drawn robot is drawn again while its body overlaps one placed before it, up to max_redraws "
             "draws; written positions must not overlap)")
          .value == "true";
  if (!model.deployment.positions.empty()) {
    // Explicit positions list the leader last; a separate `leader:` must agree
    // so that no part of the library sees two different leader starts.
    const Vec3& last = model.deployment.positions.back();
    if (!leader_start.given)
      model.deployment.leader_position = last;
    else if (leader_start.ok && last != leader_start.value)
      fail(leader_start, fmt::format("differs from the leader's explicit position (last entry of positions) {}",
                                     format_vec(last)));
  }

  // --- comms ---------------------------------------------------------------
  const Section comms = open(top, "comms", keys_of("comms"));
  Field<long long> delay = integer(comms, "delay_steps", 0, 0);
  Field<double> loss = number(comms, "loss_probability", 0.0);
  check(loss, loss.value >= 0.0 && loss.value <= 1.0, "must be in [0, 1]");
  model.comms.delay_steps = static_cast<int>(delay.value);
  model.comms.loss_probability = loss.value;
  // Kim's acoustic links need line of sight (docs/method-b.md §B.2); Method A shares its state over a
  // network that walls do not stop (docs/method-a.md §A.2): MethodNeeds::line_of_sight.
  model.comms.line_of_sight =
      choice(comms, "line_of_sight", needs.line_of_sight ? "true" : "false", {"true", "false"}).value == "true";
  load_faults(top, static_cast<int>(count.value), count.ok, !needs.leader);
  load_metrics(top);

  // --- mission -------------------------------------------------------------
  const Section mission = open(top, "mission", keys_of("mission"));
  Field<Vec3> goal = vector(mission, "goal", Vec3::Zero());
  if (!goal.given && mission.ok && method && needs.goal_required)
    add_at("mission.goal", fmt::format("required when controller is {} ({} goal D, [x, y, z] in m)", method->name,
                                       needs.leader ? "the leader's" : "the"));
  // Only a written goal is used: a default is not checked.
  if (goal.given) check_clear(goal, body_radius.value, body_radius.ok);
  if (goal.given && goal.ok) model.mission.goal = goal.value;
  Field<double> tolerance = number(mission, "goal_tolerance", 0.0);
  derive(tolerance, leader_max_speed.value * dt.value, leader_max_speed.ok && dt.ok);
  check(tolerance, tolerance.value > 0.0, "must be > 0");
  model.mission.goal_tolerance = tolerance.value;
  Field<double> stall_timeout = number(mission, "stall_timeout", Mission{}.stall_timeout);
  check(stall_timeout, stall_timeout.value >= 0.0, "must be >= 0 (s; 0 = off)");
  model.mission.stall_timeout = stall_timeout.value;

  load_compare(top);

  if (method && needs.positions_required && count.ok && model.deployment.positions.empty() && swarm.ok)
    add_at("swarm.deployment.positions", fmt::format("required for {} (the start {} of every robot)", method->name,
                                                     planar_ ? "[x, y]" : "[x, y, z]"));

  // --- robots: equal, except the leader (the papers' u_N, the last robot) ----
  if (!count.ok || !method) return;
  const int n = static_cast<int>(count.value);
  model.robots.resize(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    RobotSpec& r = model.robots[static_cast<std::size_t>(i)];
    r.id = i;
    r.leader = needs.leader && i == n - 1;
    r.localised = needs.localisation == Localisation::All || (needs.localisation == Localisation::Leader && r.leader);
    r.max_speed = r.leader ? leader_max_speed.value : max_speed.value;
    r.body_radius = body_radius.value;
    r.kinematics = kinematics_;
    r.max_acceleration = max_acceleration_;
    r.planar = planar_motion_;
    r.wheel_base = wheel_base_;
    r.wheel_max_speed = wheel_max_speed_;
    r.sensing_range = r.comm_range = comm_range_;
    r.use_sonar_ring = sonar_ring_;
    r.sonar_range = sonar_ring_ ? 0.0 : ideal_range_;
    // Only a sonar-ring robot reads its ring (and model.json writes it): the
    // copy is a heap allocation per robot, 10^6 of them at swarm.count's bound.
    if (sonar_ring_) r.sonar_ring = ring_;
    r.occluded_by_robots = occlusion_;
    r.line_of_sight = line_of_sight_;
    r.body_height = body_height_;
    r.light_range = light_range_;
    r.light_occluded_by_robots = light_occlusion_;
  }
  if (method->resolve) method->resolve(model, method_keys);
  // The metrics' defaults follow the robots' resolved ranges; the model holds the values used.
  model.metrics.link_range = metrics_link_range(model);
  model.metrics.deviation_distance = metrics_deviation_distance(model);
  // Unwritten, the followers' cube is half the shortest link range wide: a
  // start whose neighbour graph is likely connected (docs/method-b.md §B.7: F_R / 2).
  if (!written_half_width_) {
    double link = kInfinity;
    for (const RobotSpec& r : model.robots) link = std::min(link, r.comm_range);
    model.deployment.follower_half_width = link / 2.0;
  }
  // Cross-field checks need sound inputs: they run once the method's section,
  // time and swarm read cleanly.
  const bool inputs_ok = std::none_of(issues_.begin(), issues_.end(), [&](const ScenarioIssue& i) {
    return i.key_path.rfind(method->name, 0) == 0 || i.key_path.rfind("time", 0) == 0 ||
           i.key_path.rfind("swarm", 0) == 0;
  });
  if (inputs_ok && method->check)
    method->check(model, [&](const std::string& path, const std::string& message) {
      // A defaulted value is named as such, as the loader's own checks do.
      std::string text = message;
      if (!scenario_.marks.count(path) && text.ends_with(")") && text.find("(got ") != std::string::npos)
        text.insert(text.size() - 1, " by default");
      add_at(path, text);
    });
}

namespace {

/// Records where each document of a stream starts; every other event is ignored.
class DocumentStarts final : public YAML::EventHandler {
 public:
  std::vector<YAML::Mark> marks;
  void OnDocumentStart(const YAML::Mark& mark) override { marks.push_back(mark); }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
  void OnAlias(const YAML::Mark&, YAML::anchor_t) override {}
  void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t, const std::string&) override {}
  void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {}
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {}
  void OnMapEnd() override {}
};

/// Reads the file's single document, or throws the parser's error at its position.
YAML::Node parse(std::string_view text, const std::string& file) {
  const std::string source(text);
  std::vector<YAML::Mark> starts;
  YAML::Node document;
  try {
    // Documents are counted with the event parser rather than YAML::LoadAll:
    // yaml-cpp 0.7 never consumes a ',' outside a flow collection (e.g. the
    // text ",") and reports an empty document there again and again, so
    // LoadAll would fill memory forever. A document starting where the last
    // one did is that stuck parser (found by fuzz/fuzz_scenario.cpp).
    std::istringstream stream(source);
    YAML::Parser parser(stream);
    DocumentStarts events;
    while (parser.HandleNextDocument(events)) {
      const std::vector<YAML::Mark>& m = events.marks;
      if (m.size() >= 2 && m[m.size() - 1].pos == m[m.size() - 2].pos) {
        const YAML::Mark& at = m.back();
        const bool known = mark_known(at);
        const bool comma = at.pos >= 0 && static_cast<std::size_t>(at.pos) < source.size() &&
                           source[static_cast<std::size_t>(at.pos)] == ',';
        throw ScenarioError({ScenarioIssue{file, known ? at.line + 1 : 0, known ? at.column + 1 : 0, "",
                                           comma ? "malformed YAML: unexpected ',' (commas separate items only "
                                                   "inside [ ] or { })"
                                                 : "malformed YAML: the parser cannot read past this point"}});
      }
    }
    starts = events.marks;
    if (starts.size() == 1) document = YAML::Load(source);
  } catch (const YAML::DeepRecursion& e) {
    // yaml-cpp's own guard against stack exhaustion; its message is only "bad file".
    const bool known = mark_known(e.mark);
    throw ScenarioError({ScenarioIssue{file, known ? e.mark.line + 1 : 0, known ? e.mark.column + 1 : 0, "",
                                       fmt::format("malformed YAML: lists and maps nested more than {} deep",
                                                   e.depth())}});
  } catch (const YAML::ParserException& e) {
    const bool known = mark_known(e.mark);
    throw ScenarioError({ScenarioIssue{file, known ? e.mark.line + 1 : 0, known ? e.mark.column + 1 : 0, "",
                                       fmt::format("malformed YAML: {}", e.msg)}});
  } catch (const YAML::Exception& e) {
    throw ScenarioError({ScenarioIssue{file, 0, 0, "", fmt::format("malformed YAML: {}", e.msg)}});
  }
  if (starts.size() > 1) {
    const YAML::Mark m = starts[1];
    const bool known = mark_known(m);
    throw ScenarioError({ScenarioIssue{file, known ? m.line + 1 : 0, known ? m.column + 1 : 0, "",
                                       fmt::format("expected one YAML document, found {}", starts.size())}});
  }
  return document;
}

}  // namespace

// ---------------------------------------------------------------------------
// Public entry points

YAML::Node parse_scenario_yaml(std::string_view text, const std::string& file) { return parse(text, file); }

Scenario load_scenario_node(const YAML::Node& root, const std::string& file, std::vector<std::string> overridden) {
  Scenario scenario;
  scenario.path = file;
  scenario.overridden = std::move(overridden);
  Loader loader(scenario);
  loader.load(root);
  std::vector<ScenarioIssue>& issues = loader.issues();
  // Overridden nodes carry marks into the --set text (or none), not into the
  // file: issues there are located at the option, and their marks are dropped.
  if (!scenario.overridden.empty()) {
    for (ScenarioIssue& issue : issues) {
      if (!under_override(scenario.overridden, issue.key_path)) continue;
      issue.option = "--set";
      issue.line = issue.column = 0;
    }
    std::erase_if(scenario.marks, [&](const auto& m) { return under_override(scenario.overridden, m.first); });
  }
  if (!issues.empty()) {
    // File order reads best; issues without a position (keys missing from a
    // missing section) go last.
    std::stable_sort(issues.begin(), issues.end(), [](const ScenarioIssue& a, const ScenarioIssue& b) {
      const auto key = [](const ScenarioIssue& i) { return std::make_pair(i.line == 0 ? INT_MAX : i.line, i.column); };
      return key(a) < key(b);
    });
    throw ScenarioError(std::move(issues));
  }
  return scenario;
}

}  // namespace detail

Scenario load_scenario_text(std::string_view yaml, const std::string& name) {
  return detail::load_scenario_node(detail::parse_scenario_yaml(yaml, name), name, {});
}

std::string read_scenario_file(const std::string& path) {
  const auto fail = [&](const std::string& message, int line = 0, int column = 0) {
    throw ScenarioError({ScenarioIssue{path, line, column, "", message}});
  };
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) fail("is a directory, not a scenario file");
  errno = 0;
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(fmt::format("cannot open file: {}", errno ? std::strerror(errno) : "unknown error"));
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) fail("cannot read file");
  std::string content = text.str();
  if (content.empty()) fail("the file is empty: a scenario is a YAML map of keys (name, controller, time, swarm, ...)");
  // A NUL byte never belongs in YAML text: say so, where, instead of letting
  // the parser quote binary bytes back.
  if (const auto nul = content.find('\0'); nul != std::string::npos) {
    const auto line_start = content.rfind('\n', nul);
    const int line = 1 + static_cast<int>(std::count(content.begin(), content.begin() + static_cast<std::ptrdiff_t>(nul), '\n'));
    const int column = static_cast<int>(nul - (line_start == std::string::npos ? 0 : line_start + 1)) + 1;
    fail("not a text file (a NUL byte): a scenario is a YAML text file", line, column);
  }
  return content;
}

Scenario load_scenario_file(const std::string& path) { return load_scenario_text(read_scenario_file(path), path); }

std::string shipped_scenario_dir() { return shipped_scenario_path().path.string(); }

std::vector<ShippedScenario> shipped_scenarios() {
  namespace fs = std::filesystem;
  std::vector<ShippedScenario> found;
  const fs::path root = shipped_scenario_dir();
  std::error_code ec;
  fs::recursive_directory_iterator it(root, fs::directory_options::skip_permission_denied, ec);
  if (ec) return found;
  for (const fs::recursive_directory_iterator end; it != end; it.increment(ec)) {
    if (ec) break;
    const fs::directory_entry& entry = *it;
    std::error_code file_ec;
    if (!entry.is_regular_file(file_ec) || entry.path().extension() != ".yaml") continue;
    std::ifstream in(entry.path(), std::ios::binary);
    if (!in) continue;
    std::ostringstream text;
    text << in.rdbuf();
    ShippedScenario s;
    s.path = fs::absolute(entry.path(), file_ec).lexically_normal().string();
    s.name = entry.path().lexically_relative(root).replace_extension().generic_string();
    // The description is only for listing; a file that does not parse is still
    // listed so that running it shows the loader's full error.
    try {
      const YAML::Node doc = YAML::Load(text.str());
      if (doc.IsMap() && doc["description"] && doc["description"].IsScalar())
        s.description = doc["description"].Scalar();
    } catch (const YAML::Exception&) {
    }
    found.push_back(std::move(s));
  }
  std::sort(found.begin(), found.end(),
            [](const ShippedScenario& a, const ShippedScenario& b) { return a.name < b.name; });
  return found;
}

std::vector<Vec3> draw_deployment(const Scenario& scenario, std::uint64_t seed) {
  try {
    return draw_deployment(scenario.model, seed);
  } catch (const ScenarioError& e) {
    // Same issues, located in the scenario's file.
    std::vector<ScenarioIssue> located;
    for (const ScenarioIssue& issue : e.issues()) located.push_back(scenario.issue_at(issue.key_path, issue.message));
    throw ScenarioError(std::move(located));
  }
}

}  // namespace flocksim
