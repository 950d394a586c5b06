#include "common/wire/cdr_bytes.h"

#include <gtest/gtest.h>

#include <string>

#include "common/wire/wire.h"
#include "idl/erc_msgsPubSubTypes.h"

namespace erc::wire {
namespace {

// What Fast DDS's type support puts into a sample's payload (a zeroed buffer, as it allocates).
template <class PubSub, class WireMessage>
std::string dds_payload(WireMessage m) {
  PubSub type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(&m)());
  EXPECT_TRUE(type.serialize(&m, &payload));
  return std::string(reinterpret_cast<const char*>(payload.data), payload.length);
}

// A message whose fields need padding (octets before doubles, sequences of doubles after counts).
TEST(CdrBytes, AreWhatTheDdsTypeSupportSends) {
  SensorsMessage s;
  s.robot_id = 3;
  s.header = {0x1122334455667788ULL, 9, 42, 123456789};
  s.body.position = Vec3(1.5, -2.25, 0.0);
  s.body.velocity = Vec3(0.5, 0.0, 0.0);
  s.in_range = {0, 1, 4};
  s.range_m = 5.0;
  s.points = {Vec3(1, 2, 3), Vec3(4, 5, 6)};
  s.command_step = 41;
  const std::string bytes = cdr_bytes(to_wire(s));
  EXPECT_EQ(bytes, (dds_payload<msg::SensorsPubSubType>(to_wire(s))));
  EXPECT_EQ(bytes.substr(0, 4), std::string("\x00\x01\x00\x00", 4));  // CDR, little endian

  StatusMessage st;
  st.header = {5, 6, 7, 8};
  st.scenario = "paper-pentagon";
  st.phase = WorldPhase::kRunning;
  st.sim_time_s = 0.7;
  st.collisions.push_back({1.0, 10, CollisionKind::kRobotObstacle, 2, 0, "wall", 0.29});
  st.lost_robots = {4};
  EXPECT_EQ(cdr_bytes(to_wire(st)), (dds_payload<msg::WorldStatusPubSubType>(to_wire(st))));

  CommandMessage c{2, {1, 2, 3, 4}, Vec3(0.1, -0.2, 0.0), Mode::kTailgating, 0.8, 1};
  EXPECT_EQ(cdr_bytes(to_wire(c)), (dds_payload<msg::CommandPubSubType>(to_wire(c))));
}

}  // namespace
}  // namespace erc::wire
