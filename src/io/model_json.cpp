// Writes the resolved Model as JSON. The method's parameters go through its own
// visit(), so a new method or parameter appears here without code in this file.
#include "flocksim/model_json.hpp"

#include <cmath>
#include <nlohmann/json.hpp>
#include <type_traits>
#include <variant>
#include <vector>

#include "flocksim/registry.hpp"

namespace flocksim {

namespace {

using nlohmann::ordered_json;

constexpr double kDegPerRad = 180.0 / 3.14159265358979323846;

// JSON has no inf/NaN: an unbounded value (a link cut that never ends) is null.
ordered_json num(double v) { return std::isfinite(v) ? ordered_json(v) : ordered_json(nullptr); }

ordered_json vec(const Vec3& v) { return ordered_json::array({num(v.x()), num(v.y()), num(v.z())}); }
ordered_json vec(const Eigen::Vector2d& v) { return ordered_json::array({num(v.x()), num(v.y())}); }

template <class Points>
ordered_json vecs(const Points& points) {
  ordered_json out = ordered_json::array();
  for (const auto& p : points) out.push_back(vec(p));
  return out;
}

ordered_json degrees(const std::vector<double>& radians) {
  ordered_json out = ordered_json::array();
  for (double r : radians) out.push_back(num(r * kDegPerRad));
  return out;
}

/// Writes every visited field into `out` under its YAML key, with its YAML spelling.
class JsonWriter final : public ParamVisitor {
 public:
  explicit JsonWriter(ordered_json& out) : out_(out) {}

  void number(const ParamDoc& d, double& value) override { put(d, num(value)); }
  void integer(const ParamDoc& d, int& value) override { put(d, value); }
  void flag(const ParamDoc& d, bool& value, std::string_view off, std::string_view on) override {
    put(d, std::string(value ? on : off));
  }
  void choice(const ParamDoc& d, int& index, std::span<const std::string_view> names) override {
    const bool valid = index >= 0 && index < static_cast<int>(names.size());
    put(d, valid ? ordered_json(std::string(names[static_cast<std::size_t>(index)])) : ordered_json(index));
  }
  void angle_deg(const ParamDoc& d, double& radians) override { put(d, num(radians * kDegPerRad)); }
  void point2(const ParamDoc& d, Eigen::Vector2d& value) override { put(d, vec(value)); }
  void points2(const ParamDoc& d, std::vector<Eigen::Vector2d>& value) override { put(d, vecs(value)); }
  void section(const ParamDoc& d, bool& present, const std::function<void(ParamVisitor&)>& fields) override {
    // An absent section is off: its keys would only be defaults nobody uses.
    if (!present) return put(d, nullptr);
    ordered_json sub = ordered_json::object();
    JsonWriter inner(sub);
    fields(inner);
    put(d, std::move(sub));
  }

 private:
  void put(const ParamDoc& d, ordered_json value) { out_[std::string(d.key)] = std::move(value); }
  ordered_json& out_;
};

ordered_json obstacle_json(const Obstacle& obstacle) {
  // No catch-all: a new Obstacle alternative does not compile until it is written here.
  return std::visit(
      [](const auto& s) -> ordered_json {
        using S = std::decay_t<decltype(s)>;
        if constexpr (std::is_same_v<S, Sphere>) {
          return {{"type", "sphere"}, {"center", vec(s.center)}, {"radius", num(s.radius)}};
        } else if constexpr (std::is_same_v<S, Box>) {
          return {{"type", "box"}, {"min", vec(s.min_corner)}, {"max", vec(s.max_corner)}};
        } else if constexpr (std::is_same_v<S, Circle>) {
          return {{"type", "circle"}, {"center", vec(s.center)}, {"radius", num(s.radius)}};
        } else if constexpr (std::is_same_v<S, ConvexPolygon>) {
          return {{"type", "polygon"}, {"vertices", vecs(s.vertices)}};
        } else if constexpr (std::is_same_v<S, Plane>) {
          return {{"type", "plane"}, {"point", vec(s.point)}, {"normal", vec(s.normal)}};
        } else if constexpr (std::is_same_v<S, Cylinder>) {
          // An uncapped end is null (JSON has no infinity).
          return {{"type", "cylinder"}, {"center", vec(s.center)}, {"radius", num(s.radius)},
                  {"z_min", num(s.z_min)}, {"z_max", num(s.z_max)}};
        } else {
          static_assert(!sizeof(S), "model_json: an Obstacle alternative has no JSON form");
        }
      },
      obstacle);
}

// The swarm.kinematics spelling, so that a reader can rebuild the scenario.
const char* kinematics_name(Kinematics k) {
  switch (k) {
    case Kinematics::Unicycle: return "unicycle";
    case Kinematics::DoubleIntegrator: return "double_integrator";
    case Kinematics::ConstantSpeed: return "constant_speed";
    case Kinematics::Holonomic: break;
  }
  return "holonomic";
}

ordered_json robot_json(const RobotSpec& r) {
  ordered_json j;
  j["id"] = r.id;
  j["leader"] = r.leader;
  j["localised"] = r.localised;
  j["max_speed"] = num(r.max_speed);
  j["sensing_range"] = num(r.sensing_range);
  j["comm_range"] = num(r.comm_range);
  j["sonar_range"] = num(r.sonar_range);
  j["body_radius"] = num(r.body_radius);
  j["line_of_sight"] = r.line_of_sight;
  j["kinematics"] = kinematics_name(r.kinematics);
  if (r.kinematics == Kinematics::Unicycle) {
    j["wheel_base"] = num(r.wheel_base);
    j["wheel_max_speed"] = num(r.wheel_max_speed);
  }
  if (r.use_sonar_ring) {
    const SonarRingSpec& s = r.sonar_ring;
    j["sonar_ring"] = {{"bearings_deg", degrees(s.bearings_rad)},
                       {"cone_deg", num(s.cone_rad * kDegPerRad)},
                       {"rays_per_sonar", s.rays_per_sonar},
                       {"min_range", num(s.min_range)},
                       {"max_range", num(s.max_range)},
                       {"see_robots", s.see_robots}};
  } else {
    j["sonar_ring"] = nullptr;
  }
  return j;
}

// What tools need to know about the method without naming it: which figures
// `flocksim plot` draws, which status columns the trajectory has, 2D or not, a leader or not.
ordered_json method_json(const Model& model) {
  const MethodInfo* info = find_method(model.controller);
  if (info == nullptr) return nullptr;
  return {{"name", info->name},
          {"plots", info->plots},
          {"status_columns", info->status_columns},
          {"planar", info->needs.planar},
          {"leader", info->needs.leader}};
}

ordered_json link_json(const std::optional<LinkQuality>& q) {
  if (!q) return nullptr;
  return {{"delay_steps", q->delay_steps}, {"loss_probability", num(q->loss_probability)}};
}

ordered_json comms_json(const CommsConfig& c) {
  return {{"delay_steps", c.delay_steps},
          {"loss_probability", num(c.loss_probability)},
          {"leader_links", link_json(c.leader_links)},
          {"peer_links", link_json(c.peer_links)},
          {"line_of_sight", c.line_of_sight}};
}

ordered_json deployment_json(const Deployment& d) {
  ordered_json j = {{"leader_position", vec(d.leader_position)},
                    {"follower_half_width", num(d.follower_half_width)},
                    {"max_redraws", d.max_redraws},
                    {"positions", vecs(d.positions)},
                    {"headings_deg", degrees(d.headings)},
                    {"initial_speed", num(d.initial_speed)},
                    {"region", d.region == DeploymentRegion::PeriodicBox ? "periodic_box" : "around_leader"},
                    {"random_headings", d.random_headings}};
  // Written only when set: model.json of runs without it is unchanged.
  if (d.no_overlap) j["no_overlap"] = true;
  if (d.no_overlap_gap > 0.0) j["no_overlap_gap"] = num(d.no_overlap_gap);
  if (!d.velocities.empty()) j["velocities"] = vecs(d.velocities);
  if (d.initial_velocity)
    j["initial_velocity"] = {{"min", vec(d.initial_velocity->min)}, {"max", vec(d.initial_velocity->max)}};
  return j;
}

ordered_json mission_json(const Mission& m) {
  return {{"goal", m.goal ? vec(*m.goal) : ordered_json(nullptr)},
          {"goal_tolerance", num(m.goal_tolerance)},
          {"stall_timeout", num(m.stall_timeout)}};
}

ordered_json faults_json(const Faults& f) {
  ordered_json disable = ordered_json::array();
  for (const DisableFault& d : f.disable) disable.push_back({{"robot", d.robot}, {"time", num(d.time)}});
  ordered_json cuts = ordered_json::array();
  for (const LinkCutFault& c : f.cuts)
    cuts.push_back({{"a", c.a}, {"b", c.b}, {"from", num(c.from)}, {"until", num(c.until)}});
  ordered_json gradient = ordered_json::array();
  for (int i = 0; i < 3; ++i) gradient.push_back(vec(Vec3(f.drift_gradient.row(i).transpose())));
  return {{"disable", std::move(disable)},
          {"cuts", std::move(cuts)},
          {"neighbour_noise_sigma", num(f.neighbour_noise_sigma)},
          {"sonar_noise_sigma", num(f.sonar_noise_sigma)},
          {"drift_velocity", vec(f.drift_velocity)},
          {"drift_gradient", std::move(gradient)},
          {"leader_loss_grace", num(f.leader_loss_grace)}};
}

}  // namespace

std::string model_json(const Model& model) {
  ordered_json j;
  j["format"] = kModelJsonFormat;
  j["name"] = model.name;
  j["controller"] = model.controller;
  j["method"] = method_json(model);
  j["dt"] = num(model.dt);
  j["max_steps"] = model.max_steps;
  j["process_noise_sigma"] = num(model.process_noise_sigma);
  j["contact"] = model.contact == ContactPolicy::Resolve ? "resolve" : "end_run";
  ordered_json params = ordered_json::object();
  JsonWriter writer(params);
  AnyParams copy = model.method_params;  // visit() takes its fields by reference
  copy.visit(writer);
  j["params"] = std::move(params);
  ordered_json robots = ordered_json::array();
  for (const RobotSpec& r : model.robots) robots.push_back(robot_json(r));
  j["robots"] = std::move(robots);
  j["comms"] = comms_json(model.comms);
  j["deployment"] = deployment_json(model.deployment);
  j["mission"] = mission_json(model.mission);
  j["faults"] = faults_json(model.faults);
  ordered_json obstacles = ordered_json::array();
  for (const Obstacle& o : model.world.obstacles()) obstacles.push_back(obstacle_json(o));
  j["world"] = {{"obstacles", std::move(obstacles)}};
  // Written only when set: model.json of runs without a light is unchanged.
  if (model.light) j["world"]["light"] = vec(*model.light);
  // How bodies moved and touched: a rigid run's figures are not a kinematic run's.
  j["world"]["robot_collisions"] = model.resolve_robot_collisions ? "resolve" : "off";
  j["world"]["physics"] = model.physics == Physics::Rigid ? "rigid" : "kinematic";
  if (model.physics == Physics::Rigid)
    j["world"]["rigid"] = {{"iterations", model.rigid.iterations},
                           {"mass", num(model.rigid.mass)},
                           {"max_force", num(model.rigid.max_force)},
                           {"max_torque", num(model.rigid.max_torque)}};
  return j.dump(2) + "\n";
}

}  // namespace flocksim
