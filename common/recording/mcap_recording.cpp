#include "common/recording/mcap_recording.h"

#include <cmath>
#include <iterator>
#include <map>
#include <stdexcept>
#include <utility>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "common/wire/cdr_bytes.h"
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

std::uint64_t time_ns(double t_s) { return t_s <= 0.0 ? 0 : static_cast<std::uint64_t>(std::llround(t_s * 1e9)); }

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
struct Color {
  double r, g, b;
};
Color mode_color(const StepRow& row) {
  if (row.braking) return {0.85, 0.1, 0.1};
  switch (row.mode) {
    case Mode::kFormation: return {0.2, 0.45, 0.9};
    case Mode::kTailgating: return {0.95, 0.55, 0.1};
    case Mode::kNone: break;
  }
  return {0.55, 0.55, 0.55};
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

McapRecording::McapRecording(const std::string& dir, const Scenario& scenario)
    : path_(dir + "/" + kMcapFile), scenario_(scenario), keep_stamps_(scenario.run.clock != ClockMode::kLockstep) {
  file_.open(path_, std::ios::binary | std::ios::trunc);
  if (!file_) throw RecordError(path_ + ": cannot be written");
  try {
    writer_ = std::make_unique<mcap::Writer>(file_);
    const std::string idl(msg::idl_text());
    const std::uint16_t status_schema = writer_->add_schema({"erc::msg::WorldStatus", "omgidl", idl});
    const std::uint16_t sensors_schema = writer_->add_schema({"erc::msg::Sensors", "omgidl", idl});
    const std::uint16_t scene_schema = writer_->add_schema({"foxglove.SceneUpdate", "jsonschema", scene_update_schema()});
    const std::uint16_t frames_schema = writer_->add_schema({"foxglove.FrameTransforms", "jsonschema", frame_transforms_schema()});
    const std::uint16_t log_schema_id = writer_->add_schema({"foxglove.Log", "jsonschema", log_schema()});
    const std::uint16_t metrics_schema_id = writer_->add_schema({"erc.StepMetrics", "jsonschema", metrics_schema()});
    const auto channel = [&](std::uint16_t schema, std::string topic, const char* encoding,
                             std::map<std::string, std::string> metadata = {}) {
      const std::uint16_t id = writer_->add_channel({schema, std::move(topic), encoding, std::move(metadata)});
      if (sequence_.size() <= id) sequence_.resize(id + 1, 0);
      return id;
    };
    status_channel_ = channel(status_schema, "/erc/world_status", "cdr", {{"dds_topic", "erc/world_status"}});
    for (const RobotSpec& r : scenario.robots) {
      const std::string topic = "erc/sensors/" + std::to_string(r.id);
      sensors_channels_.push_back(channel(sensors_schema, "/" + topic, "cdr", {{"dds_topic", topic}}));
    }
    scene_channel_ = channel(scene_schema, "/erc/scene", "json");
    frames_channel_ = channel(frames_schema, "/erc/frames", "json");
    log_channel_ = channel(log_schema_id, "/erc/log", "json");
    metrics_channel_ = channel(metrics_schema_id, "/erc/metrics", "json");
  } catch (const std::runtime_error& e) {
    throw RecordError(path_ + ": " + e.what());
  }
}

McapRecording::~McapRecording() = default;

void McapRecording::write(std::uint16_t channel, std::int64_t step, const std::string& data) {
  const std::uint64_t ns = time_ns(static_cast<double>(step) * scenario_.step_s);
  try {
    writer_->write({channel, sequence_[channel]++, ns, ns, data});
  } catch (const std::runtime_error& e) {
    throw RecordError(path_ + ": " + e.what());
  }
}

wire::Header McapRecording::recorded(const wire::Header& header) const {
  return keep_stamps_ ? header : wire::Header{0, 0, header.step, 0};
}

void McapRecording::write_map() {
  const MapSpec& map = scenario_.map;
  Json walls = entity_json("map", 0);
  walls["lines"].push_back(line_json(1,
                                     {Vec3(map.x_min_m, map.y_min_m, 0), Vec3(map.x_max_m, map.y_min_m, 0),
                                      Vec3(map.x_max_m, map.y_max_m, 0), Vec3(map.x_min_m, map.y_max_m, 0)},
                                     map.arena_walls ? color_json(0.3, 0.3, 0.3) : color_json(0.6, 0.6, 0.6, 0.6),
                                     map.arena_walls ? 0.1 : 0.03));
  walls["lines"].push_back(line_json(0, {Vec3(scenario_.goal_x_m, map.y_min_m, 0), Vec3(scenario_.goal_x_m, map.y_max_m, 0)},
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
  Json update = {{"deletions", Json::array()}, {"entities", Json::array({std::move(walls)})}};
  write(scene_channel_, 0, update.dump());
}

void McapRecording::step(const std::vector<StepRow>& rows, const StepMetrics& metrics) {
  if (!map_written_) {
    write_map();
    map_written_ = true;
  }
  // Written as text, not built as JSON values: these are most of a recording's cost (a run of
  // the in-process runner took five times as long with them built as values).
  const std::uint64_t ns = time_ns(static_cast<double>(metrics.step) * scenario_.step_s);
  const std::string stamp = fmt::format(R"({{"sec":{},"nsec":{}}})", ns / 1000000000, ns % 1000000000);
  const auto out_of = [](std::string& s) { return std::back_inserter(s); };
  const auto vec = [&](std::string& s, const Vec3& v) { fmt::format_to(out_of(s), R"({{"x":{},"y":{},"z":{}}})", v.x(), v.y(), v.z()); };
  const auto pose = [&](std::string& s, const Vec3& p, double yaw) {
    s += R"({"position":)";
    vec(s, p);
    fmt::format_to(out_of(s), R"(,"orientation":{{"x":0,"y":0,"z":{},"w":{}}}}})", std::sin(yaw / 2), std::cos(yaw / 2));
  };
  const double d = 2 * scenario_.radius_m;
  std::string scene = R"({"deletions":[],"entities":[)";
  std::string frames = R"({"transforms":[)";
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const StepRow& row = rows[k];
    const Color c = mode_color(row);
    if (k > 0) {
      scene += ',';
      frames += ',';
    }
    fmt::format_to(out_of(scene),
                   R"({{"timestamp":{},"frame_id":"world","id":"robot_{}","lifetime":{{"sec":0,"nsec":0}},"frame_locked":false,)"
                   R"("metadata":[{{"key":"mode","value":"{}"}}],"arrows":[)",
                   stamp, row.robot, row.braking ? "braking" : to_string(row.mode));
    const double speed = row.v.norm();
    if (speed > 1e-9) {
      scene += R"({"pose":)";
      pose(scene, row.p, std::atan2(row.v.y(), row.v.x()));
      fmt::format_to(out_of(scene),
                     R"(,"shaft_length":{},"shaft_diameter":0.05,"head_length":0.15,"head_diameter":0.12,)"
                     R"("color":{{"r":0.1,"g":0.1,"b":0.1,"a":1}}}})",
                     speed);
    }
    scene += R"(],"cubes":[],"spheres":[{"pose":)";
    pose(scene, row.p, 0.0);
    fmt::format_to(out_of(scene), R"(,"size":{{"x":{},"y":{},"z":{}}},"color":{{"r":{},"g":{},"b":{},"a":1}}}}],)", d, d, d, c.r, c.g, c.b);
    scene += R"("cylinders":[],"lines":[],"triangles":[],"texts":[{"pose":)";
    pose(scene, row.p + Vec3(0, 0, d), 0.0);
    fmt::format_to(out_of(scene),
                   R"(,"billboard":true,"font_size":14,"scale_invariant":true,"color":{{"r":0,"g":0,"b":0,"a":1}},"text":"{}"}}]}})",
                   row.robot);
    fmt::format_to(out_of(frames), R"({{"timestamp":{},"parent_frame_id":"world","child_frame_id":"robot_{}","translation":)", stamp, row.robot);
    vec(frames, row.p);
    frames += R"(,"rotation":{"x":0,"y":0,"z":0,"w":1}})";
  }
  scene += "]}";
  frames += "]}";
  write(scene_channel_, metrics.step, scene);
  write(frames_channel_, metrics.step, frames);
  const auto number = [](double x) { return std::isfinite(x) ? fmt::format("{}", x) : std::string("null"); };
  const std::string m = fmt::format(
      R"({{"step":{},"t_s":{},"order_polarization":{},"order_pairwise":{},"min_robot_distance_m":{},)"
      R"("closest_robot_a":{},"closest_robot_b":{},"min_obstacle_clearance_m":{},"clearance_robot":{},)"
      R"("nearest_obstacle":{},"formation":{},"tailgating":{},"none":{},"kappa_mean_formation":{}}})",
      metrics.step, number(metrics.t_s), number(metrics.order_polarization), number(metrics.order_pairwise),
      number(metrics.min_robot_distance_m), metrics.closest_robot_a, metrics.closest_robot_b,
      number(metrics.min_obstacle_clearance_m), metrics.clearance_robot, Json(metrics.nearest_obstacle).dump(),
      metrics.formation, metrics.tailgating, metrics.none, number(metrics.kappa_mean_formation));
  write(metrics_channel_, metrics.step, m);
}

void McapRecording::sensors(const wire::SensorsMessage& message) {
  const int index = scenario_.index_of(message.robot_id);
  wire::SensorsMessage m = message;
  m.header = recorded(message.header);
  write(sensors_channels_.at(static_cast<std::size_t>(index)), message.header.step, wire::cdr_bytes(wire::to_wire(m)));
}

void McapRecording::status(const wire::StatusMessage& message) {
  wire::StatusMessage m = message;
  m.header = recorded(message.header);
  write(status_channel_, message.header.step, wire::cdr_bytes(wire::to_wire(m)));
}

void McapRecording::finish(const RunSummary& summary) {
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
  const double end_s = static_cast<double>(summary.steps) * scenario_.step_s;
  events.emplace(end_s, std::pair{summary.outcome == Outcome::kSuccess ? 2 : 3,
                                  std::string("the run ended: ") + to_string(summary.outcome) +
                                      (summary.reason.empty() ? "" : " (" + summary.reason + ")")});
  for (const auto& [t_s, event] : events) {
    const std::uint64_t ns = time_ns(t_s);
    const Json log = {{"timestamp", time_json(ns)}, {"level", event.first}, {"message", event.second},
                      {"name", level_name(event.first)}, {"file", ""}, {"line", 0}};
    try {
      writer_->write({log_channel_, sequence_[log_channel_]++, ns, ns, log.dump()});
    } catch (const std::runtime_error& e) {
      throw RecordError(path_ + ": " + e.what());
    }
  }
  try {
    writer_->close();
    file_.close();
    if (!file_) throw std::runtime_error("cannot be closed");
  } catch (const std::runtime_error& e) {
    throw RecordError(path_ + ": " + e.what());
  }
}

}  // namespace erc::recording
