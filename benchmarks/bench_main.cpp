// Benchmarks run exactly what users run: the shipped scenario files.
#include <benchmark/benchmark.h>

#include <string>

#include "flocksim/batch.hpp"

namespace {

const flocksim::Scenario& kim(int i) {
  static flocksim::Scenario cache[5];
  static bool loaded[5] = {};
  if (!loaded[i]) {
    cache[i] = flocksim::load_scenario_file(std::string(FLOCKSIM_SOURCE_DIR) + "/scenarios/kim2023/scenario" +
                                            std::to_string(i) + ".yaml");
    loaded[i] = true;
  }
  return cache[i];
}

// One full run (deployment draw included), no trajectory logging, one core.
void BM_KimScenarioRun(benchmark::State& state) {
  const auto& s = kim(static_cast<int>(state.range(0)));
  std::uint64_t seed = 1;
  long steps = 0;
  for (auto _ : state) {
    const auto r = flocksim::run_once(s, seed++);
    steps += r.steps;
    benchmark::DoNotOptimize(r.success);
  }
  state.counters["steps/run"] = benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kAvgIterations);
}
BENCHMARK(BM_KimScenarioRun)->DenseRange(1, 4)->Unit(benchmark::kMillisecond);

// The 20-run Monte-Carlo batch of the README's main job.
void BM_KimBatch20(benchmark::State& state) {
  const auto& s = kim(1);
  for (auto _ : state) {
    const auto mc = flocksim::run_batch(s, 20, 1, static_cast<int>(state.range(0)));
    benchmark::DoNotOptimize(mc.successes);
  }
}
BENCHMARK(BM_KimBatch20)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
