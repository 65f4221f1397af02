// Self-describing parameters: a struct lists its fields once, through visit(),
// and the scenario loader, range checks, `flocksim list --params`, model.json,
// the fuzz dictionary and the docs' tables are all derived from that list
// (the pattern of Drake's Serialize(Archive*) config structs).
#pragma once

#include <Eigen/Core>
#include <functional>
#include <initializer_list>
#include <limits>
#include <memory>
#include <optional>
#include <stdexcept>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace flocksim {

/// One parameter's description: its key, unit, one line of doc and valid range.
struct ParamDoc {
  std::string_view key;   ///< YAML key inside the method's section
  std::string_view unit;  ///< "m", "s", "1/s", "steps", "" for dimensionless
  std::string_view doc;   ///< one line, with the paper's symbol and equation where it has one
  double min = -std::numeric_limits<double>::infinity();  ///< lower bound (numbers, integers)
  double max = std::numeric_limits<double>::infinity();   ///< upper bound
  bool min_open = false;  ///< true: value > min; false: value >= min
  bool max_open = false;  ///< true: value < max; false: value <= max
  std::string_view note = {};  ///< appended to a range message, e.g. " (0: never)"
};

/// Range shorthands for ParamDoc designated initialisers.
inline ParamDoc positive(ParamDoc d) { return d.min = 0.0, d.min_open = true, d; }
inline ParamDoc non_negative(ParamDoc d) { return d.min = 0.0, d.min_open = false, d; }

/// "must be > 0", "must be in (0, 1]", … for `d`'s range; empty if unbounded.
std::string range_text(const ParamDoc& d);
/// True if `v` lies in `d`'s range.
bool in_range(const ParamDoc& d, double v);

/// Receives every field of a parameter struct, in order. A reader writes the
/// fields (YAML), a writer reads them (JSON, tables), a checker tests ranges.
class ParamVisitor {
 public:
  virtual ~ParamVisitor() = default;
  virtual void number(const ParamDoc& d, double& value) = 0;
  virtual void integer(const ParamDoc& d, int& value) = 0;
  /// A two-valued key, written as `off` or `on`.
  virtual void flag(const ParamDoc& d, bool& value, std::string_view off, std::string_view on) = 0;
  /// One of `names`; `index` is the position of the value in `names`.
  virtual void choice(const ParamDoc& d, int& index, std::span<const std::string_view> names) = 0;
  /// An angle written in degrees and held in radians (`key` ends in _deg).
  virtual void angle_deg(const ParamDoc& d, double& radians) = 0;
  /// A point [x, y], m.
  virtual void point2(const ParamDoc& d, Eigen::Vector2d& value) = 0;
  /// A list of points [[x, y], ...], m.
  virtual void points2(const ParamDoc& d, std::vector<Eigen::Vector2d>& value) = 0;
  /// An optional sub-map: `present` says whether it is given; `fields` visits its keys.
  virtual void section(const ParamDoc& d, bool& present, const std::function<void(ParamVisitor&)>& fields) = 0;
};

/// A flag written on/off.
inline void visit_on_off(ParamVisitor& v, const ParamDoc& d, bool& value) { v.flag(d, value, "off", "on"); }

/// An enum `E` whose enumerators are 0..names.size()-1 in the order of `names`.
template <class E>
void visit_choice(ParamVisitor& v, const ParamDoc& d, E& value, std::initializer_list<std::string_view> names) {
  int index = static_cast<int>(value);
  v.choice(d, index, std::span<const std::string_view>(names.begin(), names.size()));
  value = static_cast<E>(index);
}

/// One row of a parameter table: what `flocksim list --params` and the docs print.
struct ParamRow {
  std::string key;    ///< dotted inside the section, e.g. "c_agent.speed"
  std::string type;   ///< "number", "integer", "on|off", "paper|symmetric", "[x, y]", ...
  std::string unit;
  std::string value;  ///< the value in the visited struct (its default when visiting defaults)
  std::string range;  ///< "> 0", "(0, 1]", "" if any
  std::string doc;
};
/// Every field of the struct `visit` describes, as table rows.
std::vector<ParamRow> param_rows(const std::function<void(ParamVisitor&)>& visit);
/// Every range violation of the visited values, as (key, "must be > 0 (got -1)").
std::vector<std::pair<std::string, std::string>> param_range_errors(const std::function<void(ParamVisitor&)>& visit);

/// One field of a visited struct, found by its dotted key (find_param).
struct ParamField {
  ParamDoc doc;                 ///< its declaration: unit, range
  std::string type;             ///< as ParamRow::type
  std::optional<double> value;  ///< numbers and integers (angles in degrees); empty for other types
};
/// The field at dotted `key` ("c_agent.speed") of the struct `visit` describes; empty if it has none.
std::optional<ParamField> find_param(const std::function<void(ParamVisitor&)>& visit, std::string_view key);

}  // namespace flocksim

namespace flocksim {

/// A method's parameter struct behind one value type: the Model holds it without
/// naming the method. `P` is any copyable struct with `void visit(ParamVisitor&)`.
class AnyParams {
 public:
  AnyParams() = default;
  template <class P>
  static AnyParams of(P params) {
    AnyParams a;
    a.holder_ = std::make_unique<Holder<P>>(std::move(params));
    return a;
  }
  AnyParams(const AnyParams& o) : holder_(o.holder_ ? o.holder_->clone() : nullptr) {}
  AnyParams(AnyParams&&) noexcept = default;
  AnyParams& operator=(const AnyParams& o) {
    if (this != &o) holder_ = o.holder_ ? o.holder_->clone() : nullptr;
    return *this;
  }
  AnyParams& operator=(AnyParams&&) noexcept = default;

  bool empty() const { return !holder_; }
  /// The parameters as `P`; throws std::logic_error if they are another type.
  template <class P>
  P& get() {
    auto* h = dynamic_cast<Holder<P>*>(holder_.get());
    if (!h) throw std::logic_error("AnyParams: the model's method parameters are not of the requested type");
    return h->value;
  }
  template <class P>
  const P& get() const {
    return const_cast<AnyParams*>(this)->get<P>();
  }
  /// Visits every field (nothing when empty).
  void visit(ParamVisitor& v) {
    if (holder_) holder_->visit(v);
  }

 private:
  struct Base {
    virtual ~Base() = default;
    virtual std::unique_ptr<Base> clone() const = 0;
    virtual void visit(ParamVisitor& v) = 0;
  };
  template <class P>
  struct Holder final : Base {
    explicit Holder(P p) : value(std::move(p)) {}
    std::unique_ptr<Base> clone() const override { return std::make_unique<Holder>(value); }
    void visit(ParamVisitor& v) override { value.visit(v); }
    P value;
  };
  std::unique_ptr<Base> holder_;
};

}  // namespace flocksim
