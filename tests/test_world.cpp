#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>
#include <string>
#include <variant>
#include <vector>

#include "flocksim/world.hpp"

namespace flocksim {
namespace {

constexpr double kTol = 1e-12;

void expect_vec_near(const Vec3& actual, const Vec3& expected, double tol = kTol) {
  EXPECT_NEAR(actual.x(), expected.x(), tol);
  EXPECT_NEAR(actual.y(), expected.y(), tol);
  EXPECT_NEAR(actual.z(), expected.z(), tol);
}

World sphere_world() { return World({Sphere{Vec3(1, 2, 3), 2.0}}, {}); }
World box_world() { return World({}, {Box{Vec3(0, 0, 0), Vec3(2, 4, 6)}}); }

TEST(WorldSphere, ClosestOutside) {
  const World w = sphere_world();
  const BoundaryPoint bp = w.closest_on(0, Vec3(1, 2, 8));
  expect_vec_near(bp.point, Vec3(1, 2, 5));
  EXPECT_NEAR(bp.distance, 3.0, kTol);
  EXPECT_EQ(bp.obstacle, 0);

  // 3-4-5 offset: the point lies on the ray from the centre.
  const BoundaryPoint diag = w.closest_on(0, Vec3(4, 6, 3));
  expect_vec_near(diag.point, Vec3(1 + 2 * 0.6, 2 + 2 * 0.8, 3));
  EXPECT_NEAR(diag.distance, 3.0, kTol);
}

TEST(WorldSphere, ClosestInsideIsNegative) {
  const World w = sphere_world();
  const BoundaryPoint bp = w.closest_on(0, Vec3(1, 2, 4));
  expect_vec_near(bp.point, Vec3(1, 2, 5));
  EXPECT_NEAR(bp.distance, -1.0, kTol);
}

TEST(WorldSphere, ClosestAtCentrePicksPlusXAndIsFinite) {
  const World w = sphere_world();
  const BoundaryPoint bp = w.closest_on(0, Vec3(1, 2, 3));
  EXPECT_TRUE(is_finite(bp.point));
  expect_vec_near(bp.point, Vec3(3, 2, 3));
  EXPECT_NEAR(bp.distance, -2.0, kTol);
}

TEST(WorldBox, ClosestOutsideFaceEdgeCorner) {
  const World w = box_world();
  const BoundaryPoint face = w.closest_on(0, Vec3(1, 2, 9));
  expect_vec_near(face.point, Vec3(1, 2, 6));
  EXPECT_NEAR(face.distance, 3.0, kTol);

  const BoundaryPoint edge = w.closest_on(0, Vec3(3, 5, 3));
  expect_vec_near(edge.point, Vec3(2, 4, 3));
  EXPECT_NEAR(edge.distance, std::sqrt(2.0), kTol);

  const BoundaryPoint corner = w.closest_on(0, Vec3(-1, -2, -2));
  expect_vec_near(corner.point, Vec3(0, 0, 0));
  EXPECT_NEAR(corner.distance, 3.0, kTol);
}

TEST(WorldBox, ClosestInsideUsesNearestFace) {
  const World w = box_world();
  const BoundaryPoint low_x = w.closest_on(0, Vec3(0.5, 2, 3));
  expect_vec_near(low_x.point, Vec3(0, 2, 3));
  EXPECT_NEAR(low_x.distance, -0.5, kTol);

  const BoundaryPoint high_z = w.closest_on(0, Vec3(1, 2, 5.8));
  expect_vec_near(high_z.point, Vec3(1, 2, 6));
  EXPECT_NEAR(high_z.distance, -0.2, 1e-12);

  const BoundaryPoint high_y = w.closest_on(0, Vec3(1, 3.9, 3));
  expect_vec_near(high_y.point, Vec3(1, 4, 3));
  EXPECT_NEAR(high_y.distance, -0.1, 1e-12);

  // The centre of the box: nearest faces are x = 0 and x = 2 at distance 1.
  const BoundaryPoint centre = w.closest_on(0, Vec3(1, 2, 3));
  EXPECT_NEAR(centre.distance, -1.0, kTol);
  EXPECT_NEAR(std::abs(centre.point.x() - 1.0), 1.0, kTol);
}

TEST(WorldBox, SurfacePointHasZeroDistance) {
  const World w = box_world();
  const BoundaryPoint bp = w.closest_on(0, Vec3(2, 1, 1));
  EXPECT_EQ(bp.distance, 0.0);
  expect_vec_near(bp.point, Vec3(2, 1, 1));
  EXPECT_TRUE(w.inside(Vec3(2, 1, 1)));
}

TEST(World, ObstacleIndexSpheresThenBoxes) {
  const World w({Sphere{Vec3(10, 0, 0), 1.0}}, {Box{Vec3(-1, -1, -1), Vec3(1, 1, 1)}});
  EXPECT_EQ(w.obstacle_count(), 2);
  const BoundaryPoint s = w.closest_on(0, Vec3(0, 0, 0));
  EXPECT_NEAR(s.distance, 9.0, kTol);
  EXPECT_EQ(s.obstacle, 0);
  const BoundaryPoint b = w.closest_on(1, Vec3(0, 0, 5));
  EXPECT_NEAR(b.distance, 4.0, kTol);
  EXPECT_EQ(b.obstacle, 1);
  EXPECT_THROW(w.closest_on(2, Vec3(0, 0, 0)), std::out_of_range);
  EXPECT_THROW(w.closest_on(-1, Vec3(0, 0, 0)), std::out_of_range);
}

// The single obstacle list keeps the caller's order (any mix of kinds), the
// four-list constructor builds spheres, boxes, circles, polygons, and a bad
// obstacle is named by its kind and its number among that kind.
TEST(World, ObstacleListKeepsOrderAndNamesBadShapePerKind) {
  const World mixed(std::vector<Obstacle>{Circle{Eigen::Vector2d(0, 0), 1.0}, Sphere{Vec3(10, 0, 0), 2.0},
                                          Box{Vec3(20, 0, 0), Vec3(21, 1, 1)}, Sphere{Vec3(30, 0, 0), 1.0}});
  ASSERT_EQ(mixed.obstacle_count(), 4);
  EXPECT_TRUE(std::holds_alternative<Circle>(mixed.obstacles()[0]));
  EXPECT_EQ(mixed.closest(Vec3(10, 0, 3)).obstacle, 1);
  EXPECT_EQ(mixed.closest(Vec3(31.5, 0, 0)).obstacle, 3);
  ASSERT_EQ(mixed.shapes_of<Sphere>().size(), 2u);
  EXPECT_DOUBLE_EQ(mixed.shapes_of<Sphere>()[1].center.x(), 30.0);

  const World four({Sphere{Vec3(0, 0, 0), 1.0}}, {Box{Vec3(5, 5, 5), Vec3(6, 6, 6)}},
                   {Circle{Eigen::Vector2d(-9, 0), 1.0}});
  EXPECT_TRUE(std::holds_alternative<Sphere>(four.obstacles()[0]));
  EXPECT_TRUE(std::holds_alternative<Box>(four.obstacles()[1]));
  EXPECT_TRUE(std::holds_alternative<Circle>(four.obstacles()[2]));

  try {
    const World bad(std::vector<Obstacle>{Box{}, Sphere{Vec3(0, 0, 0), 1.0}, Sphere{Vec3(0, 0, 0), -1.0}});
    (void)bad;
    FAIL() << "negative radius accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()).rfind("sphere 1: ", 0), 0u) << e.what();
  }
}

TEST(World, ClosestOverAllObstacles) {
  const World w({Sphere{Vec3(10, 0, 0), 1.0}}, {Box{Vec3(-1, -1, -1), Vec3(1, 1, 1)}});
  const BoundaryPoint near_sphere = w.closest(Vec3(8, 0, 0));
  EXPECT_EQ(near_sphere.obstacle, 0);
  EXPECT_NEAR(near_sphere.distance, 1.0, kTol);
  const BoundaryPoint near_box = w.closest(Vec3(3, 0, 0));
  EXPECT_EQ(near_box.obstacle, 1);
  EXPECT_NEAR(near_box.distance, 2.0, kTol);
  expect_vec_near(near_box.point, Vec3(1, 0, 0));
  EXPECT_NEAR(w.clearance(Vec3(0, 0, 0.5)), -0.5, kTol);
}

TEST(World, EmptyWorldReportsNone) {
  const World w;
  EXPECT_EQ(w.obstacle_count(), 0);
  const BoundaryPoint bp = w.closest(Vec3(1, 2, 3));
  EXPECT_EQ(bp.distance, kInfinity);
  EXPECT_EQ(bp.obstacle, -1);
  EXPECT_FALSE(w.inside(Vec3(0, 0, 0)));
  EXPECT_FALSE(w.segment_blocked(Vec3(-1, 0, 0), Vec3(1, 0, 0)));
  EXPECT_TRUE(w.closest_points_within(Vec3(0, 0, 0), 1e9).empty());
}

TEST(World, Inside) {
  const World w({Sphere{Vec3(0, 0, 0), 1.0}}, {Box{Vec3(5, 5, 5), Vec3(6, 6, 6)}});
  EXPECT_TRUE(w.inside(Vec3(0, 0, 0)));
  EXPECT_TRUE(w.inside(Vec3(1, 0, 0)));  // on the surface counts
  EXPECT_FALSE(w.inside(Vec3(1.0001, 0, 0)));
  EXPECT_TRUE(w.inside(Vec3(5.5, 5.5, 5.5)));
  EXPECT_TRUE(w.inside(Vec3(6, 6, 6)));
  EXPECT_FALSE(w.inside(Vec3(6.0001, 5.5, 5.5)));
  EXPECT_FALSE(w.inside(Vec3(3, 3, 3)));
}

TEST(World, RejectsInvalidGeometry) {
  EXPECT_THROW(World({Sphere{Vec3(0, 0, 0), 0.0}}, {}), std::invalid_argument);
  EXPECT_THROW(World({Sphere{Vec3(0, 0, 0), -1.0}}, {}), std::invalid_argument);
  EXPECT_THROW(World({}, {Box{Vec3(0, 0, 0), Vec3(1, 0, 1)}}), std::invalid_argument);
  EXPECT_THROW(World({}, {Box{Vec3(1, 1, 1), Vec3(0, 2, 2)}}), std::invalid_argument);
}

TEST(WorldSegment, SphereBlocking) {
  const World w({Sphere{Vec3(0, 0, 0), 1.0}}, {});
  EXPECT_TRUE(w.segment_blocked(Vec3(-5, 0, 0), Vec3(5, 0, 0)));
  EXPECT_FALSE(w.segment_blocked(Vec3(-5, 1.5, 0), Vec3(5, 1.5, 0)));
  // Nearly tangent on either side of the surface.
  EXPECT_TRUE(w.segment_blocked(Vec3(-5, 0.999, 0), Vec3(5, 0.999, 0)));
  EXPECT_FALSE(w.segment_blocked(Vec3(-5, 1.001, 0), Vec3(5, 1.001, 0)));
  // Segment pointing at the sphere but ending short of it; then ending exactly on it.
  EXPECT_FALSE(w.segment_blocked(Vec3(-5, 0, 0), Vec3(-1.5, 0, 0)));
  EXPECT_TRUE(w.segment_blocked(Vec3(-5, 0, 0), Vec3(-1, 0, 0)));
  // Both ends beyond the sphere on the same side of it.
  EXPECT_FALSE(w.segment_blocked(Vec3(2, 0, 0), Vec3(5, 0, 0)));
  // Fully inside.
  EXPECT_TRUE(w.segment_blocked(Vec3(-0.1, 0, 0), Vec3(0.1, 0, 0)));
}

// The round shapes skip the exact distance test when the segment lies wholly
// beyond the shape along an axis. Segments grazing those bounding planes, at
// distances down to the rounding of the exact test, must get its answer.
TEST(WorldSegment, RoundShapesBoundingRejectKeepsTheExactAnswer) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::uniform_int_distribution<int> axis(0, 2);
  std::uniform_int_distribution<int> decade(-15, 0);
  int near_plane = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    const Vec3 c(150.0 * unit(rng), 150.0 * unit(rng), 150.0 * unit(rng));
    const double r = 0.5 + 25.0 * (unit(rng) + 1.0);
    // Both ends just outside (or inside) the plane c_k ± r, elsewhere anywhere near.
    const int k = axis(rng);
    const double side = unit(rng) < 0.0 ? -1.0 : 1.0;
    // Half of them pass by the tangent point c ± r·e_k, where the answer is close.
    const double spread = trial % 2 == 0 ? 2.0 * r : 1e-4 * r;
    Vec3 a = c + spread * Vec3(unit(rng), unit(rng), unit(rng));
    Vec3 b = c + spread * Vec3(unit(rng), unit(rng), unit(rng));
    a[k] = c[k] + side * (r + unit(rng) * std::pow(10.0, decade(rng)));
    b[k] = c[k] + side * (r + std::abs(unit(rng)) * std::pow(10.0, decade(rng)));
    const bool exact = point_segment_distance(c, a, b) <= r;
    ASSERT_EQ(segment_hits(Sphere{c, r}, a, b), exact) << "trial " << trial;
    const Vec3 a2(a.x(), a.y(), 0.0), b2(b.x(), b.y(), 0.0), c2(c.x(), c.y(), 0.0);
    const bool exact2 = point_segment_distance(c2, a2, b2) <= r;
    ASSERT_EQ(segment_hits(Circle{Eigen::Vector2d(c.x(), c.y()), r}, a, b), exact2) << "trial " << trial;
    near_plane += exact ? 1 : 0;
  }
  // The family reaches both answers.
  EXPECT_GT(near_plane, 2000);
  EXPECT_LT(near_plane, 18000);
}

TEST(WorldSegment, BoxBlocking) {
  const World w({}, {Box{Vec3(0, 0, 0), Vec3(1, 1, 1)}});
  EXPECT_TRUE(w.segment_blocked(Vec3(-1, 0.5, 0.5), Vec3(2, 0.5, 0.5)));
  EXPECT_FALSE(w.segment_blocked(Vec3(-1, 1.5, 0.5), Vec3(2, 1.5, 0.5)));
  EXPECT_TRUE(w.segment_blocked(Vec3(-1, -1, 0.5), Vec3(2, 2, 0.5)));
  // Grazing along the face y = 1 counts (closed obstacle); just above it does not.
  EXPECT_TRUE(w.segment_blocked(Vec3(-1, 1, 0.5), Vec3(2, 1, 0.5)));
  EXPECT_FALSE(w.segment_blocked(Vec3(-1, 1.0001, 0.5), Vec3(2, 1.0001, 0.5)));
  // Ends before the box.
  EXPECT_FALSE(w.segment_blocked(Vec3(-3, 0.5, 0.5), Vec3(-0.1, 0.5, 0.5)));
  // Each axis slab is crossed, but at disjoint parameter intervals.
  EXPECT_FALSE(w.segment_blocked(Vec3(-1, 0.5, 0.5), Vec3(0.5, 2, 0.5)));
  // Passing the corner diagonally outside it.
  EXPECT_FALSE(w.segment_blocked(Vec3(-1, 0.1, 0.5), Vec3(0.1, -1, 0.5)));
  // Fully inside, and reversed direction.
  EXPECT_TRUE(w.segment_blocked(Vec3(0.2, 0.2, 0.2), Vec3(0.8, 0.8, 0.8)));
  EXPECT_TRUE(w.segment_blocked(Vec3(2, 0.5, 0.5), Vec3(-1, 0.5, 0.5)));
}

TEST(WorldSegment, DegenerateSegmentIsPointTest) {
  const World w({Sphere{Vec3(0, 0, 0), 1.0}}, {Box{Vec3(5, 5, 5), Vec3(6, 6, 6)}});
  EXPECT_TRUE(w.segment_blocked(Vec3(0.5, 0, 0), Vec3(0.5, 0, 0)));
  EXPECT_FALSE(w.segment_blocked(Vec3(2, 0, 0), Vec3(2, 0, 0)));
  EXPECT_TRUE(w.segment_blocked(Vec3(5.5, 5.5, 5.5), Vec3(5.5, 5.5, 5.5)));
  EXPECT_FALSE(w.segment_blocked(Vec3(5.5, 5.5, 7), Vec3(5.5, 5.5, 7)));
}

TEST(World, ClosestPointsWithin) {
  const World w({Sphere{Vec3(10, 0, 0), 1.0}, Sphere{Vec3(0, 20, 0), 2.0}},
                {Box{Vec3(-1, -1, -1), Vec3(1, 1, 1)}});
  const Vec3 p(0, 0, 0.5);  // inside the box
  EXPECT_EQ(w.closest_points_within(p, 0.0).size(), 1u);  // negative distance counts
  EXPECT_EQ(w.closest_points_within(p, 8.0).size(), 1u);
  const auto two = w.closest_points_within(p, 9.5);
  ASSERT_EQ(two.size(), 2u);
  EXPECT_EQ(two[0].obstacle, 0);
  EXPECT_EQ(two[1].obstacle, 2);
  EXPECT_NEAR(two[1].distance, -0.5, kTol);
  EXPECT_EQ(w.closest_points_within(p, 100.0).size(), 3u);
  // Strictly less than range.
  EXPECT_EQ(w.closest_points_within(Vec3(7, 0, 0), 2.0).size(), 0u);
  EXPECT_EQ(w.closest_points_within(Vec3(7, 0, 0), 2.0001).size(), 1u);
}

TEST(Geometry, PointSegmentDistance) {
  const Vec3 a(0, 0, 0), b(4, 0, 0);
  EXPECT_NEAR(point_segment_distance(Vec3(2, 3, 0), a, b), 3.0, kTol);
  EXPECT_NEAR(point_segment_distance(Vec3(-3, 4, 0), a, b), 5.0, kTol);
  EXPECT_NEAR(point_segment_distance(Vec3(7, 0, 4), a, b), 5.0, kTol);
  EXPECT_NEAR(point_segment_distance(Vec3(1, 0, 0), a, b), 0.0, kTol);
  EXPECT_NEAR(point_segment_distance(Vec3(1, 2, 2), a, a), 3.0, kTol);
  EXPECT_NEAR(point_segment_distance(Vec3(2, 3, 0), b, a), 3.0, kTol);
}


// ---- Plane: the half-space behind a wall ----------------------------------

// A wall through (0, 0, 2) facing +z after normalisation of a non-unit normal.
World floor_world() { return World(std::vector<Obstacle>{Plane{Vec3(0, 0, 2), Vec3(0, 0, 5)}}); }

TEST(WorldPlane, NormalisedAndClosestPointIsTheProjection) {
  const World w = floor_world();
  const Plane stored = w.shapes_of<Plane>()[0];
  expect_vec_near(stored.normal, Vec3(0, 0, 1));
  const BoundaryPoint above = w.closest_on(0, Vec3(3, -4, 7));
  expect_vec_near(above.point, Vec3(3, -4, 2));
  EXPECT_NEAR(above.distance, 5.0, kTol);
  expect_vec_near(above.normal, Vec3(0, 0, 1));
  const BoundaryPoint below = w.closest_on(0, Vec3(1, 1, 0.5));
  expect_vec_near(below.point, Vec3(1, 1, 2));
  EXPECT_NEAR(below.distance, -1.5, kTol);
  expect_vec_near(below.normal, Vec3(0, 0, 1));

  // An oblique wall x + y = 2 (normal (1, 1, 0)/√2): the point (3, 3, 9) is 4/√2 away.
  const World oblique(std::vector<Obstacle>{Plane{Vec3(1, 1, 0), Vec3(1, 1, 0)}});
  const BoundaryPoint o = oblique.closest_on(0, Vec3(3, 3, 9));
  expect_vec_near(o.point, Vec3(1, 1, 9));
  EXPECT_NEAR(o.distance, 4.0 / std::sqrt(2.0), kTol);
  expect_vec_near(o.normal, Vec3(1, 1, 0) / std::sqrt(2.0));
}

TEST(WorldPlane, InsideSegmentAndRay) {
  const World w = floor_world();
  EXPECT_TRUE(w.inside(Vec3(100, -50, 2)));  // on the plane counts
  EXPECT_TRUE(w.inside(Vec3(0, 0, -1e6)));
  EXPECT_FALSE(w.inside(Vec3(0, 0, 2.0001)));
  EXPECT_FALSE(w.segment_blocked(Vec3(-50, 0, 3), Vec3(50, 0, 10)));
  EXPECT_TRUE(w.segment_blocked(Vec3(0, 0, 3), Vec3(0, 0, 1)));
  EXPECT_TRUE(w.segment_blocked(Vec3(-5, 0, 2), Vec3(5, 0, 9)));  // an end point on the wall
  // Down at 45°: from height 5 to the wall at height 2 is 3√2 along the ray.
  const Vec3 down = Vec3(1, 0, -1).normalized();
  EXPECT_NEAR(w.ray_cast(Vec3(0, 0, 5), down, 100.0), 3.0 * std::sqrt(2.0), 1e-12);
  EXPECT_EQ(w.ray_cast(Vec3(0, 0, 5), down, 4.0), kInfinity);         // beyond max_range
  EXPECT_EQ(w.ray_cast(Vec3(0, 0, 5), Vec3(1, 0, 0), 1e9), kInfinity);  // parallel
  EXPECT_EQ(w.ray_cast(Vec3(0, 0, 5), Vec3(0, 0, 1), 1e9), kInfinity);  // away
  EXPECT_EQ(w.ray_cast(Vec3(0, 0, 1), Vec3(0, 0, 1), 1e9), 0.0);        // from inside
}

TEST(WorldPlane, RejectsZeroOrNonFiniteNormal) {
  EXPECT_THROW(World(std::vector<Obstacle>{Plane{Vec3(0, 0, 0), Vec3(0, 0, 0)}}), std::invalid_argument);
  EXPECT_THROW(World(std::vector<Obstacle>{Plane{Vec3(0, 0, 0), Vec3(kInfinity, 0, 0)}}), std::invalid_argument);
  try {
    const World bad(std::vector<Obstacle>{Plane{Vec3(0, 0, 0), Vec3(0, 0, 1)}, Plane{Vec3(0, NAN, 0), Vec3(1, 0, 0)}});
    (void)bad;
    FAIL() << "NaN point accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()).rfind("plane 1: ", 0), 0u) << e.what();
  }
}

// ---- Cylinder: vertical axis, optional caps --------------------------------

// Axis at (1, 2), radius 2, caps at z = 0 and z = 10.
Cylinder post() { return Cylinder{Eigen::Vector2d(1, 2), 2.0, 0.0, 10.0}; }

TEST(WorldCylinder, ClosestSideCapsAndRim) {
  const World w(std::vector<Obstacle>{post()});
  // Beside the side at mid-height: 3-4-5 offset in xy, radius 2.
  const BoundaryPoint side = w.closest_on(0, Vec3(4, 6, 5));
  expect_vec_near(side.point, Vec3(1 + 2 * 0.6, 2 + 2 * 0.8, 5));
  EXPECT_NEAR(side.distance, 3.0, kTol);
  expect_vec_near(side.normal, Vec3(0.6, 0.8, 0));
  // Above the top cap.
  const BoundaryPoint top = w.closest_on(0, Vec3(1.5, 2, 13));
  expect_vec_near(top.point, Vec3(1.5, 2, 10));
  EXPECT_NEAR(top.distance, 3.0, kTol);
  expect_vec_near(top.normal, Vec3(0, 0, 1));
  // Below and beside: the rim, distance √(3² + 4²) = 5 with the gradient normal.
  const BoundaryPoint rim = w.closest_on(0, Vec3(6, 2, -4));
  expect_vec_near(rim.point, Vec3(3, 2, 0));
  EXPECT_NEAR(rim.distance, 5.0, kTol);
  expect_vec_near(rim.normal, Vec3(0.6, 0, -0.8));
  // Inside: the nearest of side (1.5), bottom (1) and top (9) is the bottom.
  const BoundaryPoint in_bottom = w.closest_on(0, Vec3(1.5, 2, 1));
  expect_vec_near(in_bottom.point, Vec3(1.5, 2, 0));
  EXPECT_NEAR(in_bottom.distance, -1.0, kTol);
  expect_vec_near(in_bottom.normal, Vec3(0, 0, -1));
  // Inside, nearest the side.
  const BoundaryPoint in_side = w.closest_on(0, Vec3(2.5, 2, 5));
  expect_vec_near(in_side.point, Vec3(3, 2, 5));
  EXPECT_NEAR(in_side.distance, -0.5, kTol);
  expect_vec_near(in_side.normal, Vec3(1, 0, 0));
}

TEST(WorldCylinder, InsideSegmentAndRay) {
  const World w(std::vector<Obstacle>{post()});
  EXPECT_TRUE(w.inside(Vec3(1, 2, 5)));
  EXPECT_TRUE(w.inside(Vec3(3, 2, 10)));  // on the rim counts
  EXPECT_FALSE(w.inside(Vec3(1, 2, 10.001)));
  EXPECT_FALSE(w.inside(Vec3(3.001, 2, 5)));
  // Through the side at mid-height; passing over the top; through the top cap.
  EXPECT_TRUE(w.segment_blocked(Vec3(-5, 2, 5), Vec3(7, 2, 5)));
  EXPECT_FALSE(w.segment_blocked(Vec3(-5, 2, 11), Vec3(7, 2, 11)));
  EXPECT_TRUE(w.segment_blocked(Vec3(1, 2, 20), Vec3(1, 2, 9)));
  // Diagonal that is above the cap while over the disc: from (−5, 2, 4) to (7, 2, 16)
  // crosses z = 10 at x = 1 (the axis), so it enters the side at x = −1, z = 8: blocked.
  EXPECT_TRUE(w.segment_blocked(Vec3(-5, 2, 4), Vec3(7, 2, 16)));
  // Steeper: crosses z = 10 at x = −2, beside the disc, and is above the cap over it.
  EXPECT_FALSE(w.segment_blocked(Vec3(-5, 2, 7), Vec3(1, 2, 13)));
  // Rays: horizontal onto the side, 4 m; down onto the cap, 5 m; down beside it, none.
  EXPECT_NEAR(w.ray_cast(Vec3(-5, 2, 5), Vec3(1, 0, 0), 100.0), 4.0, 1e-12);
  EXPECT_NEAR(w.ray_cast(Vec3(2, 2.5, 15), Vec3(0, 0, -1), 100.0), 5.0, 1e-12);
  EXPECT_EQ(w.ray_cast(Vec3(3.5, 2, 15), Vec3(0, 0, -1), 100.0), kInfinity);
  // Oblique rays from below along (3, 0, 4)/5: from (0, 2, −3) it reaches z = 0 at
  // x = 2.25, over the disc, so it enters through the bottom cap (t = 3.75); from
  // (−5, 2, −3) it is beside the disc there and enters the side x = −1 at t = 20/3.
  EXPECT_NEAR(w.ray_cast(Vec3(0, 2, -3), Vec3(0.6, 0, 0.8), 100.0), 3.75, 1e-12);
  EXPECT_NEAR(w.ray_cast(Vec3(-5, 2, -3), Vec3(0.6, 0, 0.8), 100.0), 20.0 / 3.0, 1e-12);
  EXPECT_EQ(w.ray_cast(Vec3(1, 2, 5), Vec3(1, 0, 0), 100.0), 0.0);  // from inside
}

TEST(WorldCylinder, UncappedIsTheCircle) {
  const Cylinder tall{Eigen::Vector2d(1, 2), 2.0};
  const Circle disc{Eigen::Vector2d(1, 2), 2.0};
  const World c(std::vector<Obstacle>{tall});
  const World d(std::vector<Obstacle>{disc});
  for (const Vec3& p : {Vec3(4, 6, 0), Vec3(1.5, 2, -7), Vec3(-3, 2, 1e6)}) {
    const BoundaryPoint a = c.closest_on(0, p), b = d.closest_on(0, p);
    expect_vec_near(a.point, b.point);
    EXPECT_NEAR(a.distance, b.distance, kTol);
    expect_vec_near(a.normal, b.normal);
  }
  EXPECT_NEAR(c.ray_cast(Vec3(-5, 2, 0), Vec3(1, 0, 0), 100.0), d.ray_cast(Vec3(-5, 2, 0), Vec3(1, 0, 0), 100.0),
              1e-12);
  EXPECT_TRUE(c.segment_blocked(Vec3(-5, 2, -1e9), Vec3(7, 2, 1e9)));
}

TEST(WorldCylinder, RejectsBadGeometry) {
  EXPECT_THROW(World(std::vector<Obstacle>{Cylinder{Eigen::Vector2d(0, 0), 0.0}}), std::invalid_argument);
  EXPECT_THROW(World(std::vector<Obstacle>{Cylinder{Eigen::Vector2d(0, 0), 1.0, 5.0, 5.0}}), std::invalid_argument);
  EXPECT_THROW(World(std::vector<Obstacle>{Cylinder{Eigen::Vector2d(0, 0), 1.0, NAN, 5.0}}), std::invalid_argument);
}

// ---- Outward normals of the closest-point query ----------------------------

TEST(WorldNormals, SphereBoxAndPolygonMatchTheAnalyticNormals) {
  const World s = sphere_world();  // centre (1, 2, 3), radius 2
  expect_vec_near(s.closest_on(0, Vec3(4, 6, 3)).normal, Vec3(0.6, 0.8, 0));
  expect_vec_near(s.closest_on(0, Vec3(1, 2, 4)).normal, Vec3(0, 0, 1));  // inside: still outward
  const World b = box_world();  // [0, 2] × [0, 4] × [0, 6]
  expect_vec_near(b.closest_on(0, Vec3(1, 2, 9)).normal, Vec3(0, 0, 1));         // face
  expect_vec_near(b.closest_on(0, Vec3(1, -3, 3)).normal, Vec3(0, -1, 0));       // face
  expect_vec_near(b.closest_on(0, Vec3(3, 5, 3)).normal, Vec3(1, 1, 0) / std::sqrt(2.0));  // edge
  expect_vec_near(b.closest_on(0, Vec3(0.5, 2, 3)).normal, Vec3(-1, 0, 0));      // inside, nearest x = 0
  expect_vec_near(b.closest_on(0, Vec3(1, 3.9, 3)).normal, Vec3(0, 1, 0));       // inside, nearest y = 4
  const World sq(std::vector<Obstacle>{make_convex_polygon({{0, 0}, {2, 0}, {2, 2}, {0, 2}})});
  expect_vec_near(sq.closest_on(0, Vec3(1, -3, 0)).normal, Vec3(0, -1, 0));
  expect_vec_near(sq.closest_on(0, Vec3(3, 3, 0)).normal, Vec3(1, 1, 0) / std::sqrt(2.0));  // vertex
  expect_vec_near(sq.closest_on(0, Vec3(1.8, 1, 0)).normal, Vec3(1, 0, 0));  // inside
  expect_vec_near(sq.closest_on(0, Vec3(2, 1, 0)).normal, Vec3(1, 0, 0));    // on the edge
}


// ---- Periodic boundaries ----------------------------------------------------

TEST(PeriodicBox, WrapAndMinimumImage) {
  const PeriodicBox box{Vec3(10, 10, 0)};  // 2D L×L: z is open
  expect_vec_near(box.wrap(Vec3(-0.5, 10.25, 7)), Vec3(9.5, 0.25, 7));
  expect_vec_near(box.wrap(Vec3(23, -17, -3)), Vec3(3, 3, -3));
  EXPECT_EQ(box.wrap(Vec3(-1e-18, 0, 0)).x(), 0.0);  // rounds up to L: stays in [0, L)
  expect_vec_near(box.offset(Vec3(9.5, 5, 0), Vec3(0.5, 5, 0)), Vec3(1, 0, 0));
  expect_vec_near(box.offset(Vec3(0.5, 0.5, 0), Vec3(9.5, 9, 4)), Vec3(-1, -1.5, 4));
  expect_vec_near(box.offset(Vec3(1, 1, 0), Vec3(4, 2, 0)), Vec3(3, 1, 0));  // short way inside the box
}

TEST(PeriodicWorld, OffsetWrapAndValidation) {
  World w;
  expect_vec_near(w.offset(Vec3(9.5, 0, 0), Vec3(0.5, 0, 0)), Vec3(-9, 0, 0));  // open world: b − a
  EXPECT_EQ(w.periodic(), nullptr);
  w.set_periodic(PeriodicBox{Vec3(10, 10, 10)});
  ASSERT_NE(w.periodic(), nullptr);
  expect_vec_near(w.offset(Vec3(9.5, 0, 0), Vec3(0.5, 0, 0)), Vec3(1, 0, 0));
  expect_vec_near(w.wrap(Vec3(10.5, -1, 25)), Vec3(0.5, 9, 5));
  EXPECT_THROW(w.set_periodic(PeriodicBox{Vec3(0, 0, 0)}), std::invalid_argument);
  EXPECT_THROW(w.set_periodic(PeriodicBox{Vec3(10, -1, 0)}), std::invalid_argument);
  EXPECT_THROW(w.set_periodic(PeriodicBox{Vec3(kInfinity, 1, 0)}), std::invalid_argument);
  w.set_periodic(std::nullopt);
  EXPECT_EQ(w.periodic(), nullptr);
}

TEST(PeriodicWorld, LineOfSightFollowsTheShortSegmentAcrossTheSeam) {
  // Robots at x = 9.5 and x = 0.5 (y = 5) of a 10 × 10 box: the short segment
  // crosses the seam x = 0 ≡ 10.
  const Vec3 a(9.5, 5, 0), b(0.5, 5, 0);
  World near_seam(std::vector<Obstacle>{Circle{Eigen::Vector2d(0.2, 5), 0.1}});
  World beyond(std::vector<Obstacle>{Circle{Eigen::Vector2d(9.8, 5), 0.1}});
  World middle(std::vector<Obstacle>{Circle{Eigen::Vector2d(5, 5), 0.5}});
  EXPECT_FALSE(near_seam.sight_blocked(a, b));  // open world: the long segment misses it
  EXPECT_TRUE(middle.sight_blocked(a, b));
  for (World* w : {&near_seam, &beyond, &middle}) w->set_periodic(PeriodicBox{Vec3(10, 10, 0)});
  EXPECT_TRUE(near_seam.sight_blocked(a, b));  // piece after the seam
  EXPECT_TRUE(beyond.sight_blocked(a, b));     // piece before it
  EXPECT_TRUE(beyond.sight_blocked(b, a));
  EXPECT_FALSE(middle.sight_blocked(a, b));    // the long way round is not looked along
  // A diagonal across the corner, offset (1, 2): it crosses y = 10 at t = 0.25 and
  // x = 10 at t = 0.5, so its middle piece lies at (9.75, 0)–(10, 0.5) in the box.
  World corner(std::vector<Obstacle>{Circle{Eigen::Vector2d(9.9, 0.3), 0.05}});
  EXPECT_FALSE(corner.sight_blocked(Vec3(9.5, 9.5, 0), Vec3(0.5, 1.5, 0)));
  corner.set_periodic(PeriodicBox{Vec3(10, 10, 0)});
  EXPECT_TRUE(corner.sight_blocked(Vec3(9.5, 9.5, 0), Vec3(0.5, 1.5, 0)));
  EXPECT_TRUE(corner.sight_blocked(Vec3(0.5, 1.5, 0), Vec3(9.5, 9.5, 0)));
  World none(std::vector<Obstacle>{Circle{Eigen::Vector2d(5, 5), 0.5}});
  none.set_periodic(PeriodicBox{Vec3(10, 10, 0)});
  EXPECT_FALSE(none.sight_blocked(Vec3(9.5, 9.5, 0), Vec3(0.5, 1.5, 0)));
}

TEST(PeriodicWorld, ObstaclesAreSensedAndTouchedAcrossTheSeam) {
  // A disc centred at x = 9.9 (radius 0.3) of a 10 × 10 box reaches across the
  // seam to x = 0.2; a sphere at z = 9.8 of a 3D box reaches up through z = 10.
  World w(std::vector<Obstacle>{Circle{Eigen::Vector2d(9.9, 5), 0.3}});
  World open = w;
  w.set_periodic(PeriodicBox{Vec3(10, 10, 0)});
  const Vec3 p(0.1, 5, 0);
  EXPECT_FALSE(open.inside(p));
  EXPECT_TRUE(w.inside(p));                     // inside the image at x = −0.1
  const Vec3 q(0.5, 5, 0);
  EXPECT_NEAR(open.clearance(q), 9.4 - 0.3, 1e-12);
  const BoundaryPoint bp = w.closest(q);
  EXPECT_NEAR(bp.distance, 0.3, 1e-12);          // 0.6 to the image's centre, minus the radius
  EXPECT_EQ(bp.obstacle, 0);                     // the obstacle's own index
  expect_vec_near(bp.point, Vec3(0.2, 5, 0));    // the point nearest q, on the image
  EXPECT_EQ(w.closest_points_within(q, 0.5).size(), 1u);
  EXPECT_TRUE(open.closest_points_within(q, 0.5).empty());
  const RayHit hit = w.ray_hit(q, Vec3(-1, 0, 0), 5.0);  // a sonar ray toward the seam
  EXPECT_NEAR(hit.distance, 0.3, 1e-12);
  EXPECT_EQ(hit.obstacle, 0);
  EXPECT_EQ(open.ray_hit(q, Vec3(-1, 0, 0), 5.0).obstacle, -1);
  EXPECT_TRUE(w.segment_blocked(Vec3(0.5, 5, 0), Vec3(0.15, 5, 0)));
  EXPECT_FALSE(w.inside(Vec3(5, 5, 0)));          // images are one period away, not everywhere
  w.set_periodic(std::nullopt);
  EXPECT_FALSE(w.inside(p));                      // open again: no images

  World sphere(std::vector<Obstacle>{Sphere{Vec3(5, 5, 9.8), 0.5}});
  sphere.set_periodic(PeriodicBox{Vec3(10, 10, 10)});
  EXPECT_TRUE(sphere.inside(Vec3(5, 5, 0.2)));
  EXPECT_NEAR(sphere.clearance(Vec3(5, 5, 1.0)), 0.7, 1e-12);
  EXPECT_NEAR(sphere.ray_cast(Vec3(5, 5, 1.0), Vec3(0, 0, -1), 5.0), 0.7, 1e-12);
}

}  // namespace
}  // namespace flocksim
