// When erc-monitor prints, records and leaves: the dashboard, --once, --json, the timeout.
#include "tools/monitor/session.h"

#include <gtest/gtest.h>

namespace erc::monitor {
namespace {

using Refresh = Session::Refresh;

std::string text(const Refresh& r) {
  return std::string(r.print_json ? "print " : "") + (r.write_csv ? "csv " : "") + (r.leave ? "leave " : "") +
         (r.no_swarm ? "no-swarm" : "");
}

TEST(MonitorSession, TheDashboardRecordsWhatItSeesUntilItsTimeAfterTheEnd) {
  Session s({Output::kDashboard, 0.5, 10.0, 3.0});
  EXPECT_EQ(s.period_s(), 0.1);  // the keys are read at least ten times a second
  EXPECT_EQ(text(s.refresh(1.0, false, false)), "");
  EXPECT_EQ(text(s.refresh(20.0, false, false)), "");  // no timeout: it waits for q
  EXPECT_EQ(text(s.refresh(21.0, true, false)), "csv ");
  EXPECT_EQ(text(s.refresh(22.0, true, true)), "csv ");
  EXPECT_EQ(text(s.refresh(24.9, true, true)), "csv ");
  EXPECT_EQ(text(s.refresh(25.0, true, true)), "leave ");
  Session stays({Output::kDashboard, 0.1, 10.0, -1.0});
  stays.refresh(1.0, true, true);
  EXPECT_EQ(text(stays.refresh(100.0, true, true)), "csv ");
}

TEST(MonitorSession, OnceASnapshotAMomentAfterTheSwarmIsFirstSeen) {
  Session s({Output::kOnce, 2.0, 10.0, -1.0});
  EXPECT_EQ(s.period_s(), 2.0);
  EXPECT_EQ(text(s.refresh(0.5, false, false)), "");
  EXPECT_EQ(text(s.refresh(3.0, true, false)), "");
  EXPECT_EQ(text(s.refresh(3.9, true, false)), "");
  EXPECT_EQ(text(s.refresh(4.0, true, false)), "print csv leave ");  // at most 1 s after
  Session quick({Output::kOnce, 0.2, 10.0, -1.0});
  quick.refresh(3.0, true, false);
  EXPECT_EQ(text(quick.refresh(3.2, true, false)), "print csv leave ");
}

TEST(MonitorSession, JsonALinePerIntervalUntilTheEnd) {
  Session s({Output::kJson, 1.0, 10.0, -1.0});
  EXPECT_EQ(text(s.refresh(1.0, false, false)), "");
  EXPECT_EQ(text(s.refresh(2.0, true, false)), "print csv ");
  EXPECT_EQ(text(s.refresh(3.0, true, true)), "print csv leave ");
}

TEST(MonitorSession, NoSwarmWithinTheTimeout) {
  for (const Output output : {Output::kOnce, Output::kJson}) {
    Session s({output, 1.0, 10.0, -1.0});
    EXPECT_EQ(text(s.refresh(10.0, false, false)), "");
    EXPECT_EQ(text(s.refresh(10.5, false, false)), "leave no-swarm");
  }
}

}  // namespace
}  // namespace erc::monitor
