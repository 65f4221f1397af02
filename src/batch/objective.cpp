// The objective expression of `flocksim tune`: a small recursive-descent parser
// (Debian has no muparser development package on this base; the grammar is ten
// rules). Nodes are immutable, so an Objective is shared between threads freely.
#include "flocksim/objective.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <set>

#include "flocksim/suggest.hpp"

namespace flocksim {

struct Objective::Node {
  enum Kind { Number, Variable, Negate, Binary, Call } kind = Number;
  double number = 0.0;
  std::string name;  // variable, operator or function
  std::vector<std::shared_ptr<const Node>> args;
};

namespace {

using NodePtr = std::shared_ptr<const Objective::Node>;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct Function {
  const char* name;
  std::size_t arity;
};
constexpr Function kFunctions[] = {{"min", 2},  {"max", 2}, {"abs", 1},   {"sqrt", 1},
                                   {"exp", 1},  {"log", 1}, {"pow", 2},   {"clamp", 3},
                                   {"ifnull", 2}};

class Parser {
 public:
  Parser(std::string_view text, const std::vector<std::string>& variables) : text_(text), variables_(variables) {}

  NodePtr parse() {
    NodePtr n = comparison();
    skip();
    if (pos_ < text_.size()) fail(fmt::format("unexpected '{}'", text_[pos_]));
    return n;
  }

 private:
  [[noreturn]] void fail(const std::string& what) const {
    throw ObjectiveError(fmt::format("--objective '{}': column {}: {}", text_, pos_ + 1, what));
  }
  void skip() {
    while (pos_ < text_.size() && std::isspace(static_cast<unsigned char>(text_[pos_]))) ++pos_;
  }
  bool eat(std::string_view token) {
    skip();
    if (text_.substr(pos_, token.size()) != token) return false;
    pos_ += token.size();
    return true;
  }
  static NodePtr binary(std::string op, NodePtr a, NodePtr b) {
    auto n = std::make_shared<Objective::Node>();
    n->kind = Objective::Node::Binary;
    n->name = std::move(op);
    n->args = {std::move(a), std::move(b)};
    return n;
  }
  NodePtr comparison() {
    NodePtr left = sum();
    for (const char* op : {"<=", ">=", "<", ">"})
      if (eat(op)) return binary(op, left, sum());
    return left;
  }
  NodePtr sum() {
    NodePtr left = product();
    while (true) {
      if (eat("+")) left = binary("+", left, product());
      else if (eat("-")) left = binary("-", left, product());
      else return left;
    }
  }
  NodePtr product() {
    NodePtr left = unary();
    while (true) {
      if (eat("*")) left = binary("*", left, unary());
      else if (eat("/")) left = binary("/", left, unary());
      else return left;
    }
  }
  NodePtr unary() {
    if (eat("-")) {
      auto n = std::make_shared<Objective::Node>();
      n->kind = Objective::Node::Negate;
      n->args = {unary()};
      return n;
    }
    if (eat("+")) return unary();
    return power();
  }
  NodePtr power() {
    NodePtr base = primary();
    if (eat("^")) return binary("^", base, unary());  // right associative: 2^-1, 2^3^2 = 2^9
    return base;
  }
  NodePtr primary() {
    skip();
    if (pos_ >= text_.size()) fail("expected a number, a name or '(' at the end");
    const char c = text_[pos_];
    if (eat("(")) {
      NodePtr n = comparison();
      if (!eat(")")) fail("expected ')'");
      return n;
    }
    if (std::isdigit(static_cast<unsigned char>(c)) || c == '.') {
      const std::string rest(text_.substr(pos_));
      char* end = nullptr;
      const double v = std::strtod(rest.c_str(), &end);
      if (end == rest.c_str() || !std::isfinite(v)) fail("malformed number");
      pos_ += static_cast<std::size_t>(end - rest.c_str());
      auto n = std::make_shared<Objective::Node>();
      n->number = v;
      return n;
    }
    if (std::isalpha(static_cast<unsigned char>(c)) || c == '_') {
      const std::size_t start = pos_;
      while (pos_ < text_.size() && (std::isalnum(static_cast<unsigned char>(text_[pos_])) || text_[pos_] == '_')) ++pos_;
      std::string name(text_.substr(start, pos_ - start));
      if (eat("(")) return call(std::move(name), start);
      if (std::find(variables_.begin(), variables_.end(), name) == variables_.end()) {
        pos_ = start;
        const auto near = suggest(name, variables_);
        fail(fmt::format("unknown figure '{}'{}", name,
                         near ? fmt::format(" (did you mean '{}'?)", *near)
                              : std::string(" (the figures are the columns of sweep.csv; docs/tune.md)")));
      }
      auto n = std::make_shared<Objective::Node>();
      n->kind = Objective::Node::Variable;
      n->name = std::move(name);
      return n;
    }
    fail(fmt::format("unexpected '{}'", c));
  }
  NodePtr call(std::string name, std::size_t start) {
    const Function* f = nullptr;
    for (const Function& g : kFunctions)
      if (name == g.name) f = &g;
    if (!f) {
      pos_ = start;
      std::vector<std::string> names;
      for (const Function& g : kFunctions) names.emplace_back(g.name);
      const auto near = suggest(name, names);
      fail(fmt::format("unknown function '{}'{}", name, near ? fmt::format(" (did you mean '{}'?)", *near) : ""));
    }
    auto n = std::make_shared<Objective::Node>();
    n->kind = Objective::Node::Call;
    n->name = name;
    if (!eat(")")) {
      do n->args.push_back(comparison());
      while (eat(","));
      if (!eat(")")) fail("expected ',' or ')'");
    }
    if (n->args.size() != f->arity)
      fail(fmt::format("{}() takes {} argument{}, got {}", name, f->arity, f->arity == 1 ? "" : "s", n->args.size()));
    return n;
  }

  std::string_view text_;
  const std::vector<std::string>& variables_;
  std::size_t pos_ = 0;
};

double eval(const Objective::Node& n, const std::map<std::string, double>& values) {
  using Node = Objective::Node;
  switch (n.kind) {
    case Node::Number: return n.number;
    case Node::Variable: {
      const auto it = values.find(n.name);
      return it == values.end() ? kNaN : it->second;
    }
    case Node::Negate: return -eval(*n.args[0], values);
    case Node::Binary: {
      const double a = eval(*n.args[0], values), b = eval(*n.args[1], values);
      if (std::isnan(a) || std::isnan(b)) return kNaN;  // a comparison with an undefined figure is undefined too
      if (n.name == "+") return a + b;
      if (n.name == "-") return a - b;
      if (n.name == "*") return a * b;
      if (n.name == "/") return a / b;
      if (n.name == "^") return std::pow(a, b);
      if (n.name == "<") return a < b;
      if (n.name == "<=") return a <= b;
      if (n.name == ">") return a > b;
      return a >= b;
    }
    case Node::Call: {
      if (n.name == "ifnull") {
        const double a = eval(*n.args[0], values);
        return std::isfinite(a) ? a : eval(*n.args[1], values);
      }
      std::vector<double> a;
      for (const auto& arg : n.args) a.push_back(eval(*arg, values));
      for (double v : a)
        if (std::isnan(v)) return kNaN;
      if (n.name == "min") return std::min(a[0], a[1]);
      if (n.name == "max") return std::max(a[0], a[1]);
      if (n.name == "abs") return std::abs(a[0]);
      if (n.name == "sqrt") return std::sqrt(a[0]);
      if (n.name == "exp") return std::exp(a[0]);
      if (n.name == "log") return std::log(a[0]);
      if (n.name == "pow") return std::pow(a[0], a[1]);
      return std::clamp(a[0], std::min(a[1], a[2]), std::max(a[1], a[2]));  // clamp
    }
  }
  return kNaN;
}

void collect(const Objective::Node& n, std::set<std::string>& out) {
  if (n.kind == Objective::Node::Variable) out.insert(n.name);
  for (const auto& a : n.args) collect(*a, out);
}

}  // namespace

Objective::Objective(std::string text, const std::vector<std::string>& variables) : text_(std::move(text)) {
  root_ = Parser(text_, variables).parse();
}
Objective::~Objective() = default;
Objective::Objective(const Objective&) = default;
Objective& Objective::operator=(const Objective&) = default;

double Objective::evaluate(const std::map<std::string, double>& values) const {
  const double v = eval(*root_, values);
  return std::isfinite(v) ? v : kNaN;  // ±inf (a division by zero) is as undefined as NaN
}

std::vector<std::string> Objective::names() const {
  std::set<std::string> out;
  collect(*root_, out);
  return {out.begin(), out.end()};
}

}  // namespace flocksim
