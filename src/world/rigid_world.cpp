#include "world/rigid_world.hpp"

#include <chipmunk/chipmunk.h>
#include <fcntl.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <mutex>
#include <stdexcept>
#include <variant>

#include <fmt/core.h>

namespace flocksim {

namespace {

// The foot-bot's contact materials in ARGoS's dynamics2d: the body has no
// elasticity and friction 0.7; a static box or cylinder no elasticity and
// friction 0.1. Chipmunk multiplies the two shapes' values (robot–robot 0.49,
// robot–obstacle 0.07).
constexpr double kRobotElasticity = 0.0, kRobotFriction = 0.7;
constexpr double kObstacleElasticity = 0.0, kObstacleFriction = 0.1;
// ARGoS's foot-bot carries a gripper body pinned to the base (1/20 of the mass,
// the same moment); its gear joint's torque limit is never reached at a
// foot-bot's speeds, so the two move as one body, folded in here.
constexpr double kGripperMassShare = 1.0 / 20.0;
// A half-plane wall is a static polygon this deep and this wide, m: a hundred
// times a scenario's largest coordinate, and small enough that its edge is
// placed to ~1e-8 m in doubles.
constexpr double kWallExtent = 1e8;

// Debian's libchipmunk is built with its debug checks on, and the first space a
// process creates prints a two-line banner on stdout, which would corrupt the
// CLI's JSON and CSV there. The banner is printed once per process, so the first
// space is made with stdout pointed at /dev/null (flushed before and after).
void silence_chipmunk_banner() {
  static std::once_flag once;
  std::call_once(once, [] {
    std::fflush(stdout);
    const int saved = dup(STDOUT_FILENO);
    const int null = open("/dev/null", O_WRONLY);
    if (saved >= 0 && null >= 0) dup2(null, STDOUT_FILENO);
    cpSpaceFree(cpSpaceNew());
    std::fflush(stdout);
    if (saved >= 0 && null >= 0) dup2(saved, STDOUT_FILENO);
    if (null >= 0) close(null);
    if (saved >= 0) close(saved);
  });
}

cpVect cpv2(const Eigen::Vector2d& v) { return cpv(v.x(), v.y()); }

// A static shape's cut by the plane z = 0, or a reason why it has none usable.
struct Cut {
  std::vector<cpVect> polygon;  // counter-clockwise, or empty for a circle
  cpVect center = cpvzero;
  double radius = 0.0;
  bool empty = false;  // the obstacle does not reach z = 0
  std::string problem;
};

Cut cut_of(const Obstacle& o) {
  Cut c;
  std::visit(
      [&](const auto& s) {
        using S = std::decay_t<decltype(s)>;
        if constexpr (std::is_same_v<S, Circle>) {
          c.center = cpv2(s.center);
          c.radius = s.radius;
        } else if constexpr (std::is_same_v<S, Cylinder>) {
          c.empty = !(s.z_min <= 0.0 && 0.0 <= s.z_max);
          c.center = cpv2(s.center);
          c.radius = s.radius;
        } else if constexpr (std::is_same_v<S, Sphere>) {
          const double h = std::abs(s.center.z());
          c.empty = !(h < s.radius);
          c.center = cpv(s.center.x(), s.center.y());
          c.radius = c.empty ? 0.0 : std::sqrt(s.radius * s.radius - h * h);
        } else if constexpr (std::is_same_v<S, Box>) {
          c.empty = !(s.min_corner.z() <= 0.0 && 0.0 <= s.max_corner.z());
          const Vec3& a = s.min_corner;
          const Vec3& b = s.max_corner;
          c.polygon = {cpv(a.x(), a.y()), cpv(b.x(), a.y()), cpv(b.x(), b.y()), cpv(a.x(), b.y())};
        } else if constexpr (std::is_same_v<S, ConvexPolygon>) {
          for (const Eigen::Vector2d& v : s.vertices) c.polygon.push_back(cpv2(v));
        } else if constexpr (std::is_same_v<S, Plane>) {
          // Solid where n·(q − p) < 0; at z = 0 that is the half-plane behind the
          // line n_xy·(x, y) = n·p, a deep rectangle here.
          const Eigen::Vector2d n = s.normal.template head<2>();
          const double nh = n.norm();
          if (!(nh > 1e-9)) {
            c.problem = "its normal is vertical, so its cut by the robots' plane z = 0 is no wall";
            return;
          }
          const Eigen::Vector2d u = n / nh, t(-u.y(), u.x());
          const Eigen::Vector2d foot = u * (s.normal.dot(s.point) / nh);  // the line's point nearest the origin
          const Eigen::Vector2d back = foot - kWallExtent * u;
          c.polygon = {cpv2(foot - kWallExtent * t), cpv2(foot + kWallExtent * t), cpv2(back + kWallExtent * t),
                       cpv2(back - kWallExtent * t)};
        }
      },
      o);
  return c;
}

}  // namespace

std::string rigid_physics_problem(const Model& model) {
  if (model.world.periodic()) return "needs an open world (world.periodic is set)";
  for (std::size_t i = 0; i < model.robots.size(); ++i)
    if (model.robots[i].kinematics != Kinematics::Unicycle)
      return fmt::format("moves differential-drive robots only, and robot {} is not (the method '{}' does not use "
                         "unicycle kinematics)",
                         i, model.controller);
  for (std::size_t k = 0; k < model.world.obstacles().size(); ++k) {
    const Cut c = cut_of(model.world.obstacles()[k]);
    if (!c.problem.empty()) return fmt::format("obstacle {}: {}", k, c.problem);
  }
  return "";
}

struct RigidWorld::Impl {
  cpSpace* space = nullptr;
  std::vector<cpBody*> bodies, controls;
  std::vector<cpShape*> shapes;
  std::vector<cpConstraint*> constraints;
  int iterations = 10;

  ~Impl() {
    // The space first: freeing it still touches its bodies.
    if (space) cpSpaceFree(space);
    for (cpConstraint* c : constraints) cpConstraintFree(c);
    for (cpShape* s : shapes) cpShapeFree(s);
    for (cpBody* b : bodies) cpBodyFree(b);
    for (cpBody* b : controls) cpBodyFree(b);
  }
};

RigidWorld::RigidWorld(const Model& model, const std::vector<Vec3>& positions, const std::vector<double>& headings)
    : impl_(std::make_unique<Impl>()) {
  if (const std::string problem = rigid_physics_problem(model); !problem.empty())
    throw std::invalid_argument("world.physics: rigid " + problem);
  silence_chipmunk_banner();
  Impl& w = *impl_;
  w.iterations = model.rigid.iterations;
  w.space = cpSpaceNew();
  // ARGoS sets the solver's iterations to its own `iterations` (10), the same
  // number as its sub-steps per tick; Chipmunk's other defaults (collision slop
  // 0.1 m, bias, persistence, the bounding-box tree) are ARGoS's too. The tree
  // stays: Chipmunk's spatial hash (cpSpaceUseSpatialHash, cells 0.17–0.5 m,
  // 10⁴–4·10⁴ of them) ran 10⁴ foot-bots no faster (5.00 s against 5.01 s of
  // CPU for 20 steps), changes the contact order and so the trajectory, and
  // would put a half-plane wall's rectangle into every cell it spans.
  cpSpaceSetIterations(w.space, w.iterations);

  cpBody* ground = cpSpaceGetStaticBody(w.space);
  for (const Obstacle& o : model.world.obstacles()) {
    const Cut c = cut_of(o);
    if (c.empty) continue;
    cpShape* s = c.polygon.empty()
                     ? cpCircleShapeNew(ground, c.radius, c.center)
                     : cpPolyShapeNew(ground, static_cast<int>(c.polygon.size()), c.polygon.data(), cpTransformIdentity, 0.0);
    cpShapeSetElasticity(s, kObstacleElasticity);
    cpShapeSetFriction(s, kObstacleFriction);
    cpSpaceAddShape(w.space, s);
    w.shapes.push_back(s);
  }

  const RigidPhysics& rp = model.rigid;
  const std::size_t n = positions.size();
  w.bodies.reserve(n);
  w.controls.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double r = model.robots[i].body_radius;
    // ARGoS's moment for each of the base and gripper bodies is
    // cpMomentForCircle(m, 0, 2r) = 2·m·r² (the diameter passed as a radius).
    const double mass = rp.mass * (1.0 + kGripperMassShare);
    const double moment = 2.0 * cpMomentForCircle(rp.mass, 0.0, 2.0 * r, cpvzero);
    cpBody* body = cpSpaceAddBody(w.space, cpBodyNew(mass, moment > 0.0 ? moment : rp.mass * 1e-6));
    cpBodySetPosition(body, cpv(positions[i].x(), positions[i].y()));
    cpBodySetAngle(body, headings[i]);
    w.bodies.push_back(body);
    if (r > 0.0) {
      cpShape* s = cpSpaceAddShape(w.space, cpCircleShapeNew(body, r, cpvzero));
      cpShapeSetElasticity(s, kRobotElasticity);
      cpShapeSetFriction(s, kRobotFriction);
      w.shapes.push_back(s);
    }
    cpBody* control = cpSpaceAddBody(w.space, cpBodyNewKinematic());
    cpBodySetPosition(control, cpv(positions[i].x(), positions[i].y()));
    w.controls.push_back(control);
    // The drive: velocity-only constraints (no position correction), each
    // limited, so a blocked robot pushes with at most max_force / max_torque.
    cpConstraint* pivot = cpSpaceAddConstraint(w.space, cpPivotJointNew2(body, control, cpvzero, cpvzero));
    cpConstraintSetMaxBias(pivot, 0.0);
    cpConstraintSetMaxForce(pivot, rp.max_force);
    cpConstraint* gear = cpSpaceAddConstraint(w.space, cpGearJointNew(body, control, 0.0, 1.0));
    cpConstraintSetMaxBias(gear, 0.0);
    cpConstraintSetMaxForce(gear, rp.max_torque);
    w.constraints.push_back(pivot);
    w.constraints.push_back(gear);
  }
}

RigidWorld::~RigidWorld() = default;

void RigidWorld::drive(int i, double v, double omega, const Eigen::Vector2d& extra) {
  cpBody* body = impl_->bodies[static_cast<std::size_t>(i)];
  cpBody* control = impl_->controls[static_cast<std::size_t>(i)];
  const double a = cpBodyGetAngle(body);
  cpBodySetVelocity(control, cpv(v * std::cos(a) + extra.x(), v * std::sin(a) + extra.y()));
  cpBodySetAngularVelocity(control, omega);
}

void RigidWorld::step(double dt) {
  const double h = dt / impl_->iterations;
  for (int k = 0; k < impl_->iterations; ++k) cpSpaceStep(impl_->space, h);
}

Eigen::Vector2d RigidWorld::position(int i) const {
  const cpVect p = cpBodyGetPosition(impl_->bodies[static_cast<std::size_t>(i)]);
  return {p.x, p.y};
}

double RigidWorld::angle(int i) const { return cpBodyGetAngle(impl_->bodies[static_cast<std::size_t>(i)]); }

Eigen::Vector2d RigidWorld::velocity(int i) const {
  const cpVect v = cpBodyGetVelocity(impl_->bodies[static_cast<std::size_t>(i)]);
  return {v.x, v.y};
}

void RigidWorld::reset_body(int i, const Eigen::Vector2d& p, double angle) {
  cpBody* body = impl_->bodies[static_cast<std::size_t>(i)];
  cpBodySetPosition(body, cpv2(p));
  cpBodySetAngle(body, angle);
  cpBodySetVelocity(body, cpvzero);
  cpBodySetAngularVelocity(body, 0.0);
  cpSpaceReindexShapesForBody(impl_->space, body);
}

}  // namespace flocksim
