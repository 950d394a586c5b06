#include "world/command_inbox.h"

#include <gtest/gtest.h>

#include <limits>

namespace erc::world {
namespace {

using std::chrono::milliseconds;
using Clock = CommandInbox::Clock;

// Robots 3, 5 and 8 (indices 0, 1, 2); tau 0.1 s; lost after 0.5 s of silence; realtime at
// twice the wall clock.
Scenario three_robots() {
  return load_scenario_text(
      "robots:\n"
      "  radius_m: 0.3\n"
      "  list: [{id: 3, start: [0, 2, 0]}, {id: 5, start: [0, 4, 0]}, {id: 8, start: [0, 6, 0]}]\n"
      "task: {shape: line, spacing_m: 1.0}\n"
      "map: {arena: {x: [-1, 5], y: [0, 8]}}\n"
      "goal: {x: 1.0}\n"
      "time: {step_s: 0.1, limit_s: 10.0}\n"
      "run: {agent_timeout_s: 0.5, time_scale: 2.0}\n",
      "test.yaml");
}

CommandInbox::Command command(int robot, std::int64_t step, std::uint64_t seq, std::uint64_t incarnation = 7) {
  CommandInbox::Command c;
  c.robot_id = robot;
  c.step = step;
  c.incarnation = incarnation;
  c.seq = seq;
  c.input.acceleration = Vec3(static_cast<double>(step), 0, 0);
  return c;
}

// From its robot's participant, with the sensors of step 1000 out.
CommandInbox::Taken take(CommandInbox& inbox, const CommandInbox::Command& c, Clock::time_point now) {
  return inbox.take(c, true, 1000, now);
}

// Before the robot's newest command is looked at: the content, the sender, and a step whose
// sensors are out. A refused command leaves nothing behind.
TEST(CommandInbox, RefusesBadContentOtherSendersAndFutureSteps) {
  CommandInbox inbox(three_robots());
  const Clock::time_point t0{};
  EXPECT_EQ(take(inbox, command(4, 0, 1), t0).refused, checks::Reason::kUnknownRobot);
  CommandInbox::Command nan = command(3, 0, 1);
  nan.input.kappa = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(take(inbox, nan, t0).refused, checks::Reason::kNonFinite);
  EXPECT_EQ(inbox.take(command(3, 0, 1), false, 0, t0).refused, checks::Reason::kWrongSender);
  EXPECT_EQ(inbox.take(command(3, 6, 1), true, 5, t0).refused, checks::Reason::kFutureStep);
  EXPECT_EQ(inbox.never_heard(), (std::vector<int>{3, 5, 8}));
  EXPECT_FALSE(inbox.take(command(3, 5, 1), true, 5, t0).refused);
  EXPECT_EQ(inbox.never_heard(), (std::vector<int>{5, 8}));
}

TEST(CommandInbox, KeepsNewerCommandsAndRefusesPastStepsAndOldSequences) {
  CommandInbox inbox(three_robots());
  const Clock::time_point t0{};
  EXPECT_FALSE(take(inbox, command(3, 4, 10), t0).refused);
  EXPECT_EQ(take(inbox, command(3, 3, 11), t0).refused, checks::Reason::kPastStep);  // late
  EXPECT_EQ(take(inbox, command(3, 4, 10), t0).refused, checks::Reason::kOldSequence);  // a duplicate
  EXPECT_EQ(take(inbox, command(3, 5, 9), t0).refused, checks::Reason::kOldSequence);   // reordered
  EXPECT_FALSE(take(inbox, command(3, 4, 11), t0).refused);  // the same step again, newer
  EXPECT_EQ(inbox.lockstep_commands(4)[0].acceleration.x(), 4.0);
}

// A restarted agent: another incarnation, its seq from 1 again; an old agent's late command (its
// step behind) is refused.
TEST(CommandInbox, AnotherIncarnationIsANewAgent) {
  CommandInbox inbox(three_robots());
  const Clock::time_point t0{};
  const CommandInbox::Taken first = take(inbox, command(5, 0, 1, 7), t0);
  EXPECT_FALSE(first.refused);
  EXPECT_FALSE(first.new_agent);  // the first agent of the robot
  EXPECT_FALSE(take(inbox, command(5, 20, 40, 7), t0).new_agent);
  const CommandInbox::Taken restarted = take(inbox, command(5, 30, 1, 9), t0);
  EXPECT_FALSE(restarted.refused);
  EXPECT_TRUE(restarted.new_agent);
  EXPECT_EQ(take(inbox, command(5, 21, 41, 7), t0).refused, checks::Reason::kPastStep);
}

// A refused first command leaves the robot unheard: the realtime start still waits for it.
TEST(CommandInbox, NeverHeardUntilACommandIsKept) {
  CommandInbox inbox(three_robots());
  EXPECT_EQ(inbox.never_heard(), (std::vector<int>{3, 5, 8}));
  take(inbox, command(5, 0, 1), Clock::time_point{});
  EXPECT_EQ(take(inbox, command(8, 0, 0, 0), Clock::time_point{}).refused, checks::Reason::kOldSequence);
  EXPECT_EQ(inbox.never_heard(), (std::vector<int>{3, 8}));
}

// Lockstep: the world waits for every robot not lost; a lost robot's and a missing robot's
// commands are applied aged by the steps since theirs.
TEST(CommandInbox, LockstepWaitsForTheRobotsNotLost) {
  CommandInbox inbox(three_robots());
  const Clock::time_point t0{};
  EXPECT_EQ(inbox.missing(0), (std::vector<int>{0, 1, 2}));
  for (int id : {3, 5, 8}) take(inbox, command(id, 0, 1), t0);
  EXPECT_TRUE(inbox.missing(0).empty());
  take(inbox, command(3, 1, 2), t0);
  take(inbox, command(5, 1, 2), t0);
  EXPECT_EQ(inbox.missing(1), (std::vector<int>{2}));
  inbox.set_lost(2, true, t0);
  EXPECT_TRUE(inbox.any_lost());
  EXPECT_TRUE(inbox.missing(1).empty());
  EXPECT_EQ(inbox.missing(2), (std::vector<int>{0, 1}));
  const std::vector<ControlInput> c = inbox.lockstep_commands(3);
  ASSERT_EQ(c.size(), 3u);
  EXPECT_DOUBLE_EQ(c[0].age_s, 0.2);  // step 1's command at step 3
  EXPECT_DOUBLE_EQ(c[2].age_s, 0.3);
  EXPECT_EQ(inbox.lockstep_commands(1)[0].age_s, 0.0);  // the step's own
  EXPECT_EQ(inbox.lockstep_commands(0)[0].age_s, 0.0);  // a later step's is not older than 0
}

// A lost robot is back with the first command that arrives after it was declared lost, not with
// one that was in before.
TEST(CommandInbox, BackWithTheFirstCommandAfterTheLoss) {
  CommandInbox inbox(three_robots());
  const Clock::time_point t0{};
  for (int id : {3, 5, 8}) take(inbox, command(id, 0, 1), t0);
  inbox.set_lost(1, true, t0 + milliseconds(500));
  EXPECT_TRUE(inbox.back().empty());
  take(inbox, command(5, 1, 2), t0 + milliseconds(500));  // not after the loss
  EXPECT_TRUE(inbox.back().empty());
  take(inbox, command(5, 2, 3), t0 + milliseconds(501));
  EXPECT_EQ(inbox.back(), (std::vector<int>{1}));
  inbox.set_lost(1, false, t0 + milliseconds(600));
  EXPECT_TRUE(inbox.back().empty());
  EXPECT_FALSE(inbox.any_lost());
}

// Realtime: a command's age is the lesser of the world's steps since it arrived and the wall time
// since then (times the time scale); a robot silent for longer than the agent timeout is silent,
// one lost is left out of the counts.
TEST(CommandInbox, RealtimeAgesSilentRobotsAndCounts) {
  CommandInbox inbox(three_robots());
  const Clock::time_point t0{};
  inbox.set_world_step(10);
  for (int id : {3, 5, 8}) take(inbox, command(id, 10, 1), t0);
  inbox.set_world_step(12);
  take(inbox, command(5, 12, 2), t0 + milliseconds(300));
  inbox.set_world_step(13);
  CommandInbox::Tick tick = inbox.realtime_tick(t0 + milliseconds(400));
  ASSERT_EQ(tick.commands.size(), 3u);
  EXPECT_DOUBLE_EQ(tick.commands[0].age_s, 0.3);  // 3 steps of 0.1 s, less than 0.4 s x 2
  EXPECT_DOUBLE_EQ(tick.commands[1].age_s, 0.1);  // 1 step, less than 0.1 s x 2
  EXPECT_EQ(tick.applied, 3);
  EXPECT_EQ(tick.late, 3);  // none is for step 13
  EXPECT_TRUE(tick.silent.empty());
  tick = inbox.realtime_tick(t0 + milliseconds(501));
  EXPECT_EQ(tick.silent, (std::vector<int>{0, 2}));  // 5 was heard 201 ms ago
  inbox.set_lost(0, true, t0 + milliseconds(501));
  tick = inbox.realtime_tick(t0 + milliseconds(502));
  EXPECT_EQ(tick.applied, 2);
  EXPECT_EQ(tick.silent, (std::vector<int>{2}));
  EXPECT_TRUE(tick.back.empty());
  take(inbox, command(3, 13, 2), t0 + milliseconds(503));
  take(inbox, command(8, 13, 2), t0 + milliseconds(503));
  tick = inbox.realtime_tick(t0 + milliseconds(504));
  EXPECT_EQ(tick.back, (std::vector<int>{0}));
  EXPECT_EQ(tick.applied, 2);
  EXPECT_EQ(tick.late, 1);  // 8's is for step 13, 5's for step 12
}

}  // namespace
}  // namespace erc::world
