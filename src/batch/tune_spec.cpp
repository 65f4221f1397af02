// The parts of `flocksim tune` that need no optimiser: its arguments, the
// scenario a trial runs (also what flocksim-mpi's ranks load) and the local evaluator.
#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <exception>
#include <mutex>
#include <thread>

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
  names.push_back("body_radius");
  return names;
}

std::string default_objective(bool has_goal) {
  // Vásárhelyi et al. 2018's fitness is a product of soft terms, so that a bad
  // point still ranks against a worse one; each term here lies in (0, 1]. The
  // two margin terms are their r_coll: contacts too rare for a trial's few runs
  // to show are foreseen by how close the closest pair, and the closest body to
  // an obstacle, came; each asks for a body radius of gap between surfaces.
  const std::string common =
      "(0.1 + 0.9 * success_rate) / (1 + robot_contacts_mean + collisions_total / runs)"
      " * (0.1 + 0.9 * clamp(ifnull((interrobot_min - 2 * body_radius) / max(body_radius, 1e-9), 1), 0, 1))"
      " * (0.1 + 0.9 * clamp(ifnull(clearance_min / max(body_radius, 1e-9), 1), 0, 1))"
      " * (0.1 + 0.9 * clamp(ifnull(swarm_order_mean_mean, 0), 0, 1))"
      " * (0.1 + 0.9 * ifnull(swarm_union_mean_mean, 0))";
  return has_goal ? common + " * (1 - 0.9 * ifnull(ttg_mean, horizon_s) / horizon_s)"
                  : common + " * (0.1 + 0.9 * clamp(ifnull(swarm_speed_mean_mps_mean, 0) / max_speed, 0, 1))";
}

TuneEvaluator local_tune_evaluator(const TuneSpec& spec, int threads) {
  // The runs of every cell of a generation share one pool (a generation is λ
  // cells of few runs each, fewer than the threads a batch alone could use);
  // each batch is summarised from its runs in order, as run_batch does, so the
  // figures do not depend on the thread count.
  return [text = spec.scenario_text, path = spec.scenario_path, method = spec.method, threads](
             const std::vector<std::vector<ScenarioOverride>>& cells, int runs, std::uint64_t seed,
             const std::function<void(std::size_t, McSummary&&)>& done) {
    std::vector<Scenario> scenarios;
    for (const auto& overrides : cells) scenarios.push_back(tune_scenario(text, path, method, overrides));
    const std::size_t n = std::max(1, runs), total = cells.size() * n;
    std::vector<std::vector<RunSummary>> per_run(cells.size(), std::vector<RunSummary>(n));
    std::vector<std::size_t> missing(cells.size(), n);
    std::vector<std::chrono::steady_clock::time_point> started(cells.size());
    std::atomic<std::size_t> next{0};
    std::mutex mutex;
    std::exception_ptr failure;
    const auto worker = [&] {
      for (std::size_t g = next++; g < total; g = next++) {
        const std::size_t cell = g / n, run = g % n;
        try {
          if (run == 0) {
            std::lock_guard lock(mutex);
            started[cell] = std::chrono::steady_clock::now();
          }
          RunSummary r = run_once(scenarios[cell], batch_run_seed(seed, static_cast<int>(run)));
          std::lock_guard lock(mutex);
          per_run[cell][run] = std::move(r);
          // A finished batch is handed over at once (under the lock: one at a
          // time), so an interrupted generation keeps the batches it finished.
          if (--missing[cell] == 0) {
            const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - started[cell]).count();
            std::string name = per_run[cell].front().scenario;
            done(cell, summarise_batch(std::move(name), seed, std::clamp(threads, 1, runs), std::move(per_run[cell]), wall));
          }
        } catch (...) {
          std::lock_guard lock(mutex);
          if (!failure) failure = std::current_exception();
          next = total;
        }
      }
    };
    const int pool_size = static_cast<int>(std::min<std::size_t>(static_cast<std::size_t>(std::max(1, threads)), total));
    std::vector<std::thread> pool;
    for (int t = 1; t < pool_size; ++t) pool.emplace_back(worker);
    worker();
    for (auto& t : pool) t.join();
    if (failure) std::rethrow_exception(failure);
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
