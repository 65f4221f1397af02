// The light sensor (world.light, swarm.light_sensor): the light's direction when it is
// within range and no other robot's body stands on the ray from the ground point to
// it. ARGoS's foot-bot light sensor works this way (docs/baseline-models.md §C.5): the
// reading is zero beyond 2.5 × the light's intensity, and the ray, which rises from the
// floor to the light, is stopped by a body only where it is still below that body's top.
#include <algorithm>
#include <cmath>

#include "flocksim/sensing.hpp"

namespace flocksim {

bool light_ray_blocked(const Vec3& from, const Vec3& light, const Vec3& centre, double radius, double height) {
  const double dx = light.x() - from.x(), dy = light.y() - from.y();
  const double fx = from.x() - centre.x(), fy = from.y() - centre.y();
  const double qa = dx * dx + dy * dy;
  const double c = fx * fx + fy * fy - radius * radius;
  // A ray that starts inside the disc (bodies overlapping) does not enter it: the
  // segment query of ARGoS's 2D engine reports no hit then, and neither does this.
  if (!(qa > 0.0) || c <= 0.0) return false;
  const double qb = fx * dx + fy * dy;
  const double disc = qb * qb - qa * c;
  if (disc < 0.0) return false;
  const double t = (-qb - std::sqrt(disc)) / qa;  // where the ray enters the disc, as a fraction of the way
  if (!(t >= 0.0 && t <= 1.0)) return false;
  const double z = from.z() + t * (light.z() - from.z());
  return z >= centre.z() && z <= centre.z() + height;
}

std::optional<Vec3> sense_light(int i, const Vec3& light, double range, const std::vector<Vec3>& positions,
                                const SpatialGrid& grid, std::vector<int>& scratch, const std::vector<double>* radii,
                                double max_radius, double body_height) {
  const Vec3& p = positions[static_cast<std::size_t>(i)];
  const Vec3 to = light - p;
  if (!(to.norm() <= range)) return std::nullopt;
  if (!radii || !(max_radius > 0.0) || !(body_height > 0.0)) return to;
  // Only the part of the ray below the bodies' top can be blocked: up to the fraction
  // t_max of the way (all of it when the light is no higher than a body). Robots
  // stand in one plane, so candidates are those within max_radius of that part.
  const double rise = to.z();
  const double t_max = rise > body_height ? body_height / rise : 1.0;
  const Vec3 half(0.5 * t_max * to.x(), 0.5 * t_max * to.y(), 0.0);
  scratch.clear();
  grid.query(p + half, half.norm() + max_radius, scratch);
  for (int j : scratch) {
    if (j == i) continue;
    const auto sj = static_cast<std::size_t>(j);
    if (light_ray_blocked(p, light, positions[sj], (*radii)[sj], body_height)) return std::nullopt;
  }
  return to;
}

}  // namespace flocksim
