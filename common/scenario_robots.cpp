// The robots and task sections: the robots by count, starts or list with ids, and the task
// formation's offsets resolved for them (common/scenario_keys.h).
#include <limits>
#include <map>

#include "common/formation.h"
#include "common/scenario_keys.h"

namespace erc::keys {
namespace {

const std::vector<ItemKey> kRobotListKeys = {
    {"id", "integer", ">= 0", "the robot's id, unique"},
    {"start", "[x, y] or [x, y, z]", "", "its start position"},
};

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

bool sequential_ids(const Scenario& s) {
  for (std::size_t i = 0; i < s.robots.size(); ++i) {
    if (s.robots[i].id != static_cast<int>(i)) return false;
  }
  return true;
}

}  // namespace

Key robots_section() {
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
  return robots;
}

Key task_section() {
  const auto task = [](auto member) { return at(&Scenario::task, member); };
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
  return task_section;
}

}  // namespace erc::keys
