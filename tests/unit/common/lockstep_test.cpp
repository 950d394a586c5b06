#include "common/lockstep.h"

#include <gtest/gtest.h>

namespace erc {
namespace {

TEST(LockstepSchedule, SimultaneousEveryoneSeesStepK) {
  const LockstepSchedule s(UpdateOrder::kSimultaneous, {3, 1, 2});
  EXPECT_EQ(s.decision_order(), (std::vector<int>{1, 2, 3}));
  EXPECT_EQ(s.peer_step_seen(2, 1, 10), 10);
  EXPECT_EQ(s.peer_step_seen(2, 3, 10), 10);
  EXPECT_FALSE(s.predicts_next_state());
  EXPECT_FALSE(s.state_before_command(1));  // every state came from odometry, before the command
  EXPECT_EQ(s.command_step_awaited(10), 10);
}

TEST(LockstepSchedule, SequentialEarlierIdsAreSeenAtTheNextStep) {
  const LockstepSchedule s(UpdateOrder::kSequential, {3, 1, 2});
  EXPECT_EQ(s.peer_step_seen(2, 1, 10), 11);
  EXPECT_EQ(s.peer_step_seen(2, 3, 10), 10);
  EXPECT_EQ(s.peer_step_seen(1, 3, 0), 0);
  EXPECT_TRUE(s.predicts_next_state());
  EXPECT_EQ(s.command_step_awaited(10), 10);
  // Later robots wait for the state; the world waits for the last robot's command.
  EXPECT_TRUE(s.state_before_command(1));
  EXPECT_TRUE(s.state_before_command(2));
  EXPECT_FALSE(s.state_before_command(3));
}

}  // namespace
}  // namespace erc
