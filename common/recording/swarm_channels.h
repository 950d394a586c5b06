// The channels a swarm's recording (run.mcap) and its live view (erc-monitor --foxglove) have in
// common, and what their messages say: the swarm's own topics as omgidl/cdr (the IDL's text as
// the schema), and what to look at in Foxglove's well-known schemas as JSON. One description for
// both, so that a recording and the live view open with the same layout.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "common/run_record.h"
#include "common/scenario.h"

namespace erc::recording {

struct SwarmChannel {
  std::string topic;             // e.g. /erc/world_status
  std::string message_encoding;  // cdr, json
  std::string schema_name;       // erc::msg::WorldStatus, foxglove.SceneUpdate, ...
  std::string schema_encoding;   // omgidl, jsonschema
  std::string schema;            // the schema's text
  std::string dds_topic;         // the DDS topic the messages are of; "" for what to look at
};

SwarmChannel world_status_channel();        // /erc/world_status: erc::msg::WorldStatus
SwarmChannel sensors_channel(int robot_id);  // /erc/sensors/<id>: erc::msg::Sensors
SwarmChannel command_channel();             // /erc/command: erc::msg::Command, every robot's
SwarmChannel state_channel();               // /erc/state: erc::msg::RobotState, every robot's
SwarmChannel links_channel();               // /erc/links: erc::msg::LinkReport
SwarmChannel rejected_channel();            // /erc/rejected: erc::msg::RejectedReport
SwarmChannel scene_channel();               // /erc/scene: foxglove.SceneUpdate
SwarmChannel frames_channel();              // /erc/frames: foxglove.FrameTransforms
SwarmChannel scan_channel();                // /erc/scan: foxglove.PointCloud
SwarmChannel log_channel();                 // /erc/log: foxglove.Log
SwarmChannel metrics_channel();             // /erc/metrics: erc.StepMetrics (metrics.csv's row)

// Simulated seconds as nanoseconds (0 before the start).
std::uint64_t time_ns(double t_s);

// The map as one scene entity, "map": the arena's outline (thicker when its edges are walls), the
// goal line, the obstacles as extruded polygons, boxes, cylinders and spheres.
std::string map_scene_json(const Scenario& scenario);

// The robots at one time: a scene update with an entity robot_<id> per row (its body coloured by
// its mode, its velocity as an arrow, its id) and a frame robot_<id> per row under "world".
struct SceneAndFrames {
  std::string scene, frames;
};
SceneAndFrames robots_json(const std::vector<StepRow>& rows, std::uint64_t time_ns, double radius_m);

// What every robot sensed at one time, as one point cloud in the world frame (x, y, z as float32,
// the bytes base64 as Foxglove's JSON has them).
std::string scan_json(const std::vector<Vec3>& points, std::uint64_t time_ns);
// A marker where robot `robot` touched something (`other`: a robot id, or -1 for an obstacle) at
// `at`: a red ring of entity contact_<index>, kept to the end.
std::string contact_json(int index, const Vec3& at, std::uint64_t time_ns, double radius_m);

// metrics.csv's row as JSON (non-finite numbers null).
std::string metrics_json(const StepMetrics& metrics);

// foxglove.Log levels.
enum LogLevel { kInfo = 2, kWarning = 3, kError = 4 };
struct LogEntry {
  std::uint64_t time_ns = 0;
  int level = kInfo;
  std::string message;
};
// A run's events in time order: faults, robots lost and back, contacts; at the end each faulted
// link's counts and the samples refused (the summary's links and rejected), and last the outcome.
std::vector<LogEntry> run_events(const RunSummary& summary, double step_s);
std::string log_json(const LogEntry& entry);

}  // namespace erc::recording
