// The map section: the arena and the obstacles (convex polygons, boxes, cylinders, spheres),
// read with their checks (common/scenario_keys.h), and the solid obstacles the world senses.
#include <cmath>
#include <numbers>
#include <tuple>

#include "common/scenario_keys.h"

namespace erc {
namespace keys {
namespace {

const std::vector<ItemKey> kObstacleKeys = {
    {"name", "string", "", "for messages and plots"},
    {"polygon", "[[x, y], ...]", "convex", "a convex polygon (either orientation), extruded over z"},
    {"z", "[min, max]", "min < max", "polygon: its z extent (default [-1, 3])"},
    {"box", "{center, size}", "", "an axis-aligned box"},
    {"cylinder", "{center, radius_m, height_m}", "", "a cylinder along z; center is the axis' middle"},
    {"sphere", "{center, radius_m}", "", "a sphere"},
};
const std::vector<ItemKey> kBoxKeys = {
    {"center", "[x, y, z]", "", "the box's centre"},
    {"size", "[sx, sy, sz]", "each in (0, 10000]", "full edge lengths"},
};
const std::vector<ItemKey> kCylinderKeys = {
    {"center", "[x, y, z]", "", "the middle of the axis"},
    {"radius_m", "number", "(0, 10000]", "radius"},
    {"height_m", "number", "(0, 10000]", "length along z"},
};
const std::vector<ItemKey> kSphereKeys = {
    {"center", "[x, y, z]", "", "the sphere's centre"},
    {"radius_m", "number", "(0, 10000]", "radius"},
};

// Convex polygon check. The vertices keep the order they were given in (either orientation):
// the nearest-point arithmetic then rounds as the published implementation's does. Collinear or repeated points, reflex
// corners and self-intersecting (star) outlines are all rejected.
void check_convex(const std::vector<Vec2>& pts, const Node& n, const std::string& path) {
  const std::string expected = "a convex polygon of at least 3 points";
  const std::size_t count = pts.size();
  if (count < 3) {
    fail(n.loc, path, expected, std::to_string(count) + (count == 1 ? " point" : " points"));
  }
  int sign = 0;
  double turning = 0.0;
  for (std::size_t i = 0; i < count; ++i) {
    const Vec2& a = pts[(i + count - 1) % count];
    const Vec2& b = pts[i];
    const Vec2& c = pts[(i + 1) % count];
    const Vec2 e1 = b - a;
    const Vec2 e2 = c - b;
    if (e2.norm() == 0.0) {
      fail(n.loc, path, expected,
           "a repeated point " + point_text(c) + " at index " + std::to_string((i + 1) % count));
    }
    const double cross = e1.x() * e2.y() - e1.y() * e2.x();
    const double dot = e1.dot(e2);
    if (std::abs(cross) <= 1e-9 * e1.norm() * e2.norm()) {
      fail(n.loc, path, expected,
           "collinear points at " + point_text(b) + " (index " + std::to_string(i) + ")");
    }
    const int s = cross > 0.0 ? 1 : -1;
    if (sign == 0) sign = s;
    if (s != sign) {
      fail(n.loc, path, expected,
           "a non-convex corner at " + point_text(b) + " (index " + std::to_string(i) + ")");
    }
    turning += std::atan2(cross, dot);
  }
  const long turns = std::lround(std::abs(turning) / (2.0 * std::numbers::pi));
  if (turns != 1) {
    fail(n.loc, path, expected,
         "a self-intersecting outline winding " + std::to_string(turns) + " times");
  }
}

Obstacle read_obstacle(const Node& node, const std::string& path) {
  const MapView m(node, path, key_names(kObstacleKeys));
  Obstacle o;
  if (const Node* n = m.find("name")) o.name = as_string(*n, m.key_path("name"));

  std::string kinds;
  int kind_count = 0;
  for (const std::string_view k : {"polygon", "box", "cylinder", "sphere"}) {
    if (m.find(k)) {
      if (!kinds.empty()) kinds += " and ";
      kinds += k;
      ++kind_count;
    }
  }
  if (kind_count != 1) {
    fail(node.loc, path, "exactly one of polygon, box, cylinder, sphere",
         kind_count == 0 ? "none" : kinds);
  }

  const Entry* z = m.entry("z");
  if (const Node* n = m.find("polygon")) {
    o.kind = ObstacleKind::kPolygon;
    const std::string ppath = m.key_path("polygon");
    const auto& items = as_sequence(*n, ppath, "a convex polygon [[x, y], ...]");
    if (items.size() > kMaxPolygonPoints) {
      fail(n->loc, ppath, "a polygon of at most " + std::to_string(kMaxPolygonPoints) + " points",
           std::to_string(items.size()) + " points");
    }
    for (std::size_t i = 0; i < items.size(); ++i) {
      o.polygon.push_back(as_point2(items[i], index_path(ppath, i)));
    }
    check_convex(o.polygon, *n, ppath);
    if (z) std::tie(o.z_min_m, o.z_max_m) = as_interval(z->value, m.key_path("z"));
    return o;
  }
  if (z) fail(z->key_loc, m.key_path("z"), "z only with polygon", kinds);

  if (const Node* n = m.find("box")) {
    o.kind = ObstacleKind::kBox;
    const MapView b(*n, m.key_path("box"), key_names(kBoxKeys));
    o.center = as_point3(b.need("center", "a point [x, y] or [x, y, z]"), b.key_path("center"));
    const std::string expected = "edge lengths [sx, sy, sz], each > 0";
    const Node& size = b.need("size", expected);
    const auto& items = as_sequence(size, b.key_path("size"), expected);
    if (items.size() != 3) fail(size.loc, b.key_path("size"), expected, describe(size));
    for (std::size_t i = 0; i < 3; ++i) {
      o.size_m[static_cast<int>(i)] = as_number(items[i], index_path(b.key_path("size"), i), yaml::kLength);
    }
  } else if (const Node* n = m.find("cylinder")) {
    o.kind = ObstacleKind::kCylinder;
    const MapView c(*n, m.key_path("cylinder"), key_names(kCylinderKeys));
    o.center = as_point3(c.need("center", "a point [x, y] or [x, y, z]"), c.key_path("center"));
    o.radius_m = as_number(c.need("radius_m", yaml::kLength.expected()), c.key_path("radius_m"), yaml::kLength);
    o.height_m = as_number(c.need("height_m", yaml::kLength.expected()), c.key_path("height_m"), yaml::kLength);
  } else if (const Node* n = m.find("sphere")) {
    o.kind = ObstacleKind::kSphere;
    const MapView s(*n, m.key_path("sphere"), key_names(kSphereKeys));
    o.center = as_point3(s.need("center", "a point [x, y] or [x, y, z]"), s.key_path("center"));
    o.radius_m = as_number(s.need("radius_m", yaml::kLength.expected()), s.key_path("radius_m"), yaml::kLength);
  }
  return o;
}

void read_obstacles(const Node& n, const std::string& path, Scenario& s) {
  if (n.kind == Node::Kind::kNull) return;
  const auto& items = as_sequence(n, path, "a list of obstacles");
  if (items.size() > kMaxObstacles) {
    fail(n.loc, path, "at most " + std::to_string(kMaxObstacles) + " obstacles", std::to_string(items.size()));
  }
  for (std::size_t i = 0; i < items.size(); ++i) s.map.obstacles.push_back(read_obstacle(items[i], index_path(path, i)));
}

std::string obstacle_text(const Obstacle& o) {
  const auto num = format_double;
  std::string item = "{name: " + quote(o.name) + ", ";
  switch (o.kind) {
    case ObstacleKind::kPolygon: {
      item += "polygon: [";
      for (std::size_t i = 0; i < o.polygon.size(); ++i) {
        if (i > 0) item += ", ";
        item += point_text(o.polygon[i]);
      }
      item += "], z: [" + num(o.z_min_m) + ", " + num(o.z_max_m) + "]";
      break;
    }
    case ObstacleKind::kBox:
      item += "box: {center: " + yaml_point(o.center) + ", size: " + yaml_point(o.size_m) + "}";
      break;
    case ObstacleKind::kCylinder:
      item += "cylinder: {center: " + yaml_point(o.center) + ", radius_m: " + num(o.radius_m) +
              ", height_m: " + num(o.height_m) + "}";
      break;
    case ObstacleKind::kSphere:
      item += "sphere: {center: " + yaml_point(o.center) + ", radius_m: " + num(o.radius_m) + "}";
      break;
  }
  return item + "}";
}

Key interval_key(std::string key, Ref<double> lo, Ref<double> hi, std::string doc) {
  return value(
      std::move(key), "[min, max]", "min < max",
      [lo, hi](const Node& n, const std::string& path, Scenario& s) {
        std::tie(lo(s), hi(s)) = as_interval(n, path);
      },
      [lo, hi](const Scenario& s) { return "[" + format_double(get(lo, s)) + ", " + format_double(get(hi, s)) + "]"; },
      std::move(doc));
}

}  // namespace

Key map_section() {
  const auto map = [](auto member) { return at(&Scenario::map, member); };
  Key walls = flag("walls", map(&MapSpec::arena_walls), "the arena's edges are sensed, solid slabs");
  walls.omit = [](const Scenario& s) { return !s.map.arena_walls; };
  Key arena = section("arena", {interval_key("x", map(&MapSpec::x_min_m), map(&MapSpec::x_max_m), "the arena's x range"),
                                interval_key("y", map(&MapSpec::y_min_m), map(&MapSpec::y_max_m), "the arena's y range"),
                                walls});
  arena.flow = true;
  Key obstacles = value(
      "obstacles", "[{...}, ...]", "", read_obstacles,
      [](const Scenario& s) { return block_list(s.map.obstacles, obstacle_text); },
      "each with a name and one of polygon, box, cylinder, sphere");
  obstacles.items = {{"[]", &kObstacleKeys},
                     {"[].box", &kBoxKeys},
                     {"[].cylinder", &kCylinderKeys},
                     {"[].sphere", &kSphereKeys}};
  Key map_section = section("map", {arena, obstacles});
  // Before the robots: robots given only by count are placed inside the arena.
  map_section.early = true;
  return map_section;
}

}  // namespace keys

std::vector<Obstacle> solid_obstacles(const MapSpec& map) {
  std::vector<Obstacle> out = map.obstacles;
  if (!map.arena_walls) return out;
  const double w = map.x_max_m - map.x_min_m, h = map.y_max_m - map.y_min_m;
  const double cx = 0.5 * (map.x_min_m + map.x_max_m), cy = 0.5 * (map.y_min_m + map.y_max_m);
  auto slab = [&](const char* name, Vec3 center, Vec3 size) {
    Obstacle o;
    o.kind = ObstacleKind::kBox;
    o.name = name;
    o.center = center;
    o.size_m = size;
    out.push_back(o);
  };
  // 1 m thick, z in [-1, 3] like a default polygon; the bottom and top ones close the corners.
  slab("arena-bottom", Vec3(cx, map.y_min_m - 0.5, 1.0), Vec3(w + 2.0, 1.0, 4.0));
  slab("arena-top", Vec3(cx, map.y_max_m + 0.5, 1.0), Vec3(w + 2.0, 1.0, 4.0));
  slab("arena-left", Vec3(map.x_min_m - 0.5, cy, 1.0), Vec3(1.0, h, 4.0));
  slab("arena-right", Vec3(map.x_max_m + 0.5, cy, 1.0), Vec3(1.0, h, 4.0));
  return out;
}

}  // namespace erc
