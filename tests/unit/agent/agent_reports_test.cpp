#include "agent/agent_reports.h"

#include <gtest/gtest.h>

#include <map>
#include <vector>

namespace erc::agent {
namespace {

PeerSample state_of(int id, std::int64_t step) {
  PeerSample s;
  s.id = id;
  s.seq = 1;
  s.step = step;
  return s;
}

faults::LinkCounts sent(std::uint64_t n) {
  faults::LinkCounts c;
  c.sent = n;
  c.delivered = n;
  return c;
}

TEST(AgentReports, IncomingLinksOfEveryPeerAgedAtTheReportsStep) {
  PeerTable known(1, {0, 1, 2, 3});
  known.update(state_of(0, 40), 0.0);
  known.update(state_of(2, 52), 0.0);  // ahead of the report's step: age 0
  const std::map<std::pair<int, int>, faults::LinkCounts> counts = {
      {{faults::kWorld, 1}, sent(9)}, {{0, 1}, sent(7)}, {{0, 2}, sent(5)}, {{2, 1}, sent(3)}};
  const std::vector<IncomingLink> links = incoming_links(1, counts, known, 50, 0.05);
  // The world's link has no age; robot 3, never heard and never counted, is listed all the same.
  const std::vector<IncomingLink> expected = {
      {faults::kWorld, sent(9), -1.0}, {0, sent(7), 0.5}, {2, sent(3), 0.0}, {3, {}, -1.0}};
  ASSERT_EQ(links.size(), expected.size());
  for (std::size_t i = 0; i < links.size(); ++i) {
    EXPECT_EQ(links[i].from, expected[i].from) << i;
    EXPECT_EQ(links[i].counts.sent, expected[i].counts.sent) << i;
    EXPECT_DOUBLE_EQ(links[i].age_s, expected[i].age_s) << i;
  }
}

TEST(AgentReports, UnheardPeersAreThoseInRangeWithoutAState) {
  PeerTable peers(0, {0, 1, 2, 3});
  EXPECT_EQ(unheard_peers(peers), "1 2 3");
  peers.update(state_of(2, 0), 0.0);
  EXPECT_EQ(unheard_peers(peers), "1 3");
  peers.set_audible({2});
  EXPECT_EQ(unheard_peers(peers), "none");
}

}  // namespace
}  // namespace erc::agent
