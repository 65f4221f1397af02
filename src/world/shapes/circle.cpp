// Circle: a disc in the xy-plane, i.e. an infinitely tall circular cylinder.
#include <cmath>
#include <string>

#include "planar.hpp"

namespace flocksim {

using shapes_detail::closest_on_segment2;
using shapes_detail::finite2;
using shapes_detail::kTinyDistance;
using shapes_detail::P2;
using shapes_detail::xy;

const char* shape_name(const Circle&) { return "circle"; }

std::string shape_problem(Circle& c) {
  if (!finite2(c.center) || !std::isfinite(c.radius) || !(c.radius > 0.0)) {
    return "centre must be finite and radius > 0";
  }
  return "";
}

BoundaryPoint closest_boundary(const Circle& c, const Vec3& p) {
  const P2 d = xy(p) - c.center;
  const double n = d.norm();
  const P2 dir = n > kTinyDistance ? P2(d / n) : P2::UnitX();
  const P2 q = c.center + c.radius * dir;
  BoundaryPoint bp;
  bp.point = Vec3(q.x(), q.y(), p.z());
  bp.distance = n - c.radius;
  bp.normal = Vec3(dir.x(), dir.y(), 0.0);
  return bp;
}

bool contains(const Circle& c, const Vec3& p) { return (xy(p) - c.center).squaredNorm() <= c.radius * c.radius; }

bool segment_hits(const Circle& c, const Vec3& a, const Vec3& b) {
  if (shapes_detail::beyond_on_axis(a.x(), b.x(), c.center.x(), c.radius) ||
      shapes_detail::beyond_on_axis(a.y(), b.y(), c.center.y(), c.radius))
    return false;
  return (closest_on_segment2(c.center, xy(a), xy(b)) - c.center).norm() <= c.radius;
}

// As the sphere's ray test, for the infinite cylinder (d need not be
// horizontal: t still measures distance along the 3D ray).
double ray_enter(const Circle& circle, const Vec3& o, const Vec3& d, double t_max) {
  const P2 m = xy(o) - circle.center;
  const P2 dxy = xy(d);
  const double c = m.squaredNorm() - circle.radius * circle.radius;
  if (c <= 0.0) return 0.0;
  const double b = m.dot(dxy);
  if (b >= 0.0) return kInfinity;  // also covers a vertical ray (dxy = 0)
  const double disc = b * b - dxy.squaredNorm() * c;
  if (disc < 0.0) return kInfinity;
  const double t = c / (-b + std::sqrt(disc));
  return t <= t_max ? t : kInfinity;
}

}  // namespace flocksim
