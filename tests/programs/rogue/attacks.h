// The samples erc-rogue sends into a swarm to test the receivers' checks (common/sample_check.h):
// a fixed rotation of kinds, each one a way a sample can be wrong or forged. Pure: the DDS edge
// (erc_rogue.cpp) says what it has seen of the swarm and sends what this makes.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "common/geometry.h"
#include "common/scenario.h"

namespace erc::rogue {

enum class Topic { kState, kCommand, kStatus, kSensors };
const char* topic_name(Topic topic);  // "state", "command", ...

enum class Kind {
  // Broken content: refused whoever sends it.
  kNaN,            // a state with a NaN position
  kInfinity,       // a state with an infinite velocity
  kHugePosition,   // a state 9.2e18 m away
  kHugeVelocity,   // a state 0.5 m from the robot at 1e6 m/s
  kUnknownId,      // a state of a robot the scenario does not have
  kFarFuture,      // a state of step 0xFFFFFFFF
  kAhead,          // a state 50 steps ahead of the swarm
  kCommandNaN,     // a command with a NaN acceleration
  kCommandFuture,  // a command of step 0xFFFFFFFF
  // Plausible content that only the sender gives away: refused because the rogue is not the
  // participant the sample speaks for (sent only by a rogue with an identity of its own).
  kReplay,           // a copy of the robot's newest state
  kOtherIncarnation, // the robot's state as if it had restarted, one step ahead
  kFutureStamp,      // the robot's state, newer seq, stamp INT64_MAX
  kCommand,          // a command for the robot, full acceleration sideways
  kStatusEnded,      // a world status saying the run ended
  kOdometry,         // the robot's sensors with its body 1 m off
  kScan,             // the robot's sensors without any obstacle
};
const char* kind_name(Kind kind);  // "nan", "infinity", ...
// The kinds a rogue sends in turn: all of them, or (impersonating a robot, whose identity the
// receivers then see) the broken ones only, as a robot with a bug would.
std::vector<Kind> kinds(bool impersonating);
// Every kind sent on one of `topics` (a secure swarm's member may write only its own topics).
std::vector<Kind> kinds_on(const std::vector<Topic>& topics);

// What the rogue has seen of the swarm (it reads the states and the status, as anyone can on a
// plain domain).
struct SeenState {
  std::uint64_t incarnation = 0, seq = 0;
  std::int64_t step = 0, stamp_ns = 0;
  Vec3 position = Vec3::Zero(), velocity = Vec3::Zero();
};
struct Sight {
  std::int64_t step = 0;  // the world's newest
  std::map<int, SeenState> states;  // by robot id, the newest
};

struct Attack {
  Kind kind = Kind::kNaN;
  Topic topic = Topic::kState;
  int robot_id = 0;
  std::uint64_t incarnation = 0, seq = 0;
  std::int64_t step = 0, stamp_ns = 0;
  Vec3 position = Vec3::Zero(), velocity = Vec3::Zero(), acceleration = Vec3::Zero();
  double kappa = 1.0;
  int leader = -1;
};

// The i-th attack: kind i of `rotation` (in turn), about robot `about`, or the robots in turn
// (each for a whole rotation). `rogue_incarnation` marks the rogue's own samples, numbered per
// topic in `seq` (replays and forged stamps carry the robot's own numbers instead).
Attack make_attack(const Scenario& scenario, const Sight& sight, std::uint64_t i, const std::vector<Kind>& rotation,
                   std::optional<int> about, std::uint64_t rogue_incarnation, std::map<Topic, std::uint64_t>& seq);

// --as-robot and --about (-1: not given) name robots of the scenario. Throws
// std::invalid_argument naming the flag, the scenario's ids and the one found.
void check_robot_flags(const Scenario& scenario, int as_robot, int about);

// The samples sent, as erc-rogue reports them: in all, by topic, by kind, per robot's sensors.
struct Tally {
  std::uint64_t sent = 0;
  std::map<std::string, std::uint64_t> by_topic, by_kind;
  std::map<int, std::uint64_t> sensors;  // by robot id

  void count(const Attack& a);
  // One JSON object: {"sender": ..., "sent": N, "by_topic": {...}, "by_kind": {...}, "sensors": {...}}.
  std::string json(const std::string& sender) const;
};

}  // namespace erc::rogue
