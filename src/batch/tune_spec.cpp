// The parts of `flocksim tune` that need no optimiser: its arguments, the
// scenario a trial runs (also what flocksim-mpi's ranks load) and the local evaluator.
#include <fmt/format.h>

#include <cmath>
#include <cstdlib>

#include "flocksim/compare.hpp"
#include "flocksim/tune.hpp"

namespace flocksim {

namespace {

double parse_bound(const std::string& word, const std::string& text, const char* which) {
  char* end = nullptr;
  const double v = std::strtod(word.c_str(), &end);
  if (word.empty() || end != word.c_str() + word.size() || !std::isfinite(v))
    throw TuneError(fmt::format("--param '{}': {} '{}' is not a finite number (KEY=LO:HI[:log|:int])", text, which, word));
  return v;
}

}  // namespace

TuneParam parse_tune_param(std::string_view text_view) {
  const std::string text(text_view);
  const std::size_t eq = text.find('=');
  if (eq == std::string::npos || eq == 0)
    throw TuneError(fmt::format("--param '{}': expected KEY=LO:HI[:log|:int], e.g. vasarhelyi.p_rep=0.01:2:log", text));
  TuneParam p;
  p.text = text;
  p.key_path = text.substr(0, eq);
  std::vector<std::string> words;
  for (std::size_t start = eq + 1;;) {
    const std::size_t colon = text.find(':', start);
    words.push_back(text.substr(start, colon == std::string::npos ? std::string::npos : colon - start));
    if (colon == std::string::npos) break;
    start = colon + 1;
  }
  if (words.size() < 2 || words.size() > 3)
    throw TuneError(fmt::format("--param '{}': expected KEY=LO:HI[:log|:int]", text));
  p.lo = parse_bound(words[0], text, "LO");
  p.hi = parse_bound(words[1], text, "HI");
  if (words.size() == 3) {
    if (words[2] == "log") p.scale = TuneParam::Scale::Log;
    else if (words[2] == "int") p.scale = TuneParam::Scale::Integer;
    else throw TuneError(fmt::format("--param '{}': unknown scale '{}' (log or int)", text, words[2]));
  }
  if (!(p.lo < p.hi)) throw TuneError(fmt::format("--param '{}': LO must be below HI", text));
  if (p.scale == TuneParam::Scale::Log && p.lo <= 0)
    throw TuneError(fmt::format("--param '{}': a log scale needs LO > 0", text));
  if (p.scale == TuneParam::Scale::Integer && (p.lo != std::round(p.lo) || p.hi != std::round(p.hi)))
    throw TuneError(fmt::format("--param '{}': the bounds of an :int key must be integers", text));
  return p;
}

Scenario tune_scenario(std::string_view yaml, const std::string& path, const std::string& method,
                       const std::vector<ScenarioOverride>& overrides) {
  if (method.empty()) return load_scenario_text(yaml, path, overrides);
  std::vector<MethodOnWorld> placed;
  try {
    placed = put_methods_on_world(yaml, path, overrides, {method});
  } catch (const std::invalid_argument& e) {
    throw TuneError(fmt::format("--method: {}", e.what()));
  }
  if (!placed.front().scenario)
    throw TuneError(fmt::format("--method {}: cannot run on {}: {}", method, path, placed.front().reason));
  return std::move(*placed.front().scenario);
}

std::vector<std::string> tune_variables() {
  std::vector<std::string> names = sweep_figure_names();
  names.push_back("horizon_s");
  names.push_back("max_speed");
  return names;
}

std::string default_objective(bool has_goal) {
  // Vásárhelyi et al. 2018's fitness is a product of soft terms, so that a bad
  // point still ranks against a worse one; each term here lies in (0, 1].
  const std::string common =
      "(0.1 + 0.9 * success_rate) / (1 + robot_contacts_mean + collisions_total / runs)"
      " * (0.1 + 0.9 * clamp(ifnull(swarm_order_mean_mean, 0), 0, 1))"
      " * (0.1 + 0.9 * ifnull(swarm_union_mean_mean, 0))";
  return has_goal ? common + " * (1 - 0.9 * ifnull(ttg_mean, horizon_s) / horizon_s)"
                  : common + " * (0.1 + 0.9 * clamp(ifnull(swarm_speed_mean_mps_mean, 0) / max_speed, 0, 1))";
}

TuneEvaluator local_tune_evaluator(const TuneSpec& spec, int threads) {
  return [text = spec.scenario_text, path = spec.scenario_path, method = spec.method, threads](
             const std::vector<std::vector<ScenarioOverride>>& cells, int runs, std::uint64_t seed,
             const std::function<void(std::size_t, McSummary&&)>& done) {
    for (std::size_t i = 0; i < cells.size(); ++i) {
      const Scenario s = tune_scenario(text, path, method, cells[i]);
      done(i, run_batch(s, runs, seed, std::max(1, threads)));
    }
  };
}

bool tune_available() {
#ifdef FLOCKSIM_WITH_TUNE
  return true;
#else
  return false;
#endif
}

}  // namespace flocksim
