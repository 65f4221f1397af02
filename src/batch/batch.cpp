#include "flocksim/batch.hpp"

#include "flocksim/sensing.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <exception>
#include <mutex>
#include <numeric>
#include <numbers>
#include <stdexcept>
#include <thread>

#include "flocksim/output.hpp"
#include "flocksim/registry.hpp"
#include "flocksim/sensing.hpp"

namespace flocksim {

namespace {

// Whether the active followers still form one connected group, and how far
// they spread: what is left to judge when the leader is lost.
void fill_follower_cohesion(const Simulation& sim, RunSummary& s) {
  const Model& model = sim.model();
  const int leader = model.leader_id();
  std::vector<Vec3> followers;
  for (int i = 0; i < static_cast<int>(sim.positions().size()); ++i)
    if (i != leader && !sim.disabled(i)) followers.push_back(sim.positions()[static_cast<std::size_t>(i)]);
  if (followers.empty()) return;
  Vec3 centroid = Vec3::Zero();
  for (const Vec3& p : followers) centroid += p;
  centroid /= static_cast<double>(followers.size());
  double spread = 0.0;
  for (const Vec3& p : followers) spread = std::max(spread, (p - centroid).norm());
  s.follower_spread_final = spread;
  // Over the followers' radio links (Method B's F_R).
  double link = kInfinity;
  for (const RobotSpec& r : model.robots)
    if (!r.leader) link = std::min(link, r.comm_range);
  s.followers_connected_final = neighbour_graph_connected(followers, link, model.world);
}

}  // namespace

namespace {
double steady_seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}
}  // namespace

SteppedRun::SteppedRun(const Scenario& scenario, std::uint64_t seed, int threads)
    : scenario_(scenario), seed_(seed), t0_(steady_seconds()) {
  sim_ = std::make_unique<Simulation>(scenario.model, seed, draw_deployment(scenario, seed));
  sim_->set_threads(threads);
  const MethodInfo& method = method_of(scenario.model);
  // The method's own figures and every registered metric's, measured by their
  // probes on the true state.
  if (method.probe) probes_.push_back(method.probe(scenario.model));
  for (const MetricInfo& metric : metric_registry())
    if (auto probe = metric.probe(scenario.model)) probes_.push_back(std::move(probe));
  for (const auto& probe : probes_) probe->start(*sim_);
  // The probes' time series, one row per logged step beside the trajectory (metrics.csv).
  for (const auto& probe : probes_) {
    const std::vector<std::string> sparse = probe->series_sparse_columns();
    for (auto& c : probe->series_columns()) {
      sparse_.push_back(std::find(sparse.begin(), sparse.end(), c) != sparse.end() ? 1 : 0);
      columns_.push_back(std::move(c));
    }
  }
}

void SteppedRun::log(TrajectoryWriter& writer) {
  row_.clear();
  if (!columns_.empty() && writer.keeps(sim_->step_index(), sim_->finished()))
    for (const auto& probe : probes_) probe->series_values(row_);
  writer.write(*sim_, columns_, row_, sparse_);
}

SteppedRun::~SteppedRun() = default;

void SteppedRun::step() {
  if (sim_->finished()) return;
  sim_->step();
  for (const auto& probe : probes_) probe->step(*sim_);
}

void SteppedRun::end_step() {
  if (sim_->finished()) return;
  sim_->end_step();
  for (const auto& probe : probes_) probe->step(*sim_);
}

double SteppedRun::elapsed() const { return steady_seconds() - t0_; }

RunSummary SteppedRun::summary() { return summary(elapsed()); }

RunSummary SteppedRun::summary(double wall_time) {
  const Simulation& sim = *sim_;
  const MethodInfo& method = method_of(scenario_.model);
  const RunMetrics& m = sim.metrics();
  RunSummary s;
  s.scenario = scenario_.model.name;
  s.seed = seed_;
  s.end_reason = to_string(m.end);
  if (m.end == EndReason::Diverged)
    s.diverged = RunDivergence{m.diverged_robot, m.diverged_quantity, m.steps, m.diverged_value};
  // Each method's own rule (MethodInfo::success_rule): with a goal, success
  // is reaching it, without one completing the run; never touching an obstacle;
  // and, where the method says so (Method A), never touching another robot.
  const bool robot_contact_fails = method.robot_contact_fails;
  s.success = (scenario_.model.mission.goal ? m.end == EndReason::Goal : m.end == EndReason::TimeLimit) &&
              m.collisions == 0 && (!robot_contact_fails || m.robot_contacts == 0);
  s.robot_contacts = m.robot_contacts;
  if (m.first_robot_contact_time >= 0.0) s.first_robot_contact_time = m.first_robot_contact_time;
  if (m.first_collision_time >= 0.0) s.first_collision_time = m.first_collision_time;
  s.collisions = m.collisions;
  s.steps = m.steps;
  if (m.time_to_goal >= 0.0) s.time_to_goal = m.time_to_goal;
  s.min_clearance = m.min_clearance;
  s.mean_clearance = m.clearance_sum / std::max(1, m.steps + 1);
  s.min_interrobot = m.min_interrobot;
  const double steps = std::max(1, m.steps);
  s.disconnected_fraction = m.disconnected_steps / steps;
  s.messages = sim.messages_delivered();
  s.disabled_robots = m.disabled_robots;
  if (m.leader_lost_time >= 0.0) s.leader_lost_time = m.leader_lost_time;
  fill_follower_cohesion(sim, s);
  for (const auto& probe : probes_) probe->finish(sim, s);
  s.wall_time = wall_time;
  return s;
}

RunSummary run_once(const Scenario& scenario, std::uint64_t seed, TrajectoryWriter* log,
                    const std::function<void(const Simulation&)>& on_step, int threads) {
  SteppedRun run(scenario, seed, threads);
  const Simulation& sim = run.simulation();
  if (log) run.log(*log);
  if (on_step) on_step(sim);
  while (!sim.finished()) {
    run.step();
    if (log) run.log(*log);
    if (on_step) on_step(sim);
  }
  // The clock stops before the probes finish, as it always has.
  return run.summary(run.elapsed());
}

void RunSummary::add_figure(const std::string& name, FigureValue value) {
  for (auto& [n, v] : method_figures)
    if (n == name) {
      v = std::move(value);
      return;
    }
  method_figures.emplace_back(name, std::move(value));
}

const FigureValue* RunSummary::figure(std::string_view name) const {
  for (const auto& [n, v] : method_figures)
    if (n == name) return &v;
  return nullptr;
}

double RunSummary::value_of(std::string_view name) const {
  if (const FigureValue* f = figure(name); f && !f->is_series) return f->value;
  throw std::out_of_range("run summary has no figure '" + std::string(name) + "'");
}

const std::vector<double>& RunSummary::series_of(std::string_view name) const {
  if (const FigureValue* f = figure(name); f && f->is_series) return f->series;
  throw std::out_of_range("run summary has no series '" + std::string(name) + "'");
}

const McSummary::FigureStats* McSummary::figure(std::string_view name) const {
  for (const auto& [n, f] : method_figures)
    if (n == name) return &f;
  return nullptr;
}

std::uint64_t batch_run_seed(std::uint64_t seed, int index) {
  return derive_seed(seed, (1ULL << 42) + static_cast<std::uint64_t>(index));
}

McSummary run_batch(const Scenario& scenario, int runs, std::uint64_t seed, int threads,
                    const std::function<void(int, int)>& progress) {
  const int n = std::max(0, runs);
  const int used_threads = std::clamp(threads, 1, std::max(1, n));
  std::vector<RunSummary> per_run(static_cast<std::size_t>(n));

  const auto t0 = std::chrono::steady_clock::now();
  // Runs are claimed dynamically but each writes only its own slot and uses
  // only its own seed, so the results cannot depend on the thread count.
  std::atomic<int> next{0}, done{0};
  std::exception_ptr failure;
  std::mutex failure_mutex;
  auto worker = [&] {
    for (int i = next++; i < n; i = next++) {
      try {
        per_run[i] = run_once(scenario, batch_run_seed(seed, i));
      } catch (...) {
        std::lock_guard lock(failure_mutex);
        if (!failure) failure = std::current_exception();
        next = n;
      }
      const int d = ++done;
      if (progress) progress(d, n);
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < used_threads; ++t) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return summarise_batch(scenario.model.name, seed, used_threads, std::move(per_run), wall);
}

McSummary summarise_batch(std::string scenario, std::uint64_t seed, int threads, std::vector<RunSummary> per_run,
                          double wall_total) {
  McSummary mc;
  mc.scenario = std::move(scenario);
  mc.seed = seed;
  mc.runs = static_cast<int>(per_run.size());
  mc.threads = threads;
  mc.per_run = std::move(per_run);
  mc.wall_total = wall_total;

  std::vector<double> ttg, clearance, interrobot;
  double wall_sum = 0.0;
  for (const auto& r : mc.per_run) {
    if (r.success) ++mc.successes;
    mc.robot_contacts_total += r.robot_contacts;
    mc.runs_with_robot_contact += r.robot_contacts > 0;
    mc.runs_with_collision += r.collisions > 0;
    if (std::isfinite(r.min_interrobot)) interrobot.push_back(r.min_interrobot);
    ++mc.end_reasons[r.end_reason];
    if (r.success && r.time_to_goal) ttg.push_back(*r.time_to_goal);
    if (std::isfinite(r.min_clearance)) clearance.push_back(r.min_clearance);
    wall_sum += r.wall_time;
  }
  if (mc.runs > 0) {
    mc.success_rate = static_cast<double>(mc.successes) / mc.runs;
    const auto [lo, hi] = wilson_interval(mc.successes, mc.runs);
    mc.success_ci95[0] = lo;
    mc.success_ci95[1] = hi;
    mc.wall_per_run_mean = wall_sum / mc.runs;
    mc.robot_contacts_mean = static_cast<double>(mc.robot_contacts_total) / mc.runs;
  }
  // Method figures with a batch column, in the order the first run reports them.
  for (const auto& r : mc.per_run)
    for (const auto& entry : r.method_figures) {
      // (Not a structured binding: clang 14 cannot capture one in the lambda below.)
      const std::string& name = entry.first;
      const FigureValue& figure = entry.second;
      const FigureInfo* info = find_method_figure(name);
      if (figure.is_series || (info && info->batch.empty())) continue;
      auto it = std::find_if(mc.method_figures.begin(), mc.method_figures.end(),
                             [&](const auto& f) { return f.first == name; });
      if (it == mc.method_figures.end()) it = mc.method_figures.insert(mc.method_figures.end(), {name, {}});
      const double value = figure.value;
      if (!std::isfinite(value)) continue;
      McSummary::FigureStats& f = it->second;
      f.min = f.runs == 0 ? value : std::min(f.min, value);
      f.max = f.runs == 0 ? value : std::max(f.max, value);
      f.mean += value;
      ++f.runs;
    }
  for (auto& [name, f] : mc.method_figures)
    if (f.runs > 0) f.mean /= f.runs;
  if (!interrobot.empty()) {
    mc.interrobot_min = *std::min_element(interrobot.begin(), interrobot.end());
    mc.interrobot_mean = std::accumulate(interrobot.begin(), interrobot.end(), 0.0) / interrobot.size();
  } else {
    mc.interrobot_min = mc.interrobot_mean = kInfinity;
  }
  if (!ttg.empty()) {
    mc.ttg_mean = std::accumulate(ttg.begin(), ttg.end(), 0.0) / ttg.size();
    mc.ttg_median = quantile(ttg, 0.5);
    mc.ttg_p95 = quantile(ttg, 0.95);
  }
  if (!clearance.empty()) {
    mc.clearance_min = *std::min_element(clearance.begin(), clearance.end());
    mc.clearance_mean = std::accumulate(clearance.begin(), clearance.end(), 0.0) / clearance.size();
  } else {
    mc.clearance_min = mc.clearance_mean = kInfinity;
  }
  return mc;
}

}  // namespace flocksim
