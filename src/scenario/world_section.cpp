// The `world:` section: obstacles (in World's order of kinds, with each one's
// key path kept for later messages), contact policy and periodic boundaries;
// and the check that a written point is clear of every obstacle.
#include <fmt/core.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <numbers>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "flocksim/world.hpp"
#include "loader_impl.hpp"

namespace flocksim::detail {

void Loader::load_world(const Section& top) {
  const Section world = open(top, "world", keys_of("world"));
  Field<std::string> contact = choice(world, "contact", "end_run", {"end_run", "resolve"},
                                      " (end_run: a contact ends the run as a collision, as in the papers)");
  scenario_.model.contact = contact.value == "resolve" ? ContactPolicy::Resolve : ContactPolicy::EndRun;
  scenario_.model.resolve_robot_collisions =
      choice(world, "robot_collisions", "off", {"off", "resolve"},
             " (resolve: robots are solid discs, pushed apart after every step; off: bodies may overlap)")
          .value == "resolve";
  Field<std::string> physics =
      choice(world, "physics", "kinematic", {"kinematic", "rigid"},
             " (kinematic: each robot's own kinematics, contacts as position corrections; rigid: differential-drive "
             "robots as rigid discs in a 2D physics engine, as ARGoS's dynamics2d)");
  scenario_.model.physics = physics.value == "rigid" ? Physics::Rigid : Physics::Kinematic;
  if (scenario_.model.physics == Physics::Rigid && scenario_.model.resolve_robot_collisions)
    fail(physics, "cannot go with world.robot_collisions: resolve (the rigid bodies keep themselves apart; leave "
                  "robot_collisions out)");
  {
    const Section rigid = open(world, "rigid", keys_of("world.rigid"));
    RigidPhysics& rp = scenario_.model.rigid;
    const RigidPhysics defaults;
    rp.iterations = static_cast<int>(integer(rigid, "iterations", defaults.iterations, 1, 1000).value);
    rp.mass = number(rigid, "mass", defaults.mass).value;
    rp.max_force = number(rigid, "max_force", defaults.max_force).value;
    rp.max_torque = number(rigid, "max_torque", defaults.max_torque).value;
    if (rigid.find("iterations") || rigid.find("mass") || rigid.find("max_force") || rigid.find("max_torque"))
      check(physics, scenario_.model.physics == Physics::Rigid, "must be rigid when world.rigid is written");
  }
  const Section::Entry* list = world.find("obstacles");
  std::vector<Sphere> spheres;
  std::vector<Box> boxes;
  std::vector<Circle> circles;
  std::vector<ConvexPolygon> polygons;
  std::vector<Plane> planes;
  std::vector<Cylinder> cylinders;
  std::vector<std::string> sphere_paths, box_paths, circle_paths, polygon_paths, plane_paths, cylinder_paths;
  const std::string list_path = "world.obstacles";
  if (list && !list->value.IsNull()) {
    if (!list->value.IsSequence()) {
      add(value_mark(*list), list_path,
          fmt::format("expected a list of obstacles (- sphere: ... or - box: ...), got {}", describe(list->value)));
    } else {
      for (std::size_t i = 0; i < list->value.size(); ++i) {
        const YAML::Node item = list->value[i];
        const std::string item_path = indexed(list_path, i);
        record(item_path, item.Mark());
        const YAML::Mark item_mark = mark_known(item.Mark()) && !item.IsNull() ? item.Mark() : value_mark(*list);
        if (!item.IsMap() || item.size() != 1) {
          add(item_mark, item_path,
              fmt::format("expected a map with exactly one key (sphere, box, circle, polygon, regular_polygon, "
                          "rectangle, plane or cylinder), got {}",
                          item.IsMap() ? fmt::format("a map with {} keys", item.size()) : describe(item)));
          continue;
        }
        const Section shape = open(item, item_mark, item_path, keys_of("world.obstacles[]"));
        if (shape.find("sphere")) {
          const Section s = open(shape, "sphere", keys_of("world.obstacles[].sphere"));
          Field<Vec3> center = vector(s, "center", Vec3::Zero());
          Field<double> radius = number(s, "radius", 0.0);
          require(center, s, "sphere centre [x, y, z], m");
          require(radius, s, "sphere radius, m, > 0");
          check(radius, radius.value > 0.0, "must be > 0");
          if (center.ok && radius.ok) {
            spheres.push_back(Sphere{center.value, radius.value});
            sphere_paths.push_back(item_path);
          }
        } else if (shape.find("box")) {
          const Section b = open(shape, "box", keys_of("world.obstacles[].box"));
          Field<Vec3> lo = vector(b, "min", Vec3::Zero());
          Field<Vec3> hi = vector(b, "max", Vec3::Zero());
          require(lo, b, "lower corner [x, y, z], m");
          require(hi, b, "upper corner [x, y, z], m");
          if (lo.ok && hi.ok) {
            check(hi, (hi.value.array() > lo.value.array()).all(),
                  fmt::format("must be > min {} on every axis", format_vec(lo.value)));
            if (hi.ok) {
              boxes.push_back(Box{lo.value, hi.value});
              box_paths.push_back(item_path);
            }
          }
        } else if (shape.find("circle")) {
          const Section c = open(shape, "circle", keys_of("world.obstacles[].circle"));
          Field<Vec3> center = vector(c, "center", Vec3::Zero(), true);
          Field<double> radius = number(c, "radius", 0.0);
          require(center, c, "circle centre [x, y], m");
          require(radius, c, "circle radius, m, > 0");
          check(radius, radius.value > 0.0, "must be > 0");
          if (center.ok && radius.ok) {
            circles.push_back(Circle{center.value.head<2>(), radius.value});
            circle_paths.push_back(item_path);
          }
        } else if (shape.find("polygon")) {
          const Section poly = open(shape, "polygon", keys_of("world.obstacles[].polygon"));
          if (auto vertices = points2d(poly, "vertices", poly.ok)) {
            try {
              polygons.push_back(make_convex_polygon(std::move(*vertices)));
              polygon_paths.push_back(item_path);
            } catch (const std::invalid_argument& e) {
              add_at(child(poly.path, "vertices"), e.what());
            }
          }
        } else if (shape.find("plane")) {
          const Section pl = open(shape, "plane", keys_of("world.obstacles[].plane"));
          Field<Vec3> point = vector(pl, "point", Vec3::Zero());
          Field<Vec3> normal = vector(pl, "normal", Vec3::Zero());
          require(point, pl, "a point on the plane [x, y, z], m");
          require(normal, pl, "outward normal [x, y, z], pointing into free space");
          check(normal, normal.value.norm() > 0.0, "must be non-zero");
          if (point.ok && normal.ok) {
            planes.push_back(Plane{point.value, normal.value});
            plane_paths.push_back(item_path);
          }
        } else if (shape.find("cylinder")) {
          const Section c = open(shape, "cylinder", keys_of("world.obstacles[].cylinder"));
          Field<Vec3> center = vector(c, "center", Vec3::Zero(), true);
          Field<double> radius = number(c, "radius", 0.0);
          Field<double> z_min = number(c, "z_min", -kInfinity);
          Field<double> z_max = number(c, "z_max", kInfinity);
          require(center, c, "axis position [x, y], m");
          require(radius, c, "cylinder radius, m, > 0");
          check(radius, radius.value > 0.0, "must be > 0");
          if (z_min.ok) check(z_max, z_max.value > z_min.value, fmt::format("must be > z_min = {}", format_number(z_min.value)));
          if (center.ok && radius.ok && z_min.ok && z_max.ok) {
            cylinders.push_back(Cylinder{center.value.head<2>(), radius.value, z_min.value, z_max.value});
            cylinder_paths.push_back(item_path);
          }
        } else if (shape.find("regular_polygon") || shape.find("rectangle")) {
          const bool regular = shape.find("regular_polygon") != nullptr;
          const std::string kind = regular ? "regular_polygon" : "rectangle";
          const Section r = open(shape, kind, keys_of("world.obstacles[]." + kind));
          Field<Vec3> center = vector(r, "center", Vec3::Zero(), true);
          require(center, r, "centre [x, y], m");
          Field<double> rotation = number(r, "rotation_deg", 0.0);
          Field<double> a = number(r, regular ? "circumradius" : "width", 0.0);
          Field<double> b = regular ? Field<double>{} : number(r, "height", 0.0);
          Field<long long> sides = regular ? integer(r, "sides", 0, 3, 1000) : Field<long long>{};
          require(a, r, "m, > 0");
          check(a, a.value > 0.0, "must be > 0");
          if (regular && !sides.given && r.ok) report(sides, "required key missing (number of sides, >= 3)");
          if (!regular) {
            require(b, r, "m, > 0");
            check(b, b.value > 0.0, "must be > 0");
          }
          const bool ok = center.ok && rotation.ok && a.ok && (regular ? sides.ok && sides.given : b.ok);
          if (ok) {
            const double rot = rotation.value * std::numbers::pi / 180.0;
            // Finite, positive values can still round to coincident or infinite
            // vertices (a size tiny next to its centre, a huge rotation): found
            // by fuzz/fuzz_scenario.cpp as an escaping std::invalid_argument.
            try {
              polygons.push_back(regular ? regular_polygon(center.value.head<2>(), a.value,
                                                           static_cast<int>(sides.value), rot)
                                         : rectangle(center.value.head<2>(), a.value, b.value, rot));
              polygon_paths.push_back(item_path);
            } catch (const std::invalid_argument& e) {
              add_at(r.path, fmt::format("has no distinct, finite vertices in double precision (size too small "
                                         "for its centre, or a value too large): {}",
                                         e.what()));
            }
          }
        }
      }
    }
  }
  // World numbers spheres first, then boxes, circles, polygons, planes and
  // cylinders; keep each one's key path so later messages ("goal is inside
  // obstacle world.obstacles[2]") point into the file.
  obstacle_paths_ = sphere_paths;
  for (const auto* paths : {&box_paths, &circle_paths, &polygon_paths, &plane_paths, &cylinder_paths})
    obstacle_paths_.insert(obstacle_paths_.end(), paths->begin(), paths->end());
  try {
    std::vector<Obstacle> all;
    for (Sphere& o : spheres) all.emplace_back(std::move(o));
    for (Box& o : boxes) all.emplace_back(std::move(o));
    for (Circle& o : circles) all.emplace_back(std::move(o));
    for (ConvexPolygon& o : polygons) all.emplace_back(std::move(o));
    for (Plane& o : planes) all.emplace_back(std::move(o));
    for (Cylinder& o : cylinders) all.emplace_back(std::move(o));
    scenario_.model.world = World(std::move(all));
  } catch (const std::exception& e) {
    add_at(list_path, e.what());
    obstacle_paths_.clear();
  }
  // The one point light (docs/scenario-format.md "world"): [x, y] on the ground or [x, y, z].
  if (const Section::Entry* e = world.find("light"); e && !e->value.IsNull()) {
    Field<Vec3> light = vector(world, "light", Vec3::Zero(), e->value.IsSequence() && e->value.size() == 2);
    if (light.ok) scenario_.model.light = light.value;
  }
  // Periodic boundaries (docs/baseline-models.md §C.3): [L_x, L_y] wraps x and y, [L_x, L_y, L_z] all three.
  if (const std::optional<std::vector<double>> sizes = numbers(world, "periodic")) {
    const std::string path = child(world.path, "periodic");
    if (sizes->size() != 2 && sizes->size() != 3) {
      add_at(path, fmt::format("expected [L_x, L_y] or [L_x, L_y, L_z] (the box [0, L) per axis, m), got {} numbers",
                               sizes->size()));
    } else if (std::any_of(sizes->begin(), sizes->end(), [](double v) { return !(v > 0.0); })) {
      add_at(path, "every period must be > 0 (m)");
    } else {
      PeriodicBox box;
      for (std::size_t k = 0; k < sizes->size(); ++k) box.size[static_cast<int>(k)] = (*sizes)[k];
      scenario_.model.world.set_periodic(box);
    }
  }
}

void Loader::check_clear(Field<Vec3>& f, double body_radius, bool body_radius_ok) {
  if (!f.ok) return;
  const World& world = scenario_.model.world;
  const BoundaryPoint nearest = world.closest(f.value);
  if (nearest.obstacle < 0) return;
  const double radius = body_radius_ok ? body_radius : 0.0;
  if (nearest.distance <= 0.0) {
    fail(f, fmt::format("is inside obstacle {}", obstacle_name(nearest.obstacle)));
  } else if (nearest.distance <= radius) {
    fail(f, fmt::format("is within body_radius {} m of obstacle {} (clearance {} m)", format_number(radius),
                        obstacle_name(nearest.obstacle), format_number(nearest.distance)));
  }
}

}  // namespace flocksim::detail
