#include "world/lockstep_turns.h"

#include <gtest/gtest.h>

#include <stdexcept>

namespace erc::world {
namespace {

using std::chrono::milliseconds;
using Clock = LockstepTurns::Clock;

RunSpec run(double pace = 0.0) {
  RunSpec r;
  r.startup_timeout_s = 30.0;
  r.agent_timeout_s = 0.5;
  r.lockstep_pace = pace;
  return r;
}

// Listeners step only while the world's thread allows it, with neither a stop nor a lost robot
// in the way; a paced run never lets them.
TEST(LockstepTurns, AListenerStepsOnlyWhenOpenNotStoppingAndNoneLost) {
  LockstepTurns t(run());
  EXPECT_FALSE(t.listener_may_step(false, false));  // the start is the world's thread's
  t.open();
  EXPECT_TRUE(t.listener_may_step(false, false));
  EXPECT_FALSE(t.listener_may_step(true, false));
  EXPECT_FALSE(t.listener_may_step(false, true));
  t.close();
  EXPECT_FALSE(t.listener_may_step(false, false));
  LockstepTurns paced(run(2.0));
  paced.open();
  EXPECT_FALSE(paced.listener_may_step(false, false));
}

// The world's thread waits for a step's commands the start-up timeout at the first step, the
// agent timeout later, from when the step's sensors went out; not while a listener is in a step.
TEST(LockstepTurns, TheWorldsThreadWaitsFromTheSensorsUntilItsTimeout) {
  LockstepTurns t(run());
  const Clock::time_point out = Clock::time_point{} + std::chrono::hours(1);
  t.sensors_out(out);
  EXPECT_EQ(t.deadline(0), out + std::chrono::seconds(30));
  EXPECT_EQ(t.deadline(1), out + milliseconds(500));
  const Clock::time_point deadline = t.deadline(1);
  EXPECT_FALSE(t.timed_out(deadline - milliseconds(1), deadline));
  EXPECT_TRUE(t.timed_out(deadline, deadline));
  t.listener_starts();
  EXPECT_FALSE(t.timed_out(deadline + milliseconds(1), deadline));
}

// A step a listener is in, or took meanwhile, is not the world's thread's to take.
TEST(LockstepTurns, AStepAListenerTookIsSeenAsTaken) {
  LockstepTurns t(run());
  t.open();
  const std::uint64_t before = t.listener_steps();
  EXPECT_FALSE(t.listener_took(before));
  t.listener_starts();
  EXPECT_TRUE(t.driving());
  EXPECT_TRUE(t.listener_took(before));
  t.listener_ends(nullptr, false);
  EXPECT_FALSE(t.driving());
  EXPECT_TRUE(t.listener_took(before));
  EXPECT_FALSE(t.listener_took(t.listener_steps()));
  EXPECT_FALSE(t.error());
  EXPECT_FALSE(t.ended());
}

// What ends the listeners' steps: a step that ended the run, or one that threw.
TEST(LockstepTurns, AListenersStepThatEndsTheRunOrThrowsIsKept) {
  LockstepTurns t(run());
  t.listener_starts();
  t.listener_ends(nullptr, true);
  EXPECT_TRUE(t.ended());
  t.listener_starts();
  t.listener_ends(std::make_exception_ptr(std::runtime_error("disk full")), false);
  ASSERT_TRUE(t.error());
  EXPECT_THROW(std::rethrow_exception(t.error()), std::runtime_error);
  EXPECT_EQ(t.listener_steps(), 2u);
}

}  // namespace
}  // namespace erc::world
