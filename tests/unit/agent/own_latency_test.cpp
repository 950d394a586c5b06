#include "agent/own_latency.h"

#include <gtest/gtest.h>

namespace erc::agent {
namespace {

// On time: the command of step k is held for the integration of step k, into the odometry of
// k + 1. No delay, nothing pending.
TEST(OwnLatency, OnTimeNoDelay) {
  OwnLatency l;
  for (std::int64_t k = 0; k < 10; ++k) {
    l.measured(k, k - 1);
    l.sent(k, Vec3(1, 0, 0));
  }
  EXPECT_EQ(l.command_delay_steps(), 0);
  EXPECT_TRUE(l.pending(9, 9, 0.05, 2.0).accelerations.empty());
}

// Odometry 2 steps late and commands 1 step late: the command of step t is held for the
// integration of t + 1. Deciding at t on the odometry of t - 2, the world integrates three times
// with the commands before it (of t - 3, t - 2, t - 1) until the new one takes effect.
TEST(OwnLatency, MeasuresTheDelayAndWhatIsPending) {
  OwnLatency l;
  for (std::int64_t t = 0; t < 30; ++t) {
    const std::int64_t o = std::max<std::int64_t>(0, t - 2);
    l.measured(o, o - 2);  // the integration of o - 1 held the command of o - 2
    l.sent(t, Vec3(static_cast<double>(t) * 0.01, 0, 0));
  }
  EXPECT_EQ(l.command_delay_steps(), 1);
  const OwnLatency::Pending p = l.pending(30, 28, 0.05, 2.0);
  ASSERT_EQ(p.accelerations.size(), 3u);
  EXPECT_DOUBLE_EQ(p.accelerations[0].x(), 0.27);  // the integration of 28: the command of 27
  EXPECT_DOUBLE_EQ(p.accelerations[2].x(), 0.29);
  EXPECT_DOUBLE_EQ(p.velocity_spread_mps(), 0.0);  // the same delay every time: no doubt
  // Odometry that stops coming: the commands sent meanwhile are pending too.
  EXPECT_EQ(l.pending(33, 28, 0.05, 2.0).accelerations.size(), 6u);
}

// Delays that vary: the longest of the recent ones counts, and the commands between the
// shortest and the longest make the spread.
TEST(OwnLatency, TheLongestRecentDelayAndTheSpreadOfWhatMayApply) {
  OwnLatency l;
  for (std::int64_t k = 0; k < 40; ++k) l.sent(k, Vec3(k % 2 == 0 ? 1.0 : -1.0, 0, 0));
  l.measured(10, 8);  // delay 1
  l.measured(11, 7);  // delay 3
  EXPECT_EQ(l.command_delay_steps(), 3);
  const OwnLatency::Pending p = l.pending(12, 12, 0.05, 2.0);
  EXPECT_EQ(p.accelerations.size(), 3u);
  EXPECT_NEAR(p.velocity_spread_mps(), 3 * 2.0 * 0.05, 1e-12);  // +1 against -1 at each
  const Vec3 across(0, 1, 0);
  EXPECT_DOUBLE_EQ(p.velocity_spread_mps(&across), 0.0);  // they differ along x only
  for (int k = 12; k < 12 + OwnLatency::kWindow; ++k) l.measured(k, k - 2);  // delay 1 again
  EXPECT_EQ(l.command_delay_steps(), 1);
}

// A robot that sent nothing for a while (paused): that the world still held its last command is
// no latency (the world held it, or braked), and the loop stays on time.
TEST(OwnLatency, HoldingTheNewestCommandIsNoDelay) {
  OwnLatency l;
  for (std::int64_t k = 0; k <= 320; ++k) {
    l.measured(k, k - 1);
    l.sent(k, Vec3(1, 0, 0));
  }
  l.measured(360, 320);  // resumed: the world's last integration held the command of 320
  EXPECT_EQ(l.command_delay_steps(), 0);
  l.sent(360, Vec3(0, 0, 0));
  l.measured(362, 320);  // but the command of 360 had not arrived for the integration of 361
  EXPECT_EQ(l.command_delay_steps(), 2);
}

}  // namespace
}  // namespace erc::agent
