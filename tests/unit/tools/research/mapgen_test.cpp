#include "tools/research/mapgen/mapgen.h"
#include "tests/unit/shipped_sources.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

namespace erc::mapgen {
namespace {

const std::string kBase = std::string(ERC_SCENARIO_DIR) + "/safe-pentagon.yaml";

Map walled(double length, double width) {
  Map m;
  m.arena.arena_walls = true;
  m.arena.x_min_m = 0.0;
  m.arena.x_max_m = length;
  m.arena.y_min_m = 0.0;
  m.arena.y_max_m = width;
  m.starts = {Vec3(1.0, width / 2, 0.0)};
  m.goal_x_m = length - 1.0;
  m.robots = 1;
  return m;
}

Obstacle box_between(double x0, double x1, double y0, double y1) {
  Obstacle o;
  o.kind = ObstacleKind::kBox;
  o.center = Vec3((x0 + x1) / 2, (y0 + y1) / 2, 1.0);
  o.size_m = Vec3(x1 - x0, y1 - y0, 4.0);
  return o;
}

// Hand-computed distances to each kind of footprint.
TEST(MapgenGeometry, FootprintDistances) {
  Obstacle c;
  c.kind = ObstacleKind::kCylinder;
  c.center = Vec3(1, 1, 0);
  c.radius_m = 0.5;
  EXPECT_NEAR(footprint_distance(c, Vec2(4, 5)), 4.5, 1e-12);
  EXPECT_NEAR(footprint_distance(c, Vec2(1, 1)), -0.5, 1e-12);
  const Obstacle b = box_between(0, 2, 0, 1);
  EXPECT_NEAR(footprint_distance(b, Vec2(5, 5)), 5.0, 1e-12);  // corner (2, 1): 3-4-5
  EXPECT_NEAR(footprint_distance(b, Vec2(1, 3)), 2.0, 1e-12);
  EXPECT_NEAR(footprint_distance(b, Vec2(1, 0.75)), -0.25, 1e-12);
  Obstacle p;
  p.kind = ObstacleKind::kPolygon;
  p.polygon = {{0, 0}, {4, 0}, {0, 3}};  // counter-clockwise
  EXPECT_NEAR(footprint_distance(p, Vec2(2, -1)), 1.0, 1e-12);
  EXPECT_NEAR(footprint_distance(p, Vec2(4, 3)), 2.4, 1e-12);  // beyond the hypotenuse 3x + 4y = 12
  EXPECT_NEAR(footprint_distance(p, Vec2(0.5, 0.5)), -0.5, 1e-12);
  std::reverse(p.polygon.begin(), p.polygon.end());  // either orientation
  EXPECT_NEAR(footprint_distance(p, Vec2(0.5, 0.5)), -0.5, 1e-12);
  EXPECT_NEAR(footprint_distance(p, Vec2(2, -1)), 1.0, 1e-12);
}

// A wall across the arena with a gap: passable when the gap leaves the clearance on both sides
// (gap > 2 clearance, within a cell), blocked otherwise; a closed wall blocks.
TEST(MapgenPassable, AGapPassesOnlyWhenWideEnoughForTheClearance) {
  for (const auto& [gap, expected] : {std::pair{0.7, false}, {0.9, true}, {1.0, true}}) {
    Map m = walled(20.0, 6.0);
    m.arena.obstacles = {box_between(9, 10, 0, 3 - gap / 2), box_between(9, 10, 3 + gap / 2, 6)};
    EXPECT_EQ(passable(m, 0.4), expected) << "gap " << gap;
  }
  Map closed = walled(20.0, 6.0);
  closed.arena.obstacles = {box_between(9, 10, 0, 6)};
  EXPECT_FALSE(passable(closed, 0.4));
  Map boxed_in = walled(20.0, 6.0);
  boxed_in.starts.push_back(Vec3(1.0, 0.2, 0.0));  // a start within the clearance of the wall
  EXPECT_FALSE(passable(boxed_in, 0.4));
}

TEST(MapgenGenerate, TheSameSeedGivesTheSameMapAndEveryFamilyItsOwn) {
  const Scenario base = load_scenario(kBase, {}, test::shipped_sources());
  for (Family f : all_families()) {
    const Map a = generate(f, 7), b = generate(f, 7), c = generate(f, 8);
    EXPECT_EQ(scenario_yaml(a, base, "x", 180), scenario_yaml(b, base, "x", 180)) << family_name(f);
    EXPECT_NE(scenario_yaml(a, base, "x", 180), scenario_yaml(c, base, "x", 180)) << family_name(f);
    EXPECT_EQ(parse_family(family_name(f)), f);
  }
  EXPECT_EQ(parse_family("maze"), std::nullopt);
}

// Every map of every family within the documented ranges, passable or not, is a valid
// scenario; most are passable by their own check, and a passable one keeps its starts clear.
TEST(MapgenGenerate, MapsAreValidScenariosWithinTheRanges) {
  const Scenario base = load_scenario(kBase, {}, test::shipped_sources());
  const Ranges r;
  const double clearance = base.radius_m + agent::builtin_params(base).speed_cap_margin_m;
  for (Family f : all_families()) {
    int passed = 0;
    for (std::uint64_t seed = 1; seed <= 10; ++seed) {
      const Map m = generate(f, seed);
      SCOPED_TRACE(std::string(family_name(f)) + " " + std::to_string(seed));
      EXPECT_GE(m.robots, r.robots_min);
      EXPECT_LE(m.robots, r.robots_max);
      EXPECT_EQ(static_cast<int>(m.starts.size()), m.robots);
      EXPECT_GE(m.gap_m, r.gap_min_m);
      EXPECT_LE(m.gap_m, r.gap_max_m);
      EXPECT_TRUE(m.arena.arena_walls);
      EXPECT_GT(m.goal_x_m, m.starts.back().x());
      const Scenario s = load_scenario_text(scenario_yaml(m, base, "map", 180), "map.yaml", {}, test::shipped_sources());
      EXPECT_EQ(s.robot_count(), m.robots);
      EXPECT_EQ(s.map.obstacles.size(), m.arena.obstacles.size());
      EXPECT_EQ(agent::builtin_params(s).speed_cap, agent::builtin_params(base).speed_cap);
      passed += passable(m, clearance) ? 1 : 0;
    }
    EXPECT_GE(passed, 9) << family_name(f);
  }
}


// The map suite (tools/research/results/map_suite.sh: seeds 1-80 of every family) is fixed: its results in
// docs/results.md hold for these maps only. A change to the generator that moves any of them fails
// here; then re-run the suite (tools/research/results/make_results.sh writes docs/results/map-suite.md
// and the table of docs/results.md), check the text around it, and update this digest.
std::string map_text(const Map& m) {
  std::string s;
  const auto num = [&](double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.17g ", v);
    s += buf;
  };
  s += std::string(family_name(m.family)) + " " + std::to_string(m.seed) + " " + std::to_string(m.robots) + " " +
       std::to_string(static_cast<int>(m.shape)) + " ";
  for (double v : {m.gap_m, m.goal_x_m, m.arena.x_min_m, m.arena.x_max_m, m.arena.y_min_m, m.arena.y_max_m}) num(v);
  for (const Obstacle& o : m.arena.obstacles) {
    s += o.name + " " + std::to_string(static_cast<int>(o.kind)) + " ";
    for (const Vec2& v : o.polygon) num(v.x()), num(v.y());
    for (double v : {o.center.x(), o.center.y(), o.center.z(), o.size_m.x(), o.size_m.y(), o.size_m.z(), o.radius_m,
                     o.height_m, o.z_min_m, o.z_max_m}) {
      num(v);
    }
  }
  for (const Vec3& p : m.starts) num(p.x()), num(p.y()), num(p.z());
  return s + "\n";
}

std::uint64_t suite_digest(const std::vector<Family>& families, const Ranges& ranges) {
  std::uint64_t h = 14695981039346656037ull;  // FNV-1a, 64 bits
  for (Family f : families) {
    for (std::uint64_t seed = 1; seed <= 80; ++seed) {
      for (unsigned char c : map_text(generate(f, seed, ranges))) h = (h ^ c) * 1099511628211ull;
    }
  }
  return h;
}

TEST(MapgenGenerate, TheSuitesMapsAreTheOnesItsResultsAreFor) {
  // The first five families with the default ranges; pockets and bends with 3-16 robots.
  const std::uint64_t first = suite_digest({Family::kForest, Family::kFunnel, Family::kAngled, Family::kChain, Family::kForestFunnel}, {});
  EXPECT_EQ(first, 0x9b9403d771656ef5ull) << std::hex << "digest 0x" << first;
  Ranges up_to_16;
  up_to_16.robots_max = 16;
  const std::uint64_t second = suite_digest({Family::kPocket, Family::kBends}, up_to_16);
  EXPECT_EQ(second, 0x622d72b3300aae1eull) << std::hex << "digest 0x" << second;
}

// The only way past a pocket map's wall or through a bends map's corridor is as wide as the map's
// gap: one robot in the open passes with a clearance a little under half of it, not a little
// over (a slit between two of the corridor's walls, or a way round the wall, would let it).
TEST(MapgenGenerate, PocketsAndBendsHaveNoWayWiderThanTheirGap) {
  for (Family f : {Family::kPocket, Family::kBends}) {
    for (std::uint64_t seed = 1; seed <= 20; ++seed) {
      Map m = generate(f, seed);
      SCOPED_TRACE(std::string(family_name(f)) + " " + std::to_string(seed));
      m.starts = {Vec3(2.0, m.arena.y_max_m / 2, 0.0)};
      EXPECT_TRUE(passable(m, m.gap_m / 2 - 0.1));
      EXPECT_FALSE(passable(m, m.gap_m / 2 + 0.1));
    }
  }
}

// A pocket is a cul-de-sac a robot fits in: a fin against the wall's face, and a robot at the
// bottom of the pocket (next to the wall) can leave it only back the way it came, towards the starts.
TEST(MapgenGenerate, APocketIsARobotWideCulDeSacAgainstTheWall) {
  const Ranges r;
  int pockets = 0;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    const Map m = generate(Family::kPocket, seed);
    SCOPED_TRACE("pocket " + std::to_string(seed));
    const Obstacle* wall = nullptr;
    for (const Obstacle& o : m.arena.obstacles) {
      if (o.name == "wall_lower") wall = &o;
    }
    ASSERT_NE(wall, nullptr);
    const double face = wall->center.x() - wall->size_m.x() / 2;
    for (const Obstacle& o : m.arena.obstacles) {
      if (o.name.rfind("pocket_", 0) != 0) continue;
      ++pockets;
      EXPECT_NEAR(o.center.x() + o.size_m.x() / 2, face, 1e-9) << o.name;  // closed by the wall
      EXPECT_GE(o.size_m.x(), r.pocket_depth_min_m - 1e-9);
      EXPECT_LE(o.size_m.x(), r.pocket_depth_max_m + 1e-9);
    }
  }
  EXPECT_GE(pockets, 20);  // one or two on either side of the gap, where there is room
}

}  // namespace
}  // namespace erc::mapgen
