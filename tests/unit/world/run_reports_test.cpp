#include "world/run_reports.h"

#include <gtest/gtest.h>

namespace erc::world {
namespace {

faults::LinkCounts sent(std::uint64_t n) {
  faults::LinkCounts c;
  c.sent = n;
  c.delivered = n;
  return c;
}

LinkReport links(int receiver, std::uint64_t incarnation, std::int64_t step, bool final,
                 std::vector<std::pair<int, faults::LinkCounts>> from) {
  return LinkReport{receiver, incarnation, step, final, std::move(from)};
}

// The final link reports are in when every robot not lost has sent one from its newest
// incarnation (the latest step's): an old agent's final report does not count for its successor.
TEST(RunReports, LinksAreFinalWithTheNewestIncarnationsFinalReport) {
  RunReports r({1, 2});
  EXPECT_FALSE(r.links_final({}));
  r.add(links(1, 7, 50, true, {}));
  EXPECT_FALSE(r.links_final({}));
  EXPECT_TRUE(r.links_final({2}));  // robot 2 is lost: not waited for
  r.add(links(2, 4, 40, true, {}));
  EXPECT_TRUE(r.links_final({}));
  r.add(links(1, 9, 80, false, {}));  // robot 1 restarted: its new agent has not finished
  EXPECT_FALSE(r.links_final({}));
  r.add(links(1, 9, 90, true, {}));  // replaces the incarnation's earlier report
  EXPECT_TRUE(r.links_final({}));
}

// Each incarnation's last report counts (a restarted agent counts from zero), summed by link with
// the world's own incoming links.
TEST(RunReports, LinkCountsSumOverIncarnationsAndTheWorld) {
  RunReports r({1, 2});
  r.add(links(1, 7, 10, false, {{2, sent(5)}}));
  r.add(links(1, 7, 20, true, {{2, sent(8)}}));  // the same agent later: replaces
  r.add(links(1, 9, 30, true, {{2, sent(3)}, {faults::kWorld, sent(30)}}));
  r.add(links(2, 4, 30, true, {{1, sent(11)}}));
  const std::vector<LinkSummary> s = r.links({{{2, faults::kWorld}, sent(6)}, {{2, 1}, sent(1)}});
  ASSERT_EQ(s.size(), 4u);
  std::map<std::pair<int, int>, std::uint64_t> by_link;
  for (const LinkSummary& l : s) by_link[{l.from, l.to}] = l.counts.sent;
  EXPECT_EQ(by_link.at({2, 1}), 8u + 3u + 1u);
  EXPECT_EQ(by_link.at({1, 2}), 11u);
  EXPECT_EQ(by_link.at({faults::kWorld, 1}), 30u);
  EXPECT_EQ(by_link.at({2, faults::kWorld}), 6u);
}

TEST(RunReports, RejectionsAreFinalButTheLostRobots) {
  RunReports r({1, 2});
  EXPECT_TRUE(r.rejections_final({}));  // an agent that refused nothing sends nothing
  r.add(RejectedReport{1, 7, false, {}});
  EXPECT_FALSE(r.rejections_final({}));
  EXPECT_TRUE(r.rejections_final({1}));
  r.add(RejectedReport{1, 7, true, {}});
  EXPECT_TRUE(r.rejections_final({}));
}

TEST(RunReports, RejectedCountsByReceiverSenderAndReason) {
  RunReports r({1, 2});
  r.add(RejectedReport{1, 7, true, {{"tool", checks::Reason::kWrongSender, 2}}});
  r.add(RejectedReport{1, 9, true, {{"tool", checks::Reason::kWrongSender, 3}, {"robot 2", checks::Reason::kNonFinite, 1}}});
  const std::vector<RejectedSummary> s = r.rejected({{"tool", checks::Reason::kWrongSender, 4}});
  EXPECT_EQ(s, (std::vector<RejectedSummary>{{faults::kWorld, "tool", checks::reason_name(checks::Reason::kWrongSender), 4},
                                             {1, "robot 2", checks::reason_name(checks::Reason::kNonFinite), 1},
                                             {1, "tool", checks::reason_name(checks::Reason::kWrongSender), 5}}));
}

}  // namespace
}  // namespace erc::world
