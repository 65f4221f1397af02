// World: one list of obstacles; every query visits each obstacle in index
// order (and, in a periodic world, each of its images) and calls that shape's
// overload (src/world/shapes/), so there is no per-kind bookkeeping here and a
// new shape needs no edit in this file.
#include "flocksim/world.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

namespace flocksim {

World::World(std::vector<Obstacle> obstacles) : obstacles_(std::move(obstacles)) {
  // Rejecting bad geometry here keeps every later query free of NaN and of
  // inside-out shapes whose signed distance would be meaningless; normalising
  // (polygons counter-clockwise) means every query may assume the normal form,
  // whoever built the shape. Messages count per kind ("polygon 1").
  std::vector<std::size_t> seen(std::variant_size_v<Obstacle>, 0);
  for (Obstacle& o : obstacles_) {
    const std::size_t k = seen[o.index()]++;
    std::visit(
        [k](auto& shape) {
          const std::string problem = shape_problem(shape);
          if (!problem.empty()) {
            throw std::invalid_argument(std::string(shape_name(shape)) + " " + std::to_string(k) + ": " + problem);
          }
        },
        o);
  }
}

namespace {

std::vector<Obstacle> concatenate(std::vector<Sphere> spheres, std::vector<Box> boxes, std::vector<Circle> circles,
                                  std::vector<ConvexPolygon> polygons) {
  std::vector<Obstacle> all;
  all.reserve(spheres.size() + boxes.size() + circles.size() + polygons.size());
  for (Sphere& s : spheres) all.emplace_back(std::move(s));
  for (Box& b : boxes) all.emplace_back(std::move(b));
  for (Circle& c : circles) all.emplace_back(std::move(c));
  for (ConvexPolygon& p : polygons) all.emplace_back(std::move(p));
  return all;
}

}  // namespace

World::World(std::vector<Sphere> spheres, std::vector<Box> boxes, std::vector<Circle> circles,
             std::vector<ConvexPolygon> polygons)
    : World(concatenate(std::move(spheres), std::move(boxes), std::move(circles), std::move(polygons))) {}

BoundaryPoint World::closest_on(int index, const Vec3& p) const {
  if (index < 0 || index >= obstacle_count()) {
    throw std::out_of_range("World::closest_on: obstacle index " + std::to_string(index) + " out of range");
  }
  const Obstacle& o = obstacles_[static_cast<std::size_t>(index)];
  BoundaryPoint best = std::visit([&p](const auto& shape) { return closest_boundary(shape, p); }, o);
  for (std::size_t i = 1; i < image_shifts_.size(); ++i) {
    // The image at +s seen from p is the obstacle seen from p − s.
    const Vec3& s = image_shifts_[i];
    BoundaryPoint bp = std::visit([q = Vec3(p - s)](const auto& shape) { return closest_boundary(shape, q); }, o);
    if (bp.distance < best.distance) {
      bp.point += s;
      best = bp;
    }
  }
  best.obstacle = index;
  return best;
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
  for (const Obstacle& o : obstacles_) {
    if (std::visit([&p](const auto& shape) { return contains(shape, p); }, o)) return true;
    for (std::size_t i = 1; i < image_shifts_.size(); ++i)  // images: periodic worlds only
      if (std::visit([q = Vec3(p - image_shifts_[i])](const auto& shape) { return contains(shape, q); }, o)) return true;
  }
  return false;
}

bool World::segment_blocked(const Vec3& a, const Vec3& b) const {
  for (const Obstacle& o : obstacles_) {
    if (std::visit([&a, &b](const auto& shape) { return segment_hits(shape, a, b); }, o)) return true;
    for (std::size_t i = 1; i < image_shifts_.size(); ++i) {  // images: periodic worlds only
      const Vec3& s = image_shifts_[i];
      if (std::visit([qa = Vec3(a - s), qb = Vec3(b - s)](const auto& shape) { return segment_hits(shape, qa, qb); }, o))
        return true;
    }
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

RayHit World::ray_hit(const Vec3& origin, const Vec3& direction_unit, double max_range) const {
  const double norm = direction_unit.norm();
  if (!is_finite(origin) || !is_finite(direction_unit) || !(norm > 0.0) || !std::isfinite(norm)) {
    throw std::invalid_argument("World::ray_cast: origin must be finite and direction finite and non-zero");
  }
  if (!(max_range >= 0.0)) throw std::invalid_argument("World::ray_cast: max_range must be >= 0");
  const Vec3 d = direction_unit / norm;
  // Each obstacle is searched only up to the nearest hit so far, and a hit at 0
  // (origin inside) cannot be beaten.
  RayHit best;
  for (int k = 0, n = obstacle_count(); k < n; ++k) {
    // The obstacle itself from the origin, then its images (periodic worlds only).
    for (std::size_t i = 0; i < image_shifts_.size(); ++i) {
      const double limit = std::min(best.distance, max_range);
      const Vec3 from = i == 0 ? origin : Vec3(origin - image_shifts_[i]);
      const double t = std::visit([&](const auto& shape) { return ray_enter(shape, from, d, limit); },
                                  obstacles_[static_cast<std::size_t>(k)]);
      if (t < best.distance) best = RayHit{t, k};
      if (best.distance == 0.0) return best;
    }
  }
  return best;
}

void World::set_periodic(std::optional<PeriodicBox> box) {
  if (box) {
    const Vec3& L = box->size;
    if (!is_finite(L) || !(L.array() >= 0.0).all() || !(L.maxCoeff() > 0.0)) {
      throw std::invalid_argument("World::set_periodic: box sizes must be finite and >= 0, and one > 0");
    }
  }
  periodic_ = box;
  image_shifts_.assign(1, Vec3::Zero());
  if (!box) return;
  for (int k = 0; k < 3; ++k) {
    if (!box->periodic(k)) continue;
    const std::size_t n = image_shifts_.size();
    for (const double sign : {-1.0, 1.0}) {
      for (std::size_t i = 0; i < n; ++i) {
        Vec3 s = image_shifts_[i];
        s[k] += sign * box->size[k];
        image_shifts_.push_back(s);
      }
    }
  }
}

bool World::sight_blocked(const Vec3& a, const Vec3& b) const {
  // Nothing can block an empty world: skips the minimum-image offset, which a
  // sensing or link test would otherwise pay per candidate pair.
  if (obstacles_.empty()) return false;
  // The short segment may leave the box; the images one period away cover it.
  return segment_blocked(a, periodic_ ? Vec3(a + periodic_->offset(a, b)) : b);
}

double point_segment_distance(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 ab = b - a;
  const double len2 = ab.squaredNorm();
  if (!(len2 > 0.0)) return (p - a).norm();
  const double t = std::clamp((p - a).dot(ab) / len2, 0.0, 1.0);
  return (p - (a + t * ab)).norm();
}

}  // namespace flocksim
