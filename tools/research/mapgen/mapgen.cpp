#include "tools/research/mapgen/mapgen.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <numbers>

#include "common/formation.h"

namespace erc::mapgen {

namespace {

// splitmix64: a random stream fixed by its seed on every machine.
class Stream {
 public:
  explicit Stream(std::uint64_t seed) : state_(seed ^ 0x6A09E667F3BCC909ull) {}
  std::uint64_t next() {
    std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  double uniform(double lo, double hi) { return lo + (hi - lo) * static_cast<double>(next() >> 11) * 0x1.0p-53; }
  int integer(int lo, int hi) { return lo + static_cast<int>(next() % static_cast<std::uint64_t>(hi - lo + 1)); }
  bool coin() { return (next() >> 63) != 0; }

 private:
  std::uint64_t state_;
};

// Every obstacle spans z in [-1, 3], as the scenario's polygons do by default.
constexpr double kZMin = -1.0, kZMax = 3.0;
constexpr double kSpacing = 1.2;       // between starts, and a formation's neighbours
constexpr double kFirstObstacleX = 10.0;
constexpr double kWallMargin = 1.0;    // a passage keeps this much solid wall on either side

Obstacle polygon(std::string name, std::vector<Vec2> points) {
  Obstacle o;
  o.kind = ObstacleKind::kPolygon;
  o.name = std::move(name);
  o.polygon = std::move(points);
  o.z_min_m = kZMin;
  o.z_max_m = kZMax;
  return o;
}

Obstacle box(std::string name, double x_min, double x_max, double y_min, double y_max) {
  Obstacle o;
  o.kind = ObstacleKind::kBox;
  o.name = std::move(name);
  o.center = Vec3((x_min + x_max) / 2, (y_min + y_max) / 2, (kZMin + kZMax) / 2);
  o.size_m = Vec3(x_max - x_min, y_max - y_min, kZMax - kZMin);
  return o;
}

Obstacle cylinder(std::string name, const Vec2& center, double radius) {
  Obstacle o;
  o.kind = ObstacleKind::kCylinder;
  o.name = std::move(name);
  o.center = Vec3(center.x(), center.y(), (kZMin + kZMax) / 2);
  o.radius_m = radius;
  o.height_m = kZMax - kZMin;
  return o;
}

// A forest between x_from and x_to: trees (cylinders, and square boxes counted by their
// circumscribed circle) at least `gap` apart from each other and from the walls.
void plant_forest(Map& m, Stream& s, const Ranges& r, double x_from, double x_to, double gap) {
  const int wanted = s.integer(r.trees_min, r.trees_max);
  const double width = m.arena.y_max_m;
  std::vector<std::pair<Vec2, double>> placed;  // centre, circumscribed radius
  for (int attempt = 0; attempt < 4000 && static_cast<int>(placed.size()) < wanted; ++attempt) {
    const bool square = s.coin();
    const double size = s.uniform(r.tree_radius_min_m, r.tree_radius_max_m);
    const double reach = square ? size * std::numbers::sqrt2 : size;
    // Every draw in a statement of its own: the order of a call's arguments is the compiler's
    // choice (g++ and clang++ differ), and the maps must not depend on it.
    const double cy = s.uniform(reach + gap, width - reach - gap);
    const Vec2 c(s.uniform(x_from + reach, x_to - reach), cy);
    if (c.y() - reach < gap || width - c.y() - reach < gap) continue;
    const bool clear = std::all_of(placed.begin(), placed.end(), [&](const auto& p) {
      return (p.first - c).norm() - p.second - reach >= gap;
    });
    if (!clear) continue;
    placed.emplace_back(c, reach);
    const std::string name = "tree" + std::to_string(placed.size());
    m.arena.obstacles.push_back(square ? box(name, c.x() - size, c.x() + size, c.y() - size, c.y() + size)
                                       : cylinder(name, c, size));
  }
}

// A funnel from x0 narrowing over `mouth` to a straight passage of width `w` and length `len`
// centred on y = yc; returns the passage's end.
double build_funnel(Map& m, double x0, double mouth, double len, double w, double yc, const std::string& tag) {
  const double top = m.arena.y_max_m, x1 = x0 + mouth, x2 = x1 + len;
  m.arena.obstacles.push_back(polygon(tag + "_upper", {{x0, top}, {x1, yc + w / 2}, {x2, yc + w / 2}, {x2, top}}));
  m.arena.obstacles.push_back(polygon(tag + "_lower", {{x0, 0.0}, {x2, 0.0}, {x2, yc - w / 2}, {x1, yc - w / 2}}));
  return x2;
}

double passage_centre(Stream& s, double width, double w) {
  return s.uniform(w / 2 + kWallMargin, width - w / 2 - kWallMargin);
}

// A polygon's circumradius for neighbours kSpacing apart (at least 1 m).
double task_radius(int robots) { return std::max(1.0, kSpacing / (2 * std::sin(std::numbers::pi / std::max(3, robots)))); }

void place_robots(Map& m, Stream& s, const Ranges& r) {
  m.robots = s.integer(r.robots_min, r.robots_max);
  m.shape = s.coin() ? TaskShape::kPolygon : TaskShape::kVshape;
  const double width = m.arena.y_max_m;
  const int rows = std::max(1, std::min(m.robots, static_cast<int>((width - 2.0) / kSpacing)));
  for (int i = 0; i < m.robots; ++i) {
    const int col = i / rows, row = i % rows;
    const int in_col = std::min(rows, m.robots - col * rows);
    m.starts.emplace_back(2.0 + kSpacing * col, width / 2 + (row - (in_col - 1) / 2.0) * kSpacing, 0.0);
  }
}

// Fins from the face of the wall at x_wall back towards the starts, on the stretch of wall from
// y_from (the arena's wall) towards y_to (the gap's edge): each leaves a cul-de-sac a robot fits
// in, between it and the arena's wall or the fin before it, closed by the wall. Stops where the
// way left to the gap would be narrower than `keep`.
void add_pockets(Map& m, Stream& s, const Ranges& r, double x_wall, double y_from, double y_to, double keep,
                 const std::string& tag) {
  const double dir = y_to > y_from ? 1.0 : -1.0;
  const int wanted = s.integer(1, 2);
  double y = y_from;
  for (int k = 0; k < wanted; ++k) {
    const double width = s.uniform(r.pocket_width_min_m, r.pocket_width_max_m);
    const double depth = s.uniform(r.pocket_depth_min_m, r.pocket_depth_max_m);
    const double fin = s.uniform(0.2, 0.5);
    const double near = y + dir * width, far = near + dir * fin;
    if (std::abs(y_to - far) < keep) break;
    m.arena.obstacles.push_back(box(tag + std::to_string(k + 1), x_wall - depth, x_wall, std::min(near, far), std::max(near, far)));
    y = far;
  }
}

// A corridor of width w from p through 3-4 turns (Ranges::bends_*), each straight piece as long
// as drawn or shorter where its centre line would leave [lo, hi] in y; the walls on both sides as
// convex quads that meet at mitred joints (no slit between two of them). Returns where the
// corridor ends in x.
double build_bends(Map& m, Stream& s, const Ranges& r, Vec2 p, double w, double lo, double hi) {
  const double width = m.arena.y_max_m;
  const int turns = s.integer(r.bends_min, r.bends_max);
  double sign = s.coin() ? 1.0 : -1.0;
  std::vector<Vec2> centre{p};
  std::vector<Vec2> dirs;
  for (int i = 0; i <= turns; ++i, sign = -sign) {
    const double angle = sign * s.uniform(r.angle_min_deg, r.angle_max_deg) * std::numbers::pi / 180.0;
    const double wanted = s.uniform(2.0 + 1.5 * w, 4.0 + 1.5 * w);
    Vec2 dir(std::cos(angle), std::sin(angle));
    const auto room = [&](const Vec2& d) { return d.y() > 0 ? (hi - p.y()) / d.y() : (p.y() - lo) / -d.y(); };
    // A segment that would leave [lo, hi] turns the way with more room (and the turns after it
    // alternate from there); one way has at least half the range.
    if (const Vec2 other(dir.x(), -dir.y()); room(dir) < wanted && room(other) > room(dir)) {
      dir = other;
      sign = -sign;
    }
    const double len = std::max(0.0, std::min(wanted, room(dir)));
    p += len * dir;
    centre.push_back(p);
    dirs.push_back(dir);
  }
  // The walls' edges: w/2 off the centre line, along each joint's mitre.
  const auto normal = [](const Vec2& d) { return Vec2(-d.y(), d.x()); };
  std::vector<Vec2> upper, lower;
  for (std::size_t j = 0; j < centre.size(); ++j) {
    const Vec2 n_in = normal(dirs[j == 0 ? 0 : j - 1]), n_out = normal(dirs[std::min(j, dirs.size() - 1)]);
    const Vec2 mitre = (n_in + n_out).normalized();
    const Vec2 off = mitre * (w / 2 / mitre.dot(n_out));
    upper.push_back(centre[j] + off);
    lower.push_back(centre[j] - off);
  }
  double end = 0.0;
  for (std::size_t j = 0; j + 1 < centre.size(); ++j) {
    const Vec2 a = upper[j], b = upper[j + 1], c = lower[j], d = lower[j + 1];
    const std::string tag = "bend" + std::to_string(j + 1);
    if (b.x() > a.x()) m.arena.obstacles.push_back(polygon(tag + "_upper", {a, b, {b.x(), width}, {a.x(), width}}));
    if (d.x() > c.x()) m.arena.obstacles.push_back(polygon(tag + "_lower", {c, {c.x(), 0.0}, {d.x(), 0.0}, d}));
    end = std::max({end, b.x(), d.x()});
  }
  return end;
}

}  // namespace

const char* family_name(Family family) {
  switch (family) {
    case Family::kForest: return "forest";
    case Family::kFunnel: return "funnel";
    case Family::kAngled: return "angled";
    case Family::kChain: return "chain";
    case Family::kForestFunnel: return "forest_funnel";
    case Family::kPocket: return "pocket";
    case Family::kBends: return "bends";
  }
  return "?";
}

std::optional<Family> parse_family(std::string_view name) {
  for (Family f : all_families()) {
    if (name == family_name(f)) return f;
  }
  return std::nullopt;
}

std::vector<Family> all_families() {
  return {Family::kForest, Family::kFunnel, Family::kAngled, Family::kChain, Family::kForestFunnel, Family::kPocket, Family::kBends};
}

Map generate(Family family, std::uint64_t seed, const Ranges& r) {
  // One stream per family and seed: the maps of one family do not change when another's do.
  Stream s(seed * 8 + static_cast<std::uint64_t>(family));
  Map m;
  m.family = family;
  m.seed = seed;
  m.arena.arena_walls = true;
  m.arena.x_min_m = 0.0;
  m.arena.y_min_m = 0.0;
  m.arena.y_max_m = s.uniform(r.arena_width_min_m, r.arena_width_max_m);
  double length = s.uniform(r.arena_length_min_m, r.arena_length_max_m);
  const double width = m.arena.y_max_m;
  double end = kFirstObstacleX;  // where the last obstacle ends
  switch (family) {
    case Family::kForest: {
      m.gap_m = s.uniform(r.gap_min_m, r.gap_max_m);
      end = kFirstObstacleX + s.uniform(12.0, 20.0);
      plant_forest(m, s, r, kFirstObstacleX, end, m.gap_m);
      break;
    }
    case Family::kFunnel: {
      m.gap_m = s.uniform(r.gap_min_m, r.gap_max_m);
      const double x0 = s.uniform(kFirstObstacleX + 2.0, kFirstObstacleX + 8.0);
      const double centre = passage_centre(s, width, m.gap_m);
      const double passage = s.uniform(r.passage_length_min_m, r.passage_length_max_m);
      end = build_funnel(m, x0, s.uniform(r.funnel_length_min_m, r.funnel_length_max_m), passage, m.gap_m, centre,
                         "funnel");
      break;
    }
    case Family::kAngled: {
      const double w = m.gap_m = s.uniform(r.gap_min_m, r.gap_max_m);
      const double turn = s.uniform(r.angle_min_deg, r.angle_max_deg) * std::numbers::pi / 180.0;
      const double angle = turn * (s.coin() ? 1 : -1);
      const Vec2 dir(std::cos(angle), std::sin(angle)), normal(-dir.y(), dir.x());
      // The rise must leave the passage kWallMargin of wall on either side at both ends.
      const double room = width - w / std::cos(angle) - 2 * kWallMargin;
      const double len = std::min(s.uniform(r.passage_length_min_m, r.passage_length_max_m), room / std::abs(dir.y()));
      const double rise = len * dir.y();
      const double half = w / (2 * std::cos(angle));  // the passage's half height along y
      const double lo = kWallMargin + half + std::max(0.0, -rise), hi = width - kWallMargin - half - std::max(0.0, rise);
      const double y0 = s.uniform(lo, std::max(lo, hi));
      const Vec2 p0(s.uniform(kFirstObstacleX + 2.0, kFirstObstacleX + 8.0), y0);
      const Vec2 p1 = p0 + len * dir;
      const Vec2 a = p0 + normal * (w / 2), b = p1 + normal * (w / 2), c = p0 - normal * (w / 2), d = p1 - normal * (w / 2);
      m.arena.obstacles.push_back(polygon("angled_upper", {a, b, {b.x(), width}, {a.x(), width}}));
      m.arena.obstacles.push_back(polygon("angled_lower", {c, {c.x(), 0.0}, {d.x(), 0.0}, d}));
      end = std::max(b.x(), d.x());
      break;
    }
    case Family::kChain: {
      const int gaps = s.integer(r.chain_min, r.chain_max);
      double x = s.uniform(kFirstObstacleX + 2.0, kFirstObstacleX + 5.0);
      m.gap_m = r.gap_max_m;
      for (int i = 0; i < gaps; ++i) {
        const double w = s.uniform(r.gap_min_m, r.gap_max_m), thick = s.uniform(0.5, 1.5);
        const double yc = passage_centre(s, width, w);
        const std::string tag = "wall" + std::to_string(i + 1);
        m.arena.obstacles.push_back(box(tag + "_lower", x, x + thick, 0.0, yc - w / 2));
        m.arena.obstacles.push_back(box(tag + "_upper", x, x + thick, yc + w / 2, width));
        m.gap_m = std::min(m.gap_m, w);
        end = x + thick;
        x = end + s.uniform(5.0, 9.0);
      }
      break;
    }
    case Family::kForestFunnel: {
      m.gap_m = s.uniform(r.gap_min_m, r.gap_max_m);
      const double forest_end = kFirstObstacleX + s.uniform(6.0, 12.0);
      // The forest's gaps at least as wide as the passage: the passage is the narrowest place.
      plant_forest(m, s, r, kFirstObstacleX, forest_end, s.uniform(m.gap_m, std::max(m.gap_m, r.gap_max_m)));
      const double centre = passage_centre(s, width, m.gap_m);
      const double passage = s.uniform(r.passage_length_min_m, r.passage_length_max_m);
      const double funnel = s.uniform(r.funnel_length_min_m, r.funnel_length_max_m);
      end = build_funnel(m, forest_end + s.uniform(2.0, 4.0), funnel, passage, m.gap_m, centre, "funnel");
      break;
    }
    case Family::kPocket: {
      const double w = m.gap_m = s.uniform(r.gap_min_m, r.gap_max_m);
      const double x = s.uniform(kFirstObstacleX + 6.0, kFirstObstacleX + 10.0), thick = s.uniform(0.5, 1.5);
      const double yc = passage_centre(s, width, w);
      m.arena.obstacles.push_back(box("wall_lower", x, x + thick, 0.0, yc - w / 2));
      m.arena.obstacles.push_back(box("wall_upper", x, x + thick, yc + w / 2, width));
      // Pockets in the corners where the wall meets the arena's walls; the way past them to the
      // gap at least as wide as the gap (the gap stays the narrowest place) and 1.2 m.
      const double keep = std::max(w, 1.2);
      add_pockets(m, s, r, x, 0.0, yc - w / 2, keep, "pocket_lower");
      add_pockets(m, s, r, x, width, yc + w / 2, keep, "pocket_upper");
      end = x + thick;
      break;
    }
    case Family::kBends: {
      const double w = m.gap_m = s.uniform(r.gap_min_m, r.gap_max_m);
      // The centre line's room: the walls' edges, up to w/(2 cos 40 deg) off it, keep
      // kWallMargin of wall to the arena's walls.
      const double lo = kWallMargin + 0.7 * w, hi = width - kWallMargin - 0.7 * w;
      const double y0 = s.uniform(lo, std::max(lo, hi));
      const Vec2 p0(s.uniform(kFirstObstacleX + 2.0, kFirstObstacleX + 8.0), y0);
      end = build_bends(m, s, r, p0, w, lo, std::max(lo, hi));
      break;
    }
  }
  place_robots(m, s, r);
  // Room after the last obstacle for the whole swarm to pass the goal in its formation: the
  // goal 5 m or more past the last obstacle, and the formation's depth plus 3 m between the goal
  // and the far wall (a 12-robot V is 6.6 m deep; the far wall stops its tip).
  const std::vector<Vec3> offsets = m.shape == TaskShape::kPolygon ? polygon_offsets(m.robots, task_radius(m.robots))
                                                                   : vshape_offsets(m.robots, kSpacing);
  double front = -std::numeric_limits<double>::infinity(), back = -front;
  for (const Vec3& o : offsets) front = std::max(front, o.x()), back = std::min(back, o.x());
  const double room = (front - back) + 3.0;
  length = std::max(length, end + 5.0 + room);
  m.arena.x_max_m = length;
  m.goal_x_m = length - room;
  return m;
}

double footprint_distance(const Obstacle& o, const Vec2& p) {
  switch (o.kind) {
    case ObstacleKind::kCylinder:
    case ObstacleKind::kSphere:
      return (p - o.center.head<2>()).norm() - o.radius_m;
    case ObstacleKind::kBox: {
      const Vec2 q = (p - o.center.head<2>()).cwiseAbs() - o.size_m.head<2>() / 2;
      const Vec2 outside = q.cwiseMax(0.0);
      return outside.norm() + std::min(std::max(q.x(), q.y()), 0.0);
    }
    case ObstacleKind::kPolygon: {
      // The nearest edge; inside (on the inner side of every edge) negative.
      const std::size_t n = o.polygon.size();
      double nearest = std::numeric_limits<double>::infinity();
      double area2 = 0.0;
      for (std::size_t i = 0; i < n; ++i) {
        const Vec2& a = o.polygon[i];
        const Vec2& b = o.polygon[(i + 1) % n];
        area2 += a.x() * b.y() - b.x() * a.y();
        const Vec2 ab = b - a;
        const double t = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
        nearest = std::min(nearest, (a + t * ab - p).norm());
      }
      bool inside = true;
      for (std::size_t i = 0; i < n && inside; ++i) {
        const Vec2& a = o.polygon[i];
        const Vec2& b = o.polygon[(i + 1) % n];
        const double cross = (b - a).x() * (p - a).y() - (b - a).y() * (p - a).x();
        inside = area2 > 0 ? cross >= 0 : cross <= 0;
      }
      return inside ? -nearest : nearest;
    }
  }
  return std::numeric_limits<double>::infinity();
}

bool passable(const Map& m, double clearance_m, double cell_m) {
  const MapSpec& a = m.arena;
  const int nx = static_cast<int>(std::ceil((a.x_max_m - a.x_min_m) / cell_m));
  const int ny = static_cast<int>(std::ceil((a.y_max_m - a.y_min_m) / cell_m));
  const auto centre = [&](int i, int j) { return Vec2(a.x_min_m + (i + 0.5) * cell_m, a.y_min_m + (j + 0.5) * cell_m); };
  std::vector<char> free(static_cast<std::size_t>(nx) * ny);
  for (int i = 0; i < nx; ++i) {
    for (int j = 0; j < ny; ++j) {
      const Vec2 p = centre(i, j);
      double d = std::min({p.x() - a.x_min_m, a.x_max_m - p.x(), p.y() - a.y_min_m, a.y_max_m - p.y()});
      for (const Obstacle& o : a.obstacles) d = std::min(d, footprint_distance(o, p));
      free[static_cast<std::size_t>(i) * ny + j] = d > clearance_m;
    }
  }
  const auto cell_of = [&](const Vec3& p) {
    return std::pair<int, int>(std::clamp(static_cast<int>((p.x() - a.x_min_m) / cell_m), 0, nx - 1),
                               std::clamp(static_cast<int>((p.y() - a.y_min_m) / cell_m), 0, ny - 1));
  };
  // One search from every free cell past the goal (the grid's paths go both ways): each start
  // must be among the cells it reaches.
  std::vector<char> seen(free.size());
  std::deque<std::pair<int, int>> queue;
  for (int i = 0; i < nx; ++i) {
    if (centre(i, 0).x() < m.goal_x_m) continue;
    for (int j = 0; j < ny; ++j) {
      const std::size_t k = static_cast<std::size_t>(i) * ny + j;
      if (free[k]) {
        seen[k] = 1;
        queue.emplace_back(i, j);
      }
    }
  }
  while (!queue.empty()) {
    const auto [i, j] = queue.front();
    queue.pop_front();
    for (const auto& [di, dj] : {std::pair{1, 0}, {-1, 0}, {0, 1}, {0, -1}}) {
      const int u = i + di, v = j + dj;
      if (u < 0 || v < 0 || u >= nx || v >= ny) continue;
      const std::size_t k = static_cast<std::size_t>(u) * ny + v;
      if (free[k] && !seen[k]) {
        seen[k] = 1;
        queue.emplace_back(u, v);
      }
    }
  }
  return std::all_of(m.starts.begin(), m.starts.end(), [&](const Vec3& start) {
    const auto [i, j] = cell_of(start);
    return seen[static_cast<std::size_t>(i) * ny + j] != 0;
  });
}

std::string scenario_yaml(const Map& map, const Scenario& base, const std::string& name, double time_limit_s) {
  Scenario s = base;
  s.name = name;
  s.map = map.arena;
  s.robots.clear();
  for (std::size_t i = 0; i < map.starts.size(); ++i) s.robots.push_back({static_cast<int>(i), map.starts[i]});
  s.task.shape = map.shape;
  s.task.offsets.clear();
  // Neighbours kSpacing apart: a polygon's side, a V's spacing.
  s.task.radius_m = task_radius(map.robots);
  s.task.spacing_m = kSpacing;
  s.goal_x_m = map.goal_x_m;
  s.time_limit_s = time_limit_s;
  s.faults = {};
  const std::string yaml = to_yaml(s);
  load_scenario_text(yaml, name + ".yaml");  // every generated map is a valid scenario
  return yaml;
}

}  // namespace erc::mapgen
