// The ARGoS foot-bot flocking workload's registration (docs/baseline-models.md §C.5): what
// it needs from the engine (foot-bots: differential drive, 10 ticks/s, solid
// bodies, an omnidirectional camera, a light sensor that bodies block) and its controller.
#include <cmath>

#include "flocksim/registry.hpp"
#include "methods/argos_flocking/argos_flocking.hpp"

namespace flocksim {

MethodInfo argos_flocking_method() {
  MethodInfo m;
  m.name = "argos_flocking";
  m.description =
      "ARGoS's foot-bot flocking example (docs/baseline-models.md §C.5): Lennard-Jones flocking over camera blobs towards a light";
  m.success_rule = "the run reaches its time limit (a performance workload: no success criterion of its own)";
  m.example = "baselines/argos_flocking.yaml";
  m.needs.kinematics = Kinematics::Unicycle;
  m.needs.planar = true;
  // The light sensor reads the light's direction (Observation::light): no robot localises.
  m.needs.localisation = Localisation::None;
  m.needs.line_of_sight = true;
  m.needs.dt = 0.1;  // 10 control ticks per second
  m.needs.max_steps = 600;
  m.needs.max_speed = 0.1;     // 10 cm/s
  m.needs.body_radius = 0.085;  // the foot-bot
  m.needs.wheel_base = 0.14;
  // The controller asks an outer wheel for up to 2·max_speed in SOFT_TURN
  // (|h|·(2 − f)); ARGoS's example never clamps it, so neither does the engine.
  m.needs.wheel_max_speed = 0.2;
  m.needs.process_noise_sigma = 0.0;
  // The camera must see every blob that can enter the flocking vector (1.8·D = 1.35 m).
  m.needs.comm_range = 1.35;
  // The foot-bot light sensor (ARGoS's footbot_light rot_z_only): zero beyond 2.5 × the
  // example light's intensity 3.0, and blocked by a body the ray from the floor crosses
  // below the body's top (the foot-bot is 0.146899733 m tall).
  m.needs.light_range = 7.5;
  m.needs.light_occlusion = true;
  m.needs.body_height = 0.146899733;
  m.needs.information =
      "no communication, no localisation; omnidirectional camera: distance and bearing of the robots within "
      "swarm.comm_range (ARGoS's camera rays pass above the bodies: swarm.occlusion none); light sensor: the bearing "
      "of world.light when it is within swarm.light_sensor.range and no body stands on the ray (zero light vector "
      "otherwise); no goal";
  m.status_columns = {"turning", "blobs", "light"};
  m.defaults = [](int) { return AnyParams::of(ArgosFlockingParams{}); };
  m.check = [](const Model& model, const IssueSink& issue) {
    const auto& p = model.params<ArgosFlockingParams>();
    if (!(p.no_turn_angle <= p.soft_turn_angle && p.soft_turn_angle <= p.hard_turn_angle))
      issue("argos_flocking.soft_turn_angle_deg",
            "the thresholds must satisfy no_turn_angle_deg <= soft_turn_angle_deg <= hard_turn_angle_deg");
    if (!(p.hard_turn_angle > 0.0)) issue("argos_flocking.hard_turn_angle_deg", "must be > 0");
  };
  m.create = [](const Model& model, int robot, std::uint64_t) -> std::unique_ptr<Controller> {
    return std::make_unique<ArgosFlockingController>(model.params<ArgosFlockingParams>(),
                                                     model.robots.at(static_cast<std::size_t>(robot)));
  };
  m.plots = {"trajectories"};
  return m;
}

}  // namespace flocksim
