#include "flocksim/params.hpp"

#include <fmt/format.h>

#include <cmath>

namespace flocksim {

namespace {

std::string num(double v) { return fmt::format("{}", v); }

/// Reads the values of a visited struct without changing them: table rows or range errors.
class Describer final : public ParamVisitor {
 public:
  std::vector<ParamRow> rows;
  std::vector<ParamField> fields;  // rows[i]'s declaration and numeric value
  std::vector<std::pair<std::string, std::string>> errors;

  void number(const ParamDoc& d, double& value) override {
    add(d, "number", num(value), value);
    check(d, value, num(value));
  }
  void integer(const ParamDoc& d, int& value) override {
    add(d, "integer", std::to_string(value), value);
    check(d, value, std::to_string(value));
  }
  void flag(const ParamDoc& d, bool& value, std::string_view off, std::string_view on) override {
    add(d, fmt::format("{}|{}", off, on), std::string(value ? on : off));
  }
  void choice(const ParamDoc& d, int& index, std::span<const std::string_view> names) override {
    std::string type;
    for (std::string_view n : names) {
      if (!type.empty()) type += '|';
      type.append(n);
    }
    const bool valid = index >= 0 && index < static_cast<int>(names.size());
    add(d, type, valid ? std::string(names[static_cast<std::size_t>(index)]) : std::to_string(index));
    if (!valid) errors.emplace_back(path(d), fmt::format("must be one of {} (got index {})", type, index));
  }
  void angle_deg(const ParamDoc& d, double& radians) override {
    const double deg = radians * 180.0 / 3.14159265358979323846;
    add(d, "number", num(deg), deg);
    check(d, deg, num(deg));
  }
  void point2(const ParamDoc& d, Eigen::Vector2d& value) override {
    add(d, "[x, y]", fmt::format("[{}, {}]", value.x(), value.y()));
  }
  void points2(const ParamDoc& d, std::vector<Eigen::Vector2d>& value) override {
    std::string text;
    for (const auto& p : value) text += fmt::format("{}[{}, {}]", text.empty() ? "" : ", ", p.x(), p.y());
    add(d, "[[x, y], ...]", "[" + text + "]");
  }
  void section(const ParamDoc& d, bool& present, const std::function<void(ParamVisitor&)>& fields) override {
    add(d, "map", present ? "given" : "absent");
    prefix_.push_back(std::string(d.key));
    // Rows list every key; ranges are checked only where the section is in force.
    const std::size_t before = errors.size();
    fields(*this);
    if (!present) errors.resize(before);
    prefix_.pop_back();
  }

 private:
  std::string path(const ParamDoc& d) const {
    std::string p;
    for (const auto& s : prefix_) p += s + ".";
    return p + std::string(d.key);
  }
  void add(const ParamDoc& d, std::string type, std::string value, std::optional<double> number = {}) {
    std::string range = range_text(d);
    if (range.rfind("must be ", 0) == 0) range = range.substr(8);
    fields.push_back(ParamField{d, type, number});
    rows.push_back(ParamRow{path(d), std::move(type), std::string(d.unit), std::move(value), std::move(range),
                            std::string(d.doc)});
  }
  void check(const ParamDoc& d, double value, const std::string& text) {
    if (!std::isfinite(value))
      errors.emplace_back(path(d), fmt::format("must be a finite number (got {})", text));
    else if (!in_range(d, value))
      errors.emplace_back(path(d), fmt::format("{}{} (got {})", range_text(d), d.note, text));
  }
  std::vector<std::string> prefix_;
};

}  // namespace

std::string range_text(const ParamDoc& d) {
  const bool lo = std::isfinite(d.min), hi = std::isfinite(d.max);
  if (lo && hi)
    return fmt::format("must be in {}{}, {}{}", d.min_open ? "(" : "[", num(d.min), num(d.max), d.max_open ? ")" : "]");
  if (lo) return fmt::format("must be {} {}", d.min_open ? ">" : ">=", num(d.min));
  if (hi) return fmt::format("must be {} {}", d.max_open ? "<" : "<=", num(d.max));
  return {};
}

bool in_range(const ParamDoc& d, double v) {
  if (d.min_open ? !(v > d.min) : !(v >= d.min)) return false;
  if (d.max_open ? !(v < d.max) : !(v <= d.max)) return false;
  return true;
}

std::vector<ParamRow> param_rows(const std::function<void(ParamVisitor&)>& visit) {
  Describer d;
  visit(d);
  return d.rows;
}

std::vector<std::pair<std::string, std::string>> param_range_errors(const std::function<void(ParamVisitor&)>& visit) {
  Describer d;
  visit(d);
  return d.errors;
}

std::optional<ParamField> find_param(const std::function<void(ParamVisitor&)>& visit, std::string_view key) {
  Describer d;
  visit(d);
  for (std::size_t i = 0; i < d.rows.size(); ++i)
    if (d.rows[i].key == key) return d.fields[i];
  return std::nullopt;
}

}  // namespace flocksim
