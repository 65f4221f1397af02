#include "flocksim/world.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>
#include <utility>

namespace flocksim {

namespace {

// Below this, p is treated as sitting on the centre: its direction is meaningless
// and dividing by it would amplify rounding into an arbitrary surface point.
constexpr double kTinyDistance = 1e-12;

BoundaryPoint closest_on_sphere(const Sphere& s, const Vec3& p) {
  const Vec3 d = p - s.center;
  const double n = d.norm();
  const Vec3 dir = n > kTinyDistance ? Vec3(d / n) : Vec3::UnitX();
  BoundaryPoint bp;
  bp.point = s.center + s.radius * dir;
  bp.distance = n - s.radius;
  return bp;
}

BoundaryPoint closest_on_box(const Box& b, const Vec3& p) {
  BoundaryPoint bp;
  const bool inside = (p.array() >= b.min_corner.array()).all() && (p.array() <= b.max_corner.array()).all();
  if (!inside) {
    bp.point = p.cwiseMax(b.min_corner).cwiseMin(b.max_corner);
    bp.distance = (p - bp.point).norm();
    return bp;
  }
  // Inside: the nearest face wins; ties go to the lower axis and the min face so
  // the answer does not depend on floating-point noise in the comparison order.
  double best = kInfinity;
  int best_axis = 0;
  double best_value = b.min_corner.x();
  for (int a = 0; a < 3; ++a) {
    const double to_min = p[a] - b.min_corner[a];
    const double to_max = b.max_corner[a] - p[a];
    if (to_min < best) {
      best = to_min;
      best_axis = a;
      best_value = b.min_corner[a];
    }
    if (to_max < best) {
      best = to_max;
      best_axis = a;
      best_value = b.max_corner[a];
    }
  }
  bp.point = p;
  bp.point[best_axis] = best_value;
  // 0.0 - best keeps a surface point at +0 rather than -0 (both are "inside").
  bp.distance = 0.0 - best;
  return bp;
}

bool segment_hits_box(const Box& b, const Vec3& a, const Vec3& e) {
  // Slab test on the segment parameter t ∈ [0, 1]; closed slabs so grazing counts.
  double t0 = 0.0;
  double t1 = 1.0;
  const Vec3 d = e - a;
  for (int k = 0; k < 3; ++k) {
    if (d[k] == 0.0) {
      // Parallel to this slab (or a degenerate segment): only the start matters.
      if (a[k] < b.min_corner[k] || a[k] > b.max_corner[k]) return false;
      continue;
    }
    double ta = (b.min_corner[k] - a[k]) / d[k];
    double tb = (b.max_corner[k] - a[k]) / d[k];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 > t1) return false;
  }
  return true;
}

}  // namespace

World::World(std::vector<Sphere> spheres, std::vector<Box> boxes)
    : spheres_(std::move(spheres)), boxes_(std::move(boxes)) {
  // Rejecting bad geometry here keeps every later query free of NaN and of
  // inside-out boxes whose signed distance would be meaningless.
  for (std::size_t i = 0; i < spheres_.size(); ++i) {
    const Sphere& s = spheres_[i];
    if (!is_finite(s.center) || !std::isfinite(s.radius) || !(s.radius > 0.0)) {
      throw std::invalid_argument("sphere " + std::to_string(i) + ": centre must be finite and radius > 0");
    }
  }
  for (std::size_t i = 0; i < boxes_.size(); ++i) {
    const Box& b = boxes_[i];
    if (!is_finite(b.min_corner) || !is_finite(b.max_corner) ||
        !(b.max_corner.array() > b.min_corner.array()).all()) {
      throw std::invalid_argument("box " + std::to_string(i) +
                                  ": corners must be finite and max_corner > min_corner on every axis");
    }
  }
}

BoundaryPoint World::closest_on(int index, const Vec3& p) const {
  const int spheres = static_cast<int>(spheres_.size());
  if (index < 0 || index >= obstacle_count()) {
    throw std::out_of_range("World::closest_on: obstacle index " + std::to_string(index) + " out of range");
  }
  BoundaryPoint bp = index < spheres ? closest_on_sphere(spheres_[index], p)
                                     : closest_on_box(boxes_[index - spheres], p);
  bp.obstacle = index;
  return bp;
}

BoundaryPoint World::closest(const Vec3& p) const {
  BoundaryPoint best;
  for (int i = 0, n = obstacle_count(); i < n; ++i) {
    BoundaryPoint bp = closest_on(i, p);
    if (bp.distance < best.distance) best = bp;
  }
  return best;
}

bool World::inside(const Vec3& p) const {
  for (const Sphere& s : spheres_) {
    if ((p - s.center).squaredNorm() <= s.radius * s.radius) return true;
  }
  for (const Box& b : boxes_) {
    if ((p.array() >= b.min_corner.array()).all() && (p.array() <= b.max_corner.array()).all()) return true;
  }
  return false;
}

bool World::segment_blocked(const Vec3& a, const Vec3& b) const {
  for (const Sphere& s : spheres_) {
    if (point_segment_distance(s.center, a, b) <= s.radius) return true;
  }
  for (const Box& box : boxes_) {
    if (segment_hits_box(box, a, b)) return true;
  }
  return false;
}

std::vector<BoundaryPoint> World::closest_points_within(const Vec3& p, double range) const {
  std::vector<BoundaryPoint> out;
  for (int i = 0, n = obstacle_count(); i < n; ++i) {
    BoundaryPoint bp = closest_on(i, p);
    if (bp.distance < range) out.push_back(bp);
  }
  return out;
}

double point_segment_distance(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 ab = b - a;
  const double len2 = ab.squaredNorm();
  if (!(len2 > 0.0)) return (p - a).norm();
  const double t = std::clamp((p - a).dot(ab) / len2, 0.0, 1.0);
  return (p - (a + t * ab)).norm();
}

}  // namespace flocksim
