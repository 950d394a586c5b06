#include "common/formation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

namespace erc {
namespace {

constexpr double kPi = std::numbers::pi;

void expect_points(const std::vector<Vec3>& actual, const std::vector<Vec3>& expected,
                   double tolerance) {
  ASSERT_EQ(actual.size(), expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i) {
    SCOPED_TRACE("point " + std::to_string(i));
    EXPECT_NEAR(actual[i].x(), expected[i].x(), tolerance);
    EXPECT_NEAR(actual[i].y(), expected[i].y(), tolerance);
    EXPECT_NEAR(actual[i].z(), expected[i].z(), tolerance);
  }
}

struct ShapeCase {
  const char* name;
  std::vector<Vec3> (*shape)(int, double);
  int n;
  double size;
  std::vector<Vec3> expected;
};

const std::vector<ShapeCase>& shape_cases() {
  static const std::vector<ShapeCase> cases = {
      {"polygon_none", polygon_offsets, 0, 1.0, {}},
      {"polygon_negative_count", polygon_offsets, -3, 1.0, {}},
      {"polygon_one", polygon_offsets, 1, 2.0, {Vec3(2, 0, 0)}},
      {"polygon_square", polygon_offsets, 4, 1.0,
       {Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(-1, 0, 0), Vec3(0, -1, 0)}},
      {"polygon_pentagon", polygon_offsets, 5, 1.0,
       {Vec3(1, 0, 0), Vec3(std::cos(2 * kPi / 5), std::sin(2 * kPi / 5), 0),
        Vec3(std::cos(4 * kPi / 5), std::sin(4 * kPi / 5), 0),
        Vec3(std::cos(6 * kPi / 5), std::sin(6 * kPi / 5), 0),
        Vec3(std::cos(8 * kPi / 5), std::sin(8 * kPi / 5), 0)}},
      {"polygon_triangle_radius_2", polygon_offsets, 3, 2.0,
       {Vec3(2, 0, 0), Vec3(-1, std::sqrt(3.0), 0), Vec3(-1, -std::sqrt(3.0), 0)}},
      {"vshape_none", vshape_offsets, 0, 1.0, {}},
      {"vshape_tip_only", vshape_offsets, 1, 1.0, {Vec3(1, 0, 0)}},
      {"vshape_two_left_first", vshape_offsets, 2, 1.0, {Vec3(1, 0, 0), Vec3(0, 0.5, 0)}},
      {"vshape_three", vshape_offsets, 3, 1.0,
       {Vec3(1, 0, 0), Vec3(0, 0.5, 0), Vec3(0, -0.5, 0)}},
      {"vshape_four_extra_left", vshape_offsets, 4, 1.0,
       {Vec3(1, 0, 0), Vec3(-1, 1, 0), Vec3(0, 0.5, 0), Vec3(0, -0.5, 0)}},
      {"vshape_paper_five", vshape_offsets, 5, 1.0,
       {Vec3(1, 0, 0), Vec3(-1, 1, 0), Vec3(0, 0.5, 0), Vec3(0, -0.5, 0), Vec3(-1, -1, 0)}},
      {"vshape_six_spacing_2", vshape_offsets, 6, 2.0,
       {Vec3(2, 0, 0), Vec3(-4, 3, 0), Vec3(-2, 2, 0), Vec3(0, 1, 0), Vec3(0, -1, 0),
        Vec3(-2, -2, 0)}},
      {"line_none", line_offsets, 0, 1.0, {}},
      {"line_one", line_offsets, 1, 1.5, {Vec3(0, 0, 0)}},
      {"line_four", line_offsets, 4, 1.5,
       {Vec3(0, 0, 0), Vec3(-1.5, 0, 0), Vec3(-3, 0, 0), Vec3(-4.5, 0, 0)}},
  };
  return cases;
}

class ShapeTest : public ::testing::TestWithParam<ShapeCase> {};

TEST_P(ShapeTest, GivesTheOffsets) {
  const ShapeCase& c = GetParam();
  expect_points(c.shape(c.n, c.size), c.expected, 1e-12);
}

INSTANTIATE_TEST_SUITE_P(Formation, ShapeTest, ::testing::ValuesIn(shape_cases()),
                         [](const auto& info) { return std::string(info.param.name); });

TEST(Formation, PaperVShapeIsExact) {
  const std::vector<Vec3> v = vshape_offsets(5, 1.0);
  const std::vector<Vec3> expected = {Vec3(1, 0, 0), Vec3(-1, 1, 0), Vec3(0, 0.5, 0),
                                      Vec3(0, -0.5, 0), Vec3(-1, -1, 0)};
  ASSERT_EQ(v.size(), expected.size());
  for (std::size_t i = 0; i < v.size(); ++i) {
    EXPECT_EQ(v[i].x(), expected[i].x()) << i;
    EXPECT_EQ(v[i].y(), expected[i].y()) << i;
    EXPECT_EQ(v[i].z(), expected[i].z()) << i;
  }
}

TEST(Formation, VShapeArmsAreOrderedByYDescending) {
  for (int n = 2; n <= 9; ++n) {
    SCOPED_TRACE("n = " + std::to_string(n));
    const std::vector<Vec3> v = vshape_offsets(n, 1.0);
    ASSERT_EQ(static_cast<int>(v.size()), n);
    int left = 0;
    for (std::size_t i = 1; i < v.size(); ++i) {
      if (i + 1 < v.size()) {
        EXPECT_GT(v[i].y(), v[i + 1].y());
      }
      if (v[i].y() > 0) ++left;
    }
    EXPECT_EQ(left, n / 2);  // the extra point of an even n is on the left
  }
}

TEST(Formation, PolygonPointsAreOnTheCircle) {
  for (int n = 1; n <= 12; ++n) {
    for (const Vec3& p : polygon_offsets(n, 2.5)) EXPECT_NEAR(p.norm(), 2.5, 1e-12);
  }
}

struct WidthCase {
  const char* name;
  std::vector<Vec3> offsets;
  Vec3 u_ref;
  double expected;
};

const std::vector<WidthCase>& width_cases() {
  static const std::vector<WidthCase> cases = {
      {"none", {}, Vec3(1, 0, 0), 0.0},
      {"one_point", {Vec3(3, 4, 0)}, Vec3(1, 0, 0), 0.0},
      {"pentagon_along_x", polygon_offsets(5, 1.0), Vec3(1, 0, 0), 2.0 * std::sin(2 * kPi / 5)},
      {"pentagon_radius_2", polygon_offsets(5, 2.0), Vec3(1, 0, 0), 4.0 * std::sin(2 * kPi / 5)},
      {"vshape_five", vshape_offsets(5, 1.0), Vec3(1, 0, 0), 2.0},
      {"vshape_four", vshape_offsets(4, 1.0), Vec3(1, 0, 0), 1.5},
      {"line_along_x", line_offsets(4, 1.0), Vec3(1, 0, 0), 0.0},
      {"line_across_y", line_offsets(4, 1.0), Vec3(0, 1, 0), 3.0},
      {"u_ref_not_unit", line_offsets(4, 1.0), Vec3(0, -7, 0), 3.0},
      {"u_ref_diagonal", {Vec3(0, 0, 0), Vec3(1, 0, 0)}, Vec3(1, 1, 0), std::sqrt(0.5)},
      {"z_is_ignored", {Vec3(0, 0, -5), Vec3(0, 1, 5)}, Vec3(1, 0, 0), 1.0},
      {"u_ref_vertical", {Vec3(0, 0, 0), Vec3(0, 1, 0)}, Vec3(0, 0, 1), 0.0},
  };
  return cases;
}

class WidthTest : public ::testing::TestWithParam<WidthCase> {};

TEST_P(WidthTest, IsTheExtentAcrossUref) {
  const WidthCase& c = GetParam();
  EXPECT_NEAR(formation_width(c.offsets, c.u_ref), c.expected, 1e-12);
}

INSTANTIATE_TEST_SUITE_P(Formation, WidthTest, ::testing::ValuesIn(width_cases()),
                         [](const auto& info) { return std::string(info.param.name); });

TEST(FormationSpacing, IsTheSmallestDistanceBetweenTwoOffsets) {
  EXPECT_NEAR(formation_spacing(polygon_offsets(5, 1.0)), 2.0 * std::sin(M_PI / 5.0), 1e-12);  // a side
  // A V's arms at the same step are spacing apart across; along an arm, spacing * sqrt(1.25).
  EXPECT_NEAR(formation_spacing(vshape_offsets(7, 1.2)), 1.2, 1e-12);
  EXPECT_NEAR(formation_spacing(vshape_offsets(2, 1.0)), std::sqrt(1.25), 1e-12);
  EXPECT_NEAR(formation_spacing({Vec3(0, 0, 0), Vec3(3, 0, 0), Vec3(3, 0.5, 0)}), 0.5, 1e-12);
  EXPECT_EQ(formation_spacing({Vec3(1, 2, 3)}), 0.0);
  EXPECT_EQ(formation_spacing({}), 0.0);
}

}  // namespace
}  // namespace erc
