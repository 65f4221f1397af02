// A tuning objective: an arithmetic expression over a batch's summary figures
// (the columns of sweep.csv), parsed once and evaluated per trial (docs/tune.md).
#pragma once

#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace flocksim {

/// A malformed objective: the message names the column (1-based) and what was expected.
class ObjectiveError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// A parsed expression. Grammar: numbers, variable names, + - * / ^ (right
/// associative), unary -, parentheses, comparisons < <= > >= (1 or 0), and the
/// functions min, max, abs, sqrt, exp, log, pow, clamp(x, lo, hi) and
/// ifnull(x, y) (y where x is undefined). An undefined figure is NaN inside,
/// so a result that depends on one is undefined unless ifnull() replaces it.
class Objective {
 public:
  /// Parses `text`; every name must be in `variables` (throws ObjectiveError,
  /// with a suggestion for a misspelt name, otherwise).
  Objective(std::string text, const std::vector<std::string>& variables);
  ~Objective();
  Objective(const Objective&);
  Objective& operator=(const Objective&);
  /// The value for `values` (by variable name; a missing name or NaN is undefined). NaN when undefined.
  double evaluate(const std::map<std::string, double>& values) const;
  const std::string& text() const { return text_; }
  /// The variable names the expression uses, sorted.
  std::vector<std::string> names() const;

  struct Node;

 private:
  std::string text_;
  std::shared_ptr<const Node> root_;
};

}  // namespace flocksim
