// ObstacleScene: nearest points against hand-computed values for every shape kind, range
// culling, ordering, and a randomized comparison of the prisms against the 2D analytic formula.
#include "world/obstacle_scene.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>
#include <vector>

namespace erc::world {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kTol = 1e-12;

Obstacle polygon(std::vector<Vec2> vertices, double z_min = -1.0, double z_max = 3.0) {
  Obstacle o;
  o.kind = ObstacleKind::kPolygon;
  o.polygon = std::move(vertices);
  o.z_min_m = z_min;
  o.z_max_m = z_max;
  return o;
}

Obstacle box(const Vec3& center, const Vec3& size) {
  Obstacle o;
  o.kind = ObstacleKind::kBox;
  o.center = center;
  o.size_m = size;
  return o;
}

Obstacle cylinder(const Vec3& center, double radius, double height) {
  Obstacle o;
  o.kind = ObstacleKind::kCylinder;
  o.center = center;
  o.radius_m = radius;
  o.height_m = height;
  return o;
}

Obstacle sphere(const Vec3& center, double radius) {
  Obstacle o;
  o.kind = ObstacleKind::kSphere;
  o.center = center;
  o.radius_m = radius;
  return o;
}

// The paper's map: six convex quadrilaterals over z in [-1, 3], as published (mixed winding).
std::vector<Obstacle> paper_map() {
  return {
      polygon({{-5, 3}, {-5.5, 3.5}, {-4.5, 4}, {-4, 3}}),
      polygon({{-10, 0.7}, {-9.5, 1.5}, {-8.5, 1.9}, {-9, 0.7}}),
      polygon({{-12, 5}, {-11.5, 4.5}, {-10.5, 4.7}, {-11.5, 5.5}}),
      polygon({{-3, 0.5}, {-2.5, 1}, {-1.5, 1.2}, {-2, 0.1}}),
      polygon({{0, 0}, {5, 3}, {15, 3}, {20, 0}}),
      polygon({{0, 6.5}, {10, 4}, {15, 4}, {20, 6.5}}),
  };
}

// --- An independent reference, written differently from the scene's code ---

// 2D nearest point of the polygon's boundary: per edge, the projection parameter clamped to
// [0, 1] (the perpendicular foot when it falls within the edge, else the nearer endpoint).
Vec2 reference_boundary_point(const std::vector<Vec2>& poly, const Vec2& q) {
  Vec2 best(0, 0);
  double best_d = kInf;
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const Vec2 a = poly[i];
    const Vec2 b = poly[(i + 1) % poly.size()];
    const double t = std::clamp((q - a).dot(b - a) / (b - a).dot(b - a), 0.0, 1.0);
    const Vec2 c = a + t * (b - a);
    const double d = (c - q).norm();
    if (d < best_d) {
      best_d = d;
      best = c;
    }
  }
  return best;
}

// Crossing-number point-in-polygon test: independent of the winding.
bool reference_inside(const std::vector<Vec2>& poly, const Vec2& q) {
  bool inside = false;
  for (std::size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
    const Vec2& a = poly[i];
    const Vec2& b = poly[j];
    if ((a.y() > q.y()) != (b.y() > q.y()) &&
        q.x() < (b.x() - a.x()) * (q.y() - a.y()) / (b.y() - a.y()) + a.x()) {
      inside = !inside;
    }
  }
  return inside;
}

Vec3 reference_prism_point(const Obstacle& o, const Vec3& q) {
  const double z = std::min(std::max(q.z(), o.z_min_m), o.z_max_m);
  const Vec2 q2 = q.head<2>();
  const Vec2 c = reference_inside(o.polygon, q2) ? q2 : reference_boundary_point(o.polygon, q2);
  return Vec3(c.x(), c.y(), z);
}

// --- Hand-computed cases, one table for every shape kind ---

struct Case {
  std::string label;
  Obstacle obstacle;
  Vec3 query;
  Vec3 expected_point;
  double expected_distance;
};

std::vector<Case> hand_cases() {
  // The paper's big quadrilateral (listed clockwise). Its edge (0,0)-(5,3) has the outward unit
  // normal (-3,5)/sqrt(34); (2.5,1.5) is the middle of that edge.
  const Obstacle quad = polygon({{0, 0}, {5, 3}, {15, 3}, {20, 0}});
  const Vec2 n = Vec2(-3, 5) / std::sqrt(34.0);
  const Vec2 beside = Vec2(2.5, 1.5) + 2.0 * n;
  const Obstacle square = polygon({{0, 0}, {2, 0}, {2, 2}, {0, 2}}, 0.0, 1.0);
  const Obstacle b = box({1, 2, 3}, {2, 4, 6});           // x [0,2], y [0,4], z [0,6]
  const Obstacle c = cylinder({0, 0, 1}, 1.0, 2.0);        // r 1, z [0,2]
  const Obstacle s = sphere({1, 1, 1}, 2.0);
  return {
      {"prism beside a slanted edge", quad, {beside.x(), beside.y(), 0.5}, {2.5, 1.5, 0.5}, 2.0},
      {"prism beside the bottom edge", quad, {10, -2, 1}, {10, 0, 1}, 2.0},
      {"prism beside a vertex", quad, {21, -1, 0}, {20, 0, 0}, std::sqrt(2.0)},
      {"prism beside a vertex, z at z_max", quad, {21, -1, 3}, {20, 0, 3}, std::sqrt(2.0)},
      {"prism above", quad, {10, 1, 5}, {10, 1, 3}, 2.0},
      {"prism below", quad, {10, 1, -4}, {10, 1, -1}, 3.0},
      {"prism above and beside an edge", quad, {beside.x(), beside.y(), 4}, {2.5, 1.5, 3},
       std::sqrt(5.0)},
      {"prism below and beside a vertex", quad, {21, -1, -2}, {20, 0, -1}, std::sqrt(3.0)},
      {"prism inside", quad, {10, 1, 0}, {10, 1, 0}, 0.0},
      {"prism on a side face", quad, {10, 0, 0}, {10, 0, 0}, 0.0},
      {"prism on the top face", quad, {10, 1, 3}, {10, 1, 3}, 0.0},
      {"square beside an edge", square, {3, 1, 0.5}, {2, 1, 0.5}, 1.0},
      {"square beside a corner", square, {-3, -4, 0.5}, {0, 0, 0.5}, 5.0},
      {"square above a corner", square, {3, 6, 3}, {2, 2, 1}, std::sqrt(1 + 16 + 4.0)},
      {"box beside a face", b, {3, 2, 3}, {2, 2, 3}, 1.0},
      {"box beside an edge", b, {3, 5, 3}, {2, 4, 3}, std::sqrt(2.0)},
      {"box beside a corner", b, {-1, -1, -2}, {0, 0, 0}, std::sqrt(6.0)},
      {"box inside", b, {1, 1, 1}, {1, 1, 1}, 0.0},
      {"cylinder beside the barrel", c, {3, 0, 1}, {1, 0, 1}, 2.0},
      {"cylinder above the cap", c, {0.5, 0, 4}, {0.5, 0, 2}, 2.0},
      {"cylinder beside the rim", c, {3, 4, -3}, {0.6, 0.8, 0}, 5.0},
      {"cylinder inside", c, {0.2, 0.3, 1.5}, {0.2, 0.3, 1.5}, 0.0},
      {"sphere above", s, {1, 1, 6}, {1, 1, 3}, 3.0},
      {"sphere beside", s, {4, 5, 1}, {2.2, 2.6, 1}, 3.0},
      {"sphere inside", s, {1.5, 1, 1}, {1.5, 1, 1}, 0.0},
  };
}

// Every polygon case is also run with the polygon reversed and with another start vertex.
std::vector<std::pair<std::string, Obstacle>> variants(const Obstacle& o) {
  std::vector<std::pair<std::string, Obstacle>> out{{"as given", o}};
  if (o.kind != ObstacleKind::kPolygon) return out;
  Obstacle reversed = o;
  std::reverse(reversed.polygon.begin(), reversed.polygon.end());
  out.emplace_back("reversed", reversed);
  Obstacle rotated = o;
  std::rotate(rotated.polygon.begin(), rotated.polygon.begin() + 1, rotated.polygon.end());
  out.emplace_back("rotated", rotated);
  return out;
}

TEST(ObstacleScene, HandComputedNearestPoints) {
  for (const Case& c : hand_cases()) {
    for (const auto& [variant, obstacle] : variants(c.obstacle)) {
      SCOPED_TRACE(c.label + ", " + variant);
      const ObstacleScene scene({obstacle});
      ASSERT_EQ(scene.size(), 1);
      const auto points = scene.nearest_points(c.query, kInf);
      ASSERT_EQ(points.size(), 1u);
      EXPECT_EQ(points[0].obstacle, 0);
      EXPECT_LE((points[0].point - c.expected_point).norm(), kTol)
          << "got " << points[0].point.transpose();
      EXPECT_NEAR(points[0].distance_m, c.expected_distance, kTol);
      int nearest = -2;
      EXPECT_NEAR(scene.clearance(c.query, &nearest), c.expected_distance, kTol);
      EXPECT_EQ(nearest, 0);
      const ObstaclePoint one = scene.nearest_point(c.query, 0);
      EXPECT_EQ(one.point, points[0].point);
      EXPECT_EQ(one.distance_m, points[0].distance_m);
    }
  }
}

// FCL's own answer (libccd GJK, zero-radius sphere, tightened tolerance) agrees: this also checks
// that the fcl::Convexd prisms are built right (outward faces). Except on a prism's mid-height
// plane, where FCL 0.7's libccd GJK returns a top or bottom vertex instead of the point on the
// vertical edge or face (errors up to 2 m on the paper's map): a query exactly there is skipped.
TEST(ObstacleScene, FclLibccdAgreesOnHandCases) {
  for (const Case& c : hand_cases()) {
    const Obstacle& o = c.obstacle;
    if (o.kind == ObstacleKind::kPolygon && c.query.z() == (o.z_min_m + o.z_max_m) / 2) continue;
    for (const auto& [variant, obstacle] : variants(c.obstacle)) {
      SCOPED_TRACE(c.label + ", " + variant);
      const ObstacleScene scene({obstacle});
      const ObstaclePoint f = scene.fcl_nearest_point(c.query, 0, GjkSolver::kLibccd, 1e-9);
      EXPECT_LE((f.point - c.expected_point).norm(), 1e-9) << "got " << f.point.transpose();
      EXPECT_NEAR(f.distance_m, c.expected_distance, 1e-9);
    }
  }
}

// --- Range culling ---

struct RangeCase {
  std::string label;
  Obstacle obstacle;
  Vec3 query;  // 3.01 m from the obstacle
};

TEST(ObstacleScene, RangeCullingAtTheBoundary) {
  const std::vector<RangeCase> cases = {
      {"prism", polygon({{0, 0}, {1, 0}, {1, 1}, {0, 1}}), {-3.01, 0.5, 0}},
      {"box", box({0.5, 0.5, 0}, {1, 1, 1}), {-3.01, 0.5, 0}},
      {"cylinder", cylinder({1, 0, 0}, 1.0, 2.0), {-3.01, 0, 0}},
      {"sphere", sphere({1, 0, 0}, 1.0), {-3.01, 0, 0}},
  };
  for (const RangeCase& c : cases) {
    SCOPED_TRACE(c.label);
    const ObstacleScene scene({c.obstacle});
    EXPECT_NEAR(scene.nearest_point(c.query, 0).distance_m, 3.01, kTol);
    EXPECT_TRUE(scene.nearest_points(c.query, 3.0).empty());
    EXPECT_TRUE(scene.nearest_points(c.query, 3.009).empty());
    ASSERT_EQ(scene.nearest_points(c.query, 3.02).size(), 1u);
    ASSERT_EQ(scene.nearest_points(c.query, kInf).size(), 1u);
    EXPECT_TRUE(scene.nearest_points(c.query, -1.0).empty());
    EXPECT_TRUE(scene.nearest_points(c.query, std::nan("")).empty());
  }
}

TEST(ObstacleScene, RangeIsInclusive) {
  // Exactly 3 m from the square's edge x = 0 (every number here is exact in binary).
  const ObstacleScene scene({polygon({{0, 0}, {1, 0}, {1, 1}, {0, 1}})});
  const auto points = scene.nearest_points({-3, 0.5, 0}, 3.0);
  ASSERT_EQ(points.size(), 1u);
  EXPECT_EQ(points[0].distance_m, 3.0);
  EXPECT_TRUE(scene.nearest_points({-3, 0.5, 0}, std::nextafter(3.0, 0.0)).empty());
}

TEST(ObstacleScene, RangeKeepsNearDropsFar) {
  const ObstacleScene scene({
      sphere({10, 0, 0}, 1.0),                      // 0: 9 m
      polygon({{2, -1}, {3, -1}, {3, 1}, {2, 1}}),  // 1: 2 m
      box({-3.51, 0, 0}, {1, 1, 1}),                // 2: 3.01 m
      cylinder({0, -4, 0}, 1.0, 1.0),               // 3: 3 m
  });
  const auto near = scene.nearest_points(Vec3::Zero(), 3.0);
  ASSERT_EQ(near.size(), 2u);
  EXPECT_EQ(near[0].obstacle, 1);
  EXPECT_EQ(near[1].obstacle, 3);
  const auto more = scene.nearest_points(Vec3::Zero(), 3.02);
  ASSERT_EQ(more.size(), 3u);
  EXPECT_EQ(more[0].obstacle, 1);
  EXPECT_EQ(more[1].obstacle, 2);
  EXPECT_EQ(more[2].obstacle, 3);
  EXPECT_EQ(scene.nearest_points(Vec3::Zero(), kInf).size(), 4u);
  EXPECT_EQ(scene.nearest_points(Vec3::Zero(), 1e300).size(), 4u);
}

// --- Ordering, empty scene, clearance ---

TEST(ObstacleScene, SortedByObstacleIndex) {
  // Indices run against x, so the tree's spatial order differs from the index order.
  std::vector<Obstacle> obstacles;
  for (int i = 0; i < 12; ++i) {
    obstacles.push_back(i % 2 == 0 ? sphere({20.0 - 3 * i, 0.3 * i, 0}, 0.5)
                                   : box({20.0 - 3 * i, -0.3 * i, 0}, {1, 1, 1}));
  }
  const ObstacleScene scene(obstacles);
  for (const Vec3& p : {Vec3(0, 0, 0), Vec3(10, 1, 0), Vec3(-5, -1, 2)}) {
    for (double range : {5.0, 12.0, kInf}) {
      const auto points = scene.nearest_points(p, range);
      ASSERT_FALSE(points.empty());
      for (std::size_t k = 1; k < points.size(); ++k) {
        EXPECT_LT(points[k - 1].obstacle, points[k].obstacle);
      }
      for (const auto& np : points) {
        EXPECT_LE(np.distance_m, range);
        EXPECT_EQ(np.point, scene.nearest_point(p, np.obstacle).point);
      }
    }
  }
  EXPECT_EQ(scene.nearest_points(Vec3::Zero(), kInf).size(), 12u);
}

TEST(ObstacleScene, EmptyScene) {
  const ObstacleScene scene({});
  EXPECT_EQ(scene.size(), 0);
  EXPECT_TRUE(scene.nearest_points(Vec3::Zero(), 3.0).empty());
  EXPECT_TRUE(scene.nearest_points(Vec3::Zero(), kInf).empty());
  int nearest = 7;
  EXPECT_EQ(scene.clearance(Vec3(1, 2, 3), &nearest), kInf);
  EXPECT_EQ(nearest, -1);
  EXPECT_THROW(scene.nearest_point(Vec3::Zero(), 0), std::out_of_range);
}

TEST(ObstacleScene, ClearanceTieGoesToLowestIndexAndInsideIsZero) {
  const ObstacleScene scene({
      sphere({3, 0, 0}, 1.0),   // 0: 2 m
      sphere({0, 5, 0}, 1.0),   // 1: 4 m
      sphere({-3, 0, 0}, 1.0),  // 2: 2 m, a tie with 0
  });
  int nearest = -2;
  EXPECT_EQ(scene.clearance(Vec3::Zero(), &nearest), 2.0);
  EXPECT_EQ(nearest, 0);
  EXPECT_EQ(scene.clearance(Vec3(-3.5, 0, 0), &nearest), 0.0);
  EXPECT_EQ(nearest, 2);
  EXPECT_EQ(scene.clearance(Vec3(0, 3, 0)), 1.0);
}

// --- Input checks ---

TEST(ObstacleScene, RejectsBadObstacles) {
  const std::vector<std::pair<std::string, Obstacle>> bad = {
      {"two vertices", polygon({{0, 0}, {1, 0}})},
      {"duplicates leaving two", polygon({{0, 0}, {1, 0}, {1, 0}, {0, 0}})},
      {"collinear", polygon({{0, 0}, {1, 1}, {2, 2}})},
      {"not convex", polygon({{0, 0}, {2, 0}, {1, 0.5}, {2, 2}, {0, 2}})},
      {"winds twice",
       polygon({{1, 0}, {-0.809, 0.588}, {0.309, -0.951}, {0.309, 0.951}, {-0.809, -0.588}})},
      {"empty z range", polygon({{0, 0}, {1, 0}, {0, 1}}, 1.0, 1.0)},
      {"NaN vertex", polygon({{0, 0}, {1, std::nan("")}, {0, 1}})},
      {"flat box", box({0, 0, 0}, {1, 0, 1})},
      {"zero cylinder", cylinder({0, 0, 0}, 0.0, 1.0)},
      {"flat cylinder", cylinder({0, 0, 0}, 1.0, 0.0)},
      {"negative sphere", sphere({0, 0, 0}, -1.0)},
      {"infinite sphere centre", sphere({kInf, 0, 0}, 1.0)},
  };
  for (const auto& [label, obstacle] : bad) {
    SCOPED_TRACE(label);
    EXPECT_THROW(ObstacleScene scene({obstacle}), std::invalid_argument);
  }
}

TEST(ObstacleScene, ToleratesRepeatedAndCollinearVertices) {
  const ObstacleScene clean({polygon({{0, 0}, {2, 0}, {2, 2}, {0, 2}})});
  const ObstacleScene messy({polygon({{0, 0}, {1, 0}, {2, 0}, {2, 0}, {2, 2}, {0, 2}, {0, 0}})});
  for (const Vec3& p : {Vec3(1, -1, 0), Vec3(3, 3, 0), Vec3(-1, 1, 5), Vec3(1, 1, 0)}) {
    EXPECT_LE((clean.nearest_point(p, 0).point - messy.nearest_point(p, 0).point).norm(), kTol);
  }
}

TEST(ObstacleScene, MovedSceneWorks) {
  ObstacleScene a(paper_map());
  ObstacleScene b(std::move(a));
  EXPECT_EQ(b.size(), 6);
  EXPECT_EQ(b.nearest_points(Vec3(-3, 3, 0), kInf).size(), 6u);
}

// --- Randomized comparisons over the paper's map ---

TEST(ObstacleScene, PaperMapMatchesTheAnalytic2DFormula) {
  const std::vector<Obstacle> map = paper_map();
  const ObstacleScene scene(map);
  std::mt19937_64 rng(20240601);
  std::uniform_real_distribution<double> ux(-20, 25), uy(-2, 8.5), uz_in(-1, 3), uz_any(-4, 6);
  double max_point_error = 0, max_distance_error = 0, max_z_error = 0;
  int outside = 0, inside = 0;
  constexpr int kPoints = 10000;
  for (int k = 0; k < kPoints; ++k) {
    // Three in four with z inside [z_min, z_max] (the case the controller sees), the rest
    // anywhere, above and below included.
    const Vec3 q(ux(rng), uy(rng), k % 4 == 3 ? uz_any(rng) : uz_in(rng));
    const auto points = scene.nearest_points(q, kInf);
    ASSERT_EQ(points.size(), map.size());
    for (std::size_t i = 0; i < map.size(); ++i) {
      const Vec3 expected = reference_prism_point(map[i], q);
      const ObstaclePoint& np = points[i];
      ASSERT_EQ(np.obstacle, static_cast<int>(i));
      max_point_error = std::max(max_point_error, (np.point - expected).norm());
      max_distance_error = std::max(max_distance_error, std::abs(np.distance_m - (q - expected).norm()));
      if (q.z() >= -1 && q.z() <= 3) {
        max_z_error = std::max(max_z_error, std::abs(np.point.z() - q.z()));
      }
      (reference_inside(map[i].polygon, q.head<2>()) ? inside : outside)++;
    }
  }
  std::printf("[ prisms vs 2D formula ] %d points x 6 prisms (%d outside, %d inside in xy): "
              "max |point error| %.3g m, max |distance error| %.3g m, max |z - query z| %.3g\n",
              kPoints, outside, inside, max_point_error, max_distance_error, max_z_error);
  ::testing::Test::RecordProperty("max_point_error", std::to_string(max_point_error));
  EXPECT_GT(inside, 0);
  EXPECT_LE(max_point_error, kTol);
  EXPECT_LE(max_distance_error, kTol);
  EXPECT_EQ(max_z_error, 0.0);
}

// On the map's mid-height plane z = 1 (where FCL's libccd GJK fails, see above) and at z = 0
// (where its GST_INDEP fails) the scene still matches the 2D formula.
TEST(ObstacleScene, PaperMapExactOnThePlanesWhereFclGjkFails) {
  const std::vector<Obstacle> map = paper_map();
  const ObstacleScene scene(map);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> ux(-20, 25), uy(-2, 8.5);
  for (double z : {0.0, 1.0}) {
    double max_error = 0;
    for (int k = 0; k < 2000; ++k) {
      const Vec3 q(ux(rng), uy(rng), z);
      const auto points = scene.nearest_points(q, kInf);
      for (std::size_t i = 0; i < map.size(); ++i) {
        max_error = std::max(max_error, (points[i].point - reference_prism_point(map[i], q)).norm());
      }
    }
    EXPECT_LE(max_error, kTol) << "z = " << z;
  }
}

// The broadphase never drops an obstacle the exact test would keep.
TEST(ObstacleScene, BroadphaseCullingIsExact) {
  std::vector<Obstacle> obstacles = paper_map();
  obstacles.push_back(box({-15, 2, 0}, {1, 2, 3}));
  obstacles.push_back(cylinder({22, 3, 0.5}, 0.7, 3));
  obstacles.push_back(sphere({-7, 6, 1}, 0.8));
  const ObstacleScene scene(obstacles);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> ux(-22, 27), uy(-3, 10), uz(-2, 4), ur(0, 8);
  for (int k = 0; k < 5000; ++k) {
    const Vec3 q(ux(rng), uy(rng), uz(rng));
    const double range = ur(rng);
    const auto all = scene.nearest_points(q, kInf);
    std::vector<ObstaclePoint> expected;
    for (const auto& np : all) {
      if (np.distance_m <= range) expected.push_back(np);
    }
    const auto got = scene.nearest_points(q, range);
    ASSERT_EQ(got.size(), expected.size()) << "q " << q.transpose() << " range " << range;
    for (std::size_t i = 0; i < got.size(); ++i) {
      EXPECT_EQ(got[i].obstacle, expected[i].obstacle);
      EXPECT_EQ(got[i].point, expected[i].point);
    }
    int nearest = -2;
    const double clearance = scene.clearance(q, &nearest);
    const auto best = std::min_element(all.begin(), all.end(), [](const auto& a, const auto& b) {
      return a.distance_m < b.distance_m;  // the first of equals: the lowest index
    });
    EXPECT_EQ(clearance, best->distance_m);
    EXPECT_EQ(nearest, best->obstacle);
  }
}

// const queries from several threads at once give the single-threaded answers.
TEST(ObstacleScene, ConcurrentQueries) {
  std::vector<Obstacle> obstacles = paper_map();
  obstacles.push_back(box({-15, 2, 0}, {1, 2, 3}));
  obstacles.push_back(cylinder({22, 3, 0.5}, 0.7, 3));
  const ObstacleScene scene(obstacles);
  std::vector<Vec3> queries;
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> ux(-22, 27), uy(-3, 10), uz(-2, 4);
  for (int k = 0; k < 2000; ++k) queries.emplace_back(ux(rng), uy(rng), uz(rng));
  auto run = [&](std::vector<double>* out) {
    for (const Vec3& q : queries) {
      for (const auto& np : scene.nearest_points(q, 3.0)) out->push_back(np.point.sum());
      out->push_back(scene.clearance(q));
    }
  };
  std::vector<double> expected;
  run(&expected);
  std::vector<std::vector<double>> got(4);
  std::vector<std::thread> threads;
  for (auto& g : got) threads.emplace_back(run, &g);
  for (auto& t : threads) t.join();
  for (const auto& g : got) EXPECT_EQ(g, expected);
}

// FCL's libccd GJK, given a point (zero-radius sphere) and distance_tolerance 1e-9, matches the
// closed form on the map's prisms; GST_INDEP does not (see obstacle_scene.h), so it is not
// asserted here. tools/bench/obstacle_scene_bench.cpp prints the full error table.
TEST(ObstacleScene, FclLibccdMatchesClosedFormOnPaperMap) {
  const ObstacleScene scene(paper_map());
  std::mt19937_64 rng(99);
  std::uniform_real_distribution<double> ux(-20, 25), uy(-2, 8.5), uz(-1, 3);
  double max_error = 0;
  for (int k = 0; k < 2000; ++k) {
    const Vec3 q(ux(rng), uy(rng), uz(rng));
    for (int i = 0; i < scene.size(); ++i) {
      const ObstaclePoint exact = scene.nearest_point(q, i);
      if (exact.distance_m == 0) continue;
      const ObstaclePoint f = scene.fcl_nearest_point(q, i, GjkSolver::kLibccd, 1e-9);
      max_error = std::max(max_error, (f.point - exact.point).norm());
    }
  }
  std::printf("[ fcl libccd vs closed form ] max |point error| %.3g m\n", max_error);
  EXPECT_LE(max_error, 1e-9);
}

}  // namespace
}  // namespace erc::world
