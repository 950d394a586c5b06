#include "agent/peer_inbox.h"

#include <gtest/gtest.h>

#include <vector>

namespace erc::agent {
namespace {

constexpr double kStep = 0.05;

PeerSample state_of(int id, std::int64_t step) {
  PeerSample s;
  s.id = id;
  s.seq = static_cast<std::uint64_t>(step + 1);
  s.step = step;
  s.position = Vec3(static_cast<double>(step), 0.0, 0.0);
  return s;
}

faults::NetworkFaults one_rule(const faults::LinkRule& rule) {
  faults::NetworkFaults f;
  f.links.push_back(rule);
  return f;
}

std::vector<std::int64_t> steps_of(const std::vector<PeerSample>& v) {
  std::vector<std::int64_t> out;
  for (const PeerSample& s : v) out.push_back(s.step);
  return out;
}

TEST(PeerInbox, WithoutFaultsEverythingArrivesWhenSent) {
  PeerInbox inbox(0, {});
  for (std::int64_t k = 0; k < 5; ++k) {
    inbox.send(state_of(1, k), k * kStep, 100);
    inbox.send(state_of(2, k), k * kStep, 100);
    const std::vector<PeerSample> got = inbox.take_arrived(k * kStep);
    ASSERT_EQ(got.size(), 2u);
    EXPECT_EQ(got[0].id, 1);
    EXPECT_EQ(got[1].id, 2);
    EXPECT_EQ(inbox.held(), 0u);
  }
}

TEST(PeerInbox, DelayHoldsStatesForWholeSteps) {
  faults::LinkRule r;
  r.delay_ms = 100.0;  // two steps of 50 ms
  PeerInbox inbox(0, one_rule(r));
  std::vector<std::vector<std::int64_t>> seen;
  for (std::int64_t k = 0; k < 6; ++k) {
    inbox.send(state_of(1, k), k * kStep, 100);
    seen.push_back(steps_of(inbox.take_arrived(k * kStep)));
  }
  const std::vector<std::vector<std::int64_t>> expected = {{}, {}, {0}, {1}, {2}, {3}};
  EXPECT_EQ(seen, expected);
}

TEST(PeerInbox, LossAndLinkDirection) {
  faults::LinkRule r;
  r.loss = 1.0;
  r.from = faults::EndpointSet::of({2});
  PeerInbox inbox(0, one_rule(r));
  inbox.send(state_of(1, 0), 0.0, 100);
  inbox.send(state_of(2, 0), 0.0, 100);
  const std::vector<PeerSample> got = inbox.take_arrived(0.0);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0].id, 1);
  EXPECT_EQ(inbox.model().counts().at({2, 0}).dropped, 1u);
}

// A real best-effort reader takes a sample only if it is newer than every one it took from
// that writer: the second copy of a duplicate and a state overtaken by a newer one are dropped.
TEST(PeerInbox, DeliversOnlyWhatIsNewerThanWhatItDelivered) {
  faults::LinkRule r;
  r.duplicate = 1.0;
  PeerInbox inbox(3, one_rule(r));
  inbox.send(state_of(1, 0), 0.0, 100);
  EXPECT_EQ(inbox.take_arrived(0.0).size(), 1u);
  EXPECT_EQ(inbox.model().counts().at({1, 3}).duplicated, 1u);

  faults::LinkRule jitter;
  jitter.delay_ms = 100.0;
  jitter.jitter_ms = 100.0;
  PeerInbox late(3, one_rule(jitter));
  std::vector<PeerSample> got;
  for (std::int64_t k = 0; k < 40; ++k) {
    late.send(state_of(1, k), k * kStep, 100);
    for (PeerSample& s : late.take_arrived(k * kStep)) got.push_back(std::move(s));
  }
  for (PeerSample& s : late.take_arrived(10.0)) got.push_back(std::move(s));
  ASSERT_FALSE(got.empty());
  for (std::size_t i = 1; i < got.size(); ++i) ASSERT_GT(got[i].step, got[i - 1].step);
  const faults::LinkCounts& c = late.model().counts().at({1, 3});
  EXPECT_EQ(c.sent, 40u);
  EXPECT_EQ(c.delivered, got.size());
  EXPECT_GT(c.overtaken, 0u);  // jitter of +-2 steps reorders
  EXPECT_EQ(c.delivered + c.overtaken + c.dropped, c.sent);
}

// A restarted sender counts its seq anew: its first state is not taken for an overtaken one.
TEST(PeerInbox, ARestartedSenderIsNewAgain) {
  PeerInbox inbox(0, faults::NetworkFaults{});
  PeerSample a = state_of(1, 30);
  inbox.send(a, 0.0, 100);
  PeerSample b = state_of(1, 31);
  b.incarnation = a.incarnation + 1;
  b.seq = 0;
  inbox.send(b, 0.0, 100);
  EXPECT_EQ(inbox.take_arrived(0.0).size(), 2u);
}

TEST(PeerInbox, SameFaultsSameArrivals) {
  faults::LinkRule r;
  r.loss = 0.3;
  r.delay_ms = 60.0;
  r.jitter_ms = 40.0;
  PeerInbox a(0, one_rule(r)), b(0, one_rule(r));
  for (std::int64_t k = 0; k < 200; ++k) {
    for (int peer : {1, 2, 3}) {
      a.send(state_of(peer, k), k * kStep, 100);
      b.send(state_of(peer, k), k * kStep, 100);
    }
    const auto ga = a.take_arrived(k * kStep), gb = b.take_arrived(k * kStep);
    ASSERT_EQ(steps_of(ga), steps_of(gb));
  }
}

}  // namespace
}  // namespace erc::agent
