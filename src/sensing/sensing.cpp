#include "flocksim/sensing.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace flocksim {

void sense_neighbours(int i, double range, const std::vector<Vec3>& positions, const World& world,
                      const SpatialGrid& grid, std::vector<int>& scratch, std::vector<NeighbourReading>& out,
                      const std::vector<Vec3>* velocities, const std::vector<double>* occluder_radii,
                      double max_occluder_radius, bool line_of_sight) {
  out.clear();
  scratch.clear();
  const Vec3& self = positions[static_cast<std::size_t>(i)];
  if (occluder_radii != nullptr) {
    sense_neighbours_occluded(i, range, positions, world, grid, scratch, out, velocities, *occluder_radii,
                              max_occluder_radius, line_of_sight);
    return;
  }
  grid.query(self, range, scratch);
  read_neighbours(i, scratch, positions, world, out, velocities, line_of_sight);
}

void read_neighbours(int i, std::span<const int> candidates, const std::vector<Vec3>& positions, const World& world,
                     std::vector<NeighbourReading>& out, const std::vector<Vec3>* velocities, bool line_of_sight,
                     const signed char* blocked, const Vec3* offsets) {
  out.clear();
  const Vec3& self = positions[static_cast<std::size_t>(i)];
  // Obstacles are the only thing a sight line can meet here; an empty world skips the test.
  const bool test_sight = line_of_sight && world.obstacle_count() > 0;
  // candidates are ascending, so out inherits the ascending-id order controllers rely on.
  for (std::size_t c = 0; c < candidates.size(); ++c) {
    const int j = candidates[c];
    if (j == i) continue;
    const Vec3& other = positions[static_cast<std::size_t>(j)];
    // In a periodic world the reading is the minimum image (World::offset).
    if (test_sight && (blocked && blocked[c] >= 0 ? blocked[c] == 1 : world.sight_blocked(self, other))) continue;
    NeighbourReading& r = out.emplace_back();
    r.id = j;
    r.relative_position = offsets ? offsets[c] : world.offset(self, other);
    r.distance = r.relative_position.norm();
    if (velocities) r.velocity = (*velocities)[static_cast<std::size_t>(j)];
  }
}

bool segment_hits_ball(const Vec3& target, const Vec3& centre, double radius) {
  const double tt = target.squaredNorm();
  const double t = tt > 0.0 ? std::clamp(centre.dot(target) / tt, 0.0, 1.0) : 0.0;
  return (centre - t * target).squaredNorm() < radius * radius;
}

namespace {

// Is body b (an index into `bodies`) hidden by a body of `cands` (indices into
// `bodies`, nearest first)? Exactly the brute-force rule: some other body o with
// o.distance - r_o < b.distance, the camera outside it, and segment_hits_ball.
// The list is sorted by distance, so once fl(o.distance - max_radius) >= b.distance
// every later body fails the first condition too (rounding is monotone and
// r_o <= max_radius), and the scan stops.
template <class Body>
bool hidden_by(const Body& b, const std::vector<Body>& bodies, const int* cands, std::size_t count,
               const std::vector<double>& radii, double max_radius) {
  for (std::size_t k = 0; k < count; ++k) {
    const Body& o = bodies[static_cast<std::size_t>(cands[k])];
    if (o.distance - max_radius >= b.distance) break;
    const double ro = radii[static_cast<std::size_t>(o.id)];
    // A camera inside another body (overlap, possible only without
    // world.robot_collisions) is degenerate: that body hides nothing.
    if (o.id == b.id || o.distance - ro >= b.distance || o.distance < ro) continue;
    if (segment_hits_ball(b.offset, o.offset, ro)) return true;
  }
  return false;
}

// A bearing as a number in [0, 4) that grows with atan2(y, x) counter-clockwise
// from the +x axis: y / (|x| + |y|) per quadrant (the "diamond angle"). Only
// its order matters to the bins below, and it costs a division where atan2
// cost a tenth of a step. (x, y) must not both be zero.
double pseudo_angle(double x, double y) {
  if (y >= 0.0) return x >= 0.0 ? y / (x + y) : 1.0 - x / (y - x);
  return x < 0.0 ? 2.0 - y / (-x - y) : 3.0 + x / (x - y);
}

}  // namespace

void sense_neighbours_occluded(int i, double range, const std::vector<Vec3>& positions, const World& world,
                               const SpatialGrid& grid, std::vector<int>& scratch, std::vector<NeighbourReading>& out,
                               const std::vector<Vec3>* velocities, const std::vector<double>& radii,
                               double max_radius, bool line_of_sight) {
  out.clear();
  scratch.clear();
  const Vec3& self = positions[static_cast<std::size_t>(i)];
  // A body can cut a sight line inside the range while its centre lies up to
  // one radius beyond it, so occluders are gathered out to range + max_radius.
  grid.query(self, range + max_radius, scratch);
  struct Body {
    int id;
    Vec3 offset;
    double distance;
  };
  thread_local std::vector<Body> bodies;
  bodies.clear();
  for (int j : scratch) {
    if (j == i) continue;
    const Vec3 d = world.offset(self, positions[static_cast<std::size_t>(j)]);
    bodies.push_back({j, d, d.norm()});
  }
  const int k = static_cast<int>(bodies.size());

  // The brute-force rule tests every body against every target: O(k²) per robot
  // for its k bodies in reach (k ≈ 60 at docs/baseline-models.md §C.5's 10 robots/m² and
  // 1.35 m), 69% of a step at 10^4 robots. Whether a target is hidden is an "any
  // occluder" question, so the occluders may be tested in any order and any
  // subset that surely contains every one that would hit may be tested: the
  // decision (and the readings, copied from the same offsets) cannot change.
  // Two such reductions: occluders nearest first, stopping where none can be
  // nearer than the target (hidden_by); and binning by azimuth, so a target
  // tests only the bodies whose angular extent, seen from the camera, can
  // contain its sight line.
  thread_local std::vector<int> order;  // indices into bodies, nearest first
  order.resize(static_cast<std::size_t>(k));
  for (int a = 0; a < k; ++a) order[static_cast<std::size_t>(a)] = a;
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    const Body& x = bodies[static_cast<std::size_t>(a)];
    const Body& y = bodies[static_cast<std::size_t>(b)];
    return x.distance != y.distance ? x.distance < y.distance : a < b;
  });

  // Azimuth bins (the xy-plane; in 3D the argument holds for the projections).
  // Projection onto the plane shortens distances, so a segment that hits a ball
  // also hits its projected disc (same radius, centre at planar distance dxy
  // from the camera). If dxy > r the camera is outside that disc, the hit point
  // is not the camera, and it lies on the target's bearing inside the disc's
  // cone of half-angle asin(r / dxy), bounded by the two tangent directions.
  // The bins are over pseudo_angle, which keeps bearings in order, so the cone
  // maps to the pseudo-angles between its tangents' (no trigonometry: the
  // tangents are the centre's direction turned by ±asin(r / dxy), whose sine
  // and cosine are r / dxy and its square-root complement). The radius is
  // inflated by a slack far above the rounding of segment_hits_ball (relative
  // 1e-9 of the reach vs ~1e-16) and the range padded by a bin each side (floor
  // of rounded pseudo-angles near a bin edge, or across the seam at +x), so the
  // filter is conservative; bodies whose disc comes near the camera (dxy <= r',
  // e.g. one straight above in 3D) go on a list every target checks.
  constexpr int kBins = 64;
  constexpr double kTurn = 4.0;  // pseudo_angle's full circle
  const double per_unit = kBins / kTurn;
  const double slack = 1e-9 * (range + max_radius);
  thread_local std::vector<int> bin_start, bin_fill, binned, everywhere;
  bin_start.assign(kBins + 1, 0);
  everywhere.clear();
  thread_local std::vector<std::pair<int, int>> spans;  // per body in `order`: first, last bin (unwrapped)
  spans.resize(static_cast<std::size_t>(k));
  int binned_total = 0;
  for (int a = 0; a < k; ++a) {
    const Body& o = bodies[static_cast<std::size_t>(order[static_cast<std::size_t>(a)])];
    const double ro = radii[static_cast<std::size_t>(o.id)];
    auto& span = spans[static_cast<std::size_t>(a)];
    span = {0, -1};
    if (o.distance < ro) continue;  // hides nothing (hidden_by's rule)
    const double r_in = ro + slack;
    const double dxy = std::sqrt(o.offset.x() * o.offset.x() + o.offset.y() * o.offset.y());
    if (!(dxy > r_in * (1.0 + 1e-6))) {
      everywhere.push_back(order[static_cast<std::size_t>(a)]);
      continue;
    }
    const double sin_half = r_in / dxy, cos_half = std::sqrt(1.0 - sin_half * sin_half);
    const double x = o.offset.x(), y = o.offset.y();
    const double from = pseudo_angle(x * cos_half + y * sin_half, y * cos_half - x * sin_half);
    double to = pseudo_angle(x * cos_half - y * sin_half, y * cos_half + x * sin_half);
    if (to < from) to += kTurn;  // the cone (under a half turn) straddles the seam
    const int lo = static_cast<int>(std::floor(from * per_unit)) - 1;
    const int hi = static_cast<int>(std::floor(to * per_unit)) + 1;
    if (hi - lo + 1 >= kBins) {
      everywhere.push_back(order[static_cast<std::size_t>(a)]);
      continue;
    }
    span = {lo, hi};
    for (int bin = lo; bin <= hi; ++bin) ++bin_start[static_cast<std::size_t>(((bin % kBins) + kBins) % kBins + 1)];
    binned_total += hi - lo + 1;
  }
  for (int bin = 0; bin < kBins; ++bin) bin_start[static_cast<std::size_t>(bin + 1)] += bin_start[static_cast<std::size_t>(bin)];
  bin_fill.assign(bin_start.begin(), bin_start.end() - 1);
  binned.resize(static_cast<std::size_t>(binned_total));
  // Filled in distance order, so every bin is nearest first too.
  for (int a = 0; a < k; ++a) {
    const auto [lo, hi] = spans[static_cast<std::size_t>(a)];
    for (int bin = lo; bin <= hi; ++bin)
      binned[static_cast<std::size_t>(bin_fill[static_cast<std::size_t>(((bin % kBins) + kBins) % kBins)]++)] =
          order[static_cast<std::size_t>(a)];
  }

  // Targets in scratch order (ascending id), which out must keep.
  for (const Body& b : bodies) {
    if (!(b.distance < range)) continue;
    bool hidden;
    if (b.offset.x() == 0.0 && b.offset.y() == 0.0) {
      // No bearing (a target straight above or below, or coincident): test all.
      hidden = hidden_by(b, bodies, order.data(), order.size(), radii, max_radius);
    } else {
      const int bin = std::min(kBins - 1, static_cast<int>(pseudo_angle(b.offset.x(), b.offset.y()) * per_unit));
      const int first = bin_start[static_cast<std::size_t>(bin)];
      hidden = hidden_by(b, bodies, binned.data() + first,
                         static_cast<std::size_t>(bin_start[static_cast<std::size_t>(bin + 1)] - first), radii,
                         max_radius) ||
               hidden_by(b, bodies, everywhere.data(), everywhere.size(), radii, max_radius);
    }
    if (hidden || (line_of_sight && world.sight_blocked(self, positions[static_cast<std::size_t>(b.id)]))) continue;
    NeighbourReading r;
    r.id = b.id;
    r.relative_position = b.offset;
    r.distance = b.distance;
    if (velocities) r.velocity = (*velocities)[static_cast<std::size_t>(b.id)];
    out.push_back(r);
  }
}

void sense_sonar(const Vec3& position, double range, const World& world, std::vector<Vec3>& out,
                 std::vector<Vec3>* normals) {
  out.clear();
  if (normals) normals->clear();
  // Range 0 means "no sonar" (RobotSpec), which must stay silent even when the
  // robot has ended up inside an obstacle (negative distance).
  if (!(range > 0.0)) return;
  // Reused per thread: sonar runs for every robot every step, often from a thread pool.
  thread_local std::vector<BoundaryPoint> hits;
  hits.clear();
  for (int k = 0, n = world.obstacle_count(); k < n; ++k) {
    const BoundaryPoint bp = world.closest_on(k, position);
    if (bp.distance < range) hits.push_back(bp);
  }
  std::sort(hits.begin(), hits.end(), [](const BoundaryPoint& a, const BoundaryPoint& b) {
    return a.distance != b.distance ? a.distance < b.distance : a.obstacle < b.obstacle;
  });
  for (const BoundaryPoint& bp : hits) out.push_back(bp.point - position);
  if (normals)
    for (const BoundaryPoint& bp : hits) normals->push_back(bp.normal);
}

void sense_ideal_obstacles(const Vec3& position, double range, const World& world, std::vector<Vec3>& out,
                           std::vector<Vec3>* normals) {
  sense_sonar(position, range, world, out, normals);
}

SonarRing amigobot_sonar_ring() {
  constexpr double kDeg = std::numbers::pi / 180.0;
  SonarRing ring;
  ring.bearings_rad = {90 * kDeg, 41 * kDeg, 15 * kDeg, -15 * kDeg, -41 * kDeg, -90 * kDeg, -145 * kDeg, 145 * kDeg};
  ring.cone_rad = 30 * kDeg;
  ring.rays_per_sonar = 7;
  ring.min_range = 0.1;
  ring.max_range = 5.0;
  return ring;
}

namespace {

void validate_ring(const SonarRing& ring) {
  for (std::size_t i = 0; i < ring.bearings_rad.size(); ++i) {
    if (!std::isfinite(ring.bearings_rad[i])) {
      throw std::invalid_argument("sonar ring: bearing " + std::to_string(i) + " is not finite");
    }
  }
  if (!(ring.cone_rad >= 0.0 && ring.cone_rad <= 2.0 * std::numbers::pi)) {
    throw std::invalid_argument("sonar ring: cone_rad must be in [0, 2*pi]");
  }
  if (ring.rays_per_sonar < 1) throw std::invalid_argument("sonar ring: rays_per_sonar must be >= 1");
  if (!(ring.min_range >= 0.0) || !std::isfinite(ring.min_range)) {
    throw std::invalid_argument("sonar ring: min_range must be finite and >= 0");
  }
  if (!std::isfinite(ring.max_range) || !(ring.max_range >= ring.min_range)) {
    throw std::invalid_argument("sonar ring: max_range must be finite and >= min_range");
  }
}

// ray_enter_disc with the ray's origin relative to the centre (fx, fy) and
// c = fx² + fy² − radius², which do not depend on the ray.
inline double enter_disc(double fx, double fy, double c, const Vec3& dir) {
  if (c <= 0.0) return 0.0;  // inside (bodies overlapping): the sonar is blind there
  const double b = fx * dir.x() + fy * dir.y();
  if (b >= 0.0) return kInfinity;  // moving away from the centre, and outside
  const double disc = b * b - c;
  if (disc < 0.0) return kInfinity;
  return -b - std::sqrt(disc);
}

// A robot body as one ring sees it.
struct RingTarget {
  double fx, fy, c;     // enter_disc's
  double distance;      // ‖f‖, m
  double radius;        // m
  double lower_bound;   // no ray enters it nearer than this, m
  int id;               // robot id
  std::size_t order;    // its place in the grid's answer
};

RingTarget ring_target(const Vec3& origin, const Vec3& centre, double radius, int id, std::size_t order) {
  const double fx = origin.x() - centre.x(), fy = origin.y() - centre.y();
  const double c = fx * fx + fy * fy - radius * radius;
  const double distance = std::sqrt(fx * fx + fy * fy);
  // ‖f‖ − radius, less a margin far above the rounding of enter_disc's value.
  const double lower = (distance - radius) * (1.0 - 1e-12) - 1e-12;
  return {fx, fy, c, distance, radius, lower, id, order};
}

constexpr double kTwoPi = 2.0 * std::numbers::pi;
// Directions around the ring in bins: a ray tests only the bodies its bin lists.
constexpr int kRingBins = 128;
constexpr double kRingBinWidth = kTwoPi / kRingBins;

// A bin index of any turn, in [0, kRingBins).
int wrap_bin(int k) { return (k % kRingBins + kRingBins) % kRingBins; }

// The bin of a direction `angle` (rad, any turn).
int ring_bin(double angle) {
  const double a = angle - kTwoPi * std::floor(angle / kTwoPi);
  return std::clamp(static_cast<int>(a / kRingBinWidth), 0, kRingBins - 1);
}

// The bins a ray may enter body `b` from: those within its angular half-width
// asin(r/‖f‖) of its centre's direction, plus 1e-6 rad (far above the rounding of
// the angles and of enter_disc's tangency test); every bin from inside it.
// Outside them enter_disc is infinite (the ray passes by or points away).
void ring_bins_of(const RingTarget& b, int& first, int& last) {
  if (b.c <= 0.0 || !(b.distance > b.radius * 1.000001)) {
    first = 0, last = kRingBins - 1;
    return;
  }
  const double half = std::asin(b.radius / b.distance) + 1e-6;
  const double centre = std::atan2(-b.fy, -b.fx);
  first = static_cast<int>(std::floor((centre - half) / kRingBinWidth));
  last = static_cast<int>(std::floor((centre + half) / kRingBinWidth));
  if (last - first >= kRingBins - 1) first = 0, last = kRingBins - 1;
}

void sense_ring(const Vec3& position, double heading_rad, const SonarRing& ring, const World& world,
                const SonarRobotTargets* robots, std::vector<Vec3>& out, std::vector<Vec3>* normals) {
  out.clear();
  if (normals) normals->clear();
  validate_ring(ring);
  if (!is_finite(position) || !std::isfinite(heading_rad)) {
    throw std::invalid_argument("sense_sonar_ring: position and heading must be finite");
  }
  // The robots a ray could reach, found once per ring through the grid.
  thread_local std::vector<int> near;
  near.clear();
  if (robots != nullptr && robots->grid != nullptr && robots->positions != nullptr && robots->radii != nullptr) {
    robots->grid->query(position, ring.max_range + robots->max_radius + 1e-9, near);
    std::erase(near, robots->self);
  }
  // A robot's body as the ring sees it: its nearest image in a periodic world.
  auto robot_centre = [&](int j) -> Vec3 {
    const Vec3& c = (*robots->positions)[static_cast<std::size_t>(j)];
    return world.periodic() ? Vec3(position + world.offset(position, c)) : c;
  };
  // The bodies a ray could hit, relative to the ring, nearest lower bound first: a
  // ray's search stops at the first body that cannot come closer than its hit so far.
  thread_local std::vector<RingTarget> targets;
  targets.clear();
  for (std::size_t q = 0; q < near.size(); ++q) {
    const int j = near[q];
    targets.push_back(ring_target(position, robot_centre(j), (*robots->radii)[static_cast<std::size_t>(j)], j, q));
  }
  std::sort(targets.begin(), targets.end(), [](const RingTarget& a, const RingTarget& b) {
    return a.lower_bound < b.lower_bound || (a.lower_bound == b.lower_bound && a.order < b.order);
  });
  // Each bin's bodies, in the sorted order (compressed rows: bin k's are
  // binned[start[k] .. start[k + 1])).
  thread_local std::vector<int> span_first, span_last, binned;
  std::array<int, kRingBins + 1> start{};
  span_first.resize(targets.size());
  span_last.resize(targets.size());
  for (std::size_t q = 0; q < targets.size(); ++q) {
    ring_bins_of(targets[q], span_first[q], span_last[q]);
    for (int k = span_first[q]; k <= span_last[q]; ++k) ++start[static_cast<std::size_t>(wrap_bin(k)) + 1];
  }
  for (int k = 0; k < kRingBins; ++k) start[k + 1] += start[k];
  binned.resize(static_cast<std::size_t>(start[kRingBins]));
  {
    std::array<int, kRingBins> fill{};
    for (std::size_t q = 0; q < targets.size(); ++q)
      for (int k = span_first[q]; k <= span_last[q]; ++k) {
        const int bin = wrap_bin(k);
        binned[static_cast<std::size_t>(start[bin] + fill[bin]++)] = static_cast<int>(q);
      }
  }
  const int rays = ring.rays_per_sonar;
  for (const double bearing : ring.bearings_rad) {
    double nearest = kInfinity;
    Vec3 nearest_dir = Vec3::Zero();
    int nearest_obstacle = -1;  // what stopped the nearest ray: an obstacle index,
    int nearest_robot = -1;     // or a robot id (then nearest_obstacle is -1)
    for (int k = 0; k < rays; ++k) {
      const double offset = rays == 1 ? 0.0 : ring.cone_rad * (static_cast<double>(k) / (rays - 1) - 0.5);
      const double angle = heading_rad + bearing + offset;
      const Vec3 dir(std::cos(angle), std::sin(angle), 0.0);
      // Searching only up to the nearest hit so far keeps later rays cheap; a tie
      // is not "<", so the first ray keeps it.
      const RayHit hit = world.ray_hit(position, dir, std::min(nearest, ring.max_range));
      double t = hit.distance;
      // The body the ray enters first; on a tie the obstacle, then the first in the
      // grid's order (as a scan of every body in that order would choose).
      int robot = -1;
      std::size_t robot_order = 0;
      const int bin = ring_bin(angle);
      for (int q = start[bin]; q < start[bin + 1]; ++q) {
        const RingTarget& b = targets[static_cast<std::size_t>(binned[static_cast<std::size_t>(q)])];
        if (b.lower_bound > t) break;
        const double tj = enter_disc(b.fx, b.fy, b.c, dir);
        if (tj < t || (tj == t && robot >= 0 && b.order < robot_order)) {
          t = tj;
          robot = b.id;
          robot_order = b.order;
        }
      }
      if (t < nearest) {
        nearest = t;
        nearest_dir = dir;
        nearest_robot = robot;
        nearest_obstacle = robot < 0 ? hit.obstacle : -1;
      }
    }
    // A real sonar is blind inside min_range, so a too-close echo is no reading
    // (not a reading clamped to min_range).
    if (nearest >= ring.min_range && nearest <= ring.max_range) {
      out.push_back(nearest * nearest_dir);
      if (normals) {
        // The surface normal where the ray struck: the obstacle's closest-point
        // normal at the hit (the hit lies on its surface), or a robot body's
        // horizontal radial direction.
        const Vec3 at = position + nearest * nearest_dir;
        Vec3 n = -nearest_dir;
        if (nearest_obstacle >= 0) {
          n = world.closest_on(nearest_obstacle, at).normal;
        } else if (nearest_robot >= 0) {
          Vec3 r = at - robot_centre(nearest_robot);
          r.z() = 0.0;
          n = safe_normalized(r, -nearest_dir);
        }
        normals->push_back(n);
      }
    }
  }
}

}  // namespace

void validate_sonar_ring(const SonarRing& ring) { validate_ring(ring); }

void sense_sonar_ring(const Vec3& position, double heading_rad, const SonarRing& ring, const World& world,
                      std::vector<Vec3>& out, std::vector<Vec3>* normals) {
  sense_ring(position, heading_rad, ring, world, nullptr, out, normals);
}

void sense_sonar_ring(const Vec3& position, double heading_rad, const SonarRing& ring, const World& world,
                      const SonarRobotTargets& robots, std::vector<Vec3>& out, std::vector<Vec3>* normals) {
  sense_ring(position, heading_rad, ring, world, &robots, out, normals);
}

double ray_enter_disc(const Vec3& origin, const Vec3& dir, const Vec3& centre, double radius) {
  const RingTarget target = ring_target(origin, centre, radius, 0, 0);
  return enter_disc(target.fx, target.fy, target.c, dir);
}

void perturb_readings(double neighbour_sigma, double sonar_sigma, bool planar, Rng& rng,
                      std::vector<NeighbourReading>& neighbours, std::vector<Vec3>& echoes) {
  if (neighbour_sigma > 0.0) {
    for (NeighbourReading& r : neighbours) {
      const double nx = rng.normal(), ny = rng.normal(), nz = rng.normal();
      r.relative_position += neighbour_sigma * Vec3(nx, ny, planar ? 0.0 : nz);
      r.distance = r.relative_position.norm();
    }
  }
  if (sonar_sigma > 0.0) {
    // Noise on the range, not the bearing: a sonar's angle is its mounting.
    for (Vec3& e : echoes) {
      const double range = e.norm();
      const double noisy = std::max(0.0, range + sonar_sigma * rng.normal());
      e = range > 1e-12 ? Vec3(e * (noisy / range)) : Vec3::Zero();
    }
  }
}

bool neighbour_graph_connected(const std::vector<Vec3>& positions, double link_range, const World& world) {
  const int n = static_cast<int>(positions.size());
  if (n <= 1) return true;
  if (!(link_range > 0.0)) return false;

  const bool use_grid = std::isfinite(link_range);
  SpatialGrid grid;
  if (use_grid) grid.build(positions, link_range, world.periodic());

  std::vector<char> visited(static_cast<std::size_t>(n), 0);
  std::vector<int> frontier{0};
  std::vector<int> candidates;
  visited[0] = 1;
  int reached = 1;
  while (!frontier.empty() && reached < n) {
    const int u = frontier.back();
    frontier.pop_back();
    const Vec3& pu = positions[static_cast<std::size_t>(u)];
    candidates.clear();
    if (use_grid) {
      grid.query(pu, link_range, candidates);
    } else {
      for (int j = 0; j < n; ++j) candidates.push_back(j);
    }
    for (int v : candidates) {
      if (visited[static_cast<std::size_t>(v)]) continue;
      const Vec3& pv = positions[static_cast<std::size_t>(v)];
      // Line of sight is the expensive test, so it runs only for unvisited robots in range.
      if (!(world.offset(pu, pv).norm() < link_range) || world.sight_blocked(pu, pv)) continue;
      visited[static_cast<std::size_t>(v)] = 1;
      ++reached;
      frontier.push_back(v);
    }
  }
  return reached == n;
}

}  // namespace flocksim
