// Static obstacle geometry and the geometric queries sensing and metrics need.
//
// 3D obstacles (spheres, boxes) and 2D obstacles (circles, convex polygons in
// the xy-plane) share one World: a 2D obstacle is an infinitely tall prism, so
// every query works on it from the x, y of the query point alone and a 2D
// method runs in the same engine by keeping its robots at z = 0.
#pragma once

#include <vector>

#include "flocksim/core.hpp"

namespace flocksim {

/// Solid sphere obstacle.
struct Sphere {
  Vec3 center{0, 0, 0};  ///< centre, m
  double radius = 1.0;   ///< radius, m, > 0
};

/// Solid axis-aligned box obstacle.
struct Box {
  Vec3 min_corner{0, 0, 0};  ///< lower corner, m
  Vec3 max_corner{1, 1, 1};  ///< upper corner, m, > min_corner on every axis
};

/// Solid disc in the xy-plane: an infinitely tall circular cylinder in 3D.
struct Circle {
  Eigen::Vector2d center{0, 0};  ///< centre (x, y), m
  double radius = 1.0;           ///< radius, m, > 0
};

/// Solid convex polygon in the xy-plane: an infinitely tall prism in 3D.
/// Inside a World its vertices are counter-clockwise (make_convex_polygon).
struct ConvexPolygon {
  std::vector<Eigen::Vector2d> vertices;  ///< corners (x, y), m, in boundary order
};

/// Validated copy of `vertices` as a counter-clockwise convex polygon: a
/// clockwise input is reversed; throws std::invalid_argument (saying why) for
/// fewer than 3 vertices, a non-finite coordinate, a repeated consecutive vertex
/// (also a closing copy of the first), zero area (all collinear), a reflex
/// corner, or a boundary that winds more than once. Collinear vertices on an
/// edge are accepted.
ConvexPolygon make_convex_polygon(std::vector<Eigen::Vector2d> vertices);

/// Regular polygon with `sides` ≥ 3 corners on the circle of `circumradius` (m,
/// > 0) about `center` (m); vertex 0 is at angle `rotation_rad` (rad) from +x,
/// the rest follow counter-clockwise. A square has 4 sides (axis-aligned at
/// rotation π/4), a hexagon 6, a triangle 3. Throws std::invalid_argument on bad input.
ConvexPolygon regular_polygon(const Eigen::Vector2d& center, double circumradius, int sides, double rotation_rad);

/// Rectangle of `width` × `height` (m, > 0, along its own x and y axes) centred
/// at `center` (m) and turned by `rotation_rad` (rad, counter-clockwise), as a
/// counter-clockwise polygon. Throws std::invalid_argument on bad input.
ConvexPolygon rectangle(const Eigen::Vector2d& center, double width, double height, double rotation_rad);

/// Result of a closest-boundary-point query.
struct BoundaryPoint {
  Vec3 point{0, 0, 0};          ///< closest point on the obstacle boundary, m
  double distance = kInfinity;  ///< signed distance query→boundary, m (< 0 inside)
  int obstacle = -1;            ///< obstacle index (spheres, boxes, circles, polygons), -1 if none
};

/// The static environment: solid obstacles, 3D and 2D-prism. Immutable during a run.
/// Obstacle indices run over spheres, then boxes, then circles, then polygons.
class World {
 public:
  World() = default;
  /// Validates every obstacle (std::invalid_argument naming the bad one) and
  /// stores polygons counter-clockwise (make_convex_polygon).
  World(std::vector<Sphere> spheres, std::vector<Box> boxes, std::vector<Circle> circles = {},
        std::vector<ConvexPolygon> polygons = {});

  /// The spheres, indices 0 .. spheres().size() − 1.
  const std::vector<Sphere>& spheres() const { return spheres_; }
  /// The boxes, indices following the spheres.
  const std::vector<Box>& boxes() const { return boxes_; }
  /// The circles (2D), indices following the boxes.
  const std::vector<Circle>& circles() const { return circles_; }
  /// The convex polygons (2D, counter-clockwise), indices following the circles.
  const std::vector<ConvexPolygon>& polygons() const { return polygons_; }
  /// Number of obstacles (spheres + boxes + circles + polygons).
  int obstacle_count() const {
    return static_cast<int>(spheres_.size() + boxes_.size() + circles_.size() + polygons_.size());
  }

  /// Closest boundary point of obstacle `index` to p, with signed distance, m;
  /// for a circle or polygon it is measured in the xy-plane and the point has p's z.
  /// Throws std::out_of_range for a bad index.
  BoundaryPoint closest_on(int index, const Vec3& p) const;
  /// Closest boundary point over all obstacles (distance = kInfinity if none).
  BoundaryPoint closest(const Vec3& p) const;
  /// Signed distance from p to the nearest obstacle surface, m (kInfinity if none).
  double clearance(const Vec3& p) const { return closest(p).distance; }
  /// True if p is inside (or on the surface of) some obstacle.
  bool inside(const Vec3& p) const;
  /// True if the closed segment a–b touches any obstacle (blocks line of sight).
  bool segment_blocked(const Vec3& a, const Vec3& b) const;
  /// Closest boundary point of every obstacle whose distance to p is < range.
  std::vector<BoundaryPoint> closest_points_within(const Vec3& p, double range) const;
  /// Distance, m, along the ray origin + t·direction_unit (t ∈ [0, max_range], m)
  /// to the first obstacle surface it meets, 0 if origin is inside (or on) an
  /// obstacle, kInfinity if it meets none. direction_unit is normalised here so
  /// the result is in metres; throws std::invalid_argument for a non-finite
  /// origin, a zero or non-finite direction, or a negative or NaN max_range
  /// (kInfinity is allowed).
  double ray_cast(const Vec3& origin, const Vec3& direction_unit, double max_range) const;

 private:
  std::vector<Sphere> spheres_;
  std::vector<Box> boxes_;
  std::vector<Circle> circles_;
  std::vector<ConvexPolygon> polygons_;
};

/// Shortest distance from point p to the closed segment a–b, m.
double point_segment_distance(const Vec3& p, const Vec3& a, const Vec3& b);

}  // namespace flocksim
