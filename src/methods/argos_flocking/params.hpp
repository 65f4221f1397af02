// The `argos_flocking:` section: ARGoS's foot-bot flocking example (docs/baseline-models.md §C.5), in SI units.
#pragma once

#include <Eigen/Core>

#include "flocksim/params.hpp"

namespace flocksim {

/// Parameters of the ARGoS foot-bot flocking controller (docs/baseline-models.md §C.5). ARGoS's
/// example is written in centimetres (f in cm/s with r in cm); these are the same
/// numbers in metres: D = 75 cm = 0.75 m, G = 1000 cm²/s = 0.1 m²/s.
struct ArgosFlockingParams {
  double target_distance = 0.75;    ///< D, the Lennard-Jones equilibrium distance, m, > 0
  double gain = 0.1;                ///< G, m²/s (ARGoS: 1000 cm²/s), > 0
  double exponent = 2.0;            ///< E, > 0
  double blob_range_factor = 1.8;   ///< blobs closer than factor·D enter the flocking vector, > 0
  double light_factor = 0.25;       ///< |light vector| = factor·max_speed, >= 0
  double hard_turn_angle = 1.5707963267948966;   ///< into HARD_TURN above this |angle|, rad (90°)
  double soft_turn_angle = 1.2217304763960306;   ///< HARD → SOFT at or below this, rad (70°)
  double no_turn_angle = 0.17453292519943295;    ///< SOFT → NO at or below this, rad (10°)

  void visit(ParamVisitor& v);
};

}  // namespace flocksim
