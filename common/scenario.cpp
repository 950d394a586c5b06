// Scenario loading: YAML text -> a located document tree -> overrides -> checked Scenario.
//
// yaml-cpp only parses. The document is copied into a small tree whose nodes remember where they
// came from (file and line, or the --set override that made them), so every error can name its
// origin, line and dotted key path in one line.
#include "common/scenario.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <initializer_list>
#include <map>
#include <numbers>
#include <string_view>
#include <system_error>
#include <tuple>

#include "common/formation.h"

namespace erc {
namespace {

constexpr int kMaxRobotCount = 10000;

// ---------------------------------------------------------------------------------------------
// Text helpers

std::string format_double(double v) {
  char buf[64];
  const auto res = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, res.ptr);
}

std::string escape(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    const auto u = static_cast<unsigned char>(c);
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (c == '\n') {
      out += "\\n";
    } else if (c == '\t') {
      out += "\\t";
    } else if (c == '\r') {
      out += "\\r";
    } else if (u < 0x20 || u == 0x7f) {
      static constexpr char kHex[] = "0123456789abcdef";
      out += "\\x";
      out += kHex[u >> 4];
      out += kHex[u & 0xf];
    } else {
      out += c;
    }
  }
  return out;
}

std::string quote(std::string_view text) { return "\"" + escape(text) + "\""; }

std::string join(std::initializer_list<std::string_view> words) {
  std::string out;
  for (const std::string_view w : words) {
    if (!out.empty()) out += ", ";
    out += w;
  }
  return out;
}

std::string child_path(const std::string& parent, std::string_view key) {
  return parent.empty() ? std::string(key) : parent + "." + std::string(key);
}

std::string index_path(const std::string& parent, std::size_t i) {
  return parent + "[" + std::to_string(i) + "]";
}

// ---------------------------------------------------------------------------------------------
// Located document tree

struct Loc {
  std::string origin;  // the file (or text origin), or "--set key=value"
  int line = 0;        // 1-based; 0 when the origin has no lines (overrides)
};

[[noreturn]] void fail(const Loc& loc, const std::string& key, const std::string& expected,
                       const std::string& found) {
  std::string where = loc.line > 0 ? loc.origin + ":" + std::to_string(loc.line) : loc.origin;
  std::string message = where + ": " + key + ": expected " + expected + ", found " + found;
  // One line, whatever the inputs held.
  std::replace(message.begin(), message.end(), '\n', ' ');
  std::replace(message.begin(), message.end(), '\r', ' ');
  throw ScenarioError(message);
}

struct Entry;

struct Node {
  enum class Kind { kNull, kScalar, kSequence, kMap };
  Kind kind = Kind::kNull;
  std::string text;            // kScalar
  bool plain = true;           // kScalar: neither quoted nor tagged
  std::vector<Node> items;     // kSequence
  std::vector<Entry> entries;  // kMap, in document order (duplicates kept, reported later)
  Loc loc;
};

struct Entry {
  std::string key;
  Loc key_loc;
  Node value;
};

// Compact flow rendering for messages, cut short past `limit` characters.
void render(const Node& n, std::string& out, std::size_t limit) {
  if (out.size() > limit) return;
  switch (n.kind) {
    case Node::Kind::kNull:
      out += "null";
      break;
    case Node::Kind::kScalar:
      out += n.plain ? escape(n.text) : quote(n.text);
      break;
    case Node::Kind::kSequence:
      out += '[';
      for (std::size_t i = 0; i < n.items.size() && out.size() <= limit; ++i) {
        if (i > 0) out += ", ";
        render(n.items[i], out, limit);
      }
      out += ']';
      break;
    case Node::Kind::kMap:
      out += '{';
      for (std::size_t i = 0; i < n.entries.size() && out.size() <= limit; ++i) {
        if (i > 0) out += ", ";
        out += escape(n.entries[i].key);
        out += ": ";
        render(n.entries[i].value, out, limit);
      }
      out += '}';
      break;
  }
}

std::string render(const Node& n) {
  constexpr std::size_t kLimit = 60;
  std::string out;
  render(n, out, kLimit);
  if (out.size() > kLimit) out = out.substr(0, kLimit - 3) + "...";
  return out;
}

// What a node is, for "found ...": "abc" for a scalar, "a sequence [1, 2]", "a mapping {...}".
std::string describe(const Node& n) {
  switch (n.kind) {
    case Node::Kind::kNull:
      return "null";
    case Node::Kind::kScalar:
      return quote(n.text);
    case Node::Kind::kSequence:
      return n.items.empty() ? "an empty sequence" : "a sequence " + render(n);
    case Node::Kind::kMap:
      return n.entries.empty() ? "an empty mapping" : "a mapping " + render(n);
  }
  return "?";
}

// Copies a yaml-cpp node. With `lines` false every node gets line 0 (override values).
Node convert(const YAML::Node& y, const std::string& origin, bool lines, int fallback_line,
             const std::string& path) {
  Node n;
  n.loc.origin = origin;
  if (lines) {
    const YAML::Mark mark = y.Mark();
    n.loc.line = mark.is_null() || mark.line < 0 ? fallback_line : mark.line + 1;
  }
  switch (y.Type()) {
    case YAML::NodeType::Undefined:
    case YAML::NodeType::Null:
      n.kind = Node::Kind::kNull;
      break;
    case YAML::NodeType::Scalar:
      n.kind = Node::Kind::kScalar;
      n.text = y.Scalar();
      n.plain = y.Tag() == "?";
      break;
    case YAML::NodeType::Sequence: {
      n.kind = Node::Kind::kSequence;
      std::size_t i = 0;
      for (const YAML::Node& item : y) {
        n.items.push_back(convert(item, origin, lines, n.loc.line, index_path(path, i)));
        ++i;
      }
      break;
    }
    case YAML::NodeType::Map:
      n.kind = Node::Kind::kMap;
      for (auto it = y.begin(); it != y.end(); ++it) {
        Node key = convert(it->first, origin, lines, n.loc.line, path);
        if (key.kind != Node::Kind::kScalar) {
          fail(key.loc, path.empty() ? "(top level)" : path, "a key name", describe(key));
        }
        Entry e;
        e.key = key.text;
        e.key_loc = key.loc;
        e.value = convert(it->second, origin, lines, key.loc.line, child_path(path, e.key));
        // yaml-cpp marks an empty value at the next token, often on the next line: an empty
        // value belongs to its key's line.
        if (e.value.kind == Node::Kind::kNull && lines) e.value.loc.line = key.loc.line;
        n.entries.push_back(std::move(e));
      }
      break;
  }
  return n;
}

// ---------------------------------------------------------------------------------------------
// Reading values

// A mapping with a fixed set of keys. A key with an empty value is read as an empty mapping, so
// a section whose keys are all commented out means "all defaults".
class MapView {
 public:
  MapView(const Node& node, std::string path, std::initializer_list<std::string_view> allowed)
      : node_(node), path_(std::move(path)) {
    if (node.kind != Node::Kind::kMap && node.kind != Node::Kind::kNull) {
      fail(node.loc, path_.empty() ? "(top level)" : path_, "a mapping of " + join(allowed),
           describe(node));
    }
    for (std::size_t i = 0; i < node.entries.size(); ++i) {
      const Entry& e = node.entries[i];
      if (std::find(allowed.begin(), allowed.end(), e.key) == allowed.end()) {
        fail(e.key_loc, key_path(e.key), "one of " + join(allowed), e.key);
      }
      for (std::size_t j = 0; j < i; ++j) {
        if (node.entries[j].key == e.key) {
          const Loc& first = node.entries[j].key_loc;
          fail(e.key_loc, key_path(e.key), "each key at most once",
               e.key + " again (first " +
                   (first.line > 0 ? "on line " + std::to_string(first.line) : "in " + first.origin) +
                   ")");
        }
      }
    }
  }

  const Entry* entry(std::string_view key) const {
    for (const Entry& e : node_.entries) {
      if (e.key == key) return &e;
    }
    return nullptr;
  }
  const Node* find(std::string_view key) const {
    const Entry* e = entry(key);
    return e ? &e->value : nullptr;
  }
  // The value of a key that must be there; a missing one is reported at the mapping.
  const Node& need(std::string_view key, const std::string& expected) const {
    const Node* n = find(key);
    if (!n) fail(node_.loc, key_path(key), expected, "nothing");
    return *n;
  }
  std::string key_path(std::string_view key) const { return child_path(path_, key); }

 private:
  const Node& node_;
  std::string path_;
};

// Drops one leading '+' (YAML allows it, from_chars does not); "+-1" stays invalid.
std::string_view strip_plus(std::string_view text) {
  if (text.size() > 1 && text.front() == '+' && text[1] != '+' && text[1] != '-') {
    text.remove_prefix(1);
  }
  return text;
}

bool parse_double(std::string_view text, double& out) {
  text = strip_plus(text);
  if (text.empty()) return false;
  const char* last = text.data() + text.size();
  const auto res = std::from_chars(text.data(), last, out, std::chars_format::general);
  return res.ec == std::errc() && res.ptr == last && std::isfinite(out);
}

template <typename Int>
bool parse_integer(std::string_view text, Int& out) {
  text = strip_plus(text);
  if (text.empty()) return false;
  const char* last = text.data() + text.size();
  const auto res = std::from_chars(text.data(), last, out, 10);
  return res.ec == std::errc() && res.ptr == last;
}

double as_number(const Node& n, const std::string& path) {
  double v = 0.0;
  if (n.kind == Node::Kind::kScalar && n.plain && parse_double(n.text, v)) return v;
  fail(n.loc, path, "a number", describe(n));
}

// A number out of range shows as written; anything else as describe() shows it.
std::string found_value(const Node& n) {
  double v = 0.0;
  return n.kind == Node::Kind::kScalar && n.plain && parse_double(n.text, v) ? n.text : describe(n);
}

// Which values a number may take.
struct Range {
  enum class Kind { kAny, kGreater, kAtLeast };
  Kind kind = Kind::kAny;
  double bound = 0.0;

  bool admits(double v) const {
    switch (kind) {
      case Kind::kAny:
        return true;
      case Kind::kGreater:
        return v > bound;
      case Kind::kAtLeast:
        return v >= bound;
    }
    return false;
  }
  std::string expected() const {
    switch (kind) {
      case Kind::kAny:
        return "a number";
      case Kind::kGreater:
        return "a number > " + format_double(bound);
      case Kind::kAtLeast:
        return "a number >= " + format_double(bound);
    }
    return "a number";
  }
};

constexpr Range kAny{};
constexpr Range kPositive{Range::Kind::kGreater, 0.0};
constexpr Range kNonNegative{Range::Kind::kAtLeast, 0.0};

double as_number(const Node& n, const std::string& path, const Range& range) {
  const double v = as_number(n, path);
  if (!range.admits(v)) fail(n.loc, path, range.expected(), n.text);
  return v;
}

void get_number(const MapView& m, std::string_view key, double& out, const Range& range = kAny) {
  if (const Node* n = m.find(key)) out = as_number(*n, m.key_path(key), range);
}

bool as_bool(const Node& n, const std::string& path) {
  if (n.kind == Node::Kind::kScalar && n.plain) {
    if (n.text == "true" || n.text == "True" || n.text == "TRUE") return true;
    if (n.text == "false" || n.text == "False" || n.text == "FALSE") return false;
  }
  fail(n.loc, path, "true or false", describe(n));
}

void get_bool(const MapView& m, std::string_view key, bool& out) {
  if (const Node* n = m.find(key)) out = as_bool(*n, m.key_path(key));
}

std::string as_string(const Node& n, const std::string& path) {
  if (n.kind != Node::Kind::kScalar) fail(n.loc, path, "a string", describe(n));
  return n.text;
}

// One of a fixed set of words; returns its index.
std::size_t as_choice(const Node& n, const std::string& path,
                      std::initializer_list<std::string_view> choices) {
  if (n.kind == Node::Kind::kScalar) {
    std::size_t i = 0;
    for (const std::string_view c : choices) {
      if (n.text == c) return i;
      ++i;
    }
  }
  fail(n.loc, path, "one of " + join(choices), describe(n));
}

int as_int(const Node& n, const std::string& path, int min, int max, const std::string& expected) {
  long long v = 0;
  if (n.kind != Node::Kind::kScalar || !n.plain || !parse_integer(n.text, v)) {
    fail(n.loc, path, expected, found_value(n));
  }
  if (v < min || v > max) fail(n.loc, path, expected, n.text);
  return static_cast<int>(v);
}

std::uint64_t as_uint64(const Node& n, const std::string& path) {
  std::uint64_t v = 0;
  if (n.kind == Node::Kind::kScalar && n.plain && parse_integer(n.text, v)) return v;
  fail(n.loc, path, "a non-negative integer", found_value(n));
}

const std::vector<Node>& as_sequence(const Node& n, const std::string& path,
                                     const std::string& expected) {
  if (n.kind != Node::Kind::kSequence) fail(n.loc, path, expected, describe(n));
  return n.items;
}

// [x, y] or [x, y, z] (z = 0 when left out).
Vec3 as_point3(const Node& n, const std::string& path, const std::string& what = "a point") {
  const std::string expected = what + " [x, y] or [x, y, z]";
  const auto& items = as_sequence(n, path, expected);
  if (items.size() != 2 && items.size() != 3) fail(n.loc, path, expected, describe(n));
  Vec3 p = Vec3::Zero();
  for (std::size_t i = 0; i < items.size(); ++i) p[static_cast<int>(i)] = as_number(items[i], index_path(path, i));
  return p;
}

Vec2 as_point2(const Node& n, const std::string& path) {
  const std::string expected = "a point [x, y]";
  const auto& items = as_sequence(n, path, expected);
  if (items.size() != 2) fail(n.loc, path, expected, describe(n));
  return Vec2(as_number(items[0], index_path(path, 0)), as_number(items[1], index_path(path, 1)));
}

// [min, max] with min < max.
std::pair<double, double> as_interval(const Node& n, const std::string& path) {
  const std::string expected = "[min, max] with min < max";
  const auto& items = as_sequence(n, path, expected);
  if (items.size() != 2) fail(n.loc, path, expected, describe(n));
  const double lo = as_number(items[0], index_path(path, 0));
  const double hi = as_number(items[1], index_path(path, 1));
  if (!(lo < hi)) fail(n.loc, path, expected, render(n));
  return {lo, hi};
}

std::string point_text(const Vec2& p) {
  return "[" + format_double(p.x()) + ", " + format_double(p.y()) + "]";
}

// ---------------------------------------------------------------------------------------------
// Sections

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
  const MapView m(node, path, {"name", "polygon", "z", "box", "cylinder", "sphere"});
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
    const MapView b(*n, m.key_path("box"), {"center", "size"});
    o.center = as_point3(b.need("center", "a point [x, y] or [x, y, z]"), b.key_path("center"));
    const std::string expected = "edge lengths [sx, sy, sz], each > 0";
    const Node& size = b.need("size", expected);
    const auto& items = as_sequence(size, b.key_path("size"), expected);
    if (items.size() != 3) fail(size.loc, b.key_path("size"), expected, describe(size));
    for (std::size_t i = 0; i < 3; ++i) {
      o.size_m[static_cast<int>(i)] = as_number(items[i], index_path(b.key_path("size"), i), kPositive);
    }
  } else if (const Node* n = m.find("cylinder")) {
    o.kind = ObstacleKind::kCylinder;
    const MapView c(*n, m.key_path("cylinder"), {"center", "radius_m", "height_m"});
    o.center = as_point3(c.need("center", "a point [x, y] or [x, y, z]"), c.key_path("center"));
    o.radius_m = as_number(c.need("radius_m", kPositive.expected()), c.key_path("radius_m"), kPositive);
    o.height_m = as_number(c.need("height_m", kPositive.expected()), c.key_path("height_m"), kPositive);
  } else if (const Node* n = m.find("sphere")) {
    o.kind = ObstacleKind::kSphere;
    const MapView s(*n, m.key_path("sphere"), {"center", "radius_m"});
    o.center = as_point3(s.need("center", "a point [x, y] or [x, y, z]"), s.key_path("center"));
    o.radius_m = as_number(s.need("radius_m", kPositive.expected()), s.key_path("radius_m"), kPositive);
  }
  return o;
}

void read_map(const Node& node, MapSpec& map) {
  const MapView m(node, "map", {"arena", "obstacles"});
  if (const Node* n = m.find("arena")) {
    const MapView a(*n, "map.arena", {"x", "y", "walls"});
    if (const Node* x = a.find("x")) std::tie(map.x_min_m, map.x_max_m) = as_interval(*x, "map.arena.x");
    if (const Node* y = a.find("y")) std::tie(map.y_min_m, map.y_max_m) = as_interval(*y, "map.arena.y");
    get_bool(a, "walls", map.arena_walls);
  }
  if (const Node* n = m.find("obstacles"); n && n->kind != Node::Kind::kNull) {
    const auto& items = as_sequence(*n, "map.obstacles", "a list of obstacles");
    for (std::size_t i = 0; i < items.size(); ++i) {
      map.obstacles.push_back(read_obstacle(items[i], index_path("map.obstacles", i)));
    }
  }
}

void read_robots(const Node* node, const Loc& top_loc, Scenario& s) {
  const std::string none_expected = "at least one robot (robots.starts, robots.list or robots.count)";
  if (!node) fail(top_loc, "robots", none_expected, "none");
  const MapView m(*node, "robots", {"radius_m", "count", "starts", "list"});
  get_number(m, "radius_m", s.radius_m, kPositive);

  const Node* starts = m.find("starts");
  const Node* list = m.find("list");
  if (starts && list) fail(m.entry("list")->key_loc, "robots.list", "robots.starts or robots.list", "both");

  if (starts) {
    const auto& items = as_sequence(*starts, "robots.starts", "a list of start points");
    if (items.empty()) fail(starts->loc, "robots.starts", "at least one robot", "an empty sequence");
    for (std::size_t i = 0; i < items.size(); ++i) {
      s.robots.push_back({static_cast<int>(i), as_point3(items[i], index_path("robots.starts", i))});
    }
  } else if (list) {
    const auto& items = as_sequence(*list, "robots.list", "a list of {id, start}");
    if (items.empty()) fail(list->loc, "robots.list", "at least one robot", "an empty sequence");
    std::map<int, std::size_t> seen;  // id -> list index
    for (std::size_t i = 0; i < items.size(); ++i) {
      const std::string path = index_path("robots.list", i);
      const MapView e(items[i], path, {"id", "start"});
      const std::string id_expected = "a robot id from 0 to " + std::to_string(std::numeric_limits<int>::max());
      const Node& id_node = e.need("id", id_expected);
      const int id = as_int(id_node, e.key_path("id"), 0, std::numeric_limits<int>::max(), id_expected);
      if (const auto it = seen.find(id); it != seen.end()) {
        fail(id_node.loc, e.key_path("id"), "a unique robot id",
             std::to_string(id) + " (already used by " + index_path("robots.list", it->second) + ")");
      }
      seen.emplace(id, i);
      const Vec3 start =
          as_point3(e.need("start", "a start point [x, y] or [x, y, z]"), e.key_path("start"));
      s.robots.push_back({id, start});
    }
  }

  if (const Node* count = m.find("count")) {
    const std::string expected = "a robot count from 1 to " + std::to_string(kMaxRobotCount);
    const int n = as_int(*count, "robots.count", 1, kMaxRobotCount, expected);
    if (starts || list) {
      if (n != s.robot_count()) {
        fail(count->loc, "robots.count",
             std::to_string(s.robot_count()) + " (the number of " +
                 (starts ? "robots.starts" : "robots.list entries") + ")",
             count->text);
      }
    } else {
      // A column near the arena's low-x edge, spread evenly over its y range.
      const double x = s.map.x_min_m + 2.0;
      const double h = (s.map.y_max_m - s.map.y_min_m) / n;
      for (int i = 0; i < n; ++i) s.robots.push_back({i, Vec3(x, s.map.y_min_m + (i + 0.5) * h, 0.0)});
    }
  }
  if (s.robots.empty()) fail(node->loc, "robots", none_expected, "none");
}

void read_task(const Node* node, TaskSpec& task) {
  if (!node) return;
  const MapView m(*node, "task", {"shape", "radius_m", "spacing_m", "offsets"});
  if (const Node* n = m.find("shape")) {
    static constexpr std::string_view kShapes[] = {"polygon", "vshape", "line", "offsets"};
    task.shape = std::string(kShapes[as_choice(*n, "task.shape", {"polygon", "vshape", "line", "offsets"})]);
  }
  get_number(m, "radius_m", task.radius_m, kPositive);
  get_number(m, "spacing_m", task.spacing_m, kPositive);
  if (const Node* n = m.find("offsets")) {
    if (task.shape != "offsets") {
      fail(n->loc, "task.offsets", "offsets only with task.shape: offsets", "task.shape: " + task.shape);
    }
    const auto& items = as_sequence(*n, "task.offsets", "a list of offsets [x, y] or [x, y, z]");
    for (std::size_t i = 0; i < items.size(); ++i) {
      task.offsets.push_back(as_point3(items[i], index_path("task.offsets", i), "an offset"));
    }
  }
}

// Fills task.offsets for the robots, or checks the given ones fit.
void resolve_offsets(const Node* task_node, const Loc& top_loc, Scenario& s) {
  const int n = s.robot_count();
  TaskSpec& t = s.task;
  if (t.shape == "polygon") {
    t.offsets = polygon_offsets(n, t.radius_m);
  } else if (t.shape == "vshape") {
    t.offsets = vshape_offsets(n, t.spacing_m);
  } else if (t.shape == "line") {
    t.offsets = line_offsets(n, t.spacing_m);
  } else {
    const std::string expected = std::to_string(n) + " offsets (one per robot)";
    const Node* offsets = nullptr;
    if (task_node) {
      const MapView m(*task_node, "task", {"shape", "radius_m", "spacing_m", "offsets"});
      offsets = m.find("offsets");
      if (!offsets) fail(m.find("shape")->loc, "task.offsets", expected, "none");
    }
    if (!offsets) fail(top_loc, "task.offsets", expected, "none");
    if (static_cast<int>(t.offsets.size()) != n) {
      fail(offsets->loc, "task.offsets", expected, std::to_string(t.offsets.size()) + " offsets");
    }
  }
}

void read_controller(const Node* node, ControllerParams& c) {
  if (!node) return;
  const MapView m(*node, "controller",
                  {"name", "v_ref_mps", "u_ref", "d_ref_m", "lambda", "alert_radius_m", "k_f", "k_t",
                   "k_o", "k_i", "obstacle_term_scale", "inter_agent_term_scale", "random_gain",
                   "apply_kappa", "width_range", "inter_agent_peer_velocity", "brake_aware_alert",
                   "speed_cap", "speed_cap_margin_m", "speed_cap_decel_fraction",
                   "peer_velocity_approach_only", "slot_assignment"});
  if (const Node* n = m.find("name")) {
    static constexpr std::string_view kNames[] = {"erc", "apf", "iapf"};
    c.name = std::string(kNames[as_choice(*n, "controller.name", {"erc", "apf", "iapf"})]);
  }
  get_number(m, "v_ref_mps", c.v_ref_mps, kPositive);
  if (const Node* n = m.find("u_ref")) {
    Vec3 u = as_point3(*n, "controller.u_ref", "a direction");
    const double norm = u.norm();
    if (norm == 0.0) fail(n->loc, "controller.u_ref", "a non-zero direction", render(*n));
    if (u.x() == 0.0 && u.y() == 0.0) {
      fail(n->loc, "controller.u_ref", "a direction with a non-zero x or y component", render(*n));
    }
    // Already unit (to rounding) stays bit-for-bit, so to_yaml output loads back unchanged.
    if (std::abs(norm - 1.0) > 4.0 * std::numeric_limits<double>::epsilon()) u /= norm;
    c.u_ref = u;
  }
  get_number(m, "d_ref_m", c.d_ref_m, kPositive);
  get_number(m, "lambda", c.lambda, Range{Range::Kind::kGreater, 2.0});
  get_number(m, "alert_radius_m", c.alert_radius_m, kPositive);
  get_number(m, "k_f", c.k_f, kNonNegative);
  get_number(m, "k_t", c.k_t, kNonNegative);
  get_number(m, "k_o", c.k_o, kNonNegative);
  get_number(m, "k_i", c.k_i, kNonNegative);
  get_number(m, "obstacle_term_scale", c.obstacle_term_scale, kNonNegative);
  get_number(m, "inter_agent_term_scale", c.inter_agent_term_scale, kNonNegative);
  get_number(m, "random_gain", c.random_gain, kNonNegative);
  get_bool(m, "apply_kappa", c.apply_kappa);
  if (const Node* n = m.find("width_range")) {
    c.width_range = as_choice(*n, "controller.width_range", {"sensing", "unlimited"}) == 0
                        ? WidthRange::kSensing
                        : WidthRange::kUnlimited;
  }
  get_bool(m, "inter_agent_peer_velocity", c.inter_agent_peer_velocity);
  get_bool(m, "brake_aware_alert", c.brake_aware_alert);
  get_bool(m, "speed_cap", c.speed_cap);
  get_number(m, "speed_cap_margin_m", c.speed_cap_margin_m, kNonNegative);
  get_number(m, "speed_cap_decel_fraction", c.speed_cap_decel_fraction, kPositive);
  if (const Node* n = m.find("speed_cap_decel_fraction"); n && c.speed_cap_decel_fraction > 1.0) {
    fail(n->loc, m.key_path("speed_cap_decel_fraction"), "a number in (0, 1]", n->text);
  }
  get_bool(m, "peer_velocity_approach_only", c.peer_velocity_approach_only);
  get_bool(m, "slot_assignment", c.slot_assignment);
}

void read_run(const Node* node, RunSpec& r) {
  if (!node) return;
  const MapView m(*node, "run",
                  {"clock", "update", "time_scale", "agent_timeout_s", "startup_timeout_s", "start_delay_s",
                   "lockstep_pace"});
  if (const Node* n = m.find("clock")) {
    r.clock = as_choice(*n, "run.clock", {"lockstep", "realtime"}) == 0 ? ClockMode::kLockstep
                                                                        : ClockMode::kRealtime;
  }
  if (const Node* n = m.find("update")) {
    r.update = as_choice(*n, "run.update", {"simultaneous", "sequential"}) == 0
                   ? UpdateOrder::kSimultaneous
                   : UpdateOrder::kSequential;
  }
  get_number(m, "time_scale", r.time_scale, kPositive);
  get_number(m, "agent_timeout_s", r.agent_timeout_s, kPositive);
  get_number(m, "startup_timeout_s", r.startup_timeout_s, kPositive);
  get_number(m, "start_delay_s", r.start_delay_s, kNonNegative);
  get_number(m, "lockstep_pace", r.lockstep_pace, kNonNegative);
}

Scenario build(const Node& root, const std::string& default_name) {
  Scenario s;
  s.name = default_name;
  const MapView top(root, "", {"name", "seed", "robots", "task", "controller", "sensing", "limits",
                               "map", "goal", "time", "run"});
  if (const Node* n = top.find("name")) {
    s.name = as_string(*n, "name");
    if (s.name.empty()) fail(n->loc, "name", "a non-empty name", describe(*n));
  }
  if (const Node* n = top.find("seed")) s.seed = as_uint64(*n, "seed");
  // The map comes first: robots given only by count are placed inside the arena.
  if (const Node* n = top.find("map")) read_map(*n, s.map);
  read_robots(top.find("robots"), root.loc, s);
  read_task(top.find("task"), s.task);
  read_controller(top.find("controller"), s.controller);
  if (const Node* n = top.find("sensing")) {
    const MapView m(*n, "sensing", {"range_m"});
    get_number(m, "range_m", s.sensing_range_m, kPositive);
  }
  if (const Node* n = top.find("limits")) {
    const MapView m(*n, "limits", {"v_max_mps", "u_max_mps2"});
    get_number(m, "v_max_mps", s.v_max_mps, kPositive);
    get_number(m, "u_max_mps2", s.u_max_mps2, kPositive);
  }
  if (const Node* n = top.find("goal")) {
    const MapView m(*n, "goal", {"x"});
    get_number(m, "x", s.goal_x_m);
  }
  if (const Node* n = top.find("time")) {
    const MapView m(*n, "time", {"step_s", "limit_s"});
    get_number(m, "step_s", s.step_s, kPositive);
    get_number(m, "limit_s", s.time_limit_s, kPositive);
  }
  read_run(top.find("run"), s.run);
  resolve_offsets(top.find("task"), root.loc, s);
  return s;
}

// ---------------------------------------------------------------------------------------------
// Overrides

struct PathPart {
  std::string key;
  std::vector<std::size_t> indices;  // "starts[0]" -> key starts, indices {0}
};

bool key_char(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
         c == '-';
}

bool parse_key_path(std::string_view text, std::vector<PathPart>& parts) {
  std::size_t i = 0;
  while (true) {
    PathPart part;
    while (i < text.size() && key_char(text[i])) part.key += text[i++];
    if (part.key.empty()) return false;
    while (i < text.size() && text[i] == '[') {
      const std::size_t close = text.find(']', i);
      if (close == std::string_view::npos) return false;
      std::size_t index = 0;
      const std::string_view digits = text.substr(i + 1, close - i - 1);
      if (digits.empty() || digits.front() == '+' || !parse_integer(digits, index)) return false;
      part.indices.push_back(index);
      i = close + 1;
    }
    parts.push_back(std::move(part));
    if (i == text.size()) return true;
    if (text[i] != '.') return false;
    ++i;
  }
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

void apply_override(Node& root, const std::string& text) {
  const Loc loc{"--set " + text, 0};
  const std::size_t eq = text.find('=');
  if (eq == std::string::npos) fail(loc, text, "key=value", "no \"=\"");
  const std::string key(trim(std::string_view(text).substr(0, eq)));
  const std::string value = text.substr(eq + 1);
  std::vector<PathPart> parts;
  if (!parse_key_path(key, parts)) {
    fail(loc, key.empty() ? "(key)" : key, "a key path such as controller.lambda or map.obstacles[0].z",
         quote(key));
  }

  YAML::Node parsed;
  try {
    parsed = YAML::Load(value);
  } catch (const YAML::Exception& e) {
    fail(loc, key, "a YAML value", "a syntax error (" + e.msg + ")");
  }
  Node replacement = convert(parsed, loc.origin, false, 0, key);

  Node* cur = &root;
  std::string path;
  for (const PathPart& part : parts) {
    if (cur->kind == Node::Kind::kNull) {
      cur->kind = Node::Kind::kMap;
      cur->loc = loc;
    }
    if (cur->kind != Node::Kind::kMap) {
      fail(loc, path.empty() ? "(top level)" : path, "a mapping", describe(*cur));
    }
    path = child_path(path, part.key);
    Node* next = nullptr;
    for (Entry& e : cur->entries) {
      if (e.key == part.key) {
        next = &e.value;
        break;
      }
    }
    if (!next) {
      Entry e;
      e.key = part.key;
      e.key_loc = loc;
      e.value.loc = loc;
      cur->entries.push_back(std::move(e));
      next = &cur->entries.back().value;
    }
    cur = next;
    for (const std::size_t index : part.indices) {
      if (cur->kind != Node::Kind::kSequence) fail(loc, path, "a sequence", describe(*cur));
      if (index >= cur->items.size()) {
        fail(loc, index_path(path, index),
             "an index below " + std::to_string(cur->items.size()), std::to_string(index));
      }
      path = index_path(path, index);
      cur = &cur->items[index];
    }
  }
  *cur = std::move(replacement);
}

std::string default_name(const std::string& origin) {
  const std::filesystem::path p(origin);
  const std::string ext = p.extension().string();
  std::string name = (ext == ".yaml" || ext == ".yml") ? p.stem().string() : p.filename().string();
  return name.empty() ? "scenario" : name;
}

// ---------------------------------------------------------------------------------------------
// Writing

std::string yaml_point(const Vec3& p) {
  return "[" + format_double(p.x()) + ", " + format_double(p.y()) + ", " + format_double(p.z()) + "]";
}

const char* yaml_bool(bool b) { return b ? "true" : "false"; }

}  // namespace

int Scenario::index_of(int id) const {
  for (std::size_t i = 0; i < robots.size(); ++i) {
    if (robots[i].id == id) return static_cast<int>(i);
  }
  return -1;
}

int Scenario::steps_limit() const { return static_cast<int>(std::lround(time_limit_s / step_s)); }

Scenario load_scenario_text(const std::string& yaml_text, const std::string& origin,
                            const Overrides& overrides) {
  std::vector<YAML::Node> docs;
  try {
    docs = YAML::LoadAll(yaml_text);
  } catch (const YAML::Exception& e) {
    Loc loc{origin, e.mark.is_null() || e.mark.line < 0 ? 0 : e.mark.line + 1};
    fail(loc, "yaml", "valid YAML",
         "a syntax error (" + e.msg +
             (e.mark.is_null() ? std::string() : ", column " + std::to_string(e.mark.column + 1)) +
             ")");
  }
  if (docs.size() > 1) {
    const YAML::Mark mark = docs[1].Mark();
    fail(Loc{origin, mark.is_null() ? 0 : mark.line + 1}, "yaml", "one YAML document",
         std::to_string(docs.size()) + " documents");
  }
  Node root;
  if (docs.empty()) {
    root.loc = Loc{origin, 1};
  } else {
    root = convert(docs[0], origin, true, 1, "");
  }
  if (root.kind == Node::Kind::kNull) {
    root.kind = Node::Kind::kMap;
    root.loc.line = std::max(root.loc.line, 1);
  }
  if (root.kind != Node::Kind::kMap) {
    fail(root.loc, "(top level)", "a mapping of name, seed, robots, task, ...", describe(root));
  }
  for (const std::string& o : overrides) apply_override(root, o);
  Scenario s = build(root, default_name(origin));
  s.source_path = origin;
  return s;
}

Scenario load_scenario(const std::string& path, const Overrides& overrides) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) throw ScenarioError(path + ": cannot read: " + std::strerror(errno));
  std::string text;
  char buf[65536];
  while (true) {
    const std::size_t got = std::fread(buf, 1, sizeof buf, f);
    text.append(buf, got);
    if (got < sizeof buf) break;
  }
  const bool bad = std::ferror(f) != 0;
  const int err = errno;
  std::fclose(f);
  if (bad) throw ScenarioError(path + ": cannot read: " + std::strerror(err));
  return load_scenario_text(text, path, overrides);
}

std::string to_yaml(const Scenario& s) {
  std::string y;
  auto line = [&y](const std::string& text) {
    y += text;
    y += '\n';
  };
  const auto num = format_double;

  line("name: " + quote(s.name));
  line("seed: " + std::to_string(s.seed));

  line("robots:");
  line("  radius_m: " + num(s.radius_m));
  bool sequential_ids = true;
  for (std::size_t i = 0; i < s.robots.size(); ++i) {
    sequential_ids = sequential_ids && s.robots[i].id == static_cast<int>(i);
  }
  if (sequential_ids) {
    line(s.robots.empty() ? "  starts: []" : "  starts:");
    for (const RobotSpec& r : s.robots) line("    - " + yaml_point(r.start));
  } else {
    line("  list:");
    for (const RobotSpec& r : s.robots) {
      line("    - {id: " + std::to_string(r.id) + ", start: " + yaml_point(r.start) + "}");
    }
  }

  line("task:");
  line("  shape: " + s.task.shape);
  line("  radius_m: " + num(s.task.radius_m));
  line("  spacing_m: " + num(s.task.spacing_m));
  if (s.task.shape == "offsets") {
    line(s.task.offsets.empty() ? "  offsets: []" : "  offsets:");
    for (const Vec3& o : s.task.offsets) line("    - " + yaml_point(o));
  }

  const ControllerParams& c = s.controller;
  line("controller:");
  line("  name: " + c.name);
  line("  v_ref_mps: " + num(c.v_ref_mps));
  line("  u_ref: " + yaml_point(c.u_ref));
  line("  d_ref_m: " + num(c.d_ref_m));
  line("  lambda: " + num(c.lambda));
  line("  alert_radius_m: " + num(c.alert_radius_m));
  line("  k_f: " + num(c.k_f));
  line("  k_t: " + num(c.k_t));
  line("  k_o: " + num(c.k_o));
  line("  k_i: " + num(c.k_i));
  line("  obstacle_term_scale: " + num(c.obstacle_term_scale));
  line("  inter_agent_term_scale: " + num(c.inter_agent_term_scale));
  line("  random_gain: " + num(c.random_gain));
  line(std::string("  apply_kappa: ") + yaml_bool(c.apply_kappa));
  line(std::string("  width_range: ") + to_string(c.width_range));
  line(std::string("  inter_agent_peer_velocity: ") + yaml_bool(c.inter_agent_peer_velocity));
  line(std::string("  brake_aware_alert: ") + yaml_bool(c.brake_aware_alert));
  line(std::string("  speed_cap: ") + yaml_bool(c.speed_cap));
  line("  speed_cap_margin_m: " + num(c.speed_cap_margin_m));
  line("  speed_cap_decel_fraction: " + num(c.speed_cap_decel_fraction));
  line(std::string("  peer_velocity_approach_only: ") + yaml_bool(c.peer_velocity_approach_only));
  line(std::string("  slot_assignment: ") + yaml_bool(c.slot_assignment));

  line("sensing:");
  line("  range_m: " + num(s.sensing_range_m));
  line("limits:");
  line("  v_max_mps: " + num(s.v_max_mps));
  line("  u_max_mps2: " + num(s.u_max_mps2));

  line("map:");
  line("  arena: {x: [" + num(s.map.x_min_m) + ", " + num(s.map.x_max_m) + "], y: [" +
       num(s.map.y_min_m) + ", " + num(s.map.y_max_m) + "]" + (s.map.arena_walls ? ", walls: true}" : "}"));
  line(s.map.obstacles.empty() ? "  obstacles: []" : "  obstacles:");
  for (const Obstacle& o : s.map.obstacles) {
    std::string item = "    - {name: " + quote(o.name) + ", ";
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
    line(item + "}");
  }

  line("goal:");
  line("  x: " + num(s.goal_x_m));
  line("time:");
  line("  step_s: " + num(s.step_s));
  line("  limit_s: " + num(s.time_limit_s));
  line("run:");
  line(std::string("  clock: ") + to_string(s.run.clock));
  line(std::string("  update: ") + to_string(s.run.update));
  line("  time_scale: " + num(s.run.time_scale));
  line("  agent_timeout_s: " + num(s.run.agent_timeout_s));
  line("  startup_timeout_s: " + num(s.run.startup_timeout_s));
  line("  start_delay_s: " + num(s.run.start_delay_s));
  line("  lockstep_pace: " + num(s.run.lockstep_pace));
  return y;
}

const char* to_string(ClockMode mode) {
  switch (mode) {
    case ClockMode::kLockstep:
      return "lockstep";
    case ClockMode::kRealtime:
      return "realtime";
  }
  return "?";
}

const char* to_string(UpdateOrder order) {
  switch (order) {
    case UpdateOrder::kSimultaneous:
      return "simultaneous";
    case UpdateOrder::kSequential:
      return "sequential";
  }
  return "?";
}

const char* to_string(WidthRange range) {
  switch (range) {
    case WidthRange::kSensing:
      return "sensing";
    case WidthRange::kUnlimited:
      return "unlimited";
  }
  return "?";
}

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
