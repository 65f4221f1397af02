// Internal to src/scenario: the scenario loader's parts. The typed-YAML toolkit
// (Field, Section, the Loader's readers and reporting) and the key schema live
// here; each section of a scenario file is read in its own file (world_section,
// faults_section, robots_section, method_section), and scenario.cpp runs them in
// order. The entry points other code calls are in loader.hpp.
#pragma once

#include "flocksim/suggest.hpp"

#include <fmt/core.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <climits>
#include <cmath>
#include <cstddef>
#include <initializer_list>
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

#include "flocksim/engine_params.hpp"
#include "flocksim/registry.hpp"
#include "flocksim/scenario.hpp"
#include "flocksim/sensing.hpp"

namespace flocksim::detail {

// ---------------------------------------------------------------------------
// Small helpers (yaml_fields.cpp)


inline std::string join(const std::vector<std::string>& words) {
  std::string out;
  for (const auto& w : words) out += (out.empty() ? "" : ", ") + w;
  return out;
}

inline std::string child(const std::string& path, std::string_view key) {
  return path.empty() ? std::string(key) : path + "." + std::string(key);
}

inline std::string indexed(const std::string& path, std::size_t i) { return fmt::format("{}[{}]", path, i); }

inline std::string format_number(double v) { return fmt::format("{}", v); }

inline std::string format_vec(const Vec3& v) {
  return fmt::format("[{}, {}, {}]", format_number(v.x()), format_number(v.y()), format_number(v.z()));
}

/// A scalar as quoted in messages, shortened so one bad value cannot flood them.
std::string quote(const std::string& text);

/// What a node holds, for "expected X, got Y" messages.
std::string describe(const YAML::Node& node);

/// A plain (unquoted) scalar: quoted values are strings in YAML, so `dt: "1"`
/// is a type error rather than silently a number.
inline bool plain_scalar(const YAML::Node& node) { return node.IsScalar() && node.Tag() != "!"; }

/// A decimal number; one beyond double's range comes back as ±inf (or the
/// underflowed value) so the caller can say "finite" rather than "number".
std::optional<double> parse_double(std::string_view text);

/// An integer; one too large for `long long` saturates so range checks report it.
std::optional<long long> parse_integer(std::string_view text);

inline bool mark_known(const YAML::Mark& m) { return m.line >= 0 && m.column >= 0; }

/// A value read from the file (or its default), with what is needed to report
/// a later range or cross-field check at the right place.
template <class T>
struct Field {
  std::string path;
  T value{};
  bool given = false;   ///< written in the file
  bool ok = true;       ///< parsed and passed its checks (a default is ok unless a base was bad)
  std::string text;     ///< as written, for "(got ...)"
  int line = 0;         ///< 1-based position of the value, 0 if defaulted
  int column = 0;
};

/// One map level of the document, with its keys checked against the schema.
struct Section {
  std::string path;
  bool ok = true;  ///< false if the value was not a map (already reported): its missing keys are not re-reported
  struct Entry {
    YAML::Node key;
    YAML::Node value;
  };
  std::vector<std::pair<std::string, Entry>> entries;

  const Entry* find(std::string_view key) const {
    for (const auto& [name, entry] : entries)
      if (name == key) return &entry;
    return nullptr;
  }
};

inline constexpr long long kMaxRobots = 1'000'000;

/// The keys of every map section, so each level is checked against one list
/// and a key written in the wrong section can be pointed to its right place.
using Schema = std::vector<std::pair<std::string, std::vector<std::string>>>;

// ---------------------------------------------------------------------------
// The key schema (schema.cpp)

/// The keys of every map section, engine and methods: rebuilt when a method is registered.
const Schema& schema();

/// The keys of the map section at `section` ("" is the top level), empty if there is none.
const std::vector<std::string>& keys_of(std::string_view section);

/// Where a key of this name is valid ("leader_flocking.follower_range"), or "".
std::string home_of(std::string_view key);

/// Why `key_path` (dotted, with [i] indexes) cannot be a `compare.<method>` override
/// of `method`, or "" when it names a scenario key (compare_section.cpp).
std::string compare_key_problem(const std::string& key_path, const std::string& method);

/// The steps of a dotted key path: map keys, and "[]" for a list index; nullopt if malformed.
std::optional<std::vector<std::string>> key_path_steps(const std::string& key_path);

// ---------------------------------------------------------------------------
// The loader: reporting and readers here and in yaml_fields.cpp, one section per file

class Loader {
 public:
  explicit Loader(Scenario& scenario) : scenario_(scenario) {}

  std::vector<ScenarioIssue>& issues() { return issues_; }

  void load(const YAML::Node& root);

 private:
  // --- reporting ---------------------------------------------------------

  void add(int line, int column, std::string path, std::string message) {
    issues_.push_back(ScenarioIssue{scenario_.path, line, column, std::move(path), std::move(message)});
  }
  void add(const YAML::Mark& mark, std::string path, std::string message) {
    if (mark_known(mark))
      add(mark.line + 1, mark.column + 1, std::move(path), std::move(message));
    else
      add_at(std::move(path), std::move(message));
  }
  /// At the key path's recorded mark or its nearest written parent.
  void add_at(std::string path, std::string message) {
    issues_.push_back(scenario_.issue_at(path, std::move(message)));
  }
  void record(const std::string& path, const YAML::Mark& mark) {
    if (mark_known(mark)) scenario_.marks.emplace(path, std::make_pair(mark.line + 1, mark.column + 1));
  }

  /// Where to point for a problem with `value`: the value itself when it sits on
  /// the key's line (a scalar or flow collection), else the key — yaml-cpp marks
  /// an empty value or a block collection at the following line.
  static YAML::Mark value_mark(const Section::Entry& e) {
    const YAML::Mark v = e.value.Mark();
    const YAML::Mark k = e.key.Mark();
    if (!mark_known(k)) return v;
    if (e.value.IsNull() || !mark_known(v)) return k;
    if (e.value.IsScalar() || v.line == k.line) return v;
    return k;
  }

  /// Marks `f` bad and reports `message` at its value (or its section if defaulted).
  template <class T>
  void report(Field<T>& f, std::string message) {
    f.ok = false;
    if (f.line > 0)
      add(f.line, f.column, f.path, std::move(message));
    else
      add_at(f.path, std::move(message));
  }
  /// Same, appending the offending value: "must be > 0 (got -1)".
  template <class T>
  void fail(Field<T>& f, std::string_view message) {
    const std::string got = f.given ? f.text : fmt::format("{} by default", f.text);
    report(f, fmt::format("{} (got {})", message, got));
  }
  /// A range or cross-field check; skipped when the value is already known bad.
  template <class T>
  void check(Field<T>& f, bool condition, std::string_view message) {
    if (f.ok && !condition) fail(f, message);
  }

  /// A string that must be one of `options` (the first is not the default unless passed as it).
  Field<std::string> choice(const Section& s, std::string_view key, std::string fallback,
                            std::initializer_list<std::string_view> options, std::string_view note = {}) {
    Field<std::string> f = string(s, key, std::move(fallback));
    if (f.ok && std::find(options.begin(), options.end(), f.value) == options.end()) {
      std::vector<std::string> quoted;
      for (std::string_view o : options) quoted.push_back(fmt::format("'{}'", o));
      fail(f, fmt::format("must be one of {}{}", join(quoted), note));
    }
    return f;
  }

  /// A key that must be written (unless its section is already reported bad).
  template <class T>
  void require(Field<T>& f, const Section& s, std::string_view what) {
    if (!f.given && s.ok) report(f, fmt::format("required key missing ({})", what));
    f.ok = f.ok && f.given;
  }

  // --- structure ---------------------------------------------------------

  /// Opens the map at `node` (absent or empty → no entries), records the marks of
  /// its keys and reports keys that are not in `keys`, duplicated, or not names.
  Section open(const YAML::Node& node, const YAML::Mark& where, const std::string& path,
               const std::vector<std::string>& keys) {
    Section section{path, true, {}};
    if (!node.IsDefined() || node.IsNull()) return section;
    if (!node.IsMap()) {
      add(where, path, fmt::format("expected a map with keys {}, got {}", join(keys), describe(node)));
      section.ok = false;
      return section;
    }
    for (auto it = node.begin(); it != node.end(); ++it) {
      const YAML::Node key = it->first;
      if (!key.IsScalar()) {
        add(key.Mark(), path, fmt::format("expected a key name, got {}", describe(key)));
        continue;
      }
      const std::string name = key.Scalar();
      const std::string key_path = child(path, name);
      if (std::find(keys.begin(), keys.end(), name) == keys.end()) {
        std::string message = fmt::format("unknown key '{}'", name);
        if (const auto hint = suggest(name, keys))
          message += fmt::format(" (did you mean '{}'?)", *hint);
        else if (const auto home = home_of(name); !home.empty())
          message += fmt::format(" (it belongs in another section: {})", home);
        else
          message += fmt::format(" (expected one of: {})", join(keys));
        add(key.Mark(), key_path, std::move(message));
        continue;
      }
      if (const Section::Entry* first = section.find(name)) {
        const YAML::Mark m = first->key.Mark();
        add(key.Mark(), key_path, fmt::format("duplicate key '{}' (first given at line {})", name, m.line + 1));
        continue;
      }
      record(key_path, key.Mark());
      section.entries.emplace_back(name, Section::Entry{key, it->second});
    }
    return section;
  }

  Section open(const Section& parent, std::string_view key, const std::vector<std::string>& keys) {
    const std::string path = child(parent.path, key);
    if (const Section::Entry* e = parent.find(key)) return open(e->value, value_mark(*e), path, keys);
    return Section{path, true, {}};
  }

  // --- scalar fields -----------------------------------------------------

  /// Starts a field: the default, or the written value's text and position.
  /// Returns the entry when the key was written.
  template <class T>
  const Section::Entry* start(const Section& s, std::string_view key, T fallback, Field<T>& f) {
    f.path = child(s.path, key);
    f.value = fallback;
    const Section::Entry* e = s.find(key);
    if (!e) {
      if constexpr (std::is_arithmetic_v<T>) f.text = format_number(static_cast<double>(fallback));
      return nullptr;
    }
    f.given = true;
    f.text = e->value.IsScalar() ? e->value.Scalar() : describe(e->value);
    const YAML::Mark m = value_mark(*e);
    if (mark_known(m)) {
      f.line = m.line + 1;
      f.column = m.column + 1;
    }
    return e;
  }

  /// Reports a value of the wrong kind at the field's position.
  template <class T>
  void wrong_type(Field<T>& f, const YAML::Node& value, std::string_view expected) {
    report(f, fmt::format("expected {}, got {}", expected, describe(value)));
  }

  /// Gives a key whose default depends on other keys its resolved value; the
  /// default is only as good as the keys it came from.
  static void derive(Field<double>& f, double value, bool bases_ok) {
    if (f.given) return;
    f.value = value;
    f.text = format_number(value);
    f.ok = bases_ok;
  }

  Field<double> number(const Section& s, std::string_view key, double fallback) {
    Field<double> f;
    const Section::Entry* e = start(s, key, fallback, f);
    if (!e) return f;
    const std::optional<double> v = plain_scalar(e->value) ? parse_double(e->value.Scalar()) : std::nullopt;
    if (!v) {
      wrong_type(f, e->value, "a number");
    } else if (!std::isfinite(*v)) {
      wrong_type(f, e->value, "a finite number");
    } else {
      f.value = *v;
      declared_range(f);
    }
    return f;
  }

  /// Checks a written value against the range its key declares in
  /// engine_params() (nothing for a key declared elsewhere, e.g. a method's).
  template <class T>
  void declared_range(Field<T>& f) {
    if (!f.ok || !f.given) return;
    const EngineParam* p = find_engine_param(f.path);
    if (p && !in_range(p->doc, static_cast<double>(f.value))) fail(f, range_message(p->doc, static_cast<double>(f.value)));
  }
  /// "must be > 0" for a value below a bound of 0 (a sign needs no reason);
  /// otherwise the whole range and the reason for it: "must be in (0, 10] (s; ...)".
  static std::string range_message(const ParamDoc& d, double v) {
    const bool below = d.min_open ? !(v > d.min) : !(v >= d.min);
    if (below && d.min == 0.0) return fmt::format("must be {} 0", d.min_open ? ">" : ">=");
    return fmt::format("{}{}", range_text(d), d.note);
  }
  /// The same for one number of a vector or list at `path` (its item path);
  /// an undeclared vector is a position, bounded as one. Returns the message, or "".
  static std::string declared_item_range(const std::string& path, double x, bool list) {
    static const ParamDoc kPoint{.key = "", .unit = "m", .doc = "", .min = -kMaxScenarioCoordinate,
                                 .max = kMaxScenarioCoordinate,
                                 .note = " (m; a world wider than 1000 km is a typo, and the engine stops a run beyond 1e9 m)"};
    const EngineParam* p = find_engine_param(path);
    const ParamDoc& d = p ? p->doc : kPoint;
    if (!p && list) return {};
    return in_range(d, x) ? std::string() : fmt::format("{} (got {})", range_message(d, x), format_number(x));
  }

  /// An integer in [min, max] (the bounds also keep it inside `int`).
  Field<long long> integer(const Section& s, std::string_view key, long long fallback, long long min,
                           long long max = INT_MAX) {
    Field<long long> f;
    const Section::Entry* e = start(s, key, fallback, f);
    if (!e) return f;
    const std::optional<long long> v = plain_scalar(e->value) ? parse_integer(e->value.Scalar()) : std::nullopt;
    if (!v) {
      wrong_type(f, e->value, "an integer");
      return f;
    }
    f.value = *v;
    check(f, f.value >= min, fmt::format("must be >= {}", min));
    check(f, f.value <= max, fmt::format("must be <= {}", max));
    declared_range(f);
    return f;
  }

  Field<std::string> string(const Section& s, std::string_view key, std::string fallback) {
    Field<std::string> f;
    const Section::Entry* e = start(s, key, fallback, f);
    if (!e) {
      f.text = f.value;
      return f;
    }
    if (!e->value.IsScalar())
      wrong_type(f, e->value, "a string");
    else
      f.text = f.value = e->value.Scalar();
    return f;
  }

  /// [x, y, z] at `node`; element errors name `path[i]`.
  /// [x, y, z] at `node` ([x, y] with z = 0 too in a planar scenario); element errors name `path[i]`.
  std::optional<Vec3> vec3(const YAML::Node& node, const YAML::Mark& where, const std::string& path,
                           bool force_2d = false) {
    const bool size_ok = node.IsSequence() && (force_2d ? node.size() == 2
                                                        : node.size() == 3 || (planar_ && node.size() == 2));
    if (!size_ok) {
      add(where, path,
          fmt::format("expected a list of {}, got {}",
                      force_2d ? "2 numbers [x, y]" : planar_ ? "2 or 3 numbers [x, y(, z)]" : "3 numbers [x, y, z]",
                      describe(node)));
      return std::nullopt;
    }
    Vec3 v = Vec3::Zero();
    bool ok = true;
    for (std::size_t i = 0; i < node.size(); ++i) {
      const YAML::Node item = node[i];
      const std::string item_path = indexed(path, i);
      record(item_path, item.Mark());
      const std::optional<double> x = plain_scalar(item) ? parse_double(item.Scalar()) : std::nullopt;
      if (!x || !std::isfinite(*x)) {
        add(mark_known(item.Mark()) && !item.IsNull() ? item.Mark() : where, item_path,
            fmt::format("expected a {}number, got {}", x ? "finite " : "", describe(item)));
        ok = false;
        continue;
      }
      if (std::string bad = declared_item_range(path, *x, false); !bad.empty()) {
        add(mark_known(item.Mark()) ? item.Mark() : where, item_path, std::move(bad));
        ok = false;
        continue;
      }
      v[static_cast<int>(i)] = *x;
    }
    if (!ok) return std::nullopt;
    return v;
  }

  Field<Vec3> vector(const Section& s, std::string_view key, const Vec3& fallback, bool force_2d = false) {
    Field<Vec3> f;
    const Section::Entry* e = start(s, key, fallback, f);
    if (!e) {
      f.text = format_vec(fallback);
      return f;
    }
    if (const auto v = vec3(e->value, value_mark(*e), f.path, force_2d)) {
      f.value = *v;
      f.text = format_vec(*v);
    } else {
      f.ok = false;
    }
    return f;
  }

  // --- sections ------------------------------------------------------------

  void load_world(const Section& top);
  void load_faults(const Section& top, int count, bool count_ok, bool leaderless);
  /// Reports at `path` a drift gradient whose Euler map grows positions past kMaxDriftGrowth in max_steps.
  void check_drift_growth(const std::string& path);
  void load_metrics(const Section& top);
  /// A robot id at `key` of `s`: an integer in [0, count) or "leader" (Method B's N − 1).
  Field<long long> robot_id(const Section& s, std::string_view key, int count, bool count_ok, bool leaderless);
  /// A list of [x, y] points at `key` of `s` (polygon vertices, waypoints); nullopt if bad.
  std::optional<std::vector<Eigen::Vector2d>> points2d(const Section& s, std::string_view key, bool required);
  /// The list of numbers at `key` (degrees lists); nullopt if absent or bad.
  std::optional<std::vector<double>> numbers(const Section& s, std::string_view key);
  /// The method's `<name>:` section through its parameters' visit(); returns the keys written.
  std::vector<std::string> load_method_params(const Section& top, const MethodInfo& method);
  /// The `compare:` section (per-method overrides for `flocksim compare`): checked, not used by a run.
  void load_compare(const Section& top);
  /// Robot hardware and sensors (swarm.kinematics, sonar_ring, ...) and initial headings, for every method.
  void load_hardware(const Section& swarm, int count, bool count_ok, const MethodNeeds& needs);
  class ParamReader;
  void load_positions(const Section& deployment, int count, bool count_ok, double body_radius,
                      bool body_radius_ok);
  /// swarm.deployment.velocities: one start velocity per robot (a peer's exact state), m/s.
  void load_velocities(const Section& deployment, int count, bool count_ok, double max_speed, bool max_speed_ok);
  /// Reports the point `f` when it is inside, or within `body_radius` of, an obstacle.
  void check_clear(Field<Vec3>& f, double body_radius, bool body_radius_ok);
  std::string obstacle_name(int world_index) const {
    const auto i = static_cast<std::size_t>(world_index);
    return i < obstacle_paths_.size() ? obstacle_paths_[i] : fmt::format("obstacle {}", world_index);
  }

  Scenario& scenario_;
  std::vector<ScenarioIssue> issues_;
  std::vector<std::string> obstacle_paths_;  ///< key path of each World obstacle (in World order)
  bool planar_ = false;                      ///< a 2D method: points may be written [x, y]
  std::string method_section_;               ///< the method's section name, while its parameters are read
  bool written_half_width_ = false;          ///< swarm.deployment.follower_half_width was given
  // Read by load_hardware, applied to the robots once they exist.
  Kinematics kinematics_ = Kinematics::Holonomic;
  double wheel_base_ = 0.28, wheel_max_speed_ = 0.75, comm_range_ = 10.0, ideal_range_ = 5.0;
  bool sonar_ring_ = false;
  SonarRingSpec ring_;
  bool occlusion_ = false;  // swarm.occlusion: robots
  bool line_of_sight_ = true;  // swarm.line_of_sight
  double body_height_ = kInfinity, light_range_ = kInfinity;  // swarm.body_height, swarm.light_sensor.range, m
  bool light_occlusion_ = false;  // swarm.light_sensor.occlusion: robots
  double max_acceleration_ = kInfinity;      ///< swarm.max_acceleration, m/s²
  bool planar_motion_ = false;               ///< swarm.planar
};

}  // namespace flocksim::detail
