// The swarm metrics of docs/metrics.md §M measured on every run, whatever the method:
// the `swarm` metric (MetricInfo), whose probe computes them after every step
// for the `swarm_*` figures of summary.json and offers them as the run log's
// time series (metrics.csv, trajectory.h5's metrics/). docs/metrics.md#in-runs.
#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "flocksim/batch.hpp"
#include "flocksim/registry.hpp"
#include "flocksim/simulation.hpp"
#include "flocksim/swarm_metrics.hpp"

namespace flocksim {

namespace {

// A running mean, minimum and final value of one metric over the steps it was computed at.
struct Track {
  double sum = 0.0, min = 0.0, last = 0.0;
  long long count = 0;
  void add(double v) {
    min = count == 0 ? v : std::min(min, v);
    sum += v;
    last = v;
    ++count;
  }
  double mean() const { return count > 0 ? sum / static_cast<double>(count) : 0.0; }
};

class SwarmProbe final : public RunProbe {
 public:
  explicit SwarmProbe(const Model& model) {
    options_.link.range = metrics_link_range(model);
    if (model.world.periodic() != nullptr) options_.link.box = *model.world.periodic();
    for (const RobotSpec& r : model.robots) options_.r_body = std::max(options_.r_body, r.body_radius);
    options_.desired_distance = metrics_deviation_distance(model);
    every_ = metrics_every(model);
    schedule_ = model.metrics.connectivity;
    // Warm starts change λ₂ in its last bits only (FiedlerTracker), and pay off
    // only where the sparse solver is slow: smaller swarms keep the cold solver.
    if (model.robots.size() >= static_cast<std::size_t>(kMetricsWarmStartFrom)) options_.tracker = &tracker_;
    const World& world = model.world;
    obstacles_.count = world.obstacle_count();
    // obstacle_safety asks each robot's count, then its clearance, at the same point:
    // the clearance found for the count is kept for that question, and no obstacle
    // is nearer than `range` when the nearest is not (the same closest_on distances).
    obstacles_.count_within = [this, &world](const Vec3& p, double range) {
      last_point_ = p;
      last_clearance_ = world.clearance(p);
      if (!(last_clearance_ < range)) return 0;
      return static_cast<int>(world.closest_points_within(p, range).size());
    };
    obstacles_.clearance = [this, &world](const Vec3& p) {
      return p == last_point_ ? last_clearance_ : world.clearance(p);
    };
  }

  // obstacles_ holds `this`.
  SwarmProbe(const SwarmProbe&) = delete;
  SwarmProbe& operator=(const SwarmProbe&) = delete;

  void start(const Simulation& sim) override { measure(sim); }
  void step(const Simulation& sim) override { measure(sim); }

  void finish(const Simulation&, RunSummary& s) override {
    const auto put = [&](const char* name, double v) { s.add_figure(name, FigureValue::number(v)); };
    put("swarm_order_mean", order_.mean());
    put("swarm_order_final", order_.last);
    put("swarm_polarisation_mean", polarisation_.mean());
    put("swarm_polarisation_final", polarisation_.last);
    put("swarm_safety_min", safety_.min);
    put("swarm_safety_obs_min", safety_obs_.min);
    put("swarm_union_mean", union_.mean());
    put("swarm_union_final", union_.last);
    // Over the steps λ₂ was computed at, the last always among them (docs/metrics.md#schedules).
    if (schedule_ != MetricsConfig::Connectivity::kOff) {
      put("swarm_connectivity_mean", connectivity_.mean());
      put("swarm_connectivity_final", connectivity_.last);
    }
    put("swarm_deviation_energy_mean_m2", deviation_.mean());
    put("swarm_cohesion_radius_final_m", cohesion_.last);
    put("swarm_largest_cluster_final", cluster_.last);
    put("swarm_speed_mean_mps", speed_.mean());
  }

  std::vector<std::string> series_columns() const override {
    std::vector<std::string> c = {"order", "polarisation", "safety", "safety_obs"};
    // Without obstacles the gap is undefined (kNoObstacleGap): no column rather than a sentinel.
    if (obstacles_.count > 0) c.push_back("min_obstacle_distance_m");
    c.insert(c.end(), {"union", "components", "links"});
    if (schedule_ != MetricsConfig::Connectivity::kOff) c.push_back("algebraic_connectivity");
    c.insert(c.end(), {"deviation_energy_m2", "cohesion_radius_m", "largest_cluster", "speed_mean_mps", "speed_sd_mps"});
    return c;
  }

  // λ₂ is absent from the rows of the steps it was not computed at.
  std::vector<std::string> series_sparse_columns() const override {
    if (schedule_ == MetricsConfig::Connectivity::kOff) return {};
    return {"algebraic_connectivity"};
  }

  void series_values(std::vector<double>& out) const override {
    const SwarmMetrics& m = now_;
    out.insert(out.end(), {m.order, m.polarisation, m.safety, m.obstacles.safety_obs});
    if (obstacles_.count > 0) out.push_back(m.obstacles.min_distance);
    out.insert(out.end(), {m.union_fraction, static_cast<double>(m.components), static_cast<double>(m.links)});
    if (schedule_ != MetricsConfig::Connectivity::kOff)
      out.push_back(computed_now_ ? m.algebraic_connectivity : kSeriesAbsent);
    out.insert(out.end(), {m.deviation_energy, m.cohesion_radius, m.largest_cluster_fraction, m.speed.mean, m.speed.stddev});
  }

 private:
  void measure(const Simulation& sim) {
    // λ₂ dominates the cost at large N (docs/metrics.md#schedules): every k-th step
    // and the last, or the last only; the summary's final value is always computed.
    const bool connectivity = schedule_ == MetricsConfig::Connectivity::kScheduled
                                  ? sim.step_index() % every_ == 0 || sim.finished()
                                  : schedule_ == MetricsConfig::Connectivity::kEnd && sim.finished();
    options_.connectivity = connectivity;
    options_.threads = sim.threads();
    // G from the engine's own grid query of this state (no second neighbour search).
    options_.candidates = LinkCandidates{&sim.neighbour_candidates(), sim.neighbour_reach(), &sim.neighbour_offsets()};
    options_.graph = &graph_;
    // G at a range no shorter than the radio's holds every radio link: when the
    // engine's search found the radio graph joining all robots, G is connected.
    options_.connected_known = options_.link.k_nearest == 0 && sim.radio_graph_spans_all() &&
                               sim.radio_link_range() <= options_.link.range;
    computed_now_ = connectivity;
    now_ = swarm_metrics(sim.positions(), sim.velocities(), obstacles_, options_);
    order_.add(now_.order);
    polarisation_.add(now_.polarisation);
    safety_.add(now_.safety);
    safety_obs_.add(now_.obstacles.safety_obs);
    union_.add(now_.union_fraction);
    if (connectivity) connectivity_.add(now_.algebraic_connectivity);
    deviation_.add(now_.deviation_energy);
    cohesion_.add(now_.cohesion_radius);
    cluster_.add(now_.largest_cluster_fraction);
    speed_.add(now_.speed.mean);
  }

  SwarmMetricsOptions options_;
  ObstacleView obstacles_;
  Vec3 last_point_ = Vec3::Constant(std::numeric_limits<double>::quiet_NaN());  // count_within's last point
  double last_clearance_ = 0.0;                                                // and its clearance, m
  int every_ = 1;
  MetricsConfig::Connectivity schedule_ = MetricsConfig::Connectivity::kScheduled;
  bool computed_now_ = false;
  FiedlerTracker tracker_;
  LinkGraph graph_;  // G of the last step measured: its storage serves the next
  SwarmMetrics now_;
  Track order_, polarisation_, safety_, safety_obs_, union_, connectivity_, deviation_, cohesion_, cluster_, speed_;
};

FigureInfo figure(const char* name, const char* unit, const char* doc, const char* label = "") {
  return FigureInfo{.name = name, .unit = unit, .doc = doc, .batch = std::string(name) + "_mean", .label = label};
}

}  // namespace

double metrics_link_range(const Model& model) {
  if (model.metrics.link_range > 0.0) return model.metrics.link_range;
  double link = std::numeric_limits<double>::infinity();
  for (const RobotSpec& r : model.robots) link = std::min(link, r.comm_range);
  return std::isfinite(link) ? link : 0.0;
}

int auto_metrics_every(std::size_t n_robots) {
  // By cost (docs/metrics.md#schedules): one λ₂ solve costs about one cheap step
  // (Vicsek) from 100 to 6400 robots and ~5 at 10⁴ in the ARGoS workload.
  const std::size_t by_size = (n_robots + kMetricsRobotsPerStep - 1) / kMetricsRobotsPerStep;
  return static_cast<int>(std::max<std::size_t>(kMetricsMinEvery, by_size));
}

int metrics_every(const Model& model) {
  return model.metrics.every >= 1 ? model.metrics.every : auto_metrics_every(model.robots.size());
}

double metrics_deviation_distance(const Model& model) {
  if (model.metrics.deviation_distance > 0.0) return model.metrics.deviation_distance;
  return metrics_link_range(model) / kMetricsRangeToSpacing;
}

MetricInfo swarm_metric() {
  return MetricInfo{
      "swarm",
      "swarm metrics of every step (docs/metrics.md §M; metrics.csv; scenario section metrics:)",
      {
          figure("swarm_order_mean", "", "mean over steps of the order (mean neighbour cosine, docs/metrics.md §M)", "order_mean"),
          figure("swarm_order_final", "", "order at the last step"),
          figure("swarm_polarisation_mean", "fraction", "mean over steps of the polarisation |sum v| / sum |v|"),
          figure("swarm_polarisation_final", "fraction", "polarisation at the last step"),
          figure("swarm_safety_min", "fraction", "smallest agent-agent safety (1 - overlapping pairs / pairs) of any step"),
          figure("swarm_safety_obs_min", "fraction", "smallest agent-obstacle safety of any step"),
          figure("swarm_union_mean", "fraction", "mean over steps of the union (N - components) / (N - 1)"),
          figure("swarm_union_final", "fraction", "union at the last step", "union_end"),
          figure("swarm_connectivity_mean", "", "mean of the algebraic connectivity lambda2/N over the steps it was computed at"),
          figure("swarm_connectivity_final", "", "algebraic connectivity lambda2/N at the last step"),
          figure("swarm_deviation_energy_mean_m2", "m2", "mean over steps of the deviation energy"),
          figure("swarm_cohesion_radius_final_m", "m", "largest distance of a robot from the centroid at the last step"),
          figure("swarm_largest_cluster_final", "fraction", "largest connected cluster / N at the last step"),
          figure("swarm_speed_mean_mps", "m/s", "mean over steps of the mean robot speed"),
      },
      [](const Model& model) -> std::unique_ptr<RunProbe> {
        if (!model.metrics.enabled) return nullptr;
        return std::make_unique<SwarmProbe>(model);
      }};
}

}  // namespace flocksim
