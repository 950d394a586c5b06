#include "common/recording/swarm_channels.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstring>
#include <iterator>
#include <map>
#include <utility>

#include <fmt/compile.h>
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "idl/idl_text.h"

namespace erc::recording {
namespace {

using Json = nlohmann::ordered_json;

// JSON Schemas of the fields this recording writes (a subset of Foxglove's schemas of those names).
Json number() { return {{"type", "number"}}; }
Json integer() { return {{"type", "integer"}}; }
Json string() { return {{"type", "string"}}; }
Json boolean() { return {{"type", "boolean"}}; }
Json array_of(Json items) { return {{"type", "array"}, {"items", std::move(items)}}; }
Json object(std::vector<std::pair<std::string, Json>> fields) {
  Json properties = Json::object();
  for (auto& [name, schema] : fields) properties[name] = std::move(schema);
  return {{"type", "object"}, {"properties", std::move(properties)}};
}
Json time_schema() { return object({{"sec", integer()}, {"nsec", integer()}}); }
Json vector3_schema() { return object({{"x", number()}, {"y", number()}, {"z", number()}}); }
Json pose_schema() {
  return object({{"position", vector3_schema()},
                 {"orientation", object({{"x", number()}, {"y", number()}, {"z", number()}, {"w", number()}})}});
}
Json color_schema() { return object({{"r", number()}, {"g", number()}, {"b", number()}, {"a", number()}}); }

std::string scene_update_schema() {
  const Json sphere = object({{"pose", pose_schema()}, {"size", vector3_schema()}, {"color", color_schema()}});
  const Json cylinder = object({{"pose", pose_schema()}, {"size", vector3_schema()}, {"bottom_scale", number()},
                                {"top_scale", number()}, {"color", color_schema()}});
  const Json arrow = object({{"pose", pose_schema()}, {"shaft_length", number()}, {"shaft_diameter", number()},
                             {"head_length", number()}, {"head_diameter", number()}, {"color", color_schema()}});
  const Json line = object({{"type", integer()}, {"pose", pose_schema()}, {"thickness", number()},
                            {"scale_invariant", boolean()}, {"points", array_of(vector3_schema())},
                            {"color", color_schema()}, {"colors", array_of(color_schema())}, {"indices", array_of(integer())}});
  const Json triangles = object({{"pose", pose_schema()}, {"points", array_of(vector3_schema())}, {"color", color_schema()},
                                 {"colors", array_of(color_schema())}, {"indices", array_of(integer())}});
  const Json text = object({{"pose", pose_schema()}, {"billboard", boolean()}, {"font_size", number()},
                            {"scale_invariant", boolean()}, {"color", color_schema()}, {"text", string()}});
  const Json entity = object({{"timestamp", time_schema()}, {"frame_id", string()}, {"id", string()},
                              {"lifetime", time_schema()}, {"frame_locked", boolean()},
                              {"metadata", array_of(object({{"key", string()}, {"value", string()}}))},
                              {"arrows", array_of(arrow)}, {"cubes", array_of(sphere)}, {"spheres", array_of(sphere)},
                              {"cylinders", array_of(cylinder)}, {"lines", array_of(line)},
                              {"triangles", array_of(triangles)}, {"texts", array_of(text)}});
  return object({{"deletions", array_of(object({{"timestamp", time_schema()}, {"type", integer()}, {"id", string()}}))},
                 {"entities", array_of(entity)}})
      .dump();
}

std::string frame_transforms_schema() {
  const Json transform = object({{"timestamp", time_schema()}, {"parent_frame_id", string()}, {"child_frame_id", string()},
                                 {"translation", vector3_schema()},
                                 {"rotation", object({{"x", number()}, {"y", number()}, {"z", number()}, {"w", number()}})}});
  return object({{"transforms", array_of(transform)}}).dump();
}

std::string point_cloud_schema() {
  const Json field = object({{"name", string()}, {"offset", integer()}, {"type", integer()}});
  return object({{"timestamp", time_schema()}, {"frame_id", string()}, {"pose", pose_schema()}, {"point_stride", integer()},
                 {"fields", array_of(field)}, {"data", string()}})
      .dump();
}

std::string log_schema() {
  return object({{"timestamp", time_schema()}, {"level", integer()}, {"message", string()}, {"name", string()},
                 {"file", string()}, {"line", integer()}})
      .dump();
}

std::string metrics_schema() {
  return object({{"step", integer()}, {"t_s", number()}, {"order_polarization", number()}, {"order_pairwise", number()},
                 {"min_robot_distance_m", number()}, {"closest_robot_a", integer()}, {"closest_robot_b", integer()},
                 {"min_obstacle_clearance_m", number()}, {"clearance_robot", integer()}, {"nearest_obstacle", string()},
                 {"formation", integer()}, {"tailgating", integer()}, {"none", integer()},
                 {"kappa_mean_formation", number()}})
      .dump();
}

Json time_json(std::uint64_t ns) { return {{"sec", ns / 1000000000}, {"nsec", ns % 1000000000}}; }
Json vec_json(const Vec3& v) { return {{"x", v.x()}, {"y", v.y()}, {"z", v.z()}}; }
Json pose_json(const Vec3& p, double yaw = 0.0) {
  return {{"position", vec_json(p)},
          {"orientation", {{"x", 0.0}, {"y", 0.0}, {"z", std::sin(yaw / 2)}, {"w", std::cos(yaw / 2)}}}};
}
Json color_json(double r, double g, double b, double a = 1.0) { return {{"r", r}, {"g", g}, {"b", b}, {"a", a}}; }

// An entity in the world frame, kept until an update with its id replaces it (lifetime 0).
Json entity_json(const std::string& id, std::uint64_t ns) {
  Json e = {{"timestamp", time_json(ns)}, {"frame_id", "world"}, {"id", id},
            {"lifetime", time_json(0)}, {"frame_locked", false}, {"metadata", Json::array()}};
  for (const char* kind : {"arrows", "cubes", "spheres", "cylinders", "lines", "triangles", "texts"}) e[kind] = Json::array();
  return e;
}

// Blue in formation, orange tailgating, grey without modes, red braked by the world's watchdog.
const char* mode_color_json(const StepRow& row) {
  if (row.braking) return R"({"r":0.85,"g":0.1,"b":0.1,"a":1})";
  switch (row.mode) {
    case Mode::kFormation: return R"({"r":0.2,"g":0.45,"b":0.9,"a":1})";
    case Mode::kTailgating: return R"({"r":0.95,"g":0.55,"b":0.1,"a":1})";
    case Mode::kNone: break;
  }
  return R"({"r":0.55,"g":0.55,"b":0.55,"a":1})";
}

Json line_json(int type, std::vector<Vec3> points, Json color, double thickness) {
  Json pts = Json::array();
  for (const Vec3& p : points) pts.push_back(vec_json(p));
  return {{"type", type}, {"pose", pose_json(Vec3::Zero())}, {"thickness", thickness}, {"scale_invariant", false},
          {"points", std::move(pts)}, {"color", std::move(color)}, {"colors", Json::array()}, {"indices", Json::array()}};
}

// A convex polygon extruded from z0 to z1 as triangles: the two caps (fans) and the sides.
Json prism_json(const std::vector<Vec2>& polygon, double z0, double z1, Json color) {
  Json pts = Json::array();
  const auto add = [&](const Vec2& v, double z) { pts.push_back(vec_json(Vec3(v.x(), v.y(), z))); };
  const std::size_t n = polygon.size();
  for (std::size_t i = 1; i + 1 < n; ++i) {
    for (double z : {z0, z1}) {
      add(polygon[0], z);
      add(polygon[i], z);
      add(polygon[i + 1], z);
    }
  }
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2& a = polygon[i];
    const Vec2& b = polygon[(i + 1) % n];
    add(a, z0); add(b, z0); add(b, z1);
    add(a, z0); add(b, z1); add(a, z1);
  }
  return {{"pose", pose_json(Vec3::Zero())}, {"points", std::move(pts)}, {"color", std::move(color)},
          {"colors", Json::array()}, {"indices", Json::array()}};
}

const char* level_name(int level) { return level >= 4 ? "error" : level == 3 ? "warning" : "info"; }

}  // namespace

std::uint64_t time_ns(double t_s) { return t_s <= 0.0 ? 0 : static_cast<std::uint64_t>(std::llround(t_s * 1e9)); }

SwarmChannel world_status_channel() {
  return {"/erc/world_status", "cdr", "erc::msg::WorldStatus", "omgidl", std::string(msg::idl_text()), "erc/world_status"};
}
SwarmChannel sensors_channel(int robot_id) {
  const std::string topic = "erc/sensors/" + std::to_string(robot_id);
  return {"/" + topic, "cdr", "erc::msg::Sensors", "omgidl", std::string(msg::idl_text()), topic};
}
SwarmChannel command_channel() {
  return {"/erc/command", "cdr", "erc::msg::Command", "omgidl", std::string(msg::idl_text()), "erc/command"};
}
SwarmChannel state_channel() {
  return {"/erc/state", "cdr", "erc::msg::RobotState", "omgidl", std::string(msg::idl_text()), "erc/state"};
}
SwarmChannel links_channel() {
  return {"/erc/links", "cdr", "erc::msg::LinkReport", "omgidl", std::string(msg::idl_text()), "erc/links"};
}
SwarmChannel rejected_channel() {
  return {"/erc/rejected", "cdr", "erc::msg::RejectedReport", "omgidl", std::string(msg::idl_text()), "erc/rejected"};
}
SwarmChannel scene_channel() { return {"/erc/scene", "json", "foxglove.SceneUpdate", "jsonschema", scene_update_schema(), ""}; }
SwarmChannel frames_channel() {
  return {"/erc/frames", "json", "foxglove.FrameTransforms", "jsonschema", frame_transforms_schema(), ""};
}
SwarmChannel scan_channel() { return {"/erc/scan", "json", "foxglove.PointCloud", "jsonschema", point_cloud_schema(), ""}; }
SwarmChannel log_channel() { return {"/erc/log", "json", "foxglove.Log", "jsonschema", log_schema(), ""}; }
SwarmChannel metrics_channel() { return {"/erc/metrics", "json", "erc.StepMetrics", "jsonschema", metrics_schema(), ""}; }

std::string map_scene_json(const Scenario& scenario) {
  const MapSpec& map = scenario.map;
  Json walls = entity_json("map", 0);
  walls["lines"].push_back(line_json(1,
                                     {Vec3(map.x_min_m, map.y_min_m, 0), Vec3(map.x_max_m, map.y_min_m, 0),
                                      Vec3(map.x_max_m, map.y_max_m, 0), Vec3(map.x_min_m, map.y_max_m, 0)},
                                     map.arena_walls ? color_json(0.3, 0.3, 0.3) : color_json(0.6, 0.6, 0.6, 0.6),
                                     map.arena_walls ? 0.1 : 0.03));
  walls["lines"].push_back(line_json(0, {Vec3(scenario.goal_x_m, map.y_min_m, 0), Vec3(scenario.goal_x_m, map.y_max_m, 0)},
                                     color_json(0.1, 0.7, 0.2), 0.06));
  const Json solid = color_json(0.45, 0.4, 0.35, 0.9);
  for (const Obstacle& o : map.obstacles) {
    switch (o.kind) {
      case ObstacleKind::kPolygon:
        walls["triangles"].push_back(prism_json(o.polygon, o.z_min_m, o.z_max_m, solid));
        break;
      case ObstacleKind::kBox:
        walls["cubes"].push_back({{"pose", pose_json(o.center)}, {"size", vec_json(o.size_m)}, {"color", solid}});
        break;
      case ObstacleKind::kCylinder:
        walls["cylinders"].push_back({{"pose", pose_json(o.center)},
                                      {"size", vec_json(Vec3(2 * o.radius_m, 2 * o.radius_m, o.height_m))},
                                      {"bottom_scale", 1.0}, {"top_scale", 1.0}, {"color", solid}});
        break;
      case ObstacleKind::kSphere:
        walls["spheres"].push_back({{"pose", pose_json(o.center)}, {"size", vec_json(Vec3::Constant(2 * o.radius_m))},
                                    {"color", solid}});
        break;
    }
  }
  return Json({{"deletions", Json::array()}, {"entities", Json::array({std::move(walls)})}}).dump();
}

namespace {
const auto out_of = [](std::string& s) { return std::back_inserter(s); };
std::string stamp_json(std::uint64_t ns) { return fmt::format(FMT_COMPILE(R"({{"sec":{},"nsec":{}}})"), ns / 1000000000, ns % 1000000000); }
// Positions to 0.1 mm, and angles' sines to 1e-4: plenty to look at, and a third of the text
// (the scene was two thirds of a recording's bytes with every double in full).
// x to four decimals, the text {:.4f} writes, through integers: fmt's fixed precision was a
// third of the scene's cost. fmt's own beyond 1e12 (never a position) and for non-finite values.
void fixed4(std::string& s, double x) {
  if (!(std::abs(x) < 1e12)) {
    fmt::format_to(out_of(s), FMT_COMPILE("{:.4f}"), x);
    return;
  }
  const long long q = std::llround(x * 1e4);
  const unsigned long long a = static_cast<unsigned long long>(q < 0 ? -q : q);
  // Into a buffer and appended once (fmt's appends, one per part, were most of this).
  char text[32];
  char* end = text;
  if (std::signbit(x)) *end++ = '-';  // -0.00004 is "-0.0000", as {:.4f} has it
  end = std::to_chars(end, text + sizeof text, a / 10000).ptr;
  const unsigned long long frac = a % 10000;
  end[0] = '.';
  end[1] = static_cast<char>('0' + frac / 1000);
  end[2] = static_cast<char>('0' + frac / 100 % 10);
  end[3] = static_cast<char>('0' + frac / 10 % 10);
  end[4] = static_cast<char>('0' + frac % 10);
  s.append(text, static_cast<std::size_t>(end + 5 - text));
}
// A pose's orientation without a turn: sin 0 and cos 0 as fixed4 writes them.
constexpr std::string_view kUprightText = R"(,"orientation":{"x":0,"y":0,"z":0.0000,"w":1.0000}})";
}  // namespace

// Written as text, not built as JSON values: these are most of a recording's cost (a run of the
// in-process runner took five times as long with them built as values).
SceneAndFrames robots_json(const std::vector<StepRow>& rows, std::uint64_t ns, double radius_m) {
  const std::string stamp = stamp_json(ns);
  const double d = 2 * radius_m;
  const std::string body_size = fmt::format(R"("size":{{"x":{},"y":{},"z":{}}})", d, d, d);
  std::string scene = R"({"deletions":[],"entities":[)";
  std::string frames = R"({"transforms":[)";
  std::string xy, at;  // a robot's position as text, once for its arrow, body, label and frame
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const StepRow& row = rows[k];
    if (k > 0) {
      scene += ',';
      frames += ',';
    }
    xy = R"({"x":)";
    fixed4(xy, row.p.x());
    xy += R"(,"y":)";
    fixed4(xy, row.p.y());
    xy += R"(,"z":)";
    at = xy;
    fixed4(at, row.p.z());
    at += '}';
    fmt::format_to(out_of(scene), FMT_COMPILE(R"({{"timestamp":{},"frame_id":"world","id":"robot_{}","lifetime":{{"sec":0,"nsec":0}},"frame_locked":false,)"
                   R"("metadata":[{{"key":"mode","value":"{}"}}],"arrows":[)"),
                   stamp, row.robot, row.braking ? "braking" : to_string(row.mode));
    const double speed = row.v.norm();
    if (speed > 1e-9) {
      const double yaw = std::atan2(row.v.y(), row.v.x());
      scene += R"({"pose":{"position":)";
      scene += at;
      scene += R"(,"orientation":{"x":0,"y":0,"z":)";
      fixed4(scene, std::sin(yaw / 2));
      scene += R"(,"w":)";
      fixed4(scene, std::cos(yaw / 2));
      scene += R"(}},"shaft_length":)";
      fixed4(scene, speed);
      scene += R"(,"shaft_diameter":0.05,"head_length":0.15,"head_diameter":0.12,"color":{"r":0.1,"g":0.1,"b":0.1,"a":1}})";
    }
    scene += R"(],"cubes":[],"spheres":[{"pose":{"position":)";
    scene += at;
    scene += kUprightText;
    fmt::format_to(out_of(scene), FMT_COMPILE(R"(,{},"color":{}}}],)"), body_size, mode_color_json(row));
    scene += R"("cylinders":[],"lines":[],"triangles":[],"texts":[{"pose":{"position":)";
    scene += xy;
    fixed4(scene, row.p.z() + d);
    scene += '}';
    scene += kUprightText;
    fmt::format_to(out_of(scene), FMT_COMPILE(R"(,"billboard":true,"font_size":14,"scale_invariant":true,"color":{{"r":0,"g":0,"b":0,"a":1}},"text":"{}"}}]}})"),
                   row.robot);
    fmt::format_to(out_of(frames), FMT_COMPILE(R"({{"timestamp":{},"parent_frame_id":"world","child_frame_id":"robot_{}","translation":)"), stamp, row.robot);
    frames += at;
    frames += R"(,"rotation":{"x":0,"y":0,"z":0,"w":1}})";
  }
  scene += "]}";
  frames += "]}";
  return {std::move(scene), std::move(frames)};
}

namespace {
std::string base64(const std::string& bytes) {
  static constexpr char kDigits[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  for (std::size_t i = 0; i < bytes.size(); i += 3) {
    const std::size_t n = std::min<std::size_t>(3, bytes.size() - i);
    std::uint32_t v = 0;
    for (std::size_t k = 0; k < 3; ++k) v = v << 8 | (k < n ? static_cast<std::uint8_t>(bytes[i + k]) : 0u);
    for (std::size_t k = 0; k < 4; ++k) out += k <= n ? kDigits[(v >> (18 - 6 * k)) & 63] : '=';
  }
  return out;
}
}  // namespace

std::string scan_json(const std::vector<Vec3>& points, std::uint64_t ns) {
  std::string data;
  data.reserve(points.size() * 12);
  for (const Vec3& p : points) {
    for (int axis = 0; axis < 3; ++axis) {
      const float f = static_cast<float>(p[axis]);
      char b[sizeof f];
      std::memcpy(b, &f, sizeof f);  // little endian, as the machines this runs on
      data.append(b, sizeof f);
    }
  }
  // foxglove.NumericType FLOAT32 = 7.
  return fmt::format(R"({{"timestamp":{},"frame_id":"world","pose":{{"position":{{"x":0,"y":0,"z":0}},"orientation":{{"x":0,"y":0,"z":0,"w":1}}}},)"
                     R"("point_stride":12,"fields":[{{"name":"x","offset":0,"type":7}},{{"name":"y","offset":4,"type":7}},)"
                     R"({{"name":"z","offset":8,"type":7}}],"data":"{}"}})",
                     stamp_json(ns), base64(data));
}

std::string contact_json(int index, const Vec3& at, std::uint64_t ns, double radius_m) {
  Json e = entity_json("contact_" + std::to_string(index), ns);
  std::vector<Vec3> ring;
  for (int k = 0; k <= 24; ++k) {
    const double a = 6.283185307179586 * k / 24;
    ring.push_back(at + radius_m * Vec3(std::cos(a), std::sin(a), 0));
  }
  e["lines"].push_back(line_json(0, std::move(ring), color_json(0.9, 0.05, 0.05), 0.08));  // a line strip
  return Json({{"deletions", Json::array()}, {"entities", Json::array({e})}}).dump();
}

std::string metrics_json(const StepMetrics& metrics) {
  const auto number = [](double x) { return std::isfinite(x) ? fmt::format("{}", x) : std::string("null"); };
  const std::string m = fmt::format(
      R"({{"step":{},"t_s":{},"order_polarization":{},"order_pairwise":{},"min_robot_distance_m":{},)"
      R"("closest_robot_a":{},"closest_robot_b":{},"min_obstacle_clearance_m":{},"clearance_robot":{},)"
      R"("nearest_obstacle":{},"formation":{},"tailgating":{},"none":{},"kappa_mean_formation":{}}})",
      metrics.step, number(metrics.t_s), number(metrics.order_polarization), number(metrics.order_pairwise),
      number(metrics.min_robot_distance_m), metrics.closest_robot_a, metrics.closest_robot_b,
      number(metrics.min_obstacle_clearance_m), metrics.clearance_robot, Json(metrics.nearest_obstacle).dump(),
      metrics.formation, metrics.tailgating, metrics.none, number(metrics.kappa_mean_formation));
  return m;
}


std::vector<LogEntry> run_events(const RunSummary& summary, double step_s) {
  // The events in time order: faults, losses and returns, contacts, then the outcome.
  std::multimap<double, std::pair<int, std::string>> events;
  for (const faults::FaultEvent& f : summary.faults) events.emplace(f.t_s, std::pair{2, "fault: " + f.what});
  for (const LossEvent& l : summary.losses) {
    events.emplace(l.t_s, std::pair{3, "robot " + std::to_string(l.robot) + " lost (its agent fell silent)"});
    if (l.rejoined) events.emplace(l.rejoined_t_s, std::pair{2, "robot " + std::to_string(l.robot) + " back"});
  }
  for (const CollisionEvent& c : summary.collisions) {
    const std::string other = c.kind == CollisionKind::kRobotRobot ? "robot " + std::to_string(c.other)
                                                                   : (c.other_name.empty() ? "obstacle " + std::to_string(c.other) : c.other_name);
    events.emplace(c.t_s, std::pair{4, "contact: robot " + std::to_string(c.robot) + " and " + other + " (" +
                                           json_number(c.distance_m, 4) + " m between centres)"});
  }
  const double end_s = static_cast<double>(summary.steps) * step_s;
  // What the summary counts over the whole run, at its end: each faulted link's deliveries and
  // the samples refused.
  for (const LinkSummary& l : summary.links) {
    const faults::LinkCounts& c = l.counts;
    events.emplace(end_s, std::pair{2, fmt::format("link {} -> {}: {} sent, {} delivered, {} dropped ({} by a partition), {} delayed, "
                                                   "{} duplicated, {} overtaken",
                                                   faults::endpoint_name(l.from), faults::endpoint_name(l.to), c.sent, c.delivered, c.dropped, c.partitioned, c.delayed,
                                                   c.duplicated, c.overtaken)});
  }
  for (const RejectedSummary& r : summary.rejected) {
    events.emplace(end_s, std::pair{3, fmt::format("refused by {}: {} from {} ({})", faults::endpoint_name(r.receiver), r.count, r.sender, r.reason)});
  }
  events.emplace(end_s, std::pair{summary.outcome == Outcome::kSuccess ? 2 : 3,
                                  std::string("the run ended: ") + to_string(summary.outcome) +
                                      (summary.reason.empty() ? "" : " (" + summary.reason + ")")});
  std::vector<LogEntry> out;
  for (const auto& [t_s, event] : events) out.push_back({time_ns(t_s), event.first, event.second});
  return out;
}

std::string log_json(const LogEntry& entry) {
  return Json({{"timestamp", time_json(entry.time_ns)}, {"level", entry.level}, {"message", entry.message},
               {"name", level_name(entry.level)}, {"file", ""}, {"line", 0}})
      .dump();
}

}  // namespace erc::recording
