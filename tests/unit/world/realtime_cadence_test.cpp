#include "world/realtime_cadence.h"

#include <gtest/gtest.h>

namespace erc::world {
namespace {

using std::chrono::milliseconds;
using Clock = RealtimeCadence::Clock;

TEST(RealtimeCadence, OnTimeTicksArePeriodApart) {
  const Clock::time_point t0{};
  RealtimeCadence c(t0, milliseconds(50));
  EXPECT_EQ(c.next_due(t0 + milliseconds(3)), t0 + milliseconds(50));
  EXPECT_EQ(c.next_due(t0 + milliseconds(52)), t0 + milliseconds(100));
  EXPECT_EQ(c.stalls(), 0);
}

// Late by less than a period: the next tick keeps its time, so the cadence catches up.
TEST(RealtimeCadence, ATickLessThanAPeriodLateIsCaughtUp) {
  const Clock::time_point t0{};
  RealtimeCadence c(t0, milliseconds(50));
  EXPECT_EQ(c.next_due(t0 + milliseconds(95)), t0 + milliseconds(50));  // due already: at once
  EXPECT_EQ(c.next_due(t0 + milliseconds(97)), t0 + milliseconds(100));
  EXPECT_EQ(c.stalls(), 0);
  EXPECT_EQ(c.behind(), Clock::duration::zero());
}

// The world stopped for 230 ms after a tick: the four ticks it missed are not run back to back;
// the next is at once and the ones after it a period apart from then.
TEST(RealtimeCadence, AStallStartsTheCadenceAgain) {
  const Clock::time_point t0{};
  RealtimeCadence c(t0, milliseconds(50));
  const Clock::time_point resumed = t0 + milliseconds(233);
  EXPECT_EQ(c.next_due(resumed), resumed);
  EXPECT_EQ(c.next_due(resumed + milliseconds(2)), resumed + milliseconds(50));
  EXPECT_EQ(c.next_due(resumed + milliseconds(51)), resumed + milliseconds(100));
  EXPECT_EQ(c.stalls(), 1);
  EXPECT_EQ(c.behind(), milliseconds(183));  // the tick due at 50 ms ran at 233 ms
  c.next_due(resumed + milliseconds(400));
  EXPECT_EQ(c.stalls(), 2);
  EXPECT_EQ(c.behind(), milliseconds(183 + 250));
}

}  // namespace
}  // namespace erc::world
