// Sphere: the 3D ball of radius r about its centre.
#include <cmath>
#include <string>

#include "planar.hpp"

namespace flocksim {

using shapes_detail::kTinyDistance;

const char* shape_name(const Sphere&) { return "sphere"; }

std::string shape_problem(Sphere& s) {
  if (!is_finite(s.center) || !std::isfinite(s.radius) || !(s.radius > 0.0)) {
    return "centre must be finite and radius > 0";
  }
  return "";
}

BoundaryPoint closest_boundary(const Sphere& s, const Vec3& p) {
  const Vec3 d = p - s.center;
  const double n = d.norm();
  const Vec3 dir = n > kTinyDistance ? Vec3(d / n) : Vec3::UnitX();
  BoundaryPoint bp;
  bp.point = s.center + s.radius * dir;
  bp.distance = n - s.radius;
  bp.normal = dir;
  return bp;
}

bool contains(const Sphere& s, const Vec3& p) { return (p - s.center).squaredNorm() <= s.radius * s.radius; }

bool segment_hits(const Sphere& s, const Vec3& a, const Vec3& b) {
  for (int k = 0; k < 3; ++k)
    if (shapes_detail::beyond_on_axis(a[k], b[k], s.center[k], s.radius)) return false;
  return point_segment_distance(s.center, a, b) <= s.radius;
}

double ray_enter(const Sphere& s, const Vec3& o, const Vec3& d, double t_max) {
  const Vec3 m = o - s.center;
  const double c = m.squaredNorm() - s.radius * s.radius;
  if (c <= 0.0) return 0.0;
  const double b = m.dot(d);
  if (b >= 0.0) return kInfinity;  // outside and not approaching
  const double disc = b * b - c;
  if (disc < 0.0) return kInfinity;
  // c / (−b + √disc) is the near root without the cancellation of −b − √disc.
  const double t = c / (-b + std::sqrt(disc));
  return t <= t_max ? t : kInfinity;
}

}  // namespace flocksim
