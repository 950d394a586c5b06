#include "common/fault_model.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <tuple>
#include <vector>

namespace erc::faults {
namespace {

LinkRule rule(double loss = 0.0) {
  LinkRule r;
  r.loss = loss;
  return r;
}

NetworkFaults with(std::vector<LinkRule> links, std::vector<Partition> partitions = {}, std::uint64_t seed = 7) {
  NetworkFaults f;
  f.seed = seed;
  f.links = std::move(links);
  f.partitions = std::move(partitions);
  return f;
}

// k successes in n draws of probability p lie within 5 standard deviations (a false alarm about
// once in 3.5 million runs; the draws are seeded, so a pass is repeatable anyway).
void expect_binomial(std::uint64_t k, std::uint64_t n, double p) {
  const double mean = n * p, sd = std::sqrt(n * p * (1.0 - p));
  EXPECT_NEAR(static_cast<double>(k), mean, 5.0 * sd) << k << " of " << n << ", p = " << p;
}

TEST(FaultModel, NoRuleDeliversEverythingAtOnce) {
  FaultModel m(with({}));
  for (int i = 0; i < 100; ++i) {
    const Fate f = m.send(0, 1, 0.05 * i, 100);
    ASSERT_EQ(f.copies, 1);
    ASSERT_EQ(f.delay_s[0], 0.0);
  }
  const LinkCounts& c = m.counts().at({0, 1});
  EXPECT_EQ(c.sent, 100u);
  EXPECT_EQ(c.delivered, 100u);
  EXPECT_EQ(c.dropped + c.delayed + c.duplicated, 0u);
}

TEST(FaultModel, IndependentLossRate) {
  for (double p : {0.05, 0.2, 0.5}) {
    FaultModel m(with({rule(p)}));
    const int n = 20000;
    int lost = 0, runs = 0, in_run = 0;
    for (int i = 0; i < n; ++i) {
      const bool dropped = !m.send(2, 3, i * 0.01, 64).arrives();
      lost += dropped;
      if (dropped && !in_run) ++runs;
      in_run = dropped;
    }
    expect_binomial(lost, n, p);
    EXPECT_EQ(m.counts().at({2, 3}).dropped, static_cast<std::uint64_t>(lost));
    // Independent losses come in runs of mean length 1 / (1 - p).
    EXPECT_NEAR(static_cast<double>(lost) / runs, 1.0 / (1.0 - p), 0.05 / (1.0 - p));
  }
}

TEST(FaultModel, GilbertElliottKeepsTheRateAndTheBurstLength) {
  LinkRule r = rule(0.2);
  r.burst_len = 5.0;
  FaultModel m(with({r}));
  const int n = 200000;
  int lost = 0, runs = 0;
  bool in_run = false;
  for (int i = 0; i < n; ++i) {
    const bool dropped = !m.send(0, kWorld, i * 0.001, 64).arrives();
    lost += dropped;
    if (dropped && !in_run) ++runs;
    in_run = dropped;
  }
  EXPECT_NEAR(static_cast<double>(lost) / n, 0.2, 0.01);
  EXPECT_NEAR(static_cast<double>(lost) / runs, 5.0, 0.25);
}

TEST(FaultModel, DelayWithinJitterAndReordering) {
  LinkRule r;
  r.delay_ms = 100.0;
  r.jitter_ms = 20.0;
  FaultModel m(with({r}));
  double lo = 1.0, hi = 0.0, sum = 0.0, last_arrival = 0.0;
  int overtaken = 0;
  const int n = 5000;
  for (int i = 0; i < n; ++i) {
    const double t = i * 0.005;
    const Fate f = m.send(1, 0, t, 64);
    ASSERT_EQ(f.copies, 1);
    lo = std::min(lo, f.delay_s[0]);
    hi = std::max(hi, f.delay_s[0]);
    sum += f.delay_s[0];
    if (t + f.delay_s[0] < last_arrival) ++overtaken;
    last_arrival = std::max(last_arrival, t + f.delay_s[0]);
  }
  EXPECT_GE(lo, 0.080);
  EXPECT_LE(hi, 0.120);
  EXPECT_LT(lo, 0.082);  // the whole range is used
  EXPECT_GT(hi, 0.118);
  EXPECT_NEAR(sum / n, 0.100, 0.001);
  EXPECT_GT(overtaken, n / 10);  // 5 ms apart with 40 ms of spread: many overtake
  EXPECT_EQ(m.counts().at({1, 0}).delayed, static_cast<std::uint64_t>(n));
}

TEST(FaultModel, DelayWithoutJitterKeepsOrder) {
  LinkRule r;
  r.delay_ms = 30.0;
  FaultModel m(with({r}));
  for (int i = 0; i < 100; ++i) EXPECT_DOUBLE_EQ(m.send(1, 2, i * 0.01, 64).delay_s[0], 0.030);
}

TEST(FaultModel, JitterLargerThanTheDelayNeverArrivesEarly) {
  LinkRule r;
  r.delay_ms = 5.0;
  r.jitter_ms = 20.0;
  FaultModel m(with({r}));
  for (int i = 0; i < 1000; ++i) EXPECT_GE(m.send(1, 2, i * 0.01, 64).delay_s[0], 0.0);
}

TEST(FaultModel, Duplicates) {
  LinkRule r;
  r.duplicate = 0.1;
  r.delay_ms = 10.0;
  FaultModel m(with({r}));
  const int n = 20000;
  int twice = 0;
  for (int i = 0; i < n; ++i) {
    const Fate f = m.send(0, 1, i * 0.01, 64);
    if (f.copies == 2) {
      ++twice;
      EXPECT_DOUBLE_EQ(f.delay_s[1], 0.010);
    }
  }
  expect_binomial(twice, n, 0.1);
  EXPECT_EQ(m.counts().at({0, 1}).duplicated, static_cast<std::uint64_t>(twice));
}

TEST(FaultModel, RulesMatchTheirLinksOnly) {
  LinkRule r = rule(1.0);
  r.from = EndpointSet::of({0, kWorld});
  r.to = EndpointSet::of({2});
  FaultModel m(with({r}));
  EXPECT_FALSE(m.send(0, 2, 0.0, 10).arrives());
  EXPECT_FALSE(m.send(kWorld, 2, 0.0, 10).arrives());
  EXPECT_TRUE(m.send(2, 0, 0.0, 10).arrives());  // directed: the reverse link is fine
  EXPECT_TRUE(m.send(1, 2, 0.0, 10).arrives());
  EXPECT_TRUE(m.send(0, 1, 0.0, 10).arrives());
}

TEST(FaultModel, RulesCompose) {
  LinkRule a;
  a.delay_ms = 20.0;
  LinkRule b;
  b.delay_ms = 30.0;
  b.from = EndpointSet::of({1});
  FaultModel m(with({a, b}));
  EXPECT_DOUBLE_EQ(m.send(1, 0, 0.0, 10).delay_s[0], 0.050);
  EXPECT_DOUBLE_EQ(m.send(2, 0, 0.0, 10).delay_s[0], 0.020);
}

TEST(FaultModel, WindowEdges) {
  LinkRule r = rule(1.0);
  r.window = {2.0, 3.0};
  FaultModel m(with({r}));
  EXPECT_TRUE(m.send(0, 1, 1.999, 10).arrives());
  EXPECT_FALSE(m.send(0, 1, 2.0, 10).arrives());  // at_s is inside the window
  EXPECT_FALSE(m.send(0, 1, 2.999, 10).arrives());
  EXPECT_TRUE(m.send(0, 1, 3.0, 10).arrives());   // until_s is not
}

TEST(FaultModel, PartitionMembershipAndHeal) {
  Partition p;
  p.groups = {{0, 1}, {2, 3, 4}};
  p.window = {10.0, 20.0};
  FaultModel m(with({}, {p}));
  EXPECT_TRUE(m.send(0, 3, 9.99, 10).arrives());
  EXPECT_EQ(m.send(0, 3, 10.0, 10).dropped, DropCause::kPartition);
  EXPECT_EQ(m.send(4, 1, 15.0, 10).dropped, DropCause::kPartition);
  EXPECT_TRUE(m.send(0, 1, 15.0, 10).arrives());        // same group
  EXPECT_TRUE(m.send(2, 4, 15.0, 10).arrives());
  EXPECT_TRUE(m.send(kWorld, 2, 15.0, 10).arrives());   // the world is in no group
  EXPECT_TRUE(m.send(3, kWorld, 15.0, 10).arrives());
  EXPECT_TRUE(m.send(0, 3, 20.0, 10).arrives());        // healed
  EXPECT_TRUE(m.cut(1, 2, 12.0));
  EXPECT_FALSE(m.cut(1, 2, 21.0));
  const LinkCounts& c = m.counts().at({0, 3});
  EXPECT_EQ(c.sent, 3u);
  EXPECT_EQ(c.dropped, 1u);
  EXPECT_EQ(c.partitioned, 1u);
}

TEST(FaultModel, BandwidthQueuesAndDrops) {
  LinkRule r;
  r.bandwidth_kbps = 80.0;  // 10 bytes per ms
  FaultModel m(with({r}));
  EXPECT_DOUBLE_EQ(m.send(0, 1, 0.0, 1000).delay_s[0], 0.100);   // 100 ms on the air
  EXPECT_DOUBLE_EQ(m.send(0, 1, 0.0, 1000).delay_s[0], 0.200);   // behind the first
  EXPECT_DOUBLE_EQ(m.send(0, 1, 0.5, 1000).delay_s[0], 0.100);   // the queue has drained
  EXPECT_DOUBLE_EQ(m.send(0, 2, 0.0, 1000).delay_s[0], 0.100);   // each link queues alone
  // Ten more at 0.6 s wait up to 0.9 s and keep the link busy until 1.6 s; one sent at 0.55 s
  // would wait 1.05 s, more than the queue holds: it is dropped and takes no air time.
  for (int i = 0; i < 10; ++i) ASSERT_NEAR(m.send(0, 1, 0.6, 1000).delay_s[0], 0.1 * (i + 1), 1e-12);
  EXPECT_EQ(m.send(0, 1, 0.55, 1000).dropped, DropCause::kQueue);
  EXPECT_NEAR(m.send(0, 1, 1.6, 1000).delay_s[0], 0.100, 1e-12);
}

TEST(FaultModel, SameSeedSameFatesWhateverOtherLinksDo) {
  LinkRule r = rule(0.3);
  r.delay_ms = 50.0;
  r.jitter_ms = 30.0;
  r.duplicate = 0.2;
  FaultModel a(with({r}, {}, 11)), b(with({r}, {}, 11)), other_seed(with({r}, {}, 12));
  int differ = 0;
  for (int i = 0; i < 500; ++i) {
    const Fate fa = a.send(1, 2, i * 0.05, 64);
    b.send(2, 1, i * 0.05, 64);  // extra traffic on other links of b
    b.send(kWorld, 1, i * 0.05, 64);
    const Fate fb = b.send(1, 2, i * 0.05, 64);
    ASSERT_EQ(fa.copies, fb.copies);
    ASSERT_EQ(fa.delay_s, fb.delay_s);
    const Fate fo = other_seed.send(1, 2, i * 0.05, 64);
    differ += fo.copies != fa.copies || fo.delay_s[0] != fa.delay_s[0];
  }
  EXPECT_GT(differ, 100);
}

// decide() is send() without the counting: the same fates from the same seed; LinkCounts::count
// then counts one as send() does (the fault transport counts only some of what it decides).
TEST(FaultModel, DecideIsSendUncounted) {
  LinkRule r = rule(0.3);
  r.delay_ms = 50.0;
  r.jitter_ms = 30.0;
  r.duplicate = 0.2;
  Partition p;
  p.groups = {{1}, {2}};
  p.window = {10.0, 15.0};
  FaultModel sent(with({r}, {p})), decided(with({r}, {p}));
  LinkCounts counted;
  for (int i = 0; i < 500; ++i) {
    const Fate a = sent.send(1, 2, i * 0.05, 64);
    const Fate b = decided.decide(1, 2, i * 0.05, 64);
    ASSERT_EQ(a.dropped, b.dropped);
    ASSERT_EQ(a.copies, b.copies);
    ASSERT_EQ(a.delay_s, b.delay_s);
    counted.count(b);
  }
  EXPECT_TRUE(decided.counts().empty());
  const LinkCounts& c = sent.counts().at({1, 2});
  EXPECT_GT(c.partitioned, 0u);
  EXPECT_GT(c.duplicated, 0u);
  EXPECT_EQ(std::tie(c.sent, c.delivered, c.dropped, c.delayed, c.duplicated, c.partitioned, c.overtaken),
            std::tie(counted.sent, counted.delivered, counted.dropped, counted.delayed, counted.duplicated,
                     counted.partitioned, counted.overtaken));
}

TEST(FaultModel, LinksAreIndependentStreams) {
  FaultModel m(with({rule(0.5)}));
  int same = 0;
  for (int i = 0; i < 1000; ++i) same += m.send(0, 1, i, 8).arrives() == m.send(1, 0, i, 8).arrives();
  expect_binomial(same, 1000, 0.5);
}

TEST(FaultModel, Schedule) {
  LinkRule r = rule(0.2);
  r.delay_ms = 100.0;
  r.jitter_ms = 20.0;
  r.window = {5.0, 8.0};
  LinkRule forever = rule(0.1);
  forever.from = EndpointSet::of({kWorld});
  Partition p;
  p.groups = {{0, 1}, {2}};
  p.window = {1.0, 6.0};
  FaultModel m(with({r, forever}, {p}));
  const std::vector<FaultEvent> s = m.schedule();
  ASSERT_EQ(s.size(), 5u);
  EXPECT_EQ(s[0].t_s, 0.0);
  EXPECT_EQ(s[0].what, "link rule 1 starts: [world] -> * loss 0.1");
  EXPECT_EQ(s[1].what, "partition 0 starts: [0, 1] | [2]");
  EXPECT_EQ(s[2].t_s, 5.0);
  EXPECT_EQ(s[2].what, "link rule 0 starts: * -> * loss 0.2 delay 100 +- 20 ms");
  EXPECT_EQ(s[3].what, "partition 0 heals");
  EXPECT_EQ(s[3].t_s, 6.0);
  EXPECT_EQ(s[4].what, "link rule 0 ends");
}

TEST(FaultModel, ValidationNamesTheField) {
  const auto error_of = [](const NetworkFaults& f) -> std::string {
    try {
      validate(f);
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_EQ(error_of(with({rule(1.5)})), "links[0].loss: expected a number in [0, 1], found 1.5");
  LinkRule burst = rule(0.5);
  burst.burst_len = 1.5;
  EXPECT_EQ(error_of(with({rule(), burst})), "links[1].burst_len: expected 1 or at least 1 / (1 - loss) = 2, found 1.5");
  LinkRule late = rule();
  late.window = {4.0, 3.0};
  EXPECT_EQ(error_of(with({late})), "links[0].until_s: expected a time after at_s = 4, found 3");
  LinkRule neg = rule();
  neg.delay_ms = -1.0;
  EXPECT_EQ(error_of(with({neg})), "links[0].delay_ms: expected a number in [0, 10000000], found -1");
  LinkRule endless = rule();
  endless.bandwidth_kbps = std::numeric_limits<double>::infinity();
  EXPECT_EQ(error_of(with({endless})), "links[0].bandwidth_kbps: expected a number in [0, 1000000000], found inf");
  Partition one;
  one.groups = {{0, 1}};
  EXPECT_EQ(error_of(with({}, {one})), "partitions[0].groups: expected at least 2 groups, found 1");
  Partition twice;
  twice.groups = {{0, 1}, {1, 2}};
  EXPECT_EQ(error_of(with({}, {twice})), "partitions[0].groups: expected each endpoint in one group, found robot 1 twice");
  EXPECT_THROW(FaultModel(with({rule(-0.1)})), std::invalid_argument);
  EXPECT_EQ(error_of(with({rule(0.2)}, {})), "");
}

// Every number of a rule is in the one table, with a default its bounds admit, and the texts
// name only what a rule changes from those defaults.
TEST(FaultModel, EveryNumberOfARuleIsDescribedOnce) {
  const LinkRule none;
  std::vector<double LinkRule::*> members;
  for (const LinkField& f : link_fields()) {
    SCOPED_TRACE(std::string(f.key));
    EXPECT_FALSE(f.doc.empty());
    EXPECT_GE(none.*f.member, f.low);
    EXPECT_LE(none.*f.member, f.high);
    EXPECT_EQ(std::count(members.begin(), members.end(), f.member), 0);
    members.push_back(f.member);
  }
  EXPECT_EQ(members.size(), 6u);  // loss, burst_len, delay_ms, jitter_ms, duplicate, bandwidth_kbps
  EXPECT_EQ(describe(none), "* -> * no effect");
  LinkRule r;
  r.delay_ms = 100.0;
  EXPECT_EQ(describe(r), "* -> * delay 100 ms");
  r.jitter_ms = 12.5;
  r.burst_len = 4.0;
  r.loss = 0.5;
  r.duplicate = 0.125;
  r.bandwidth_kbps = 64.0;
  EXPECT_EQ(describe(r), "* -> * loss 0.5 burst 4 delay 100 +- 12.5 ms duplicate 0.125 bandwidth 64 kbps");
  EXPECT_EQ(link_effects(r, true),
            (std::vector<std::string>{"loss 0.5", "burst 4", "delay 100+-12.5ms", "dup 0.125", "bw 64kbps"}));
  r = none;
  r.jitter_ms = 3.0;
  EXPECT_EQ(describe(r), "* -> * delay 0 +- 3 ms");
}

}  // namespace
}  // namespace erc::faults
