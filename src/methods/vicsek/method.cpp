// Vicsek et al. (1995)'s registration (docs/baseline-models.md §C.3): constant-speed point
// particles in a periodic box, its order parameter v_a as the figures.
#include <fmt/format.h>

#include <cmath>
#include <numbers>

#include "flocksim/batch.hpp"
#include "flocksim/registry.hpp"
#include "flocksim/simulation.hpp"
#include "flocksim/swarm_metrics.hpp"
#include "methods/vicsek/vicsek_controller.hpp"

namespace flocksim {

namespace {

// The factory hands a particle η, its interaction radius (its own sensing
// range) and its noise stream; nothing else of the Model.
std::unique_ptr<Controller> create(const Model& model, int robot, std::uint64_t seed) {
  const RobotSpec& self = model.robots.at(static_cast<std::size_t>(robot));
  return std::make_unique<VicsekController>(model.params<VicsekParams>(), self.sensing_range, seed);
}

// The model is planar (C.3: θ is an angle in the plane), whatever swarm.planar says.
void resolve(Model& model, const std::vector<std::string>& /*written*/) {
  for (RobotSpec& r : model.robots) r.planar = true;
}

// v_a = ‖Σ v_i‖ / (N v₀) (C.3) on the true velocities, every step: the last
// value and the mean after the transient.
class OrderProbe final : public RunProbe {
 public:
  explicit OrderProbe(const Model& model) : transient_(model.params<VicsekParams>().transient_fraction) {}
  void start(const Simulation& sim) override { initial_ = polarisation(sim.velocities()); }
  void step(const Simulation& sim) override { series_.push_back(polarisation(sim.velocities())); }
  void finish(const Simulation& /*sim*/, RunSummary& s) override {
    // Steps k with k > transient·K (k = 1..K); at least the last one.
    const std::size_t total = series_.size();
    std::size_t first = static_cast<std::size_t>(std::floor(transient_ * static_cast<double>(total)));
    if (first >= total && total > 0) first = total - 1;
    double sum = 0.0;
    for (std::size_t k = first; k < total; ++k) sum += series_[k];
    const double mean = total > first ? sum / static_cast<double>(total - first) : initial_;
    double var = 0.0;
    for (std::size_t k = first; k < total; ++k) var += (series_[k] - mean) * (series_[k] - mean);
    s.add_figure("va_initial", FigureValue::number(initial_));
    s.add_figure("va_final", FigureValue::number(total ? series_.back() : initial_));
    s.add_figure("va_mean", FigureValue::number(mean));
    s.add_figure("va_sd", FigureValue::number(total > first + 1 ? std::sqrt(var / static_cast<double>(total - first - 1)) : 0.0));
  }

 private:
  double transient_;
  double initial_ = 0.0;
  std::vector<double> series_;
};

}  // namespace

MethodInfo vicsek_method() {
  MethodInfo m;
  m.name = "vicsek";
  m.description = "Vicsek et al. 1995: constant-speed particles align with the mean heading within r, plus uniform noise";
  m.success_rule = "the run reaches its time limit (no goal; the figure is the order parameter v_a)";
  m.example = "baselines/vicsek.yaml";
  m.needs.kinematics = Kinematics::ConstantSpeed;
  m.needs.planar = true;
  m.needs.localisation = Localisation::None;
  m.needs.line_of_sight = false;
  m.needs.dt = 1.0;
  m.needs.max_steps = 1000;
  m.needs.max_speed = 0.03;   // v₀ (paper)
  m.needs.body_radius = 0.0;  // point particles
  m.needs.process_noise_sigma = 0.0;
  m.needs.comm_range = 1.0;   // r (paper)
  m.needs.information = "no robot localises or knows a goal; each senses the headings (velocities) of the "
                        "neighbours within r and its own; no messages";
  m.status_columns = {"neighbours", "commanded_heading"};
  m.defaults = [](int) { return AnyParams::of(VicsekParams{}); };
  m.resolve = resolve;
  m.create = create;
  m.probe = [](const Model& model) { return std::make_unique<OrderProbe>(model); };
  m.figures = {
      {.name = "va_initial", .unit = "", .doc = "Vicsek's order parameter v_a = ‖Σ v_i‖ / (N v₀) on the initial state"},
      {.name = "va_final", .unit = "", .doc = "v_a after the last step"},
      {.name = "va_mean", .unit = "", .doc = "mean of v_a over the steps after vicsek.transient_fraction of the run",
       .batch = "va_mean", .label = "v_a"},
      {.name = "va_sd", .unit = "", .doc = "standard deviation of v_a over the same steps (its fluctuation in time)",
       .batch = "va_sd_mean"},
  };
  m.plots = {"trajectories", "headings"};
  return m;
}

}  // namespace flocksim
