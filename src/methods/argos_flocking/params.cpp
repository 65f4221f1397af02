#include "methods/argos_flocking/params.hpp"

namespace flocksim {

void ArgosFlockingParams::visit(ParamVisitor& v) {
  v.number(positive({.key = "target_distance", .unit = "m", .doc = "D: Lennard-Jones equilibrium distance, f(D) = 0 (ARGoS: 75 cm; docs/baseline-models.md §C.5)"}), target_distance);
  v.number(positive({.key = "gain", .unit = "m²/s", .doc = "G of f(r) = −(G/r)((D/r)^{2E} − (D/r)^E) (ARGoS: 1000 in cm units = 0.1 m²/s)"}), gain);
  v.number(positive({.key = "exponent", .unit = "", .doc = "E of the generalised Lennard-Jones f(r) (ARGoS: 2)"}), exponent);
  v.number(positive({.key = "blob_range_factor", .unit = "", .doc = "blobs closer than factor·D enter the flocking vector (ARGoS: 1.8)"}), blob_range_factor);
  v.number(non_negative({.key = "light_factor", .unit = "", .doc = "the light vector's length as a fraction of swarm.max_speed (ARGoS: 0.25)"}), light_factor);
  v.angle_deg({.key = "hard_turn_angle_deg", .unit = "deg", .doc = "|angle of h| above which the robot turns on the spot (HARD_TURN; ARGoS: 90)", .min = 0.0, .max = 180.0}, hard_turn_angle);
  v.angle_deg({.key = "soft_turn_angle_deg", .unit = "deg", .doc = "HARD_TURN ends (to SOFT_TURN) at or below this |angle| (ARGoS: 70)", .min = 0.0, .max = 180.0}, soft_turn_angle);
  v.angle_deg({.key = "no_turn_angle_deg", .unit = "deg", .doc = "SOFT_TURN ends (to NO_TURN) at or below this |angle| (ARGoS: 10)", .min = 0.0, .max = 180.0}, no_turn_angle);
}

}  // namespace flocksim
