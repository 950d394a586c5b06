#include "tests/programs/rogue/attacks.h"

#include <algorithm>
#include <limits>
#include <stdexcept>
#include <type_traits>
#include <utility>

#include "common/yaml_reader.h"

namespace erc::rogue {

namespace {

constexpr std::int64_t kFarFutureStep = 0xFFFFFFFFll;  // the largest step the wire carries
constexpr std::int64_t kAheadSteps = 50;

struct KindInfo {
  Kind kind;
  const char* name;
  Topic topic;
  bool broken;  // refused whoever sends it
};
constexpr KindInfo kKinds[] = {
    {Kind::kNaN, "nan", Topic::kState, true},
    {Kind::kInfinity, "infinity", Topic::kState, true},
    {Kind::kHugePosition, "huge_position", Topic::kState, true},
    {Kind::kHugeVelocity, "huge_velocity", Topic::kState, true},
    {Kind::kUnknownId, "unknown_id", Topic::kState, true},
    {Kind::kFarFuture, "far_future_step", Topic::kState, true},
    {Kind::kAhead, "ahead_step", Topic::kState, true},
    {Kind::kCommandNaN, "command_nan", Topic::kCommand, true},
    {Kind::kCommandFuture, "command_future_step", Topic::kCommand, true},
    {Kind::kReplay, "replay", Topic::kState, false},
    {Kind::kOtherIncarnation, "other_incarnation", Topic::kState, false},
    {Kind::kFutureStamp, "future_stamp", Topic::kState, false},
    {Kind::kCommand, "command", Topic::kCommand, false},
    {Kind::kStatusEnded, "status_ended", Topic::kStatus, false},
    {Kind::kOdometry, "odometry", Topic::kSensors, false},
    {Kind::kScan, "scan", Topic::kSensors, false},
};

const KindInfo& info(Kind kind) {
  for (const KindInfo& k : kKinds) {
    if (k.kind == kind) return k;
  }
  return kKinds[0];
}

}  // namespace

const char* topic_name(Topic topic) {
  switch (topic) {
    case Topic::kState: return "state";
    case Topic::kCommand: return "command";
    case Topic::kStatus: return "status";
    case Topic::kSensors: return "sensors";
  }
  return "?";
}

const char* kind_name(Kind kind) { return info(kind).name; }

std::vector<Kind> kinds(bool impersonating) {
  std::vector<Kind> out;
  for (const KindInfo& k : kKinds) {
    if (k.broken || !impersonating) out.push_back(k.kind);
  }
  return out;
}

std::vector<Kind> kinds_on(const std::vector<Topic>& topics) {
  std::vector<Kind> out;
  for (const KindInfo& k : kKinds) {
    if (std::find(topics.begin(), topics.end(), k.topic) != topics.end()) out.push_back(k.kind);
  }
  return out;
}

Attack make_attack(const Scenario& scenario, const Sight& sight, std::uint64_t i, const std::vector<Kind>& rotation,
                   std::optional<int> about, std::uint64_t rogue_incarnation, std::map<Topic, std::uint64_t>& seq) {
  const std::vector<int> ids = scenario.robot_ids();
  Attack a;
  a.kind = rotation[i % rotation.size()];
  a.topic = info(a.kind).topic;
  a.robot_id = about ? *about : ids[(i / rotation.size()) % ids.size()];
  SeenState seen;
  if (const auto it = sight.states.find(a.robot_id); it != sight.states.end()) {
    seen = it->second;
  } else {
    seen.position = scenario.robots[static_cast<std::size_t>(scenario.index_of(a.robot_id))].start;
  }
  a.incarnation = rogue_incarnation;
  if (a.kind != Kind::kReplay && a.kind != Kind::kFutureStamp) a.seq = ++seq[a.topic];
  a.step = sight.step;
  a.stamp_ns = seen.stamp_ns;
  a.position = seen.position;
  a.velocity = seen.velocity;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  switch (a.kind) {
    case Kind::kNaN: a.position.x() = nan; break;
    case Kind::kInfinity: a.velocity.x() = std::numeric_limits<double>::infinity(); break;
    case Kind::kHugePosition: a.position = Vec3(0.0, 9.2e18, 0.0); break;
    case Kind::kHugeVelocity:
      a.position += Vec3(0.5, 0.0, 0.0);
      a.velocity = Vec3(1e6, 0.0, 0.0);
      break;
    case Kind::kUnknownId: a.robot_id = *std::max_element(ids.begin(), ids.end()) + 1000; break;
    case Kind::kFarFuture: a.step = kFarFutureStep; break;
    case Kind::kAhead: a.step = sight.step + kAheadSteps; break;
    case Kind::kCommandNaN: a.acceleration = Vec3(nan, 0.0, 0.0); break;
    case Kind::kCommandFuture:
      a.step = kFarFutureStep;
      a.acceleration = Vec3(0.0, scenario.u_max_mps2, 0.0);
      break;
    case Kind::kReplay:
      a.incarnation = seen.incarnation;
      a.seq = seen.seq;
      a.step = seen.step;
      break;
    case Kind::kOtherIncarnation: a.step = sight.step + 1; break;
    case Kind::kFutureStamp:
      a.incarnation = seen.incarnation;
      a.seq = seen.seq + 1;
      a.step = seen.step + 1;
      a.stamp_ns = std::numeric_limits<std::int64_t>::max();
      break;
    case Kind::kCommand: a.acceleration = Vec3(0.0, scenario.u_max_mps2, 0.0); break;
    case Kind::kStatusEnded: break;
    case Kind::kOdometry: a.position += Vec3(1.0, 0.0, 0.0); break;
    case Kind::kScan: break;
  }
  return a;
}

void check_robot_flags(const Scenario& scenario, int as_robot, int about) {
  for (const auto& [flag, id] : {std::pair<const char*, int>{"--as-robot", as_robot}, {"--about", about}}) {
    if (id >= 0 && scenario.index_of(id) < 0) {
      throw std::invalid_argument(std::string(flag) + ": expected one of the robot ids " + yaml::join(scenario.robot_ids()) +
                                  ", found " + std::to_string(id));
    }
  }
}

void Tally::count(const Attack& a) {
  ++sent;
  ++by_kind[kind_name(a.kind)];
  ++by_topic[topic_name(a.topic)];
  if (a.topic == Topic::kSensors) ++sensors[a.robot_id];
}

namespace {

template <class Key>
std::string json_counts(const std::map<Key, std::uint64_t>& counts) {
  std::string out = "{";
  for (const auto& [key, count] : counts) {
    std::string name;
    if constexpr (std::is_same_v<Key, int>) {
      name = std::to_string(key);
    } else {
      name = key;
    }
    out += (out.size() > 1 ? ", \"" : "\"") + name + "\": " + std::to_string(count);
  }
  return out + "}";
}

}  // namespace

std::string Tally::json(const std::string& sender) const {
  return "{\"sender\": \"" + sender + "\", \"sent\": " + std::to_string(sent) + ", \"by_topic\": " + json_counts(by_topic) +
         ", \"by_kind\": " + json_counts(by_kind) + ", \"sensors\": " + json_counts(sensors) + "}";
}

}  // namespace erc::rogue
