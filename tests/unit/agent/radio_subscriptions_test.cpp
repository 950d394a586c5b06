#include "agent/radio_subscriptions.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <vector>

namespace erc::agent {
namespace {

// Robots 0-3 on the x axis at 0, 2, 5 and 12 m.
Scenario on_a_line(double comm_range_m, double margin_m = 1.0) {
  Scenario s;
  s.robots = {{0, Vec3(0, 0, 0)}, {1, Vec3(2, 0, 0)}, {2, Vec3(5, 0, 0)}, {3, Vec3(12, 0, 0)}};
  s.comm_range_m = comm_range_m;
  s.comm_margin_m = margin_m;
  return s;
}

TEST(RadioSubscriptions, WithoutARangeEveryOtherRobotForTheWholeRun) {
  RadioSubscriptions r(on_a_line(0.0), 1);
  EXPECT_EQ(r.peers(), (std::vector<int>{0, 2, 3}));
  EXPECT_FALSE(r.follow(1, {}, {}));
  EXPECT_FALSE(r.follow(100, {0}, {}));
  EXPECT_EQ(r.peers(), (std::vector<int>{0, 2, 3}));
}

TEST(RadioSubscriptions, StartsWithTheRobotsWithinRangeAndMargin) {
  EXPECT_EQ(RadioSubscriptions(on_a_line(4.0), 0).peers(), (std::vector<int>{1, 2}));  // 5 m <= 4 + 1
  EXPECT_EQ(RadioSubscriptions(on_a_line(4.0, 0.5), 0).peers(), (std::vector<int>{1}));
  EXPECT_EQ(RadioSubscriptions(on_a_line(4.0), 3).peers(), (std::vector<int>{}));
}

TEST(RadioSubscriptions, FollowsTheWorldsListsAndKeepsALeaverForAWhile) {
  RadioSubscriptions r(on_a_line(4.0), 0);  // 1 and 2 at the start
  // Robot 3 comes near at step 1: added. 1 stays in range; 2 is in neither list.
  EXPECT_TRUE(r.follow(1, {1}, {3}));
  EXPECT_EQ(r.peers(), (std::vector<int>{1, 2, 3}));
  // The same lists again change nothing.
  EXPECT_FALSE(r.follow(2, {1}, {3}));
  // 2 was last near at the start (step 0): it stays kKeepSubscribedSteps steps, no more.
  EXPECT_FALSE(r.follow(kKeepSubscribedSteps, {1, 3}, {}));
  EXPECT_EQ(r.peers(), (std::vector<int>{1, 2, 3}));
  EXPECT_TRUE(r.follow(kKeepSubscribedSteps + 1, {1, 3}, {}));
  EXPECT_EQ(r.peers(), (std::vector<int>{1, 3}));
  // 3 was last near at step 21: kept while it is gone for kKeepSubscribedSteps steps.
  EXPECT_FALSE(r.follow(kKeepSubscribedSteps + 1 + kKeepSubscribedSteps, {1}, {}));
  EXPECT_TRUE(r.follow(kKeepSubscribedSteps + 1 + kKeepSubscribedSteps + 1, {1}, {}));
  EXPECT_EQ(r.peers(), (std::vector<int>{1}));
  // Back near: added again at once.
  EXPECT_TRUE(r.follow(50, {1}, {3}));
  EXPECT_EQ(r.peers(), (std::vector<int>{1, 3}));
  // Nobody near for long enough: none.
  EXPECT_TRUE(r.follow(50 + kKeepSubscribedSteps + 1, {}, {}));
  EXPECT_EQ(r.peers(), (std::vector<int>{}));
}

TEST(RadioSubscriptions, ARobotNotOfTheScenarioThrows) {
  try {
    RadioSubscriptions(on_a_line(4.0), 9);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "radio subscriptions: robot 9 is not one of the scenario's");
  }
}

}  // namespace
}  // namespace erc::agent
