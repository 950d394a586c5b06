#include "agent/agent_inputs.h"

#include <gtest/gtest.h>

#include <limits>
#include <vector>

namespace erc::agent {
namespace {

using checks::Reason;

const checks::Sender kWorld{ids::Identity{ids::Role::kWorld, -1}};
const checks::Sender kTool{ids::Identity{ids::Role::kTool, -1}};
checks::Sender robot(int id) { return {ids::Identity{ids::Role::kRobot, id}}; }

Scenario three_robots(ClockMode clock = ClockMode::kLockstep, double comm_range_m = 0.0) {
  Scenario s;
  s.robots = {{0, Vec3(0, 0, 0)}, {1, Vec3(1, 0, 0)}, {2, Vec3(2, 0, 0)}};
  s.step_s = 0.05;
  s.run.clock = clock;
  s.comm_range_m = comm_range_m;
  return s;
}

PeerSample state_of(int id, std::int64_t step, std::uint64_t seq = 1, std::uint64_t incarnation = 1) {
  PeerSample s;
  s.id = id;
  s.incarnation = incarnation;
  s.seq = seq;
  s.step = step;
  return s;
}

Sensors sensors_of(std::int64_t step, std::vector<int> in_range = {}) {
  Sensors s;
  s.step = step;
  s.in_range = std::move(in_range);
  return s;
}

TEST(AgentInputs, TakesAPeersStateAndSaysWhenItRestarted) {
  AgentInputs in(three_robots(), 0);
  AgentInputs::StateVerdict v = in.take_state(state_of(1, 0), robot(1), 0.0);
  EXPECT_TRUE(v.taken);
  EXPECT_FALSE(v.restarted);  // heard for the first time
  EXPECT_FALSE(v.refused);
  EXPECT_EQ(in.peers().latest(1)->step, 0);
  v = in.take_state(state_of(1, 1, 1, 2), robot(1), 0.1);
  EXPECT_TRUE(v.taken);
  EXPECT_TRUE(v.restarted);
}

TEST(AgentInputs, RefusesAStateForTheFirstReasonInOrder) {
  AgentInputs in(three_robots(), 0);
  PeerSample bad = state_of(1, 0);
  bad.velocity.x() = std::numeric_limits<double>::quiet_NaN();
  // Its content before its sender.
  EXPECT_EQ(in.take_state(bad, kTool, 0.0).refused, Reason::kNonFinite);
  EXPECT_EQ(in.take_state(state_of(7, 0), robot(7), 0.0).refused, Reason::kUnknownRobot);
  EXPECT_EQ(in.take_state(state_of(1, 0), robot(2), 0.0).refused, Reason::kWrongSender);
  // Then the step: at most two steps ahead of the world's newest in lockstep.
  EXPECT_EQ(in.take_state(state_of(1, 3), robot(1), 0.0).refused, Reason::kFutureStep);
  // Then what the peer table holds.
  EXPECT_TRUE(in.take_state(state_of(1, 2), robot(1), 0.0).taken);
  const AgentInputs::StateVerdict again = in.take_state(state_of(1, 2), robot(1), 0.0);
  EXPECT_FALSE(again.taken);
  EXPECT_EQ(again.refused, Reason::kOldSequence);
  EXPECT_EQ(in.take_state(state_of(1, 1, 5, 0), robot(1), 0.0).refused, Reason::kStaleIncarnation);
  // Another participant speaking for this robot.
  EXPECT_EQ(in.take_state(state_of(0, 0), robot(0), 0.0).refused, Reason::kWrongSender);
  EXPECT_EQ(in.peers().latest(1)->step, 2);
}

TEST(AgentInputs, RealtimeWithARangeIgnoresStatesFromOutOfRange) {
  AgentInputs realtime(three_robots(ClockMode::kRealtime, 5.0), 0);
  // In range of nobody until the first sensors say.
  AgentInputs::StateVerdict v = realtime.take_state(state_of(1, 0), robot(1), 0.0);
  EXPECT_FALSE(v.taken);
  EXPECT_FALSE(v.refused);
  ASSERT_FALSE(realtime.take_sensors(sensors_of(0, {1}), 0, 3.0, kWorld));
  realtime.hear_in_range();
  EXPECT_TRUE(realtime.take_state(state_of(1, 0), robot(1), 0.0).taken);
  EXPECT_FALSE(realtime.take_state(state_of(2, 0), robot(2), 0.0).taken);
  // Lockstep takes them all: its drive filters per step.
  AgentInputs lockstep(three_robots(ClockMode::kLockstep, 5.0), 0);
  EXPECT_TRUE(lockstep.take_state(state_of(2, 0), robot(2), 0.0).taken);
  EXPECT_EQ(lockstep.peers().audible_ids(), std::vector<int>{});
}

TEST(AgentInputs, TakesSensorsForThisRobotFromTheWorldInStepOrder) {
  AgentInputs in(three_robots(), 0);
  EXPECT_EQ(in.sensors(), nullptr);
  EXPECT_EQ(in.take_sensors(sensors_of(1), 1, 3.0, kWorld), Reason::kUnknownRobot);  // robot 1's
  EXPECT_EQ(in.take_sensors(sensors_of(1), 0, 3.0, robot(1)), Reason::kWrongSender);
  EXPECT_EQ(in.take_sensors(sensors_of(1), 0, std::numeric_limits<double>::quiet_NaN(), kTool), Reason::kNonFinite);
  EXPECT_EQ(in.sensors_count(), 0u);
  EXPECT_FALSE(in.take_sensors(sensors_of(4), 0, 3.0, kWorld));
  EXPECT_FALSE(in.take_sensors(sensors_of(4), 0, 3.0, kWorld));  // a repeat counts
  EXPECT_EQ(in.take_sensors(sensors_of(3), 0, 3.0, kWorld), Reason::kPastStep);
  EXPECT_EQ(in.sensors()->step, 4);
  EXPECT_EQ(in.sensors_count(), 2u);
  // The world's newest step moves the window of peers' states on.
  EXPECT_TRUE(in.take_state(state_of(1, 6), robot(1), 0.0).taken);
}

TEST(AgentInputs, TakesTheWorldsStatusFromTheWorldOnly) {
  AgentInputs in(three_robots(), 0);
  EXPECT_EQ(in.take_status(0, true, {1}, kTool), Reason::kWrongSender);
  EXPECT_EQ(in.take_status(100000, false, {}, kWorld), Reason::kFutureStep);  // past the run's end
  EXPECT_FALSE(in.ended());
  EXPECT_FALSE(in.take_status(10, false, {1}, kWorld));
  EXPECT_EQ(in.world_lost(), std::vector<int>{1});
  EXPECT_TRUE(in.take_state(state_of(2, 12), robot(2), 0.0).taken);  // the status's step counts too
  EXPECT_FALSE(in.take_status(11, true, {}, kWorld));
  EXPECT_TRUE(in.ended());
  EXPECT_EQ(in.world_lost(), std::vector<int>{});
}

TEST(AgentInputs, DeliveryLeavesOutTheLostAndTheSkipped) {
  AgentInputs in(three_robots(ClockMode::kRealtime), 0);
  ASSERT_FALSE(in.take_sensors(sensors_of(5), 0, 3.0, kWorld));
  EXPECT_TRUE(in.take_state(state_of(1, 5), robot(1), 0.0).taken);
  PeerTable::Delivery d = in.delivery_of(5, {});
  EXPECT_EQ(d.peers, 2);
  EXPECT_EQ(d.delivered, 1);
  ASSERT_FALSE(in.take_status(5, false, {2}, kWorld));
  d = in.delivery_of(5, {});
  EXPECT_EQ(d.peers, 1);
  EXPECT_EQ(d.delivered, 1);
  EXPECT_EQ(in.delivery_of(5, {1}).peers, 0);
  EXPECT_EQ(in.known_peers(7).at(0).age_s, 2 * 0.05);
}

}  // namespace
}  // namespace erc::agent
