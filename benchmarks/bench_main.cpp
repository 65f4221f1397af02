// Benchmarks run exactly what users run: the shipped scenario files.
#include <benchmark/benchmark.h>
#include <sys/resource.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "flocksim/batch.hpp"
#include "flocksim/output.hpp"
#include "flocksim/simulation.hpp"
#include "flocksim/spatial_grid.hpp"
#include "flocksim/swarm_metrics.hpp"
#include "methods/sa_flocking/params.hpp"
#include "methods/sa_flocking/sa_flocking.hpp"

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

// Vicsek N = 400 (scenarios/baselines/vicsek.yaml), 1,000 steps, one thread, a
// fresh seed per run: Arg 0 the run alone (what run_once computes: the engine
// and the per-step swarm metrics), Arg 1 with trajectory.csv and metrics.csv
// written as `flocksim run` writes them by default (into the temp directory).
// particle-steps/s is issue 22's figure (target >= 2.5 M with output).
void BM_VicsekRun(benchmark::State& state) {
  const flocksim::Scenario s = flocksim::load_scenario_file(
      std::string(FLOCKSIM_SOURCE_DIR) + "/scenarios/baselines/vicsek.yaml",
      {flocksim::parse_override("time.max_steps=1000")});
  const std::string dir = (std::filesystem::temp_directory_path() / "flocksim_bench_vicsek").string();
  std::filesystem::create_directories(dir);
  std::uint64_t seed = 1;
  long long particle_steps = 0;
  for (auto _ : state) {
    std::unique_ptr<flocksim::TrajectoryWriter> log;
    if (state.range(0) == 1)
      log = flocksim::make_trajectory_writer(flocksim::TrajectoryFormat::Csv, dir, 1, s.model.max_steps, 0);
    const auto r = flocksim::run_once(s, seed++, log.get());
    if (log) log->commit();
    particle_steps += static_cast<long long>(r.steps) * 400;
    benchmark::DoNotOptimize(r.success);
  }
  std::filesystem::remove_all(dir);
  state.counters["particle-steps/s"] = benchmark::Counter(static_cast<double>(particle_steps), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_VicsekRun)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->Iterations(3);

// SpatialGrid::query as the engine asks it (docs/performance.md "Third pass"):
// every point of Vicsek's swarm (N = 400 uniform in a periodic 10 × 10 box,
// radius = cell = 1) queried once. Arg 0: periodic, indices only; 1: periodic
// with the offsets (what update_metrics asks); 2: the same points in an open world.
void BM_GridQuery(benchmark::State& state) {
  const int mode = static_cast<int>(state.range(0));
  flocksim::Rng rng(7);
  std::vector<flocksim::Vec3> points(400);
  for (auto& p : points) {
    const double x = rng.uniform(0.0, 10.0);
    const double y = rng.uniform(0.0, 10.0);
    p = flocksim::Vec3(x, y, 0.0);
  }
  flocksim::PeriodicBox box;
  box.size = flocksim::Vec3(10.0, 10.0, 0.0);
  flocksim::SpatialGrid grid;
  grid.build(points, 1.0, mode == 2 ? nullptr : &box);
  std::vector<int> out;
  std::vector<flocksim::Vec3> offsets;
  long long found = 0;
  for (auto _ : state) {
    for (const auto& p : points) {
      out.clear();
      if (mode == 1)
        grid.query(p, 1.0, out, &offsets);
      else
        grid.query(p, 1.0, out);
      found += static_cast<long long>(out.size());
    }
  }
  benchmark::DoNotOptimize(found);
  state.counters["queries/s"] =
      benchmark::Counter(static_cast<double>(points.size()), benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_GridQuery)->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMicrosecond);


// The 20-run Monte-Carlo batch of the README's main job.
void BM_KimBatch20(benchmark::State& state) {
  const auto& s = kim(1);
  for (auto _ : state) {
    const auto mc = flocksim::run_batch(s, 20, 1, static_cast<int>(state.range(0)));
    benchmark::DoNotOptimize(mc.successes);
  }
}
BENCHMARK(BM_KimBatch20)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

// Scenario 1's world with N robots, the deployment cube grown at constant
// density (docs/method-b.md "Big swarms"): half width 5·((N − 1)/9)^(1/3) m.
flocksim::Scenario kim1_with(int n) {
  const double half_width = 5.0 * std::cbrt((n - 1) / 9.0);
  return flocksim::load_scenario_file(
      std::string(FLOCKSIM_SOURCE_DIR) + "/scenarios/kim2023/scenario1.yaml",
      {flocksim::parse_override("swarm.count=" + std::to_string(n)),
       flocksim::parse_override("swarm.deployment.follower_half_width=" + std::to_string(half_width)),
       flocksim::parse_override("leader_flocking.scaled_timeouts=on")});
}

// Per-step cost of Method B against N: the first 150 steps of a run (the
// first gatherings, when the swarm is densest, and some flocking), one core.
// ms/step and robot-steps/s are in docs/performance.md; msgs/robot-step grows
// with the neighbour count k, so cost/(N·k) is what should stay flat.
void BM_KimStepCost(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const flocksim::Scenario s = kim1_with(n);
  std::uint64_t seed = 1;
  long steps = 0;
  long long messages = 0;
  for (auto _ : state) {
    flocksim::Simulation sim(s.model, seed, flocksim::draw_deployment(s, seed));
    ++seed;
    while (!sim.finished() && sim.step_index() < 150) sim.step();
    steps += sim.step_index();
    messages += sim.messages_delivered();
  }
  state.counters["time/step"] =
      benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["robot-steps/s"] = benchmark::Counter(static_cast<double>(steps) * n, benchmark::Counter::kIsRate);
  state.counters["msgs/robot-step"] = static_cast<double>(messages) / (static_cast<double>(steps) * n);
}
BENCHMARK(BM_KimStepCost)->Arg(10)->Arg(30)->Arg(100)->Arg(300)->Arg(1000)->Unit(benchmark::kMillisecond)->Iterations(2);

const flocksim::Scenario& cheng(const std::string& name) {
  static flocksim::Scenario mobilesim =
      flocksim::load_scenario_file(std::string(FLOCKSIM_SOURCE_DIR) + "/scenarios/cheng2020/mobilesim.yaml");
  static flocksim::Scenario migration =
      flocksim::load_scenario_file(std::string(FLOCKSIM_SOURCE_DIR) + "/scenarios/cheng2020/migration.yaml");
  return name == "mobilesim" ? mobilesim : migration;
}

// Method A: one robot's Algorithm 1 for one period (340 evaluations of V_i with
// the paper's Table 1), from the paper's start: four neighbours, one obstacle.
void BM_SaSearchOnePeriod(benchmark::State& state) {
  const auto& params = cheng("mobilesim").model.params<flocksim::SaFlockingParams>().search;
  flocksim::PotentialInputs inputs;
  inputs.neighbours = {{0, 1}, {0, 0}, {0, -1}, {0, -2}};
  inputs.obstacle_point_groups = {{{0.8, 2.3}, {0.85, 2.4}}};
  flocksim::Rng rng(1);
  for (auto _ : state) {
    const Eigen::Vector2d p = flocksim::anneal({0, 2}, inputs, params, rng);
    benchmark::DoNotOptimize(p);
  }
}
BENCHMARK(BM_SaSearchOnePeriod)->Unit(benchmark::kMicrosecond);

// Method A: one Algorithm 1 search with a denser neighbourhood than the paper's
// start: eight neighbours around the robot and three sensed obstacles of 2–6
// sonar points each (mobilesim.yaml's parameters, so 340 evaluations of V_i).
void BM_SaSearch(benchmark::State& state) {
  const auto& params = cheng("mobilesim").model.params<flocksim::SaFlockingParams>().search;
  flocksim::PotentialInputs inputs;
  inputs.neighbours = {{1.0, 0.1}, {0.7, 0.8}, {-0.1, 1.1}, {-0.9, 0.6},
                       {-1.0, -0.2}, {-0.6, -0.9}, {0.2, -1.0}, {0.9, -0.7}};
  inputs.obstacle_point_groups = {{{0.6, 1.5}, {0.7, 1.45}, {0.8, 1.4}, {0.9, 1.35}, {1.0, 1.3}, {1.1, 1.25}},
                                  {{1.6, -0.3}, {1.62, -0.2}, {1.64, -0.1}, {1.66, 0.0}},
                                  {{-1.4, 1.4}, {-1.35, 1.5}}};
  flocksim::Rng rng(1);
  for (auto _ : state) {
    const Eigen::Vector2d p = flocksim::anneal({0, 0}, inputs, params, rng);
    benchmark::DoNotOptimize(p);
  }
}
BENCHMARK(BM_SaSearch)->Unit(benchmark::kMicrosecond);

// Method A: the whole mobilesim.yaml run, seed 1 every iteration (5 robots,
// 350 periods, sonar ring), so the before/after numbers time the same run.
void BM_MobilesimRun(benchmark::State& state) {
  const auto& s = cheng("mobilesim");
  for (auto _ : state) benchmark::DoNotOptimize(flocksim::run_once(s, 1).success);
}
BENCHMARK(BM_MobilesimRun)->Unit(benchmark::kMillisecond);

// Swarm metrics (docs/metrics.md §M) on a quasi α-lattice: N agents on a cubic
// lattice of 1 m, jittered ±0.2 m, link range 1.5 m (about 18 links each, one
// component), velocities around a common heading. docs/metrics.md has the numbers.
struct MetricsSnapshot {
  std::vector<flocksim::Vec3> positions, velocities;
};

const MetricsSnapshot& metrics_snapshot(int n) {
  static std::map<int, MetricsSnapshot> cache;
  auto [it, fresh] = cache.try_emplace(n);
  if (fresh) {
    const int side = static_cast<int>(std::ceil(std::cbrt(static_cast<double>(n))));
    flocksim::Rng rng(7);
    for (int i = 0; i < n; ++i) {
      const flocksim::Vec3 cell(i % side, (i / side) % side, i / (side * side));
      it->second.positions.push_back(cell + flocksim::Vec3(rng.uniform(-0.2, 0.2), rng.uniform(-0.2, 0.2),
                                                           rng.uniform(-0.2, 0.2)));
      it->second.velocities.push_back(flocksim::Vec3(1.0 + rng.uniform(-0.3, 0.3), rng.uniform(-0.3, 0.3), 0.0));
    }
  }
  return it->second;
}

flocksim::SwarmMetricsOptions metrics_options(bool connectivity) {
  flocksim::SwarmMetricsOptions o;
  o.link.range = 1.5;
  o.r_body = 0.3;
  o.desired_distance = 1.0;
  o.v_flock = 1.0;
  o.connectivity = connectivity;
  o.eigen.method = flocksim::EigenMethod::kSparse;
  return o;
}

// Every O(N·k) metric of M (G built once), without λ₂.
void BM_SwarmMetricsNoLambda2(benchmark::State& state) {
  const auto& s = metrics_snapshot(static_cast<int>(state.range(0)));
  const auto o = metrics_options(false);
  for (auto _ : state) {
    benchmark::DoNotOptimize(flocksim::swarm_metrics(s.positions, s.velocities, flocksim::ObstacleView{}, o));
  }
  state.counters["agents/s"] = benchmark::Counter(static_cast<double>(state.range(0)), benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_SwarmMetricsNoLambda2)->Arg(1000)->Arg(10000)->Unit(benchmark::kMillisecond);

// The same with λ₂/N by the sparse solver (Spectra shift-invert Lanczos).
void BM_SwarmMetricsAll(benchmark::State& state) {
  const auto& s = metrics_snapshot(static_cast<int>(state.range(0)));
  const auto o = metrics_options(true);
  for (auto _ : state) {
    benchmark::DoNotOptimize(flocksim::swarm_metrics(s.positions, s.velocities, flocksim::ObstacleView{}, o));
  }
}
BENCHMARK(BM_SwarmMetricsAll)->Arg(1000)->Arg(10000)->Unit(benchmark::kMillisecond);

// As a run's probe computes them each step (issue 22): G from the engine's own
// neighbour lists at their reach (here a SpatialGrid query at r_link, as
// Simulation::neighbour_candidates gives them), into a G kept between calls,
// without λ₂ (on its metrics.every schedule); range(1) threads.
void BM_SwarmMetricsInARun(benchmark::State& state) {
  const auto& s = metrics_snapshot(static_cast<int>(state.range(0)));
  auto o = metrics_options(false);
  flocksim::SpatialGrid grid;
  grid.build(s.positions, o.link.range);
  std::vector<std::vector<int>> lists(s.positions.size());
  for (std::size_t i = 0; i < s.positions.size(); ++i) grid.query(s.positions[i], o.link.range, lists[i]);
  flocksim::LinkGraph kept;
  o.candidates = {&lists, o.link.range};
  o.graph = &kept;
  o.threads = static_cast<int>(state.range(1));
  for (auto _ : state) {
    benchmark::DoNotOptimize(flocksim::swarm_metrics(s.positions, s.velocities, flocksim::ObstacleView{}, o));
  }
  state.counters["agents/s"] = benchmark::Counter(static_cast<double>(state.range(0)), benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_SwarmMetricsInARun)->Args({1000, 1})->Args({10000, 1})->Args({10000, 2})->Unit(benchmark::kMillisecond)->UseRealTime();

// Building G alone (spatial grid), the shared first step of the graph metrics.
void BM_LinkGraph(benchmark::State& state) {
  const auto& s = metrics_snapshot(static_cast<int>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(flocksim::build_link_graph(s.positions, {1.5, 0}));
}
BENCHMARK(BM_LinkGraph)->Arg(1000)->Arg(10000)->Unit(benchmark::kMillisecond);

// λ₂ of a prebuilt G: range(1) = 0 sparse, 1 dense (dense only at N = 10³: O(N³)).
void BM_Fiedler(benchmark::State& state) {
  const auto& s = metrics_snapshot(static_cast<int>(state.range(0)));
  const auto g = flocksim::build_link_graph(s.positions, {1.5, 0});
  const flocksim::ConnectivityOptions o{state.range(1) ? flocksim::EigenMethod::kDense : flocksim::EigenMethod::kSparse, 200};
  double lambda2 = 0.0;
  for (auto _ : state) benchmark::DoNotOptimize(lambda2 = flocksim::fiedler_value(g, o));
  state.counters["lambda2"] = lambda2;
}
BENCHMARK(BM_Fiedler)->Args({1000, 0})->Args({10000, 0})->Args({1000, 1})->Unit(benchmark::kMillisecond);

// λ₂ of a planar swarm, the shift-invert path (λ₂ ≪ λ_max, as in the ARGoS
// workload): N agents on a square 1 m lattice jittered by ±0.2 m with
// r_link = 4.2 m, about 55 links each (the ARGoS 10⁴ workload's G has 49–55).
void BM_FiedlerPlanar(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const int side = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(n))));
  flocksim::Rng rng(7);
  std::vector<flocksim::Vec3> positions;
  for (int i = 0; i < n; ++i)
    positions.push_back(flocksim::Vec3(i % side, i / side, 0.0) +
                        flocksim::Vec3(rng.uniform(-0.2, 0.2), rng.uniform(-0.2, 0.2), 0.0));
  const auto g = flocksim::build_link_graph(positions, {4.2, 0});
  const flocksim::ConnectivityOptions o{flocksim::EigenMethod::kSparse, 200};
  double lambda2 = 0.0;
  for (auto _ : state) benchmark::DoNotOptimize(lambda2 = flocksim::fiedler_value(g, o));
  state.counters["lambda2"] = lambda2;
  state.counters["links_per_agent"] = static_cast<double>(g.adjacency.size()) / n;
}
BENCHMARK(BM_FiedlerPlanar)->Arg(2500)->Arg(10000)->Unit(benchmark::kMillisecond);

// ARGoS's foot-bot flocking workload (docs/baseline-models.md §C.5, issue 12) at N robots:
// scenarios/stress/argos_<N>.yaml (scripts/argos_scenarios.py), one thread.
// The first 10 steps (the deployment's overlaps being pushed apart) run
// untimed; then a fixed number of steps is timed. ARGoS on this machine kind:
// 43,700 / 21,500 / 9,430 robot-steps/s at N = 100 / 1,000 / 10,000 (2 threads).
// N = 100000 only on request: FLOCKSIM_BENCH_LARGE=1 flocksim_bench --benchmark_filter=BM_ArgosFlocking.
void BM_ArgosFlocking(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const flocksim::Scenario s = flocksim::load_scenario_file(std::string(FLOCKSIM_SOURCE_DIR) +
                                                            "/scenarios/stress/argos_" + std::to_string(n) + ".yaml");
  const int timed = n <= 1000 ? 100 : (n <= 10000 ? 20 : 5);
  long long robot_steps = 0;
  std::uint64_t seed = 1;
  for (auto _ : state) {
    state.PauseTiming();
    flocksim::Simulation sim(s.model, seed++);
    for (int k = 0; k < 10; ++k) sim.step();
    state.ResumeTiming();
    for (int k = 0; k < timed; ++k) sim.step();
    robot_steps += static_cast<long long>(timed) * n;
  }
  state.counters["robot-steps/s"] = benchmark::Counter(static_cast<double>(robot_steps), benchmark::Counter::kIsRate);
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  state.counters["peak_rss_MB"] = static_cast<double>(usage.ru_maxrss) / 1024.0;  // ru_maxrss is in KiB on Linux
}
BENCHMARK(BM_ArgosFlocking)->Arg(100)->Arg(1000)->Arg(10000)->Unit(benchmark::kMillisecond)->Iterations(1);
[[maybe_unused]] const bool argos_large = std::getenv("FLOCKSIM_BENCH_LARGE") != nullptr &&
                         (benchmark::RegisterBenchmark("BM_ArgosFlocking", BM_ArgosFlocking)
                              ->Arg(100000)
                              ->Unit(benchmark::kMillisecond)
                              ->Iterations(1),
                          true);

}  // namespace

BENCHMARK_MAIN();
