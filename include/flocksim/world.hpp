// Static obstacle geometry and the geometric queries sensing and metrics need.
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

/// Result of a closest-boundary-point query.
struct BoundaryPoint {
  Vec3 point{0, 0, 0};          ///< closest point on the obstacle boundary, m
  double distance = kInfinity;  ///< signed distance query→boundary, m (< 0 inside)
  int obstacle = -1;            ///< obstacle index (spheres first, then boxes), -1 if none
};

/// The static environment: solid obstacles in 3D. Immutable during a run.
class World {
 public:
  World() = default;
  World(std::vector<Sphere> spheres, std::vector<Box> boxes);

  const std::vector<Sphere>& spheres() const { return spheres_; }
  const std::vector<Box>& boxes() const { return boxes_; }
  /// Number of obstacles (spheres + boxes).
  int obstacle_count() const { return static_cast<int>(spheres_.size() + boxes_.size()); }

  /// Closest boundary point of obstacle `index` to p, with signed distance.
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

 private:
  std::vector<Sphere> spheres_;
  std::vector<Box> boxes_;
};

/// Shortest distance from point p to the closed segment a–b, m.
double point_segment_distance(const Vec3& p, const Vec3& a, const Vec3& b);

}  // namespace flocksim
