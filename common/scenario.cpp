// Scenario loading: the description of every key (one table), and from it reading with checks,
// to_yaml, comparison and the key table for the README.
//
// Documents come from the located reader (common/yaml_reader.h): every error names its origin,
// line and dotted key path in one line.
#include "common/scenario.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <map>
#include <numbers>
#include <string_view>
#include <tuple>

#include "common/formation.h"

namespace erc {
namespace {

using yaml::as_bool;
using yaml::as_choice;
using yaml::as_int;
using yaml::as_interval;
using yaml::as_number;
using yaml::as_point2;
using yaml::as_point3;
using yaml::as_sequence;
using yaml::as_string;
using yaml::as_uint64;
using yaml::describe;
using yaml::Entry;
using yaml::fail;
using yaml::format_double;
using yaml::index_path;
using yaml::Loc;
using yaml::MapView;
using yaml::Node;
using yaml::quote;
using yaml::Range;
using yaml::render;
using yaml::kAny;
using yaml::kNonNegative;
using yaml::kPositive;

// Bounds of a scenario's sizes: the in-process runner's memory grows with the square of the
// robot count (1000 robots took 0.6 GB here, 3000 5.5 GB), and every scan looks at every
// obstacle.
constexpr int kMaxRobotCount = 1000;
constexpr std::size_t kMaxObstacles = 10000;
constexpr std::size_t kMaxPolygonPoints = 1000;
constexpr int kMaxSteps = 100000000;  // of a run: well inside an int

std::string point_text(const Vec2& p) {
  return "[" + format_double(p.x()) + ", " + format_double(p.y()) + "]";
}

std::string yaml_point(const Vec3& p) {
  return "[" + format_double(p.x()) + ", " + format_double(p.y()) + ", " + format_double(p.z()) + "]";
}

const char* yaml_bool(bool b) { return b ? "true" : "false"; }

// ---------------------------------------------------------------------------------------------
// Obstacles and robot lists: records inside lists, with their own keys

// The keys of a record inside a list item, described once: the reader allows exactly these and
// the key table lists them.
struct ItemKey {
  std::string_view key, type, bounds, doc;
};

std::vector<std::string_view> key_names(const std::vector<ItemKey>& keys) {
  std::vector<std::string_view> out;
  for (const ItemKey& k : keys) out.push_back(k.key);
  return out;
}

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
const std::vector<ItemKey> kRobotListKeys = {
    {"id", "integer", ">= 0", "the robot's id, unique"},
    {"start", "[x, y] or [x, y, z]", "", "its start position"},
};

// The faults section's lists (common/fault_model.h has what each value does).
const std::vector<ItemKey> kLinkFaultKeys = {
    {"from", "\"*\", an id, world or a list", "", "the senders the rule applies to (default \"*\")"},
    {"to", "\"*\", an id, world or a list", "", "the receivers the rule applies to (default \"*\")"},
    {"loss", "number", "[0, 1]", "long-run fraction of messages lost"},
    {"burst_len", "number", "1, or 1 / (1 - loss) to 1000000000", "mean losses in a row; above 1: Gilbert-Elliott bursts"},
    {"delay_ms", "number", "[0, 10000000]", "added to every message that arrives (simulated ms)"},
    {"jitter_ms", "number", "[0, 10000000]", "the delay is uniform in delay_ms +- jitter_ms: messages may overtake"},
    {"duplicate", "number", "[0, 1]", "probability that a message arrives twice"},
    {"bandwidth_kbps", "number", "[0, 1000000000]", "link capacity, messages queue behind each other; 0: unlimited"},
    {"at_s", "number", ">= 0", "simulated time the rule starts (default 0)"},
    {"until_s", "number or null", "> at_s", "when it ends; null (default): at the end of the run"},
};
const std::vector<ItemKey> kPartitionKeys = {
    {"groups", "[[ids], ...]", ">= 2 groups, disjoint", "no message passes between groups; ids or world"},
    {"at_s", "number", ">= 0", "simulated time the partition starts (default 0)"},
    {"until_s", "number or null", "> at_s", "when it heals; null (default): never"},
};
const std::vector<ItemKey> kProcessFaultKeys = {
    {"robot", "an id or world", "", "whose process: a robot's agent, or the world (kill only)"},
    {"action", "kill | pause | restart", "", "SIGKILL; SIGSTOP for for_s; SIGKILL and a new agent for_s later"},
    {"at_s", "number", ">= 0", "simulated time of the fault"},
    {"for_s", "number", "(0, 10000000] for pause, restart", "pause: stopped this long; restart: dead this long"},
};
const std::vector<ItemKey> kHostFaultKeys = {
    {"host", "text", "a host of the hosts file", "the host cut off (a network-namespace host of erc-launch --hosts)"},
    {"loss", "number", "[0.001, 1]", "share of its packets to and from the other hosts dropped; 1 (default): all"},
    {"at_s", "number", ">= 0", "simulated time the cut-off starts (default 0)"},
    {"until_s", "number or null", "> at_s", "when it heals; null (default): at the end of the run"},
};

std::string robot_ids_text(const Scenario& s) { return yaml::join(s.robot_ids()); }

// A robot id of the scenario, or world.
int read_endpoint(const Node& n, const std::string& path, const Scenario& s) {
  const std::string expected = "a robot id of the scenario (" + robot_ids_text(s) + ") or world";
  if (n.kind == Node::Kind::kScalar && n.text == "world") return faults::kWorld;
  const int id = static_cast<int>(as_int(n, path, 0, std::numeric_limits<int>::max(), expected));
  if (s.index_of(id) < 0) fail(n.loc, path, expected, n.text);
  return id;
}

std::string endpoint_text(int endpoint) {
  return endpoint == faults::kWorld ? std::string("world") : std::to_string(endpoint);
}

std::string id_list_text(const std::vector<int>& ids) {
  std::string out = "[";
  for (std::size_t i = 0; i < ids.size(); ++i) out += (i ? ", " : "") + endpoint_text(ids[i]);
  return out + "]";
}

// "*" (every endpoint), one endpoint, or a list of them.
faults::EndpointSet read_endpoints(const Node& n, const std::string& path, const Scenario& s) {
  if (n.kind == Node::Kind::kScalar && n.text == "*") return faults::EndpointSet::any();
  if (n.kind != Node::Kind::kSequence) return faults::EndpointSet::of({read_endpoint(n, path, s)});
  std::vector<int> ids;
  for (std::size_t i = 0; i < n.items.size(); ++i) ids.push_back(read_endpoint(n.items[i], index_path(path, i), s));
  if (ids.empty()) fail(n.loc, path, "\"*\", an endpoint or a non-empty list of them", describe(n));
  return faults::EndpointSet::of(std::move(ids));
}

std::string endpoints_text(const faults::EndpointSet& set) { return set.all ? "\"*\"" : id_list_text(set.ids); }

// at_s and until_s of a list item.
faults::TimeWindow read_window(const MapView& m) {
  faults::TimeWindow w;
  if (const Node* n = m.find("at_s")) w.at_s = as_number(*n, m.key_path("at_s"), kNonNegative);
  if (const Node* n = m.find("until_s"); n && n->kind != Node::Kind::kNull) {
    w.until_s = as_number(*n, m.key_path("until_s"), yaml::greater(w.at_s));
  }
  return w;
}

std::string window_text(const faults::TimeWindow& w) {
  return "at_s: " + format_double(w.at_s) +
         ", until_s: " + (std::isinf(w.until_s) ? std::string("null") : format_double(w.until_s));
}

void read_link_faults(const Node& n, const std::string& path, Scenario& s) {
  if (n.kind == Node::Kind::kNull) return;
  const auto& items = as_sequence(n, path, "a list of link rules");
  for (std::size_t i = 0; i < items.size(); ++i) {
    const MapView m(items[i], index_path(path, i), key_names(kLinkFaultKeys));
    faults::LinkRule r;
    if (const Node* v = m.find("from")) r.from = read_endpoints(*v, m.key_path("from"), s);
    if (const Node* v = m.find("to")) r.to = read_endpoints(*v, m.key_path("to"), s);
    const auto number_of = [&m](std::string_view key, double& out, const Range& range) {
      if (const Node* v = m.find(key)) out = as_number(*v, m.key_path(key), range);
    };
    number_of("loss", r.loss, yaml::within(0.0, 1.0));
    number_of("delay_ms", r.delay_ms, yaml::within(0.0, 1e7));
    number_of("jitter_ms", r.jitter_ms, yaml::within(0.0, 1e7));
    number_of("duplicate", r.duplicate, yaml::within(0.0, 1.0));
    number_of("bandwidth_kbps", r.bandwidth_kbps, yaml::within(0.0, 1e9));
    number_of("burst_len", r.burst_len, yaml::within(1.0, 1e9));
    if (r.burst_len > 1.0 && r.loss < 1.0 && r.burst_len < 1.0 / (1.0 - r.loss)) {
      // The bad state alone already loses more than `loss` in the long run.
      const Node& v = *m.find("burst_len");
      fail(v.loc, m.key_path("burst_len"), "1 or at least 1 / (1 - loss) = " + format_double(1.0 / (1.0 - r.loss)),
           v.text);
    }
    r.window = read_window(m);
    s.faults.network.links.push_back(r);
  }
}

std::string link_fault_text(const faults::LinkRule& r) {
  return "{from: " + endpoints_text(r.from) + ", to: " + endpoints_text(r.to) + ", loss: " + format_double(r.loss) +
         ", burst_len: " + format_double(r.burst_len) + ", delay_ms: " + format_double(r.delay_ms) +
         ", jitter_ms: " + format_double(r.jitter_ms) + ", duplicate: " + format_double(r.duplicate) +
         ", bandwidth_kbps: " + format_double(r.bandwidth_kbps) + ", " + window_text(r.window) + "}";
}

void read_partitions(const Node& n, const std::string& path, Scenario& s) {
  if (n.kind == Node::Kind::kNull) return;
  const auto& items = as_sequence(n, path, "a list of partitions");
  for (std::size_t i = 0; i < items.size(); ++i) {
    const MapView m(items[i], index_path(path, i), key_names(kPartitionKeys));
    faults::Partition p;
    const std::string gpath = m.key_path("groups");
    const std::string expected = "at least 2 groups of endpoints [[ids], ...]";
    const Node& groups = m.need("groups", expected);
    const auto& group_items = as_sequence(groups, gpath, expected);
    if (group_items.size() < 2) fail(groups.loc, gpath, expected, describe(groups));
    std::map<int, std::size_t> seen;  // endpoint -> group index
    for (std::size_t g = 0; g < group_items.size(); ++g) {
      const std::string path_g = index_path(gpath, g);
      const auto& members = as_sequence(group_items[g], path_g, "a non-empty list of endpoints");
      if (members.empty()) fail(group_items[g].loc, path_g, "a non-empty list of endpoints", "an empty sequence");
      std::vector<int> group;
      for (std::size_t k = 0; k < members.size(); ++k) {
        const int e = read_endpoint(members[k], index_path(path_g, k), s);
        if (const auto it = seen.find(e); it != seen.end()) {
          fail(members[k].loc, index_path(path_g, k), "each endpoint in one group",
               endpoint_text(e) + " (already in " + index_path(gpath, it->second) + ")");
        }
        seen.emplace(e, g);
        group.push_back(e);
      }
      p.groups.push_back(std::move(group));
    }
    p.window = read_window(m);
    s.faults.network.partitions.push_back(std::move(p));
  }
}

std::string partition_text(const faults::Partition& p) {
  std::string groups = "[";
  for (std::size_t g = 0; g < p.groups.size(); ++g) groups += (g ? ", " : "") + id_list_text(p.groups[g]);
  return "{groups: " + groups + "], " + window_text(p.window) + "}";
}

void read_process_faults(const Node& n, const std::string& path, Scenario& s) {
  if (n.kind == Node::Kind::kNull) return;
  const auto& items = as_sequence(n, path, "a list of process faults");
  const std::vector<ProcessAction> actions = {ProcessAction::kKill, ProcessAction::kPause, ProcessAction::kRestart};
  std::vector<std::string_view> names;
  for (const ProcessAction a : actions) names.push_back(to_string(a));
  for (std::size_t i = 0; i < items.size(); ++i) {
    const MapView m(items[i], index_path(path, i), key_names(kProcessFaultKeys));
    ProcessFault f;
    f.target = read_endpoint(m.need("robot", "a robot id of the scenario or world"), m.key_path("robot"), s);
    const Node& action = m.need("action", "one of kill, pause, restart");
    f.action = actions[as_choice(action, m.key_path("action"), names)];
    f.at_s = as_number(m.need("at_s", kNonNegative.expected()), m.key_path("at_s"), kNonNegative);
    const bool timed = f.action != ProcessAction::kKill;
    if (const Node* v = m.find("for_s")) {
      f.for_s = as_number(*v, m.key_path("for_s"), timed ? yaml::kDuration : yaml::within(0.0, 1e7));
    } else if (timed) {
      fail(items[i].loc, m.key_path("for_s"), std::string("how long, for ") + to_string(f.action), "none");
    }
    if (f.target == faults::kWorld && f.action != ProcessAction::kKill) {
      fail(action.loc, m.key_path("action"), "kill for the world", action.text);
    }
    s.faults.processes.push_back(f);
  }
}

void read_host_faults(const Node& n, const std::string& path, Scenario& s) {
  if (n.kind == Node::Kind::kNull) return;
  const auto& items = as_sequence(n, path, "a list of host faults");
  for (std::size_t i = 0; i < items.size(); ++i) {
    const MapView m(items[i], index_path(path, i), key_names(kHostFaultKeys));
    HostFault f;
    const Node& host = m.need("host", "a host's name");
    if (host.kind != Node::Kind::kScalar || host.text.empty()) fail(host.loc, m.key_path("host"), "a host's name", host.text);
    f.host = host.text;
    if (const Node* v = m.find("loss")) f.loss = as_number(*v, m.key_path("loss"), yaml::within(0.001, 1.0));
    f.window = read_window(m);
    s.faults.hosts.push_back(std::move(f));
  }
}

std::string host_fault_text(const HostFault& f) {
  return "{host: " + f.host + ", loss: " + format_double(f.loss) + ", " + window_text(f.window) + "}";
}

std::string process_fault_text(const ProcessFault& f) {
  return "{robot: " + endpoint_text(f.target) + ", action: " + to_string(f.action) + ", at_s: " + format_double(f.at_s) +
         ", for_s: " + format_double(f.for_s) + "}";
}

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

// robots.count, starts and list together (robots.radius_m is read before, as a plain key).
void read_robots(const MapView* section, const Loc& top_loc, Scenario& s) {
  const std::string none_expected = "at least one robot (robots.starts, robots.list or robots.count)";
  if (!section) fail(top_loc, "robots", none_expected, "none");
  const MapView& m = *section;

  const Node* starts = m.find("starts");
  const Node* list = m.find("list");
  if (starts && list) fail(m.entry("list")->key_loc, "robots.list", "robots.starts or robots.list", "both");

  if (starts) {
    const auto& items = as_sequence(*starts, "robots.starts", "a list of start points");
    if (items.empty()) fail(starts->loc, "robots.starts", "at least one robot", "an empty sequence");
    if (items.size() > kMaxRobotCount) {
      fail(starts->loc, "robots.starts", "at most " + std::to_string(kMaxRobotCount) + " robots", std::to_string(items.size()));
    }
    for (std::size_t i = 0; i < items.size(); ++i) {
      s.robots.push_back({static_cast<int>(i), as_point3(items[i], index_path("robots.starts", i))});
    }
  } else if (list) {
    const auto& items = as_sequence(*list, "robots.list", "a list of {id, start}");
    if (items.empty()) fail(list->loc, "robots.list", "at least one robot", "an empty sequence");
    if (items.size() > kMaxRobotCount) {
      fail(list->loc, "robots.list", "at most " + std::to_string(kMaxRobotCount) + " robots", std::to_string(items.size()));
    }
    std::map<int, std::size_t> seen;  // id -> list index
    for (std::size_t i = 0; i < items.size(); ++i) {
      const std::string path = index_path("robots.list", i);
      const MapView e(items[i], path, key_names(kRobotListKeys));
      const std::string id_expected = "a robot id from 0 to " + std::to_string(std::numeric_limits<int>::max());
      const Node& id_node = e.need("id", id_expected);
      const int id = static_cast<int>(as_int(id_node, e.key_path("id"), 0, std::numeric_limits<int>::max(), id_expected));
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
    const int n = static_cast<int>(as_int(*count, "robots.count", 1, kMaxRobotCount, expected));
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
  if (s.robots.empty()) fail(m.node().loc, "robots", none_expected, "none");
}

// Fills task.offsets for the robots, or checks the given ones fit.
void resolve_offsets(const MapView* task, const Loc& top_loc, Scenario& s) {
  const int n = s.robot_count();
  TaskSpec& t = s.task;
  switch (t.shape) {
    case TaskShape::kPolygon:
      t.offsets = polygon_offsets(n, t.radius_m);
      return;
    case TaskShape::kVshape:
      t.offsets = vshape_offsets(n, t.spacing_m);
      return;
    case TaskShape::kLine:
      t.offsets = line_offsets(n, t.spacing_m);
      return;
    case TaskShape::kOffsets:
      break;
  }
  const std::string expected = std::to_string(n) + " offsets (one per robot)";
  const Node* offsets = nullptr;
  if (task) {
    offsets = task->find("offsets");
    if (!offsets) fail(task->find("shape")->loc, "task.offsets", expected, "none");
  }
  if (!offsets) fail(top_loc, "task.offsets", expected, "none");
  if (static_cast<int>(t.offsets.size()) != n) {
    fail(offsets->loc, "task.offsets", expected, std::to_string(t.offsets.size()) + " offsets");
  }
}

// ---------------------------------------------------------------------------------------------
// The description: one entry per key

// A member reached from the scenario, for reading and (through get) writing.
template <class T>
using Ref = std::function<T&(Scenario&)>;

template <class T>
Ref<T> at(T Scenario::*member) {
  return [member](Scenario& s) -> T& { return s.*member; };
}
template <class S, class T>
Ref<T> at(S Scenario::*section, T S::*member) {
  return [section, member](Scenario& s) -> T& { return (s.*section).*member; };
}
// Writers only look: the reference is never written through.
template <class T>
const T& get(const Ref<T>& ref, const Scenario& s) {
  return ref(const_cast<Scenario&>(s));
}

using ReadFn = std::function<void(const Node&, const std::string& path, Scenario&)>;
using WriteFn = std::function<std::string(const Scenario&)>;

// One key of the file. A key with `keys` is a section of further keys.
struct Key {
  std::string key;
  std::string type, bounds, doc;
  bool has_default = true;  // false: the key table shows none (required, or derived)
  // Reads the value at `path`. Empty: the section's `finish` reads it with its neighbours.
  ReadFn read;
  // The value as to_yaml writes it: its first line follows "key: ", further lines (a block
  // list) go below the key, indented. Two scenarios are equal when every key writes alike.
  WriteFn write;
  // Left out of to_yaml (still compared).
  std::function<bool(const Scenario&)> omit;
  // A section:
  std::vector<Key> keys;
  bool flow = false;  // written on one line, {a: 1, b: 2}
  // After the section's keys: the section (nullptr when absent) and the enclosing mapping's
  // location, for checks that involve several keys.
  std::function<void(const MapView*, const Loc&, Scenario&)> finish;
  bool early = false;  // top level: read before the other sections
  // List items' own keys, for the key table: path suffix ("[]", "[].box") and keys.
  std::vector<std::pair<std::string, const std::vector<ItemKey>*>> items;
};

Key value(std::string key, std::string type, std::string bounds, ReadFn read, WriteFn write, std::string doc) {
  Key k;
  k.key = std::move(key);
  k.type = std::move(type);
  k.bounds = std::move(bounds);
  k.read = std::move(read);
  k.write = std::move(write);
  k.doc = std::move(doc);
  return k;
}

Key number(std::string key, Ref<double> ref, Range range, std::string doc) {
  return value(std::move(key), "number", range.text(),
               [ref, range](const Node& n, const std::string& path, Scenario& s) { ref(s) = as_number(n, path, range); },
               [ref](const Scenario& s) { return format_double(get(ref, s)); }, std::move(doc));
}

Key flag(std::string key, Ref<bool> ref, std::string doc) {
  return value(std::move(key), "true | false", "",
               [ref](const Node& n, const std::string& path, Scenario& s) { ref(s) = as_bool(n, path); },
               [ref](const Scenario& s) { return std::string(yaml_bool(get(ref, s))); }, std::move(doc));
}

// One of the enum's values, by the names to_string gives them.
template <class E>
Key choice(std::string key, Ref<E> ref, std::vector<E> values, std::string doc) {
  std::vector<std::string_view> names;
  std::string type;
  for (const E v : values) {
    names.push_back(to_string(v));
    type += (type.empty() ? "" : " | ") + std::string(to_string(v));
  }
  return value(
      std::move(key), type, "",
      [ref, values, names](const Node& n, const std::string& path, Scenario& s) {
        ref(s) = values[as_choice(n, path, names)];
      },
      [ref](const Scenario& s) { return std::string(to_string(get(ref, s))); }, std::move(doc));
}

Key section(std::string key, std::vector<Key> keys) {
  Key k;
  k.key = std::move(key);
  k.keys = std::move(keys);
  return k;
}

std::vector<std::string_view> key_names(const std::vector<Key>& keys) {
  std::vector<std::string_view> out;
  for (const Key& k : keys) out.push_back(k.key);
  return out;
}

// A block list: one "- item" line per element, "[]" when empty.
template <class T, class F>
std::string block_list(const std::vector<T>& items, F item_text) {
  if (items.empty()) return "[]";
  std::string out;
  for (const T& item : items) out += "\n- " + item_text(item);
  return out;
}

bool sequential_ids(const Scenario& s) {
  for (std::size_t i = 0; i < s.robots.size(); ++i) {
    if (s.robots[i].id != static_cast<int>(i)) return false;
  }
  return true;
}

Key controller_name_key() {
  std::string type;
  for (const BuiltinController& c : kBuiltinControllers) type += std::string(c.name) + " | ";
  return value(
      "name", type + "external:NAME", "",
      [](const Node& n, const std::string& path, Scenario& s) {
        const std::optional<ControllerName> name =
            n.kind == Node::Kind::kScalar ? ControllerName::parse(n.text) : std::nullopt;
        if (name) {
          s.controller.name = *name;
        } else if (n.kind == Node::Kind::kScalar && n.text.starts_with("external:")) {
          fail(n.loc, path, "external:NAME with NAME of a-z, 0-9, _ and -", describe(n));
        } else {
          fail(n.loc, path, "one of " + builtin_controller_names(), describe(n));
        }
      },
      [](const Scenario& s) { return s.controller.name.text(); },
      "the controller: ERC, the APF or IAPF baseline, or one an agent program registers");
}

Key u_ref_key() {
  return value(
      "u_ref", "[x, y, z]", "non-zero in x or y",
      [](const Node& n, const std::string& path, Scenario& s) {
        Vec3 u = as_point3(n, path, "a direction");
        const double norm = u.norm();
        if (norm == 0.0) fail(n.loc, path, "a non-zero direction", render(n));
        if (u.x() == 0.0 && u.y() == 0.0) {
          fail(n.loc, path, "a direction with a non-zero x or y component", render(n));
        }
        // Already unit (to rounding) stays bit-for-bit, so to_yaml output loads back unchanged.
        if (std::abs(norm - 1.0) > 4.0 * std::numeric_limits<double>::epsilon()) u /= norm;
        s.controller.u_ref = u;
      },
      [](const Scenario& s) { return yaml_point(s.controller.u_ref); },
      "migration direction, made unit on loading; the goal is along x");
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

// run.security: a directory's path, written only when set (a plain run's scenario.yaml stays as
// it was).
Key security_key() {
  Key k = value(
      "security", "path", "a directory",
      [](const Node& n, const std::string& path, Scenario& s) {
        s.run.security = as_string(n, path);
        if (s.run.security.empty()) fail(n.loc, path, "a directory's path", describe(n));
      },
      [](const Scenario& s) { return quote(s.run.security); },
      "a secure swarm's directory (deploy/security/make-certs.sh): authenticated, access-controlled, encrypted; "
      "default: none, a plain swarm");
  k.has_default = false;
  k.omit = [](const Scenario& s) { return s.run.security.empty(); };
  return k;
}

// The run section, checked against time.step_s (read before it): a realtime command arrives once
// a step, so a watchdog timeout of a step or less would brake every robot between two commands.
Key run_section(std::vector<Key> keys) {
  Key k = section("run", std::move(keys));
  k.finish = [](const MapView* m, const Loc& top, Scenario& s) {
    if (s.run.command_timeout_s > s.step_s) return;
    const std::string expected = "a number > time.step_s (" + format_double(s.step_s) + ")";
    const Node* given = m ? m->find("command_timeout_s") : nullptr;
    if (given) fail(given->loc, "run.command_timeout_s", expected, given->text);
    fail(m ? m->node().loc : top, "run.command_timeout_s", expected, "the default " + format_double(s.run.command_timeout_s));
  };
  return k;
}

const std::vector<Key>& description() {
  static const std::vector<Key> keys = [] {
    const auto c = [](auto member) { return at(&Scenario::controller, member); };
    const auto run = [](auto member) { return at(&Scenario::run, member); };
    const auto task = [](auto member) { return at(&Scenario::task, member); };
    const auto map = [](auto member) { return at(&Scenario::map, member); };

    Key name = value(
        "name", "string", "non-empty",
        [](const Node& n, const std::string& path, Scenario& s) {
          s.name = as_string(n, path);
          if (s.name.empty()) fail(n.loc, path, "a non-empty name", describe(n));
        },
        [](const Scenario& s) { return quote(s.name); }, "the run's name in records and tables; default: the file name");
    name.has_default = false;
    name.early = true;
    Key seed = value(
        "seed", "integer", ">= 0",
        [](const Node& n, const std::string& path, Scenario& s) { s.seed = as_uint64(n, path); },
        [](const Scenario& s) { return std::to_string(s.seed); }, "seeds the baselines' random terms");
    seed.early = true;

    // robots: count, starts and list are read together by read_robots.
    Key count = value("count", "integer", "1 to " + std::to_string(kMaxRobotCount), nullptr,
                      [](const Scenario& s) { return std::to_string(s.robot_count()); },
                      "number of robots; alone: a column near the arena's low-x edge");
    count.omit = [](const Scenario&) { return true; };
    Key starts = value("starts", "[[x, y, z], ...]", "", nullptr,
                       [](const Scenario& s) {
                         return block_list(s.robots, [](const RobotSpec& r) { return yaml_point(r.start); });
                       },
                       "start positions of robots 0..n-1 (z = 0 when left out)");
    starts.omit = [](const Scenario& s) { return !sequential_ids(s); };
    Key list = value("list", "[{id, start}, ...]", "unique ids", nullptr,
                     [](const Scenario& s) {
                       return block_list(s.robots, [](const RobotSpec& r) {
                         return "{id: " + std::to_string(r.id) + ", start: " + yaml_point(r.start) + "}";
                       });
                     },
                     "robots with their own ids, instead of starts");
    list.omit = [](const Scenario& s) { return sequential_ids(s); };
    list.items = {{"[]", &kRobotListKeys}};
    for (Key* k : {&count, &starts, &list}) k->has_default = false;
    Key robots = section("robots", {number("radius_m", at(&Scenario::radius_m), yaml::kLength, "r, every robot's radius"),
                                    count, starts, list});
    robots.finish = [](const MapView* m, const Loc& top, Scenario& s) { read_robots(m, top, s); };

    Key offsets = value(
        "offsets", "[[x, y, z], ...]", "one per robot",
        [](const Node& n, const std::string& path, Scenario& s) {
          if (s.task.shape != TaskShape::kOffsets) {
            fail(n.loc, path, "offsets only with task.shape: offsets",
                 std::string("task.shape: ") + to_string(s.task.shape));
          }
          const auto& items = as_sequence(n, path, "a list of offsets [x, y] or [x, y, z]");
          for (std::size_t i = 0; i < items.size(); ++i) {
            s.task.offsets.push_back(as_point3(items[i], index_path(path, i), "an offset"));
          }
        },
        [](const Scenario& s) { return block_list(s.task.offsets, yaml_point); },
        "shape offsets: the formation's offsets delta*_i, in robot order");
    offsets.has_default = false;
    offsets.omit = [](const Scenario& s) { return s.task.shape != TaskShape::kOffsets; };
    Key task_section = section(
        "task", {choice<TaskShape>("shape", task(&TaskSpec::shape),
                                   {TaskShape::kPolygon, TaskShape::kVshape, TaskShape::kLine, TaskShape::kOffsets},
                                   "the task formation"),
                 number("radius_m", task(&TaskSpec::radius_m), yaml::kLength, "polygon: circumradius"),
                 number("spacing_m", task(&TaskSpec::spacing_m), yaml::kLength, "vshape, line: distance between neighbours"),
                 offsets});
    // After the robots: the offsets are resolved for them.
    task_section.finish = [](const MapView* m, const Loc& top, Scenario& s) { resolve_offsets(m, top, s); };

    // Written only when on, so that the recordings of scenarios without it stay as they were.
    Key avoid_sensed = flag("avoid_sensed_robots", c(&ControllerParams::avoid_sensed_robots),
                            "safety: ERC avoids the robot bodies its sensor returns (sensing.detect_robots), "
                            "taking one no peer state explains to approach at up to v_max");
    avoid_sensed.omit = [](const Scenario& s) { return !s.controller.avoid_sensed_robots; };
    Key fit_trigger = flag("fit_trigger", c(&ControllerParams::fit_trigger),
                           "liveness: tailgating also when w_e cannot hold the formation scaled down to the "
                           "smallest kappa that keeps its nearest two robots 2r + speed_cap_margin_m apart");
    fit_trigger.omit = [](const Scenario& s) { return !s.controller.fit_trigger; };
    // The escape's keys are written only when it is on.
    const auto escape_off = [](const Scenario& s) { return !s.controller.stall_escape; };
    Key stall_escape = flag("stall_escape", c(&ControllerParams::stall_escape),
                            "liveness: a robot that stops progressing along u_ref follows the boundary of the "
                            "obstacle in front of it until it is past where it stopped");
    Key stall_window = number("stall_window_s", c(&ControllerParams::stall_window_s), yaml::above_at_most(0.0, 1e4),
                              "stall escape: the window progress is measured over");
    Key stall_progress = number("stall_progress_m", c(&ControllerParams::stall_progress_m),
                                yaml::above_at_most(0.0, 1e4),
                                "stall escape: less progress along u_ref than this in the window is a stall "
                                "(and less motion across it while escaping, a dead end)");
    Key escape_exit = number("escape_exit_m", c(&ControllerParams::escape_exit_m), yaml::above_at_most(0.0, 1e4),
                             "stall escape: ends this far past the furthest point reached before the stall");
    for (Key* k : {&stall_escape, &stall_window, &stall_progress, &escape_exit}) k->omit = escape_off;
    Key comm_range = number("comm_range_m", at(&Scenario::comm_range_m), yaml::within(0.0, 1e4),
                            "the radio: a robot receives the states of the peers within this distance (true positions, "
                            "each step) and its controller uses those whose newest state is within it; 0: every peer");
    comm_range.omit = [](const Scenario& s) { return s.comm_range_m == 0.0; };
    Key comm_margin = number("comm_margin_m", at(&Scenario::comm_margin_m), yaml::within(0.0, 1e4),
                             "with comm_range_m: an agent also subscribes to the states of the peers up to this much "
                             "farther, so that one coming into range is already matched (DDS only; no effect on what "
                             "a robot hears)");
    comm_margin.omit = [](const Scenario& s) { return s.comm_margin_m == Scenario{}.comm_margin_m; };
    Key detect_robots = flag("detect_robots", at(&Scenario::detect_robots),
                             "the sensor also returns the nearest point of every other robot's body within "
                             "range_m, apart from the obstacle points");
    detect_robots.omit = [](const Scenario& s) { return !s.detect_robots; };

    Key controller = section(
        "controller",
        {controller_name_key(),
         number("v_ref_mps", c(&ControllerParams::v_ref_mps), yaml::above_at_most(0.0, 1e3), "migration speed v_ref"),
         u_ref_key(),
         number("d_ref_m", c(&ControllerParams::d_ref_m), yaml::kLength, "tailgating distance to the leader"),
         number("lambda", c(&ControllerParams::lambda), yaml::above_at_most(2.0, 1e4),
                "tailgating when the estimated width w_e <= lambda * r"),
         number("alert_radius_m", c(&ControllerParams::alert_radius_m), yaml::kLength, "r_a: avoidance acts within it"),
         number("k_f", c(&ControllerParams::k_f), yaml::kGain, "formation gain"),
         number("k_t", c(&ControllerParams::k_t), yaml::kGain, "tailgating gain"),
         number("k_o", c(&ControllerParams::k_o), yaml::kGain, "obstacle avoidance gain"),
         number("k_i", c(&ControllerParams::k_i), yaml::kGain, "inter-agent avoidance gain"),
         number("obstacle_term_scale", c(&ControllerParams::obstacle_term_scale), yaml::kGain,
                "the published implementation's factor on v^o"),
         number("inter_agent_term_scale", c(&ControllerParams::inter_agent_term_scale), yaml::kGain,
                "the published implementation's factor on v^i"),
         number("random_gain", c(&ControllerParams::random_gain), yaml::kGain,
                "apf, iapf: random term gain * U[0,1)^2"),
         flag("apply_kappa", c(&ControllerParams::apply_kappa), "paper; false: published implementation (note 1)"),
         choice<WidthRange>("width_range", c(&ControllerParams::width_range),
                            {WidthRange::kSensing, WidthRange::kUnlimited},
                            "width estimate from points in sensing range (paper) or every obstacle (published, note 2)"),
         flag("inter_agent_peer_velocity", c(&ControllerParams::inter_agent_peer_velocity),
              "the paper's \"+ v_j\" in eq. 10; false: published (note 5)"),
         flag("brake_aware_alert", c(&ControllerParams::brake_aware_alert),
              "safety: each threat's alert radius grows with its closing speed"),
         flag("speed_cap", c(&ControllerParams::speed_cap),
              "safety: braking-envelope caps on the velocity toward every obstacle point and peer"),
         number("speed_cap_margin_m", c(&ControllerParams::speed_cap_margin_m), yaml::within(0.0, 1e4),
                "speed cap: kept on top of the contact distance (r, 2r)"),
         number("speed_cap_decel_fraction", c(&ControllerParams::speed_cap_decel_fraction),
                yaml::above_at_most(0.0, 1.0), "speed cap: the deceleration planned with, as a fraction of u_max"),
         flag("peer_velocity_approach_only", c(&ControllerParams::peer_velocity_approach_only),
              "safety: \"+ v_j\" keeps only the part of v_j pointing at the robot"),
         flag("slot_assignment", c(&ControllerParams::slot_assignment),
              "agree at the start on who takes which slot (least squared distance)"),
         flag("remember_peers", c(&ControllerParams::remember_peers),
              "safety: a peer no longer heard stays in view, its possible positions growing; "
              "false: left out after 10 periods"),
         flag("extrapolate_peers", c(&ControllerParams::extrapolate_peers),
              "faults: behaviours use each peer's state moved on by velocity x age"),
         avoid_sensed, fit_trigger, stall_escape, stall_window, stall_progress, escape_exit});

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

    Key network = value("network", "[{from, to, loss, ...}, ...]", "", read_link_faults,
                        [](const Scenario& s) { return block_list(s.faults.network.links, link_fault_text); },
                        "rules for directed links from -> to, each for a time window");
    network.items = {{"[]", &kLinkFaultKeys}};
    Key partitions = value("partitions", "[{groups, at_s, until_s}, ...]", "", read_partitions,
                           [](const Scenario& s) { return block_list(s.faults.network.partitions, partition_text); },
                           "the swarm cut into groups for a time window");
    partitions.items = {{"[]", &kPartitionKeys}};
    Key processes = value("processes", "[{robot, action, at_s, for_s}, ...]", "", read_process_faults,
                          [](const Scenario& s) { return block_list(s.faults.processes, process_fault_text); },
                          "agents killed, paused or restarted, and the world killed");
    processes.items = {{"[]", &kProcessFaultKeys}};
    Key hosts = value("hosts", "[{host, loss, at_s, until_s}, ...]", "", read_host_faults,
                      [](const Scenario& s) { return block_list(s.faults.hosts, host_fault_text); },
                      "hosts of erc-launch --hosts cut off, or lossy, for a time window (realtime runs)");
    hosts.items = {{"[]", &kHostFaultKeys}};
    Key faults_section = section(
        "faults",
        {value(
             "seed", "integer", ">= 0",
             [](const Node& n, const std::string& path, Scenario& s) { s.faults.network.seed = as_uint64(n, path); },
             [](const Scenario& s) { return std::to_string(s.faults.network.seed); },
             "seeds every link's random stream (loss, jitter, duplication)"),
         network, partitions, processes, hosts});
    // A run without faults writes no faults section: its scenario.yaml stays as it was.
    faults_section.omit = [](const Scenario& s) { return s.faults.empty() && s.faults.network.seed == 1; };

    return std::vector<Key>{
        name,
        seed,
        robots,
        task_section,
        controller,
        section("sensing", {number("range_m", at(&Scenario::sensing_range_m), yaml::kLength, "range of every robot's sensor"),
                            detect_robots, comm_range, comm_margin}),
        section("limits", {number("v_max_mps", at(&Scenario::v_max_mps), yaml::above_at_most(0.0, 1e3), "speed limit"),
                           number("u_max_mps2", at(&Scenario::u_max_mps2), yaml::above_at_most(0.0, 1e4), "acceleration limit")}),
        map_section,
        section("goal", {number("x", at(&Scenario::goal_x_m), yaml::kCoordinate, "success: every robot past this x")}),
        section("time", {number("step_s", at(&Scenario::step_s), yaml::above_at_most(0.0, 10.0), "tau, the control period"),
                         number("limit_s", at(&Scenario::time_limit_s), yaml::kDuration, "timeout")}),
        run_section(
                {choice<ClockMode>("clock", run(&RunSpec::clock), {ClockMode::kLockstep, ClockMode::kRealtime},
                                   "lockstep: deterministic steps; realtime: a wall-clock timer"),
                 choice<UpdateOrder>("update", run(&RunSpec::update),
                                     {UpdateOrder::kSimultaneous, UpdateOrder::kSequential},
                                     "sequential: robot i sees robots j < i at step k+1 (published)"),
                 number("time_scale", run(&RunSpec::time_scale), yaml::above_at_most(0.0, 1e6), "realtime: sim seconds per wall second"),
                 number("command_timeout_s", run(&RunSpec::command_timeout_s), yaml::kDuration,
                        "sim seconds: a robot whose newest command is older brakes to rest (its watchdog); above time.step_s"),
                 choice<StaleCommand>("stale_command", run(&RunSpec::stale_command),
                                      {StaleCommand::kHold, StaleCommand::kBrake},
                                      "a command older than the step's own, until command_timeout_s: hold it, or brake at u_max once it is two steps old"),
                 number("agent_timeout_s", run(&RunSpec::agent_timeout_s), yaml::kDuration,
                        "wall seconds without a command: the robot is lost (braked, an obstacle); all lost: agent_lost"),
                 number("startup_timeout_s", run(&RunSpec::startup_timeout_s), yaml::kDuration,
                        "all agents must join within this"),
                 number("start_delay_s", run(&RunSpec::start_delay_s), yaml::within(0.0, 1e7),
                        "lockstep: wall seconds before the start, for monitors to attach"),
                 number("lockstep_pace", run(&RunSpec::lockstep_pace), yaml::within(0.0, 1e9),
                        "lockstep: at most this many sim seconds per wall second; 0: unpaced"),
                 security_key()}),
        faults_section,
    };
  }();
  return keys;
}

// ---------------------------------------------------------------------------------------------
// Walking the description

void read_key(const Key& k, const MapView& parent, Scenario& s) {
  const Node* n = parent.find(k.key);
  if (k.keys.empty()) {
    if (n && k.read) k.read(*n, parent.key_path(k.key), s);
    return;
  }
  if (!n) {
    if (k.finish) k.finish(nullptr, parent.node().loc, s);
    return;
  }
  const MapView m(*n, parent.key_path(k.key), key_names(k.keys));
  for (const Key& child : k.keys) read_key(child, m, s);
  if (k.finish) k.finish(&m, parent.node().loc, s);
}

Scenario build(const Node& root, const std::string& default_name) {
  Scenario s;
  s.name = default_name;
  const MapView top(root, "", key_names(description()));
  for (const bool early : {true, false}) {
    for (const Key& k : description()) {
      if (k.early == early) read_key(k, top, s);
    }
  }
  // Steps are counted in an int: a longer run is an error, not a count that wraps.
  if (s.time_limit_s / s.step_s > kMaxSteps) {
    const Node* time = top.find("time");
    fail(time ? time->loc : root.loc, "time.limit_s",
         "at most " + std::to_string(kMaxSteps) + " steps of time.step_s = " + yaml::format_double(s.step_s) + " s",
         [&] {
           char steps[64];
           std::snprintf(steps, sizeof steps, " s (%.3g steps)", s.time_limit_s / s.step_s);
           return yaml::format_double(s.time_limit_s) + steps;
         }());
  }
  return s;
}

std::string value_text(const Key& k, const Scenario& s) {
  if (k.keys.empty()) return k.write(s);
  std::string out = "{";
  for (const Key& child : k.keys) {
    if (child.omit && child.omit(s)) continue;
    if (out.size() > 1) out += ", ";
    out += child.key + ": " + value_text(child, s);
  }
  return out + "}";
}

void write_keys(const std::vector<Key>& keys, const Scenario& s, const std::string& indent, std::string& out) {
  for (const Key& k : keys) {
    if (k.omit && k.omit(s)) continue;
    if (!k.keys.empty() && !k.flow) {
      out += indent + k.key + ":\n";
      write_keys(k.keys, s, indent + "  ", out);
      continue;
    }
    const std::string text = value_text(k, s);
    std::size_t end = text.find('\n');
    const std::string first = text.substr(0, end);
    out += indent + k.key + ":" + (first.empty() ? "" : " " + first) + "\n";
    while (end != std::string::npos) {
      const std::size_t next = text.find('\n', end + 1);
      out += indent + "  " + text.substr(end + 1, next == std::string::npos ? next : next - end - 1) + "\n";
      end = next;
    }
  }
}

std::string one_line(std::string text) {
  if (text.starts_with('\n')) text = "[" + text.substr(3) + "]";  // a block list, as a flow list
  std::string out;
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text.compare(i, 3, "\n- ") == 0) {
      out += ", ";
      i += 2;
    } else {
      out += text[i];
    }
  }
  return out;
}

void differences(const std::vector<Key>& keys, const std::string& parent, const Scenario& a, const Scenario& b,
                 std::vector<std::string>& out) {
  for (const Key& k : keys) {
    const std::string path = yaml::child_path(parent, k.key);
    if (!k.keys.empty()) {
      differences(k.keys, path, a, b, out);
      continue;
    }
    const std::string ta = k.write(a), tb = k.write(b);
    if (ta != tb) out.push_back(path + ": " + one_line(ta) + " vs " + one_line(tb));
  }
}

void list_keys(const std::vector<Key>& keys, const std::string& parent, const Scenario& defaults,
               std::vector<ScenarioKey>& out) {
  for (const Key& k : keys) {
    const std::string path = yaml::child_path(parent, k.key);
    if (!k.keys.empty()) {
      list_keys(k.keys, path, defaults, out);
      continue;
    }
    out.push_back({path, k.type, k.has_default ? one_line(k.write(defaults)) : "", k.bounds, k.doc});
    for (const auto& [suffix, item_keys] : k.items) {
      for (const ItemKey& ik : *item_keys) {
        out.push_back({path + suffix + "." + std::string(ik.key), std::string(ik.type), "", std::string(ik.bounds),
                       std::string(ik.doc)});
      }
    }
  }
}

std::string default_name(const std::string& origin) {
  const std::filesystem::path p(origin);
  const std::string ext = p.extension().string();
  std::string name = (ext == ".yaml" || ext == ".yml") ? p.stem().string() : p.filename().string();
  return name.empty() ? "scenario" : name;
}

Scenario load_document(Node root, const std::string& origin, const Overrides& overrides) {
  if (root.kind != Node::Kind::kMap) {
    fail(root.loc, "(top level)", "a mapping of name, seed, robots, task, ...", describe(root));
  }
  for (const std::string& o : overrides) yaml::apply_override(root, o);
  Scenario s = build(root, default_name(origin));
  s.source_path = origin;
  return s;
}

}  // namespace

std::string builtin_controller_names() {
  std::string out;
  for (const BuiltinController& c : kBuiltinControllers) out += (out.empty() ? "" : ", ") + std::string(c.name);
  return out;
}

std::optional<ControllerName> ControllerName::parse(std::string_view text) {
  for (const BuiltinController& c : kBuiltinControllers) {
    if (text == c.name) return ControllerName{c.kind, ""};
  }
  constexpr std::string_view kPrefix = "external:";
  if (!text.starts_with(kPrefix) || text.size() == kPrefix.size()) return std::nullopt;
  const std::string_view name = text.substr(kPrefix.size());
  const bool ok = std::all_of(name.begin(), name.end(), [](char ch) {
    return (ch >= 'a' && ch <= 'z') || (ch >= '0' && ch <= '9') || ch == '_' || ch == '-';
  });
  if (!ok) return std::nullopt;
  return ControllerName{ControllerKind::kExternal, std::string(name)};
}

std::string ControllerName::text() const {
  if (kind == ControllerKind::kExternal) return "external:" + external;
  for (const BuiltinController& c : kBuiltinControllers) {
    if (c.kind == kind) return std::string(c.name);
  }
  return "?";
}

int Scenario::index_of(int id) const {
  for (std::size_t i = 0; i < robots.size(); ++i) {
    if (robots[i].id == id) return static_cast<int>(i);
  }
  return -1;
}

std::vector<int> Scenario::robot_ids() const {
  std::vector<int> ids;
  for (const RobotSpec& r : robots) ids.push_back(r.id);
  return ids;
}

int Scenario::steps_limit() const { return static_cast<int>(std::lround(time_limit_s / step_s)); }

bool Scenario::operator==(const Scenario& other) const { return scenario_differences(*this, other).empty(); }

std::vector<std::string> scenario_differences(const Scenario& a, const Scenario& b) {
  std::vector<std::string> out;
  differences(description(), "", a, b, out);
  return out;
}

std::vector<ScenarioKey> scenario_keys() {
  std::vector<ScenarioKey> out;
  list_keys(description(), "", Scenario{}, out);
  return out;
}

std::string scenario_keys_markdown() {
  std::string out = "| key | type | default | bounds | doc |\n|---|---|---|---|---|\n";
  const auto cell = [](const std::string& text) {
    std::string escaped;
    for (const char ch : text) escaped += ch == '|' ? std::string("\\|") : std::string(1, ch);
    return escaped;
  };
  const auto code = [&cell](const std::string& text) { return text.empty() ? std::string() : "`" + cell(text) + "`"; };
  for (const ScenarioKey& k : scenario_keys()) {
    out += "| " + code(k.path) + " | " + cell(k.type) + " | " + code(k.default_value) + " | " + cell(k.bounds) + " | " +
           cell(k.doc) + " |\n";
  }
  return out;
}

Scenario load_scenario_text(const std::string& yaml_text, const std::string& origin,
                            const Overrides& overrides) {
  return load_document(yaml::parse_document(yaml_text, origin), origin, overrides);
}

Scenario load_scenario(const std::string& path, const Overrides& overrides) {
  return load_document(yaml::parse_file(path), path, overrides);
}

namespace {
const Key& faults_key() {
  for (const Key& k : description()) {
    if (k.key == "faults") return k;
  }
  throw std::logic_error("the key table has no faults section");
}
}  // namespace

std::string faults_yaml(const Scenario& s) {
  std::string out;
  write_keys({faults_key()}, s, "", out);
  return out;
}

FaultSpec read_faults_yaml(const Scenario& scenario, const std::string& yaml_text, const std::string& origin) {
  const Node root = yaml::parse_document(yaml_text, origin);
  if (root.kind == Node::Kind::kNull) return {};
  if (root.kind != Node::Kind::kMap) fail(root.loc, "(top level)", "a mapping with a faults section", describe(root));
  Scenario s = scenario;
  s.faults = {};
  const MapView top(root, "", {"faults"});
  read_key(faults_key(), top, s);
  return s.faults;
}

std::string to_yaml(const Scenario& s) {
  std::string out;
  write_keys(description(), s, "", out);
  return out;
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

const char* to_string(StaleCommand policy) {
  switch (policy) {
    case StaleCommand::kHold:
      return "hold";
    case StaleCommand::kBrake:
      return "brake";
  }
  return "?";
}

const char* to_string(TaskShape shape) {
  switch (shape) {
    case TaskShape::kPolygon:
      return "polygon";
    case TaskShape::kVshape:
      return "vshape";
    case TaskShape::kLine:
      return "line";
    case TaskShape::kOffsets:
      return "offsets";
  }
  return "?";
}

const char* to_string(ProcessAction action) {
  switch (action) {
    case ProcessAction::kKill:
      return "kill";
    case ProcessAction::kPause:
      return "pause";
    case ProcessAction::kRestart:
      return "restart";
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
