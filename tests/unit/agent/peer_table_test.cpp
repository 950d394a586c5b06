#include "agent/peer_table.h"

#include <gtest/gtest.h>

#include <limits>

namespace erc::agent {
namespace {

PeerSample sample(int id, std::uint64_t incarnation, std::uint64_t seq, std::int64_t stamp_ns) {
  PeerSample s;
  s.id = id;
  s.incarnation = incarnation;
  s.seq = seq;
  s.stamp_ns = stamp_ns;
  s.position = Vec3(id, 0, 0);
  return s;
}

TEST(PeerTable, AcceptsInOrderAndRejectsRegressions) {
  PeerTable t(0, {0, 1, 2});
  EXPECT_EQ(t.update(sample(1, 7, 1, 100), 0.0), PeerVerdict::kNewIncarnation);
  EXPECT_EQ(t.update(sample(1, 7, 2, 200), 0.1), PeerVerdict::kAccepted);
  EXPECT_EQ(t.update(sample(1, 7, 2, 300), 0.2), PeerVerdict::kStaleSeq);  // duplicate
  EXPECT_EQ(t.update(sample(1, 7, 1, 300), 0.2), PeerVerdict::kStaleSeq);  // regression
  EXPECT_EQ(t.latest(1)->seq, 2u);
}

TEST(PeerTable, RejectsSelfUnknownAndNonFinite) {
  PeerTable t(0, {0, 1});
  EXPECT_EQ(t.update(sample(0, 1, 1, 1), 0), PeerVerdict::kSelf);
  EXPECT_EQ(t.update(sample(5, 1, 1, 1), 0), PeerVerdict::kUnknownId);
  PeerSample bad = sample(1, 1, 1, 1);
  bad.velocity.y() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(t.update(bad, 0), PeerVerdict::kNonFinite);
  bad = sample(1, 1, 1, 1);
  bad.kappa = std::numeric_limits<double>::infinity();
  EXPECT_EQ(t.update(bad, 0), PeerVerdict::kNonFinite);
  EXPECT_EQ(t.latest(1), nullptr);
}

TEST(PeerTable, BindsNewestIncarnation) {
  PeerTable t(0, {0, 1});
  t.update(sample(1, 7, 50, 1000), 0);
  // A restart: new incarnation, seq starts again, written later.
  EXPECT_EQ(t.update(sample(1, 9, 1, 2000), 1), PeerVerdict::kNewIncarnation);
  // A late packet of the old incarnation does not win back the id.
  EXPECT_EQ(t.update(sample(1, 7, 51, 1500), 1), PeerVerdict::kStaleIncarnation);
  EXPECT_EQ(t.latest(1)->incarnation, 9u);
  EXPECT_EQ(t.update(sample(1, 9, 2, 2100), 1), PeerVerdict::kAccepted);
}

TEST(PeerTable, FreshPeersSortedByIdWithAges) {
  PeerTable t(1, {3, 1, 0, 2});
  t.update(sample(3, 1, 1, 1), 10.0);
  t.update(sample(0, 1, 1, 1), 10.5);
  t.update(sample(2, 1, 1, 1), 8.0);
  const std::vector<PeerState> fresh = t.fresh_peers(11.0, 2.0);
  ASSERT_EQ(fresh.size(), 2u);  // peer 2 is 3 s old
  EXPECT_EQ(fresh[0].id, 0);
  EXPECT_DOUBLE_EQ(fresh[0].age_s, 0.5);
  EXPECT_EQ(fresh[1].id, 3);
}

TEST(PeerTable, HeardFromAllOnlyOnceEveryPeerSentAValidSample) {
  PeerTable t(0, {0, 1, 2});
  EXPECT_FALSE(t.heard_from_all());
  t.update(sample(1, 1, 1, 1), 0);
  PeerSample bad = sample(2, 1, 1, 1);
  bad.position.x() = std::numeric_limits<double>::quiet_NaN();
  t.update(bad, 0);
  EXPECT_FALSE(t.heard_from_all());
  t.update(sample(2, 1, 1, 1), 0);
  EXPECT_TRUE(t.heard_from_all());
}

}  // namespace
}  // namespace erc::agent
