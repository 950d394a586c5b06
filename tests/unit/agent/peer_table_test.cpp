#include "agent/peer_table.h"

#include <gtest/gtest.h>

#include <cmath>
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

PeerSample at_step(PeerSample s, std::int64_t step) {
  s.step = step;
  return s;
}

TEST(PeerTable, BindsNewestIncarnation) {
  PeerTable t(0, {0, 1});
  t.update(at_step(sample(1, 7, 50, 1000), 100), 0);
  // A restart: new incarnation, seq starts again, a later step.
  EXPECT_EQ(t.update(at_step(sample(1, 9, 1, 2000), 160), 1), PeerVerdict::kNewIncarnation);
  // A late packet of the old incarnation does not win back the id.
  EXPECT_EQ(t.update(at_step(sample(1, 7, 51, 1500), 101), 1), PeerVerdict::kStaleIncarnation);
  EXPECT_EQ(t.latest(1)->incarnation, 9u);
  EXPECT_EQ(t.update(at_step(sample(1, 9, 2, 2100), 161), 1), PeerVerdict::kAccepted);
}

TEST(PeerTable, ARestartOnAHostWhoseClockIsBehindStillBinds) {
  PeerTable t(0, {0, 1});
  const std::int64_t old_clock = 1'700'000'000'000'000'000;
  t.update(at_step(sample(1, 7, 50, old_clock), 240), 0);
  // The new process's wall clock is 10 s behind the old one's: its stamps are older, its steps
  // (the run's simulated time) are not.
  const std::int64_t behind = old_clock + 3'000'000'000 - 10'000'000'000;
  EXPECT_EQ(t.update(at_step(sample(1, 9, 1, behind), 300), 1), PeerVerdict::kNewIncarnation);
  EXPECT_EQ(t.latest(1)->incarnation, 9u);
  // Nor does a stamp far in the future bind an id without a later step.
  EXPECT_EQ(t.update(at_step(sample(1, 11, 1, std::numeric_limits<std::int64_t>::max()), 300), 1),
            PeerVerdict::kStaleIncarnation);
  EXPECT_EQ(t.latest(1)->incarnation, 9u);
}

TEST(PeerTable, KnownPeersSortedByIdAgedInStepsAndForgottenPastTheLimit) {
  PeerTable t(1, {3, 1, 0, 2});
  PeerSample s3 = sample(3, 1, 1, 1), s0 = sample(0, 1, 1, 1), s2 = sample(2, 1, 1, 1);
  s3.step = 20;
  s0.step = 21;  // ahead of the robot (a predicted state): age 0, not negative
  s2.step = 4;
  t.update(s3, 0.0);
  t.update(s0, 0.0);
  t.update(s2, 0.0);
  const std::vector<PeerState> known = t.known_peers(20, 0.05, 0.5);
  ASSERT_EQ(known.size(), 2u);  // peer 2 is 16 steps (0.8 s) behind
  EXPECT_EQ(known[0].id, 0);
  EXPECT_EQ(known[0].age_s, 0.0);
  EXPECT_EQ(known[1].id, 3);
  EXPECT_EQ(known[1].age_s, 0.0);
  const std::vector<PeerState> all = t.known_peers(30, 0.05, std::numeric_limits<double>::infinity());
  ASSERT_EQ(all.size(), 3u);
  EXPECT_EQ(all[1].id, 2);
  EXPECT_DOUBLE_EQ(all[1].age_s, 26 * 0.05);
  EXPECT_DOUBLE_EQ(all[2].age_s, 10 * 0.05);
}

// A state the peer speaks at step 20 but of its odometry of step 17 (its own sensors late) is
// three steps old at step 20.
TEST(PeerTable, APeersAgeCountsFromItsOdometrysStep) {
  PeerTable t(1, {0, 1});
  PeerSample s = sample(0, 1, 1, 1);
  s.step = 20;
  s.odometry_step = 17;
  ASSERT_TRUE(accepted(t.update(s, 0.0)));
  const std::vector<PeerState> known = t.known_peers(20, 0.05, 1.0);
  ASSERT_EQ(known.size(), 1u);
  EXPECT_DOUBLE_EQ(known[0].age_s, 3 * 0.05);
}

TEST(PeerTable, RememberPeersKeepsThemForEver) {
  ControllerParams p;
  EXPECT_DOUBLE_EQ(forget_peer_after_s(p, 0.05), kLostPeerSteps * 0.05);
  p.remember_peers = true;
  EXPECT_TRUE(std::isinf(forget_peer_after_s(p, 0.05)));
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

TEST(PeerTable, AwaitsOnlyPeersThatAreBehindButNotStale) {
  PeerTable t(0, {0, 1, 2, 3});
  auto at_step = [](int id, std::uint64_t seq, std::int64_t step) {
    PeerSample s = sample(id, 1, seq, 0);
    s.step = step;
    return s;
  };
  t.update(at_step(1, 1, 20), 0.0);
  t.update(at_step(2, 1, 20), 0.0);  // peer 3 never heard: not awaited
  EXPECT_FALSE(t.awaits_state_of(20, 5));  // both have step 20 already
  EXPECT_TRUE(t.awaits_state_of(21, 5));   // both one behind
  t.update(at_step(1, 2, 21), 0.0);
  EXPECT_TRUE(t.awaits_state_of(21, 5));  // peer 2 still one behind
  t.update(at_step(2, 2, 21), 0.0);
  EXPECT_FALSE(t.awaits_state_of(21, 5));
  // Peer 2 stops at step 21: waited for up to 5 steps behind, then no longer.
  t.update(at_step(1, 3, 26), 0.0);
  EXPECT_TRUE(t.awaits_state_of(26, 5));
  t.update(at_step(1, 4, 27), 0.0);
  EXPECT_FALSE(t.awaits_state_of(27, 5));
  // Heard again: awaited again once it falls behind.
  t.update(at_step(2, 3, 27), 0.0);
  EXPECT_TRUE(t.awaits_state_of(28, 5));
}

TEST(PeerTable, DeliveryCountsThePeersNotSkippedAndThoseWithTheStep) {
  PeerTable t(0, {0, 1, 2, 3});
  PeerSample s = sample(1, 1, 1, 0);
  s.step = 9;
  t.update(s, 0.0);
  s = sample(2, 1, 1, 0);
  s.step = 8;
  t.update(s, 0.0);  // peer 3 never heard
  PeerTable::Delivery d = t.delivery_of(9, {});
  EXPECT_EQ(d.peers, 3);
  EXPECT_EQ(d.delivered, 1);
  d = t.delivery_of(8, {3});
  EXPECT_EQ(d.peers, 2);
  EXPECT_EQ(d.delivered, 2);
}

TEST(PeerTable, OnlyAudiblePeersAreAwaitedCountedAndNeededForTheStart) {
  PeerTable t(0, {0, 1, 2, 3});
  EXPECT_EQ(t.audible_ids(), (std::vector<int>{1, 2, 3}));  // every peer until the radio says
  t.set_audible({3, 1, 7, 0, 1});  // unknown ids and self left out, sorted, once each
  EXPECT_EQ(t.audible_ids(), (std::vector<int>{1, 3}));
  EXPECT_TRUE(t.audible(3));
  EXPECT_FALSE(t.audible(2));
  auto at_step = [](int id, std::uint64_t seq, std::int64_t step) {
    PeerSample s = sample(id, 1, seq, 0);
    s.step = step;
    return s;
  };
  t.update(at_step(1, 1, 4), 0.0);
  EXPECT_FALSE(t.heard_from_all());  // peer 3 not yet
  t.update(at_step(2, 1, 4), 0.0);   // out of range: stored, but it does not count
  EXPECT_FALSE(t.heard_from_all());
  t.update(at_step(3, 1, 3), 0.0);
  EXPECT_TRUE(t.heard_from_all());  // peer 2 not needed
  EXPECT_TRUE(t.awaits_state_of(4, 5));  // peer 3 is one behind
  t.set_audible({1, 2});
  EXPECT_FALSE(t.awaits_state_of(4, 5));  // peer 2 has step 4, peer 3 no longer in range
  const PeerTable::Delivery d = t.delivery_of(4, {});
  EXPECT_EQ(d.peers, 2);
  EXPECT_EQ(d.delivered, 2);
  t.set_audible({});
  EXPECT_TRUE(t.heard_from_all());  // nobody in range: nobody to wait for
  EXPECT_EQ(t.delivery_of(4, {}).peers, 0);
  // What was heard stays known (the controller's view is known_peers, not the radio's).
  EXPECT_EQ(t.known_peers(4, 0.1, 10.0).size(), 3u);
}

}  // namespace
}  // namespace erc::agent
