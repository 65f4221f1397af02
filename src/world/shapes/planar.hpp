// Internal helpers shared by the shape files (not installed).
#pragma once

#include <algorithm>
#include <cmath>

#include "flocksim/shapes.hpp"

namespace flocksim::shapes_detail {

// Below this, p is treated as sitting on the centre: its direction is meaningless
// and dividing by it would amplify rounding into an arbitrary surface point.
inline constexpr double kTinyDistance = 1e-12;

using P2 = Eigen::Vector2d;

// z-component of the 3D cross product: > 0 when b turns left of a.
inline double cross2(const P2& a, const P2& b) { return a.x() * b.y() - a.y() * b.x(); }

inline P2 xy(const Vec3& p) { return P2(p.x(), p.y()); }

inline bool finite2(const P2& v) { return std::isfinite(v.x()) && std::isfinite(v.y()); }

// Closest point to q on the closed segment a–b (a when the segment is a point).
inline P2 closest_on_segment2(const P2& q, const P2& a, const P2& b) {
  const P2 ab = b - a;
  const double len2 = ab.squaredNorm();
  if (!(len2 > 0.0)) return a;
  const double t = std::clamp((q - a).dot(ab) / len2, 0.0, 1.0);
  return a + t * ab;
}

// True when the segment a–b lies, along axis k, more than r beyond the centre
// coordinate c on one side: then no point of it is within r of the centre, and
// the exact distance test (a division and a square root) can be skipped. The
// margin is far above that test's rounding, so a segment it rejects is one the
// exact test rejects too, bit for bit: line of sight is most of what a pair
// of robots costs among a few big spheres (Kim's worlds).
inline bool beyond_on_axis(double a, double b, double c, double r) {
  const double margin = r + 1e-9 * (1.0 + std::abs(c) + r + std::abs(a) + std::abs(b));
  return std::min(a, b) > c + margin || std::max(a, b) < c - margin;
}

}  // namespace flocksim::shapes_detail
