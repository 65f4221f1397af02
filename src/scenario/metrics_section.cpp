// The `metrics:` section: the swarm metrics of docs/metrics.md §M measured on every
// run (docs/metrics.md#in-runs), whatever the method.
#include <fmt/core.h>

#include "loader_impl.hpp"

namespace flocksim::detail {

void Loader::load_metrics(const Section& top) {
  MetricsConfig& metrics = scenario_.model.metrics;
  const Section section = open(top, "metrics", keys_of("metrics"));
  metrics.enabled =
      choice(section, "enabled", "true", {"true", "false"}, " (false: no metrics.csv and no swarm_* figures)").value ==
      "true";
  // 0 stands for the defaults, resolved once the robots are (scenario.cpp; a
  // Model built in code gets them from the probe).
  Field<double> link_range = number(section, "link_range", 0.0);
  check(link_range, link_range.value >= 0.0, "must be >= 0 (m; 0 = the robots' shortest comm range)");
  Field<double> deviation = number(section, "deviation_distance", 0.0);
  check(deviation, deviation.value >= 0.0, "must be >= 0 (m; 0 = link_range / 1.2)");
  Field<long long> every = integer(section, "every", 0, 0);
  const Field<std::string> connectivity =
      choice(section, "connectivity", "every", {"every", "end", "off"},
             " (every: on the metrics.every schedule; end: the last step only; off: never)");
  metrics.link_range = link_range.value;
  metrics.deviation_distance = deviation.value;
  metrics.every = static_cast<int>(every.value);
  metrics.connectivity = connectivity.value == "end"   ? MetricsConfig::Connectivity::kEnd
                         : connectivity.value == "off" ? MetricsConfig::Connectivity::kOff
                                                       : MetricsConfig::Connectivity::kScheduled;
}

}  // namespace flocksim::detail
