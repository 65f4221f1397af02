#include "flocksim/world.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>
#include <utility>

namespace flocksim {

namespace {

// Below this, p is treated as sitting on the centre: its direction is meaningless
// and dividing by it would amplify rounding into an arbitrary surface point.
constexpr double kTinyDistance = 1e-12;

// Relative tolerance of the polygon checks (lengths, areas, turns, all scaled by
// the polygon's size): it accepts vertices computed with cos/sin rounding as
// collinear, yet rejects any shape whose defect would be visible in a query.
constexpr double kPolygonRelTol = 1e-9;

using P2 = Eigen::Vector2d;

// z-component of the 3D cross product: > 0 when b turns left of a.
double cross2(const P2& a, const P2& b) { return a.x() * b.y() - a.y() * b.x(); }

P2 xy(const Vec3& p) { return P2(p.x(), p.y()); }

bool finite2(const P2& v) { return std::isfinite(v.x()) && std::isfinite(v.y()); }

// Closest point to q on the closed segment a–b (a when the segment is a point).
P2 closest_on_segment2(const P2& q, const P2& a, const P2& b) {
  const P2 ab = b - a;
  const double len2 = ab.squaredNorm();
  if (!(len2 > 0.0)) return a;
  const double t = std::clamp((q - a).dot(ab) / len2, 0.0, 1.0);
  return a + t * ab;
}

// Why `v` is not a valid convex polygon, or "" after orienting it counter-clockwise.
// Vertex numbers in the message are those of the caller's order.
std::string convex_polygon_problem(std::vector<P2>& v) {
  const std::size_t n = v.size();
  if (n < 3) return "needs at least 3 vertices, got " + std::to_string(n);
  for (std::size_t i = 0; i < n; ++i) {
    if (!finite2(v[i])) return "vertex " + std::to_string(i) + " is not finite";
  }
  double scale = 0.0;
  for (const P2& p : v) scale = std::max(scale, (p - v[0]).cwiseAbs().maxCoeff());
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t j = (i + 1) % n;
    if (!((v[j] - v[i]).norm() > kPolygonRelTol * scale)) {
      return "vertex " + std::to_string(j) + " repeats vertex " + std::to_string(i) +
             " (consecutive vertices must differ; do not repeat the first vertex at the end)";
    }
  }
  // Shoelace about v[0] so large coordinates do not swamp the area in rounding.
  double area2 = 0.0;
  for (std::size_t i = 1; i + 1 < n; ++i) area2 += cross2(v[i] - v[0], v[i + 1] - v[0]);
  if (!(std::abs(area2) > kPolygonRelTol * scale * scale)) {
    return "zero area (collinear or self-cancelling vertices)";
  }
  const bool reversed = area2 < 0.0;
  if (reversed) std::reverse(v.begin(), v.end());
  double turning = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const P2 e0 = v[i] - v[(i + n - 1) % n];
    const P2 e1 = v[(i + 1) % n] - v[i];
    const double c = cross2(e0, e1);
    const double tol = kPolygonRelTol * e0.norm() * e1.norm();
    const std::size_t original = reversed ? n - 1 - i : i;
    if (c < -tol) return "not convex: reflex corner at vertex " + std::to_string(original);
    if (c <= tol && e0.dot(e1) < 0.0) return "boundary folds back on itself at vertex " + std::to_string(original);
    turning += std::atan2(c, e0.dot(e1));
  }
  // All left turns still allow a star polygon (a pentagram turns 4π); a simple
  // convex boundary turns exactly 2π, and π of slack absorbs any rounding.
  if (turning > 3.0 * std::numbers::pi) return "boundary winds around more than once (self-intersecting)";
  return "";
}

BoundaryPoint closest_on_circle(const Circle& c, const Vec3& p) {
  const P2 d = xy(p) - c.center;
  const double n = d.norm();
  const P2 dir = n > kTinyDistance ? P2(d / n) : P2::UnitX();
  const P2 q = c.center + c.radius * dir;
  BoundaryPoint bp;
  bp.point = Vec3(q.x(), q.y(), p.z());
  bp.distance = n - c.radius;
  return bp;
}

bool inside_polygon(const ConvexPolygon& poly, const P2& q) {
  const std::vector<P2>& v = poly.vertices;
  for (std::size_t i = 0, n = v.size(); i < n; ++i) {
    if (cross2(v[(i + 1) % n] - v[i], q - v[i]) < 0.0) return false;
  }
  return true;
}

BoundaryPoint closest_on_polygon(const ConvexPolygon& poly, const Vec3& p) {
  const P2 q = xy(p);
  const std::vector<P2>& v = poly.vertices;
  double best2 = kInfinity;
  P2 best = v[0];
  // Strict < keeps the lowest edge on ties, so the answer never depends on rounding order.
  for (std::size_t i = 0, n = v.size(); i < n; ++i) {
    const P2 c = closest_on_segment2(q, v[i], v[(i + 1) % n]);
    const double d2 = (q - c).squaredNorm();
    if (d2 < best2) {
      best2 = d2;
      best = c;
    }
  }
  BoundaryPoint bp;
  bp.point = Vec3(best.x(), best.y(), p.z());
  const double d = std::sqrt(best2);
  // 0.0 - d keeps a surface point at +0 rather than -0, as for boxes.
  bp.distance = inside_polygon(poly, q) ? 0.0 - d : d;
  return bp;
}

// Cyrus–Beck clip of the xy-line o + t·d against the closed polygon: narrows
// [t0, t1] to the part inside it and returns false if nothing is left.
bool clip_to_polygon(const ConvexPolygon& poly, const P2& o, const P2& d, double& t0, double& t1) {
  const std::vector<P2>& v = poly.vertices;
  for (std::size_t i = 0, n = v.size(); i < n; ++i) {
    const P2 e = v[(i + 1) % n] - v[i];
    // Inside the closed half-plane left of edge e means num + t·den ≥ 0.
    const double num = cross2(e, o - v[i]);
    const double den = cross2(e, d);
    if (den == 0.0) {
      // Parallel to this edge (or no xy motion at all): only the start matters.
      if (num < 0.0) return false;
      continue;
    }
    const double t = -num / den;
    if (den > 0.0) {
      t0 = std::max(t0, t);
    } else {
      t1 = std::min(t1, t);
    }
    if (t0 > t1) return false;
  }
  return true;
}

bool segment_hits_circle(const Circle& c, const Vec3& a, const Vec3& b) {
  return (closest_on_segment2(c.center, xy(a), xy(b)) - c.center).norm() <= c.radius;
}

// Nearest t ∈ [0, t_max] with o + t·d on the solid sphere (d unit), else kInfinity.
double ray_enter_sphere(const Sphere& s, const Vec3& o, const Vec3& d, double t_max) {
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

// As ray_enter_sphere for the infinite cylinder over a circle (d need not be
// horizontal: t still measures distance along the 3D ray).
double ray_enter_circle(const Circle& circle, const Vec3& o, const Vec3& d, double t_max) {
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

double ray_enter_box(const Box& box, const Vec3& o, const Vec3& d, double t_max) {
  double t0 = 0.0;
  double t1 = t_max;
  for (int k = 0; k < 3; ++k) {
    if (d[k] == 0.0) {
      if (o[k] < box.min_corner[k] || o[k] > box.max_corner[k]) return kInfinity;
      continue;
    }
    double ta = (box.min_corner[k] - o[k]) / d[k];
    double tb = (box.max_corner[k] - o[k]) / d[k];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 > t1) return kInfinity;
  }
  return t0;
}

double ray_enter_polygon(const ConvexPolygon& poly, const Vec3& o, const Vec3& d, double t_max) {
  double t0 = 0.0;
  double t1 = t_max;
  return clip_to_polygon(poly, xy(o), xy(d), t0, t1) ? t0 : kInfinity;
}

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

ConvexPolygon make_convex_polygon(std::vector<Eigen::Vector2d> vertices) {
  const std::string problem = convex_polygon_problem(vertices);
  if (!problem.empty()) throw std::invalid_argument("convex polygon: " + problem);
  return ConvexPolygon{std::move(vertices)};
}

ConvexPolygon regular_polygon(const Eigen::Vector2d& center, double circumradius, int sides, double rotation_rad) {
  if (!finite2(center) || !std::isfinite(circumradius) || !(circumradius > 0.0) || !std::isfinite(rotation_rad)) {
    throw std::invalid_argument("regular_polygon: centre and rotation must be finite and circumradius > 0");
  }
  if (sides < 3) throw std::invalid_argument("regular_polygon: needs at least 3 sides, got " + std::to_string(sides));
  std::vector<P2> v;
  v.reserve(static_cast<std::size_t>(sides));
  for (int k = 0; k < sides; ++k) {
    const double a = rotation_rad + 2.0 * std::numbers::pi * k / sides;
    v.emplace_back(center.x() + circumradius * std::cos(a), center.y() + circumradius * std::sin(a));
  }
  return make_convex_polygon(std::move(v));
}

ConvexPolygon rectangle(const Eigen::Vector2d& center, double width, double height, double rotation_rad) {
  if (!finite2(center) || !std::isfinite(rotation_rad) || !std::isfinite(width) || !std::isfinite(height) ||
      !(width > 0.0) || !(height > 0.0)) {
    throw std::invalid_argument("rectangle: centre and rotation must be finite, width and height finite and > 0");
  }
  const P2 u = P2(std::cos(rotation_rad), std::sin(rotation_rad)) * (0.5 * width);
  const P2 w = P2(-std::sin(rotation_rad), std::cos(rotation_rad)) * (0.5 * height);
  return make_convex_polygon({center - u - w, center + u - w, center + u + w, center - u + w});
}

World::World(std::vector<Sphere> spheres, std::vector<Box> boxes, std::vector<Circle> circles,
             std::vector<ConvexPolygon> polygons)
    : spheres_(std::move(spheres)),
      boxes_(std::move(boxes)),
      circles_(std::move(circles)),
      polygons_(std::move(polygons)) {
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
  for (std::size_t i = 0; i < circles_.size(); ++i) {
    const Circle& c = circles_[i];
    if (!finite2(c.center) || !std::isfinite(c.radius) || !(c.radius > 0.0)) {
      throw std::invalid_argument("circle " + std::to_string(i) + ": centre must be finite and radius > 0");
    }
  }
  // Orienting here means every query may assume counter-clockwise vertices,
  // whoever built the polygon.
  for (std::size_t i = 0; i < polygons_.size(); ++i) {
    const std::string problem = convex_polygon_problem(polygons_[i].vertices);
    if (!problem.empty()) throw std::invalid_argument("polygon " + std::to_string(i) + ": " + problem);
  }
}

BoundaryPoint World::closest_on(int index, const Vec3& p) const {
  if (index < 0 || index >= obstacle_count()) {
    throw std::out_of_range("World::closest_on: obstacle index " + std::to_string(index) + " out of range");
  }
  const auto k = static_cast<std::size_t>(index);
  const std::size_t boxes_begin = spheres_.size();
  const std::size_t circles_begin = boxes_begin + boxes_.size();
  const std::size_t polygons_begin = circles_begin + circles_.size();
  BoundaryPoint bp = k < boxes_begin      ? closest_on_sphere(spheres_[k], p)
                     : k < circles_begin  ? closest_on_box(boxes_[k - boxes_begin], p)
                     : k < polygons_begin ? closest_on_circle(circles_[k - circles_begin], p)
                                          : closest_on_polygon(polygons_[k - polygons_begin], p);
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
  const P2 q = xy(p);
  for (const Circle& c : circles_) {
    if ((q - c.center).squaredNorm() <= c.radius * c.radius) return true;
  }
  for (const ConvexPolygon& poly : polygons_) {
    if (inside_polygon(poly, q)) return true;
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
  for (const Circle& c : circles_) {
    if (segment_hits_circle(c, a, b)) return true;
  }
  const P2 axy = xy(a);
  const P2 dxy = xy(b) - axy;
  for (const ConvexPolygon& poly : polygons_) {
    double t0 = 0.0;
    double t1 = 1.0;
    if (clip_to_polygon(poly, axy, dxy, t0, t1)) return true;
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

double World::ray_cast(const Vec3& origin, const Vec3& direction_unit, double max_range) const {
  const double norm = direction_unit.norm();
  if (!is_finite(origin) || !is_finite(direction_unit) || !(norm > 0.0) || !std::isfinite(norm)) {
    throw std::invalid_argument("World::ray_cast: origin must be finite and direction finite and non-zero");
  }
  if (!(max_range >= 0.0)) throw std::invalid_argument("World::ray_cast: max_range must be >= 0");
  const Vec3 d = direction_unit / norm;
  // Each obstacle is searched only up to the nearest hit so far, and a hit at 0
  // (origin inside) cannot be beaten.
  double best = kInfinity;
  const auto limit = [&] { return std::min(best, max_range); };
  for (const Sphere& s : spheres_) {
    best = std::min(best, ray_enter_sphere(s, origin, d, limit()));
    if (best == 0.0) return best;
  }
  for (const Box& b : boxes_) {
    best = std::min(best, ray_enter_box(b, origin, d, limit()));
    if (best == 0.0) return best;
  }
  for (const Circle& c : circles_) {
    best = std::min(best, ray_enter_circle(c, origin, d, limit()));
    if (best == 0.0) return best;
  }
  for (const ConvexPolygon& poly : polygons_) {
    best = std::min(best, ray_enter_polygon(poly, origin, d, limit()));
    if (best == 0.0) return best;
  }
  return best;
}

double point_segment_distance(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 ab = b - a;
  const double len2 = ab.squaredNorm();
  if (!(len2 > 0.0)) return (p - a).norm();
  const double t = std::clamp((p - a).dot(ab) / len2, 0.0, 1.0);
  return (p - (a + t * ab)).norm();
}

}  // namespace flocksim
