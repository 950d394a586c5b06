// Every conversion between the wire types (idl/erc_msgs.idl) and the cores' value types, in both
// directions, with the checks a receiver applies. The rest of the project sends and receives
// these values and never touches a generated field.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "common/dynamics.h"
#include "common/geometry.h"
#include "common/run_record.h"
#include "common/process_faults.h"
#include "common/sample_check.h"
#include "common/scenario.h"
#include "idl/erc_msgs.h"

namespace erc::wire {

struct Header {
  std::uint64_t incarnation = 0;
  std::uint64_t seq = 0;
  std::int64_t step = 0;
  std::int64_t stamp_ns = 0;  // sender's wall clock when written
};

// erc/state
struct StateMessage {
  int robot_id = 0;
  Header header;
  BodyState body;
  Mode mode = Mode::kFormation;
  double kappa = 1.0;
  int leader = -1;
  std::string controller;  // cut to 16 characters on the wire
  // The step of the odometry the state is from; < 0: header.step (idl/erc_msgs.idl).
  std::int64_t odometry_step = -1;
};

// erc/sensors/<id>: one sample per robot and step
struct SensorsMessage {
  int robot_id = 0;
  Header header;
  BodyState body;  // odometry
  // With sensing.comm_range_m > 0: the robots whose states reach this one at this step, and those
  // beyond the range by at most sensing.comm_margin_m (subscribed to ahead), by id.
  std::vector<int> in_range;
  std::vector<int> nearby;
  double range_m = 0.0;  // of the scan; +infinity: unlimited (-1 on the wire)
  std::vector<Vec3> points;        // obstacles
  std::vector<Vec3> robot_points;  // other robots' bodies, nearest first; the first 512 go on the wire
  std::int64_t command_step = -1;  // of the robot's command the world held for this state; -1: none
};

// erc/command
struct CommandMessage {
  int robot_id = 0;
  Header header;
  Vec3 acceleration = Vec3::Zero();
  Mode mode = Mode::kFormation;
  double kappa = 1.0;
  int leader = -1;
};

enum class WorldPhase { kUnknown, kWaiting, kRunning, kEnded };

// erc/world_status
struct StatusMessage {
  Header header;
  std::string scenario;  // cut to 64 characters on the wire
  bool realtime = false;
  double sim_time_s = 0.0;
  double step_s = 0.0;
  WorldPhase phase = WorldPhase::kUnknown;
  Outcome outcome = Outcome::kRunning;
  int robots_expected = 0;
  int robots_alive = 0;
  double min_robot_distance_m = 0.0;  // at this step
  double min_obstacle_clearance_m = 0.0;
  double run_min_robot_distance_m = 0.0;  // over the run so far
  double run_min_obstacle_clearance_m = 0.0;
  double order_polarization = 0.0;  // at this step
  double order_pairwise = 0.0;
  double run_order_polarization = 0.0;  // mean over the run's steps so far
  double run_order_pairwise = 0.0;
  std::vector<CollisionEvent> collisions;  // at most 64 go on the wire
  std::vector<int> lost_robots;            // at most 64 go on the wire
};

// erc/links
inline constexpr const char* kLinksTopic = "erc/links";
struct LinkEntry {
  int from = 0;  // robot id or faults::kWorld
  faults::LinkCounts counts;
  double age_s = -1.0;  // < 0: none
};
// A participant's report (erc/links, erc/rejected): whose it is, and its entries as a whole;
// `final` once more at the end of the run.
template <class Entry>
struct ReportMessage {
  int receiver = 0;  // robot id or faults::kWorld
  Header header;
  bool final = false;
  std::vector<Entry> entries;
};
// At most 256 entries go on the wire.
using LinkReportMessage = ReportMessage<LinkEntry>;

// erc/rejected
inline constexpr const char* kRejectedTopic = "erc/rejected";
struct RejectedCountEntry {
  std::string sender;  // cut to 64 characters on the wire
  checks::Reason reason = checks::Reason::kUnknownRobot;
  std::uint64_t count = 0;
  bool operator==(const RejectedCountEntry&) const = default;
};
// At most 64 entries go on the wire.
using RejectedReportMessage = ReportMessage<RejectedCountEntry>;

// erc/fault_control (erc-fault's live faults, as a whole; the highest revision counts)
inline constexpr const char* kFaultControlTopic = "erc/fault_control";
using LiveProcessCommand = ProcessCommand;
struct LiveFaultLine {
  std::string what;
  double at_s = 0.0;
  double until_s = -1.0;  // < 0: until cleared
};
struct FaultControlMessage {
  Header header;
  std::uint32_t revision = 0;
  std::string change;        // cut to 256 characters on the wire
  std::string network_yaml;  // a `faults:` mapping; at most 16384 characters (longer: an error)
  std::vector<LiveFaultLine> active;           // at most 64 go on the wire
  std::vector<LiveProcessCommand> processes;   // the newest 16 go on the wire
};

Vec3 from_wire(const msg::Vector3& v);
msg::Vector3 to_wire(const Vec3& v);
Mode mode_from_wire(std::uint8_t code);  // unknown codes: Mode::kNone
std::uint8_t mode_to_wire(Mode mode);

msg::RobotState to_wire(const StateMessage& m);
msg::Sensors to_wire(const SensorsMessage& m);
msg::Command to_wire(const CommandMessage& m);
msg::WorldStatus to_wire(const StatusMessage& m);
msg::LinkReport to_wire(const LinkReportMessage& m);
msg::RejectedReport to_wire(const RejectedReportMessage& m);
// Throws std::length_error when network_yaml does not fit the wire.
msg::FaultControl to_wire(const FaultControlMessage& m);

StateMessage from_wire(const msg::RobotState& m);
// Non-finite points (obstacle or robot) are dropped: a sensor glitch must not reach the controller.
SensorsMessage from_wire(const msg::Sensors& m);
CommandMessage from_wire(const msg::Command& m);
StatusMessage from_wire(const msg::WorldStatus& m);
LinkReportMessage from_wire(const msg::LinkReport& m);
// Counts of a reason this build does not know are dropped.
RejectedReportMessage from_wire(const msg::RejectedReport& m);
// Unknown process actions are dropped.
FaultControlMessage from_wire(const msg::FaultControl& m);

// Whether a body or command can be used at all (no NaN, no infinity).
bool finite(const BodyState& body);


}  // namespace erc::wire
