#include "agent/own_latency.h"

#include <gtest/gtest.h>

namespace erc::agent {
namespace {

// On time: the command decided on the odometry of step k is held for the integration of step k,
// into the odometry of k + 1. No delay, nothing pending.
TEST(OwnLatency, OnTimeNoDelay) {
  OwnLatency l;
  for (std::int64_t k = 0; k < 10; ++k) {
    l.measured(k, k - 1);
    l.sent(k, k, Vec3(1, 0, 0));
  }
  EXPECT_EQ(l.delay_steps(), 0);
  EXPECT_TRUE(l.pending(9, 0.05, 2.0).accelerations.empty());
}

// Odometry 2 steps late and commands 1 step late: the command of step t, decided on the
// odometry of t - 2, is held for the integration of t + 1: 3 steps after its odometry. Until
// the next one takes effect the world applies the three before it, in order.
TEST(OwnLatency, MeasuresTheDelayAndWhatIsPending) {
  OwnLatency l;
  for (std::int64_t t = 0; t < 30; ++t) {
    const std::int64_t o = std::max<std::int64_t>(0, t - 2);
    l.measured(o, o - 2);  // the integration of o - 1 held the command of o - 2
    l.sent(t, o, Vec3(static_cast<double>(t) * 0.01, 0, 0));
  }
  EXPECT_EQ(l.delay_steps(), 3);
  const OwnLatency::Pending p = l.pending(27, 0.05, 2.0);  // the odometry at t = 29
  ASSERT_EQ(p.accelerations.size(), 3u);
  EXPECT_DOUBLE_EQ(p.accelerations[0].x(), 0.26);  // the integration of 27: the command of 26
  EXPECT_DOUBLE_EQ(p.accelerations[2].x(), 0.28);
  EXPECT_DOUBLE_EQ(p.velocity_spread_mps, 0.0);  // the same delay every time: no doubt
}

// Delays that vary: the longest of the recent ones counts, and the commands between the
// shortest and the longest make the spread.
TEST(OwnLatency, TheLongestRecentDelayAndTheSpreadOfWhatMayApply) {
  OwnLatency l;
  for (std::int64_t k = 0; k < 40; ++k) l.sent(k, k, Vec3(k % 2 == 0 ? 1.0 : -1.0, 0, 0));
  l.measured(10, 8);  // delay 1
  l.measured(11, 7);  // delay 3
  EXPECT_EQ(l.delay_steps(), 3);
  const OwnLatency::Pending p = l.pending(12, 0.05, 2.0);
  EXPECT_EQ(p.accelerations.size(), 3u);
  EXPECT_NEAR(p.velocity_spread_mps, 3 * 2.0 * 0.05, 1e-12);  // +1 against -1 at each
  for (int k = 12; k < 12 + OwnLatency::kWindow; ++k) l.measured(k, k - 2);  // delay 1 again
  EXPECT_EQ(l.delay_steps(), 1);
}

}  // namespace
}  // namespace erc::agent
